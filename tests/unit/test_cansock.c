/*
 * test_cansock.c - the SocketCAN wrapper (core/cansock.c) without a bus: the argument
 * checks, an interface that does not exist, the hints, and the receive and send paths on
 * a descriptor that is not a CAN socket (an AF_UNIX SOCK_SEQPACKET socketpair, as
 * test_capture.c uses: recvmmsg and write work on it, nothing is mocked).
 *
 * cansock_open() of a missing interface: on a kernel with CAN (the sandbox, a host with
 * the can module) the documented -ENODEV; on one without it (this build host) the
 * socket() call already fails with -EAFNOSUPPORT. The test asks the kernel which case it
 * is (a CAN_RAW socket of its own) and asserts the matching code.
 */
#include "testutil.h"

#include "core/cansock.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <signal.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

/* Does this kernel give CAN_RAW sockets? */
static bool kernel_has_can(void)
{
    int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        assert_int_equal(errno, EAFNOSUPPORT);
        return false;
    }
    close(fd);
    return true;
}

/* A descriptor number that is not open. */
static int closed_fd(void)
{
    int fd = open("/dev/null", O_RDONLY | O_CLOEXEC);
    assert_true(fd >= 0);
    assert_int_equal(close(fd), 0);
    return fd;
}

static bool fd_is_open(int fd)
{
    return fcntl(fd, F_GETFD) >= 0;
}

static void test_cansock_open_rejects_bad_names(void **state)
{
    char longname[IFNAMSIZ + 1];
    (void)state;
    memset(longname, 'v', IFNAMSIZ);
    longname[IFNAMSIZ] = '\0';
    assert_int_equal(cansock_open(NULL, 0, false), -EINVAL);
    assert_int_equal(cansock_open(longname, 0, true), -EINVAL); /* IFNAMSIZ chars: no NUL */
    longname[IFNAMSIZ - 1] = '\0'; /* 15 characters: a legal length, no such interface */
    int want = kernel_has_can() ? -ENODEV : -EAFNOSUPPORT;
    assert_int_equal(cansock_open(longname, 0, false), want);
}

static void test_cansock_open_missing_interface(void **state)
{
    (void)state;
    int want = kernel_has_can() ? -ENODEV : -EAFNOSUPPORT;
    assert_int_equal(cansock_open("gbnone0", 0, false), want);
    assert_int_equal(cansock_open("gbnone0", 1 << 20, true), want);
}

static void test_cansock_hint_names_vcan_setup(void **state)
{
    (void)state;
    assert_non_null(strstr(cansock_hint(-EAFNOSUPPORT), "no CAN"));
    assert_non_null(strstr(cansock_hint(-EAFNOSUPPORT), "./vcan-setup -- COMMAND"));
    assert_non_null(strstr(cansock_hint(-ENODEV), "no such interface"));
    assert_non_null(strstr(cansock_hint(-ENODEV), "./vcan-setup IFACE"));
    assert_string_equal(cansock_hint(0), "");
    assert_string_equal(cansock_hint(-ENETDOWN), "");
    assert_string_equal(cansock_hint(EAFNOSUPPORT), ""); /* the negative errno only */
    /* the hint of what cansock_open() returns here is one of the two */
    int err = cansock_open("gbnone0", 0, false);
    assert_true(err == -ENODEV || err == -EAFNOSUPPORT);
    assert_true(strlen(cansock_hint(err)) > 0);
}

static void test_cansock_recv_batch_rejects_arguments(void **state)
{
    struct cansock_frame out[CANSOCK_BATCH];
    int sv[2];
    (void)state;
    assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
    assert_int_equal(cansock_recv_batch(sv[0], out, 0, 0, NULL), -EINVAL);
    assert_int_equal(cansock_recv_batch(sv[0], out, -1, 0, NULL), -EINVAL);
    assert_int_equal(cansock_recv_batch(sv[0], out, CANSOCK_BATCH + 1, 0, NULL), -EINVAL);
    assert_int_equal(cansock_recv_batch(sv[0], NULL, 1, 0, NULL), -EINVAL);
    /* nothing waiting: a timeout, 0 frames */
    assert_int_equal(cansock_recv_batch(sv[0], out, CANSOCK_BATCH, 0, NULL), 0);
    close(sv[0]);
    close(sv[1]);
    /* a descriptor that is not open: poll's POLLNVAL */
    assert_int_equal(cansock_recv_batch(closed_fd(), out, 1, 0, NULL), -EBADF);
}

/* Classic and FD frames arrive; other sizes are counted in *odd; the peer's end is -ECONNRESET. */
static void test_cansock_recv_batch_sizes_and_reset(void **state)
{
    struct cansock_frame out[CANSOCK_BATCH];
    struct can_frame cf = {.can_id = 0x250, .len = 8, .data = {1, 2, 3, 4, 5, 6, 7, 8}};
    struct canfd_frame fdf = {.can_id = CAN_EFF_FLAG | 0x1234567u, .len = 64, .flags = CANFD_BRS};
    struct can_frame bad_len = {.can_id = 0x251, .len = 9}; /* classic size, len > 8 */
    char odd_bytes[5] = {0};
    unsigned odd = 0;
    int sv[2];
    (void)state;
    for (int i = 0; i < 64; i++)
        fdf.data[i] = (uint8_t)(i * 3);
    assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
    assert_int_equal(write(sv[1], &cf, CAN_MTU), CAN_MTU);
    assert_int_equal(write(sv[1], odd_bytes, sizeof odd_bytes), sizeof odd_bytes);
    assert_int_equal(write(sv[1], &fdf, CANFD_MTU), CANFD_MTU);
    assert_int_equal(write(sv[1], &bad_len, CAN_MTU), CAN_MTU);
    assert_int_equal(cansock_recv_batch(sv[0], out, CANSOCK_BATCH, 1000, &odd), 2);
    assert_int_equal(odd, 2);
    assert_int_equal(out[0].can_id, 0x250);
    assert_int_equal(out[0].len, 8);
    assert_false(out[0].fd);
    assert_int_equal(out[0].fd_flags, 0);
    assert_memory_equal(out[0].data, cf.data, 8);
    assert_int_equal(out[0].ts.tv_sec, 0); /* no timestamps on a socketpair */
    assert_int_equal(out[0].ts.tv_nsec, 0);
    assert_int_equal(out[1].can_id, CAN_EFF_FLAG | 0x1234567u);
    assert_int_equal(out[1].len, 64);
    assert_true(out[1].fd);
    assert_int_equal(out[1].fd_flags, CANFD_BRS);
    assert_memory_equal(out[1].data, fdf.data, 64);
    /* max limits the batch; odd may be NULL */
    assert_int_equal(write(sv[1], odd_bytes, 1), 1);
    assert_int_equal(write(sv[1], &cf, CAN_MTU), CAN_MTU);
    assert_int_equal(write(sv[1], &cf, CAN_MTU), CAN_MTU);
    assert_int_equal(cansock_recv_batch(sv[0], out, 2, 1000, NULL), 1);
    assert_int_equal(cansock_recv_batch(sv[0], out, 2, 1000, NULL), 1);
    close(sv[1]);
    assert_int_equal(cansock_recv_batch(sv[0], out, CANSOCK_BATCH, 1000, &odd), -ECONNRESET);
    assert_int_equal(odd, 2);
    close(sv[0]);
}

static void test_cansock_send_rejects_arguments(void **state)
{
    uint8_t data[65] = {0};
    int sv[2];
    (void)state;
    assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
    assert_int_equal(cansock_send(sv[0], 0x250, data, 65, 100, NULL), -EINVAL);
    assert_int_equal(cansock_send(sv[0], 0x250, NULL, 1, 100, NULL), -EINVAL);
    assert_int_equal(cansock_send(closed_fd(), 0x250, data, 8, 100, NULL), -EBADF);
    close(sv[1]);
    assert_int_equal(cansock_send(sv[0], 0x250, data, 8, 100, NULL), -EPIPE); /* peer gone */
    close(sv[0]);
}

/* The bytes written: a struct can_frame for <= 8 bytes, a canfd_frame with BRS above. */
/* A batch goes out in order in one call; a full socket is waited on, the frames sent counted. */
static void test_cansock_send_batch_order_and_room(void **state)
{
    struct cansock_out fr[CANSOCK_SEND_BATCH];
    uint8_t buf[CANFD_MTU + 8];
    uint64_t retries = 0, calls = 0;
    size_t sent = 99, got = 0;
    int sv[2], small = 1;
    (void)state;
    for (size_t i = 0; i < CANSOCK_SEND_BATCH; i++) {
        fr[i] = (struct cansock_out){.can_id = 0x100u + (uint32_t)i, .len = i % 5 ? 8 : 12};
        memset(fr[i].data, (int)i, sizeof fr[i].data);
    }
    assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);
    assert_int_equal(cansock_send_batch(sv[0], fr, 5, 100, &retries, &calls, &sent), 0);
    assert_int_equal(sent, 5);
    assert_int_equal(calls, 1);
    for (size_t i = 0; i < 5; i++) {
        ssize_t n = read(sv[1], buf, sizeof buf);
        struct canfd_frame cf;
        assert_int_equal(n, i % 5 ? CAN_MTU : CANFD_MTU);
        memcpy(&cf, buf, (size_t)n);
        assert_int_equal(cf.can_id, 0x100u + i);
        assert_int_equal(cf.data[0], i);
    }
    /* a small buffer and no reader: some frames go, then the wait times out */
    assert_int_equal(setsockopt(sv[0], SOL_SOCKET, SO_SNDBUF, &small, sizeof small), 0);
    assert_int_equal(fcntl(sv[0], F_SETFL, O_NONBLOCK), 0);
    assert_int_equal(cansock_send_batch(sv[0], fr, CANSOCK_SEND_BATCH, 50, &retries, &calls, &sent),
                     -ETIMEDOUT);
    assert_true(sent > 0 && sent < CANSOCK_SEND_BATCH);
    assert_true(retries >= 1);
    assert_int_equal(fcntl(sv[1], F_SETFL, O_NONBLOCK), 0);
    while (read(sv[1], buf, sizeof buf) > 0) { /* exactly the frames said sent, in order */
        struct canfd_frame cf;
        memcpy(&cf, buf, sizeof cf);
        assert_int_equal(cf.can_id, 0x100u + got++);
    }
    assert_int_equal(got, sent);
    assert_int_equal(cansock_send_batch(sv[0], fr, CANSOCK_SEND_BATCH + 1, 50, NULL, NULL, &sent),
                     -EINVAL);
    fr[0].len = 65;
    assert_int_equal(cansock_send_batch(sv[0], fr, 1, 50, NULL, NULL, &sent), -EINVAL);
    assert_int_equal(sent, 0);
    close(sv[0]);
    close(sv[1]);
}

static void test_cansock_send_frame_layout(void **state)
{
    uint8_t data[64], buf[CANFD_MTU + 8];
    uint64_t retries = 7;
    int sv[2];
    (void)state;
    for (int i = 0; i < 64; i++)
        data[i] = (uint8_t)(0xA0 + i);
    assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv), 0);

    assert_int_equal(cansock_send(sv[0], 0x250, data, 8, 100, &retries), 0);
    assert_int_equal(read(sv[1], buf, sizeof buf), CAN_MTU);
    struct can_frame cf;
    memcpy(&cf, buf, sizeof cf);
    assert_int_equal(cf.can_id, 0x250);
    assert_int_equal(cf.len, 8);
    assert_memory_equal(cf.data, data, 8);

    assert_int_equal(cansock_send(sv[0], CAN_EFF_FLAG | 0x18FF0080u, NULL, 0, 100, NULL), 0);
    assert_int_equal(read(sv[1], buf, sizeof buf), CAN_MTU);
    memcpy(&cf, buf, sizeof cf);
    assert_int_equal(cf.can_id, CAN_EFF_FLAG | 0x18FF0080u);
    assert_int_equal(cf.len, 0);

    assert_int_equal(cansock_send(sv[0], 0x300, data, 12, 100, NULL), 0);
    assert_int_equal(read(sv[1], buf, sizeof buf), CANFD_MTU);
    struct canfd_frame fdf;
    memcpy(&fdf, buf, sizeof fdf);
    assert_int_equal(fdf.can_id, 0x300);
    assert_int_equal(fdf.len, 12);
    assert_int_equal(fdf.flags, CANFD_BRS);
    assert_memory_equal(fdf.data, data, 12);
    for (int i = 12; i < 64; i++)
        assert_int_equal(fdf.data[i], 0); /* the rest zeroed */
    assert_int_equal(retries, 7);         /* nothing waited out */
    close(sv[0]);
    close(sv[1]);
}

static void test_cansock_drops_and_close_errors(void **state)
{
    int p[2];
    (void)state;
    assert_int_equal(cansock_drops(closed_fd()), -EBADF);
    assert_int_equal(pipe(p), 0);
    assert_int_equal(cansock_drops(p[0]), -ENOTSOCK);
    cansock_close(p[0]);
    assert_false(fd_is_open(p[0]));
    assert_true(fd_is_open(p[1]));
    cansock_close(-1); /* nothing */
    assert_true(fd_is_open(p[1]));
    cansock_close(p[1]);
    assert_false(fd_is_open(p[1]));
}

int main(void)
{
    signal(SIGPIPE, SIG_IGN); /* a write to a closed peer: EPIPE, not the signal */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cansock_open_rejects_bad_names),
        cmocka_unit_test(test_cansock_open_missing_interface),
        cmocka_unit_test(test_cansock_hint_names_vcan_setup),
        cmocka_unit_test(test_cansock_recv_batch_rejects_arguments),
        cmocka_unit_test(test_cansock_recv_batch_sizes_and_reset),
        cmocka_unit_test(test_cansock_send_rejects_arguments),
        cmocka_unit_test(test_cansock_send_batch_order_and_room),
        cmocka_unit_test(test_cansock_send_frame_layout),
        cmocka_unit_test(test_cansock_drops_and_close_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

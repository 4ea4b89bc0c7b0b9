/*
 * test_capture.c - the receive loop (analysis/capture.c) on an injected descriptor: a
 * SOCK_SEQPACKET socketpair carries struct can_frame messages (recvmmsg works on it; no
 * timestamps). Every stop condition: end-of-run frame, complete (with and without the
 * end frame following, and with foreign traffic still on the bus), idle, no start, the
 * stop flag; messages of the wrong size counted in cs.odd; the peer closing; a dead
 * descriptor. No timing is asserted beyond "it returned and said why"; every wait is at
 * most about 2 s.
 */
#include "testutil.h"

#include "analysis/capture.h"
#include "core/frame.h"
#include "analysis/stream.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <pthread.h>
#include <stdatomic.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#define GX  0x250u
#define GY  0x251u
#define END FRAME_DEFAULT_END_ID

static const uint32_t ids2[] = {GX, GY};

struct pair {
    int sv[2]; /* sv[0] capture_run reads, sv[1] the test writes */
    struct stream st;
};

static void pair_open(struct pair *p)
{
    assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, p->sv), 0);
    assert_int_equal(stream_init(&p->st, ids2, 2, END, 100000), 0);
    p->st.seq_starts_at_zero = true;
}

static void pair_close(struct pair *p)
{
    close(p->sv[0]);
    if (p->sv[1] >= 0)
        close(p->sv[1]);
    stream_free(&p->st);
}

static void send_can(int fd, uint32_t id, const uint8_t *data, uint8_t len)
{
    struct can_frame cf;

    memset(&cf, 0, sizeof cf);
    cf.can_id = id;
    cf.len = len;
    memcpy(cf.data, data, len);
    assert_int_equal(write(fd, &cf, sizeof cf), (ssize_t)sizeof cf);
}

static void send_sample(int fd, uint32_t id, int counts, uint8_t seq)
{
    struct frame_raw f = {
        .gyro_out = frame_gyro_word(counts, true, false),
        .temp_out = frame_temp_word(0, true, false),
        .range_code = FRAME_RANGE_320,
        .seq = seq,
    };
    uint8_t b[FRAME_DLC];

    assert_int_equal(frame_raw_encode(id, &f, b), 0);
    send_can(fd, id, b, FRAME_DLC);
}

static void send_end(int fd, uint32_t samples)
{
    struct frame_end e = {.ngyros = 2, .samples = samples};
    uint8_t b[FRAME_DLC];

    assert_int_equal(frame_end_encode(END, &e, b), 0);
    send_can(fd, END, b, FRAME_DLC);
}

/* @n samples of both gyros, seq 0.. */
static void send_run(int fd, unsigned n)
{
    for (unsigned k = 0; k < n; k++) {
        send_sample(fd, GX, (int)k, (uint8_t)k);
        send_sample(fd, GY, -(int)k, (uint8_t)k);
    }
}

static void sleep_ms(long ms)
{
    struct timespec t = {.tv_sec = ms / 1000, .tv_nsec = (ms % 1000) * 1000000L};
    while (nanosleep(&t, &t) != 0)
        ;
}

static void test_capture_end_frame(void **state)
{
    struct pair p;
    struct capture_options o = {.samples = 0, .idle_ms = 2000, .start_ms = 2000};
    struct capture_stats cs;

    (void)state;
    pair_open(&p);
    send_run(p.sv[1], 100);
    send_end(p.sv[1], 120);
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, NULL, &cs), 0);
    assert_int_equal(cs.end, CAPTURE_END_FRAME);
    assert_true(p.st.ended);
    assert_int_equal(p.st.end.samples, 120);
    assert_int_equal(p.st.g[0].frames, 100);
    assert_int_equal(p.st.g[1].frames, 100);
    assert_int_equal(p.st.g[0].counts[99], 99);
    assert_int_equal(p.st.g[1].counts[99], -99);
    assert_int_equal(cs.frames, 201);
    assert_true(cs.batches >= 4); /* at most 64 per recvmmsg */
    assert_int_equal(cs.odd, 0);
    /* no timestamps on a socketpair */
    assert_int_equal(p.st.g[0].first_ts.tv_sec, 0);
    assert_int_equal(stream_finish(&p.st), 0);
    assert_int_equal(p.st.g[0].lost, 20);
    pair_close(&p);
}

/* All samples in, no end frame: it waits out the grace period (1 s), not the idle time. */
static void test_capture_complete_without_end_frame(void **state)
{
    struct pair p;
    struct capture_options o = {.samples = 50, .idle_ms = 10000, .start_ms = 10000};
    struct capture_stats cs;

    (void)state;
    pair_open(&p);
    send_run(p.sv[1], 50);
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, NULL, &cs), 0);
    assert_int_equal(cs.end, CAPTURE_COMPLETE);
    assert_false(p.st.ended);
    assert_true(stream_complete(&p.st, 50));
    assert_int_equal(cs.frames, 100);
    pair_close(&p);
}

struct sender {
    int fd;
    long delay_ms;   /* before the first frame */
    long period_ms;  /* between frames */
    int count;       /* frames to send (foreign id 0x123), or 0 for one end frame */
    atomic_int stop; /* set by the test when capture_run returned */
    atomic_int sent;
};

static void *sender_main(void *arg)
{
    struct sender *s = arg;
    static const uint8_t junk[2] = {1, 2};

    sleep_ms(s->delay_ms);
    if (s->count == 0) {
        struct frame_end e = {.ngyros = 2, .samples = 50};
        uint8_t b[FRAME_DLC];
        struct can_frame cf = {.can_id = END, .len = FRAME_DLC};
        (void)frame_end_encode(END, &e, b);
        memcpy(cf.data, b, FRAME_DLC);
        if (write(s->fd, &cf, sizeof cf) == (ssize_t)sizeof cf)
            atomic_fetch_add(&s->sent, 1);
        return NULL;
    }
    for (int i = 0; i < s->count && !atomic_load(&s->stop); i++) {
        struct can_frame cf = {.can_id = 0x123, .len = 2};
        memcpy(cf.data, junk, 2);
        if (write(s->fd, &cf, sizeof cf) == (ssize_t)sizeof cf)
            atomic_fetch_add(&s->sent, 1);
        sleep_ms(s->period_ms);
    }
    return NULL;
}

/* Complete, and the end frame follows 300 ms later (within the grace): it is seen. */
static void test_capture_complete_then_end_frame(void **state)
{
    struct pair p;
    struct capture_options o = {.samples = 50, .idle_ms = 10000, .start_ms = 10000};
    struct capture_stats cs;
    struct sender s = {.delay_ms = 300, .count = 0};
    pthread_t th;

    (void)state;
    pair_open(&p);
    send_run(p.sv[1], 50);
    s.fd = p.sv[1];
    assert_int_equal(pthread_create(&th, NULL, sender_main, &s), 0);
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, NULL, &cs), 0);
    assert_int_equal(pthread_join(th, NULL), 0);
    assert_int_equal(cs.end, CAPTURE_END_FRAME);
    assert_true(p.st.ended);
    assert_int_equal(p.st.end.samples, 50);
    assert_int_equal(cs.frames, 101);
    pair_close(&p);

    /* the end frame right behind the last sample: ends at once, in the same batch */
    pair_open(&p);
    send_run(p.sv[1], 10);
    send_end(p.sv[1], 10);
    o.samples = 10;
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, NULL, &cs), 0);
    assert_int_equal(cs.end, CAPTURE_END_FRAME);
    assert_int_equal(cs.batches, 1);
    pair_close(&p);
}

/*
 * Complete, no end frame, but other nodes keep talking (a foreign frame every 50 ms, for
 * up to 4 s): the grace period counts from the moment the last sample arrived, so the
 * capture ends as complete while the other traffic is still going on.
 */
static void test_capture_complete_despite_foreign_traffic(void **state)
{
    struct pair p;
    struct capture_options o = {.samples = 50, .idle_ms = 10000, .start_ms = 10000};
    struct capture_stats cs;
    struct sender s = {.delay_ms = 50, .period_ms = 50, .count = 80};
    pthread_t th;

    (void)state;
    pair_open(&p);
    send_run(p.sv[1], 50);
    s.fd = p.sv[1];
    assert_int_equal(pthread_create(&th, NULL, sender_main, &s), 0);
    int r = capture_run(p.sv[0], &p.st, &o, NULL, &cs);
    atomic_store(&s.stop, 1);
    assert_int_equal(pthread_join(th, NULL), 0);
    assert_int_equal(r, 0);
    assert_int_equal(cs.end, CAPTURE_COMPLETE);
    assert_true(p.st.foreign > 0);
    /* it did not wait for the other node to fall silent */
    assert_true(atomic_load(&s.sent) < s.count);
    pair_close(&p);
}

static void test_capture_idle(void **state)
{
    struct pair p;
    struct capture_options o = {.samples = 1000, .idle_ms = 200, .start_ms = 2000};
    struct capture_stats cs;

    (void)state;
    pair_open(&p);
    send_run(p.sv[1], 30);
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, NULL, &cs), 0);
    assert_int_equal(cs.end, CAPTURE_IDLE);
    assert_int_equal(cs.frames, 60);
    assert_int_equal(p.st.g[0].n, 30);
    assert_false(p.st.ended);
    pair_close(&p);

    /* samples unknown (0): idle is the only way out without an end frame */
    pair_open(&p);
    o.samples = 0;
    send_run(p.sv[1], 5);
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, NULL, &cs), 0);
    assert_int_equal(cs.end, CAPTURE_IDLE);
    pair_close(&p);
}

static void test_capture_no_start(void **state)
{
    struct pair p;
    struct capture_options o = {.samples = 10, .idle_ms = 2000, .start_ms = 200};
    struct capture_stats cs;

    (void)state;
    pair_open(&p);
    memset(&cs, 0xA5, sizeof cs);
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, NULL, &cs), 0);
    assert_int_equal(cs.end, CAPTURE_NO_START);
    assert_int_equal(cs.frames, 0);
    assert_int_equal(cs.batches, 0);
    assert_int_equal(cs.odd, 0);
    pair_close(&p);
}

static void test_capture_stop_flag(void **state)
{
    struct pair p;
    struct capture_options o = {.samples = 10, .idle_ms = 2000, .start_ms = 2000};
    struct capture_stats cs;
    volatile sig_atomic_t stop = 1;

    (void)state;
    pair_open(&p);
    send_run(p.sv[1], 3);
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, &stop, &cs), 0);
    assert_int_equal(cs.end, CAPTURE_STOPPED);
    assert_int_equal(cs.frames, 0);
    assert_int_equal(p.st.g[0].n, 0);
    /* a clear flag does not stop it */
    stop = 0;
    send_end(p.sv[1], 3);
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, &stop, &cs), 0);
    assert_int_equal(cs.end, CAPTURE_END_FRAME);
    assert_int_equal(cs.frames, 7);
    pair_close(&p);
}

/* The hooks: on_batch sees every frame before the stream does; its error stops the
   capture after that batch was fed (CAPTURE_HOOK_FAILED, the error returned); on_tick
   runs after every batch. */
struct hook_rec {
    uint64_t frames, batches, ticks;
    uint64_t fail_after; /* fail the batch that takes frames past this (0: never) */
};

static int rec_batch(void *arg, const struct cansock_frame *fr, int n)
{
    struct hook_rec *h = arg;
    (void)fr;
    h->frames += (uint64_t)n;
    h->batches++;
    return h->fail_after && h->frames > h->fail_after ? -ENOSPC : 0;
}

static void rec_tick(void *arg, const struct stream *st, const struct capture_stats *cs)
{
    struct hook_rec *h = arg;
    (void)st;
    (void)cs;
    h->ticks++;
}

static void test_capture_hooks(void **state)
{
    struct pair p;
    struct hook_rec h = {0};
    struct capture_options o = {.samples = 0,
                                .idle_ms = 2000,
                                .start_ms = 2000,
                                .on_batch = rec_batch,
                                .on_tick = rec_tick,
                                .arg = &h};
    struct capture_stats cs;

    (void)state;
    pair_open(&p);
    send_run(p.sv[1], 100);
    send_end(p.sv[1], 100);
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, NULL, &cs), 0);
    assert_int_equal(cs.end, CAPTURE_END_FRAME);
    assert_int_equal(h.frames, 201); /* every frame, the end-of-run frame included */
    assert_int_equal(h.batches, cs.batches);
    assert_true(h.ticks >= cs.batches);
    pair_close(&p);
}

static void test_capture_hook_failure_stops(void **state)
{
    struct pair p;
    struct hook_rec h = {.fail_after = 10};
    struct capture_options o = {
        .samples = 0, .idle_ms = 2000, .start_ms = 2000, .on_batch = rec_batch, .arg = &h};
    struct capture_stats cs;

    (void)state;
    pair_open(&p);
    send_run(p.sv[1], 100);
    send_end(p.sv[1], 100);
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, NULL, &cs), -ENOSPC);
    assert_int_equal(cs.end, CAPTURE_HOOK_FAILED);
    assert_string_equal(capture_end_name(cs.end), "save failed");
    assert_int_equal(h.batches, cs.batches); /* no batch after the failing one */
    assert_true(cs.frames > 10 && cs.frames < 201);
    /* the failing batch was still fed: the stream has what was received */
    assert_int_equal(p.st.g[0].frames + p.st.g[1].frames, cs.frames);
    assert_false(p.st.ended);
    pair_close(&p);
}

static void test_capture_odd_messages_skipped(void **state)
{
    struct pair p;
    struct capture_options o = {.samples = 0, .idle_ms = 2000, .start_ms = 2000};
    struct capture_stats cs;
    uint8_t small[8] = {0};
    struct canfd_frame fd;
    struct can_frame big_len = {.can_id = GX, .len = 9};

    (void)state;
    pair_open(&p);
    send_sample(p.sv[1], GX, 1, 0);
    assert_int_equal(write(p.sv[1], small, sizeof small), (ssize_t)sizeof small);
    memset(&fd, 0, sizeof fd);
    fd.can_id = 0x123;
    fd.len = 8; /* a CAN FD frame (72 bytes) on an id of no fd-batch gyro: foreign */
    assert_int_equal(write(p.sv[1], &fd, sizeof fd), (ssize_t)sizeof fd);
    assert_int_equal(write(p.sv[1], &big_len, sizeof big_len), (ssize_t)sizeof big_len);
    send_sample(p.sv[1], GX, 2, 1);
    send_end(p.sv[1], 2);
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, NULL, &cs), 0);
    assert_int_equal(cs.end, CAPTURE_END_FRAME);
    assert_int_equal(cs.odd, 2);
    assert_int_equal(cs.frames, 4);
    assert_int_equal(p.st.foreign, 1);
    assert_int_equal(p.st.g[0].frames, 2);
    assert_int_equal(p.st.g[0].lost, 0);
    pair_close(&p);
}

/*
 * The peer closes its end: everything queued before the close is delivered, then the
 * end of the connection is a socket error (-ECONNRESET), not a stream of empty messages.
 */
static void test_capture_peer_closed(void **state)
{
    struct pair p;
    struct capture_options o = {.samples = 100, .idle_ms = 2000, .start_ms = 2000};
    struct capture_stats cs;

    (void)state;
    pair_open(&p);
    send_run(p.sv[1], 20);
    close(p.sv[1]);
    p.sv[1] = -1;
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, NULL, &cs), -ECONNRESET);
    assert_int_equal(cs.frames, 40);
    assert_int_equal(cs.odd, 0);
    assert_int_equal(p.st.g[0].n, 20);
    assert_int_equal(p.st.g[1].n, 20);
    pair_close(&p);

    /* closed before anything was sent */
    pair_open(&p);
    close(p.sv[1]);
    p.sv[1] = -1;
    assert_int_equal(capture_run(p.sv[0], &p.st, &o, NULL, &cs), -ECONNRESET);
    assert_int_equal(cs.frames, 0);
    pair_close(&p);
}

static void test_capture_dead_descriptor(void **state)
{
    struct stream st;
    struct capture_options o = {.samples = 10, .idle_ms = 2000, .start_ms = 2000};
    struct capture_stats cs;
    int fds[2];

    (void)state;
    assert_int_equal(stream_init(&st, ids2, 2, END, 100), 0);
    assert_int_equal(pipe(fds), 0);
    close(fds[0]);
    close(fds[1]); /* fds[0] is now a closed descriptor number */
    assert_int_equal(capture_run(fds[0], &st, &o, NULL, &cs), -EBADF);
    stream_free(&st);
}

static void test_capture_end_names(void **state)
{
    (void)state;
    assert_string_equal(capture_end_name(CAPTURE_END_FRAME), "end-of-run frame");
    assert_string_equal(capture_end_name(CAPTURE_COMPLETE), "complete");
    assert_string_equal(capture_end_name(CAPTURE_IDLE), "idle");
    assert_string_equal(capture_end_name(CAPTURE_NO_START), "no frames");
    assert_string_equal(capture_end_name(CAPTURE_STOPPED), "stopped");
    assert_string_equal(capture_end_name((enum capture_end)99), "?");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_capture_end_frame),
        cmocka_unit_test(test_capture_complete_without_end_frame),
        cmocka_unit_test(test_capture_complete_then_end_frame),
        cmocka_unit_test(test_capture_complete_despite_foreign_traffic),
        cmocka_unit_test(test_capture_idle),
        cmocka_unit_test(test_capture_no_start),
        cmocka_unit_test(test_capture_stop_flag),
        cmocka_unit_test(test_capture_hooks),
        cmocka_unit_test(test_capture_hook_failure_stops),
        cmocka_unit_test(test_capture_odd_messages_skipped),
        cmocka_unit_test(test_capture_peer_closed),
        cmocka_unit_test(test_capture_dead_descriptor),
        cmocka_unit_test(test_capture_end_names),
    };
    return cmocka_run_group_tests_name("capture", tests, NULL, NULL);
}

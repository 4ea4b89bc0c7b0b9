/*
 * test_savelog.c - the --save log (analysis/savelog.c): lines in candump -L format for
 * every kind of frame received (classic 11- and 29-bit data, remote, error), each parsed
 * back by canlog_parse() to the same frame; the receive time with six digits and a frame
 * without one stamped with the time given; a buffer too small refused; a file written
 * batch by batch holds exactly the formatted lines; an unwritable path refused at open;
 * a full device (/dev/full) refused at the first write with -ENOSPC.
 */
#include "testutil.h"

#include "core/canlog.h"
#include "analysis/savelog.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static struct cansock_frame frame(uint32_t id, uint8_t len, long sec, long nsec)
{
    struct cansock_frame f = {.can_id = id, .len = len, .ts = {.tv_sec = sec, .tv_nsec = nsec}};
    for (uint8_t i = 0; i < 8; i++)
        f.data[i] = (uint8_t)(0x11 * (i + 1));
    return f;
}

static void test_savelog_format_kinds(void **state)
{
    const struct cansock_frame fr[] = {
        frame(0x250, 8, 1700000000, 123456789),
        frame(CAN_EFF_FLAG | 0x0CF02A80u, 8, 1700000001, 1000),
        frame(CAN_RTR_FLAG | 0x123, 2, 1700000002, 0),
        frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, 8, 1700000003, 999999999),
        frame(0x7FF, 0, 0, 0), /* no kernel timestamp: stamped with now */
    };
    const struct timespec now = {.tv_sec = 1800000000, .tv_nsec = 500000000};
    char buf[SAVELOG_BUF];
    (void)state;

    ssize_t n = savelog_format("vcan0", fr, 5, &now, buf, sizeof buf);
    assert_true(n > 0);
    assert_int_equal((size_t)n, strlen(buf));
    assert_string_equal(buf, "(1700000000.123456) vcan0 250#1122334455667788\n"
                             "(1700000001.000001) vcan0 0CF02A80#1122334455667788\n"
                             "(1700000002.000000) vcan0 123#R2\n"
                             "(1700000003.999999) vcan0 20000040#1122334455667788\n"
                             "(1800000000.500000) vcan0 7FF#\n");
    /* each line parses back to the frame it came from */
    char *save = NULL;
    int k = 0;
    for (char *line = strtok_r(buf, "\n", &save); line; line = strtok_r(NULL, "\n", &save), k++) {
        struct canlog_frame f;
        assert_int_equal(canlog_parse(line, &f, NULL), 0);
        assert_string_equal(f.iface, "vcan0");
        assert_int_equal(f.len, fr[k].len);
        if (k == 1)
            assert_true(f.extended && f.can_id == 0x0CF02A80u);
        if (k == 2)
            assert_int_equal(f.kind, CANLOG_REMOTE);
        if (k == 3)
            assert_true(f.kind == CANLOG_ERROR && f.can_id == CAN_ERR_BUSOFF);
        if (k == 0 || k == 1 || k == 3)
            assert_memory_equal(f.data, fr[k].data, 8);
    }
    assert_int_equal(k, 5);
}

static void test_savelog_format_refusals(void **state)
{
    const struct cansock_frame fr[] = {frame(0x250, 8, 1700000000, 0)};
    const struct timespec now = {0};
    char buf[64];
    (void)state;

    assert_int_equal(savelog_format("vcan0", fr, 1, &now, buf, 20), -ENOSPC);
    assert_int_equal(savelog_format("has blank", fr, 1, &now, buf, sizeof buf), -EINVAL);
    assert_int_equal(savelog_format("vcan0", fr, 0, &now, buf, sizeof buf), 0);
}

static void test_savelog_file_batches(void **state)
{
    char path[] = "/tmp/test_savelog.XXXXXX", want[2 * SAVELOG_BUF], got[2 * SAVELOG_BUF];
    struct cansock_frame fr[CANSOCK_BATCH];
    static struct savelog sl;
    const struct timespec now = {0};
    size_t wl = 0;
    (void)state;

    int tfd = mkstemp(path);
    assert_true(tfd >= 0);
    close(tfd);
    assert_int_equal(savelog_open(&sl, path, "can1"), 0);
    for (int b = 0; b < 2; b++) {
        int n = b ? 3 : CANSOCK_BATCH; /* a full batch of the longest lines, then a short one */
        for (int i = 0; i < n; i++)
            fr[i] = frame(CAN_EFF_FLAG | (uint32_t)(b * 100 + i), 8, 1700000000 + i, 1000L * i);
        ssize_t len = savelog_format("can1", fr, n, &now, want + wl, sizeof want - wl);
        assert_true(len > 0);
        wl += (size_t)len;
        assert_int_equal(savelog_write(&sl, fr, n), 0);
    }
    assert_int_equal(sl.frames, CANSOCK_BATCH + 3);
    assert_int_equal(sl.bytes, wl);
    assert_int_equal(savelog_close(&sl), 0);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    size_t gl = fread(got, 1, sizeof got, f);
    fclose(f);
    unlink(path);
    assert_int_equal(gl, wl);
    assert_memory_equal(got, want, wl);
}

static void test_savelog_unwritable(void **state)
{
    static struct savelog sl;
    struct cansock_frame fr[1] = {frame(0x250, 8, 1700000000, 0)};
    (void)state;

    assert_int_equal(savelog_open(&sl, "/nonexistent-dir/x.log", "vcan0"), -ENOENT);
    assert_int_equal(savelog_close(&sl), 0);
    assert_int_equal(savelog_open(&sl, "/tmp/x.log", "bad name"), -EINVAL);
    /* a full disk: the open succeeds, the first write says so */
    assert_int_equal(savelog_open(&sl, "/dev/full", "vcan0"), 0);
    assert_int_equal(savelog_write(&sl, fr, 1), -ENOSPC);
    assert_int_equal(sl.frames, 0);
    assert_int_equal(sl.bytes, 0);
    assert_int_equal(savelog_close(&sl), 0);
}

/* NULL does nothing; a second close of the same log does nothing either. */
static void test_savelog_close_null_and_twice(void **state)
{
    static struct savelog sl;
    char path[] = "/tmp/test_savelog.XXXXXX";
    (void)state;

    assert_int_equal(savelog_close(NULL), 0);
    int tfd = mkstemp(path);
    assert_true(tfd >= 0);
    close(tfd);
    assert_int_equal(savelog_open(&sl, path, "vcan0"), 0);
    assert_true(sl.fd >= 0);
    assert_int_equal(savelog_close(&sl), 0);
    assert_int_equal(sl.fd, -1);
    assert_int_equal(savelog_close(&sl), 0);
    assert_int_equal(sl.fd, -1);
    unlink(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_savelog_format_kinds),
        cmocka_unit_test(test_savelog_format_refusals),
        cmocka_unit_test(test_savelog_file_batches),
        cmocka_unit_test(test_savelog_unwritable),
        cmocka_unit_test(test_savelog_close_null_and_twice),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

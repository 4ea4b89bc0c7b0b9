/*
 * test_fault.c - sim/fault.c: spec parsing, and each fault applied to synthetic reads
 * of one raw-mirror gyro (exact counts and frames; the same seed gives the same output).
 */
#include "testutil.h"

#include <errno.h>
#include <linux/can.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "sim/fault.h"
#include "core/frame.h"

#define GX    0x250u
#define READS 2000u

static const uint32_t ids[] = {GX, FRAME_DEFAULT_END_ID};

/* Read @k's frame: counts k, sequence k mod 256, ND set. */
static struct simrun_frame mk(uint64_t k)
{
    struct simrun_frame fr = {.id = GX, .len = FRAME_DLC};
    struct frame_raw f = {.gyro_out = frame_gyro_word((int)(k % 1000), true, false),
                          .temp_out = frame_temp_word(0, true, false),
                          .range_code = FRAME_RANGE_320,
                          .seq = (uint8_t)k};
    assert_int_equal(frame_raw_encode(GX, &f, fr.data), 0);
    return fr;
}

/* Run READS reads through a spec; the output frames into @out (caller's, big enough). */
static size_t run(const char *spec, uint64_t seed, struct simrun_frame *out, struct fault_counts *c)
{
    struct fault_spec sp = {0};
    char err[FAULT_ERR_MSG];
    size_t total = 0, n;

    assert_int_equal(fault_parse(spec, &sp, err, sizeof err), 0);
    if (sp.stuck_gyro[0])
        sp.stuck_id = GX;
    struct fault *f = fault_create(&sp, seed, READS, ids, 2);
    assert_non_null(f);
    for (uint64_t k = 0; k < READS; k++) {
        struct simrun_frame in = mk(k);
        assert_int_equal(fault_apply(f, k, &in, 1, out + total, &n), 0);
        total += n;
    }
    fault_flush(f, out + total, &n);
    total += n;
    *c = *fault_counts(f);
    fault_destroy(f);
    return total;
}

static struct simrun_frame out_a[3 * READS], out_b[3 * READS];

static void test_fault_parse(void **state)
{
    struct fault_spec sp = {0};
    char err[FAULT_ERR_MSG];
    (void)state;
    assert_int_equal(fault_parse("drop=0.01,burst=256@5000", &sp, err, sizeof err), 0);
    assert_int_equal(fault_parse("stuck=X@10+5,errframes=3", &sp, err, sizeof err), 0);
    assert_true(sp.drop == 0.01 && sp.burst_len == 256 && sp.burst_at == 5000);
    assert_string_equal(sp.stuck_gyro, "X");
    assert_true(sp.stuck_at == 10 && sp.stuck_len == 5 && sp.errframes == 3);
    assert_true(fault_active(&sp));
    const char *bad[] = {"drop=2",   "drop=-0.1",   "drop=nan",     "burst=0@5",
                         "burst=5",  "stuck=X@0+5", "stuck=@1+2",   "stuck=X@1+0",
                         "nosuch=1", "dup",         "errframes=-1", "foreign=0.5x"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        struct fault_spec z = {0};
        assert_int_equal(fault_parse(bad[i], &z, err, sizeof err), -EINVAL);
        assert_non_null(strstr(err, "--fault"));
    }
    struct fault_spec none = {0};
    assert_false(fault_active(&none));
}

static void test_fault_none_passes_frames(void **state)
{
    struct fault_counts c;
    (void)state;
    size_t n = run("drop=0", 1, out_a, &c);
    assert_int_equal(n, READS);
    for (uint64_t k = 0; k < READS; k++) {
        struct simrun_frame e = mk(k);
        assert_memory_equal(out_a[k].data, e.data, FRAME_DLC);
    }
}

static void test_fault_drop_seeded(void **state)
{
    struct fault_counts c, c2;
    (void)state;
    size_t n = run("drop=0.05", 7, out_a, &c);
    size_t n2 = run("drop=0.05", 7, out_b, &c2);
    assert_int_equal(n + c.dropped, READS);
    /* binomial(2000, 0.05): mean 100, sd 9.7; 0 or 200 would be > 10 sd off */
    assert_in_range(c.dropped, 1, 199);
    assert_int_equal(n2, n);
    assert_memory_equal(out_a, out_b, n * sizeof out_a[0]);
    run("drop=0.05", 8, out_b, &c2);
    assert_int_not_equal(c2.dropped, 0);
    assert_true(c2.dropped != c.dropped || memcmp(out_a, out_b, n * sizeof out_a[0]) != 0);
}

static void test_fault_burst(void **state)
{
    struct fault_counts c;
    (void)state;
    size_t n = run("burst=256@100", 1, out_a, &c);
    assert_int_equal(c.burst, 256);
    assert_int_equal(n, READS - 256);
    assert_int_equal(out_a[99].data[6], 99);
    assert_int_equal(out_a[100].data[6], (uint8_t)(356)); /* the counter alone sees nothing */
}

static void test_fault_dup_and_corrupt(void **state)
{
    struct fault_counts c;
    struct frame_raw f;
    (void)state;
    size_t n = run("dup=0.02", 3, out_a, &c);
    assert_int_equal(n, READS + c.duplicated);
    assert_true(c.duplicated > 0);
    size_t twice = 0;
    for (size_t i = 1; i < n; i++)
        twice += memcmp(&out_a[i], &out_a[i - 1], sizeof out_a[i]) == 0;
    assert_int_equal(twice, c.duplicated);

    n = run("corrupt=0.02", 3, out_a, &c);
    assert_int_equal(n, READS);
    assert_true(c.corrupted > 0);
    size_t bad = 0;
    for (size_t i = 0; i < n; i++)
        bad += frame_raw_decode(GX, out_a[i].data, FRAME_DLC, &f) == -EBADMSG;
    assert_int_equal(bad, c.corrupted);
}

static void test_fault_reorder_adjacent_swap(void **state)
{
    struct fault_counts c;
    (void)state;
    size_t n = run("reorder=0.05", 5, out_a, &c);
    assert_int_equal(n, READS);
    assert_true(c.reordered > 0);
    size_t swaps = 0;
    for (size_t i = 1; i < n; i++) {
        uint8_t a = out_a[i - 1].data[6], b = out_a[i].data[6];
        if ((uint8_t)(a - b) == 1) /* b comes one step late */
            swaps++;
        else
            assert_in_range((uint8_t)(b - a), 1, 3); /* 2 over a held one, 3 after a late one */
    }
    /* one held at the last read goes out by fault_flush(), with nothing to swap with */
    assert_true(swaps == c.reordered || swaps + 1 == c.reordered);
    assert_int_equal(out_a[n - 1].data[6], (uint8_t)(READS - 1));
}

static void test_fault_stuck(void **state)
{
    struct fault_counts c;
    struct frame_raw f;
    (void)state;
    size_t n = run("stuck=X@10+5", 1, out_a, &c);
    assert_int_equal(n, READS);
    assert_int_equal(c.stuck, 5);
    for (size_t k = 10; k < 15; k++) {
        assert_int_equal(frame_raw_decode(GX, out_a[k].data, FRAME_DLC, &f), 0);
        assert_int_equal(f.seq, 9);
        assert_int_equal(f.gyro_out & FRAME_WORD_ND, 0);
        assert_int_equal(frame_gyro_counts(f.gyro_out), 9);
    }
    assert_int_equal(frame_raw_decode(GX, out_a[15].data, FRAME_DLC, &f), 0);
    assert_int_equal(f.seq, 15);
}

static void test_fault_errframes_and_foreign(void **state)
{
    struct fault_counts c;
    (void)state;
    size_t n = run("errframes=3,foreign=0.01", 2, out_a, &c);
    assert_int_equal(c.error_frames, 3);
    assert_int_equal(n, READS + 3 + c.foreign);
    assert_true(c.foreign > 0);
    size_t err = 0, foreign = 0;
    for (size_t i = 0; i < n; i++) {
        err += (out_a[i].id & CAN_ERR_FLAG) != 0;
        foreign += out_a[i].id == CAN_SFF_MASK; /* 0x7FF: the highest free id */
    }
    assert_int_equal(err, 3);
    assert_int_equal(foreign, c.foreign);
}

static void test_fault_apply_in_order(void **state)
{
    struct fault_spec sp = {.drop = 0.5};
    struct simrun_frame in = mk(0), out[FAULT_OUT_MAX(1)];
    size_t n;
    (void)state;
    struct fault *f = fault_create(&sp, 1, 10, ids, 2);
    assert_int_equal(fault_apply(f, 1, &in, 1, out, &n), -EINVAL);
    fault_destroy(f);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fault_parse),
        cmocka_unit_test(test_fault_none_passes_frames),
        cmocka_unit_test(test_fault_drop_seeded),
        cmocka_unit_test(test_fault_burst),
        cmocka_unit_test(test_fault_dup_and_corrupt),
        cmocka_unit_test(test_fault_reorder_adjacent_swap),
        cmocka_unit_test(test_fault_stuck),
        cmocka_unit_test(test_fault_errframes_and_foreign),
        cmocka_unit_test(test_fault_apply_in_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

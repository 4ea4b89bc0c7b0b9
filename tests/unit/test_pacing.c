/*
 * test_pacing.c - the lateness histogram and percentiles of sim/pacing.c (no clock
 * assertions: timings belong in make bench).
 */
#include "testutil.h"

#include <math.h>

#include "sim/pacing.h"

static void test_pacing_empty_is_nan(void **state)
{
    struct pacing p;
    (void)state;
    pacing_init(&p, 0.01);
    assert_true(isnan(pacing_percentile(&p, 0.5)));
    assert_true(isnan(pacing_percentile(&p, 1.0)));
}

static void test_pacing_percentiles_bound_the_data(void **state)
{
    struct pacing p;
    (void)state;
    pacing_init(&p, 0.01);
    /* 1000 deadlines: 990 at 10 us, 9 at 2 ms, 1 at 50 ms. */
    for (int i = 0; i < 990; i++)
        pacing_record(&p, 10e-6);
    for (int i = 0; i < 9; i++)
        pacing_record(&p, 2e-3);
    pacing_record(&p, 50e-3);
    assert_int_equal(p.count, 1000);
    assert_int_equal(p.late_1ms, 10);
    /* A percentile is the upper edge of its bin: >= the value, at most 2^(1/8) above. */
    double p50 = pacing_percentile(&p, 0.5), p999 = pacing_percentile(&p, 0.999);
    assert_true(p50 >= 10e-6 && p50 <= 10e-6 * exp2(0.125) * (1 + 1e-12));
    assert_true(p999 >= 2e-3 && p999 <= 2e-3 * exp2(0.125) * (1 + 1e-12));
    assert_rel(pacing_percentile(&p, 1.0), 50e-3, 1e-15);
    assert_rel(p.max_s, 50e-3, 1e-15);
}

static void test_pacing_early_and_tiny_go_to_first_bin(void **state)
{
    struct pacing p;
    (void)state;
    pacing_init(&p, 0.01);
    pacing_record(&p, -1.0);
    pacing_record(&p, 0.0);
    pacing_record(&p, 1e-9);
    pacing_record(&p, NAN);
    assert_int_equal(p.bin[0], 4);
    assert_true(pacing_percentile(&p, 0.99) <= 1e-6);
}

static void test_pacing_huge_lateness_is_clamped(void **state)
{
    struct pacing p;
    (void)state;
    pacing_init(&p, 0.01);
    pacing_record(&p, 1e9);
    assert_int_equal(p.bin[PACING_BINS - 1], 1);
    assert_rel(pacing_percentile(&p, 0.5), 1e9, 1e-15);
}

static void test_pacing_wait_past_deadline_returns(void **state)
{
    struct pacing p;
    (void)state;
    pacing_init(&p, 1e-6);
    /* Deadlines 0..99 of a 1 us period are (nearly) all in the past: no sleep, 100 records. */
    for (uint64_t k = 0; k < 100; k++)
        assert_int_equal(pacing_wait(&p, k), 0);
    assert_int_equal(p.count, 100);
    assert_true(pacing_percentile(&p, 1.0) >= 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pacing_empty_is_nan),
        cmocka_unit_test(test_pacing_percentiles_bound_the_data),
        cmocka_unit_test(test_pacing_early_and_tiny_go_to_first_bin),
        cmocka_unit_test(test_pacing_huge_lateness_is_clamped),
        cmocka_unit_test(test_pacing_wait_past_deadline_returns),
    };
    return cmocka_run_group_tests_name("pacing", tests, NULL, NULL);
}

/*
 * test_calib.c - the binomial acceptance of interval coverage (bench/calib.c): k_min
 * and k_max against a binomial sum computed here from lgamma (the oracle), the values
 * calib.h states (n = 50: k_min 42, k_max 50 = none), Clopper-Pearson bounds in closed form at
 * x = 0 and x = n, and calib_check() on stats just inside and just outside each limit.
 */
#include "testutil.h"

#include "bench/calib.h"

#include <gsl/gsl_errno.h>
#include <math.h>

/* P(X < k), X ~ Bin(n, p), summed term by term in long double. */
static double oracle_below(unsigned k, unsigned n, double p)
{
    long double s = 0.0L;
    for (unsigned i = 0; i < k && i <= n; i++)
        s += expl(lgammal(n + 1.0L) - lgammal(i + 1.0L) - lgammal(n - i + 1.0L) + i * logl(p) +
                  (n - i) * log1pl(-p));
    return (double)s;
}

static void test_calib_k_min_oracle(void **state)
{
    (void)state;
    static const unsigned ns[] = {20, 50, 100, 200, 1000};
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++) {
        unsigned n = ns[i], k = calib_k_min(n, 0.95, 0.001);
        assert_true(oracle_below(k, n, 0.95) < 0.001);
        assert_true(oracle_below(k + 1, n, 0.95) >= 0.001);
    }
    assert_int_equal(calib_k_min(50, 0.95, 0.001), 42); /* calib.h says so */
}

static void test_calib_k_max_oracle(void **state)
{
    (void)state;
    assert_int_equal(calib_k_max(50, 0.95, 0.001), 50); /* P(X = 50) = 0.077: none */
    assert_rel(1.0 - oracle_below(50, 50, 0.95), pow(0.95, 50), 1e-12);
    unsigned n = 2000, k = calib_k_max(n, 0.95, 0.001);
    assert_true(k <= n);
    assert_true(1.0 - oracle_below(k + 1, n, 0.95) < 0.001); /* P(X > k) */
    assert_true(1.0 - oracle_below(k, n, 0.95) >= 0.001);    /* P(X > k - 1) */
}

static void test_calib_range_central(void **state)
{
    (void)state;
    unsigned lo, hi;
    calib_range(200, 0.95, 0.95, &lo, &hi);
    assert_true(oracle_below(lo, 200, 0.95) <= 0.025);
    assert_true(oracle_below(lo + 1, 200, 0.95) > 0.025);
    assert_true(1.0 - oracle_below(hi + 1, 200, 0.95) <= 0.025);
    assert_true(1.0 - oracle_below(hi, 200, 0.95) > 0.025);
    assert_true(lo < 190 && hi > 190);
}

static void test_calib_clopper_pearson_closed_form(void **state)
{
    (void)state;
    double lo, hi;
    calib_clopper_pearson(0, 10, 0.95, &lo, &hi);
    assert_abs(lo, 0.0, 0.0);
    assert_rel(hi, 1.0 - pow(0.025, 0.1), 1e-9);
    calib_clopper_pearson(50, 50, 0.95, &lo, &hi);
    assert_rel(lo, pow(0.025, 1.0 / 50.0), 1e-9);
    assert_abs(hi, 1.0, 0.0);
}

static void test_calib_check_limits(void **state)
{
    (void)state;
    struct tradeoff_stat s = {.runs = 50, .covered = 42, .bias_rel = 0.0, .se_rel = 0.01};
    assert_true(calib_check(&s));
    s.covered = 41;
    assert_false(calib_check(&s));
    s.covered = 50;
    s.bias_rel = 0.0329;
    assert_true(calib_check(&s));
    s.bias_rel = -0.0330;
    assert_false(calib_check(&s));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_calib_k_min_oracle),
        cmocka_unit_test(test_calib_k_max_oracle),
        cmocka_unit_test(test_calib_range_central),
        cmocka_unit_test(test_calib_clopper_pearson_closed_form),
        cmocka_unit_test(test_calib_check_limits),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests_name("calib", tests, NULL, NULL);
}

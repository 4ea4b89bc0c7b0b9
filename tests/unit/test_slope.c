/*
 * test_slope.c - the slope-line estimates (analysis/slope.c): exact single-term curves
 * (N, B, Q, R exact; K with its discrete correction), a well-separated N + K curve, the
 * "reads high" bias where terms overlap, terms not found, skipped points, order, errors.
 */
#include "testutil.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "analysis/avar.h"
#include "analysis/model.h"
#include "analysis/slope.h"
#include "core/terms.h"

#define MAXPTS 64
#define BIT(t) TERM_BIT(TERM_##t)

static const double tau0 = 1.0 / 256.0;
static const uint64_t n_samples = UINT64_C(1) << 22;

/* The coefficient set of test_fit.c: each term dominates a stretch of m = 1..2^20. */
static const double coef0[TERM_COUNT] = {
    [TERM_N] = 0.05, [TERM_K] = 1e-3, [TERM_B] = 0.003, [TERM_R] = 3e-5, [TERM_Q] = 0.006,
};

/* Octave grid m = 1..2^log2_max, exact model AVAR. */
static size_t make_curve(const double *coef, unsigned mask, unsigned log2_max,
                         struct avar_point *pts)
{
    size_t k = 0;
    for (unsigned e = 0; e <= log2_max; e++, k++) {
        uint64_t m = UINT64_C(1) << e;
        pts[k] = (struct avar_point){m, (double)m * tau0, n_samples - 2 * m + 1,
                                     model_avar(coef, mask, m, tau0)};
    }
    return k;
}

/* N, B, R, Q alone: their discrete AVARs are exact power laws, so the line is exact and
 * no other term is found (every other target slope is >= 0.5 away). */
static void test_slope_single_exact(void **state)
{
    (void)state;
    const enum term ts[] = {TERM_N, TERM_B, TERM_R, TERM_Q};
    for (size_t k = 0; k < sizeof ts / sizeof ts[0]; k++) {
        struct avar_point pts[MAXPTS];
        size_t n = make_curve(coef0, TERM_BIT(ts[k]), 20, pts);
        double c[TERM_COUNT];
        unsigned found = 0;
        assert_int_equal(slope_estimate(pts, n, TERM_IEEE, c, &found), 0);
        assert_int_equal(found, TERM_BIT(ts[k]));
        for (int t = 0; t < TERM_COUNT; t++)
            assert_rel(c[t], t == (int)ts[k] ? coef0[t] : 0.0, 1e-9);
    }
}

/* K alone on the exact discrete basis (2m^2 + 1) tau0/(6m): adev^2 = K^2 (tau/3)
 * (1 + 1/(2 m^2)), its slope rises to +1/2 from below, so the longest tau is chosen and
 * the line at 3 s reads K sqrt(1 + 1/(2 m^2)): 1 + 9.8e-4 for m = 16, 1 + 2.3e-13 for
 * m = 2^20. The tolerance is that correction, 1/(4 m^2) to first order, plus 1e-12 of
 * rounding. */
static void test_slope_k_discrete(void **state)
{
    (void)state;
    const unsigned log2_max[] = {4, 8, 20};
    for (size_t k = 0; k < sizeof log2_max / sizeof log2_max[0]; k++) {
        struct avar_point pts[MAXPTS];
        size_t n = make_curve(coef0, BIT(K), log2_max[k], pts);
        double c[TERM_COUNT], m = (double)pts[n - 1].m;
        unsigned found = 0;
        assert_int_equal(slope_estimate(pts, n, TERM_IEEE, c, &found), 0);
        assert_int_equal(found, BIT(K));
        double want = coef0[TERM_K] * sqrt(1.0 + 1.0 / (2.0 * m * m));
        assert_rel(c[TERM_K], want, 1e-9);
        assert_true(c[TERM_K] >= coef0[TERM_K]);
        assert_rel(c[TERM_K], coef0[TERM_K], 1.0 / (4.0 * m * m) + 1e-12);
    }
}

/* N + K far apart (crossover sqrt(3) N/K = 87 s, grid 3.9 ms..4096 s): N within 1 %
 * (in fact ~1e-9: the m = 1 point is white to 1e-9); K reads high, within a few %. */
static void test_slope_two_terms(void **state)
{
    (void)state;
    struct avar_point pts[MAXPTS];
    size_t n = make_curve(coef0, BIT(N) | BIT(K), 20, pts);
    double c[TERM_COUNT];
    unsigned found = 0;
    assert_int_equal(slope_estimate(pts, n, BIT(N) | BIT(K), c, &found), 0);
    assert_int_equal(found, BIT(N) | BIT(K));
    print_message("N+K: N/N0 = %.9f, K/K0 = %.6f\n", c[TERM_N] / coef0[TERM_N],
                  c[TERM_K] / coef0[TERM_K]);
    assert_rel(c[TERM_N], coef0[TERM_N], 0.01);
    assert_true(c[TERM_N] >= coef0[TERM_N] && c[TERM_K] >= coef0[TERM_K]);
    assert_rel(c[TERM_K], coef0[TERM_K], 0.05);
}

/* Overlapping terms: the line goes through the whole curve, so every estimate reads high
 * on a noiseless curve; B on the N/K crossover reads much higher (its floor is 7 % of the
 * AVAR there). */
static void test_slope_overlap_reads_high(void **state)
{
    (void)state;
    struct avar_point pts[MAXPTS];
    size_t n = make_curve(coef0, TERM_IEEE, 20, pts);
    double c[TERM_COUNT];
    unsigned found = 0;
    assert_int_equal(slope_estimate(pts, n, TERM_IEEE, c, &found), 0);
    for (int t = 0; t < TERM_COUNT; t++) {
        print_message("all five: %s found %d, estimate/truth %.4f\n", term_name((enum term)t),
                      (found & TERM_BIT(t)) != 0, c[t] / coef0[t]);
        if (found & TERM_BIT(t))
            assert_true(c[t] >= coef0[t] * (1.0 - 1e-12));
    }
    assert_true(found & BIT(B));
    assert_true(c[TERM_B] > 2.0 * coef0[TERM_B]);
}

/* A slope that does not occur: coefficient 0, not found, return 0. */
static void test_slope_not_found(void **state)
{
    (void)state;
    struct avar_point pts[MAXPTS];
    double c[TERM_COUNT];
    unsigned found = 123;
    size_t n = make_curve(coef0, BIT(N), 20, pts);
    assert_int_equal(slope_estimate(pts, n, BIT(K) | BIT(R) | BIT(Q), c, &found), 0);
    assert_int_equal(found, 0);
    for (int t = 0; t < TERM_COUNT; t++)
        assert_true(c[t] == 0.0);
    /* Q alone: slope -1, N's window [-0.75, -0.25] is missed */
    n = make_curve(coef0, BIT(Q), 20, pts);
    assert_int_equal(slope_estimate(pts, n, BIT(N) | BIT(Q), c, NULL), 0);
    assert_true(c[TERM_N] == 0.0);
    assert_rel(c[TERM_Q], coef0[TERM_Q], 1e-9);
}

/* Unusable points are skipped, the order does not matter, duplicates of a tau are
 * collapsed. */
static void test_slope_skipped_and_order(void **state)
{
    (void)state;
    struct avar_point pts[MAXPTS], odd[MAXPTS + 4];
    size_t n = make_curve(coef0, TERM_IEEE, 20, pts);
    double c0[TERM_COUNT], c[TERM_COUNT];
    unsigned f0 = 0, f = 0;
    assert_int_equal(slope_estimate(pts, n, TERM_IEEE, c0, &f0), 0);
    for (size_t i = 0; i < n; i++)
        odd[i] = pts[n - 1 - i];
    odd[n] = (struct avar_point){3, 3 * tau0, 0, 1.0};       /* no cluster */
    odd[n + 1] = (struct avar_point){5, 5 * tau0, 100, NAN}; /* NaN */
    odd[n + 2] = (struct avar_point){6, 6 * tau0, 100, 0.0}; /* zero */
    odd[n + 3] = pts[7];                                     /* duplicate */
    assert_int_equal(slope_estimate(odd, n + 4, TERM_IEEE, c, &f), 0);
    assert_int_equal(f, f0);
    for (int t = 0; t < TERM_COUNT; t++)
        assert_true(c[t] == c0[t]);
}

static void test_slope_errors(void **state)
{
    (void)state;
    struct avar_point pts[MAXPTS];
    size_t n = make_curve(coef0, BIT(N), 20, pts);
    double c[TERM_COUNT];
    unsigned found;
    assert_int_equal(slope_estimate(NULL, n, BIT(N), c, &found), -EINVAL);
    assert_int_equal(slope_estimate(pts, n, BIT(N), NULL, &found), -EINVAL);
    assert_int_equal(slope_estimate(pts, n, 0, c, &found), -EINVAL);
    assert_int_equal(slope_estimate(pts, n, TERM_ALL + 1u, c, &found), -EINVAL);
    assert_int_equal(slope_estimate(NULL, 0, BIT(N), c, &found), -EDOM);
    assert_int_equal(slope_estimate(pts, 2, BIT(N), c, &found), -EDOM);
    /* 3 points of which one has no cluster and one is NaN */
    pts[1].clusters = 0;
    pts[2].avar = NAN;
    assert_int_equal(slope_estimate(pts, 4, BIT(N), c, &found), -EDOM);
    assert_int_equal(slope_estimate(pts, 5, BIT(N), c, &found), 0);
    assert_int_equal(found, BIT(N));
    assert_rel(c[TERM_N], coef0[TERM_N], 1e-9);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_slope_single_exact), cmocka_unit_test(test_slope_k_discrete),
        cmocka_unit_test(test_slope_two_terms),    cmocka_unit_test(test_slope_overlap_reads_high),
        cmocka_unit_test(test_slope_not_found),    cmocka_unit_test(test_slope_skipped_and_order),
        cmocka_unit_test(test_slope_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * test_ramp.c - the sawtooth of a rounded rate ramp (analysis/ramp.c) and --fit auto on
 * such a record (analysis/autofit.c): the line and the recognition (a rounded ramp, a
 * dithered one, not a random walk), the excess exact on the estimator and equal to the
 * closed form lsb R tau / 3 below half the period (m >= 4), and --fit auto keeping no K on a
 * rounded ramp (before the sawtooth was modelled it kept K = sqrt(lsb R) in 50/50 runs of
 * the calibration map's R cells, docs/calibration-map.md).
 */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "analysis/analyze.h"
#include "analysis/avar.h"
#include "analysis/ramp.h"
#include "sim/adis.h"
#include "sim/noise.h"
#include "core/terms.h"

#define TAU0 (1.0 / 256.0)
#define LSB  0.07326
#define SAT  4368

/* n counts of bias + R tau0 i (+ white N, + K: noise.h generators, seed 5), rounded. */
static int16_t *ramp_record(double r, double bias, double n_w, double k, size_t n)
{
    struct noise_params np = {.tau0_s = TAU0,
                              .record_samples = n,
                              .terms = TERM_BIT(TERM_R) | (n_w > 0 ? TERM_BIT(TERM_N) : 0u) |
                                       (k > 0 ? TERM_BIT(TERM_K) : 0u),
                              .has_bias = true,
                              .bias_dps = bias};
    np.coef[TERM_R] = r, np.coef[TERM_N] = n_w, np.coef[TERM_K] = k;
    struct noise *g = noise_create(&np, 5, 0);
    double *rate = malloc(n * sizeof *rate);
    int16_t *c = malloc(n * sizeof *c);
    assert_non_null(g);
    assert_non_null(rate);
    assert_non_null(c);
    noise_fill(g, rate, n);
    for (size_t i = 0; i < n; i++) {
        int over;
        c[i] = (int16_t)adis_quantize(rate[i], LSB, SAT, &over);
    }
    noise_destroy(g);
    free(rate);
    return c;
}

static void test_ramp_fit_recognises(void **state)
{
    (void)state;
    const size_t n = 30720;
    struct ramp_line l;
    int16_t *c = ramp_record(0.01, 0.3, 0.0, 0.0, n);
    assert_int_equal(ramp_fit(c, n, &l), 0);
    assert_true(l.rounded);
    assert_rel(l.slope, 0.01 * TAU0 / LSB, 1e-3);
    assert_true(l.dither < 0.05);
    free(c);
    /* white of 0.3 LSB per sample beyond the rounding: a dithered ramp, s measured */
    c = ramp_record(0.01, 0.3, 0.3 * LSB * sqrt(TAU0), 0.0, n);
    assert_int_equal(ramp_fit(c, n, &l), 0);
    assert_true(l.rounded);
    assert_rel(l.dither, 0.3, 0.05);
    free(c);
    /* quick X's K (0.1): a random walk about its line, not a ramp */
    c = ramp_record(0.01, 0.3, 0.0, 0.1, n);
    assert_int_equal(ramp_fit(c, n, &l), 0);
    assert_false(l.rounded);
    free(c);
    assert_int_equal(ramp_fit(NULL, n, &l), -EINVAL);
}

/* The excess plus the ramp's own AVAR is the staircase's AVAR on the record's estimator
 * (the record is the line rounded: exact up to the few samples where the fitted line and
 * the true one round differently); below half the period it is lsb R tau / 3 - R^2 tau^2/2. */
static void test_ramp_excess_is_the_staircase(void **state)
{
    (void)state;
    const size_t n = 30720;
    const double r = 0.01;
    const uint64_t m[] = {1, 4, 16, 64, 256, 1024, 4096};
    const size_t nm = sizeof m / sizeof m[0];
    struct avar_point a[7];
    double S[7], *work = malloc(n * sizeof *work);
    struct ramp_line l;
    int16_t *c = ramp_record(r, 0.3, 0.0, 0.0, n);
    assert_non_null(work);
    assert_int_equal(ramp_fit(c, n, &l), 0);
    assert_int_equal(ramp_excess(&l, NULL, n, LSB, TAU0, AVAR_OVERLAPPING, m, nm, work, S), 0);
    assert_int_equal(avar_counts(c, n, LSB, TAU0, AVAR_OVERLAPPING, m, nm, a), 0);
    for (size_t j = 0; j < nm; j++) {
        double tau = (double)m[j] * TAU0, ramp = r * r * tau * tau / 2.0;
        assert_rel(S[j] + ramp, a[j].avar, 0.02);
        /* well below half the period (7.3 s); m >= 4: the continuous-time form (at m = 1
         * the discrete a (1 - a) lsb^2 / 2) */
        if (m[j] >= 4 && 2.0 * tau < LSB / r / 2.0)
            assert_rel(S[j], LSB * r * tau / 3.0 - ramp, 0.05);
    }
    l.rounded = 0; /* not a ramp: no excess */
    assert_int_equal(ramp_excess(&l, NULL, n, LSB, TAU0, AVAR_OVERLAPPING, m, nm, work, S), 0);
    for (size_t j = 0; j < nm; j++)
        assert_true(S[j] == 0.0);
    free(work);
    free(c);
}

/* --fit auto on the map's R cells' records (R alone, 120 s; 1 deg/s^2 over 30 s): K and
 * the other candidates dropped, R kept and its estimate the ramp's slope. The old code
 * kept K (= sqrt(lsb R), the sawtooth's K-shaped AVAR) on every such record. */
static void test_ramp_auto_rounded_ramp_keeps_no_k(void **state)
{
    (void)state;
    static struct analyze_result res;
    const struct {
        double r, bias;
        size_t n;
    } cs[] = {{0.01, 0.0, 30720}, {0.01, 0.41, 30720}, {1.0, 0.0, 7680}};
    for (size_t i = 0; i < sizeof cs / sizeof cs[0]; i++) {
        int16_t *c = ramp_record(cs[i].r, cs[i].bias, 0.0, 0.0, cs[i].n);
        struct analyze_options o = {.mask = TERM_IEEE,
                                    .fit = ANALYZE_FIT_AUTO,
                                    .grid = AVAR_GRID_OCTAVE,
                                    .est = AVAR_OVERLAPPING,
                                    .confidence = 0.95,
                                    .bootstrap = 20,
                                    .seed = 3,
                                    .sat_counts = SAT};
        assert_int_equal(analyze_gyro(c, cs[i].n, LSB, TAU0, &o, NULL, &res), 0);
        assert_true(res.mask & TERM_BIT(TERM_R));
        assert_false((res.mask & ~res.floor_mask) & TERM_BIT(TERM_K));
        assert_true(res.dropped_mask & TERM_BIT(TERM_K));
        assert_rel(res.fit.coef[TERM_R], cs[i].r, 0.01);
        free(c);
    }
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ramp_fit_recognises),
        cmocka_unit_test(test_ramp_excess_is_the_staircase),
        cmocka_unit_test(test_ramp_auto_rounded_ramp_keeps_no_k),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * test_stationarity.c - the stationarity checks (analysis/stationarity.c): exact mean and
 * slope of known patterns, lost samples excluded, the moving-average curve, the Kolmogorov
 * distribution against known values, ties in the KS statistic, a constant record, argument
 * errors, and seeded statistics: the white-noise false-alarm rate, steps, ramps and random
 * walks flagged, and the coverage of the mean and slope intervals.
 *
 * Seeded records mimic the quick scene's gyro: tau0 = 1/256 s, LSB 0.07326 deg/s, white
 * rate noise N = 0.05 deg/sqrt(s) (per-sample sigma 0.8 deg/s = 10.9 counts), n = 4096
 * (16 s), rounded to counts like the device.
 */
#include "testutil.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "analysis/avar.h"
#include "analysis/stationarity.h"

#define TAU0  (1.0 / 256.0)
#define LSB   0.07326
#define N_ARW 0.05 /* deg/sqrt(s) */
#define NREC  4096
#define SEEDS 200

/* One synthetic gyro: constant bias, ramp R, a step at the middle, walk K, white N. */
struct gyro {
    double bias, ramp, step, k, n;
};

static void make_record(gsl_rng *rng, const struct gyro *g, int16_t *c, size_t n)
{
    double walk = 0.0, sw = g->n / sqrt(TAU0), sk = g->k * sqrt(TAU0);
    for (size_t i = 0; i < n; i++) {
        walk += sk > 0.0 ? gsl_ran_gaussian_ziggurat(rng, sk) : 0.0;
        double y = g->bias + g->ramp * (double)i * TAU0 + (2 * i >= n ? g->step : 0.0) + walk;
        y += sw > 0.0 ? gsl_ran_gaussian_ziggurat(rng, sw) : 0.0;
        double v = nearbyint(y / LSB);
        c[i] = (int16_t)(v > 32767.0 ? 32767.0 : v < -32767.0 ? -32767.0 : v);
    }
}

/* Run @seeds seeded records of @g; count flags and interval coverage of the truth. */
struct tally {
    unsigned flagged, mean_cover, slope_cover, ramp_found, slope_significant;
};

static struct tally run_seeds(const struct gyro *g, unsigned seeds, unsigned long seed0)
{
    int16_t *c = malloc(NREC * sizeof *c);
    struct stationarity_result *r = malloc(sizeof *r);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    assert_non_null(c);
    assert_non_null(r);
    assert_non_null(rng);
    /* the expected mean over the record: the walk has expectation 0 */
    double truth = g->bias + g->ramp * (double)(NREC - 1) * TAU0 / 2.0 + g->step / 2.0;
    struct tally t = {0};
    for (unsigned s = 0; s < seeds; s++) {
        gsl_rng_set(rng, seed0 + s);
        make_record(rng, g, c, NREC);
        assert_int_equal(stationarity_analyze(c, NREC, LSB, TAU0, NULL, r), 0);
        t.flagged += !r->stationary;
        t.mean_cover += r->mean_lo_dps <= truth && truth <= r->mean_hi_dps;
        t.slope_cover += r->slope_lo_dps2 <= g->ramp && g->ramp <= r->slope_hi_dps2;
        t.ramp_found += r->noise_ramp;
        t.slope_significant += r->slope_lo_dps2 > 0.0 || r->slope_hi_dps2 < 0.0;
    }
    gsl_rng_free(rng);
    free(r);
    free(c);
    return t;
}

static struct stationarity_result *analyze_ok(const int16_t *c, size_t n, double lsb, double tau0,
                                              const struct stationarity_options *o)
{
    struct stationarity_result *r = malloc(sizeof *r);
    assert_non_null(r);
    assert_int_equal(stationarity_analyze(c, n, lsb, tau0, o, r), 0);
    return r;
}

/* Every moving-average point against a direct sum; returns the number of NaN points. */
static size_t check_curve(const int16_t *c, size_t n, size_t w, double lsb, double tau0,
                          const struct stationarity_result *r)
{
    size_t pts = n - w + 1 < STATIONARITY_CURVE_MAX ? n - w + 1 : STATIONARITY_CURVE_MAX;
    size_t nans = 0;
    assert_int_equal(r->curve_len, pts);
    for (size_t k = 0; k < pts; k++) {
        size_t s = pts == 1 ? 0 : k * (n - w) / (pts - 1), cnt = 0;
        int64_t sum = 0;
        for (size_t i = s; i < s + w; i++) {
            if (c[i] != AVAR_MISSING) {
                sum += c[i];
                cnt++;
            }
        }
        assert_rel(r->curve_t_s[k], ((double)s + 0.5 * (double)(w - 1)) * tau0, 1e-15);
        if (cnt == 0) {
            assert_true(isnan(r->curve_dps[k]));
            nans++;
        } else {
            assert_rel(r->curve_dps[k], (double)sum / (double)cnt * lsb, 1e-14);
        }
    }
    return nans;
}

/* The period-8 pattern 0..7 (mean 3.5 counts), exact mean, segment means and defaults. */
static void test_stationarity_mean_exact(void **state)
{
    (void)state;
    const size_t n = 8000;
    int16_t *c = malloc(n * sizeof *c);
    assert_non_null(c);
    for (size_t i = 0; i < n; i++)
        c[i] = (int16_t)(i % 8);
    struct stationarity_result *r = analyze_ok(c, n, LSB, TAU0, NULL);
    assert_true(r->mean_dps == 3.5 * LSB);
    assert_int_equal(r->n_valid, n);
    assert_int_equal(r->n_missing, 0);
    assert_int_equal(r->segments, STATIONARITY_DEFAULT_SEGMENTS);
    assert_int_equal(r->window, n / 100);
    assert_true(r->confidence == 0.95 && r->alpha == 0.01);
    assert_rel(r->alpha_pair, 0.01 / 3.0, 1e-15);
    for (unsigned s = 0; s < r->segments; s++) {
        assert_int_equal(r->seg[s].start, s * 2000);
        assert_int_equal(r->seg[s].len, 2000);
        assert_true(r->seg[s].mean_dps == 3.5 * LSB);
    }
    for (unsigned s = 0; s + 1 < r->segments; s++)
        assert_true(r->pair[s].d == 0.0 && r->pair[s].p == 1.0); /* identical histograms */
    assert_true(r->stationary);
    assert_true(r->mean_lo_dps < r->mean_dps && r->mean_dps < r->mean_hi_dps);
    free(r);
    free(c);
}

/* AVAR_MISSING is excluded everywhere: a huge value in the same places would change all. */
static void test_stationarity_missing_excluded(void **state)
{
    (void)state;
    const size_t n = 6000;
    int16_t *c = malloc(n * sizeof *c);
    assert_non_null(c);
    int64_t sum = 0;
    size_t valid = 0;
    for (size_t i = 0; i < n; i++) {
        bool lost = i % 7 == 3 || (i >= 1000 && i < 1100);
        c[i] = lost ? AVAR_MISSING : (int16_t)((i * 37) % 11) - 5;
        if (!lost) {
            sum += c[i];
            valid++;
        }
    }
    struct stationarity_result *r = analyze_ok(c, n, LSB, TAU0, NULL);
    assert_int_equal(r->n_valid, valid);
    assert_int_equal(r->n_missing, n - valid);
    assert_true(r->mean_dps == (double)((long double)sum / (long double)valid) * LSB);
    size_t seg_valid = 0;
    for (unsigned s = 0; s < r->segments; s++)
        seg_valid += r->seg[s].valid;
    assert_int_equal(seg_valid, valid);
    assert_true(isfinite(r->mean_se_dps) && isfinite(r->slope_se_dps2));
    /* the moving average against a slow oracle; windows inside [1000, 1100) are empty */
    struct stationarity_options o = {.window = 50};
    struct stationarity_result *w = analyze_ok(c, n, LSB, TAU0, &o);
    assert_true(check_curve(c, n, 50, LSB, TAU0, w) > 0);
    free(w);
    free(r);
    free(c);
}

/* A noise-free ramp of counts, with lost samples: the slope and intercept are exact. */
static void test_stationarity_ramp_exact_slope(void **state)
{
    (void)state;
    const size_t n = 3000;
    const double lsb = 0.01, tau0 = 0.02; /* 2 counts per sample: 1 deg/s^2 */
    int16_t *c = malloc(n * sizeof *c);
    assert_non_null(c);
    for (size_t i = 0; i < n; i++)
        c[i] = i % 13 == 5 ? AVAR_MISSING : (int16_t)(2 * (int)i - 3000);
    struct stationarity_result *r = analyze_ok(c, n, lsb, tau0, NULL);
    assert_rel(r->slope_dps2, 1.0, 1e-12);
    assert_rel(r->intercept_dps, -30.0, 1e-12);
    assert_true(r->noise_ramp);
    assert_true(r->slope_lo_dps2 <= 1.0 && 1.0 <= r->slope_hi_dps2);
    assert_true(r->slope_hi_dps2 - r->slope_lo_dps2 < 1e-6); /* no noise left */
    assert_false(r->stationary);
    for (unsigned s = 0; s + 1 < r->segments; s++)
        assert_true(r->pair[s].d == 1.0);
    assert_true(strncmp(r->reason, "segment ", 8) == 0); /* p ~ 1e-304, every pair */
    assert_non_null(strstr(r->reason, " < 0.00333"));
    free(r);
    free(c);
}

/* The moving average: every window at n - w + 1 <= 1000, decimated beyond; centre times. */
static void test_stationarity_moving_average(void **state)
{
    (void)state;
    const int16_t small[10] = {0, 2, 4, 6, 8, 10, 12, 14, 16, 18};
    struct stationarity_options o = {.segments = 2, .window = 3};
    struct stationarity_result *r = analyze_ok(small, 10, 0.5, 0.1, &o);
    assert_int_equal(r->curve_len, 8);
    for (size_t k = 0; k < 8; k++) {
        assert_rel(r->curve_t_s[k], ((double)k + 1.0) * 0.1, 1e-15);
        assert_rel(r->curve_dps[k], (double)(2 * k + 2) * 0.5, 1e-15);
    }
    free(r);
    /* n = 100000 ramp, default window 1000: 1000 points, starts 0 .. 99000 */
    const size_t n = 100000;
    int16_t *c = malloc(n * sizeof *c);
    assert_non_null(c);
    for (size_t i = 0; i < n; i++)
        c[i] = (int16_t)(i / 4);
    r = analyze_ok(c, n, 1.0, 1.0, NULL);
    assert_int_equal(r->window, 1000);
    assert_int_equal(r->curve_len, STATIONARITY_CURVE_MAX);
    assert_rel(r->curve_t_s[0], 499.5, 1e-15);
    assert_rel(r->curve_t_s[999], 99499.5, 1e-15);
    assert_rel(r->curve_dps[0], 124.5, 1e-15);     /* mean of i/4 over 0..999 */
    assert_rel(r->curve_dps[999], 24874.5, 1e-15); /* over 99000..99999 */
    free(r);
    free(c);
}

/* Q_KS against 2 sum (-1)^(k-1) exp(-2 k^2 lambda^2) summed to 200 terms (double). */
static void test_stationarity_ks_q_known(void **state)
{
    (void)state;
    assert_rel(stationarity_ks_q(0.5), 0.9639452436648751, 1e-12);
    assert_rel(stationarity_ks_q(1.0), 0.26999967167735456, 1e-12);
    assert_rel(stationarity_ks_q(1.36), 0.049485876755377876, 1e-12);
    assert_rel(stationarity_ks_q(2.0), 0.0006709252557796953, 1e-12);
    assert_rel(stationarity_ks_q(0.3), 0.9999906941986655, 1e-12);
    /* the two series agree across the switch at 1.18 */
    assert_rel(stationarity_ks_q(1.18 - 1e-12), stationarity_ks_q(1.18), 1e-10);
    assert_rel(stationarity_ks_q(1.18), 0.1234538094297657, 1e-12);
    assert_true(stationarity_ks_q(0.0) == 1.0 && stationarity_ks_q(-1.0) == 1.0);
    assert_true(stationarity_ks_q(1e-3) == 1.0);
    assert_true(stationarity_ks_q(30.0) == 0.0);
    assert_true(isnan(stationarity_ks_q(NAN)));
    double prev = 1.0;
    for (double l = 0.05; l < 4.0; l += 0.05) {
        double q = stationarity_ks_q(l);
        assert_true(q <= prev && q >= 0.0);
        prev = q;
    }
    /* Stephens: n1 = n2 = 50, ne = 25, lambda = (5 + 0.12 + 0.022) D */
    assert_rel(stationarity_ks_pvalue(0.2, 50, 50), stationarity_ks_q(5.142 * 0.2), 1e-14);
    assert_true(isnan(stationarity_ks_pvalue(0.5, 0, 4)));
    assert_true(isnan(stationarity_ks_pvalue(1.5, 4, 4)));
    assert_true(isnan(stationarity_ks_pvalue(-0.1, 4, 4)));
}

/* Ties: D is taken after each distinct value ({0,0,1,1} vs {1,1,2,2}: D = 1/2, not 1). */
static void test_stationarity_ks_ties(void **state)
{
    (void)state;
    const int16_t c[8] = {0, 1, 0, 1, 2, 1, 2, 1};
    struct stationarity_options o = {.segments = 2};
    struct stationarity_result *r = analyze_ok(c, 8, 1.0, 1.0, &o);
    assert_true(r->pair[0].d == 0.5);
    assert_rel(r->pair[0].p, stationarity_ks_pvalue(0.5, 4, 4), 1e-15);
    assert_rel(r->pair[0].p, 0.5344157192165071, 1e-12);
    assert_true(r->stationary); /* p = 0.534 with 4 + 4 samples */
    free(r);
}

/* Constant input: exact mean, slope 0, zero-width intervals, no NaN, stationary, D = 0. */
static void test_stationarity_constant(void **state)
{
    (void)state;
    const size_t n = 5000;
    int16_t *c = malloc(n * sizeof *c);
    assert_non_null(c);
    for (size_t i = 0; i < n; i++)
        c[i] = 17;
    struct stationarity_result *r = analyze_ok(c, n, LSB, TAU0, NULL);
    assert_true(r->mean_dps == 17.0 * LSB);
    assert_true(r->slope_dps2 == 0.0);
    assert_true(r->mean_se_dps == 0.0 && r->slope_se_dps2 == 0.0);
    assert_true(r->mean_lo_dps == r->mean_dps && r->mean_hi_dps == r->mean_dps);
    assert_true(r->slope_lo_dps2 == 0.0 && r->slope_hi_dps2 == 0.0);
    assert_rel(r->intercept_dps, 17.0 * LSB, 1e-15);
    assert_true(r->noise_n == 0.0 && r->noise_k == 0.0 && !r->noise_ramp);
    for (unsigned s = 0; s + 1 < r->segments; s++)
        assert_true(r->pair[s].d == 0.0 && r->pair[s].p == 1.0);
    for (size_t k = 0; k < r->curve_len; k++)
        assert_true(r->curve_dps[k] == 17.0 * LSB);
    assert_true(r->stationary);
    assert_string_equal(r->reason,
                        "every segment pair: KS p >= 0.00333 (lowest 1, segment 1 vs 2)");
    free(r);
    free(c);
}

static void test_stationarity_errors(void **state)
{
    (void)state;
    int16_t c[64];
    struct stationarity_result *r = malloc(sizeof *r);
    assert_non_null(r);
    for (int i = 0; i < 64; i++)
        c[i] = (int16_t)(i % 5);
    assert_int_equal(stationarity_analyze(c, 64, LSB, TAU0, NULL, NULL), -EINVAL);
    assert_int_equal(stationarity_analyze(NULL, 64, LSB, TAU0, NULL, r), -EINVAL);
    assert_int_equal(stationarity_analyze(c, 64, 0.0, TAU0, NULL, r), -EINVAL);
    assert_int_equal(stationarity_analyze(c, 64, LSB, -1.0, NULL, r), -EINVAL);
    assert_int_equal(stationarity_analyze(c, 64, NAN, TAU0, NULL, r), -EINVAL);
    assert_int_equal(stationarity_analyze(c, 64, LSB, INFINITY, NULL, r), -EINVAL);
    const struct stationarity_options bad[] = {
        {.segments = 1},      {.segments = STATIONARITY_MAX_SEGMENTS + 1},
        {.window = 65},       {.confidence = 1.0},
        {.confidence = -0.5}, {.confidence = NAN},
        {.alpha = 1.0},       {.alpha = NAN},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++)
        assert_int_equal(stationarity_analyze(c, 64, LSB, TAU0, &bad[k], r), -EINVAL);
    /* -EDOM: n < 2 S, and a segment with one valid sample */
    struct stationarity_options o8 = {.segments = 8};
    assert_int_equal(stationarity_analyze(c, 15, LSB, TAU0, &o8, r), -EDOM);
    assert_int_equal(stationarity_analyze(c, 0, LSB, TAU0, NULL, r), -EDOM);
    for (int i = 16; i < 31; i++)
        c[i] = AVAR_MISSING; /* segment 2 of 4 keeps only c[31] */
    assert_int_equal(stationarity_analyze(c, 64, LSB, TAU0, NULL, r), -EDOM);
    c[30] = 3;
    assert_int_equal(stationarity_analyze(c, 64, LSB, TAU0, NULL, r), 0);
    struct stationarity_options o64 = {.segments = 32};
    assert_int_equal(stationarity_analyze(c, 64, LSB, TAU0, &o64, r), -EDOM);
    /* every 16th sample of a 16-sample segment: one sample; on error res is all zero */
    for (int i = 0; i < 64; i++)
        c[i] = (int16_t)(i % 5);
    struct stationarity_options st16 = {.ks_stride = 16}, st8 = {.ks_stride = 8};
    assert_int_equal(stationarity_analyze(c, 64, LSB, TAU0, &st16, r), -EDOM);
    assert_true(r->n_valid == 0 && r->segments == 0 && r->mean_dps == 0.0);
    assert_int_equal(stationarity_analyze(c, 64, LSB, TAU0, &st8, r), 0);
    free(r);
}

/*
 * White noise is flagged at most at the nominal family-wise rate alpha = 0.01 (Bonferroni
 * over 3 pairs; the ties of the counts make KS conservative). Bound: with p = 0.01 the
 * number of flagged records of 200 is Binomial(200, 0.01), P(X >= 8) = 1.0e-3, so at most
 * 7 (3.5 %); measured over seeds 1000..1999: 0.5 %.
 */
static void test_stationarity_white_false_alarm(void **state)
{
    (void)state;
    const struct gyro g = {.bias = 1.1, .n = N_ARW};
    struct tally t = run_seeds(&g, SEEDS, 1000);
    print_message("white: flagged %u / %u\n", t.flagged, SEEDS);
    assert_true(t.flagged <= 7);
}

/* A step of half a sigma (0.4 deg/s) at the middle: segment 2 vs 3 flagged, every seed. */
static void test_stationarity_step_flagged(void **state)
{
    (void)state;
    int16_t *c = malloc(NREC * sizeof *c);
    struct stationarity_result *r = malloc(sizeof *r);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    assert_non_null(c);
    assert_non_null(r);
    assert_non_null(rng);
    const struct gyro g = {.bias = 1.1, .step = 0.4, .n = N_ARW};
    for (unsigned s = 0; s < 50; s++) {
        gsl_rng_set(rng, 5000 + s);
        make_record(rng, &g, c, NREC);
        assert_int_equal(stationarity_analyze(c, NREC, LSB, TAU0, NULL, r), 0);
        assert_false(r->stationary);
        assert_true(r->pair[1].p < 1e-6);
        assert_true(strncmp(r->reason, "segment 2 vs 3: KS p = ", 23) == 0);
    }
    gsl_rng_free(rng);
    free(r);
    free(c);
}

/*
 * A strong ramp (R = 0.1 deg/s^2: 2 sigma over the 16 s record) is flagged in every seed;
 * the slope interval still covers R (the intervals do not depend on the trend) and
 * excludes 0.
 */
static void test_stationarity_ramp_flagged(void **state)
{
    (void)state;
    const struct gyro g = {.bias = 1.1, .ramp = 0.1, .n = N_ARW};
    struct tally t = run_seeds(&g, 50, 7000);
    print_message("ramp: flagged %u / 50, slope covered %u, significant %u, ramp found %u\n",
                  t.flagged, t.slope_cover, t.slope_significant, t.ramp_found);
    assert_int_equal(t.flagged, 50);
    assert_int_equal(t.slope_significant, 50);
    assert_true(t.slope_cover >= 44); /* Binomial(50, 0.95): P(X <= 43) = 1.2e-3 */
    const struct gyro strong = {.bias = 1.1, .ramp = 1.0, .n = N_ARW};
    t = run_seeds(&strong, 50, 7100);
    assert_int_equal(t.flagged, 50);
    assert_int_equal(t.ramp_found, 50);
    assert_true(t.slope_cover >= 44);
}

/* White noise through the SENS_AVG filter M = 2 (two 4-tap boxcars). */
static void make_filtered(gsl_rng *rng, int16_t *c, size_t n)
{
    double y[8] = {0};
    for (size_t i = 0; i < n + 7; i++) {
        double acc = 0.0;
        y[i % 8] = 1.1 + gsl_ran_gaussian_ziggurat(rng, N_ARW / sqrt(TAU0));
        for (int j = 0; j < 7; j++) /* the triangle 1 2 3 4 3 2 1 over the last 7 */
            acc += (double)(j < 4 ? j + 1 : 7 - j) * y[(i + 8 - (size_t)j) % 8];
        if (i >= 7)
            c[i - 7] = (int16_t)nearbyint(acc / 16.0 / LSB);
    }
}

/*
 * Correlated but stationary samples fool KS: filtered white noise is flagged often
 * (15 of these 50 records); with ks_stride = 2^(M+1) = 8 the thinned samples are independent and
 * the rate is nominal again: Binomial(50, 0.01), P(X >= 4) = 1.6e-3, so at most 3.
 */
static void test_stationarity_filtered_stride(void **state)
{
    (void)state;
    int16_t *c = malloc(NREC * sizeof *c);
    struct stationarity_result *r = malloc(sizeof *r);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    assert_non_null(c);
    assert_non_null(r);
    assert_non_null(rng);
    const struct stationarity_options thin = {.ks_stride = 8};
    unsigned plain = 0, thinned = 0;
    for (unsigned s = 0; s < 50; s++) {
        gsl_rng_set(rng, 11000 + s);
        make_filtered(rng, c, NREC);
        assert_int_equal(stationarity_analyze(c, NREC, LSB, TAU0, NULL, r), 0);
        plain += !r->stationary;
        assert_int_equal(stationarity_analyze(c, NREC, LSB, TAU0, &thin, r), 0);
        assert_int_equal(r->ks_stride, 8);
        thinned += !r->stationary;
    }
    print_message("filtered M = 2: flagged %u / 50, with ks_stride 8: %u / 50\n", plain, thinned);
    assert_true(plain >= 10);
    assert_true(thinned <= 3);
    gsl_rng_free(rng);
    free(r);
    free(c);
}

/* A random walk IS non-stationary in the mean: K = 1 deg/s/sqrt(s) flagged every seed. */
static void test_stationarity_walk_flagged(void **state)
{
    (void)state;
    const struct gyro g = {.bias = 1.1, .k = 1.0, .n = N_ARW};
    struct tally t = run_seeds(&g, 50, 9000);
    assert_int_equal(t.flagged, 50);
}

/*
 * Coverage of the 95 % mean interval for white noise: Binomial(200, 0.95), P(X <= 181) =
 * 5.8e-3, so >= 182 / 200. Measured over 1000 seeds: 97.2 % (mean), 97.6 % (slope): the
 * fitted K is never negative, so the method leans conservative on white noise.
 */
static void test_stationarity_coverage_white(void **state)
{
    (void)state;
    const struct gyro g = {.bias = 1.1, .n = N_ARW};
    struct tally t = run_seeds(&g, SEEDS, 1000);
    print_message("white: mean covered %u / %u, slope %u / %u\n", t.mean_cover, SEEDS,
                  t.slope_cover, SEEDS);
    assert_true(t.mean_cover >= 182);
    assert_true(t.slope_cover >= 182);
}

/*
 * White noise plus a random walk K = 0.1 deg/s/sqrt(s) (the quick scene's, crossover
 * sqrt(3) N/K = 0.87 s in a 16 s record): the truth is the bias before the first sample.
 * sigma/sqrt(n) covers 7 % here and 16 batch means 24 % (1000 seeds); this method measured
 * 93.8 % (mean) and 97.5 % (slope) over 1000 seeds - the fitted K^2 scatters by ~57 %, the
 * price of estimating the walk from the record itself. Bound for the mean: the binomial
 * 0.1 % quantile at the measured p = 0.938, P(X <= 175) = 7.0e-4, so >= 176 / 200; the
 * slope is held to the nominal >= 182.
 */
static void test_stationarity_coverage_walk(void **state)
{
    (void)state;
    const struct gyro g = {.bias = 1.1, .k = 0.1, .n = N_ARW};
    struct tally t = run_seeds(&g, SEEDS, 1000);
    print_message("walk: mean covered %u / %u, slope %u / %u, flagged %u\n", t.mean_cover, SEEDS,
                  t.slope_cover, SEEDS, t.flagged);
    assert_true(t.mean_cover >= 176);
    assert_true(t.slope_cover >= 182);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stationarity_mean_exact),
        cmocka_unit_test(test_stationarity_missing_excluded),
        cmocka_unit_test(test_stationarity_ramp_exact_slope),
        cmocka_unit_test(test_stationarity_moving_average),
        cmocka_unit_test(test_stationarity_ks_q_known),
        cmocka_unit_test(test_stationarity_ks_ties),
        cmocka_unit_test(test_stationarity_constant),
        cmocka_unit_test(test_stationarity_errors),
        cmocka_unit_test(test_stationarity_white_false_alarm),
        cmocka_unit_test(test_stationarity_step_flagged),
        cmocka_unit_test(test_stationarity_ramp_flagged),
        cmocka_unit_test(test_stationarity_filtered_stride),
        cmocka_unit_test(test_stationarity_walk_flagged),
        cmocka_unit_test(test_stationarity_coverage_white),
        cmocka_unit_test(test_stationarity_coverage_walk),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

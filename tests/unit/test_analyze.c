/*
 * test_analyze.c - one gyro's analysis (analysis/analyze.c): an N-only record recovered and
 * judged against the effective truth, a doubled injected N failing, no injected values
 * giving no verdicts, the N_eff formula, constant / all-lost / too-short records, lost
 * stretches, an unidentifiable term, option validation, the SENS_AVG point exclusion, and a
 * seeded coverage check of the 95 % intervals on the quick scene's N+K gyro.
 *
 * Records are made the way bootstrap.c re-simulates them: noise.h generators, then
 * adis_quantize() to counts (over-range -> AVAR_MISSING).
 */
#include "testutil.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>

#include "sim/adis.h"
#include "analysis/analyze.h"
#include "analysis/avar.h"
#include "core/j1939.h"
#include "sim/noise.h"
#include "core/terms.h"

#define BIT(t)   TERM_BIT(TERM_##t)
#define TAU0     (1.0 / 256.0)
#define LSB      0.07326
#define SAT      4368
#define N_WHITE  0.05
#define N_QUICK  30720u
#define N_RECORD 32768u

/* n rates (deg/s) of the terms in @mask with coefficients @coef (and a constant bias). */
static double *make_rates(unsigned mask, const double coef[TERM_COUNT], double bias, uint64_t seed,
                          size_t n)
{
    struct noise_params np = {.tau0_s = TAU0,
                              .record_samples = n,
                              .terms = mask,
                              .has_bias = bias != 0.0,
                              .bias_dps = bias};
    memcpy(np.coef, coef, sizeof np.coef);
    struct noise *g = noise_create(&np, seed, 0);
    assert_non_null(g);
    double *rate = malloc(n * sizeof *rate);
    assert_non_null(rate);
    noise_fill(g, rate, n);
    noise_destroy(g);
    return rate;
}

/* n counts of the terms in @mask with coefficients @coef (and a constant bias). */
static int16_t *make_record(unsigned mask, const double coef[TERM_COUNT], double bias,
                            uint64_t seed, size_t n)
{
    double *rate = make_rates(mask, coef, bias, seed, n);
    int16_t *c = malloc(n * sizeof *c);
    assert_non_null(c);
    for (size_t i = 0; i < n; i++) {
        int over;
        int v = adis_quantize(rate[i], LSB, SAT, &over);
        c[i] = over ? AVAR_MISSING : (int16_t)v;
    }
    free(rate);
    return c;
}

static struct analyze_options options(unsigned mask, unsigned reps, uint64_t seed)
{
    return (struct analyze_options){
        .mask = mask,
        .grid = AVAR_GRID_OCTAVE,
        .est = AVAR_OVERLAPPING,
        .confidence = 0.95,
        .bootstrap = reps,
        .seed = seed,
        .filter_m = 0,
        .sat_counts = SAT,
    };
}

static const double white_coef[TERM_COUNT] = {[TERM_N] = N_WHITE};

/* The result is large (128 AVAR points): keep it off the stack. */
static struct analyze_result res;

static void test_analyze_n_only_pass(void **state)
{
    (void)state;
    int16_t *c = make_record(BIT(N), white_coef, 0.5, 11, N_RECORD);
    struct analyze_options o = options(BIT(N), 60, 3);
    double n_eff = analyze_effective_n(N_WHITE, LSB, TAU0);
    assert_int_equal(analyze_gyro(c, N_RECORD, LSB, TAU0, &o, white_coef, &res), 0);

    const struct analyze_term *t = &res.term[TERM_N];
    print_message("N only: estimate %.6g, [%.6g, %.6g], N_eff %.6g\n", t->estimate, t->lo, t->hi,
                  n_eff);
    assert_true(t->present);
    assert_true(t->has_injected);
    assert_rel(t->injected, N_WHITE, 0.0);
    assert_rel(t->effective, n_eff, 1e-15);
    assert_rel(t->estimate, n_eff, 0.03);
    assert_true(t->lo < t->estimate && t->estimate < t->hi);
    assert_int_equal(t->verdict, VERDICT_PASS);
    assert_int_equal(res.verdict, VERDICT_PASS);
    for (int k = 0; k < TERM_COUNT; k++)
        if (k != TERM_N)
            assert_false(res.term[k].present);
    assert_int_equal(res.samples, N_RECORD);
    assert_int_equal(res.missing, 0);
    /* per-sample sigma 0.8 deg/s: the mean is known to ~0.0044 deg/s */
    assert_abs(res.mean_dps, 0.5, 0.03);
    /* octave grid up to n/4 = 2^13 */
    assert_int_equal(res.npts, 14);
    assert_int_equal(res.pts[0].m, 1);
    assert_int_equal(res.pts[13].m, 8192);
    assert_int_equal(res.fit.points_used, 14);
    free(c);
}

static void test_analyze_doubled_injected_fails(void **state)
{
    (void)state;
    int16_t *c = make_record(BIT(N), white_coef, 0.0, 11, N_RECORD);
    struct analyze_options o = options(BIT(N), 40, 3);
    const double doubled[TERM_COUNT] = {[TERM_N] = 2.0 * N_WHITE};
    assert_int_equal(analyze_gyro(c, N_RECORD, LSB, TAU0, &o, doubled, &res), 0);
    assert_rel(res.term[TERM_N].effective, analyze_effective_n(2.0 * N_WHITE, LSB, TAU0), 1e-15);
    assert_int_equal(res.term[TERM_N].verdict, VERDICT_FAIL);
    assert_int_equal(res.verdict, VERDICT_FAIL);
    free(c);
}

static void test_analyze_no_injected_no_verdict(void **state)
{
    (void)state;
    int16_t *c =
        make_record(BIT(N) | BIT(K), (const double[TERM_COUNT]){[TERM_N] = 0.05, [TERM_K] = 0.1},
                    0.0, 5, N_QUICK);
    struct analyze_options o = options(BIT(N) | BIT(K), 40, 3);
    assert_int_equal(analyze_gyro(c, N_QUICK, LSB, TAU0, &o, NULL, &res), 0);
    for (int k = 0; k < TERM_COUNT; k++) {
        assert_int_equal(res.term[k].verdict, VERDICT_NONE);
        assert_false(res.term[k].has_injected);
    }
    assert_true(res.term[TERM_N].present && res.term[TERM_K].present);
    assert_true(res.term[TERM_N].estimate > 0.0 && res.term[TERM_K].estimate > 0.0);
    assert_int_equal(res.verdict, VERDICT_NONE);
    free(c);
}

static void test_analyze_effective_n_formula(void **state)
{
    (void)state;
    const double ns[] = {0.0, 1e-4, 0.05, 0.3};
    const double lsbs[] = {0.01832, 0.03663, 0.07326};
    const double taus[] = {1.0 / 256.0, 0.02, 1.0};
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++)
        for (size_t j = 0; j < sizeof lsbs / sizeof lsbs[0]; j++)
            for (size_t k = 0; k < sizeof taus / sizeof taus[0]; k++) {
                double want = sqrt(ns[i] * ns[i] + lsbs[j] * lsbs[j] * taus[k] / 12.0);
                assert_rel(analyze_effective_n(ns[i], lsbs[j], taus[k]), want, 1e-15);
            }
    /* N = 0: the quantization floor alone, lsb sqrt(tau0 / 12) */
    assert_rel(analyze_effective_n(0.0, LSB, TAU0), LSB * sqrt(TAU0 / 12.0), 1e-15);
    /* the quick scene's X: 0.05 -> 0.0500175 */
    assert_rel(analyze_effective_n(0.05, LSB, TAU0), 0.05001747, 1e-6);
    assert_true(strcmp(verdict_name(VERDICT_PASS), "pass") == 0);
    assert_true(strcmp(verdict_name(VERDICT_FAIL), "fail") == 0);
    assert_true(strcmp(verdict_name(VERDICT_UNIDENTIFIABLE), "unidentifiable") == 0);
    assert_true(strcmp(verdict_name(VERDICT_NONE), "none") == 0);
}

/*
 * A J1939 ARI record: device counts of the +-80 deg/s range (0.01832 deg/s) re-quantized to
 * 1/128 deg/s. N_eff carries both roundings, sqrt(N^2 + (0.01832^2 + (1/128)^2) tau0 / 12),
 * and the bootstrap replicas go through both quantizers: N passes. N = 0.003 deg/sqrt(s)
 * is 2.6 device LSB per sample (dithered), so the roundings are 7 % of N_eff^2 here.
 */
static void test_analyze_j1939_requantized_record(void **state)
{
    (void)state;
    const double dlsb = 0.01832, n_inj = 0.003;
    const double coef[TERM_COUNT] = {[TERM_N] = n_inj};
    double *rate = make_rates(BIT(N), coef, 0.0, 17, N_RECORD);
    int16_t *c = malloc(N_RECORD * sizeof *c);
    assert_non_null(c);
    for (size_t i = 0; i < N_RECORD; i++) {
        int over;
        int v = adis_quantize(rate[i], dlsb, SAT, &over);
        c[i] = j1939_rate_counts(j1939_rate_raw(v * dlsb));
    }
    struct analyze_record rec = {
        .counts = c, .n = N_RECORD, .lsb = J1939_RATE_LSB_DPS, .tau0 = TAU0, .device_lsb = dlsb};
    struct analyze_options o = options(BIT(N), 100, 3);
    assert_int_equal(analyze_record(&rec, &o, coef, &res), 0);
    double q2 = (dlsb * dlsb + J1939_RATE_LSB_DPS * J1939_RATE_LSB_DPS) * TAU0 / 12.0;
    const struct analyze_term *t = &res.term[TERM_N];
    print_message("ARI record: N estimate %.6g [%.6g, %.6g], N_eff %.6g\n", t->estimate, t->lo,
                  t->hi, t->effective);
    assert_rel(t->effective, sqrt(n_inj * n_inj + q2), 1e-15);
    assert_int_equal(t->verdict, VERDICT_PASS);
    /* a negative or non-finite device LSB is not a record */
    rec.device_lsb = -1.0;
    assert_int_equal(analyze_record(&rec, &o, coef, &res), -EINVAL);
    free(rate);
    free(c);
}

static void test_analyze_constant_record(void **state)
{
    (void)state;
    const size_t n = 4096;
    int16_t *c = malloc(n * sizeof *c);
    assert_non_null(c);
    for (size_t i = 0; i < n; i++)
        c[i] = 17;
    struct analyze_options o = options(BIT(N) | BIT(K), 40, 3);
    assert_int_equal(analyze_gyro(c, n, LSB, TAU0, &o, white_coef, &res), -ERANGE);
    assert_true(isfinite(res.mean_dps));
    assert_rel(res.mean_dps, 17.0 * LSB, 1e-12);
    for (size_t i = 0; i < res.npts; i++)
        assert_false(isnan(res.pts[i].avar) || isnan(res.pts[i].tau_s));
    for (int k = 0; k < TERM_COUNT; k++) {
        const struct analyze_term *t = &res.term[k];
        assert_false(isnan(t->estimate) || isnan(t->lo) || isnan(t->hi) || isnan(t->effective) ||
                     isnan(t->injected));
        assert_false(isnan(res.fit.coef[k]) || isnan(res.fit.chi2));
    }
    free(c);
}

static void test_analyze_all_missing_and_short(void **state)
{
    (void)state;
    const size_t n = 1000;
    int16_t *c = make_record(BIT(N), white_coef, 0.0, 2, n);
    struct analyze_options o = options(BIT(N), 40, 3);
    int16_t *lost = malloc(n * sizeof *lost);
    assert_non_null(lost);
    for (size_t i = 0; i < n; i++)
        lost[i] = AVAR_MISSING;
    assert_int_equal(analyze_gyro(lost, n, LSB, TAU0, &o, white_coef, &res), -EDOM);
    assert_int_equal(res.missing, n);
    /* 15 usable samples among 1000: analyzed since records from 2 samples are (issue 14),
     * on the few m whose clusters avoid the lost samples */
    memcpy(lost + 400, c + 400, 15 * sizeof *c);
    assert_int_equal(analyze_gyro(lost, n, LSB, TAU0, &o, white_coef, &res), 0);
    assert_int_equal(res.missing, n - 15);
    assert_true(res.npts >= 1 && res.term[TERM_N].estimate > 0.0);
    /* a record 15 samples long is analyzed too; an empty one is not */
    assert_int_equal(analyze_gyro(c, 15, LSB, TAU0, &o, white_coef, &res), 0);
    assert_true(res.term[TERM_N].estimate > 0.0);
    assert_int_equal(analyze_gyro(c, 0, LSB, TAU0, &o, white_coef, &res), -EDOM);
    free(lost);
    free(c);
}

static void test_analyze_lost_stretches(void **state)
{
    (void)state;
    int16_t *c = make_record(BIT(N), white_coef, 0.0, 11, N_RECORD);
    /* runs of lost samples: 1, 37, 500 and 2048 long, one at the very start, one at the end */
    const size_t runs[][2] = {{0, 1}, {1000, 37}, {9000, 500}, {N_RECORD - 2048, 2048}};
    uint64_t lost = 0;
    for (size_t r = 0; r < sizeof runs / sizeof runs[0]; r++) {
        for (size_t i = runs[r][0]; i < runs[r][0] + runs[r][1]; i++)
            c[i] = AVAR_MISSING;
        lost += runs[r][1];
    }
    struct analyze_options o = options(BIT(N), 40, 3);
    assert_int_equal(analyze_gyro(c, N_RECORD, LSB, TAU0, &o, white_coef, &res), 0);
    assert_int_equal(res.samples, N_RECORD);
    assert_int_equal(res.missing, lost);
    /* m = 1: n - 1 second differences minus those touching a lost sample */
    assert_true(res.pts[0].m == 1 && res.pts[0].clusters < N_RECORD - 2 - lost);
    double n_eff = analyze_effective_n(N_WHITE, LSB, TAU0);
    assert_rel(res.term[TERM_N].estimate, n_eff, 0.03);
    assert_true(res.term[TERM_N].lo < res.term[TERM_N].hi);
    assert_int_not_equal(res.verdict, VERDICT_NONE);
    free(c);
}

/* 16 s of N = 0.05 with K = 1e-3: the N-K crossover sqrt(3) N / K = 87 s lies far beyond
 * the record, so K is lost under the white noise and its interval spans > 10x (or is open
 * below at 0). */
static void test_analyze_unidentifiable(void **state)
{
    (void)state;
    const size_t n = 4096;
    const double coef[TERM_COUNT] = {[TERM_N] = 0.05, [TERM_K] = 1e-3};
    int16_t *c = make_record(BIT(N) | BIT(K), coef, 0.0, 21, n);
    struct analyze_options o = options(BIT(N) | BIT(K), 40, 3);
    assert_int_equal(analyze_gyro(c, n, LSB, TAU0, &o, coef, &res), 0);
    const struct analyze_term *k = &res.term[TERM_K];
    print_message("unidentifiable K: estimate %.4g [%.4g, %.4g]\n", k->estimate, k->lo, k->hi);
    assert_true(!(k->lo > 0.0) || k->hi / k->lo > ANALYZE_UNIDENTIFIABLE_RATIO);
    assert_int_equal(k->verdict, VERDICT_UNIDENTIFIABLE);
    assert_int_not_equal(res.verdict, VERDICT_PASS);
    assert_int_not_equal(res.verdict, VERDICT_NONE);
    free(c);
}

static void test_analyze_invalid_options(void **state)
{
    (void)state;
    const size_t n = 1024;
    int16_t *c = make_record(BIT(N), white_coef, 0.0, 2, n);
    struct analyze_options o = options(BIT(N), 40, 3);
    struct analyze_options bad = o;

    bad.mask = 0;
    assert_int_equal(analyze_gyro(c, n, LSB, TAU0, &bad, white_coef, &res), -EINVAL);
    bad.mask = TERM_ALL + 1u;
    assert_int_equal(analyze_gyro(c, n, LSB, TAU0, &bad, white_coef, &res), -EINVAL);
    bad = o;
    bad.bootstrap = 19;
    assert_int_equal(analyze_gyro(c, n, LSB, TAU0, &bad, white_coef, &res), -EINVAL);
    bad = o;
    bad.confidence = 1.0;
    assert_int_equal(analyze_gyro(c, n, LSB, TAU0, &bad, white_coef, &res), -EINVAL);
    bad.confidence = 0.0;
    assert_int_equal(analyze_gyro(c, n, LSB, TAU0, &bad, white_coef, &res), -EINVAL);

    const double bad_val[] = {0.0, -LSB, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad_val / sizeof bad_val[0]; i++) {
        assert_int_equal(analyze_gyro(c, n, bad_val[i], TAU0, &o, white_coef, &res), -EINVAL);
        assert_int_equal(analyze_gyro(c, n, LSB, bad_val[i], &o, white_coef, &res), -EINVAL);
    }
    assert_int_equal(analyze_gyro(NULL, n, LSB, TAU0, &o, white_coef, &res), -EINVAL);
    assert_int_equal(analyze_gyro(c, n, LSB, TAU0, NULL, white_coef, &res), -EINVAL);
    assert_int_equal(analyze_gyro(c, n, LSB, TAU0, &o, white_coef, NULL), -EINVAL);
    free(c);
}

/* SENS_AVG M: points with m < 4 * 2^M are left out of the fit. */
static void test_analyze_filter_excludes_points(void **state)
{
    (void)state;
    int16_t *c = make_record(BIT(N), white_coef, 0.0, 11, N_RECORD);
    struct analyze_options o = options(BIT(N), 20, 3);
    static const struct {
        unsigned m;
        size_t used;
    } cases[] = {{0, 14}, {1, 11}, {2, 10}, {3, 9}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        o.filter_m = cases[i].m;
        assert_int_equal(analyze_gyro(c, N_RECORD, LSB, TAU0, &o, white_coef, &res), 0);
        /* every point is still estimated and reported ... */
        assert_int_equal(res.npts, 14);
        /* ... but m = 1, 2, 4, ... below 4 * 2^M are not fitted */
        size_t below = 0;
        for (size_t p = 0; p < res.npts; p++)
            below += res.pts[p].m < (4u << cases[i].m);
        assert_int_equal(res.fit.points_used, cases[i].used);
        assert_int_equal(res.fit.points_used, res.npts - (cases[i].m ? below : 0));
    }
    free(c);
}

/*
 * Coverage of the 95 % intervals over 40 seeded records of the quick scene's gyro X
 * (N 0.05 deg/sqrt(s), K 0.1 deg/s/sqrt(s), tau0 1/256 s, 30720 samples), bootstrap 100.
 *
 * Threshold: if the intervals have their nominal coverage p = 0.95, the number X of the 40
 * intervals containing N_eff is Binomial(40, 0.95) (independent seeds), and
 *   P(X <= 33) = 1 - sum_{k=34}^{40} C(40,k) 0.95^k 0.05^(40-k)
 *   P(34) = 0.0105, P(35) = 0.0342, P(36) = 0.0901, P(37) = 0.1851,
 *   P(38) = 0.2777, P(39) = 0.2706, P(40) = 0.1285          (sum 0.9966)
 *   P(X <= 33) = 0.0034
 * (P(X <= 34) = 0.014, P(X <= 35) = 0.048). So requiring X >= 34 fails a correct
 * implementation for about 1 seed set in 300; an interval whose true coverage is 0.80
 * passes with probability P(X >= 34 | 0.80) = 0.29, one at 0.70 with 0.024 (a coverage of
 * 0.90 is not detected: it passes with 0.90). The seeds are fixed: the outcome is
 * deterministic.
 * K's coverage and both mean estimate/truth ratios are printed (not asserted).
 */
static void test_analyze_coverage_quick(void **state)
{
    (void)state;
    const unsigned seeds = 40;
    const double coef[TERM_COUNT] = {[TERM_N] = 0.05, [TERM_K] = 0.1};
    const double n_eff = analyze_effective_n(coef[TERM_N], LSB, TAU0);
    unsigned cover_n = 0, cover_k = 0, unident = 0;
    double ratio_n = 0.0, ratio_k = 0.0;

    for (unsigned s = 0; s < seeds; s++) {
        int16_t *c = make_record(BIT(N) | BIT(K), coef, 0.0, 1000 + s, N_QUICK);
        struct analyze_options o = options(BIT(N) | BIT(K), 100, noise_seed(77 + s, 0, TERM_N));
        assert_int_equal(analyze_gyro(c, N_QUICK, LSB, TAU0, &o, coef, &res), 0);
        const struct analyze_term *tn = &res.term[TERM_N], *tk = &res.term[TERM_K];
        assert_rel(tn->effective, n_eff, 1e-15);
        assert_rel(tk->effective, coef[TERM_K], 0.0);
        cover_n += tn->lo <= n_eff && n_eff <= tn->hi;
        cover_k += tk->lo <= coef[TERM_K] && coef[TERM_K] <= tk->hi;
        unident += tn->verdict == VERDICT_UNIDENTIFIABLE || tk->verdict == VERDICT_UNIDENTIFIABLE;
        ratio_n += tn->estimate / n_eff;
        ratio_k += tk->estimate / coef[TERM_K];
        free(c);
    }
    print_message("coverage over %u seeds: N %u/%u, K %u/%u, unidentifiable %u; "
                  "mean estimate/truth N %.4f, K %.4f\n",
                  seeds, cover_n, seeds, cover_k, seeds, unident, ratio_n / seeds, ratio_k / seeds);
    assert_true(cover_n >= 34);
}

/* --fit auto characterization of a constant (sub-LSB) record: N with [0, bound], not -ERANGE;
 * the bound is the white N at which a constant record of n samples has probability 5 %. */
static void test_analyze_auto_constant_record_bounds_n(void **state)
{
    (void)state;
    int16_t *c = calloc(N_QUICK, sizeof *c);
    assert_non_null(c);
    struct analyze_options o = options(TERM_IEEE, 20, 3);
    o.fit = ANALYZE_FIT_AUTO;
    assert_int_equal(analyze_gyro(c, N_QUICK, LSB, TAU0, &o, NULL, &res), 0);
    const struct analyze_term *t = &res.term[TERM_N];
    double p = (1.0 + pow(0.05, 1.0 / N_QUICK)) / 2.0;
    assert_true(t->present);
    assert_rel(t->hi, 0.5 / gsl_cdf_ugaussian_Pinv(p) * LSB * sqrt(TAU0), 1e-12);
    assert_true(t->estimate == 0.0 && t->lo == 0.0);
    assert_int_equal(res.verdict, VERDICT_NONE);
    o.fit = ANALYZE_FIT_SCENE; /* a scene fit still refuses it */
    assert_int_equal(analyze_gyro(c, N_QUICK, LSB, TAU0, &o, NULL, &res), -ERANGE);
    free(c);
}

/* A vibration whose period (8 samples: 12.5 Hz at 100 Hz) divides every cluster size the
 * SENS_AVG M = 2 fit uses (m >= 16, octaves): its AVAR is 0 at every fitted tau although the
 * record varies. -ENODATA (said as such), not -ERANGE ("the record is constant"), for the
 * scene fit of V and of N + V, and under --fit auto; the octave grid without the filter
 * (m = 1, 2, 4 see it) fits. */
static void test_analyze_vib_cancelled_not_constant(void **state)
{
    (void)state;
    const size_t n = 12000;
    int16_t *c = malloc(n * sizeof *c);
    assert_non_null(c);
    for (size_t i = 0; i < n; i++)
        c[i] = (int16_t)lround(6.8 * sin(2.0 * M_PI * (double)i / 8.0));
    const double coef[TERM_COUNT] = {[TERM_N] = N_WHITE, [TERM_V] = 0.5};
    struct analyze_options o = options(BIT(V), 20, 3);
    o.shape.vib_hz = 12.5;
    o.filter_m = 2;
    assert_int_equal(analyze_gyro(c, n, LSB, 0.01, &o, coef, &res), -ENODATA);
    o.mask = BIT(N) | BIT(V);
    assert_int_equal(analyze_gyro(c, n, LSB, 0.01, &o, coef, &res), -ENODATA);
    o.fit = ANALYZE_FIT_AUTO;
    assert_int_equal(analyze_gyro(c, n, LSB, 0.01, &o, NULL, &res), -ENODATA);
    o.fit = ANALYZE_FIT_SCENE;
    o.mask = BIT(V);
    o.filter_m = 0;
    assert_int_equal(analyze_gyro(c, n, LSB, 0.01, &o, coef, &res), 0);
    free(c);
}

/* --fit auto on white noise: N kept (forced: the device floor), the four others dropped,
 * each with a finite positive upper bound. */
static void test_analyze_auto_white_drops_with_bounds(void **state)
{
    (void)state;
    int16_t *c = make_record(BIT(N), white_coef, 0.0, 7, N_QUICK);
    struct analyze_options o = options(TERM_IEEE, 20, 3);
    o.fit = ANALYZE_FIT_AUTO;
    assert_int_equal(analyze_gyro(c, N_QUICK, LSB, TAU0, &o, NULL, &res), 0);
    assert_int_equal(res.mask, BIT(N));
    assert_int_equal(res.dropped_mask, TERM_IEEE & ~BIT(N));
    for (int k = 0; k < TERM_COUNT; k++)
        if (res.dropped_mask & TERM_BIT(k))
            assert_true(res.drop_bound[k] > 0.0 && isfinite(res.drop_bound[k]));
        else
            assert_true(res.drop_bound[k] == 0.0);
    free(c);
}

/* The staircase (analyze.h): K = 0.1 alone, 256 Hz, 120 s (0.085 LSB per sample) is fitted
 * with the rounding's exact AVAR, not the floor terms N_q + B_q that biased K^2 (+1.2 %
 * at 120 s, +1.7 % at 480 s, 400 seeds); seeded: the estimate within 10 % and a pass. */
static void test_analyze_staircase_exact_floor(void **state)
{
    (void)state;
    const double coef[TERM_COUNT] = {[TERM_K] = 0.1};
    int16_t *c = make_record(BIT(K), coef, 0.0, 77, N_QUICK);
    struct analyze_options o = options(BIT(K), 40, 78);
    assert_int_equal(analyze_gyro(c, N_QUICK, LSB, TAU0, &o, coef, &res), 0);
    free(c);
    assert_int_equal(res.floor_mask, 0);
    assert_int_equal(res.mask, BIT(K));
    assert_abs(res.term[TERM_K].estimate, 0.1, 0.01);
    assert_int_equal(res.term[TERM_K].verdict, VERDICT_PASS);
    assert_false(res.gof.misfit);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_analyze_staircase_exact_floor),
        cmocka_unit_test(test_analyze_n_only_pass),
        cmocka_unit_test(test_analyze_doubled_injected_fails),
        cmocka_unit_test(test_analyze_no_injected_no_verdict),
        cmocka_unit_test(test_analyze_effective_n_formula),
        cmocka_unit_test(test_analyze_j1939_requantized_record),
        cmocka_unit_test(test_analyze_constant_record),
        cmocka_unit_test(test_analyze_all_missing_and_short),
        cmocka_unit_test(test_analyze_lost_stretches),
        cmocka_unit_test(test_analyze_unidentifiable),
        cmocka_unit_test(test_analyze_invalid_options),
        cmocka_unit_test(test_analyze_filter_excludes_points),
        cmocka_unit_test(test_analyze_coverage_quick),
        cmocka_unit_test(test_analyze_auto_constant_record_bounds_n),
        cmocka_unit_test(test_analyze_auto_white_drops_with_bounds),
        cmocka_unit_test(test_analyze_vib_cancelled_not_constant),
    };
    return cmocka_run_group_tests_name("analyze", tests, NULL, NULL);
}

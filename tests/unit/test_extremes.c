/*
 * test_extremes.c - numerical stability at the extremes, end to end (avar, fit, analyze):
 * noise far below one LSB (a stuck output), constant counts and rates, saturated
 * stretches and an always-saturated record, a ramp driven into saturation, sample rates
 * from 0.1 Hz to 8 kHz, tau up to n/2, coefficients from 1e-6 to 1e2 (and 2^+-300 beyond),
 * and count sums beyond 2^64 (2^24 samples of +-8191, m = 2^22).
 *
 * Records are made the way bootstrap.c re-simulates them: noise.h generators, then
 * adis_quantize() to counts, over-range -> AVAR_MISSING (what stream.c does with a
 * saturated sample). Exact checks are exact (==); the tolerances of the others are given
 * where they are asserted.
 */
#include "testutil.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>

#include "sim/adis.h"
#include "analysis/analyze.h"
#include "analysis/avar.h"
#include "analysis/fit.h"
#include "analysis/model.h"
#include "sim/noise.h"
#include "core/terms.h"

__extension__ typedef unsigned __int128 u128;

#define ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))
#define BIT(t)       TERM_BIT(TERM_##t)
#define TAU0         (1.0 / 256.0)
#define LSB          0.07326
#define SAT          4368
#define N_WHITE      0.05
#define N_RECORD     32768u

/* The result is large (128 AVAR points): keep it off the stack. */
static struct analyze_result res;

/* n rates (deg/s) of the terms in @mask, coefficients @coef, constant @bias. */
static double *make_rate(unsigned mask, const double coef[TERM_COUNT], double bias, double tau0,
                         uint64_t seed, size_t n)
{
    struct noise_params np = {.tau0_s = tau0,
                              .record_samples = n,
                              .terms = mask,
                              .has_bias = bias != 0.0,
                              .bias_dps = bias};
    memcpy(np.coef, coef, sizeof np.coef);
    struct noise *g = noise_create(&np, seed, 0);
    double *rate = malloc(n * sizeof *rate);
    assert_non_null(g);
    assert_non_null(rate);
    noise_fill(g, rate, n);
    noise_destroy(g);
    return rate;
}

/* The device's counts of @rate; over-range samples -> AVAR_MISSING (their number in *over). */
static int16_t *quantize(const double *rate, size_t n, size_t *over)
{
    int16_t *c = malloc(n * sizeof *c);
    assert_non_null(c);
    *over = 0;
    for (size_t i = 0; i < n; i++) {
        int o;
        int v = adis_quantize(rate[i], LSB, SAT, &o);
        c[i] = o ? AVAR_MISSING : (int16_t)v;
        *over += (size_t)o;
    }
    return c;
}

static int16_t *make_counts(unsigned mask, const double coef[TERM_COUNT], double bias,
                            uint64_t seed, size_t n)
{
    size_t over;
    double *rate = make_rate(mask, coef, bias, TAU0, seed, n);
    int16_t *c = quantize(rate, n, &over);
    assert_int_equal(over, 0);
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

/*
 * Every number a successful analysis reports is finite: the mean, each point's tau, AVAR
 * (when it has clusters), EDF and 1-sigma bounds, the fit's coefficients and chi2, and
 * each present term's estimate, interval and truth. The one infinity the contract allows
 * is an interval open above (hi = +inf, written as null in the JSON report), and only on
 * a term that is then unidentifiable (or has no verdict); record_needed_s is NaN by
 * contract except for an unidentifiable term with a closed interval, where it is finite.
 */
static void assert_result_finite(const struct analyze_result *r)
{
    assert_true(isfinite(r->mean_dps));
    assert_true(r->npts > 0);
    for (size_t i = 0; i < r->npts; i++) {
        const struct avar_point *p = &r->pts[i];
        assert_true(isfinite(p->tau_s) && p->tau_s > 0.0);
        if (!p->clusters)
            continue;
        assert_true(isfinite(p->avar) && p->avar >= 0.0);
        assert_true(isfinite(r->edf[i]) && r->edf[i] > 0.0);
        assert_true(isfinite(r->dev_lo[i]) && isfinite(r->dev_hi[i]));
        assert_true(r->dev_lo[i] <= r->dev_hi[i]);
    }
    assert_true(isfinite(r->fit.chi2));
    for (int t = 0; t < TERM_COUNT; t++) {
        const struct analyze_term *at = &r->term[t];
        assert_true(isfinite(r->fit.coef[t]) && r->fit.coef[t] >= 0.0);
        assert_true(isfinite(at->estimate) && isfinite(at->lo));
        assert_true(isfinite(at->injected) && isfinite(at->effective));
        if (!at->present) {
            assert_true(at->hi == 0.0);
            continue;
        }
        assert_true(isfinite(at->hi) ||
                    (at->hi == INFINITY &&
                     (at->verdict == VERDICT_NONE || at->verdict == VERDICT_UNIDENTIFIABLE)));
        assert_true(at->lo <= at->hi);
        bool closed = at->lo > 0.0 && isfinite(at->hi);
        if (at->verdict == VERDICT_UNIDENTIFIABLE && closed)
            assert_true(isfinite(at->record_needed_s) && at->record_needed_s > 0.0);
        else
            assert_true(isnan(at->record_needed_s));
    }
    if (!r->has_stationarity)
        return;
    /* the stationarity findings (counts records); a moving-average point with no valid
     * sample in its window is NaN by contract */
    const struct stationarity_result *st = &r->stationarity;
    const double v[] = {st->mean_dps,      st->mean_se_dps,   st->mean_lo_dps,   st->mean_hi_dps,
                        st->slope_dps2,    st->slope_se_dps2, st->slope_lo_dps2, st->slope_hi_dps2,
                        st->intercept_dps, st->noise_n,       st->noise_k,       st->noise_r};
    for (size_t i = 0; i < ARRAY_LEN(v); i++)
        assert_true(isfinite(v[i]));
    for (unsigned i = 0; i + 1 < st->segments; i++)
        assert_true(st->pair[i].d >= 0.0 && st->pair[i].d <= 1.0 && st->pair[i].p >= 0.0 &&
                    st->pair[i].p <= 1.0);
    for (size_t i = 0; i < st->curve_len; i++)
        assert_true(isfinite(st->curve_t_s[i]) && !isinf(st->curve_dps[i]));
}

/* After a failed analysis: no NaN anywhere in what was filled in (infinities too). */
static void assert_result_no_nan(const struct analyze_result *r)
{
    assert_true(!isnan(r->mean_dps));
    for (size_t i = 0; i < r->npts; i++)
        assert_true(!isnan(r->pts[i].tau_s) && !(r->pts[i].clusters && isnan(r->pts[i].avar)));
    assert_true(!isnan(r->fit.chi2));
    for (int t = 0; t < TERM_COUNT; t++) {
        const struct analyze_term *at = &r->term[t];
        assert_true(!(isnan(r->fit.coef[t]) || isnan(at->estimate) || isnan(at->lo) ||
                      isnan(at->hi) || isnan(at->effective) || isnan(at->injected)));
    }
}

/*
 * Textbook oracle (see test_avar.c): theta_k = sum_{i<k} c_i in long double (exact here),
 * AVAR = sum (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2 / (2 m^2 C) over the clusters whose
 * samples c[k .. k+2m) are all present (a prefix count of lost samples).
 */
static double oracle_avar(const int16_t *c, size_t n, size_t m, enum avar_estimator est,
                          uint64_t *clusters)
{
    long double *th = malloc((n + 1) * sizeof *th), sum = 0.0L;
    size_t *lost = malloc((n + 1) * sizeof *lost);
    size_t step = est == AVAR_OVERLAPPING ? 1 : m;
    assert_non_null(th);
    assert_non_null(lost);
    th[0] = 0.0L;
    lost[0] = 0;
    for (size_t i = 0; i < n; i++) {
        th[i + 1] = th[i] + (c[i] == AVAR_MISSING ? 0 : c[i]);
        lost[i + 1] = lost[i] + (c[i] == AVAR_MISSING);
    }
    *clusters = 0;
    for (size_t k = 0; k + 2 * m <= n; k += step) {
        if (lost[k + 2 * m] != lost[k])
            continue;
        long double d = th[k + 2 * m] - 2.0L * th[k + m] + th[k];
        sum += d * d;
        (*clusters)++;
    }
    free(th);
    free(lost);
    if (*clusters == 0)
        return NAN;
    return (double)(sum / (2.0L * (long double)m * (long double)m * (long double)*clusters));
}

/* ---- noise far below one LSB ---- */

/*
 * N with a per-sample sigma of 0.05 LSB and nothing else: the output sticks. Centred on a
 * count (rate 0, and 3 LSB) the rounding never moves (a 10-sigma excursion would be
 * needed): every count is equal, the AVAR is exactly 0 at every point, and the analysis
 * says -ERANGE ("below resolution") with no NaN in what it filled in.
 */
static void test_extremes_sub_lsb_constant(void **state)
{
    (void)state;
    const double n_sub = 0.05 * LSB * sqrt(TAU0);
    const double coef[TERM_COUNT] = {[TERM_N] = n_sub};
    const double bias[] = {0.0, 3.0 * LSB};
    for (size_t b = 0; b < ARRAY_LEN(bias); b++) {
        int16_t *c = make_counts(BIT(N), coef, bias[b], 31 + b, N_RECORD);
        size_t same = 0;
        for (size_t i = 0; i < N_RECORD; i++)
            same += c[i] == c[0];
        assert_int_equal(same, N_RECORD);
        assert_int_equal(c[0], (int)(3 * b));
        struct analyze_options o = options(BIT(N), 20, 3);
        assert_int_equal(analyze_gyro(c, N_RECORD, LSB, TAU0, &o, coef, &res), -ERANGE);
        assert_int_equal(res.npts, 14);
        for (size_t i = 0; i < res.npts; i++)
            assert_true(res.pts[i].avar == 0.0 && res.pts[i].clusters > 0);
        assert_rel(res.mean_dps, bias[b], 1e-12);
        assert_result_no_nan(&res);
        free(c);
    }
}

/*
 * The same noise next to a rounding threshold: rate 0.4 LSB (2 sigma below it: a count of 1
 * on ~2.3 % of the samples), 0.35 LSB (3 sigma: ~0.13 %) and -0.45 LSB (1 sigma: ~16 % at
 * -1). Not constant, so the analysis must either fit it (0, every number finite but the
 * documented open bound, see assert_result_finite) or refuse it (-ERANGE, or -EDOM when the
 * bootstrap replicas come out constant); it must never crash or report a NaN. The N such a
 * record shows is not N_eff (the signal is not dithered, see analyze.h), and the bootstrap,
 * which re-simulates around the measured mean, need not bracket the estimate: no verdict
 * or coverage is checked, only printed (all fail with these seeds).
 */
static void test_extremes_sub_lsb_sticky(void **state)
{
    (void)state;
    const double n_sub = 0.05 * LSB * sqrt(TAU0);
    const double coef[TERM_COUNT] = {[TERM_N] = n_sub};
    const double bias[] = {0.4 * LSB, 0.35 * LSB, -0.45 * LSB};
    for (size_t b = 0; b < ARRAY_LEN(bias); b++) {
        int16_t *c = make_counts(BIT(N), coef, bias[b], 41 + b, N_RECORD);
        size_t stuck = 0;
        for (size_t i = 0; i < N_RECORD; i++)
            stuck += c[i] == 0;
        assert_true(stuck > N_RECORD * 8 / 10 && stuck < N_RECORD);
        for (unsigned mask = BIT(N); mask <= (BIT(N) | BIT(K)); mask += BIT(K)) {
            struct analyze_options o = options(mask, 20, 3);
            int rc = analyze_gyro(c, N_RECORD, LSB, TAU0, &o, coef, &res);
            print_message("sticky, bias %.2f LSB, %zu of %u at 0, mask %#x: rc %d, N %.4g [%.4g, "
                          "%.4g] %s, K %.4g [%.4g, %.4g] %s\n",
                          bias[b] / LSB, stuck, N_RECORD, mask, rc, res.term[TERM_N].estimate,
                          res.term[TERM_N].lo, res.term[TERM_N].hi,
                          verdict_name(res.term[TERM_N].verdict), res.term[TERM_K].estimate,
                          res.term[TERM_K].lo, res.term[TERM_K].hi,
                          verdict_name(res.term[TERM_K].verdict));
            assert_true(rc == 0 || rc == -ERANGE || rc == -EDOM);
            if (rc == 0) {
                assert_result_finite(&res);
                assert_true(res.term[TERM_N].estimate > 0.0);
            } else {
                assert_result_no_nan(&res);
            }
        }
        free(c);
    }
}

/*
 * A stuck output with a periodic toggle (one count up on 1 sample in 8: a vibration far
 * below one LSB riding on a rate next to a threshold): every window of a multiple of 8
 * samples holds the same sum, so the AVAR is EXACTLY 0 at m = 8, 16, ..., n/4 (12 of the
 * 15 octave points) and positive at m = 1, 2, 4 (both estimators, checked against the
 * oracle to 1e-14 relative). The fit must ignore the zeros
 * on its first pass and weight them by the model afterwards: no log(0), no NaN, finite
 * coefficients and chi2.
 */
static void test_extremes_periodic_zero_avar(void **state)
{
    (void)state;
    const size_t n = 65536;
    int16_t *c = malloc(n * sizeof *c);
    uint64_t m[32];
    struct avar_point p[32];
    assert_non_null(c);
    for (size_t i = 0; i < n; i++)
        c[i] = (int16_t)(i % 8 == 3 ? 101 : 100);
    size_t nm = avar_grid(AVAR_GRID_OCTAVE, 0, n / 4, m, ARRAY_LEN(m));
    assert_int_equal(nm, 15);
    for (int e = 0; e < 2; e++) {
        enum avar_estimator est = (enum avar_estimator)e;
        assert_int_equal(avar_counts(c, n, LSB, TAU0, est, m, nm, p), 0);
        size_t zeros = 0;
        for (size_t i = 0; i < nm; i++) {
            uint64_t cl;
            double want = oracle_avar(c, n, (size_t)m[i], est, &cl);
            assert_int_equal(p[i].clusters, cl);
            assert_rel(p[i].avar, want * LSB * LSB, 1e-14);
            if (m[i] >= 8)
                assert_true(p[i].avar == 0.0);
            else
                assert_true(p[i].avar > 0.0);
            zeros += p[i].avar == 0.0;
        }
        assert_int_equal(zeros, 12);
        for (unsigned mask = BIT(N); mask <= (BIT(N) | BIT(K) | BIT(B) | BIT(R) | BIT(Q));
             mask = mask * 2 + 1) {
            struct fit_options fo = {.mask = mask, .n_samples = n, .est = est};
            struct fit_result fr;
            int rc = fit_nnls(p, nm, TAU0, &fo, &fr);
            unsigned terms = (unsigned)__builtin_popcount(mask);
            /* 3 positive points: up to 3 terms can be fitted, more -> -EDOM */
            assert_int_equal(rc, terms <= 3 ? 0 : -EDOM);
            if (rc)
                continue;
            assert_int_equal(fr.points_used, nm);
            assert_true(isfinite(fr.chi2) && fr.chi2 >= 0.0);
            for (int t = 0; t < TERM_COUNT; t++)
                assert_true(isfinite(fr.coef[t]) && fr.coef[t] >= 0.0);
            assert_true(fr.active != 0);
        }
    }
    /* the whole analysis of that record: a finite result or a refusal, nothing else */
    struct analyze_options o = options(BIT(N) | BIT(Q), 20, 5);
    int rc = analyze_gyro(c, n, LSB, TAU0, &o, NULL, &res);
    print_message("periodic toggle: rc %d, N %.4g [%.4g, %.4g], Q %.4g [%.4g, %.4g]\n", rc,
                  res.term[TERM_N].estimate, res.term[TERM_N].lo, res.term[TERM_N].hi,
                  res.term[TERM_Q].estimate, res.term[TERM_Q].lo, res.term[TERM_Q].hi);
    assert_true(rc == 0 || rc == -EDOM);
    if (rc == 0)
        assert_result_finite(&res);
    else
        assert_result_no_nan(&res);
    free(c);
}

/*
 * fit_nnls() on a noiseless model curve with many exact zeros: N = 0.05 and K = 0.1 on the
 * 37-point grid of 10 per decade up to 8192 (n = 2^16), with 33 points set to 0 (the 4 left
 * positive: m = 1, 2, 6310, 7943). First the 4 positive points alone (the zeros made
 * unusable, clusters 0): the exact curve is recovered to 1e-9 relative (round-off of the
 * QR). Then with the zeros as points: they have no first-pass weight and get the model's
 * weight afterwards (fit.h), so they legitimately pull the coefficients down ("no variance
 * seen at these tau"); what must hold is the arithmetic: return 0, every point counted,
 * coefficients finite, >= 0 and not above the zero-free fit, chi2 finite, no NaN from a
 * log(0) or 1/0. With 1 positive point and two terms: -EDOM; with none: -ERANGE.
 */
static void test_extremes_fit_many_zero_points(void **state)
{
    (void)state;
    const double coef[TERM_COUNT] = {[TERM_N] = 0.05, [TERM_K] = 0.1};
    const unsigned mask = BIT(N) | BIT(K);
    const uint64_t n = 1u << 16;
    struct avar_point p[40];
    uint64_t m[40];
    /* 10 points per decade, m = 1 .. 7943 (duplicates of the rounding dropped: 37) */
    const size_t np = avar_grid(AVAR_GRID_PER_DECADE, 10, 8192, m, ARRAY_LEN(m));
    assert_int_equal(np, 37);
    for (size_t i = 0; i < np; i++)
        p[i] = (struct avar_point){m[i], (double)m[i] * TAU0, 0, 0.0};
    const size_t pos[] = {0, 1, 35, 36};
    for (size_t j = 0; j < ARRAY_LEN(pos); j++) {
        p[pos[j]].avar = model_avar(coef, mask, m[pos[j]], TAU0);
        p[pos[j]].clusters = n - 2 * m[pos[j]] + 1;
    }
    struct fit_options fo = {.mask = mask, .n_samples = n, .est = AVAR_OVERLAPPING};
    struct fit_result fr;
    assert_int_equal(fit_nnls(p, np, TAU0, &fo, &fr), 0);
    assert_int_equal(fr.points_used, 4);
    assert_rel(fr.coef[TERM_N], 0.05, 1e-9);
    assert_rel(fr.coef[TERM_K], 0.1, 1e-9);
    /* now the zeros count */
    for (size_t i = 0; i < np; i++)
        p[i].clusters = n - 2 * m[i] + 1;
    assert_int_equal(fit_nnls(p, np, TAU0, &fo, &fr), 0);
    print_message("4 positive + 33 zero points: N %.6g, K %.6g, chi2 %.4g\n", fr.coef[TERM_N],
                  fr.coef[TERM_K], fr.chi2);
    assert_int_equal(fr.points_used, np);
    assert_true(isfinite(fr.chi2) && fr.chi2 >= 0.0);
    for (int t = 0; t < TERM_COUNT; t++) {
        assert_true(isfinite(fr.coef[t]) && fr.coef[t] >= 0.0);
        assert_true(fr.coef[t] <= coef[t] * (1.0 + 1e-9));
    }
    assert_true(fr.active != 0);
    /* one positive point, two terms */
    for (size_t j = 1; j < ARRAY_LEN(pos); j++)
        p[pos[j]].avar = 0.0;
    assert_int_equal(fit_nnls(p, np, TAU0, &fo, &fr), -EDOM);
    for (int t = 0; t < TERM_COUNT; t++)
        assert_true(fr.coef[t] == 0.0);
    /* ... one term */
    fo.mask = BIT(N);
    assert_int_equal(fit_nnls(p, np, TAU0, &fo, &fr), 0);
    assert_true(isfinite(fr.coef[TERM_N]) && fr.coef[TERM_N] > 0.0 && isfinite(fr.chi2));
    /* no positive point at all */
    p[pos[0]].avar = 0.0;
    assert_int_equal(fit_nnls(p, np, TAU0, &fo, &fr), -ERANGE);
    fo.mask = BIT(N) | BIT(K) | BIT(B) | BIT(R) | BIT(Q);
    assert_int_equal(fit_nnls(p, np, TAU0, &fo, &fr), -ERANGE);
    assert_true(fr.chi2 == 0.0);
}

/* ---- constant input ---- */

/*
 * Every count 1234: the AVAR is exactly 0 at every m = 1..n/2, both estimators; the fit of
 * that curve says -ERANGE, and so does the analysis (counts, and the same record as
 * doubles: 1234 * LSB deg/s, and 0.1 deg/s, which is not a binary fraction).
 */
static void test_extremes_constant_input(void **state)
{
    (void)state;
    const size_t n = 4096;
    int16_t *c = malloc(n * sizeof *c);
    double *y = malloc(n * sizeof *y);
    uint64_t *m = malloc(n / 2 * sizeof *m);
    struct avar_point *p = malloc(n / 2 * sizeof *p);
    assert_true(c && y && m && p);
    for (size_t i = 0; i < n; i++)
        c[i] = 1234;
    size_t nm = avar_grid(AVAR_GRID_ALL, 0, n / 2, m, n / 2);
    assert_int_equal(nm, n / 2);
    for (int e = 0; e < 2; e++) {
        enum avar_estimator est = (enum avar_estimator)e;
        assert_int_equal(avar_counts(c, n, LSB, TAU0, est, m, nm, p), 0);
        for (size_t i = 0; i < nm; i++) {
            assert_true(p[i].avar == 0.0);
            assert_int_equal(p[i].clusters,
                             est == AVAR_OVERLAPPING ? n - 2 * m[i] + 1 : n / m[i] - 1);
        }
        for (unsigned mask = 1; mask <= TERM_IEEE; mask++) {
            struct fit_options fo = {.mask = mask, .n_samples = n, .est = est};
            struct fit_result fr;
            assert_int_equal(fit_nnls(p, nm, TAU0, &fo, &fr), -ERANGE);
        }
    }
    struct analyze_options o = options(BIT(N) | BIT(K), 20, 3);
    const double inj[TERM_COUNT] = {[TERM_N] = N_WHITE, [TERM_K] = 0.1};
    assert_int_equal(analyze_gyro(c, n, LSB, TAU0, &o, inj, &res), -ERANGE);
    assert_rel(res.mean_dps, 1234 * LSB, 1e-15);
    assert_result_no_nan(&res);
    o.est = AVAR_NON_OVERLAPPING;
    assert_int_equal(analyze_gyro(c, n, LSB, TAU0, &o, inj, &res), -ERANGE);
    assert_result_no_nan(&res);

    const double vals[] = {1234 * LSB, 0.1, -1e-300, 1e300};
    for (size_t v = 0; v < ARRAY_LEN(vals); v++) {
        for (size_t i = 0; i < n; i++)
            y[i] = vals[v];
        for (int e = 0; e < 2; e++) {
            enum avar_estimator est = (enum avar_estimator)e;
            assert_int_equal(avar_rate(y, n, TAU0, est, m, nm, p), 0);
            for (size_t i = 0; i < nm; i++)
                assert_true(p[i].avar == 0.0 && p[i].clusters > 0);
            struct analyze_record rec = {.rate = y, .n = n, .tau0 = TAU0};
            o.est = est;
            assert_int_equal(analyze_record(&rec, &o, inj, &res), -ERANGE);
            assert_result_no_nan(&res);
            assert_true(res.mean_dps == vals[v]);
        }
    }
    free(c);
    free(y);
    free(m);
    free(p);
}

/* ---- saturation ---- */

/*
 * White noise (N 0.05, per-sample sigma 0.8 deg/s) with a bias of +500 deg/s on samples
 * 8000..11999 and -500 deg/s on 20000..20999: beyond the +-4368 LSB (+-320 deg/s)
 * saturation, so those 5000 samples come out as +-4368 with the over-range flag and are
 * marked AVAR_MISSING. The rest (27768 samples) gives:
 *   - N inside its own interval, the interval tight (hi/lo < 1.05: identifiable);
 *   - N within 3 % of N_eff (the sd of the estimate is 0.42 % here, measured over 200
 *     seeds: 3 % is 7 sd) and within 1 % of the estimate from the same noise without the
 *     saturated stretches (the two share 85 % of their samples: the sd of the ratio is
 *     ~0.2 %);
 *   - a mean of the used samples near 0 (the saturated ones would pull it to +29 deg/s).
 * Whether N_eff lies in this one seed's 95 % interval is a 5 % coin (coverage over 200
 * seeds, bootstrap 100: 187/200 with the stretches, 191/200 without): printed, not
 * asserted. The same counts with the saturated samples left in (unmarked +-4368) must not
 * pass.
 */
static void test_extremes_saturated_stretches(void **state)
{
    (void)state;
    const double coef[TERM_COUNT] = {[TERM_N] = N_WHITE};
    double *rate = make_rate(BIT(N), coef, 0.0, TAU0, 11, N_RECORD);
    size_t over;
    int16_t *clean = quantize(rate, N_RECORD, &over);
    assert_int_equal(over, 0);
    struct analyze_options o = options(BIT(N), 40, 3);
    assert_int_equal(analyze_gyro(clean, N_RECORD, LSB, TAU0, &o, coef, &res), 0);
    double n_clean = res.term[TERM_N].estimate;

    for (size_t i = 8000; i < 12000; i++)
        rate[i] += 500.0;
    for (size_t i = 20000; i < 21000; i++)
        rate[i] -= 500.0;
    int16_t *c = quantize(rate, N_RECORD, &over);
    assert_int_equal(over, 5000);
    double n_eff = analyze_effective_n(N_WHITE, LSB, TAU0);
    assert_int_equal(analyze_gyro(c, N_RECORD, LSB, TAU0, &o, coef, &res), 0);
    const struct analyze_term *t = &res.term[TERM_N];
    print_message("saturated stretches: N %.6g [%.6g, %.6g] %s, N_eff %.6g, unsaturated %.6g, "
                  "mean %.4g\n",
                  t->estimate, t->lo, t->hi, verdict_name(t->verdict), n_eff, n_clean,
                  res.mean_dps);
    assert_result_finite(&res);
    assert_int_equal(res.samples, N_RECORD);
    assert_int_equal(res.missing, 5000);
    assert_true(t->lo <= t->estimate && t->estimate <= t->hi);
    assert_true(t->hi / t->lo < 1.05);
    assert_int_not_equal(t->verdict, VERDICT_UNIDENTIFIABLE);
    assert_rel(t->estimate, n_eff, 0.03);
    assert_rel(t->estimate, n_clean, 0.01);
    assert_abs(res.mean_dps, 0.0, 0.03);

    /* the saturated samples kept as counts: the steps of 4368 LSB swamp the white noise */
    for (size_t i = 0; i < N_RECORD; i++)
        if (c[i] == AVAR_MISSING)
            c[i] = (int16_t)(rate[i] > 0.0 ? SAT : -SAT);
    assert_int_equal(analyze_gyro(c, N_RECORD, LSB, TAU0, &o, coef, &res), 0);
    print_message("saturation unmarked: N %.6g [%.6g, %.6g] -> %s\n", res.term[TERM_N].estimate,
                  res.term[TERM_N].lo, res.term[TERM_N].hi, verdict_name(res.verdict));
    assert_int_not_equal(res.verdict, VERDICT_PASS);
    free(rate);
    free(clean);
    free(c);
}

/*
 * Saturated all the time (+-500 deg/s on every sample, N on top): every sample is lost,
 * -EDOM (no usable samples); fed unmarked (every count at +-4368, what a host ignoring the
 * over-range flag would see) it is constant, -ERANGE. Never a pass.
 */
static void test_extremes_saturated_always(void **state)
{
    (void)state;
    const double coef[TERM_COUNT] = {[TERM_N] = N_WHITE};
    const double bias[] = {500.0, -500.0};
    for (size_t b = 0; b < ARRAY_LEN(bias); b++) {
        double *rate = make_rate(BIT(N), coef, bias[b], TAU0, 17, N_RECORD);
        size_t over;
        int16_t *c = quantize(rate, N_RECORD, &over);
        assert_int_equal(over, N_RECORD);
        struct analyze_options o = options(BIT(N), 20, 3);
        assert_int_equal(analyze_gyro(c, N_RECORD, LSB, TAU0, &o, coef, &res), -EDOM);
        assert_int_equal(res.missing, N_RECORD);
        assert_int_not_equal(res.verdict, VERDICT_PASS);
        for (size_t i = 0; i < N_RECORD; i++)
            c[i] = (int16_t)(bias[b] > 0 ? SAT : -SAT);
        assert_int_equal(analyze_gyro(c, N_RECORD, LSB, TAU0, &o, coef, &res), -ERANGE);
        assert_int_not_equal(res.verdict, VERDICT_PASS);
        assert_result_no_nan(&res);
        free(rate);
        free(c);
    }
}

/*
 * A rate ramp into saturation: R = 8 deg/s^2 with N 0.05 over 128 s at 256 Hz; the rate
 * crosses 320 deg/s at t = 40 s (sample 10240; the noise gets there a little earlier), so
 * 69 % of the record is over range and lost. The analyzable part gives finite numbers for
 * N and R, R within 10 % of the injected value (the ramp dominates the long-tau points).
 * Note: the bootstrap re-simulates the fitted ramp on top of the measured mean (~160
 * deg/s here, printed), so its replicas saturate about twice as early as the record; the
 * intervals come out wider than the record's own information, not narrower.
 */
static void test_extremes_ramp_into_saturation(void **state)
{
    (void)state;
    const double coef[TERM_COUNT] = {[TERM_N] = N_WHITE, [TERM_R] = 8.0};
    double *rate = make_rate(BIT(N) | BIT(R), coef, 0.0, TAU0, 23, N_RECORD);
    size_t over;
    int16_t *c = quantize(rate, N_RECORD, &over);
    size_t first = 0;
    while (first < N_RECORD && c[first] != AVAR_MISSING)
        first++;
    print_message("ramp: %zu of %u over range, first at %zu\n", over, N_RECORD, first);
    assert_true(first > 10000 && first < 10500);
    assert_true(over > N_RECORD * 6 / 10);
    struct analyze_options o = options(BIT(N) | BIT(R), 40, 3);
    int rc = analyze_gyro(c, N_RECORD, LSB, TAU0, &o, coef, &res);
    print_message("ramp: rc %d, N %.5g [%.5g, %.5g], R %.5g [%.5g, %.5g], mean %.4g deg/s\n", rc,
                  res.term[TERM_N].estimate, res.term[TERM_N].lo, res.term[TERM_N].hi,
                  res.term[TERM_R].estimate, res.term[TERM_R].lo, res.term[TERM_R].hi,
                  res.mean_dps);
    assert_int_equal(rc, 0);
    assert_result_finite(&res);
    assert_int_equal(res.missing, over);
    assert_rel(res.term[TERM_R].estimate, 8.0, 0.1);
    assert_true(res.term[TERM_N].estimate > 0.0);
    free(rate);
    free(c);
}

/* ---- sample rates ---- */

/*
 * The same counts read as sampled at 0.1 Hz .. 8192 Hz. The AVAR of counts does not depend
 * on tau0 at fixed m: identical values and cluster counts (==), tau_s = m tau0 exactly.
 * The fit of the same curve scales exactly as the basis does: N^2 = AVAR m tau0, so
 * N(tau0) = N(1 s) sqrt(tau0), and K^2 (2m^2+1) tau0 / (6m) = AVAR, so K(tau0) =
 * K(1 s) / sqrt(tau0); checked to 1e-9 relative (round-off of the QR and of the basis).
 * The whole analysis (bootstrap 20) too: estimates and interval bounds to 1e-9 (the
 * replicas are generated with the same per-sample sigma, so they are the same counts).
 */
static void test_extremes_sample_rates(void **state)
{
    (void)state;
    const double tau0s[] = {10.0, 1.0, 0.1, 1.0 / 256.0, 1e-3, 1.0 / 8192.0};
    const double coef[TERM_COUNT] = {[TERM_N] = N_WHITE, [TERM_K] = 0.1};
    const size_t n = 16384;
    int16_t *c = make_counts(BIT(N) | BIT(K), coef, 0.0, 7, n);
    uint64_t m[32];
    size_t nm = avar_grid(AVAR_GRID_OCTAVE, 0, n / 4, m, ARRAY_LEN(m));
    struct avar_point ref[32], p[32];
    struct fit_result fref[2], fr;
    struct analyze_term aref[2];
    assert_int_equal(avar_counts(c, n, LSB, 1.0, AVAR_OVERLAPPING, m, nm, ref), 0);
    for (int j = 0; j < 2; j++) {
        struct fit_options fo = {.mask = j ? BIT(N) | BIT(K) : BIT(N), .n_samples = n};
        assert_int_equal(fit_nnls(ref, nm, 1.0, &fo, &fref[j]), 0);
    }
    assert_true(fref[1].coef[TERM_K] > 0.0);
    struct analyze_options o = options(BIT(N) | BIT(K), 20, 9);
    assert_int_equal(analyze_gyro(c, n, LSB, 1.0, &o, NULL, &res), 0);
    assert_result_finite(&res);
    aref[0] = res.term[TERM_N];
    aref[1] = res.term[TERM_K];
    for (size_t s = 0; s < ARRAY_LEN(tau0s); s++) {
        double tau0 = tau0s[s];
        assert_int_equal(avar_counts(c, n, LSB, tau0, AVAR_OVERLAPPING, m, nm, p), 0);
        for (size_t i = 0; i < nm; i++) {
            assert_true(p[i].avar == ref[i].avar);
            assert_int_equal(p[i].clusters, ref[i].clusters);
            assert_true(p[i].tau_s == (double)m[i] * tau0);
        }
        for (int j = 0; j < 2; j++) {
            struct fit_options fo = {.mask = j ? BIT(N) | BIT(K) : BIT(N), .n_samples = n};
            assert_int_equal(fit_nnls(p, nm, tau0, &fo, &fr), 0);
            assert_rel(fr.coef[TERM_N], fref[j].coef[TERM_N] * sqrt(tau0), 1e-9);
            assert_rel(fr.coef[TERM_K], fref[j].coef[TERM_K] / sqrt(tau0), 1e-9);
            assert_int_equal(fr.points_used, fref[j].points_used);
            assert_rel(fr.chi2, fref[j].chi2, 1e-9);
        }
        /* the whole analysis at the two ends of the range, against 1 s */
        if (s != 0 && s != ARRAY_LEN(tau0s) - 1)
            continue;
        assert_int_equal(analyze_gyro(c, n, LSB, tau0, &o, NULL, &res), 0);
        assert_result_finite(&res);
        for (int j = 0; j < 2; j++) {
            const struct analyze_term *t = &res.term[j ? TERM_K : TERM_N];
            double f = j ? 1.0 / sqrt(tau0) : sqrt(tau0);
            print_message("tau0 %g: %s %.6g [%.6g, %.6g] (1 s: %.6g [%.6g, %.6g] x %.6g)\n", tau0,
                          j ? "K" : "N", t->estimate, t->lo, t->hi, aref[j].estimate, aref[j].lo,
                          aref[j].hi, f);
            assert_rel(t->estimate, aref[j].estimate * f, 1e-9);
            assert_rel(t->lo, aref[j].lo * f, 1e-9);
            assert_rel(t->hi, aref[j].hi * f, 1e-9);
        }
    }
    free(c);
}

/* ---- tau up to n/2 ---- */

/*
 * The largest cluster sizes. Overlapping, m = floor(n/2): one cluster for even n, two for
 * odd n; non-overlapping m = n/2: one cluster (floor(n/m) - 1 = 1); both finite and equal
 * to the oracle (1e-13 relative). m = n/2 + 1 and m = 2^64 - 1: clusters 0, AVAR NaN, no
 * crash (counts and rates). A lost sample inside the one cluster: clusters 0. The analysis
 * with the non-overlapping estimator runs its octave grid to m = n/2 (one cluster) and
 * reports finite numbers.
 */
static void test_extremes_tau_half_record(void **state)
{
    (void)state;
    const size_t sizes[] = {1000, 1001, 4096, 65537};
    for (size_t s = 0; s < ARRAY_LEN(sizes); s++) {
        size_t n = sizes[s];
        int16_t *c = test_random_counts(n, 8191, 100 + s);
        double *y = malloc(n * sizeof *y);
        assert_non_null(y);
        for (size_t i = 0; i < n; i++)
            y[i] = c[i] * LSB;
        const uint64_t m[] = {n / 2, n / 2 + 1, UINT64_MAX, (n - 1) / 2};
        struct avar_point p[4], q[4];
        for (int e = 0; e < 2; e++) {
            enum avar_estimator est = (enum avar_estimator)e;
            assert_int_equal(avar_counts(c, n, LSB, TAU0, est, m, 4, p), 0);
            assert_int_equal(avar_rate(y, n, TAU0, est, m, 4, q), 0);
            for (size_t i = 0; i < 4; i++) {
                uint64_t cl = 0;
                double want = m[i] <= n / 2 ? oracle_avar(c, n, (size_t)m[i], est, &cl) : NAN;
                assert_int_equal(p[i].clusters, cl);
                assert_int_equal(q[i].clusters, cl);
                if (cl == 0) {
                    assert_true(isnan(p[i].avar) && isnan(q[i].avar));
                    continue;
                }
                assert_true(isfinite(p[i].avar) && isfinite(q[i].avar));
                assert_rel(p[i].avar, want * LSB * LSB, 1e-13);
                assert_rel(q[i].avar, want * LSB * LSB, 1e-13);
            }
            uint64_t one = est == AVAR_OVERLAPPING ? n - 2 * (n / 2) + 1 : 1;
            assert_int_equal(p[0].clusters, one);
            assert_int_equal(p[1].clusters, 0);
            assert_int_equal(p[2].clusters, 0);
        }
        /* a lost sample in the middle: the one overlapping cluster at m = n/2 is gone */
        c[n / 2] = AVAR_MISSING;
        assert_int_equal(avar_counts(c, n, LSB, TAU0, AVAR_OVERLAPPING, m, 1, p), 0);
        assert_int_equal(p[0].clusters, 0); /* odd n: both clusters span sample n/2 */
        assert_true(isnan(p[0].avar));
        free(c);
        free(y);
    }
    /* the analysis on the non-overlapping octave grid up to n/2 */
    const size_t n = 4096;
    const double coef[TERM_COUNT] = {[TERM_N] = N_WHITE};
    int16_t *c = make_counts(BIT(N), coef, 0.0, 3, n);
    struct analyze_options o = options(BIT(N), 20, 3);
    o.est = AVAR_NON_OVERLAPPING;
    assert_int_equal(analyze_gyro(c, n, LSB, TAU0, &o, coef, &res), 0);
    assert_int_equal(res.npts, 12);
    assert_int_equal(res.pts[11].m, n / 2);
    assert_int_equal(res.pts[11].clusters, 1);
    assert_result_finite(&res);
    assert_rel(res.term[TERM_N].estimate, analyze_effective_n(N_WHITE, LSB, TAU0), 0.05);
    free(c);
}

/* ---- coefficients spanning many decades ---- */

/* Analyze the rate record of N, K = @coef (tau0 1 s, 32768 samples, seed 5). */
static void analyze_decades(const double coef[TERM_COUNT], struct analyze_result *r)
{
    const size_t n = N_RECORD;
    double *y = make_rate(BIT(N) | BIT(K), coef, 0.0, 1.0, 5, n);
    struct analyze_record rec = {.rate = y, .n = n, .tau0 = 1.0};
    struct analyze_options o = options(BIT(N) | BIT(K), 20, 13);
    assert_int_equal(analyze_record(&rec, &o, coef, r), 0);
    assert_result_finite(r);
    free(y);
}

/*
 * Rate records (counts cannot resolve these): N = 1e-6 deg/sqrt(s) with K = 1e-9
 * deg/s/sqrt(s) at 1 Hz for 32768 s (the N-K crossover sqrt(3) N / K = 1732 s lies inside),
 * and the same seed scaled by 1e8 (N = 1e2, K = 1e-1). Every estimate and bound scales by
 * 1e8 to 1e-9 relative (the 1e8 scaling itself rounds each sample), N lands within 3 % of
 * the injected value (32768 samples of white noise: ~1 %), and with a power-of-two scale
 * (2^-300: N ~ 5e-97, AVAR ~ 1e-193; and 2^+300: N ~ 2e84, AVAR ~ 4e168) the result is the
 * scaled one EXACTLY: every step of the chain is then exact scaling, so anything that
 * underflowed, overflowed or had an absolute threshold would show.
 */
static void test_extremes_decades(void **state)
{
    (void)state;
    const double base[TERM_COUNT] = {[TERM_N] = 1e-6, [TERM_K] = 1e-9};
    const double big[TERM_COUNT] = {[TERM_N] = 1e2, [TERM_K] = 1e-1};
    static struct analyze_result a, b;
    analyze_decades(base, &a);
    analyze_decades(big, &b);
    for (int t = TERM_N; t <= TERM_K; t++) {
        print_message("%s: %.6g [%.6g, %.6g] %s; x1e8: %.6g [%.6g, %.6g] %s\n", t ? "K" : "N",
                      a.term[t].estimate, a.term[t].lo, a.term[t].hi,
                      verdict_name(a.term[t].verdict), b.term[t].estimate, b.term[t].lo,
                      b.term[t].hi, verdict_name(b.term[t].verdict));
        assert_true(a.term[t].estimate > 0.0);
        assert_rel(b.term[t].estimate, 1e8 * a.term[t].estimate, 1e-9);
        assert_rel(b.term[t].lo, 1e8 * a.term[t].lo, 1e-9);
        assert_rel(b.term[t].hi, 1e8 * a.term[t].hi, 1e-9);
        assert_int_equal(b.term[t].verdict, a.term[t].verdict);
    }
    assert_rel(a.term[TERM_N].estimate, 1e-6, 0.03);
    assert_rel(b.term[TERM_N].estimate, 1e2, 0.03);
    for (size_t i = 0; i < a.npts; i++)
        assert_rel(b.pts[i].avar, 1e16 * a.pts[i].avar, 1e-9);

    const int ex[] = {-300, 300};
    for (size_t e = 0; e < ARRAY_LEN(ex); e++) {
        double sc[TERM_COUNT] = {
            [TERM_N] = ldexp(base[TERM_N], ex[e]), [TERM_K] = ldexp(base[TERM_K], ex[e])};
        analyze_decades(sc, &b);
        for (int t = TERM_N; t <= TERM_K; t++) {
            assert_true(b.term[t].estimate == ldexp(a.term[t].estimate, ex[e]));
            assert_true(b.term[t].lo == ldexp(a.term[t].lo, ex[e]));
            assert_true(b.term[t].hi == ldexp(a.term[t].hi, ex[e]));
            assert_int_equal(b.term[t].verdict, a.term[t].verdict);
        }
        for (size_t i = 0; i < a.npts; i++)
            assert_true(b.pts[i].avar == ldexp(a.pts[i].avar, 2 * ex[e]));
        assert_true(b.fit.chi2 == a.fit.chi2);
    }
}

/* ---- huge counts sums ---- */

/* Exact sum of D_k^2 (u128) and the cluster count, from int64 prefix sums. */
static u128 exact_sum(const int16_t *c, size_t n, size_t m, enum avar_estimator est, uint64_t *cl)
{
    int64_t *th = malloc((n + 1) * sizeof *th);
    size_t step = est == AVAR_OVERLAPPING ? 1 : m;
    u128 s = 0;
    assert_non_null(th);
    th[0] = 0;
    for (size_t i = 0; i < n; i++)
        th[i + 1] = th[i] + c[i];
    *cl = 0;
    for (size_t k = 0; k + 2 * m <= n; k += step, (*cl)++) {
        int64_t d = th[k + 2 * m] - 2 * th[k + m] + th[k];
        uint64_t u = d < 0 ? (uint64_t)0 - (uint64_t)d : (uint64_t)d;
        s += (u128)u * u;
    }
    free(th);
    return s;
}

/* The rational S / (2 m^2 C) times lsb^2, rounded once the way avar.h says (its own
 * conversion, tested against Python fractions in test_avar). */
static double rounded(u128 s, uint64_t m, uint64_t cl, double lsb)
{
    const uint64_t w[3] = {(uint64_t)s, (uint64_t)(s >> 64), 0};
    return avar_counts_value(w, m, cl, lsb);
}

/*
 * 2^24 samples in blocks of p = 2^22: +8191, -8191, +8191, -8191. At m = p the second
 * differences reach 2 * 8191 * 2^22 ~ 2^36 (squares ~ 2^72, sum ~ 2^94: beyond 64 bits and
 * beyond the long double mantissa). Closed form, overlapping, m = p: with j = k mod p,
 * D_k^2 = 4 a^2 (p - 2j)^2 for k = 0 .. n - 2p, so
 *   S = 4 a^2 [(n/p - 2) T + p^2],  T = sum_{j<p} (p - 2j)^2 = p^3 - 2p^2(p-1) + 4 p(p-1)(2p-1)/6
 * (integers, u128); non-overlapping m = p: 3 clusters of D = -+2ap, AVAR = 2 a^2 lsb^2
 * exactly; m = 2p (a whole period in each half): every D = 0, AVAR exactly 0. avar_counts
 * must equal the closed form rounded as above bit for bit, and the prefix-sum oracle's
 * integer S (also at m = p/2 + 1, 3p/2 and n/2) bit for bit.
 */
static void test_extremes_huge_sums(void **state)
{
    (void)state;
    const size_t n = (size_t)1 << 24, p = (size_t)1 << 22;
    const int64_t a = 8191;
    int16_t *c = malloc(n * sizeof *c);
    assert_non_null(c);
    for (size_t i = 0; i < n; i++)
        c[i] = (int16_t)((i / p) % 2 ? -a : a);

    u128 P = p, A2 = (u128)(a * a);
    u128 T = P * P * P - 2 * P * P * (P - 1) + 4 * (P * (P - 1) * (2 * P - 1) / 6);
    u128 S = 4 * A2 * ((u128)(n / p - 2) * T + P * P);
    uint64_t C = n - 2 * p + 1;

    const uint64_t m[] = {p, 2 * p, p / 2 + 1, 3 * p / 2, n / 2};
    struct avar_point o[ARRAY_LEN(m)], q[ARRAY_LEN(m)];
    assert_int_equal(avar_counts(c, n, LSB, 1.0, AVAR_OVERLAPPING, m, ARRAY_LEN(m), o), 0);
    assert_int_equal(avar_counts(c, n, LSB, 1.0, AVAR_NON_OVERLAPPING, m, ARRAY_LEN(m), q), 0);
    assert_int_equal(o[0].clusters, C);
    assert_true(o[0].avar == rounded(S, p, C, LSB));
    assert_int_equal(q[0].clusters, 3);
    assert_true(q[0].avar == rounded((u128)12 * A2 * P * P, p, 3, LSB));
    assert_true(q[0].avar == (double)(2.0L * (long double)(a * a) * LSB * LSB));
    assert_true(o[1].avar == 0.0 && o[1].clusters == n - 4 * p + 1);
    assert_true(q[1].avar == 0.0 && q[1].clusters == 1);
    print_message("2^24 x +-8191, m = 2^22: S = %.17Lg (2^%.2Lf), AVAR %.17g (deg/s)^2\n",
                  (long double)S, log2l((long double)S), o[0].avar);
    for (size_t i = 0; i < ARRAY_LEN(m); i++) {
        uint64_t cl;
        u128 s = exact_sum(c, n, (size_t)m[i], AVAR_OVERLAPPING, &cl);
        if (i == 0)
            assert_true(s == S);
        assert_int_equal(o[i].clusters, cl);
        assert_true(o[i].avar == rounded(s, m[i], cl, LSB));
        s = exact_sum(c, n, (size_t)m[i], AVAR_NON_OVERLAPPING, &cl);
        assert_int_equal(q[i].clusters, cl);
        assert_true(q[i].avar == rounded(s, m[i], cl, LSB));
    }
    free(c);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_extremes_sub_lsb_constant),
        cmocka_unit_test(test_extremes_sub_lsb_sticky),
        cmocka_unit_test(test_extremes_periodic_zero_avar),
        cmocka_unit_test(test_extremes_fit_many_zero_points),
        cmocka_unit_test(test_extremes_constant_input),
        cmocka_unit_test(test_extremes_saturated_stretches),
        cmocka_unit_test(test_extremes_saturated_always),
        cmocka_unit_test(test_extremes_ramp_into_saturation),
        cmocka_unit_test(test_extremes_sample_rates),
        cmocka_unit_test(test_extremes_tau_half_record),
        cmocka_unit_test(test_extremes_decades),
        cmocka_unit_test(test_extremes_huge_sums),
    };
    return cmocka_run_group_tests_name("extremes", tests, NULL, NULL);
}

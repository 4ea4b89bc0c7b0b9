/*
 * test_fit.c - the weighted NNLS fit (analysis/fit.c): exact recovery from noiseless model
 * curves (single and many-decade coefficient sets), absent and negative terms, scale
 * invariance, argument errors, skipped points, a seeded white-noise statistical check, and
 * B's small-m excess (model.h): exact recovery and a seeded check on the B generator.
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
#include "analysis/fit.h"
#include "analysis/model.h"
#include "sim/adis.h"
#include "sim/noise.h"
#include "core/terms.h"

#define MAXPTS 64
#define BIT(t) TERM_BIT(TERM_##t)

/* The "bench" coefficient set: with tau0 = 1/256 s and m = 1..2^20 each term dominates a
 * stretch of the grid (Q below 0.03 s, N to ~90 s, K, then R beyond ~2000 s), B is a
 * 7 % plateau at the N/K crossing. */
static const double bench_coef[TERM_COUNT] = {
    [TERM_N] = 0.05, [TERM_K] = 1e-3, [TERM_B] = 0.003, [TERM_R] = 3e-5, [TERM_Q] = 0.006,
};

/* Octave grid m = 1..2^log2_max, exact model AVAR, overlapping cluster counts. */
static size_t make_curve(const double *coef, unsigned mask, double tau0, uint64_t n_samples,
                         unsigned log2_max, struct avar_point *pts)
{
    size_t k = 0;
    for (unsigned e = 0; e <= log2_max; e++, k++) {
        uint64_t m = UINT64_C(1) << e;
        pts[k] = (struct avar_point){m, (double)m * tau0, n_samples - 2 * m + 1,
                                     model_avar(coef, mask, m, tau0)};
    }
    return k;
}

static struct fit_options opts(unsigned mask, uint64_t n_samples)
{
    return (struct fit_options){.mask = mask, .n_samples = n_samples, .est = AVAR_OVERLAPPING};
}

/* Largest share of the total AVAR that term t has on the curve. */
static double max_share(const double *coef, enum term t, double tau0, unsigned log2_max)
{
    double best = 0.0;
    for (unsigned e = 0; e <= log2_max; e++) {
        uint64_t m = UINT64_C(1) << e;
        double v = coef[t] * coef[t] * model_basis(t, m, tau0);
        double s = v / model_avar(coef, TERM_IEEE, m, tau0);
        best = s > best ? s : best;
    }
    return best;
}

static void check_exact(const double *coef, unsigned mask, double tau0, uint64_t n_samples,
                        unsigned log2_max)
{
    struct avar_point pts[MAXPTS];
    size_t n = make_curve(coef, mask, tau0, n_samples, log2_max, pts);
    struct fit_options o = opts(mask, n_samples);
    struct fit_result r;
    assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), 0);
    assert_int_equal(r.active, mask);
    assert_int_equal(r.points_used, n);
    assert_true(r.chi2 >= 0.0 && r.chi2 < 1e-12);
    for (int t = 0; t < TERM_COUNT; t++)
        assert_rel(r.coef[t], (mask & TERM_BIT(t)) ? coef[t] : 0.0, 1e-9);
}

/* (a) noiseless curves recover every coefficient. */
static void test_fit_exact_masks(void **state)
{
    (void)state;
    const unsigned masks[] = {BIT(N), BIT(N) | BIT(K), BIT(N) | BIT(K) | BIT(R),
                              BIT(N) | BIT(B) | BIT(K), TERM_IEEE};
    for (size_t k = 0; k < sizeof masks / sizeof masks[0]; k++)
        check_exact(bench_coef, masks[k], 1.0 / 256.0, UINT64_C(1) << 22, 20);
}

/* (b1) tau0 = 1 ms, tau to 1.07e6 s: each term dominates somewhere though the
 * coefficients span 1e-12..2e-8 and the basis 18 decades. */
static void test_fit_exact_wide_dominant(void **state)
{
    (void)state;
    const double tau0 = 1e-3;
    const double coef[TERM_COUNT] = {[TERM_Q] = 1.3e-9,
                                     [TERM_N] = 2.2e-8,
                                     [TERM_B] = 1.07e-8,
                                     [TERM_K] = 3.9e-10,
                                     [TERM_R] = 1e-12};
    for (int t = 0; t <= TERM_Q; t++)
        assert_true(max_share(coef, (enum term)t, tau0, 30) > 0.5);
    check_exact(coef, TERM_IEEE, tau0, UINT64_C(1) << 32, 30);
}

/* (b2) B = 1e-12 and R = 1e-18 are buried (share < 1e-9): only N, Q, K are identifiable;
 * the buried ones must come out finite and >= 0 and must not spoil the others. */
static void test_fit_exact_wide_buried(void **state)
{
    (void)state;
    const double tau0 = 1e-3;
    const double coef[TERM_COUNT] = {
        [TERM_N] = 1e-3, [TERM_Q] = 1e-5, [TERM_K] = 1e-9, [TERM_B] = 1e-12, [TERM_R] = 1e-18};
    const unsigned ident = BIT(N) | BIT(Q) | BIT(K);
    struct avar_point pts[MAXPTS];
    size_t n = make_curve(coef, TERM_IEEE, tau0, UINT64_C(1) << 32, 30, pts);
    struct fit_options o = opts(TERM_IEEE, UINT64_C(1) << 32);
    struct fit_result r;
    assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), 0);
    for (int t = 0; t < TERM_COUNT; t++) {
        double share = max_share(coef, (enum term)t, tau0, 30);
        if (ident & TERM_BIT(t)) {
            assert_true(share > 0.1);
            assert_rel(r.coef[t], coef[t], 1e-9);
        } else {
            assert_true(share < 1e-9);
            assert_true(isfinite(r.coef[t]) && r.coef[t] >= 0.0);
        }
    }
}

/* (c) R in the mask, not in the data: R ~ 0 at the scale where it would show. */
static void test_fit_absent_term(void **state)
{
    (void)state;
    const double tau0 = 1.0 / 256.0;
    struct avar_point pts[MAXPTS];
    size_t n = make_curve(bench_coef, BIT(N) | BIT(K), tau0, UINT64_C(1) << 22, 20, pts);
    struct fit_options o = opts(BIT(N) | BIT(K) | BIT(R), UINT64_C(1) << 22);
    struct fit_result r;
    assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), 0);
    assert_rel(r.coef[TERM_N], bench_coef[TERM_N], 1e-9);
    assert_rel(r.coef[TERM_K], bench_coef[TERM_K], 1e-9);
    /* the R that would equal the whole AVAR at the longest tau */
    double tau_max = pts[n - 1].tau_s;
    double r_scale = sqrt(2.0 * pts[n - 1].avar) / tau_max;
    assert_true(r.coef[TERM_R] >= 0.0 && r.coef[TERM_R] <= 1e-6 * r_scale);
}

/* (d) data = N,K model minus a constant: the unconstrained solution has B^2 < 0 (the data
 * are exactly N^2/tau + K^2 basis_K + x_B basis_B with x_B = -d / basis_B), so the NNLS
 * must clamp B to exactly 0 and keep N, K. */
static void test_fit_negative_clamped(void **state)
{
    (void)state;
    const double tau0 = 1.0 / 256.0;
    struct avar_point pts[MAXPTS];
    size_t n = make_curve(bench_coef, BIT(N) | BIT(K), tau0, UINT64_C(1) << 22, 20, pts);
    double lo = INFINITY;
    for (size_t i = 0; i < n; i++)
        lo = pts[i].avar < lo ? pts[i].avar : lo;
    for (size_t i = 0; i < n; i++)
        pts[i].avar -= 0.05 * lo;
    struct fit_options o = opts(BIT(N) | BIT(B) | BIT(K), UINT64_C(1) << 22);
    struct fit_result r;
    assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), 0);
    assert_true(r.coef[TERM_B] == 0.0);
    assert_int_equal(r.active, BIT(N) | BIT(K));
    assert_true(r.coef[TERM_N] > 0.0 && r.coef[TERM_K] > 0.0);
    assert_rel(r.coef[TERM_N], bench_coef[TERM_N], 0.05);
    assert_rel(r.coef[TERM_K], bench_coef[TERM_K], 0.05);
}

/* (d) short grids, all five terms in the mask for data of two or three: the terms
 * missing from the data have a positive gradient at 0, enter the passive set on the way
 * and must be stepped back out (an unconstrained solve would make them negative, i.e.
 * NaN coefficients). They end at 0 or at rounding level (share of the AVAR <= 1e-10 at
 * every point); the present terms are recovered. */
static void test_fit_backtrack_exact(void **state)
{
    (void)state;
    const double tau0 = 1.0 / 256.0;
    const struct {
        unsigned data, log2_max;
    } cases[] = {
        {BIT(K) | BIT(B) | BIT(Q), 6},
        {BIT(N) | BIT(K) | BIT(Q), 7},
        {BIT(K) | BIT(Q), 6},
        {BIT(B) | BIT(Q), 4},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        struct avar_point pts[MAXPTS];
        unsigned data = cases[k].data;
        size_t n = make_curve(bench_coef, data, tau0, UINT64_C(1) << 22, cases[k].log2_max, pts);
        struct fit_options o = opts(TERM_IEEE, UINT64_C(1) << 22);
        struct fit_result r;
        assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), 0);
        assert_int_equal(r.active & data, data);
        for (int t = 0; t <= TERM_Q; t++) {
            if (data & TERM_BIT(t)) {
                assert_rel(r.coef[t], bench_coef[t], 1e-8);
                continue;
            }
            assert_true(isfinite(r.coef[t]) && r.coef[t] >= 0.0);
            for (size_t i = 0; i < n; i++)
                assert_true(r.coef[t] * r.coef[t] * model_basis((enum term)t, pts[i].m, tau0) <=
                            1e-10 * pts[i].avar);
        }
    }
}

/* (e) AVAR x s -> coefficients x sqrt(s). */
static void test_fit_scaling(void **state)
{
    (void)state;
    const double tau0 = 1.0 / 256.0, scale[] = {1e-20, 1e20};
    struct avar_point pts[MAXPTS], sc[MAXPTS];
    size_t n = make_curve(bench_coef, TERM_IEEE, tau0, UINT64_C(1) << 22, 20, pts);
    struct fit_options o = opts(TERM_IEEE, UINT64_C(1) << 22);
    struct fit_result r0, r;
    assert_int_equal(fit_nnls(pts, n, tau0, &o, &r0), 0);
    for (size_t k = 0; k < 2; k++) {
        for (size_t i = 0; i < n; i++) {
            sc[i] = pts[i];
            sc[i].avar *= scale[k];
        }
        assert_int_equal(fit_nnls(sc, n, tau0, &o, &r), 0);
        assert_int_equal(r.active, TERM_IEEE);
        for (int t = 0; t < TERM_COUNT; t++)
            assert_rel(r.coef[t], r0.coef[t] * sqrt(scale[k]), 1e-9);
    }
}

/* (f) argument errors and refusals. */
static void test_fit_errors(void **state)
{
    (void)state;
    const double tau0 = 1.0 / 256.0;
    struct avar_point pts[MAXPTS];
    size_t n = make_curve(bench_coef, TERM_IEEE, tau0, UINT64_C(1) << 22, 20, pts);
    struct fit_options o = opts(0, UINT64_C(1) << 22);
    struct fit_result r;
    assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), -EINVAL);
    o.mask = TERM_ALL + 1u;
    assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), -EINVAL);
    o.mask = BIT(N);
    assert_int_equal(fit_nnls(NULL, n, tau0, &o, &r), -EINVAL);
    assert_int_equal(fit_nnls(pts, n, tau0, NULL, &r), -EINVAL);
    assert_int_equal(fit_nnls(pts, n, tau0, &o, NULL), -EINVAL);
    assert_int_equal(fit_nnls(pts, n, 0.0, &o, &r), -EINVAL);
    assert_int_equal(fit_nnls(pts, n, NAN, &o, &r), -EINVAL);
    assert_int_equal(fit_nnls(NULL, 0, tau0, &o, &r), -EDOM);

    /* 2 usable points for 3 terms; the unusable ones do not count */
    o.mask = BIT(N) | BIT(K) | BIT(R);
    pts[2].clusters = 0;
    pts[2].avar = NAN;
    pts[3].avar = NAN;
    pts[4].avar = -1.0;
    assert_int_equal(fit_nnls(pts, 5, tau0, &o, &r), -EDOM);
    /* all-zero AVAR: nothing to fit */
    for (size_t i = 0; i < n; i++)
        pts[i].avar = 0.0;
    assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), -ERANGE);
}

static void assert_same_fit(const struct fit_result *a, const struct fit_result *b)
{
    for (int t = 0; t < TERM_COUNT; t++)
        assert_rel(a->coef[t], b->coef[t], 1e-15);
    assert_int_equal(a->active, b->active);
    assert_int_equal(a->points_used, b->points_used);
}

/* (f) NaN points and points with no cluster are skipped; m_min cuts the short taus. */
static void test_fit_skipped_points(void **state)
{
    (void)state;
    const double tau0 = 1.0 / 256.0;
    struct avar_point pts[MAXPTS], holes[MAXPTS + 2];
    size_t n = make_curve(bench_coef, TERM_IEEE, tau0, UINT64_C(1) << 22, 20, pts);
    struct fit_options o = opts(TERM_IEEE, UINT64_C(1) << 22);
    struct fit_result r0, r;
    assert_int_equal(fit_nnls(pts, n, tau0, &o, &r0), 0);

    memcpy(holes, pts, n * sizeof *pts);
    holes[n] = (struct avar_point){3, 3 * tau0, 0, NAN};       /* no cluster */
    holes[n + 1] = (struct avar_point){5, 5 * tau0, 100, NAN}; /* NaN AVAR */
    assert_int_equal(fit_nnls(holes, n + 2, tau0, &o, &r), 0);
    assert_same_fit(&r, &r0);

    /* m_min = 16: garbage below it changes nothing */
    o.mask = BIT(N) | BIT(K) | BIT(R);
    o.m_min = 16;
    n = make_curve(bench_coef, o.mask, tau0, UINT64_C(1) << 22, 20, pts);
    assert_int_equal(fit_nnls(pts + 4, n - 4, tau0, &o, &r0), 0);
    assert_int_equal(r0.points_used, n - 4);
    memcpy(holes, pts, n * sizeof *pts);
    for (size_t i = 0; i < 4; i++)
        holes[i].avar = 1e30 * (double)(i + 1);
    assert_int_equal(fit_nnls(holes, n, tau0, &o, &r), 0);
    assert_same_fit(&r, &r0);
    for (int t = 0; t < TERM_COUNT; t++)
        assert_rel(r.coef[t], (o.mask & TERM_BIT(t)) ? bench_coef[t] : 0.0, 1e-9);
}

/* A point with AVAR exactly 0 (e.g. quantised data below one LSB) is kept, weighted by the
 * model from the second pass; the fit still succeeds and stays finite. */
static void test_fit_zero_point(void **state)
{
    (void)state;
    const double tau0 = 1.0 / 256.0;
    struct avar_point pts[MAXPTS];
    size_t n = make_curve(bench_coef, BIT(N) | BIT(K), tau0, UINT64_C(1) << 22, 20, pts);
    pts[10].avar = 0.0;
    struct fit_options o = opts(BIT(N) | BIT(K), UINT64_C(1) << 22);
    o.iterations = 2;
    struct fit_result r;
    assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), 0);
    assert_int_equal(r.points_used, n);
    assert_true(isfinite(r.coef[TERM_N]) && r.coef[TERM_N] > 0.0);
    assert_true(isfinite(r.coef[TERM_K]) && isfinite(r.chi2));
}

/* Textbook overlapping AVAR of rates y (n samples) at m, from the angle sums. */
static double textbook_avar(const double *theta, size_t n, size_t m, double tau0)
{
    double s = 0.0, tau = (double)m * tau0;
    for (size_t k = 0; k + 2 * m <= n; k++) {
        double d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
        s += d * d;
    }
    return s / (2.0 * tau * tau * (double)(n - 2 * m + 1));
}

static double fit_white_once(gsl_rng *rng, double *theta, size_t n, double tau0, double nc)
{
    struct avar_point pts[MAXPTS];
    double sigma = nc / sqrt(tau0), acc = 0.0;
    theta[0] = 0.0;
    for (size_t i = 0; i < n; i++) {
        acc += tau0 * gsl_ran_gaussian_ziggurat(rng, sigma);
        theta[i + 1] = acc;
    }
    size_t k = 0;
    for (size_t m = 1; m <= n / 4; m *= 2, k++)
        pts[k] = (struct avar_point){m, (double)m * tau0, n - 2 * m + 1,
                                     textbook_avar(theta, n, m, tau0)};
    struct fit_options o = opts(BIT(N), n);
    struct fit_result r;
    assert_int_equal(fit_nnls(pts, k, tau0, &o, &r), 0);
    return r.coef[TERM_N] / nc;
}

/* (g) 50 seeded white-noise records, n = 65536, tau0 = 1/256: mean N_est/N within 3
 * standard errors of 1, and sd < 0.02. The m = 1 point alone has EDF ~ 2n/3 = 43690, a
 * relative sd of sqrt(2/EDF) = 0.68 % on AVAR, 0.34 % on N; the fit pools all points, so
 * sd ~ 0.3 %: the 2 % bound is loose (about 6 sd of the sd estimate away) but would
 * catch a wrong weighting or a unit error. */
static void test_fit_white_statistics(void **state)
{
    (void)state;
    const size_t n = 65536, runs = 50;
    const double tau0 = 1.0 / 256.0, nc = 0.05;
    double *theta = malloc((n + 1) * sizeof *theta);
    assert_non_null(theta);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    assert_non_null(rng);
    double sum = 0.0, sum2 = 0.0;
    for (size_t s = 0; s < runs; s++) {
        gsl_rng_set(rng, 1000 + s);
        double q = fit_white_once(rng, theta, n, tau0, nc);
        sum += q;
        sum2 += q * q;
    }
    gsl_rng_free(rng);
    free(theta);
    double mean = sum / (double)runs;
    double sd = sqrt((sum2 - (double)runs * mean * mean) / (double)(runs - 1));
    double se = sd / sqrt((double)runs);
    print_message("white N_est/N: mean %.5f sd %.5f se %.5f\n", mean, sd, se);
    assert_true(sd > 0.0 && sd < 0.02);
    assert_true(fabs(mean - 1.0) <= 3.0 * se);
}

/* The test's own AVAR of the sim/noise.h B generator for B = 1 at m <= 4 (large J: the
 * sum over j of the AR(1) AVAR, variance ln10/pi, phi_j = exp(-10^-j)); 2 ln2/pi beyond. */
static double b_curve(uint64_t m)
{
    if (m > 4)
        return 2.0 * log(2.0) / M_PI;
    double a = 0.0, dm = (double)m;
    for (unsigned j = 0; j <= 40; j++) {
        double h = pow(10.0, -(double)j), s = 0.0;
        for (uint64_t l = 1; l < 2 * m; l++) {
            double dl = (double)l, c = l <= m ? 2 * dm - 3 * dl : dl - 2 * dm;
            s += c * expm1(-h * dl);
        }
        a += log(10.0) / M_PI * s / (dm * dm);
    }
    return a;
}

/* (h) B dominating the short taus (N = 0.01, B = 0.2 at 50 Hz: B is 3.5 x N at m = 1, and
 * its excess there, +22.6 %, is 0.8 x N's AVAR): a noiseless curve N^2/tau + B^2 b(m),
 * b from the generator's AVAR computed here, gives back N and B exactly, with and without
 * K and Q in the mask. On the asymptotic basis N comes out 1.38 x too high, B 0.984 x. */
static void test_fit_b_excess_exact(void **state)
{
    (void)state;
    const double tau0 = 0.02, nc = 0.01, bc = 0.2;
    const uint64_t n_samples = 75000;
    struct avar_point pts[MAXPTS];
    size_t n = 0;
    for (uint64_t m = 1; m <= n_samples / 4; m *= 2, n++) {
        double tau = (double)m * tau0;
        pts[n] = (struct avar_point){m, tau, n_samples - 2 * m + 1,
                                     nc * nc / tau + bc * bc * b_curve(m)};
    }
    const unsigned masks[] = {BIT(N) | BIT(B), BIT(N) | BIT(B) | BIT(K) | BIT(Q)};
    for (size_t k = 0; k < 2; k++) {
        struct fit_options o = opts(masks[k], n_samples);
        struct fit_result r;
        assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), 0);
        assert_true((r.active & (BIT(N) | BIT(B))) == (BIT(N) | BIT(B)));
        assert_rel(r.coef[TERM_N], nc, 1e-9);
        assert_rel(r.coef[TERM_B], bc, 1e-9);
        assert_true(r.coef[TERM_K] <= 1e-9 * bc && r.coef[TERM_Q] <= 1e-9 * nc);
        assert_true(r.chi2 < 1e-12);
    }
}

/* (h) 40 seeded records of the sim/noise.c generators, N = 0.01 deg/sqrt(s) and
 * B = 0.2 deg/s, 50 Hz, 32768 samples (real-valued, avar_rate, octave grid to n/4), an
 * N + B fit: mean N_est/N within 3 standard errors of 1 and B_est/B within 3 se + 0.3 %
 * (the generator's +-3 % ripple beyond m = 4 is not modelled: measured over 1000 seeds
 * N +0.24 % +- 0.17 %, B -0.10 % +- 0.03 %; sd 5.2 % and 1.0 %). The asymptotic basis
 * gave N +38 % and B -1.7 % here (40 seeds: +38.6 %, -2.0 %). */
static void test_fit_b_excess_statistics(void **state)
{
    (void)state;
    const size_t n = 32768, runs = 40;
    const double tau0 = 0.02, nc = 0.01, bc = 0.2;
    double *y = malloc(n * sizeof *y);
    assert_non_null(y);
    uint64_t m[MAXPTS];
    size_t nm = avar_grid(AVAR_GRID_OCTAVE, 0, avar_default_m_max(n, AVAR_OVERLAPPING), m, MAXPTS);
    assert_true(nm == 14);
    double sn = 0.0, sn2 = 0.0, sb = 0.0, sb2 = 0.0;
    for (size_t s = 0; s < runs; s++) {
        struct noise_params p = {.tau0_s = tau0,
                                 .record_samples = n,
                                 .terms = BIT(N) | BIT(B),
                                 .coef = {[TERM_N] = nc, [TERM_B] = bc}};
        struct noise *g = noise_create(&p, 1 + (uint64_t)s, 0);
        assert_non_null(g);
        noise_fill(g, y, n);
        noise_destroy(g);
        struct avar_point pts[MAXPTS];
        assert_int_equal(avar_rate(y, n, tau0, AVAR_OVERLAPPING, m, nm, pts), 0);
        struct fit_options o = opts(BIT(N) | BIT(B), n);
        struct fit_result r;
        assert_int_equal(fit_nnls(pts, nm, tau0, &o, &r), 0);
        double qn = r.coef[TERM_N] / nc, qb = r.coef[TERM_B] / bc;
        sn += qn;
        sn2 += qn * qn;
        sb += qb;
        sb2 += qb * qb;
    }
    free(y);
    double k = (double)runs, mn = sn / k, mb = sb / k;
    double sen = sqrt((sn2 - k * mn * mn) / (k - 1.0) / k);
    double seb = sqrt((sb2 - k * mb * mb) / (k - 1.0) / k);
    print_message("B-dominated N_est/N %.4f (se %.4f), B_est/B %.4f (se %.4f)\n", mn, sen, mb, seb);
    assert_true(sen > 0.0 && sen < 0.015 && seb > 0.0 && seb < 0.004);
    assert_true(fabs(mn - 1.0) <= 3.0 * sen);
    assert_true(fabs(mb - 1.0) <= 3.0 * seb + 0.003);
}

/* Mean and standard error of x_est / x (x = coef^2 of term t) and the mean of
 * coef_est / coef over @runs seeded real-valued records of @n samples at 256 Hz (octave
 * grid to n/4, a fit of the record's own terms). */
static void square_bias(const double *coef, unsigned mask, enum term t, size_t n, size_t runs,
                        double *mean_x, double *se_x, double *mean_c)
{
    const double tau0 = 1.0 / 256.0;
    double *y = malloc(n * sizeof *y), sx = 0.0, sx2 = 0.0, sc = 0.0;
    assert_non_null(y);
    uint64_t m[MAXPTS];
    size_t nm = avar_grid(AVAR_GRID_OCTAVE, 0, avar_default_m_max(n, AVAR_OVERLAPPING), m, MAXPTS);
    for (size_t s = 0; s < runs; s++) {
        struct noise_params p = {.tau0_s = tau0, .record_samples = n, .terms = mask};
        memcpy(p.coef, coef, sizeof p.coef);
        struct noise *g = noise_create(&p, 7001 + (uint64_t)s, 0);
        assert_non_null(g);
        noise_fill(g, y, n);
        noise_destroy(g);
        struct avar_point pts[MAXPTS];
        assert_int_equal(avar_rate(y, n, tau0, AVAR_OVERLAPPING, m, nm, pts), 0);
        struct fit_options o = opts(mask, n);
        struct fit_result r;
        assert_int_equal(fit_nnls(pts, nm, tau0, &o, &r), 0);
        double q = r.coef[t] / coef[t];
        sx += q * q;
        sx2 += q * q * q * q;
        sc += q;
    }
    free(y);
    double k = (double)runs;
    *mean_x = sx / k;
    *se_x = sqrt((sx2 - k * *mean_x * *mean_x) / (k - 1.0) / k);
    *mean_c = sc / k;
}

/* (i) The fit is unbiased in the squared coefficients, the parameters the AVAR is linear
 * in (fit.h): 300 seeded N + K records (N 0.05, K 0.1, 8192 samples at 256 Hz: K's sd
 * ~19 %) and 300 N + B ones (N 0.02, B 0.016, 16384 samples: B's sd ~22 %), mean
 * K_est^2 / K^2 and B_est^2 / B^2 within 3 se of 1. Measured over 4000 (K) and 1000 (B)
 * seeds: K^2 -0.02 % +- 0.60 %, B^2 +1.6 % +- 1.4 %; the first pass alone (weights from
 * the data) gives K^2 -22 %, B^2 -28 % (9-11 se here): the reweighting is what this checks.
 * K and B themselves come out low by Jensen's -(sd/coef)^2 / 2 (K -1.9 %, B -1.8 %). */
static void test_fit_square_unbiased(void **state)
{
    (void)state;
    const double ck[TERM_COUNT] = {[TERM_N] = 0.05, [TERM_K] = 0.1};
    const double cb[TERM_COUNT] = {[TERM_N] = 0.02, [TERM_B] = 0.016};
    double mx, se, mc;
    square_bias(ck, BIT(N) | BIT(K), TERM_K, 8192, 300, &mx, &se, &mc);
    print_message("K^2 bias %+.2f %% (se %.2f %%), K bias %+.2f %%\n", 100 * (mx - 1), 100 * se,
                  100 * (mc - 1));
    assert_true(se > 0.0 && se < 0.04 && fabs(mx - 1.0) <= 3.0 * se);
    assert_true(mc < 1.0); /* Jensen, with sd ~19 % about -1.8 % */
    square_bias(cb, BIT(N) | BIT(B), TERM_B, 16384, 300, &mx, &se, &mc);
    print_message("B^2 bias %+.2f %% (se %.2f %%), B bias %+.2f %%\n", 100 * (mx - 1), 100 * se,
                  100 * (mc - 1));
    assert_true(se > 0.0 && se < 0.04 && fabs(mx - 1.0) <= 3.0 * se);
}

/* ---- G (profiled Tc) and V (known frequency) ----------------------------------------- */

/* Octave curve of the exact model with shapes. */
static size_t make_curve_sh(const double *coef, unsigned mask, const struct term_shape *sh,
                            double tau0, uint64_t n_samples, unsigned log2_max,
                            struct avar_point *pts)
{
    size_t k = make_curve(coef, mask & TERM_IEEE, tau0, n_samples, log2_max, pts);
    for (size_t i = 0; i < k; i++)
        pts[i].avar = model_avar_sh(coef, mask, pts[i].m, tau0, sh);
    return k;
}

/* (h) A noiseless N + G + V curve: the profile finds Tc (chi2 0 at the truth) and the NNLS
 * sigma and A; golden section stops at 1e-6 in ln Tc, so Tc to ~1e-6 and the linear
 * coefficients to the same order. A fixed Tc gives the same fit; Tc outside the tau range
 * is flagged. */
static void test_fit_gm_vib_exact(void **state)
{
    (void)state;
    const double tau0 = 0.01,
                 coef[TERM_COUNT] = {[TERM_N] = 0.01, [TERM_G] = 0.005, [TERM_V] = 0.5};
    const unsigned mask = BIT(N) | BIT(G) | BIT(V);
    const double tcs[] = {0.37, 5.0, 60.0};
    for (size_t k = 0; k < 3; k++) {
        struct term_shape sh = {.gm_tc_s = tcs[k], .vib_hz = 3.3};
        struct avar_point pts[MAXPTS];
        size_t n = make_curve_sh(coef, mask, &sh, tau0, UINT64_C(1) << 20, 18, pts);
        struct fit_options o = opts(mask, UINT64_C(1) << 20);
        struct fit_result r, rf;
        o.shape.vib_hz = 3.3;
        assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), 0);
        assert_rel(r.gm_tc_s, tcs[k], 1e-5);
        assert_true(r.gm_tc_inside);
        assert_int_equal(r.active, mask);
        for (int t = 0; t < TERM_COUNT; t++)
            assert_rel(r.coef[t], coef[t], 1e-5);
        o.shape.gm_tc_s = tcs[k];
        assert_int_equal(fit_nnls(pts, n, tau0, &o, &rf), 0);
        assert_rel(rf.gm_tc_s, tcs[k], 0.0);
        for (int t = 0; t < TERM_COUNT; t++)
            assert_rel(rf.coef[t], coef[t], 1e-9);
    }
    /* Tc = 1e4 s beyond the largest tau (2621 s): a random walk on the whole curve */
    struct term_shape far = {.gm_tc_s = 1e4, .vib_hz = 3.3};
    struct avar_point pts[MAXPTS];
    size_t n = make_curve_sh(coef, mask, &far, tau0, UINT64_C(1) << 20, 18, pts);
    struct fit_options o = opts(mask, UINT64_C(1) << 20);
    struct fit_result r;
    o.shape.vib_hz = 3.3;
    assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), 0);
    assert_false(r.gm_tc_inside);
    /* V needs its frequency; G's Tc must be finite and >= 0 */
    o.shape.vib_hz = 0.0;
    assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), -EINVAL);
    o.shape.vib_hz = 3.3;
    o.shape.gm_tc_s = -1.0;
    assert_int_equal(fit_nnls(pts, n, tau0, &o, &r), -EINVAL);
}

/*
 * (i) Seeded records of N + G + V from the generators (sim/noise.c), 100 Hz, 2^18 samples,
 * octave grid to n/4, S = 16 seeds: the mean estimate of each of sigma, Tc, A and N lies
 * within 4 standard errors (4 sd / sqrt(S), sd measured over the seeds) of the truth, i.e.
 * the fit is unbiased to within what S records can tell; and each single estimate is
 * within 5 sd of the truth (no outlier fit).
 */
static void test_fit_gm_vib_seeded(void **state)
{
    (void)state;
    enum { S = 16 };
    const size_t n = (size_t)1 << 18;
    const double tau0 = 0.01;
    struct noise_params p = {.tau0_s = tau0,
                             .record_samples = n,
                             .terms = BIT(N) | BIT(G) | BIT(V),
                             .coef = {[TERM_N] = 0.01, [TERM_G] = 0.005, [TERM_V] = 0.5},
                             .shape = {.gm_tc_s = 5.0, .vib_hz = 3.3}};
    const double truth[4] = {p.coef[TERM_N], p.coef[TERM_G], p.shape.gm_tc_s, p.coef[TERM_V]};
    double est[4][S], *y = malloc(n * sizeof *y);
    uint64_t m[40];
    struct avar_point pts[40];
    size_t nm = avar_grid(AVAR_GRID_OCTAVE, 0, avar_default_m_max(n, AVAR_OVERLAPPING), m, 40);
    assert_non_null(y);
    for (unsigned s = 0; s < S; s++) {
        struct noise *g = noise_create(&p, 4100 + s, 0);
        struct fit_options o = opts(p.terms, n);
        struct fit_result r;
        assert_non_null(g);
        noise_fill(g, y, n);
        noise_destroy(g);
        assert_int_equal(avar_rate(y, n, tau0, AVAR_OVERLAPPING, m, nm, pts), 0);
        o.shape.vib_hz = 3.3;
        assert_int_equal(fit_nnls(pts, nm, tau0, &o, &r), 0);
        assert_true(r.gm_tc_inside);
        est[0][s] = r.coef[TERM_N];
        est[1][s] = r.coef[TERM_G];
        est[2][s] = r.gm_tc_s;
        est[3][s] = r.coef[TERM_V];
    }
    free(y);
    for (int q = 0; q < 4; q++) {
        double mean = 0.0, ss = 0.0;
        for (unsigned s = 0; s < S; s++)
            mean += est[q][s] / S;
        for (unsigned s = 0; s < S; s++)
            ss += (est[q][s] - mean) * (est[q][s] - mean);
        double sd = sqrt(ss / (S - 1));
        assert_abs(mean, truth[q], 4.0 * sd / sqrt((double)S));
        for (unsigned s = 0; s < S; s++)
            assert_abs(est[q][s], truth[q], 5.0 * sd);
        print_message("fit seeded %s: mean/truth %.4f, sd/truth %.4f\n",
                      q == 2 ? "Tc"
                             : term_name(q == 0   ? TERM_N
                                         : q == 1 ? TERM_G
                                                  : TERM_V),
                      mean / truth[q], sd / truth[q]);
    }
}

/*
 * The staircase (fit.h): K = 0.1 deg/s/sqrt(s) at 256 Hz rounded to 0.07326 deg/s counts
 * (0.085 LSB per sample), S = 24 seeded records of 120 s. (i) Their mean AVAR at m = 1 ..
 * 256 matches K^2 basis + fit_rounding_avar() within 1.5 % (measured 0.997 .. 1.002 over
 * 100 records of 480 s); without the floor it is 5.9x the model at m = 1. (ii) The fits
 * with round_lsb (octave grid to n/4) give a mean K^2 within 4 SE of the truth (400 seeds:
 * -0.75 %, sd 0.053; the old floor terms N_q + B_q: +1.2 % at 120 s, +1.7 % at 480 s). (iii)
 * Limits: k = 0 is Sheppard's lsb^2 / (12 m), a dithered walk (k sqrt(tau0) = 3 lsb) is white lsb^2
 * / (12 m) too.
 */
static void test_fit_staircase_exact_floor(void **state)
{
    (void)state;
    enum { S = 24 };
    const double tau0 = 1.0 / 256.0, lsb = 0.07326, k = 0.1;
    const size_t n = 30720;
    struct noise_params p = {
        .tau0_s = tau0, .record_samples = n, .terms = BIT(K), .coef = {[TERM_K] = k}};
    uint64_t m[16];
    struct avar_point pts[16];
    double mean[16] = {0}, x2[S], xm = 0.0, ss = 0.0;
    size_t nm = avar_grid(AVAR_GRID_OCTAVE, 0, avar_default_m_max(n, AVAR_OVERLAPPING), m, 16);
    double *y = malloc(n * sizeof *y);
    int16_t *c = malloc(n * sizeof *c);
    struct fit_options o = opts(BIT(K), n);
    struct fit_result r;
    assert_non_null(y);
    assert_non_null(c);
    o.round_lsb = lsb;
    for (unsigned sd = 0; sd < S; sd++) {
        struct noise *g = noise_create(&p, 9100 + sd, 0);
        assert_non_null(g);
        noise_fill(g, y, n);
        noise_destroy(g);
        for (size_t i = 0; i < n; i++) {
            int over;
            c[i] = (int16_t)adis_quantize(y[i], lsb, ADIS_SAT_MAX, &over);
        }
        assert_int_equal(avar_counts(c, n, lsb, tau0, AVAR_OVERLAPPING, m, nm, pts), 0);
        for (size_t i = 0; i < nm; i++)
            mean[i] += pts[i].avar / S;
        assert_int_equal(fit_nnls(pts, nm, tau0, &o, &r), 0);
        x2[sd] = r.coef[TERM_K] * r.coef[TERM_K] / (k * k);
        xm += x2[sd] / S;
    }
    free(y);
    free(c);
    for (size_t i = 0; i < nm && m[i] <= 256; i++) {
        double model =
            k * k * model_basis(TERM_K, m[i], tau0) + fit_rounding_avar(lsb, k, m[i], tau0);
        assert_abs(mean[i] / model, 1.0, 0.015);
    }
    for (unsigned sd = 0; sd < S; sd++)
        ss += (x2[sd] - xm) * (x2[sd] - xm);
    print_message("staircase: mean K^2 / truth %.4f, sd %.4f\n", xm, sqrt(ss / (S - 1)));
    assert_abs(xm, 1.0, 4.0 * sqrt(ss / (S - 1) / S));
    assert_abs(fit_rounding_avar(lsb, 0.0, 4, tau0), lsb * lsb / 48.0, 1e-15);
    assert_abs(fit_rounding_avar(lsb, 3.0 * lsb / sqrt(tau0), 4, tau0), lsb * lsb / 48.0, 1e-12);
    assert_true(isnan(fit_rounding_avar(0.0, k, 4, tau0)));
}

/* A free term (fit_options.free_mask) may come out negative: x_N of N + B on a flat
 * (B-only) curve lowered by a white offset; coef 0 then, xsq < 0. NNLS alone gives 0. */
static void test_fit_free_term_negative(void **state)
{
    (void)state;
    const double tau0 = 1.0 / 256.0, coef[TERM_COUNT] = {[TERM_B] = 0.1};
    struct avar_point pts[MAXPTS];
    size_t nm = make_curve(coef, BIT(B), tau0, 1u << 20, 16, pts);
    for (size_t i = 0; i < nm; i++)
        pts[i].avar -= 1e-6 * model_basis(TERM_N, pts[i].m, tau0);
    struct fit_options o = opts(BIT(N) | BIT(B), 1u << 20);
    struct fit_result r;
    assert_int_equal(fit_nnls(pts, nm, tau0, &o, &r), 0);
    assert_true(r.coef[TERM_N] == 0.0);
    o.free_mask = BIT(N);
    assert_int_equal(fit_nnls(pts, nm, tau0, &o, &r), 0);
    assert_true(r.coef[TERM_N] == 0.0);
    assert_abs(r.xsq[TERM_N], -1e-6, 1e-9);
    assert_abs(r.coef[TERM_B], 0.1, 1e-6);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fit_gm_vib_exact),
        cmocka_unit_test(test_fit_gm_vib_seeded),
        cmocka_unit_test(test_fit_exact_masks),
        cmocka_unit_test(test_fit_exact_wide_dominant),
        cmocka_unit_test(test_fit_exact_wide_buried),
        cmocka_unit_test(test_fit_absent_term),
        cmocka_unit_test(test_fit_negative_clamped),
        cmocka_unit_test(test_fit_backtrack_exact),
        cmocka_unit_test(test_fit_scaling),
        cmocka_unit_test(test_fit_errors),
        cmocka_unit_test(test_fit_skipped_points),
        cmocka_unit_test(test_fit_zero_point),
        cmocka_unit_test(test_fit_white_statistics),
        cmocka_unit_test(test_fit_b_excess_exact),
        cmocka_unit_test(test_fit_b_excess_statistics),
        cmocka_unit_test(test_fit_square_unbiased),
        cmocka_unit_test(test_fit_staircase_exact_floor),
        cmocka_unit_test(test_fit_free_term_negative),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

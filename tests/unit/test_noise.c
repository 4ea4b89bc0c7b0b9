/*
 * test_noise.c - seeded statistical property tests of the error-rate generator (noise.h).
 *
 * Every tolerance below is derived, not tuned. With a fixed seed each test is
 * deterministic; the bounds are chosen so that a correct generator would fail a check
 * for only ~1e-4 of all seeds (4 standard deviations of the estimator).
 *
 * Estimator spreads used:
 *   - sample variance of n iid N(0, s^2) about the known mean 0: relative sd sqrt(2/n);
 *   - mean of n iid samples of variance v: sd sqrt(v/n);
 *   - overlapping AVAR at cluster size m from n rate samples (N = n + 1 phase points):
 *     chi-square with EDF degrees of freedom, relative sd sqrt(2/EDF), with the simple
 *     EDF formulas of NIST SP 1065 Table 5 (Riley 2008, sec. 5.3), implemented below:
 *       white PM (Q):   EDF = (N+1)(N-2m) / (2(N-m))
 *       white FM (N):   EDF = [3(N-1)/(2m) - 2(N-2)/N] * 4m^2/(4m^2+5)
 *       flicker FM (B): EDF = 5N^2 / (4m(N+3m)),  m >= 2
 *       RW FM (K):      EDF = (N-2)/m * [(N-1)^2 - 3m(N-1) + 4m^2] / (N-3)^2
 *     The Q term's angle error is uniform, not Gaussian; its negative excess kurtosis
 *     only lowers the estimator variance, so the Gaussian EDF bound is conservative.
 *   - averaging S independent records divides the relative sd by sqrt(S).
 *   - the B generator is a sum of Gauss-Markov processes, close to but not exactly
 *     flicker FM: over 200 seeds (n = 2^17) the measured spread of its AVAR estimate was
 *     0.94..1.10 times the flicker-FM EDF prediction for 4 <= m <= 16384 (1.23 at m = 1),
 *     so its bound uses the prediction times 1.25.
 *   - NOISE_B_KASDIN (Kasdin's flicker generator): the flicker-FM EDF as is; its exact
 *     expected AVAR is derived and checked in test_flicker.c.
 * Reference values (closed forms) are checked against tests/data/closed_form_checks.csv.
 */
#include "testutil.h"

#include "sim/noise.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#define SIGMAS 4.0 /* bound in estimator standard deviations */

/* ---- helpers ------------------------------------------------------------------------ */

static struct noise_params params_one(enum term t, double coef, double tau0, uint64_t n)
{
    struct noise_params p;

    memset(&p, 0, sizeof p);
    p.tau0_s = tau0;
    p.record_samples = n;
    p.terms = TERM_BIT(t);
    p.coef[t] = coef;
    return p;
}

/* n samples of a fresh generator (malloc'ed). */
static double *generate(const struct noise_params *p, uint64_t seed, unsigned gyro, size_t n)
{
    struct noise *g = noise_create(p, seed, gyro);
    double *y = malloc(n * sizeof *y);

    assert_non_null(g);
    assert_non_null(y);
    noise_fill(g, y, n);
    noise_destroy(g);
    return y;
}

enum noise_kind { WPM, WFM, FFM, RWFM };

/* SP 1065 Table 5 EDF of the overlapping AVAR, N phase points, cluster size m. */
static double edf_simple(enum noise_kind kind, double N, double m)
{
    switch (kind) {
    case WPM:
        return (N + 1) * (N - 2 * m) / (2 * (N - m));
    case WFM:
        return (3 * (N - 1) / (2 * m) - 2 * (N - 2) / N) * 4 * m * m / (4 * m * m + 5);
    case FFM:
        return 5 * N * N / (4 * m * (N + 3 * m));
    default:
        return (N - 2) / m * ((N - 1) * (N - 1) - 3 * m * (N - 1) + 4 * m * m) /
               ((N - 3) * (N - 3));
    }
}

/* Relative 4-sigma bound of an AVAR estimate averaged over S records of n samples. */
static double avar_bound(enum noise_kind kind, size_t n, size_t m, int S)
{
    return SIGMAS * sqrt(2.0 / edf_simple(kind, (double)n + 1.0, (double)m)) / sqrt((double)S);
}

/* Zhang (2008): s_e^2 [m - 3phi - m phi^2 + 4 phi^(m+1) - phi^(2m+1)] / [m^2 (1-phi)^2 (1-phi^2)].
 */
static double zhang_avar(double s2, double phi, double m)
{
    double se2 = s2 * (1 - phi * phi);
    double num = m - 3 * phi - m * phi * phi + 4 * pow(phi, m + 1) - pow(phi, 2 * m + 1);

    return se2 * num / (m * m * (1 - phi) * (1 - phi) * (1 - phi * phi));
}

/*
 * Exact discrete AVAR at cluster size m of a stationary AR(1) of variance s2 and
 * phi = exp(-h), by its definition: AVAR = (1/(2m^2)) Var(S_B - S_A) of two adjacent
 * m-sums = (s2/m^2) sum_{l=1}^{2m-1} c(l) (phi^l - 1), with the weight autocorrelation
 * c(l) = 2m - 3l (l <= m), -(2m - l) (m < l < 2m); sum_l c(l) = 0 removed the l = 0 term,
 * and phi^l - 1 = expm1(-h l) keeps every digit for T = 1/h >> m. Zhang's closed form as
 * printed loses about 2 log10(T/m) digits to cancellation (1e-5 relative already at
 * T = 1e6, m = 2048), so for m above AR1_SUM_MAX (where the O(m) sum gets slow) the test
 * uses the same closed form rewritten with eps = 1 - phi = -expm1(-h) and
 * a = 1 - phi^m = -expm1(-m h):  AVAR = (s2/m^2) [m (1+phi) eps - phi a (2+a)] / eps^2,
 * good to ~3e-11 for the T/m < 500 of these tests (checked against the sum at the switch).
 */
#define AR1_SUM_MAX 2048u

static double ar1_avar_sum(double s2, double h, size_t m)
{
    double s = 0.0, dm = (double)m;

    for (size_t l = 1; l < 2 * m; l++) {
        double dl = (double)l, c = l <= m ? 2 * dm - 3 * dl : -(2 * dm - dl);
        s += c * expm1(-h * dl);
    }
    return s2 * s / (dm * dm);
}

static double ar1_avar_closed(double s2, double h, double m)
{
    double phi = exp(-h), eps = -expm1(-h), a = -expm1(-m * h);

    return s2 * (m * (1 + phi) * eps - phi * a * (2 + a)) / (eps * eps * m * m);
}

static double ar1_avar(double s2, double h, size_t m)
{
    return m <= AR1_SUM_MAX ? ar1_avar_sum(s2, h, m) : ar1_avar_closed(s2, h, (double)m);
}

/* J of noise.h: smallest j with 10^j >= n. */
static unsigned gm_decades(uint64_t n)
{
    unsigned j = 0;

    for (double p = 1.0; p < (double)n; p *= 10.0)
        j++;
    return j;
}

/* Exact AVAR of the B generator's sum of J + 1 independent AR(1) processes. */
static double b_exact_avar(double B, uint64_t record, size_t m)
{
    double s2 = B * B * log(10.0) / M_PI, a = 0.0;

    for (unsigned j = 0; j <= gm_decades(record); j++)
        a += ar1_avar(s2, pow(10.0, -(double)j), m);
    return a;
}

/* Closed forms of the other terms (m = cluster size, tau = m tau0). */
static double rw_avar(double K, double tau0, double m)
{
    return (2 * m * m + 1) * K * K * tau0 / (6 * m);
}

static double q_avar(double Q, double tau)
{
    return 3 * Q * Q / (tau * tau);
}

/* ---- closed forms against tests/data ------------------------------------------------- */

/* One CSV row's closed form, from the test's own formulas (tau0 = 1 in the file). */
static int csv_expect(const char *proc, double m, double *want)
{
    if (strcmp(proc, "gauss_markov_ar1") == 0)
        *want = ar1_avar(1.0, 0.01, (size_t)m); /* Tc = 100 samples, var 1 */
    else if (strcmp(proc, "random_walk") == 0)
        *want = rw_avar(1.0, 1.0, m); /* step var 1 = K^2 tau0 */
    else if (strcmp(proc, "white") == 0)
        *want = 1.0 / m;
    else if (strcmp(proc, "angle_quantization") == 0)
        *want = q_avar(sqrt(1.0 / 12.0), m); /* q = 1 */
    else if (strcmp(proc, "ramp") == 0)
        *want = m * m / 2.0;
    else
        return -1;
    return 0;
}

static void test_noise_closed_forms_match_data(void **state)
{
    char path[256], line[512], proc[64], par[128];
    double m, tau0, exact, approx, want;
    int rows = 0;
    FILE *f = fopen(test_data_path("closed_form_checks.csv", path, sizeof path), "r");

    (void)state;
    assert_non_null(f);
    while (fgets(line, sizeof line, f)) {
        if (sscanf(line, "%63[^,],%127[^,],%lf,%lf,%lf,%lf", proc, par, &m, &tau0, &exact,
                   &approx) != 6 ||
            csv_expect(proc, m, &want) != 0)
            continue;
        assert_rel(want, exact, 1e-9); /* the file has 11 significant digits */
        if (strcmp(proc, "gauss_markov_ar1") == 0)
            assert_rel(zhang_avar(1.0, exp(-0.01), m), exact, 1e-9);
        rows++;
    }
    fclose(f);
    assert_int_equal(rows, 48);
    /* the two AR(1) forms agree at the switch for the slowest process used (T = 1e6) */
    assert_rel(ar1_avar_closed(1.0, 1e-6, AR1_SUM_MAX), ar1_avar_sum(1.0, 1e-6, AR1_SUM_MAX), 1e-9);
}

/* ---- (a) N: white rate noise --------------------------------------------------------- */

static void test_noise_white_variance_and_avar(void **state)
{
    const size_t n = (size_t)1 << 20;
    const double N = 0.5, tau0 = 0.01, var = N * N / tau0;
    const size_t ms[] = {1, 4, 16, 64};
    struct noise_params p = params_one(TERM_N, N, tau0, n);
    double *y = generate(&p, 11, 0, n), s = 0.0, ss = 0.0;

    (void)state;
    for (size_t i = 0; i < n; i++) {
        s += y[i];
        ss += y[i] * y[i];
    }
    /* mean: sd sqrt(var/n); variance about 0: relative sd sqrt(2/n) */
    assert_abs(s / (double)n, 0.0, SIGMAS * sqrt(var / (double)n));
    assert_rel(ss / (double)n, var, SIGMAS * sqrt(2.0 / (double)n));
    for (size_t i = 0; i < sizeof ms / sizeof ms[0]; i++)
        assert_rel(test_avar_textbook(y, n, ms[i]), N * N / ((double)ms[i] * tau0),
                   avar_bound(WFM, n, ms[i], 1));
    free(y);
}

/* ---- (b) K: rate random walk ---------------------------------------------------------- */

static void test_noise_random_walk_avar(void **state)
{
    enum { SEEDS = 20 };
    const size_t n = (size_t)1 << 16, ms[] = {1, 2, 4, 8, 16};
    const double K = 0.003, tau0 = 0.01;
    double acc[5] = {0};
    struct noise_params p = params_one(TERM_K, K, tau0, n);

    (void)state;
    for (int s = 0; s < SEEDS; s++) {
        double *y = generate(&p, 100 + (uint64_t)s, 0, n);

        for (size_t i = 0; i < 5; i++)
            acc[i] += test_avar_textbook(y, n, ms[i]) / SEEDS;
        free(y);
    }
    for (size_t i = 0; i < 5; i++)
        assert_rel(acc[i], rw_avar(K, tau0, (double)ms[i]), avar_bound(RWFM, n, ms[i], SEEDS));
}

/* ---- (c) Q: dithered angle quantization ---------------------------------------------- */

static void test_noise_quantization_avar(void **state)
{
    const size_t n = (size_t)1 << 18, ms[] = {1, 2, 4, 16};
    const double Q = 0.002, tau0 = 0.01;
    struct noise_params p = params_one(TERM_Q, Q, tau0, n);
    double *y = generate(&p, 7, 0, n);

    (void)state;
    for (size_t i = 0; i < 4; i++)
        assert_rel(test_avar_textbook(y, n, ms[i]), q_avar(Q, (double)ms[i] * tau0),
                   avar_bound(WPM, n, ms[i], 1));
    free(y);
}

/* ---- (d) R: rate ramp (deterministic) ------------------------------------------------- */

static void test_noise_ramp_exact(void **state)
{
    const size_t n = 2000, ms[] = {1, 2, 10, 100, 500};
    const double R = 0.25, tau0 = 0.01;
    struct noise_params p = params_one(TERM_R, R, tau0, n);
    struct noise *g = noise_create(&p, 1, 0);
    double *y = malloc(n * sizeof *y);

    (void)state;
    assert_non_null(g);
    assert_non_null(y);
    noise_fill(g, y, n / 2); /* the index continues across calls */
    noise_fill(g, y + n / 2, n - n / 2);
    for (size_t k = 0; k < n; k++)
        assert_rel(y[k], R * (double)k * tau0, 1e-15);
    for (size_t i = 0; i < 5; i++) {
        double tau = (double)ms[i] * tau0;

        assert_rel(test_avar_textbook(y, n, ms[i]), R * R * tau * tau / 2.0, 1e-9);
    }
    noise_destroy(g);
    free(y);
}

/* ---- (e) B: sum of Gauss-Markov processes --------------------------------------------- */

/*
 * The exact AVAR of the B generator (no statistics) against (0.664 B)^2 = B^2 2ln2/pi,
 * over the flat range measured for noise.h: within 3 % for 4 <= m <= 0.3 T_J and within
 * 10 % from m = 2 to 0.68 T_J, T_J = 10^J >= record (checked here for J = 2..6, with
 * T_J equal to the record, the narrowest case).
 */
static void test_noise_bias_instability_exact_flat(void **state)
{
    const double B = 1.0, flat = B * B * 2.0 * log(2.0) / M_PI;

    (void)state;
    for (unsigned J = 2; J <= 6; J++) {
        uint64_t rec = 1;
        for (unsigned j = 0; j < J; j++)
            rec *= 10u;
        for (double m = 2; m <= 0.68 * (double)rec; m = fmax(m + 1, floor(m * 1.05))) {
            double r = b_exact_avar(B, rec, (size_t)m) / flat;

            assert_rel(r, 1.0, m >= 4 && m <= 0.3 * (double)rec ? 0.03 : 0.10);
        }
        assert_true(fabs(b_exact_avar(B, rec, 1) / flat - 1.0) > 0.10); /* m = 1 is not flat */
    }
}

/* Measured AVAR of the B generator, averaged over seeds, against its exact AVAR and (0.664 B)^2. */
static void test_noise_bias_instability_avar(void **state)
{
    enum { SEEDS = 16 };
    const size_t n = (size_t)1 << 17, ms[] = {4, 16, 64, 256, 1024};
    const double B = 0.02, tau0 = 0.01, flat = B * B * 2.0 * log(2.0) / M_PI;
    double acc[5] = {0};
    struct noise_params p = params_one(TERM_B, B, tau0, n);

    (void)state;
    for (int s = 0; s < SEEDS; s++) {
        double *y = generate(&p, 500 + (uint64_t)s, 3, n);

        for (size_t i = 0; i < 5; i++)
            acc[i] += test_avar_textbook(y, n, ms[i]) / SEEDS;
        free(y);
    }
    for (size_t i = 0; i < 5; i++) {
        double tol = 1.25 * avar_bound(FFM, n, ms[i], SEEDS);

        assert_rel(acc[i], b_exact_avar(B, n, ms[i]), tol);
        assert_rel(acc[i], flat, 0.03 + tol); /* m in the 3 % flat range */
    }
}

/*
 * Start-up: every process starts in its stationary distribution. Across G generators
 * (different run seeds) the first sample has variance (J+1) B^2 ln10/pi (B), K^2 tau0
 * (K: b_0 = K sqrt(tau0) g_0) and 2 Q^2 / tau0^2 (Q: e_{-1} drawn too); the sample
 * variance about 0 of G draws has relative sd sqrt(2/G) (Gaussian; for Q's triangular
 * difference of uniforms it is smaller).
 */
static void test_noise_first_sample_stationary(void **state)
{
    enum { G = 4000 };
    const double tau0 = 0.01, c[3] = {0.02, 0.003, 0.002};
    const enum term t[3] = {TERM_B, TERM_K, TERM_Q};
    const double want[3] = {4 * c[0] * c[0] * log(10.0) / M_PI, c[1] * c[1] * tau0,
                            2 * c[2] * c[2] / (tau0 * tau0)};

    (void)state;
    for (int i = 0; i < 3; i++) {
        struct noise_params p = params_one(t[i], c[i], tau0, 1000); /* J = 3 */
        double ss = 0.0;

        for (uint64_t s = 0; s < G; s++) {
            double y;
            struct noise *g = noise_create(&p, 9000 + s, 1);

            assert_non_null(g);
            noise_fill(g, &y, 1);
            ss += y * y;
            noise_destroy(g);
        }
        assert_rel(ss / G, want[i], SIGMAS * sqrt(2.0 / G));
    }
}

/*
 * b_generator NOISE_B_KASDIN selects Kasdin's flicker generator (flicker.h): over 16 seeds
 * x 2^17 samples, m = 1 reads its stationary 2B^2/pi (1/ln2 = 1.443 x flat; the GM sum
 * reads 1.226 x, 12 bounds away), m = 4 its exact +5.0 % (test_flicker.c) and m = 64
 * (exact +0.04 %) is flat within 3 % + the bound. Bounds: the flicker-FM EDF (SP 1065),
 * as for the GM sum. The default (b_generator = 0) is the GM sum, bit-identically.
 */
static void test_noise_bias_kasdin_selected(void **state)
{
    enum { SEEDS = 16 };
    const size_t n = (size_t)1 << 17, ms[3] = {1, 4, 64};
    const double B = 0.02, tau0 = 0.01, flat = B * B * 2.0 * log(2.0) / M_PI;
    const double want[3] = {flat / log(2.0), 1.0500 * flat, flat};
    double acc[3] = {0};
    struct noise_params p = params_one(TERM_B, B, tau0, n), gm = p;
    double *a, *b;

    (void)state;
    p.b_generator = NOISE_B_KASDIN;
    for (int s = 0; s < SEEDS; s++) {
        double *y = generate(&p, 500 + (uint64_t)s, 3, n);

        for (size_t i = 0; i < 3; i++)
            acc[i] += test_avar_textbook(y, n, ms[i]) / SEEDS;
        free(y);
    }
    assert_rel(acc[0], want[0], avar_bound(WFM, n, 1, SEEDS)); /* m = 1: white-like */
    assert_rel(acc[1], want[1], avar_bound(FFM, n, 4, SEEDS));
    assert_rel(acc[2], want[2], 0.03 + avar_bound(FFM, n, 64, SEEDS));
    assert_true(fabs(acc[0] / b_exact_avar(B, n, 1) - 1.0) > 0.15); /* not the GM sum */
    a = generate(&gm, 500, 3, 4096); /* zero-initialized b_generator: the GM sum */
    gm.b_generator = NOISE_B_GM;
    b = generate(&gm, 500, 3, 4096);
    assert_memory_equal(a, b, 4096 * sizeof *a);
    free(b);
    b = generate(&p, 500, 3, 4096);
    assert_true(a[0] != b[0] && a[4095] != b[4095]);
    free(a);
    free(b);
}

/* ---- (e2) G: first-order Gauss-Markov, V: vibration --------------------------------- */

static struct noise_params params_gm(double G, double tc, double tau0, uint64_t n)
{
    struct noise_params p = params_one(TERM_G, G, tau0, n);
    p.shape.gm_tc_s = tc;
    return p;
}

/*
 * G against its exact discrete AVAR (ar1_avar() above: the autocovariance sum, independent
 * of analysis/model.c), averaged over seeds, at m from far below Tc (random-walk-like) to
 * far above (white-like). The AR(1) estimate scatters between those two limits, so the
 * bound takes the larger of the random-walk-FM and white-FM 4-sigma bounds (SP 1065).
 */
static void test_noise_gauss_markov_avar(void **state)
{
    enum { SEEDS = 16 };
    const size_t n = (size_t)1 << 16, ms[] = {1, 4, 32, 128, 512, 2048};
    const double G = 0.01, tau0 = 0.01, tc = 1.28; /* Tc = 128 samples */
    double acc[6] = {0};
    struct noise_params p = params_gm(G, tc, tau0, n);

    (void)state;
    for (int s = 0; s < SEEDS; s++) {
        double *y = generate(&p, 700 + (uint64_t)s, 1, n);
        for (size_t i = 0; i < 6; i++)
            acc[i] += test_avar_textbook(y, n, ms[i]) / SEEDS;
        free(y);
    }
    for (size_t i = 0; i < 6; i++) {
        double tol = fmax(avar_bound(RWFM, n, ms[i], SEEDS), avar_bound(WFM, n, ms[i], SEEDS));
        assert_rel(acc[i], ar1_avar(G * G, tau0 / tc, ms[i]), tol);
    }
}

/* G starts stationary: across generators the first sample has variance G^2 (sd sqrt(2/S)),
 * and the lag-1 correlation over a long record is phi (sd about 1/sqrt(n)). */
static void test_noise_gauss_markov_stationary(void **state)
{
    enum { S = 4000 };
    const double G = 0.02, tau0 = 0.01, tc = 0.05, phi = exp(-tau0 / tc);
    const size_t n = (size_t)1 << 18;
    struct noise_params p = params_gm(G, tc, tau0, 100);
    double ss = 0.0, c0 = 0.0, c1 = 0.0;

    (void)state;
    for (uint64_t s = 0; s < S; s++) {
        double y;
        struct noise *g = noise_create(&p, 3000 + s, 0);
        assert_non_null(g);
        noise_fill(g, &y, 1);
        ss += y * y;
        noise_destroy(g);
    }
    assert_rel(ss / S, G * G, SIGMAS * sqrt(2.0 / S));
    p.record_samples = n;
    double *y = generate(&p, 77, 0, n);
    for (size_t i = 0; i + 1 < n; i++) {
        c0 += y[i] * y[i];
        c1 += y[i] * y[i + 1];
    }
    /* the lag-1 sample correlation of an AR(1): sd sqrt((1 - phi^2) / n) */
    assert_abs(c1 / c0, phi, SIGMAS * sqrt((1.0 - phi * phi) / (double)n));
    free(y);
}

/*
 * V is deterministic given its phase: y_k = A sin(2 pi f tau0 k + theta). Its samples never
 * exceed A; over whole periods the mean square is A^2/2 (peak, not RMS); the phase differs
 * between seeds. The overlapping AVAR of one record is (A'^2/2)(1 - mean of cos(2 omega k +
 * 2 phi0)) over C clusters, so it is within 1/(C |sin omega|) of the phase-averaged exact
 * basis (model.h), whatever the phase: that is the bound.
 */
static void test_noise_vibration_exact(void **state)
{
    const size_t n = 25600; /* 100 s at 256 Hz: 1250 periods of 12.5 Hz */
    const double A = 0.2, f = 12.5, tau0 = 1.0 / 256.0, w = 2.0 * M_PI * f * tau0;
    const size_t ms[] = {1, 3, 10, 20, 41, 100};
    struct noise_params p = params_one(TERM_V, A, tau0, n);
    double ss = 0.0, peak = 0.0;

    (void)state;
    p.shape.vib_hz = f;
    double *y = generate(&p, 5, 0, n), *z = generate(&p, 6, 0, n);
    for (size_t i = 0; i < n; i++) {
        ss += y[i] * y[i];
        peak = fmax(peak, fabs(y[i]));
    }
    assert_true(peak <= A && peak > 0.99 * A);
    assert_rel(ss / (double)n, A * A / 2.0, 1e-9);
    assert_true(fabs(y[0] - z[0]) > 1e-3); /* another seed, another phase */
    for (size_t i = 0; i < sizeof ms / sizeof ms[0]; i++) {
        double dm = (double)ms[i], sm = sin(dm * w / 2.0);
        double exact = A * A * pow(sm, 4) / (dm * dm * pow(sin(w / 2.0), 2));
        double c = (double)(n - 2 * ms[i] + 1);
        double bound = exact / (c * fabs(sin(w))) + 1e-15;
        assert_abs(test_avar_textbook(y, n, ms[i]), exact, bound);
        assert_abs(test_avar_textbook(z, n, ms[i]), exact, bound);
    }
    free(y);
    free(z);
}

/* ---- (f) bias, empty scene ------------------------------------------------------------ */

static void test_noise_bias_only_is_constant(void **state)
{
    struct noise_params p = params_one(TERM_N, 1.0, 0.01, 100);
    double *y;

    (void)state;
    p.terms = 0;
    p.has_bias = true;
    p.bias_dps = -0.3712;
    y = generate(&p, 5, 0, 1000);
    for (size_t i = 0; i < 1000; i++)
        assert_true(y[i] == -0.3712);
    free(y);
    p.has_bias = false;
    y = generate(&p, 5, 0, 1000);
    for (size_t i = 0; i < 1000; i++)
        assert_true(y[i] == 0.0);
    free(y);
}

/* ---- (g) independence of the terms ----------------------------------------------------- */

static struct noise_params params_all(void)
{
    struct noise_params p = params_one(TERM_N, 0.05, 0.01, 5000);

    p.coef[TERM_K] = 0.002;
    p.coef[TERM_B] = 0.01;
    p.coef[TERM_R] = 1e-4;
    p.coef[TERM_Q] = 0.001;
    p.terms = TERM_ALL;
    p.coef[TERM_G] = 0.004;
    p.shape.gm_tc_s = 0.5;
    p.coef[TERM_V] = 0.03;
    p.shape.vib_hz = 7.0;
    p.has_bias = true;
    p.bias_dps = 0.2;
    return p;
}

static void test_noise_terms_independent(void **state)
{
    const size_t n = 5000;
    struct noise_params all = params_all(), one = all, nq = all;
    double *ya = generate(&all, 42, 2, n), *yn, *yq, *ynq, sum[5000] = {0};

    (void)state;
    one.has_bias = false;
    for (unsigned t = 0; t < TERM_COUNT; t++) { /* all terms == bias + sum of each alone */
        double *yt;
        one.terms = TERM_BIT(t);
        yt = generate(&one, 42, 2, n);
        for (size_t i = 0; i < n; i++)
            sum[i] += yt[i];
        free(yt);
    }
    for (size_t i = 0; i < n; i++)
        assert_abs(ya[i], all.bias_dps + sum[i], 1e-12);
    nq.has_bias = false;
    nq.terms = TERM_BIT(TERM_N) | TERM_BIT(TERM_Q);
    one.terms = TERM_BIT(TERM_N);
    yn = generate(&one, 42, 2, n);
    ynq = generate(&nq, 42, 2, n);
    one.terms = TERM_BIT(TERM_Q);
    yq = generate(&one, 42, 2, n);
    for (size_t i = 0; i < n; i++)
        assert_abs(yn[i], ynq[i] - yq[i], 1e-12);
    free(ya);
    free(yn);
    free(yq);
    free(ynq);
}

/* ---- splitting, streams ----------------------------------------------------------------- */

static void split_invariance(enum noise_b_generator bgen)
{
    const size_t n = 10007, chunk[] = {1, 2, 3, 0, 5, 7, 11, 13, 97, 1000, 4999};
    struct noise_params p = params_all();
    double *whole, *parts = malloc(n * sizeof *parts);
    struct noise *g;
    size_t done = 0;

    p.b_generator = bgen; /* Kasdin: record 5000, blocks of 8192, the run crosses one */
    whole = generate(&p, 77, 1, n);
    g = noise_create(&p, 77, 1);
    assert_non_null(g);
    assert_non_null(parts);
    for (size_t c = 0; done < n; c++) {
        size_t k = chunk[c % (sizeof chunk / sizeof chunk[0])];

        k = k > n - done ? n - done : k;
        noise_fill(g, parts + done, k);
        done += k;
    }
    assert_memory_equal(whole, parts, n * sizeof *whole);
    noise_destroy(g);
    free(whole);
    free(parts);
}

static void test_noise_split_invariance(void **state)
{
    (void)state;
    split_invariance(NOISE_B_GM);
    split_invariance(NOISE_B_KASDIN);
}

/* Identical realizations for the same (seed, gyro); disjoint ones otherwise. */
static void test_noise_streams(void **state)
{
    const size_t n = 1000;
    struct noise_params p = params_all();
    double *a = generate(&p, 1234, 0, n), *b = generate(&p, 1234, 0, n);
    double *c = generate(&p, 1234, 1, n), *d = generate(&p, 1235, 0, n);
    size_t same_c = 0, same_d = 0;

    (void)state;
    assert_memory_equal(a, b, n * sizeof *a);
    for (size_t i = 0; i < n; i++) {
        same_c += a[i] == c[i];
        same_d += a[i] == d[i];
    }
    assert_int_equal(same_c, 0);
    assert_int_equal(same_d, 0);
    for (unsigned g1 = 0; g1 < 16; g1++) /* all (gyro, term) seeds distinct */
        for (unsigned t1 = 0; t1 < TERM_COUNT; t1++)
            for (unsigned g2 = g1; g2 < 16; g2++)
                for (unsigned t2 = 0; t2 < TERM_COUNT; t2++)
                    if (g1 != g2 || t1 != t2)
                        assert_true(noise_seed(9, g1, (enum term)t1) !=
                                    noise_seed(9, g2, (enum term)t2));
    free(a);
    free(b);
    free(c);
    free(d);
}

/* ---- (i) parameter checks --------------------------------------------------------------- */

static void expect_einval(const struct noise_params *p)
{
    errno = 0;
    assert_null(noise_create(p, 1, 0));
    assert_int_equal(errno, EINVAL);
}

static void test_noise_create_rejects(void **state)
{
    const double bad[] = {0.0, -1.0, NAN, INFINITY};
    struct noise_params p;
    struct noise *g;

    (void)state;
    expect_einval(NULL);
    for (size_t i = 0; i < 4; i++) {
        p = params_one(TERM_N, 1.0, bad[i], 100); /* tau0 */
        expect_einval(&p);
        for (unsigned t = 0; t < TERM_COUNT; t++) { /* coefficient of a term in the mask */
            p = params_one((enum term)t, bad[i], 0.01, 100);
            expect_einval(&p);
        }
    }
    p = params_one(TERM_B, 1.0, 0.01, 0); /* B without a record length */
    expect_einval(&p);
    for (size_t i = 0; i < 4; i++) { /* G's Tc, V's frequency */
        p = params_gm(1.0, bad[i], 0.01, 100);
        expect_einval(&p);
        p = params_one(TERM_V, 1.0, 0.01, 100);
        p.shape.vib_hz = bad[i];
        expect_einval(&p);
    }
    p = params_one(TERM_N, 1.0, 0.01, 100);
    p.terms |= 1u << TERM_COUNT; /* unknown term bit */
    expect_einval(&p);
    p = params_one(TERM_N, 1.0, 0.01, 100);
    p.has_bias = true;
    p.bias_dps = NAN;
    expect_einval(&p);
    p = params_one(TERM_B, 1.0, 0.01, 100);
    p.b_generator = (enum noise_b_generator)2; /* unknown B generator */
    expect_einval(&p);
    p.b_generator = NOISE_B_KASDIN;
    g = noise_create(&p, 1, 0);
    assert_non_null(g);
    noise_destroy(g);
    p = params_one(TERM_N, 1e300, 1e-300, 100); /* per-sample sd overflows */
    expect_einval(&p);
    p = params_one(TERM_N, 1.0, 0.01, 100);
    p.coef[TERM_K] = NAN; /* coefficients outside the mask are ignored */
    g = noise_create(&p, 1, 0);
    assert_non_null(g);
    noise_destroy(g);
}

static void test_noise_empty_mask_zero(void **state)
{
    struct noise_params p = params_one(TERM_N, 1.0, 0.01, 0);
    struct noise *g;
    double y[64];

    (void)state;
    p.terms = 0;
    g = noise_create(&p, 3, 0);
    assert_non_null(g);
    memset(y, 0xAB, sizeof y);
    noise_fill(g, y, 64);
    for (size_t i = 0; i < 64; i++)
        assert_true(y[i] == 0.0);
    noise_fill(g, y, 0); /* n = 0 is a no-op */
    noise_destroy(g);
    noise_destroy(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_noise_closed_forms_match_data),
        cmocka_unit_test(test_noise_white_variance_and_avar),
        cmocka_unit_test(test_noise_random_walk_avar),
        cmocka_unit_test(test_noise_quantization_avar),
        cmocka_unit_test(test_noise_ramp_exact),
        cmocka_unit_test(test_noise_bias_instability_exact_flat),
        cmocka_unit_test(test_noise_bias_instability_avar),
        cmocka_unit_test(test_noise_first_sample_stationary),
        cmocka_unit_test(test_noise_bias_kasdin_selected),
        cmocka_unit_test(test_noise_gauss_markov_avar),
        cmocka_unit_test(test_noise_gauss_markov_stationary),
        cmocka_unit_test(test_noise_vibration_exact),
        cmocka_unit_test(test_noise_bias_only_is_constant),
        cmocka_unit_test(test_noise_terms_independent),
        cmocka_unit_test(test_noise_split_invariance),
        cmocka_unit_test(test_noise_streams),
        cmocka_unit_test(test_noise_create_rejects),
        cmocka_unit_test(test_noise_empty_mask_zero),
    };

    gsl_set_error_handler_off();
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * test_model.c - the exact discrete AVAR basis (analysis/model.c) against the closed forms
 * of tests/data/closed_form_checks.csv, model_avar() sums and model_alpha() dominance.
 */
#include "testutil.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "analysis/edf.h"
#include "analysis/model.h"
#include "core/scene.h"
#include "sim/simrun.h"
#include "core/terms.h"

/* One CSV process mapped onto a term: coefficient^2 as a function of tau0. */
struct csv_map {
    const char *process;
    enum term term;
    double coef2_per; /* coef^2 = coef2_per * tau0^tau0_pow */
    int tau0_pow;
    size_t seen;
};

/* Split a CSV line into at most @max fields in place; returns the field count. */
static size_t csv_split(char *line, char **field, size_t max)
{
    size_t k = 0;
    char *save = NULL;
    for (char *tok = strtok_r(line, ",\n", &save); tok && k < max;
         tok = strtok_r(NULL, ",\n", &save))
        field[k++] = tok;
    return k;
}

static double map_coef(const struct csv_map *mp, double tau0)
{
    return sqrt(mp->coef2_per * pow(tau0, mp->tau0_pow));
}

/* Check one CSV row against its term; returns 1 when the row belonged to a mapped process. */
static int check_row(char **f, struct csv_map *maps, size_t nmaps)
{
    for (size_t k = 0; k < nmaps; k++) {
        if (strcmp(f[0], maps[k].process) != 0)
            continue;
        uint64_t m = strtoull(f[2], NULL, 10);
        double tau0 = strtod(f[3], NULL), want = strtod(f[4], NULL);
        double coef[TERM_COUNT] = {0};
        coef[maps[k].term] = map_coef(&maps[k], tau0);
        double c2 = coef[maps[k].term] * coef[maps[k].term];
        assert_rel(c2 * model_basis(maps[k].term, m, tau0), want, 1e-9);
        assert_rel(model_avar(coef, TERM_BIT(maps[k].term), m, tau0), want, 1e-9);
        maps[k].seen++;
        return 1;
    }
    return 0;
}

static void test_model_closed_form_csv(void **state)
{
    (void)state;
    struct csv_map maps[] = {
        {"white", TERM_N, 1.0, 1, 0},                     /* s^2 = 1: N^2 = s^2 tau0 */
        {"random_walk", TERM_K, 1.0, -1, 0},              /* w^2 = 1: K^2 = w^2 / tau0 */
        {"angle_quantization", TERM_Q, 1.0 / 12.0, 0, 0}, /* q = 1: Q^2 = q^2/12 */
        {"ramp", TERM_R, 1.0, 0, 0},                      /* R = 1 per tau0^2, tau0 = 1 */
    };
    const size_t nmaps = sizeof maps / sizeof maps[0];
    char path[256], line[512];
    FILE *fp = fopen(test_data_path("closed_form_checks.csv", path, sizeof path), "r");
    assert_non_null(fp);
    assert_non_null(fgets(line, sizeof line, fp)); /* header */
    assert_non_null(strstr(line, "process,params,m,tau0,avar_exact"));
    size_t used = 0;
    while (fgets(line, sizeof line, fp)) {
        char *f[8];
        if (csv_split(line, f, 8) < 5)
            continue;
        used += (size_t)check_row(f, maps, nmaps);
    }
    fclose(fp);
    assert_true(used >= 36);
    for (size_t k = 0; k < nmaps; k++)
        assert_true(maps[k].seen >= 9);
}

static void test_model_basis_values(void **state)
{
    (void)state;
    const double tau0 = 1.0 / 256.0;
    /* K at m = 1 is tau0/2, 1.5 x the continuous tau/3 */
    assert_rel(model_basis(TERM_K, 1, tau0), tau0 / 2.0, 1e-15);
    assert_rel(model_basis(TERM_K, 1000, tau0), 2000001.0 * tau0 / 6000.0, 1e-15);
    /* B: asymptotic from m = 5, the generator's excess below (test_model_b_small_m) */
    assert_rel(model_basis(TERM_B, 7, tau0), 2.0 * log(2.0) / M_PI, 1e-15);
    assert_rel(model_basis(TERM_B, 5, tau0), 2.0 * log(2.0) / M_PI, 1e-15);
    assert_rel(model_basis(TERM_B, UINT64_C(1) << 40, tau0), 2.0 * log(2.0) / M_PI, 1e-15);
    assert_rel(model_basis(TERM_B, 1, tau0), 1.22636269459172069 * 2.0 * log(2.0) / M_PI, 1e-15);
    assert_rel(model_basis(TERM_N, 4, tau0), 64.0, 1e-15);
    assert_rel(model_basis(TERM_R, 256, tau0), 0.5, 1e-15);
    assert_rel(model_basis(TERM_Q, 512, tau0), 0.75, 1e-15);
    /* large m: no overflow or loss in (2m^2 + 1) */
    assert_rel(model_basis(TERM_K, UINT64_C(1) << 40, 1.0), ldexp(1.0, 40) / 3.0, 1e-15);
}

/* Exact AVAR of the sim/noise.h B generator at m (B = 1): the sum over j = 0..J of the
 * AR(1) AVAR (variance ln10/pi, phi_j = exp(-10^-j)), written as
 * (s^2/m^2) sum_{l=1}^{2m-1} c_l expm1(-l h) with c_l = 2m - 3l (l <= m), l - 2m (l > m). */
static double b_generator_avar(unsigned J, unsigned m)
{
    double a = 0.0, dm = m;
    for (unsigned j = 0; j <= J; j++) {
        double h = pow(10.0, -(double)j), s = 0.0;
        for (unsigned l = 1; l < 2 * m; l++) {
            double dl = l, c = l <= m ? 2 * dm - 3 * dl : dl - 2 * dm;
            s += c * expm1(-h * dl);
        }
        a += log(10.0) / M_PI * s / (dm * dm);
    }
    return a;
}

/* The B basis at m <= 4 is the generator's exact AVAR (large J); from m = 5 it is the
 * asymptote, which the generator follows within its 3 % ripple (noise.h). */
static void test_model_b_small_m(void **state)
{
    (void)state;
    const double flat = 2.0 * log(2.0) / M_PI;
    for (unsigned m = 1; m <= 4; m++) {
        double b = model_basis(TERM_B, m, 0.01);
        assert_rel(b, b_generator_avar(40, m), 1e-13);
        /* records of more than 100 samples (J >= 3): within 5.1e-4 (model.h) */
        assert_rel(b, b_generator_avar(3, m), 5.1e-4);
        assert_true(b > flat && (m == 1 || b < model_basis(TERM_B, m - 1, 0.01)));
    }
    assert_rel(model_basis(TERM_B, 1, 1.0), 1.226362694591720 * flat, 1e-14);
    assert_rel(model_basis(TERM_B, 2, 1.0), 1.096171927216924 * flat, 1e-14);
    assert_rel(model_basis(TERM_B, 3, 1.0), 1.045091421390637 * flat, 1e-14);
    assert_rel(model_basis(TERM_B, 4, 1.0), 1.013486674286271 * flat, 1e-14);
    for (unsigned m = 5; m <= 64; m++) {
        assert_rel(model_basis(TERM_B, m, 1.0), flat, 1e-15);
        assert_rel(b_generator_avar(40, m), flat, 0.03);
    }
}

static void test_model_basis_bad_args(void **state)
{
    (void)state;
    assert_true(isnan(model_basis(TERM_N, 0, 1.0)));
    assert_true(isnan(model_basis(TERM_N, 1, 0.0)));
    assert_true(isnan(model_basis(TERM_K, 1, -1.0)));
    assert_true(isnan(model_basis(TERM_B, 1, NAN)));
    assert_true(isnan(model_basis(TERM_R, 1, INFINITY)));
    assert_true(isnan(model_basis(TERM_COUNT, 1, 1.0)));
    assert_true(isnan(model_basis((enum term) - 1, 1, 1.0)));
}

static void test_model_avar_sum(void **state)
{
    (void)state;
    const double tau0 = 1e-3;
    const double coef[TERM_COUNT] = {0.05, 1e-3, 0.003, 3e-5, 0.006};
    for (uint64_t m = 1; m <= (UINT64_C(1) << 30); m *= 4) {
        double sum = 0.0;
        for (int t = 0; t <= TERM_Q; t++)
            sum += coef[t] * coef[t] * model_basis((enum term)t, m, tau0);
        assert_rel(model_avar(coef, TERM_IEEE, m, tau0), sum, 1e-15);
        double nk = coef[TERM_N] * coef[TERM_N] * model_basis(TERM_N, m, tau0) +
                    coef[TERM_K] * coef[TERM_K] * model_basis(TERM_K, m, tau0);
        assert_rel(model_avar(coef, TERM_BIT(TERM_N) | TERM_BIT(TERM_K), m, tau0), nk, 1e-15);
    }
    /* entries outside the mask are never read */
    const double odd[TERM_COUNT] = {2.0, NAN, INFINITY, NAN, NAN};
    assert_rel(model_avar(odd, TERM_BIT(TERM_N), 4, 1.0), 1.0, 1e-15);
    assert_abs(model_avar(coef, 0, 4, 1.0), 0.0, 0.0);
}

/* N^2/m = K^2 (2m^2+1)/(6m) at tau0 = 1: m^2 = (6 N^2/K^2 - 1)/2, m* = 173.2 for N/K = 100 */
static void test_model_alpha_crossover_nk(void **state)
{
    (void)state;
    const double coef[TERM_COUNT] = {[TERM_N] = 1.0, [TERM_K] = 0.01};
    const unsigned mask = TERM_BIT(TERM_N) | TERM_BIT(TERM_K);
    double mstar = sqrt((6.0 * 1e4 - 1.0) / 2.0);
    assert_true(mstar > 173.0 && mstar < 174.0);
    assert_int_equal(model_alpha(coef, mask, 1, 1.0), 0);
    assert_int_equal(model_alpha(coef, mask, 173, 1.0), 0);
    assert_int_equal(model_alpha(coef, mask, 174, 1.0), -2);
    assert_int_equal(model_alpha(coef, mask, 100000, 1.0), -2);
    /* K alone, or N alone, whatever m */
    assert_int_equal(model_alpha(coef, TERM_BIT(TERM_K), 1, 1.0), -2);
    assert_int_equal(model_alpha(coef, TERM_BIT(TERM_N), 100000, 1.0), 0);
}

/* Five terms, each dominant on part of the grid: Q, N, B, K, R in order of tau. */
static void test_model_alpha_five_terms(void **state)
{
    (void)state;
    const double tau0 = 1e-3;
    const double coef[TERM_COUNT] = {
        [TERM_N] = 1e-3, [TERM_K] = 1e-5, [TERM_B] = 1e-3, [TERM_R] = 1e-9, [TERM_Q] = 1e-4};
    assert_int_equal(model_alpha(coef, TERM_IEEE, 1, tau0), 2);          /* Q 3e-2, N 1e-3 */
    assert_int_equal(model_alpha(coef, TERM_IEEE, 100, tau0), 0);        /* N 1e-5, Q 3e-6 */
    assert_int_equal(model_alpha(coef, TERM_IEEE, 100000, tau0), -1);    /* B 4.4e-7, N 1e-8 */
    assert_int_equal(model_alpha(coef, TERM_IEEE, 100000000, tau0), -2); /* K 3.3e-6, B 4.4e-7 */
    assert_int_equal(model_alpha(coef, TERM_IEEE, UINT64_C(1) << 40, tau0), -2); /* R 0.6, K 0.04 */
    assert_int_equal(model_alpha(coef, 0, 1, tau0), 0);                          /* empty mask */
    assert_int_equal(model_alpha(coef, TERM_BIT(TERM_B), 1, tau0), -1);
}

/* The filtered white basis against a direct computation: AVAR(m) = s^2 sum (c * h)^2 / (2 m^2)
 * with c = [-1 x m, +1 x m] and h the cascade of two 2^M boxcars (unit gain), tau0 = 1. */
static double direct_filtered_white(unsigned fm, uint64_t m)
{
    size_t L = (size_t)1 << fm, nh = 2 * L - 1, nc = 2 * (size_t)m, ny = nc + nh - 1;
    double sum = 0.0;
    for (size_t k = 0; k < ny; k++) {
        double y = 0.0;
        for (size_t j = 0; j < nh; j++) {
            if (k < j || k - j >= nc)
                continue;
            double h = (double)(j < L ? j + 1 : nh - j) / (double)(L * L);
            y += (k - j < m ? -1.0 : 1.0) * h;
        }
        sum += y * y;
    }
    return sum / (2.0 * (double)m * (double)m);
}

static void test_model_filtered_white_exact(void **state)
{
    (void)state;
    assert_rel(model_filter_s1(0), 0.0, 1e-15);
    assert_true(isnan(model_filter_s1(8)));
    for (unsigned fm = 1; fm <= 4; fm++) {
        uint64_t mmin = model_filter_m_min(fm);
        assert_int_equal(mmin, (2u << fm) - 2);
        assert_true(isnan(model_basis_filtered(TERM_N, mmin - 1, 1.0, fm)));
        const uint64_t ms[] = {mmin, mmin + 1, 2 * mmin, 100, 1000};
        for (size_t i = 0; i < sizeof ms / sizeof ms[0]; i++) {
            if (ms[i] < mmin)
                continue;
            assert_rel(model_basis_filtered(TERM_N, ms[i], 1.0, fm),
                       direct_filtered_white(fm, ms[i]), 1e-12);
            assert_rel(model_basis_filtered(TERM_K, ms[i], 1.0, fm),
                       model_basis(TERM_K, ms[i], 1.0), 1e-15);
        }
    }
    assert_rel(model_basis_filtered(TERM_N, 3, 0.5, 0), model_basis(TERM_N, 3, 0.5), 1e-15);
}

/* ---- G: first-order Gauss-Markov, V: sinusoid ----------------------------------------- */

/* The oracle of G: AVAR / G^2 = (1/m^2) sum_{l=1}^{2m-1} c_l (phi^l - 1), c_l = 2m - 3l (l <= m),
 * l - 2m (l > m), straight from the autocovariance G^2 phi^|l| (sum_l c_l = 0 removes
 * l = 0; expm1 keeps the digits when phi -> 1), in long double. */
static double gm_oracle(double h, uint64_t m)
{
    long double s = 0.0L, dm = (long double)m;
    for (uint64_t l = 1; l < 2 * m; l++) {
        long double dl = (long double)l, c = l <= m ? 2 * dm - 3 * dl : dl - 2 * dm;
        s += c * expm1l(-(long double)h * dl);
    }
    return (double)(s / (dm * dm));
}

/* The closed form (model.h) and its eps series against the oracle, on both sides of the
 * switch at m eps = 0.1 and from Tc = tau0/2 to 1e7 tau0 (the oracle in long double keeps
 * about 1e-15 here); the CSV's AR(1) rows (Tc = 100 samples, variance 1). */
static void test_model_gm_basis_exact(void **state)
{
    (void)state;
    const double tcs[] = {0.5, 1.0, 3.0, 10.0, 99.0, 1e3, 1e5, 1e7};
    const uint64_t ms[] = {1, 2, 3, 5, 9, 10, 11, 33, 100, 1000, 4096};
    struct term_shape sh = {0};
    for (size_t i = 0; i < sizeof tcs / sizeof tcs[0]; i++) {
        sh.gm_tc_s = tcs[i];
        for (size_t j = 0; j < sizeof ms / sizeof ms[0]; j++)
            assert_rel(model_basis_sh(TERM_G, ms[j], 1.0, &sh), gm_oracle(1.0 / tcs[i], ms[j]),
                       1e-13);
    }
    sh.gm_tc_s = 10.0 / 1.0;
    assert_rel(model_basis_sh(TERM_G, 1, 1.0, &sh), -expm1(-0.1), 1e-15); /* m = 1: 1 - phi */
    sh.gm_tc_s = 0.25; /* tau0 = 2.5 ms, Tc = 100 samples */
    assert_rel(model_basis_sh(TERM_G, 256, 0.0025, &sh), 3.6976746801e-01, 1e-10);
    assert_rel(model_basis_sh(TERM_G, 1, 0.0025, &sh), 9.9501662513e-03, 1e-10);
    /* random-walk limit tau << Tc: K^2 = 2 G^2 / Tc, discrete (2m^2+1) K^2 tau0/(6m) */
    sh.gm_tc_s = 1e6;
    assert_rel(model_basis_sh(TERM_G, 1, 1.0, &sh), 2.0 / 1e6 * model_basis(TERM_K, 1, 1.0), 2e-6);
    /* white limit tau >> Tc: N^2 = G^2 tau0 sum_l phi^|l| = G^2 tau0 (1 + phi)/(1 - phi), the
     * discrete 2 G^2 Tc (+8.2 % at Tc = tau0); relative correction ~ 1.5 Tc / tau */
    sh.gm_tc_s = 1.0;
    double n2 = (1.0 + exp(-1.0)) / -expm1(-1.0);
    assert_rel(model_basis_sh(TERM_G, 100000, 1.0, &sh) / (n2 * model_basis(TERM_N, 100000, 1.0)),
               1.0, 2e-5);
}

/* The AVAR of the continuous process peaks at tau = 1.893 Tc at sigma = 0.6174 G (allan.md);
 * the discrete one with Tc = 1000 tau0 does too, within the grid step. */
static void test_model_gm_peak(void **state)
{
    (void)state;
    struct term_shape sh = {.gm_tc_s = 1000.0};
    uint64_t best = 1;
    for (uint64_t m = 1; m <= 10000; m++)
        if (model_basis_sh(TERM_G, m, 1.0, &sh) > model_basis_sh(TERM_G, best, 1.0, &sh))
            best = m;
    assert_rel((double)best, 1893.0, 0.002);
    assert_rel(sqrt(model_basis_sh(TERM_G, best, 1.0, &sh)), 0.6174, 2e-4);
}

/* The oracle of V: AVAR = (1/(2m^2)) sum_{|l|<2m} w_l r(l), r(l) = (A^2/2) cos(omega l), with
 * w_l = 2m - 3|l| (|l| <= m), |l| - 2m (m < |l| < 2m): the cluster kernel's autocorrelation. */
static double vib_oracle(double c, uint64_t m)
{
    long double s = 0.0L, dm = (long double)m;
    for (int64_t l = -(int64_t)(2 * m - 1); l < (int64_t)(2 * m); l++) {
        long double al = (long double)(l < 0 ? -l : l);
        long double w = al <= dm ? 2 * dm - 3 * al : al - 2 * dm;
        s += w * 0.5L * cosl(2.0L * (long double)M_PI * (long double)c * (long double)l);
    }
    return (double)(s / (2.0L * dm * dm));
}

static void test_model_vib_basis_exact(void **state)
{
    (void)state;
    const double tau0 = 1.0 / 256.0, fs[] = {0.01, 1.0, 12.5, 50.0, 127.0};
    const uint64_t ms[] = {1, 2, 3, 7, 20, 21, 64, 500};
    struct term_shape sh = {0};
    for (size_t i = 0; i < sizeof fs / sizeof fs[0]; i++) {
        sh.vib_hz = fs[i];
        for (size_t j = 0; j < sizeof ms / sizeof ms[0]; j++) {
            double want = vib_oracle(fs[i] * tau0, ms[j]);
            assert_abs(model_basis_sh(TERM_V, ms[j], tau0, &sh), want, 1e-12 * (1.0 + want));
        }
    }
    /* a whole number of periods per cluster: zero (12.5 Hz at 256 Hz: m = 512/25 k, k = 25) */
    sh.vib_hz = 16.0; /* 16 samples per period */
    assert_abs(model_basis_sh(TERM_V, 16, tau0, &sh), 0.0, 1e-30);
    assert_abs(model_basis_sh(TERM_V, 48, tau0, &sh), 0.0, 1e-30);
    /* half a period per cluster: the maximum, sin^4 = 1 */
    assert_rel(model_basis_sh(TERM_V, 8, tau0, &sh), 1.0 / (64.0 * pow(sin(M_PI / 16.0), 2)),
               1e-14);
    /* continuous limit f tau0 -> 0: sin^4(pi f tau) / (pi f tau)^2 */
    sh.vib_hz = 1e-3;
    double x = M_PI * 1e-3 * 200.0 * tau0;
    assert_rel(model_basis_sh(TERM_V, 200, tau0, &sh), pow(sin(x), 4) / (x * x), 1e-6);
    /* aliasing: f and fs - f give the same sampled AVAR */
    sh.vib_hz = 200.0;
    struct term_shape alias = {.vib_hz = 56.0};
    assert_rel(model_basis_sh(TERM_V, 5, tau0, &sh), model_basis_sh(TERM_V, 5, tau0, &alias),
               1e-12);
}

/* V through SENS_AVG: the gain is |sum_j h_j e^{-i omega j}| of the triangle h (two boxcars). */
static void test_model_vib_filtered_gain(void **state)
{
    (void)state;
    const double tau0 = 1.0 / 256.0;
    for (unsigned fm = 0; fm <= 4; fm++) {
        size_t L = (size_t)1 << fm, nh = 2 * L - 1;
        for (double f = 1.0; f < 128.0; f += 17.0) {
            double re = 0.0, im = 0.0, w = 2.0 * M_PI * f * tau0;
            for (size_t j = 0; j < nh; j++) {
                double h = (double)(j < L ? j + 1 : nh - j) / (double)(L * L);
                re += h * cos(w * (double)j);
                im -= h * sin(w * (double)j);
            }
            double g = model_vib_gain(f, tau0, fm);
            assert_rel(fabs(g), hypot(re, im), 1e-12);
            struct term_shape sh = {.vib_hz = f};
            uint64_t m = model_filter_m_min(fm) + 3;
            assert_rel(model_basis_filtered_sh(TERM_V, m, tau0, fm, &sh),
                       g * g * model_basis_sh(TERM_V, m, tau0, &sh), 1e-14);
        }
    }
    assert_true(isnan(model_vib_gain(1.0, tau0, 8)));
}

/* Without a shape G and V are NaN; model_alpha_sh(): G as RW below Tc, white above; V never. */
static void test_model_shaped_alpha_and_bad(void **state)
{
    (void)state;
    struct term_shape sh = {.gm_tc_s = 10.0, .vib_hz = 5.0};
    const double coef[TERM_COUNT] = {[TERM_N] = 1e-6, [TERM_G] = 1.0, [TERM_V] = 100.0};
    const unsigned gv = TERM_BIT(TERM_G) | TERM_BIT(TERM_V) | TERM_BIT(TERM_N);
    assert_true(isnan(model_basis(TERM_G, 4, 1.0)));
    assert_true(isnan(model_basis(TERM_V, 4, 1.0)));
    assert_true(isnan(model_basis_sh(TERM_G, 4, 1.0, &(struct term_shape){.vib_hz = 5.0})));
    assert_true(isnan(model_basis_sh(TERM_V, 4, 1.0, &(struct term_shape){.gm_tc_s = 5.0})));
    assert_int_equal(model_alpha_sh(coef, gv, 1, 0.1, &sh), -2);   /* tau 0.1 s < Tc */
    assert_int_equal(model_alpha_sh(coef, gv, 1000, 0.1, &sh), 0); /* tau 100 s > Tc */
    assert_int_equal(model_alpha_sh(coef, TERM_BIT(TERM_V), 3, 0.1, &sh), 0);
    double sum = 1e-12 * model_basis(TERM_N, 7, 0.1) + model_basis_sh(TERM_G, 7, 0.1, &sh) +
                 1e4 * model_basis_sh(TERM_V, 7, 0.1, &sh);
    assert_rel(model_avar_sh(coef, gv, 7, 0.1, &sh), sum, 1e-15);
}

/* Reads at the internal rate: the read model is the filtered white basis (m >= its
 * minimum), with s = 1; integer r without a filter: white reads, N_read^2 = N^2 r. */
static void test_model_decim_consistent_limits(void **state)
{
    struct model_decim d;

    (void)state;
    for (unsigned fm = 0; fm <= 3; fm++) {
        assert_int_equal(model_decim_init(&d, 256.0, 256.0, fm), 0);
        assert_true(d.exact && d.positions == 1);
        assert_rel(model_decim_n_gain(&d), 1.0, 1e-14);
        for (uint64_t m = model_filter_m_min(fm); m < 40; m++)
            assert_rel(model_basis_decim(TERM_N, m, 1.0 / 256, &d),
                       model_basis_filtered(TERM_N, m, 1.0 / 256, fm), 1e-12);
    }
    assert_int_equal(model_decim_init(&d, 100.0, 50.0, 0), 0);
    assert_rel(model_decim_n_gain(&d), 2.0, 1e-15);
    for (uint64_t m = 1; m < 50; m++)
        assert_rel(model_basis_decim(TERM_N, m, 0.02, &d), model_basis(TERM_N, m, 0.02), 1e-14);
    /* Q without a filter, r = 2: white reads of variance 2 Q^2 / tau_int^2 */
    for (uint64_t m = 1; m < 50; m++)
        assert_rel(model_basis_decim(TERM_Q, m, 0.02, &d), 2.0 * 100.0 * 100.0 / (double)m, 1e-14);
    assert_int_equal(model_decim_init(&d, 256.0, 50.0, 0), 0);
    assert_true(d.exact);
    assert_int_equal(d.positions, 25);
    assert_int_equal(model_decim_init(&d, 256.0, 1.99, 0), -EINVAL); /* r > 128 */
    assert_int_equal(model_decim_init(&d, 50.0, 256.0, 0), -EINVAL); /* not decimating */
}

/*
 * The read basis against the simulator itself: gyro-sim's run (noise generator, SENS_AVG
 * filter, rounding, reads at 50 Hz of 256 SPS, r = 5.12) over 200 seeds of 2000 reads; the
 * mean overlapping AVAR of the counts at m = 1..8 reads must match
 *   N^2 / tau_int * model_decim_white(m) + lsb^2 / (12 m)        (rounding: white per read)
 * within 4 sigma, sigma = AVAR sqrt(2 / (EDF R)), EDF of white noise (Greenhall-Riley) at
 * the record's length, R = 200 runs: ~0.8 % at m = 1. M = 0: aliasing, N_read^2 = 5.12 N^2;
 * M = 3 (15 taps > 5 samples): consecutive reads overlap. For M = 3 the same check
 * rejects the model without the lag terms (rho(0)/m, no overlap) by more than 10 sigma.
 */
static void decim_vs_simulation(unsigned fm)
{
    enum { RUNS = 200 };
    static const uint64_t ms[] = {1, 2, 3, 4, 6, 8};
    const size_t nm = sizeof ms / sizeof ms[0];
    char text[256], err[SCENE_ERR_MAX];
    struct scene sc;
    struct model_decim d;
    double mean[8] = {0};
    const double n_coef = 0.25; /* ~54 LSB per sample before the filter: dithered */

    snprintf(text, sizeof text,
             "[scene]\nrate = 256 Hz\nread_rate = 50 Hz\nduration = 40 s\n"
             "[gyro X]\nfilter = %u\nN = %g deg/sqrt(s)\n",
             fm, n_coef);
    assert_int_equal(scene_parse(text, "decim.ini", &sc, err, sizeof err), 0);
    assert_int_equal(sc.reads, 2000);
    double *y = malloc(sc.reads * sizeof *y);
    assert_non_null(y);
    for (unsigned seed = 1; seed <= RUNS; seed++) {
        struct simrun *r = simrun_create(&sc, seed, false, NULL, 0);
        uint8_t out[SCENE_MAX_GYROS][FRAME_DLC];
        struct frame_raw raw[SCENE_MAX_GYROS];
        assert_non_null(r);
        for (uint64_t j = 0; j < sc.reads; j++) {
            assert_int_equal(simrun_step(r, out, raw), 0);
            y[j] = frame_gyro_counts(raw[0].gyro_out) * sc.gyro[0].lsb_dps;
        }
        simrun_destroy(r);
        for (size_t i = 0; i < nm; i++)
            mean[i] += test_avar_textbook(y, sc.reads, ms[i]) / RUNS;
    }
    free(y);
    assert_int_equal(model_decim_init(&d, 256.0, 50.0, fm), 0);
    double s2 = n_coef * n_coef * 256.0, q = sc.gyro[0].lsb_dps * sc.gyro[0].lsb_dps / 12.0;
    for (size_t i = 0; i < nm; i++) {
        double want = s2 * model_decim_white(&d, ms[i]) + q / (double)ms[i];
        double edf = edf_avar(0, ms[i], sc.reads + 1, AVAR_OVERLAPPING);
        double sigma = want * sqrt(2.0 / (edf * RUNS));
        if (fabs(mean[i] - want) > 4.0 * sigma) {
            print_error("M = %u, m = %llu: simulated %.6g, model %.6g, sigma %.3g\n", fm,
                        (unsigned long long)ms[i], mean[i], want, sigma);
            fail();
        }
        if (fm == 3) {
            double no_overlap = s2 * d.rho_n[0] / (double)ms[i] + q / (double)ms[i];
            assert_true(fabs(mean[i] - no_overlap) > 10.0 * sigma);
        }
    }
    /* the convention: at r = 5.12 without a filter N_read^2 / N^2 = r exactly */
    if (fm == 0)
        assert_rel(model_decim_n_gain(&d), 5.12, 1e-14);
}

static void test_model_decim_white_vs_simulation_m0(void **state)
{
    (void)state;
    decim_vs_simulation(0);
}

static void test_model_decim_white_vs_simulation_m3(void **state)
{
    (void)state;
    decim_vs_simulation(3);
}

/* ---- rounding to counts ---- */

/* A seeded normal generator of the test's own (splitmix64, Box-Muller). */
static double test_uniform(uint64_t *st)
{
    uint64_t z = (*st += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return ((double)(z >> 11) + 0.5) / 9007199254740992.0;
}

static double test_normal(uint64_t *st)
{
    double u = test_uniform(st), v = test_uniform(st);
    return sqrt(-2.0 * log(u)) * cos(2.0 * M_PI * v);
}

/* The exact rounded variance against 400000 rounded Gaussians at several s and offsets:
 * within 5 standard errors of the sample variance (sqrt((m4 - var^2) / n), at least
 * sqrt(var / n) for rare jumps); 25 cases: P(any beyond 5 SE) < 25 x 6e-7. */
static void test_model_rounded_var_matches_simulation(void **state)
{
    static const double sd[] = {0.05, 0.15, 0.3, 0.5, 1.0};
    static const double mu[] = {0.0, 0.25, 0.5, 3.37, -1.8};
    const size_t n = 400000;
    uint64_t st = 12;
    (void)state;
    for (size_t i = 0; i < sizeof sd / sizeof sd[0]; i++)
        for (size_t j = 0; j < sizeof mu / sizeof mu[0]; j++) {
            double mean, var, s1 = 0.0, s2 = 0.0, s4 = 0.0;
            assert_int_equal(model_rounded_moments(mu[j], sd[i], &mean, &var), 0);
            for (size_t k = 0; k < n; k++)
                s1 += nearbyint(mu[j] + sd[i] * test_normal(&st));
            double c = s1 / (double)n;
            st = 12 + 1000 * i + j; /* a second pass for the central moments */
            for (size_t k = 0; k < n; k++) {
                double d = nearbyint(mu[j] + sd[i] * test_normal(&st)) - c;
                s2 += d * d;
                s4 += d * d * d * d;
            }
            double v = s2 / (double)n, se = sqrt((s4 / (double)n - v * v) / (double)n);
            /* a rare jump (s = 0.05): the binomial's sd of the count, sqrt(var / n) */
            se = fmax(se, sqrt(var / (double)n));
            assert_true(fabs(v - var) <= 5.0 * se + 1e-12);
            assert_true(fabs(mean - mu[j]) <= 0.5);
        }
}

/* The limits: Sheppard for large s, the offset's fraction for small s; and the inverse. */
static void test_model_rounded_limits_and_inverse(void **state)
{
    double mean, var, m, s;
    (void)state;
    assert_int_equal(model_rounded_moments(0.3, 2.0, &mean, &var), 0);
    assert_true(fabs(var - (4.0 + 1.0 / 12.0)) < 1e-12);
    assert_true(fabs(mean - 0.3) < 1e-12);
    assert_int_equal(model_rounded_moments(0.3, 9.0, &mean, &var), 0);
    assert_true(fabs(var - (81.0 + 1.0 / 12.0)) < 1e-12);
    assert_int_equal(model_rounded_moments(0.0, 0.1, &mean, &var), 0);
    assert_true(var < 1e-6); /* P(|X| > 1/2) at 5 sigma */
    assert_int_equal(model_rounded_moments(0.5, 0.1, &mean, &var), 0);
    assert_true(fabs(var - 0.25) < 1e-3); /* a fair coin between 0 and 1 */
    assert_int_equal(model_rounded_moments(0.0, -1.0, &mean, &var), -EINVAL);
    assert_int_equal(model_rounded_moments(NAN, 1.0, &mean, &var), -EINVAL);
    assert_int_equal(model_rounded_moments(1.0, 0.2, &mean, &var), 0);
    assert_int_equal(model_rounded_input(mean, var, &m, &s), 0);
    assert_true(fabs(s - 0.2) < 1e-6 && fabs(m - 1.0) < 1e-6);
    assert_int_equal(model_rounded_moments(-2.3, 0.35, &mean, &var), 0);
    assert_int_equal(model_rounded_input(mean, var, &m, &s), 0);
    assert_true(fabs(s - 0.35) < 1e-6 && fabs(m + 2.3) < 1e-6);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model_closed_form_csv),
        cmocka_unit_test(test_model_basis_values),
        cmocka_unit_test(test_model_basis_bad_args),
        cmocka_unit_test(test_model_avar_sum),
        cmocka_unit_test(test_model_alpha_crossover_nk),
        cmocka_unit_test(test_model_alpha_five_terms),
        cmocka_unit_test(test_model_b_small_m),
        cmocka_unit_test(test_model_filtered_white_exact),
        cmocka_unit_test(test_model_gm_basis_exact),
        cmocka_unit_test(test_model_gm_peak),
        cmocka_unit_test(test_model_vib_basis_exact),
        cmocka_unit_test(test_model_vib_filtered_gain),
        cmocka_unit_test(test_model_shaped_alpha_and_bad),
        cmocka_unit_test(test_model_decim_consistent_limits),
        cmocka_unit_test(test_model_decim_white_vs_simulation_m0),
        cmocka_unit_test(test_model_decim_white_vs_simulation_m3),
        cmocka_unit_test(test_model_rounded_var_matches_simulation),
        cmocka_unit_test(test_model_rounded_limits_and_inverse),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

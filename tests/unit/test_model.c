/*
 * test_model.c - the exact discrete AVAR basis (analysis/model.c) against the closed forms
 * of tests/data/closed_form_checks.csv, model_avar() sums and model_alpha() dominance.
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "model.h"
#include "terms.h"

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

static void test_closed_form_csv(void **state)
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

static void test_basis_values(void **state)
{
    (void)state;
    const double tau0 = 1.0 / 256.0;
    /* K at m = 1 is tau0/2, 1.5 x the continuous tau/3 */
    assert_rel(model_basis(TERM_K, 1, tau0), tau0 / 2.0, 1e-15);
    assert_rel(model_basis(TERM_K, 1000, tau0), 2000001.0 * tau0 / 6000.0, 1e-15);
    /* B: asymptotic from m = 5, the generator's excess below (test_b_small_m) */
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
static void test_b_small_m(void **state)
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

static void test_basis_bad_args(void **state)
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
        for (int t = 0; t < TERM_COUNT; t++)
            sum += coef[t] * coef[t] * model_basis((enum term)t, m, tau0);
        assert_rel(model_avar(coef, TERM_ALL, m, tau0), sum, 1e-15);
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
static void test_alpha_crossover_nk(void **state)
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
static void test_alpha_five_terms(void **state)
{
    (void)state;
    const double tau0 = 1e-3;
    const double coef[TERM_COUNT] = {
        [TERM_N] = 1e-3, [TERM_K] = 1e-5, [TERM_B] = 1e-3, [TERM_R] = 1e-9, [TERM_Q] = 1e-4};
    assert_int_equal(model_alpha(coef, TERM_ALL, 1, tau0), 2);          /* Q 3e-2, N 1e-3 */
    assert_int_equal(model_alpha(coef, TERM_ALL, 100, tau0), 0);        /* N 1e-5, Q 3e-6 */
    assert_int_equal(model_alpha(coef, TERM_ALL, 100000, tau0), -1);    /* B 4.4e-7, N 1e-8 */
    assert_int_equal(model_alpha(coef, TERM_ALL, 100000000, tau0), -2); /* K 3.3e-6, B 4.4e-7 */
    assert_int_equal(model_alpha(coef, TERM_ALL, UINT64_C(1) << 40, tau0), -2); /* R 0.6, K 0.04 */
    assert_int_equal(model_alpha(coef, 0, 1, tau0), 0);                         /* empty mask */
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

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_closed_form_csv),
        cmocka_unit_test(test_basis_values),
        cmocka_unit_test(test_basis_bad_args),
        cmocka_unit_test(test_model_avar_sum),
        cmocka_unit_test(test_alpha_crossover_nk),
        cmocka_unit_test(test_alpha_five_terms),
        cmocka_unit_test(test_b_small_m),
        cmocka_unit_test(test_model_filtered_white_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

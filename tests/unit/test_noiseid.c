/*
 * test_noiseid.c - noise identification per tau (analysis/noiseid.c).
 *
 * External truth: Stable32 identified white FM (alpha 0) at every octave tau of PHASE.DAT
 * (tests/data/expected_values.csv, the rows with alpha); closed forms of Barnes' B1.
 * Statistics: seeded power-law noise of each alpha -2..+2, from white Gaussian noise and
 * Kasdin's flicker generator (sim/flicker.c): alpha 2 = first difference of white, 1 =
 * first difference of flicker, 0 = white, -1 = flicker, -2 = running sum of white (rate
 * samples; their running sum is the phase). The share identified correctly per alpha and
 * m is measured over SEEDS seeded records (GB_NOISEID_SEEDS overrides, for the documented
 * measurement) and asserted against a floor 4 binomial standard deviations below the
 * share measured over 1000 seeds (docs/analysis.md).
 */
#include "testutil.h"

#include "analysis/noiseid.h"
#include "analysis/avar.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "sim/flicker.h"

#define ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))
#define SEEDS        40
#define NREC         4096

static unsigned seeds(void)
{
    const char *e = getenv("GB_NOISEID_SEEDS");
    long v = e ? strtol(e, NULL, 10) : 0;
    return v > 0 && v < 100000 ? (unsigned)v : SEEDS;
}

/* n rate samples of power-law noise alpha (-2..2), seeded. */
static void power_law(int alpha, unsigned long seed, double *y, size_t n)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    assert_non_null(r);
    gsl_rng_set(r, seed);
    double *b = malloc((n + 1) * sizeof *b);
    assert_non_null(b);
    if (alpha == 1 || alpha == -1) {
        struct flicker *f = flicker_create(1.0, n + 1, r);
        assert_non_null(f);
        assert_int_equal(flicker_fill(f, b, n + 1), 0);
        flicker_destroy(f);
    } else {
        for (size_t i = 0; i <= n; i++)
            b[i] = gsl_ran_gaussian_ziggurat(r, 1.0);
    }
    double acc = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (alpha > 0)
            y[i] = b[i + 1] - b[i];
        else if (alpha == -2)
            y[i] = (acc += b[i]);
        else
            y[i] = b[i];
    }
    free(b);
    gsl_rng_free(r);
}

/* x_0 = 0, x_{i+1} = x_i + y_i: n + 1 phase points. */
static void integrate(const double *y, size_t n, double *x)
{
    x[0] = 0.0;
    for (size_t i = 0; i < n; i++)
        x[i + 1] = x[i] + y[i];
}

struct share {
    unsigned ok_rate, ok_phase, runs, none;
};

static struct share measure(int alpha, uint64_t m, int d_max, unsigned runs)
{
    double *y = malloc(NREC * sizeof *y), *x = malloc((NREC + 1) * sizeof *x);
    assert_non_null(y);
    assert_non_null(x);
    struct share s = {0, 0, runs, 0};
    for (unsigned k = 0; k < runs; k++) {
        power_law(alpha, 1000u * (unsigned)(alpha + 3) + k, y, NREC);
        integrate(y, NREC, x);
        struct noiseid a, b;
        int ra = noiseid_rate(y, NREC, m, d_max, &a);
        int rb = noiseid_phase(x, NREC + 1, m, d_max, &b);
        assert_true(ra == 0 || ra == -ERANGE);
        s.ok_rate += ra == 0 && a.alpha == alpha;
        s.ok_phase += rb == 0 && b.alpha == alpha;
        s.none += ra != 0;
    }
    free(y);
    free(x);
    return s;
}

/*
 * The shares measured over 1000 seeds (GB_NOISEID_SEEDS=1000, docs/analysis.md), rows
 * alpha 2 .. -2, columns m = 1, 8, 64, 256 (4096, 512, 64, 16 points: m = 256 is the B1
 * fallback); each is asserted as a floor 4 binomial sd (and half a count) below.
 */
static const uint64_t ms[] = {1, 8, 64, 256};
static const double p_rate[5][4] = {
    {1.000, 0.979, 0.743, 0.839}, {1.000, 0.686, 0.451, 0.801}, {1.000, 1.000, 0.919, 0.890},
    {1.000, 0.733, 0.536, 0.701}, {1.000, 1.000, 1.000, 0.674},
};
static const double p_phase[5][4] = {
    {1.000, 1.000, 1.000, 0.839}, {1.000, 0.682, 0.073, 0.801}, {1.000, 1.000, 0.926, 0.890},
    {1.000, 0.733, 0.537, 0.701}, {1.000, 1.000, 1.000, 0.674},
};

static double share_floor(double p, unsigned runs)
{
    return p - 4.0 * sqrt(p * (1.0 - p) / runs) - 0.5 / runs;
}

static void test_noiseid_power_law_share(void **state)
{
    (void)state;
    unsigned runs = seeds();
    for (int alpha = 2; alpha >= -2; alpha--) {
        for (size_t j = 0; j < ARRAY_LEN(ms); j++) {
            struct share s = measure(alpha, ms[j], 2, runs);
            double pr = (double)s.ok_rate / runs, pp = (double)s.ok_phase / runs;
            double fr = share_floor(p_rate[2 - alpha][j], runs);
            double fp = share_floor(p_phase[2 - alpha][j], runs);
            print_message("alpha %+d m %3lu (%4zu pts): rate %.3f (floor %.3f) phase %.3f "
                          "(floor %.3f) none %.3f\n",
                          alpha, (unsigned long)ms[j], (size_t)(NREC / ms[j]), pr, fr, pp, fp,
                          (double)s.none / runs);
            assert_true(pr >= fr);
            assert_true(pp >= fp);
        }
    }
}

static void test_noiseid_b1_theory(void **state)
{
    (void)state;
    const uint64_t ns[] = {2, 3, 10, 29, 1000};
    for (size_t i = 0; i < ARRAY_LEN(ns); i++) {
        double n = (double)ns[i];
        assert_rel(noiseid_b1_theory(ns[i], -1), 1.0, 1e-14);
        assert_rel(noiseid_b1_theory(ns[i], 1), n / 2.0, 1e-14);
        assert_rel(noiseid_b1_theory(ns[i], -2), (n + 1.0) / (1.5 * n), 1e-14);
        assert_rel(noiseid_b1_theory(ns[i], 2), n * (n + 1.0) / 6.0, 1e-14);
        assert_rel(noiseid_b1_theory(ns[i], 0), n * log(n) / (2.0 * (n - 1.0) * log(2.0)), 1e-14);
    }
    assert_true(isnan(noiseid_b1_theory(1, 0)));
    assert_true(isnan(noiseid_b1_theory(10, 4)));
    assert_true(isnan(noiseid_b1_theory(10, -3)));
}

static double *read_data(const char *name, size_t *n)
{
    char path[256];
    double *v = NULL;
    *n = test_read_column(test_data_path(name, path, sizeof path), &v);
    assert_non_null(v);
    return v;
}

/* Stable32: white FM at every octave tau of PHASE.DAT, as phase and as frequency. */
static void test_noiseid_stable32_phasedat(void **state)
{
    (void)state;
    size_t nx, ny;
    double *x = read_data("nbs14_1000pt_phase.txt", &nx);
    double *y = read_data("nbs14_1000pt_freq.txt", &ny);
    for (uint64_t m = 1; m <= 128; m *= 2) {
        for (int d_max = 2; d_max <= 3; d_max++) {
            struct noiseid a, b;
            assert_int_equal(noiseid_phase(x, nx, m, d_max, &a), 0);
            assert_int_equal(noiseid_rate(y, ny, m, d_max, &b), 0);
            print_message("m %3lu dmax %d: phase %+d (%.2f, %s) freq %+d (%.2f, %s)\n",
                          (unsigned long)m, d_max, a.alpha, a.alpha_est,
                          noiseid_method_name(a.method), b.alpha, b.alpha_est,
                          noiseid_method_name(b.method));
            assert_int_equal(a.alpha, 0);
            assert_int_equal(b.alpha, 0);
            assert_true(m <= 32 ? a.method == NOISEID_LAG1
                                : a.method == NOISEID_B1 || a.method == NOISEID_B1_RN);
        }
    }
    free(x);
    free(y);
}

/* Counts and their scaled rates identify alike; the answer depends on (data, m) only. */
static void test_noiseid_counts_and_purity(void **state)
{
    (void)state;
    int16_t *c = test_random_counts(5000, 300, 7);
    double *y = malloc(5000 * sizeof *y);
    assert_non_null(y);
    for (size_t i = 0; i < 5000; i++)
        y[i] = 0.07326 * c[i];
    struct noiseid a, b, a2;
    for (uint64_t m = 1; m <= 1024; m *= 4) {
        int ra = noiseid_counts(c, 5000, m, 2, &a);
        assert_int_equal(noiseid_rate(y, 5000, m, 2, &b), ra);
        assert_int_equal(a.alpha, b.alpha);
        assert_int_equal(a.method, b.method);
        if (ra == 0)
            assert_abs(a.alpha_est, b.alpha_est, 1e-9);
        assert_int_equal(noiseid_counts(c, 5000, m, 2, &a2), ra); /* again, after others */
        assert_memory_equal(&a, &a2, sizeof a);
    }
    free(c);
    free(y);
}

/* Lost samples, constant data, too few points, bad arguments. */
static void test_noiseid_edges(void **state)
{
    (void)state;
    double y[200];
    struct noiseid r;
    for (size_t i = 0; i < 200; i++)
        y[i] = 1.5;
    assert_int_equal(noiseid_rate(y, 200, 1, 2, &r), -ERANGE); /* constant */
    assert_int_equal(r.method, NOISEID_NONE);
    assert_true(isnan(r.alpha_est));
    power_law(0, 3, y, 200);
    assert_int_equal(noiseid_rate(y, 200, 60, 2, &r), -ERANGE); /* 3 averages */
    assert_int_equal(r.points, 3);
    y[17] = NAN;
    assert_int_equal(noiseid_rate(y, 200, 1, 2, &r), 0);
    assert_int_equal(r.points, 199);
    assert_int_equal(noiseid_rate(y, 200, 4, 2, &r), 0);
    assert_int_equal(r.points, 49);
    int16_t c[3] = {1, 2, 3};
    assert_int_equal(noiseid_rate(NULL, 10, 1, 2, &r), -EINVAL);
    assert_int_equal(noiseid_counts(c, 3, 0, 2, &r), -EINVAL);
    assert_int_equal(noiseid_counts(c, 3, 1, 0, &r), -EINVAL);
    assert_int_equal(noiseid_counts(c, 3, 1, 4, &r), -EINVAL);
    assert_int_equal(noiseid_phase(y, 200, 1, 2, NULL), -EINVAL);
    assert_string_equal(noiseid_method_name(NOISEID_LAG1), "lag1");
    assert_string_equal(noiseid_method_name(NOISEID_B1_RN), "b1+rn");
    assert_string_equal(noiseid_method_name((enum noiseid_method)9), "?");
}

/* Field by field: @a and @b are the same identification (NaN equal to NaN). */
static void same_id(const struct noiseid *a, const struct noiseid *b)
{
    assert_int_equal(a->alpha, b->alpha);
    assert_int_equal(a->method, b->method);
    assert_int_equal(a->d, b->d);
    assert_int_equal(a->points, b->points);
    assert_true(memcmp(&a->alpha_est, &b->alpha_est, sizeof a->alpha_est) == 0);
    assert_true(memcmp(&a->stat, &b->stat, sizeof a->stat) == 0);
    assert_true(memcmp(&a->rn, &b->rn, sizeof a->rn) == 0);
}

/* One record's m and orders through the memo: bit for bit the direct calls.
 * Return: the most differences any of them took. */
static int memo_check(struct noiseid_memo *mm, const int16_t *c, const double *y, const double *x,
                      size_t n)
{
    static const uint64_t mv[] = {1, 2, 8, 64, 300, 1000, 1500};
    struct noiseid a, b;
    int dmost = 0;
    for (int pass = 0; pass < 2; pass++) /* the second pass from the memo */
        for (size_t i = 0; i < sizeof mv / sizeof mv[0]; i++)
            for (int d = 3; d >= 2; d--) {
                int ra = noiseid_memo_get(mm, c, y, x, n, mv[i], d, &a);
                int rb = c   ? noiseid_counts(c, n, mv[i], d, &b)
                         : y ? noiseid_rate(y, n, mv[i], d, &b)
                             : noiseid_phase(x, n, mv[i], d, &b);
                assert_int_equal(ra, rb);
                same_id(&a, &b);
                dmost = a.d > dmost ? a.d : dmost;
            }
    return dmost;
}

/* noiseid_memo_get() gives what noiseid_counts/rate/phase() give, for orders 2 and 3, on
 * every noise (random run FM, alpha -4, reaches d = 3), and forgets a record for another. */
static void test_noiseid_memo_same(void **state)
{
    (void)state;
    enum { N = 4000 };
    struct noiseid_memo mm = {0};
    double *y = malloc(N * sizeof *y), *x = malloc((N + 1) * sizeof *x);
    double *x2 = malloc((N + 2) * sizeof *x2);
    assert_true(y && x && x2);
    for (int alpha = -2; alpha <= 2; alpha++) {
        power_law(alpha, 40u + (unsigned)(alpha + 2), y, N);
        integrate(y, N, x);
        integrate(x, N + 1, x2); /* as rate data: alpha - 2 */
        memo_check(&mm, NULL, y, NULL, N);
        memo_check(&mm, NULL, NULL, x, N + 1);
        int dmost = memo_check(&mm, NULL, x2, NULL, N + 2);
        if (alpha == -2)
            assert_int_equal(dmost, 3); /* the third difference taken */
    }
    int16_t *c = test_random_counts(N, 300, 11);
    c[77] = AVAR_MISSING;
    memo_check(&mm, c, NULL, NULL, N);
    struct noiseid r;
    assert_int_equal(noiseid_memo_get(&mm, NULL, NULL, NULL, N, 1, 2, &r), -EINVAL);
    assert_int_equal(noiseid_memo_get(&mm, c, NULL, NULL, N, 1, 1, &r), -EINVAL);
    assert_int_equal(noiseid_memo_get(NULL, c, NULL, NULL, N, 1, 2, &r), -EINVAL);
    noiseid_memo_free(&mm);
    assert_null(mm.e);
    free(c);
    free(y);
    free(x);
    free(x2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_noiseid_b1_theory),
        cmocka_unit_test(test_noiseid_stable32_phasedat),
        cmocka_unit_test(test_noiseid_counts_and_purity),
        cmocka_unit_test(test_noiseid_edges),
        cmocka_unit_test(test_noiseid_memo_same),
        cmocka_unit_test(test_noiseid_power_law_share),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests(tests, NULL, NULL);
}

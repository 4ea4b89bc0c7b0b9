/*
 * test_gof.c - the goodness of fit of the AVAR model (analysis/gof.c): chi2 0 on an exact
 * curve and by hand on a perturbed one, the points it skips, the Monte-Carlo p-value
 * (ties, non-finite replicas, its null distribution measured on exchangeable draws), the
 * largest deviation in band half-widths, the misfit flag and its testability; and through
 * analyze_record(): the alternating +-8191 record fitted with N alone flagged
 * (estimate outside its interval and chi2), and a Gauss-Markov record fitted with N, K
 * flagged by chi2, neither passing.
 */
#include "testutil.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/analyze.h"
#include "analysis/avar.h"
#include "analysis/edf.h"
#include "analysis/gof.h"
#include "analysis/model.h"
#include "sim/adis.h"
#include "sim/noise.h"
#include "core/terms.h"

#define BIT(t) TERM_BIT(TERM_##t)
#define TAU0   (1.0 / 256.0)
#define NREC   UINT64_C(30720)
#define LSB    0.07326
#define SAT    4368

static const double coef_nk[TERM_COUNT] = {[TERM_N] = 0.05, [TERM_K] = 0.1};

/* Octave grid m = 1..2^e_max, exact model AVAR of a record of NREC samples. */
static size_t exact_curve(const double *coef, unsigned mask, unsigned e_max, struct avar_point *pts)
{
    size_t k = 0;
    for (unsigned e = 0; e <= e_max; e++, k++) {
        uint64_t m = UINT64_C(1) << e;
        pts[k] = (struct avar_point){m, (double)m * TAU0, NREC - 2 * m + 1,
                                     model_avar(coef, mask, m, TAU0)};
    }
    return k;
}

static struct fit_options fopts(unsigned mask)
{
    return (struct fit_options){.mask = mask, .n_samples = NREC, .est = AVAR_OVERLAPPING};
}

static void test_gof_exact_curve_zero(void **state)
{
    (void)state;
    struct avar_point pts[16];
    size_t n = exact_curve(coef_nk, BIT(N) | BIT(K), 12, pts), used = 0;
    struct fit_options fo = fopts(BIT(N) | BIT(K));
    assert_abs(gof_chi2(pts, n, TAU0, &fo, coef_nk, 0.0, &used), 0.0, 1e-20);
    assert_int_equal(used, n);
}

/* One point off by a factor (1 + d): chi2 = edf / 2 d^2 with the model's EDF there. */
static void test_gof_chi2_by_hand(void **state)
{
    (void)state;
    const double coef[TERM_COUNT] = {[TERM_N] = 0.05};
    struct avar_point pts[16];
    size_t n = exact_curve(coef, BIT(N), 10, pts), used;
    struct fit_options fo = fopts(BIT(N));
    double d = 0.2, model = pts[3].avar;
    pts[3].avar *= 1.0 + d;
    double edf = edf_avar(0, pts[3].m, NREC + 1, AVAR_OVERLAPPING); /* white FM: alpha 0 */
    assert_true(edf > 0.0);
    assert_rel(gof_chi2(pts, n, TAU0, &fo, coef, 0.0, &used), 0.5 * edf * d * d, 1e-9);
    assert_true(model > 0.0);
    /* a coefficient set of another N: every point contributes */
    const double half[TERM_COUNT] = {[TERM_N] = 0.025};
    assert_true(gof_chi2(pts, n, TAU0, &fo, half, 0.0, NULL) > 100.0);
}

/* Points the fit does not use are not counted; a model of 0 leaves a point out. */
static void test_gof_skips(void **state)
{
    (void)state;
    struct avar_point pts[16];
    size_t n = exact_curve(coef_nk, BIT(N) | BIT(K), 12, pts), used;
    struct fit_options fo = fopts(BIT(N) | BIT(K));
    pts[0].clusters = 0;
    pts[1].avar = NAN;
    pts[2].avar = 1e3; /* left out below m_min */
    fo.m_min = 8;
    assert_abs(gof_chi2(pts, n, TAU0, &fo, coef_nk, 0.0, &used), 0.0, 1e-20);
    assert_int_equal(used, n - 3);
    const double zero[TERM_COUNT] = {0};
    assert_true(isnan(gof_chi2(pts, n, TAU0, &fo, zero, 0.0, &used)));
    assert_int_equal(used, 0);
    assert_true(isnan(gof_chi2(NULL, n, TAU0, &fo, coef_nk, 0.0, NULL)));
    assert_true(isnan(gof_chi2(pts, n, 0.0, &fo, coef_nk, 0.0, NULL)));
    struct gof_result q;
    assert_int_equal(gof_evaluate(pts, NULL, NULL, n, TAU0, &fo, zero, 0.0, NULL, 0, 0.01, &q),
                     -EDOM);
    assert_false(q.has);
    assert_int_equal(gof_evaluate(pts, NULL, NULL, n, TAU0, &fo, coef_nk, 0.0, NULL, 0, 1.5, &q),
                     -EINVAL);
}

static void test_gof_pvalue_counts(void **state)
{
    (void)state;
    const double rep[] = {1.0, 2.0, 3.0, NAN, 3.0, INFINITY};
    size_t r;
    /* finite replicas 1, 2, 3, 3: R = 4; >= 3: two of them (ties count) */
    assert_rel(gof_pvalue(3.0, rep, 6, &r), 3.0 / 5.0, 1e-15);
    assert_int_equal(r, 4);
    assert_rel(gof_pvalue(10.0, rep, 6, NULL), 1.0 / 5.0, 1e-15);
    assert_rel(gof_pvalue(0.0, rep, 6, NULL), 1.0, 1e-15);
    assert_true(isnan(gof_pvalue(NAN, rep, 6, NULL)));
    assert_true(isnan(gof_pvalue(1.0, NULL, 0, &r)));
    assert_int_equal(r, 0);
}

/* xorshift64*: uniform (0, 1), seeded. */
static double uniform(uint64_t *s)
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return ((double)((*s * UINT64_C(2685821657736338717)) >> 11) + 0.5) / 9007199254740992.0;
}

/* Exchangeable draws (the record one of R + 1 iid values): P(p <= 0.01) = 0.01 exactly
 * with R = 99 and 2/201 with R = 200. 20000 trials: 200 expected, binomial sd 14. */
static void test_gof_pvalue_null_rate(void **state)
{
    (void)state;
    const size_t reps[] = {99, 200};
    uint64_t s = UINT64_C(0x9E3779B97F4A7C15);
    double rep[200];
    for (size_t k = 0; k < 2; k++) {
        unsigned hits = 0, trials = 20000;
        for (unsigned t = 0; t < trials; t++) {
            double obs = uniform(&s);
            for (size_t b = 0; b < reps[k]; b++)
                rep[b] = uniform(&s);
            hits += gof_pvalue(obs, rep, reps[k], NULL) <= GOF_MISFIT_LEVEL;
        }
        double want = (k == 0 ? 0.01 : 2.0 / 201.0) * trials;
        assert_true(fabs((double)hits - want) < 4.0 * sqrt(want));
    }
}

/* One point off the model: its deviation over the band half-width on the model's side,
 * signed (> 0: the model above the data), at its tau. */
static void test_gof_worst_bands(void **state)
{
    (void)state;
    struct avar_point pts[8];
    const double coef[TERM_COUNT] = {[TERM_N] = 0.05};
    size_t n = exact_curve(coef, BIT(N), 6, pts);
    double lo[8], hi[8], tau, a0 = sqrt(pts[4].avar);
    struct fit_options fo = fopts(BIT(N));
    for (size_t i = 0; i < n; i++) {
        lo[i] = 0.9 * sqrt(pts[i].avar);
        hi[i] = 1.1 * sqrt(pts[i].avar);
    }
    pts[4].avar = a0 * a0 / 1.1; /* the model above this point */
    double a = sqrt(pts[4].avar);
    hi[4] = 1.2 * a;
    assert_rel(gof_worst(pts, lo, hi, n, TAU0, &fo, coef, 0.0, &tau), (a0 - a) / (0.2 * a), 1e-9);
    assert_rel(tau, pts[4].tau_s, 1e-15);
    pts[4].avar = a0 * a0 * 1.21; /* now below it */
    a = sqrt(pts[4].avar);
    lo[4] = 0.8 * a;
    assert_rel(gof_worst(pts, lo, hi, n, TAU0, &fo, coef, 0.0, &tau), (a0 - a) / (0.2 * a), 1e-9);
    assert_true(gof_worst(pts, lo, hi, n, TAU0, &fo, coef, 0.0, &tau) < 0.0);
    assert_true(isnan(gof_worst(pts, NULL, hi, n, TAU0, &fo, coef, 0.0, &tau)));
}

/* The flag: p <= 0.01 when every replica's chi2 is below; untestable with 50 replicas;
 * parameters count G's Tc when it is profiled. */
static void test_gof_evaluate_flag(void **state)
{
    (void)state;
    struct avar_point pts[16];
    size_t n = exact_curve(coef_nk, BIT(N) | BIT(K), 12, pts);
    struct fit_options fo = fopts(BIT(N) | BIT(K));
    double rep[200];
    struct gof_result q;
    pts[6].avar *= 3.0;
    for (size_t b = 0; b < 200; b++)
        rep[b] = 0.01 * (double)b / 200.0;
    assert_int_equal(
        gof_evaluate(pts, NULL, NULL, n, TAU0, &fo, coef_nk, 0.0, rep, 200, GOF_MISFIT_LEVEL, &q),
        0);
    assert_true(q.has && q.testable && q.misfit && q.by_chi2 && !q.outside);
    assert_rel(q.p, 1.0 / 201.0, 1e-12);
    assert_int_equal(q.points, n);
    assert_int_equal(q.params, 2);
    assert_rel(q.chi2_dof, q.chi2 / (double)(n - 2), 1e-12);
    assert_true(isnan(q.worst));
    assert_int_equal(
        gof_evaluate(pts, NULL, NULL, n, TAU0, &fo, coef_nk, 0.0, rep, 50, GOF_MISFIT_LEVEL, &q),
        0);
    assert_false(q.testable);
    assert_false(q.misfit);
    assert_rel(q.p, 1.0 / 51.0, 1e-12);
    /* the replicas' chi2 above the record's: no misfit */
    for (size_t b = 0; b < 200; b++)
        rep[b] = 1e9;
    gof_evaluate(pts, NULL, NULL, n, TAU0, &fo, coef_nk, 0.0, rep, 200, GOF_MISFIT_LEVEL, &q);
    assert_false(q.misfit);
    assert_rel(q.p, 1.0, 1e-12);
    const double cg[TERM_COUNT] = {[TERM_N] = 0.05, [TERM_G] = 0.2};
    fo.mask = BIT(N) | BIT(G);
    gof_evaluate(pts, NULL, NULL, n, TAU0, &fo, cg, 1.0, NULL, 0, GOF_MISFIT_LEVEL, &q);
    assert_int_equal(q.params, 3); /* N, G and its profiled Tc */
    assert_true(isnan(q.p));
    assert_false(q.testable);
}

static struct analyze_options aopts(unsigned mask, unsigned reps)
{
    return (struct analyze_options){.mask = mask,
                                    .grid = AVAR_GRID_OCTAVE,
                                    .est = AVAR_OVERLAPPING,
                                    .confidence = 0.95,
                                    .bootstrap = reps,
                                    .seed = 7,
                                    .sat_counts = SAT};
}

/* The case: alternating +-8191 counts analyzed with N alone. */
static void test_gof_alternating_counts_misfit(void **state)
{
    (void)state;
    int16_t *c = malloc(NREC * sizeof *c);
    assert_non_null(c);
    for (size_t i = 0; i < NREC; i++)
        c[i] = (int16_t)(i % 2 ? 8191 : -8191);
    struct analyze_options o = aopts(BIT(N), 200);
    o.sat_counts = 8191;
    const double inj[TERM_COUNT] = {[TERM_N] = 33.35};
    struct analyze_result *r = malloc(sizeof *r);
    assert_non_null(r);
    assert_int_equal(analyze_gyro(c, NREC, LSB, TAU0, &o, inj, r), 0);
    assert_true(r->gof.has);
    assert_true(r->gof.misfit);
    assert_true(r->gof.by_chi2); /* chi2 beyond every replica's, too */
    assert_true(r->gof.chi2_dof > 100.0);
    assert_int_not_equal(r->term[TERM_N].verdict, VERDICT_PASS);
    assert_int_not_equal(r->verdict, VERDICT_PASS);
    /* characterization (no injected values): the flag all the same */
    assert_int_equal(analyze_gyro(c, NREC, LSB, TAU0, &o, NULL, r), 0);
    assert_true(r->gof.misfit);
    assert_int_equal(r->verdict, VERDICT_NONE);
    free(r);
    free(c);
}

/* A Gauss-Markov term (sigma 0.5 deg/s, Tc 1 s) on N, fitted as N + K: misfit by chi2,
 * no pass. */
static void test_gof_missing_gm_term(void **state)
{
    (void)state;
    struct noise_params np = {.tau0_s = TAU0, .record_samples = NREC, .terms = BIT(N) | BIT(G)};
    np.coef[TERM_N] = 0.05;
    np.coef[TERM_G] = 0.5;
    np.shape.gm_tc_s = 1.0;
    struct noise *g = noise_create(&np, 11, 0);
    assert_non_null(g);
    double *rate = malloc(NREC * sizeof *rate);
    int16_t *c = malloc(NREC * sizeof *c);
    assert_true(rate && c);
    noise_fill(g, rate, NREC);
    noise_destroy(g);
    for (size_t i = 0; i < NREC; i++) {
        int over;
        int v = adis_quantize(rate[i], LSB, SAT, &over);
        c[i] = over ? AVAR_MISSING : (int16_t)v;
    }
    struct analyze_result *r = malloc(sizeof *r);
    assert_non_null(r);
    const double inj[TERM_COUNT] = {[TERM_N] = 0.05, [TERM_K] = 0.1};
    struct analyze_options o = aopts(BIT(N) | BIT(K), 100);
    assert_int_equal(analyze_gyro(c, NREC, LSB, TAU0, &o, inj, r), 0);
    assert_true(r->gof.testable);
    assert_true(r->gof.by_chi2);
    assert_true(r->gof.misfit);
    assert_int_not_equal(r->verdict, VERDICT_PASS);
    for (int t = 0; t < TERM_COUNT; t++)
        assert_int_not_equal(r->term[t].verdict, VERDICT_PASS);
    free(r);
    free(c);
    free(rate);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gof_exact_curve_zero),
        cmocka_unit_test(test_gof_chi2_by_hand),
        cmocka_unit_test(test_gof_skips),
        cmocka_unit_test(test_gof_pvalue_counts),
        cmocka_unit_test(test_gof_pvalue_null_rate),
        cmocka_unit_test(test_gof_worst_bands),
        cmocka_unit_test(test_gof_evaluate_flag),
        cmocka_unit_test(test_gof_alternating_counts_misfit),
        cmocka_unit_test(test_gof_missing_gm_term),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

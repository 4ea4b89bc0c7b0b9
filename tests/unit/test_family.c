/*
 * test_family.c - the model family of a characterization (analysis/family.c): noiseless
 * curves of a filtered part, an unfiltered one and one with a Gauss-Markov term get their
 * own family; seeded noisy curves (each point scattered as a chi-square variate with its
 * EDF) of an unfiltered N + K part never get a filter or G in 200 seeds, of a filtered
 * N + B part (M = 3) the right M in every one of 20; argument errors.
 */
#include "testutil.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "analysis/avar.h"
#include "analysis/edf.h"
#include "analysis/family.h"
#include "analysis/model.h"
#include "core/terms.h"

#define MAXPTS 40
#define BIT(t) TERM_BIT(TERM_##t)

static const double tau0 = 0.01;                    /* 100 Hz */
static const uint64_t n_samples = UINT64_C(360000); /* 1 h */

/* The model AVAR at m of @coef (@mask) through filter @fm: N through the filter exactly,
 * the other terms unfiltered (family.h). */
static double curve_avar(const double *coef, unsigned mask, unsigned fm, uint64_t m,
                         const struct term_shape *sh)
{
    struct model_decim dm;
    assert_int_equal(model_decim_init(&dm, 1.0 / tau0, 1.0 / tau0, fm), 0);
    double v = 0.0;
    for (int t = 0; t < TERM_COUNT; t++) {
        if (!(mask & TERM_BIT(t)))
            continue;
        double b = t == TERM_N && fm ? model_basis_decim(TERM_N, m, tau0, &dm)
                                     : model_basis_sh((enum term)t, m, tau0, sh);
        v += coef[t] * coef[t] * b;
    }
    return v;
}

/* Octave grid to n/4; with @rng each point scaled by chi2(edf)/edf. */
static size_t make_curve(const double *coef, unsigned mask, unsigned fm,
                         const struct term_shape *sh, gsl_rng *rng, struct avar_point *pts)
{
    size_t k = 0;
    for (uint64_t m = 1; m <= n_samples / 4 && k < MAXPTS; m *= 2, k++) {
        double v = curve_avar(coef, mask, fm, m, sh);
        if (rng) {
            int alpha = model_alpha_sh(coef, mask, m, tau0, sh);
            double edf = edf_avar(alpha, m, n_samples + 1, AVAR_OVERLAPPING);
            v *= gsl_ran_chisq(rng, edf) / edf;
        }
        pts[k] = (struct avar_point){m, (double)m * tau0, n_samples - 2 * m + 1, v};
    }
    return k;
}

static struct family_options fam_opts(void)
{
    return (struct family_options){
        .base = {.mask = TERM_IEEE, .n_samples = n_samples, .est = AVAR_OVERLAPPING},
        .max_filter_m = FAMILY_MAX_FILTER,
        .gm = true,
        .alpha = 0.01,
        .penalty = FAMILY_PENALTY_DEFAULT,
    };
}

static const double part[TERM_COUNT] = {[TERM_N] = 0.04, [TERM_B] = 0.007};
static const double nk[TERM_COUNT] = {[TERM_N] = 0.04, [TERM_K] = 2e-3};

static void test_family_filtered_part_noiseless(void **state)
{
    (void)state;
    struct avar_point pts[MAXPTS];
    struct family_options o = fam_opts();
    struct family_result r;
    for (unsigned fm = 1; fm <= 5; fm++) {
        size_t n = make_curve(part, BIT(N) | BIT(B), fm, NULL, NULL, pts);
        assert_int_equal(family_choose(pts, n, tau0, &o, &r), 0);
        assert_int_equal(r.filter_m, fm);
        assert_false(r.gm);
        assert_int_equal(r.mask, BIT(N) | BIT(B));
        assert_true(r.margin > 100.0);
    }
}

static void test_family_unfiltered_noiseless(void **state)
{
    (void)state;
    struct avar_point pts[MAXPTS];
    struct family_options o = fam_opts();
    struct family_result r;
    size_t n = make_curve(nk, BIT(N) | BIT(K), 0, NULL, NULL, pts);
    assert_int_equal(family_choose(pts, n, tau0, &o, &r), 0);
    assert_int_equal(r.filter_m, 0);
    assert_false(r.gm);
    assert_int_equal(r.mask, BIT(N) | BIT(K));
    char buf[160];
    family_describe(&r, buf, sizeof buf);
    assert_string_equal(buf, "no filter, no Gauss-Markov term");
}

static void test_family_gauss_markov_noiseless(void **state)
{
    (void)state;
    const double c[TERM_COUNT] = {[TERM_N] = 0.04, [TERM_G] = 0.02};
    const struct term_shape sh = {.gm_tc_s = 20.0};
    struct avar_point pts[MAXPTS];
    struct family_options o = fam_opts();
    struct family_result r;
    size_t n = make_curve(c, BIT(N) | BIT(G), 0, &sh, NULL, pts);
    assert_int_equal(family_choose(pts, n, tau0, &o, &r), 0);
    assert_int_equal(r.filter_m, 0);
    assert_true(r.gm);
    assert_true(r.mask & BIT(G));
    assert_rel(r.gm_tc_s, 20.0, 1e-3);
    o.gm = false; /* without G among the families: never G */
    assert_int_equal(family_choose(pts, n, tau0, &o, &r), 0);
    assert_false(r.gm);
    assert_false(r.mask & BIT(G));
}

/* Measured false inclusion: a filter or G on unfiltered N + K curves. */
static void test_family_no_false_filter_or_gm(void **state)
{
    (void)state;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    struct avar_point pts[MAXPTS];
    struct family_options o = fam_opts();
    struct family_result r;
    unsigned bad = 0;
    for (unsigned long s = 1; s <= 200; s++) {
        gsl_rng_set(rng, s);
        size_t n = make_curve(nk, BIT(N) | BIT(K), 0, NULL, rng, pts);
        assert_int_equal(family_choose(pts, n, tau0, &o, &r), 0);
        bad += r.filter_m != 0 || r.gm;
    }
    gsl_rng_free(rng);
    assert_int_equal(bad, 0);
}

static void test_family_noisy_filtered_part(void **state)
{
    (void)state;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    struct avar_point pts[MAXPTS];
    struct family_options o = fam_opts();
    struct family_result r;
    for (unsigned long s = 1; s <= 20; s++) {
        gsl_rng_set(rng, s);
        size_t n = make_curve(part, BIT(N) | BIT(B), 3, NULL, rng, pts);
        assert_int_equal(family_choose(pts, n, tau0, &o, &r), 0);
        assert_int_equal(r.filter_m, 3);
        assert_false(r.gm);
        assert_true(r.mask & BIT(N));
    }
    gsl_rng_free(rng);
}

static void test_family_bad_arguments(void **state)
{
    (void)state;
    struct avar_point pts[MAXPTS];
    struct family_result r;
    size_t n = make_curve(nk, BIT(N) | BIT(K), 0, NULL, NULL, pts);
    struct family_options o = fam_opts();
    assert_int_equal(family_choose(NULL, n, tau0, &o, &r), -EINVAL);
    assert_int_equal(family_choose(pts, n, tau0, NULL, &r), -EINVAL);
    assert_int_equal(family_choose(pts, n, tau0, &o, NULL), -EINVAL);
    assert_int_equal(family_choose(pts, n, 0.0, &o, &r), -EINVAL);
    o.max_filter_m = 8;
    assert_int_equal(family_choose(pts, n, tau0, &o, &r), -EINVAL);
    o = fam_opts();
    o.alpha = 1.0;
    assert_int_equal(family_choose(pts, n, tau0, &o, &r), -EINVAL);
    o = fam_opts();
    o.penalty = 0.0;
    assert_int_equal(family_choose(pts, n, tau0, &o, &r), -EINVAL);
    o = fam_opts();
    o.base.mask = BIT(N) | BIT(G); /* G is the family's, not a candidate */
    assert_int_equal(family_choose(pts, n, tau0, &o, &r), -EINVAL);
    o = fam_opts();
    assert_int_equal(family_choose(pts, 1, tau0, &o, &r), -EDOM);
    for (size_t i = 0; i < n; i++)
        pts[i].avar = 0.0; /* a constant record: the record's error, not "no family" */
    assert_int_equal(family_choose(pts, n, tau0, &o, &r), -ERANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_family_filtered_part_noiseless),
        cmocka_unit_test(test_family_unfiltered_noiseless),
        cmocka_unit_test(test_family_gauss_markov_noiseless),
        cmocka_unit_test(test_family_no_false_filter_or_gm),
        cmocka_unit_test(test_family_noisy_filtered_part),
        cmocka_unit_test(test_family_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

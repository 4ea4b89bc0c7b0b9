/*
 * test_edf.c - Greenhall-Riley EDF and chi-square intervals (analysis/edf.c).
 *
 * External truth: Stable32 1.60 on PHASE.DAT (= tests/data/nbs14_1000pt_phase.txt, 1001
 * phase points): its EDF for OADEV with white FM (782.03 at m = 1, 165.99 at m = 8, 9.551
 * at m = 128) and its 68.3 % deviation bounds for ADEV and OADEV at every octave tau
 * (tests/data/expected_values.csv), checked to 1e-3 relative as Stable32 prints 5 digits.
 * Cross-checks: the exact G&R BasicSum for m = 1 (closed form), NIST SP 1065's simple
 * white-FM EDF for the overlapping AVAR in the asymptotic regime.
 */
#include "testutil.h"

#include "analysis/avar.h"
#include "analysis/edf.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>

#define ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))

/* Stable32's "Confidence Factor = 0.683": the 1-sigma erf(1/sqrt 2) (test_edf_stable32_bounds). */
#define CONF_STABLE32 0.6826894921370859

static void assert_printed(double got, const char *printed)
{
    const char *dot = strchr(printed, '.');
    int decimals = dot ? (int)strlen(dot + 1) : 0;
    double tol = 0.5 * pow(10.0, -decimals) * (1.0 + 1e-9);
    assert_abs(got, strtod(printed, NULL), tol);
}

static void test_edf_stable32_edf(void **state)
{
    (void)state;
    /* to the printed digits (5e-3, 5e-3, 5e-4: 6e-6 .. 5e-5 relative, inside 1e-3) */
    assert_printed(edf_avar(0, 1, 1001, AVAR_OVERLAPPING), "782.03");
    assert_printed(edf_avar(0, 8, 1001, AVAR_OVERLAPPING), "165.99");
    assert_printed(edf_avar(0, 128, 1001, AVAR_OVERLAPPING), "9.551");
    assert_rel(edf_avar(0, 1, 1001, AVAR_OVERLAPPING), 782.03, 1e-3);
    assert_rel(edf_avar(0, 8, 1001, AVAR_OVERLAPPING), 165.99, 1e-3);
    assert_rel(edf_avar(0, 128, 1001, AVAR_OVERLAPPING), 9.551, 1e-3);
}

/* One Stable32 row: tau, #, lo, dev, hi. */
struct s32_row {
    uint64_t m;
    uint64_t n;
    double lo, dev, hi;
};

/* The PHASE.DAT rows of @stat ("ADEV", "OADEV") from expected_values.csv. */
static size_t read_s32(const char *stat, struct s32_row *rows, size_t cap)
{
    char path[256], line[512], want[64];
    FILE *f = fopen(test_data_path("expected_values.csv", path, sizeof path), "r");
    size_t n = 0;
    assert_non_null(f);
    snprintf(want, sizeof want, "nbs14_1000pt_phase (=PHASE.DAT),%s,", stat);
    while (n < cap && fgets(line, sizeof line, f)) {
        if (strncmp(line, want, strlen(want)) != 0)
            continue;
        double tau, lo, dev, hi;
        unsigned long nt;
        int alpha;
        if (sscanf(line + strlen(want), "%lf,%lu,%d,%lf,%lf,%lf", &tau, &nt, &alpha, &lo, &dev,
                   &hi) != 6)
            continue;
        assert_int_equal(alpha, 0);
        rows[n++] = (struct s32_row){(uint64_t)tau, nt, lo, dev, hi};
    }
    fclose(f);
    return n;
}

static double *read_phase(size_t *n)
{
    char path[256];
    double *x = NULL;
    *n = test_read_column(test_data_path("nbs14_1000pt_phase.txt", path, sizeof path), &x);
    assert_non_null(x);
    return x;
}

/*
 * Largest relative error of the bounds of @stat's rows at @conf; asserts each <= @tol,
 * and <= @tol_small where the EDF is below 100.
 */
static double check_bounds(const char *stat, enum avar_estimator est, double conf, double tol,
                           double tol_small)
{
    struct s32_row rows[16];
    size_t nr = read_s32(stat, rows, ARRAY_LEN(rows)), nx;
    double *x = read_phase(&nx), worst = 0.0;
    assert_int_equal(nr, 8);
    for (size_t i = 0; i < nr; i++) {
        struct avar_point p;
        double lo, hi;
        assert_int_equal(avar_phase(x, nx, 1.0, est, &rows[i].m, 1, &p), 0);
        assert_int_equal(p.clusters, rows[i].n);
        assert_rel(sqrt(p.avar), rows[i].dev, 5e-5); /* 5 printed digits */
        double edf = edf_avar(0, rows[i].m, nx, est);
        assert_int_equal(edf_interval(p.avar, edf, conf, &lo, &hi), 0);
        double elo = fabs(sqrt(lo) / rows[i].lo - 1.0), ehi = fabs(sqrt(hi) / rows[i].hi - 1.0);
        print_message("%s m=%3lu edf=%8.3f lo %.6f (S32 %.5g, %.1e) hi %.6f (S32 %.5g, %.1e)\n",
                      stat, (unsigned long)rows[i].m, edf, sqrt(lo), rows[i].lo, elo, sqrt(hi),
                      rows[i].hi, ehi);
        double t = edf < 100.0 ? tol_small : tol;
        assert_rel(sqrt(lo), rows[i].lo, t);
        assert_rel(sqrt(hi), rows[i].hi, t);
        worst = fmax(worst, fmax(elo, ehi));
    }
    free(x);
    return worst;
}

/*
 * Stable32's 68.3 % bounds for OADEV and ADEV (alpha 0 at every tau), within 1e-3 at every
 * row, for both readings of "0.683". Stable32's bounds are reproduced best by the 1-sigma
 * probability erf(1/sqrt 2) = 0.682689 (which Stable32 prints as 0.683): with it the rows
 * with EDF < 100 agree to <= 1.5e-4 (most to 5e-5; asserted <= 2e-4), while the rows with
 * EDF > 100 (m <= 8) sit 1e-4 .. 3.7e-4 inside ours on both sides, whichever reading; the
 * largest errors are printed.
 */
static void test_edf_stable32_bounds(void **state)
{
    (void)state;
    double w1 = check_bounds("OADEV", AVAR_OVERLAPPING, CONF_STABLE32, 1e-3, 2e-4);
    double w2 = check_bounds("ADEV", AVAR_NON_OVERLAPPING, CONF_STABLE32, 1e-3, 2e-4);
    double w3 = check_bounds("OADEV", AVAR_OVERLAPPING, 0.683, 1e-3, 1e-3);
    double w4 = check_bounds("ADEV", AVAR_NON_OVERLAPPING, 0.683, 1e-3, 1e-3);
    print_message("max rel err: conf 0.682689 OADEV %.2e ADEV %.2e; 0.683 OADEV %.2e ADEV %.2e\n",
                  w1, w2, w3, w4);
}

/* The EDF of each deviation Stable32 printed for PHASE.DAT, white FM (alpha 0). */
static double edf_of(const char *stat, uint64_t m, uint64_t n)
{
    static const char *names[] = {"ADEV", "OADEV", "MDEV", "TDEV", "HDEV", "OHDEV", "TOTDEV"};
    for (size_t k = 0; k < ARRAY_LEN(names); k++)
        if (strcmp(stat, names[k]) == 0)
            return edf_dev((enum dev_kind)k, 0, m, n);
    return NAN;
}

/* edf_dev() is edf_greenhall() with Stable32's parameters, and edf_avar() for ADEV, OADEV. */
static void test_edf_dev_dispatch(void **state)
{
    (void)state;
    for (int alpha = -2; alpha <= 2; alpha++) {
        for (uint64_t m = 1; m <= 256; m *= 4) {
            assert_true(edf_dev(DEV_ADEV, alpha, m, 1001) ==
                        edf_avar(alpha, m, 1001, AVAR_NON_OVERLAPPING));
            assert_true(edf_dev(DEV_OADEV, alpha, m, 1001) ==
                        edf_avar(alpha, m, 1001, AVAR_OVERLAPPING));
            assert_true(edf_dev(DEV_MDEV, alpha, m, 1001) ==
                        edf_greenhall(alpha, 2, true, true, m, 1001));
            assert_true(edf_dev(DEV_TDEV, alpha, m, 1001) == edf_dev(DEV_MDEV, alpha, m, 1001));
            assert_true(isfinite(edf_dev(DEV_HDEV, alpha, m, 1001)));
            assert_true(isfinite(edf_dev(DEV_OHDEV, alpha, m, 1001)));
            assert_true(isfinite(edf_dev(DEV_TOTDEV, alpha, m, 1001)));
        }
    }
    for (int alpha = -4; alpha <= -3; alpha++) { /* Hadamard only */
        assert_true(isfinite(edf_dev(DEV_OHDEV, alpha, 8, 1001)));
        assert_true(isnan(edf_dev(DEV_OADEV, alpha, 8, 1001)));
    }
    /* Theo1: even m; white FM well above the AVAR's EDF at the same tau (0.75 m) */
    assert_true(isnan(edf_dev(DEV_THEO1, 0, 7, 1001)));
    assert_true(edf_dev(DEV_THEO1, 0, 8, 1001) > edf_avar(0, 6, 1001, AVAR_OVERLAPPING));
    assert_true(isnan(edf_dev((enum dev_kind)DEV_KINDS, 0, 8, 1001)));
    /* m = 1: the modified variance is the Allan variance */
    assert_rel(edf_dev(DEV_MDEV, 0, 1, 1001), edf_dev(DEV_OADEV, 0, 1, 1001), 1e-15);
}

/*
 * Bounds from Stable32's own deviation (5 digits) and our EDF, against Stable32's bounds.
 * Returns the largest relative error; asserts each <= @tol.
 */
static double check_dev_bounds(const char *stat, size_t rows_want, double tol)
{
    struct s32_row rows[16];
    size_t nr = read_s32(stat, rows, ARRAY_LEN(rows));
    double worst = 0.0;
    assert_int_equal(nr, rows_want);
    for (size_t i = 0; i < nr; i++) {
        double lo, hi, edf = edf_of(stat, rows[i].m, 1001);
        assert_true(isfinite(edf));
        assert_int_equal(edf_interval(rows[i].dev * rows[i].dev, edf, CONF_STABLE32, &lo, &hi), 0);
        double elo = fabs(sqrt(lo) / rows[i].lo - 1.0), ehi = fabs(sqrt(hi) / rows[i].hi - 1.0);
        print_message("%-6s m=%3lu edf=%9.3f lo %.6f (S32 %.5g, %.1e) hi %.6f (S32 %.5g, %.1e)\n",
                      stat, (unsigned long)rows[i].m, edf, sqrt(lo), rows[i].lo, elo, sqrt(hi),
                      rows[i].hi, ehi);
        assert_rel(sqrt(lo), rows[i].lo, tol);
        assert_rel(sqrt(hi), rows[i].hi, tol);
        worst = fmax(worst, fmax(elo, ehi));
    }
    return worst;
}

/*
 * Stable32's 68.3 % bounds of MDEV, TDEV (modified, d = 2), HDEV, OHDEV (d = 3) and TOTDEV
 * on PHASE.DAT (alpha 0 at every tau) from our EDF and Stable32's printed deviation: the
 * deviation's rounding (5 digits, <= 5e-5 relative at m = 128) enters the bounds as is.
 */
static void test_edf_stable32_other_devs(void **state)
{
    (void)state;
    const char *stats[] = {"MDEV", "TDEV", "HDEV", "OHDEV", "TOTDEV"};
    const size_t want[] = {8, 8, 8, 8, 9};
    for (size_t i = 0; i < ARRAY_LEN(stats); i++) {
        double w = check_dev_bounds(stats[i], want[i], 1e-3);
        print_message("%s: max rel err of the bounds %.2e\n", stats[i], w);
    }
}

/*
 * G&R at m = 1 (F = S = 1, both estimators): sz(0..3) = 12, -4, -2, 0 for white FM, so
 * edf = M / (1 + (2/9)(1 - 1/M) + (1/18)(1 - 2/M)), M = N - 2: about 0.78 (N - 2), not
 * N - 2 (the phase is modelled as averaged over tau0, which correlates adjacent terms).
 */
static void test_edf_m1_closed_form(void **state)
{
    (void)state;
    const uint64_t ns[] = {5, 11, 1001, 100001, 10000001};
    for (size_t i = 0; i < ARRAY_LEN(ns); i++) {
        double mm = (double)(ns[i] - 2);
        double want = mm / (1.0 + 2.0 / 9.0 * (1.0 - 1.0 / mm) + 1.0 / 18.0 * (1.0 - 2.0 / mm));
        assert_rel(edf_avar(0, 1, ns[i], AVAR_NON_OVERLAPPING), want, 1e-13);
        assert_rel(edf_avar(0, 1, ns[i], AVAR_OVERLAPPING), want, 1e-13);
    }
    assert_rel(edf_avar(0, 1, 1001, AVAR_NON_OVERLAPPING) / 999.0, 0.78281, 1e-4);
}

/* SP 1065 eq. for white-FM overlapping AVAR: [3(N-1)/(2m) - 2(N-2)/N] 4m^2/(4m^2+5). */
static double sp1065_edf(double n, double m)
{
    return (3.0 * (n - 1.0) / (2.0 * m) - 2.0 * (n - 2.0) / n) * 4.0 * m * m / (4.0 * m * m + 5.0);
}

/*
 * For J > Jmax G&R use 1/edf = (2/3 - 1/(3r))/r with r = (N - 2m)/m, so
 * edf = 1.5 N/m - 2.25 + O(1/r); SP 1065's form expands to
 * 1.5 N/m - 2 - 1.5/m - 1.875 N/m^3 + ..., so to leading order
 *   GR/SP - 1 = -1/(6 (r + 2)) + 1.25/m^2 + O(1/N).
 * Asserted: |GR/SP - 1| <= 1/(6 (r + 2)) + 1.25/m^2 + 0.002 (0.2 % for the higher orders)
 * wherever J > 100, and <= 2 % where also r >= 10. (For J <= 100 the two differ by up to
 * 17 % at small m, where G&R's averaged-phase model matters: no cross-check there.)
 */
static void test_edf_sp1065_crosscheck(void **state)
{
    (void)state;
    const uint64_t ns[] = {1001, 10001, 100001, 1000001};
    for (size_t i = 0; i < ARRAY_LEN(ns); i++) {
        for (uint64_t m = 1; m <= (ns[i] - 1) / 4; m *= 2) {
            double mm = (double)(ns[i] - 2 * m), r = mm / (double)m, md = (double)m;
            if (fmin(mm, 3.0 * md) <= 100.0)
                continue;
            double g = edf_avar(0, m, ns[i], AVAR_OVERLAPPING);
            double s = sp1065_edf((double)ns[i], md);
            assert_rel(g, s, 1.0 / (6.0 * (r + 2.0)) + 1.25 / (md * md) + 0.002);
            if (r >= 10.0)
                assert_rel(g, s, 0.02);
        }
    }
}

/* White FM: strictly decreasing in m (overlapping, every m), non-increasing (non-overl.). */
static void test_edf_monotonic(void **state)
{
    (void)state;
    const uint64_t ns[] = {1001, 10001};
    for (size_t i = 0; i < ARRAY_LEN(ns); i++) {
        double po = INFINITY, pn = INFINITY;
        for (uint64_t m = 1; m <= (ns[i] - 1) / 2; m++) {
            double o = edf_avar(0, m, ns[i], AVAR_OVERLAPPING);
            double n = edf_avar(0, m, ns[i], AVAR_NON_OVERLAPPING);
            assert_true(o < po && o > 0.0);
            assert_true(n <= pn && n > 0.0);
            po = o;
            pn = n;
        }
    }
    for (int alpha = -2; alpha <= 2; alpha++) { /* along the octave grid, every noise */
        double prev = INFINITY;
        for (uint64_t m = 1; m <= 250; m *= 2) {
            double v = edf_avar(alpha, m, 1001, AVAR_NON_OVERLAPPING);
            assert_true(v < prev && v > 0.0);
            prev = v;
        }
    }
}

/* Other noises: finite, positive; white PM closed form; flicker PM at huge m. */
static void test_edf_other_noises(void **state)
{
    (void)state;
    for (int alpha = -2; alpha <= 2; alpha++) {
        for (uint64_t m = 1; m <= 250; m++) {
            double o = edf_avar(alpha, m, 1001, AVAR_OVERLAPPING);
            double n = edf_avar(alpha, m, 1001, AVAR_NON_OVERLAPPING);
            assert_true(isfinite(o) && o > 0.0 && isfinite(n) && n > 0.0);
        }
    }
    /* white PM, r > 2: 1/edf = (35/18 - 1/r)/M */
    double mm = 999.0;
    assert_rel(edf_avar(2, 1, 1001, AVAR_NON_OVERLAPPING), mm / (35.0 / 18.0 - 1.0 / mm), 1e-14);
    mm = 1001.0 - 2.0 * 100.0; /* overlapping m = 100: r = 8.01 */
    assert_rel(edf_avar(2, 100, 1001, AVAR_OVERLAPPING), mm / (35.0 / 18.0 - 100.0 / mm), 1e-14);
    /* r = 1.5 (K = 2): 1/edf = (1 + 2 (1 - 1/1.5) 16/36) / M */
    mm = 3.0; /* m = 2, N = 7 overlapping: M = 3, S = 2 */
    assert_rel(edf_avar(2, 2, 7, AVAR_OVERLAPPING), mm / (1.0 + 2.0 / 3.0 * 16.0 / 36.0), 1e-14);
    /* flicker PM, non-overlapping, m up to 2^40: slow (log) change, no loss of digits */
    double prev = INFINITY;
    for (uint64_t m = (uint64_t)1 << 20; m <= (uint64_t)1 << 40; m <<= 4) {
        double v = edf_avar(1, m, 4 * m + 1, AVAR_NON_OVERLAPPING);
        assert_true(v > 1.8 && v < 2.0 && v < prev);
        prev = v;
    }
}

static void test_edf_invalid(void **state)
{
    (void)state;
    assert_true(isnan(edf_avar(-3, 1, 1001, AVAR_OVERLAPPING)));
    assert_true(isnan(edf_avar(3, 1, 1001, AVAR_OVERLAPPING)));
    assert_true(isnan(edf_avar(0, 0, 1001, AVAR_OVERLAPPING)));
    assert_true(isnan(edf_avar(0, 5, 10, AVAR_OVERLAPPING))); /* needs N >= 2m + 1 */
    assert_true(isfinite(edf_avar(0, 5, 11, AVAR_OVERLAPPING)));
    assert_true(isfinite(edf_avar(0, 5, 11, AVAR_NON_OVERLAPPING)));
    assert_true(isnan(edf_avar(0, 1, 2, AVAR_OVERLAPPING)));
    assert_true(isnan(edf_avar(0, 1, 0, AVAR_NON_OVERLAPPING)));
    assert_true(isnan(edf_avar(0, 1, 1001, (enum avar_estimator)4)));
}

static void test_edf_interval_invalid(void **state)
{
    (void)state;
    double lo = -1.0, hi = -1.0;
    assert_int_equal(edf_interval(-1.0, 10.0, 0.683, &lo, &hi), -EINVAL);
    assert_int_equal(edf_interval(NAN, 10.0, 0.683, &lo, &hi), -EINVAL);
    assert_int_equal(edf_interval(INFINITY, 10.0, 0.683, &lo, &hi), -EINVAL);
    assert_int_equal(edf_interval(1.0, 0.0, 0.683, &lo, &hi), -EINVAL);
    assert_int_equal(edf_interval(1.0, -2.0, 0.683, &lo, &hi), -EINVAL);
    assert_int_equal(edf_interval(1.0, NAN, 0.683, &lo, &hi), -EINVAL);
    assert_int_equal(edf_interval(1.0, INFINITY, 0.683, &lo, &hi), -EINVAL);
    assert_int_equal(edf_interval(1.0, 10.0, 0.0, &lo, &hi), -EINVAL);
    assert_int_equal(edf_interval(1.0, 10.0, 1.0, &lo, &hi), -EINVAL);
    assert_int_equal(edf_interval(1.0, 10.0, -0.5, &lo, &hi), -EINVAL);
    assert_int_equal(edf_interval(1.0, 10.0, 1.5, &lo, &hi), -EINVAL);
    assert_int_equal(edf_interval(1.0, 10.0, NAN, &lo, &hi), -EINVAL);
    assert_int_equal(edf_interval(1.0, 10.0, 0.683, NULL, &hi), -EINVAL);
    assert_int_equal(edf_interval(1.0, 10.0, 0.683, &lo, NULL), -EINVAL);
    assert_true(lo == -1.0 && hi == -1.0);
}

/* The interval holds the estimate, and widens (in ratio) as the EDF falls. */
static void test_edf_interval_widens(void **state)
{
    (void)state;
    const double edfs[] = {1e9, 1e7, 1e5, 1e4, 782.03, 100.0, 10.0, 3.0, 1.0, 0.5};
    const double confs[] = {0.5, 0.683, 0.9, 0.95, 0.99};
    for (size_t c = 0; c < ARRAY_LEN(confs); c++) {
        double prev = 1.0;
        for (size_t i = 0; i < ARRAY_LEN(edfs); i++) {
            double lo, hi;
            assert_int_equal(edf_interval(2.5, edfs[i], confs[c], &lo, &hi), 0);
            assert_true(lo > 0.0 && lo < 2.5 && hi > 2.5 && isfinite(hi));
            assert_true(hi / lo > prev);
            prev = hi / lo;
        }
    }
    double lo, hi;
    assert_int_equal(edf_interval(0.0, 50.0, 0.683, &lo, &hi), 0);
    assert_true(lo == 0.0 && hi == 0.0);
    /* wider with more confidence */
    double lo2, hi2;
    assert_int_equal(edf_interval(1.0, 50.0, 0.683, &lo, &hi), 0);
    assert_int_equal(edf_interval(1.0, 50.0, 0.95, &lo2, &hi2), 0);
    assert_true(lo2 < lo && hi2 > hi);
    /* a tiny EDF: a legitimate, enormous interval (the lower quantile may underflow) */
    assert_int_equal(edf_interval(1.0, 0.1, 0.683, &lo, &hi), 0);
    assert_true(lo > 0.0 && isfinite(lo) && hi > 1e14 && isfinite(hi));
    assert_int_equal(edf_interval(1.0, 0.01, 0.95, &lo, &hi), 0);
    assert_true(lo > 0.0 && isfinite(lo) && hi == INFINITY);
}

/* The chi-square quantile q behind a bound: lo = edf avar / q_upper, hi = edf avar / q_lower. */
static void quantiles(double edf, double conf, double *q_lower, double *q_upper)
{
    double lo, hi;
    assert_int_equal(edf_interval(1.0, edf, conf, &lo, &hi), 0);
    *q_upper = edf / lo;
    *q_lower = edf / hi;
}

/* Cornish-Fisher expansion of the chi2(nu) quantile, error O(z^4/nu) (3e-15 rel at 1e5). */
static double chisq_cf(double nu, double z)
{
    double s = sqrt(2.0 * nu);
    return nu + z * s + 2.0 / 3.0 * (z * z - 1.0) + (z * z * z - 7.0 * z) / (9.0 * s);
}

/*
 * Quantile accuracy: printed table values (7 digits) at small nu, the Cornish-Fisher
 * expansion at large nu (at 1e5 an independent check of the GSL-based solver, where GSL
 * 2.7's own upper-tail inverse is wrong; from 1e7 the implementation uses the expansion
 * itself, GSL's gamma being wrong there), and the round trip through GSL's P and Q.
 */
static void test_edf_quantiles(void **state)
{
    (void)state;
    double ql, qu;
    quantiles(10.0, 0.95, &ql, &qu);
    assert_rel(ql, 3.246973, 1e-6);
    assert_rel(qu, 20.48318, 1e-6);
    quantiles(1.0, 0.90, &ql, &qu);
    assert_rel(ql, 0.003932140, 1e-6);
    assert_rel(qu, 3.841459, 1e-6);
    quantiles(3.0, 0.99, &ql, &qu);
    assert_rel(ql, 0.07172177, 1e-6);
    assert_rel(qu, 12.83816, 1e-6);
    const double z[] = {1.6448536269514722, 2.5758293035489004}; /* 90 %, 99 % two-sided */
    const double conf[] = {0.90, 0.99};
    for (size_t i = 0; i < 2; i++) {
        for (double nu = 1e5; nu <= 1e9; nu *= 100.0) {
            quantiles(nu, conf[i], &ql, &qu);
            assert_rel(qu, chisq_cf(nu, z[i]), 1e-9);
            assert_rel(ql, chisq_cf(nu, -z[i]), 1e-9);
        }
    }
    /* the switch from the GSL-based solver to Cornish-Fisher at edf = 1e6 is seamless */
    double ql2, qu2;
    quantiles(1e6, 0.99, &ql, &qu);
    quantiles(nextafter(1e6, 2e6), 0.99, &ql2, &qu2);
    assert_rel(ql2, ql, 1e-12);
    assert_rel(qu2, qu, 1e-12);
    const double nus[] = {0.3, 1.0, 4.2, 782.03, 1e4, 1e6};
    for (size_t i = 0; i < ARRAY_LEN(nus); i++) {
        quantiles(nus[i], 0.683, &ql, &qu);
        assert_rel(gsl_cdf_chisq_P(ql, nus[i]), 0.1585, 1e-12);
        assert_rel(gsl_cdf_chisq_Q(qu, nus[i]), 0.1585, 1e-12);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_edf_stable32_edf),
        cmocka_unit_test(test_edf_stable32_bounds),
        cmocka_unit_test(test_edf_stable32_other_devs),
        cmocka_unit_test(test_edf_dev_dispatch),
        cmocka_unit_test(test_edf_m1_closed_form),
        cmocka_unit_test(test_edf_sp1065_crosscheck),
        cmocka_unit_test(test_edf_monotonic),
        cmocka_unit_test(test_edf_other_noises),
        cmocka_unit_test(test_edf_invalid),
        cmocka_unit_test(test_edf_interval_invalid),
        cmocka_unit_test(test_edf_interval_widens),
        cmocka_unit_test(test_edf_quantiles),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests(tests, NULL, NULL);
}

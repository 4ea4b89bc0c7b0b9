/*
 * test_dev.c - the SP 1065 deviations (analysis/dev.c).
 *
 * External truth: every NBS14 row of tests/data/expected_values.csv (the 10- and 1000-point
 * tables of NIST SP 1065 pp. 107-108, and Stable32 1.60's octave run on PHASE.DAT, whose
 * "n" column is our terms), from the frequency file as counts (10 points) or rates and
 * from the phase file, each to half a unit of its last printed digit.
 *
 * Internal truth: a brute-force oracle on the integer phase in 128 bits (the SP 1065
 * definitions written out, the reflected phase of TOTDEV built explicitly), with an exact
 * integer test of correct rounding; expected values for white and random-walk FM derived
 * in closed form for each deviation (checked by the mean of seeded runs); counts, rates and
 * phases against each other; lost samples.
 */
#include "testutil.h"

#include "analysis/avar.h"
#include "analysis/dev.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

__extension__ typedef __int128 s128;

static double *read_data(const char *name, size_t *n)
{
    char path[256];
    double *v = NULL;
    *n = test_read_column(test_data_path(name, path, sizeof path), &v);
    assert_non_null(v);
    return v;
}

/*
 * |got - printed| <= one unit of the printed value's last decimal. Not half: SP 1065's
 * 10-point table prints HDEV(1) = 70.80608 and OHDEV(1) = 70.80607, the same number by
 * definition (m = 1); the exact value from the integer data is 70.8060732 (70.806071 from
 * the phase file, whose points are rounded to 5 decimals). Every other row is within half.
 */
static void assert_printed(double got, const char *printed)
{
    const char *dot = strchr(printed, '.');
    int decimals = dot ? (int)strlen(dot + 1) : 0;
    double tol = pow(10.0, -decimals) * (1.0 + 1e-9);
    assert_abs(got, strtod(printed, NULL), tol);
}

/* ---- NBS14 from tests/data/expected_values.csv ---- */

struct ref_row {
    char dataset[64], stat[40], value[32];
    double tau;
    long n_terms; /* -1 when not printed */
};

/* The next data row (the first 7 fields); 0 at the end. */
static int next_row(FILE *f, struct ref_row *r)
{
    char line[512];
    while (fgets(line, sizeof line, f)) {
        char *p = line, *fld[7];
        int k = 0;
        for (; k < 7 && p; k++)
            fld[k] = strsep(&p, ",");
        if (k < 7 || strcmp(fld[0], "dataset") == 0)
            continue;
        snprintf(r->dataset, sizeof r->dataset, "%s", fld[0]);
        snprintf(r->stat, sizeof r->stat, "%s", fld[1]);
        snprintf(r->value, sizeof r->value, "%s", fld[6]);
        r->tau = strtod(fld[2], NULL);
        r->n_terms = *fld[3] ? strtol(fld[3], NULL, 10) : -1;
        return 1;
    }
    return 0;
}

/* The kind a CSV statistic names ("THEO1 (no bias corr.)" -> theo1); -1 for others (PDEV). */
static int row_kind(const char *stat)
{
    char low[16] = {0};
    for (size_t i = 0; i < sizeof low - 1 && stat[i] && stat[i] != ' '; i++)
        low[i] = (char)(stat[i] >= 'A' && stat[i] <= 'Z' ? stat[i] - 'A' + 'a' : stat[i]);
    return dev_from_name(low);
}

/* One reference value from frequency (rates or, when integer, counts) and phase data. */
static void check_row(const struct ref_row *r, int kind, const double *y, size_t ny,
                      const double *x, size_t nx, const int16_t *c)
{
    uint64_t m = (uint64_t)llround(r->tau); /* tau0 = 1; THEO1's rows give m */
    struct dev_point py, px, pc;
    assert_int_equal(dev_rate(kind, y, ny, 1.0, &m, 1, &py), 0);
    assert_int_equal(dev_phase(kind, x, nx, 1.0, &m, 1, &px), 0);
    assert_printed(sqrt(py.var), r->value);
    assert_printed(sqrt(px.var), r->value);
    assert_int_equal(py.terms, px.terms);
    if (r->n_terms >= 0)
        assert_int_equal(py.terms, r->n_terms);
    if (c) {
        assert_int_equal(dev_counts(kind, c, ny, 1.0, 1.0, &m, 1, &pc), 0);
        assert_printed(sqrt(pc.var), r->value);
        assert_rel(pc.var, py.var, 1e-15);
    }
}

/* Every row of @prefix's datasets; returns how many were checked. */
static int check_dataset(const char *prefix, const char *freq, const char *phase, bool counts)
{
    char path[256];
    size_t ny, nx;
    double *y = read_data(freq, &ny), *x = read_data(phase, &nx);
    int16_t *c = NULL;
    if (counts) {
        c = malloc(ny * sizeof *c);
        assert_non_null(c);
        for (size_t i = 0; i < ny; i++)
            c[i] = (int16_t)y[i];
    }
    FILE *f = fopen(test_data_path("expected_values.csv", path, sizeof path), "r");
    assert_non_null(f);
    struct ref_row r;
    int checked = 0;
    while (next_row(f, &r)) {
        int kind = row_kind(r.stat);
        if (strncmp(r.dataset, prefix, strlen(prefix)) != 0 || kind < 0)
            continue;
        check_row(&r, kind, y, ny, x, nx, c);
        checked++;
    }
    fclose(f);
    free(y);
    free(x);
    free(c);
    return checked;
}

static void test_dev_nbs14_10pt(void **state)
{
    (void)state;
    /* ADEV, OADEV, MDEV, TOTDEV, HDEV, TDEV, OHDEV at tau = 1, 2: 14 rows */
    assert_int_equal(
        check_dataset("nbs14_10pt", "nbs14_10pt_freq.txt", "nbs14_10pt_phase.txt", true), 14);
}

static void test_dev_nbs14_1000pt(void **state)
{
    (void)state;
    /* SP 1065's 1000-point table (7 kinds x 3 tau) and Theo1 at m = 10, 100, 1000 */
    assert_int_equal(
        check_dataset("nbs14_1000pt", "nbs14_1000pt_freq.txt", "nbs14_1000pt_phase.txt", false),
        24 + 57);
}

/* ---- a brute-force oracle on the integer phase ---- */

static s128 *int_phase(const int16_t *c, size_t n)
{
    s128 *p = malloc((n + 1) * sizeof *p);
    assert_non_null(p);
    p[0] = 0;
    for (size_t i = 0; i < n; i++)
        p[i + 1] = p[i] + (c[i] == AVAR_MISSING ? 0 : c[i]);
    return p;
}

static bool window_clean(const int16_t *c, size_t a, size_t b)
{
    for (size_t i = a; i < b; i++) {
        if (c[i] == AVAR_MISSING)
            return false;
    }
    return true;
}

/* The reflected phase x*_t of SP 1065 eq. 25 (0-based, N = n + 1 points). */
static s128 refl(const s128 *p, size_t n, long t)
{
    if (t < 0)
        return 2 * p[0] - p[-t];
    if (t > (long)n)
        return 2 * p[n] - p[2 * (long)n - t];
    return p[t];
}

/* The textbook term of @kind at k (ADEV .. TOTDEV), and its window of counts [k, k + w). */
static s128 brute_term(int kind, const s128 *p, size_t n, size_t m, size_t k, size_t *w)
{
    s128 s = 0;
    switch (kind) {
    case DEV_ADEV:
    case DEV_OADEV:
        *w = 2 * m;
        return p[k + 2 * m] - 2 * p[k + m] + p[k];
    case DEV_HDEV:
    case DEV_OHDEV:
        *w = 3 * m;
        return p[k + 3 * m] - 3 * p[k + 2 * m] + 3 * p[k + m] - p[k];
    case DEV_MDEV:
    case DEV_TDEV:
        *w = 3 * m - 1;
        for (size_t i = k; i < k + m; i++)
            s += p[i + 2 * m] - 2 * p[i + m] + p[i];
        return s;
    default: /* TOTDEV: centre k + 1 */
        *w = 0;
        return refl(p, n, (long)(k + 1 + m)) - 2 * p[k + 1] + refl(p, n, (long)(k + 1) - (long)m);
    }
}

/* Sum of squares and terms by the definitions; the denominator of the variance (lsb = 1). */
static s128 brute(int kind, const int16_t *c, size_t n, size_t m, uint64_t *terms, s128 *den)
{
    s128 *p = int_phase(c, n), sum = 0;
    size_t step = (kind == DEV_ADEV || kind == DEV_HDEV) ? m : 1, w, last;
    int order = kind == DEV_ADEV || kind == DEV_OADEV ? 2 : 3;
    last =
        kind == DEV_TOTDEV ? n - 2 : n - (size_t)order * m + (kind == DEV_MDEV || kind == DEV_TDEV);
    *terms = 0;
    for (size_t k = 0; k <= last; k += step) {
        s128 t = brute_term(kind, p, n, m, k, &w);
        if (!window_clean(c, k, k + w))
            continue;
        sum += t * t;
        (*terms)++;
    }
    s128 mm = (s128)m * m;
    s128 K = (kind == DEV_HDEV || kind == DEV_OHDEV || kind == DEV_TDEV) ? 6 : 2;
    *den = K * mm * (s128)*terms * (kind == DEV_MDEV ? mm : 1);
    free(p);
    return sum;
}

/* Whether v is S / D rounded to the nearest double (exact integer comparison). */
static bool correctly_rounded(double v, s128 s, s128 d)
{
    int e;
    double f = frexp(v, &e);
    s128 mant = (s128)ldexp(f, 53), lhs, rhs, tol;
    int ex = e - 53; /* v = mant 2^ex */
    if (ex <= 0) {
        lhs = 2 * mant * d, rhs = s << (1 - ex), tol = d;
    } else {
        lhs = (mant * d) << (ex + 1), rhs = 2 * s, tol = d << ex;
    }
    s128 diff = lhs > rhs ? lhs - rhs : rhs - lhs;
    return diff < tol || (diff == tol && !(mant & 1));
}

/* Theo1 by SP 1065 eq. 30, in long double. */
static double brute_theo1(const int16_t *c, size_t n, size_t m)
{
    s128 *p = int_phase(c, n);
    long double s = 0;
    size_t h = m / 2;
    for (size_t i = 0; i + m <= n; i++) {
        for (size_t d = 0; d < h; d++) {
            long double a = (long double)(p[i] - p[i + h - d] + p[i + m] - p[i + h + d]);
            s += a * a / (long double)(h - d);
        }
    }
    free(p);
    return (double)(s / (0.75L * (long double)(n + 1 - m) * (long double)m * (long double)m));
}

static void check_exact(const int16_t *c, size_t n, int kind)
{
    uint64_t ms[64];
    size_t nm = 0;
    for (uint64_t m = 1; m <= dev_m_max(kind, n) && nm < 64; m += 1 + m / 4)
        ms[nm++] = kind == DEV_THEO1 ? 2 * ((m + 1) / 2) : m;
    struct dev_point out[64];
    /* tau0 = 0.5: TDEV's lsb * tau0 is exact, so every kind but THEO1 is correctly rounded */
    assert_int_equal(dev_counts(kind, c, n, 1.0, 0.5, ms, nm, out), 0);
    for (size_t i = 0; i < nm; i++) {
        if (kind == DEV_THEO1) {
            if (out[i].terms)
                assert_rel(out[i].var, brute_theo1(c, n, (size_t)ms[i]), 4e-16);
            continue;
        }
        uint64_t terms;
        s128 den, s = brute(kind, c, n, (size_t)ms[i], &terms, &den);
        assert_int_equal(out[i].terms, terms);
        if (terms == 0) {
            assert_true(isnan(out[i].var));
            continue;
        }
        if (kind == DEV_TDEV)
            den *= 4; /* tau0^2 = 1/4 */
        assert_true(correctly_rounded(out[i].var, s, den));
    }
}

static void test_dev_counts_exact(void **state)
{
    (void)state;
    size_t sizes[] = {2, 3, 5, 10, 97, 300};
    for (size_t j = 0; j < sizeof sizes / sizeof *sizes; j++) {
        int16_t *c = test_random_counts(sizes[j], 30000, 11 + j);
        for (int kind = 0; kind < DEV_KINDS; kind++)
            check_exact(c, sizes[j], kind);
        free(c);
    }
}

static void test_dev_counts_lost(void **state)
{
    (void)state;
    size_t n = 400;
    int16_t *c = test_random_counts(n, 8000, 5);
    c[0] = c[57] = c[58] = c[250] = c[399] = AVAR_MISSING;
    for (int kind = 0; kind < DEV_TOTDEV; kind++)
        check_exact(c, n, kind);
    uint64_t m = 2;
    struct dev_point p;
    assert_int_equal(dev_counts(DEV_TOTDEV, c, n, 1.0, 1.0, &m, 1, &p), -EDOM);
    assert_int_equal(dev_counts(DEV_THEO1, c, n, 1.0, 1.0, &m, 1, &p), -EDOM);
    /* the same lost samples as NaN rates (and, in phase, the same terms) */
    double *y = malloc(n * sizeof *y);
    assert_non_null(y);
    for (size_t i = 0; i < n; i++)
        y[i] = c[i] == AVAR_MISSING ? NAN : c[i] * 0.25;
    for (int kind = 0; kind < DEV_TOTDEV; kind++) {
        uint64_t ms[] = {1, 3, 10, 33};
        struct dev_point pc[4], py[4];
        assert_int_equal(dev_counts(kind, c, n, 0.25, 1.0, ms, 4, pc), 0);
        assert_int_equal(dev_rate(kind, y, n, 1.0, ms, 4, py), 0);
        for (int i = 0; i < 4; i++) {
            assert_int_equal(pc[i].terms, py[i].terms);
            assert_rel(py[i].var, pc[i].var, 1e-15);
        }
    }
    assert_int_equal(dev_rate(DEV_TOTDEV, y, n, 1.0, &m, 1, &p), -EDOM);
    assert_int_equal(dev_rate(DEV_THEO1, y, n, 1.0, &m, 1, &p), -EDOM);
    free(y);
    free(c);
}

/*
 * Counts, rates and phases of the same record: a gyro's lsb and tau0 (neither a power of
 * two) and an offset, so the double paths round. Agreement to 1e-13 relative: the documented
 * bound 2^-60 max|x| / rms(term) is about 1e-15 here (max|x| ~ n * offset).
 */
static void test_dev_counts_rate_phase(void **state)
{
    (void)state;
    size_t n = 5000;
    int16_t *c = test_random_counts(n, 200, 7);
    double lsb = 0.07326, tau0 = 0.0078125 * 1.1;
    double *y = malloc(n * sizeof *y), *x = malloc((n + 1) * sizeof *x);
    assert_non_null(y);
    assert_non_null(x);
    long double acc = 0;
    x[0] = 0;
    for (size_t i = 0; i < n; i++) {
        c[i] = (int16_t)(c[i] + 1000);
        y[i] = c[i] * lsb;
        acc += (long double)c[i];
        x[i + 1] = (double)(acc * (long double)lsb * (long double)tau0);
    }
    uint64_t ms[] = {1, 2, 4, 16, 64, 256, 1024};
    for (int kind = 0; kind < DEV_KINDS; kind++) {
        struct dev_point pc[7], py[7], px[7];
        size_t nm = kind == DEV_THEO1 ? 6 : 7;
        assert_int_equal(dev_counts(kind, c, n, lsb, tau0, ms + 1, nm - 1, pc), 0);
        assert_int_equal(dev_rate(kind, y, n, tau0, ms + 1, nm - 1, py), 0);
        assert_int_equal(dev_phase(kind, x, n + 1, tau0, ms + 1, nm - 1, px), 0);
        for (size_t i = 0; i + 1 < nm; i++) {
            assert_int_equal(pc[i].terms, py[i].terms);
            assert_int_equal(pc[i].terms, px[i].terms);
            assert_rel(py[i].var, pc[i].var, 1e-13);
            /* the phase file itself holds x rounded to double: 2^-53 of |x| ~ 1e7 */
            assert_rel(px[i].var, pc[i].var, 1e-9);
        }
    }
    free(c);
    free(y);
    free(x);
}

/* ---- closed forms: white FM and random-walk FM ---- */

/*
 * E[var] per unit noise variance for white FM (y iid, variance 1) and random-walk FM
 * (y_t = sum_{s<=t} w_s, w iid variance 1), tau0 = 1: each variance is a quadratic form
 * sum_s g_s^2 of the weights g on the independent variables, summed here in closed form:
 *   white: AVAR = HVAR = 1/m, MVAR = (m^2 + 1) / (2 m^3), Theo1 = 1 / (0.75 m);
 *   RW:    AVAR = (2m^2 + 1) / (6m), HVAR = (m^2 + 1) / (6m),
 *          MVAR = (11 m^4 + 5 m^2 + 4) / (40 m^3),
 *          Theo1 = sum_{L=1}^{m/2} [(2L^2 + 1)/3 + 2 (m/2 - L) L] / (0.75 m^2);
 *   TVAR = m^2 MVAR / 3.
 */
static double expected(int kind, bool rw, double m)
{
    double mv =
        rw ? (11 * pow(m, 4) + 5 * m * m + 4) / (40 * pow(m, 3)) : (m * m + 1) / (2 * pow(m, 3));
    switch (kind) {
    case DEV_ADEV:
    case DEV_OADEV:
        return rw ? (2 * m * m + 1) / (6 * m) : 1 / m;
    case DEV_HDEV:
    case DEV_OHDEV:
        return rw ? (m * m + 1) / (6 * m) : 1 / m;
    case DEV_MDEV:
        return mv;
    case DEV_TDEV:
        return m * m * mv / 3;
    default: {
        if (!rw)
            return 1 / (0.75 * m);
        double s = 0, h = m / 2;
        for (double l = 1; l <= h; l++)
            s += (2 * l * l + 1) / 3 + 2 * (h - l) * l;
        return s / (0.75 * m * m);
    }
    }
}

/* Mean of @runs seeded estimates within 4 standard errors of the closed form. */
static void check_closed(int kind, bool rw, uint64_t m, gsl_rng *r)
{
    size_t n = 1024, runs = 300;
    double *y = malloc(n * sizeof *y), sum = 0, sum2 = 0;
    assert_non_null(y);
    for (size_t j = 0; j < runs; j++) {
        double level = 0;
        for (size_t i = 0; i < n; i++) {
            double g = gsl_ran_gaussian(r, 1.0);
            level += g;
            y[i] = rw ? level : g;
        }
        struct dev_point p;
        assert_int_equal(dev_rate(kind, y, n, 1.0, &m, 1, &p), 0);
        sum += p.var;
        sum2 += p.var * p.var;
    }
    double mean = sum / (double)runs, sd = sqrt((sum2 / (double)runs - mean * mean));
    double se = sd / sqrt((double)runs);
    assert_abs(mean, expected(kind, rw, (double)m), 4 * se);
    free(y);
}

static void test_dev_closed_forms(void **state)
{
    (void)state;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    assert_non_null(r);
    gsl_rng_set(r, 20261221);
    uint64_t ms[] = {2, 8, 32};
    for (int kind = 0; kind < DEV_KINDS; kind++) {
        if (kind == DEV_TOTDEV)
            continue; /* the reflection's edge terms have no short closed form */
        for (size_t i = 0; i < 3; i++) {
            check_closed(kind, false, ms[i], r);
            check_closed(kind, true, ms[i], r);
        }
    }
    gsl_rng_free(r);
}

/* ---- names, limits, arguments ---- */

static void test_dev_names_limits(void **state)
{
    (void)state;
    for (int k = 0; k < DEV_KINDS; k++)
        assert_int_equal(dev_from_name(dev_name(k)), k);
    assert_string_equal(dev_name(DEV_THEO1), "theo1");
    assert_int_equal(dev_from_name("OHDEV"), DEV_OHDEV);
    assert_int_equal(dev_from_name("pdev"), -1);
    assert_null(dev_name(DEV_KINDS));
    assert_int_equal(dev_m_max(DEV_OADEV, 999), 499);
    assert_int_equal(dev_m_max(DEV_MDEV, 8), 3);
    assert_int_equal(dev_m_max(DEV_OHDEV, 8), 2);
    assert_int_equal(dev_m_max(DEV_THEO1, 999), 998);
    assert_int_equal(dev_m_stop(DEV_OADEV, 999), 249);
    assert_int_equal(dev_m_stop(DEV_TOTDEV, 999), 499);
    assert_int_equal(dev_m_max(DEV_ADEV, 1), 0);
    assert_true(dev_tau_factor(DEV_THEO1) == 0.75);
    /* every m up to dev_m_max() has a term, the next has none */
    int16_t c[40] = {0};
    for (int k = 0; k < DEV_KINDS; k++) {
        for (size_t n = 2; n <= 40; n++) {
            uint64_t m[2] = {dev_m_max(k, n), dev_m_max(k, n) + (k == DEV_THEO1 ? 2 : 1)};
            struct dev_point p[2];
            if (m[0] == 0)
                continue;
            assert_int_equal(dev_counts(k, c, n, 1.0, 1.0, m, 2, p), 0);
            assert_true(p[0].terms > 0 && p[0].var == 0.0);
            assert_true(p[1].terms == 0 && isnan(p[1].var));
        }
    }
}

static void test_dev_invalid_args(void **state)
{
    (void)state;
    int16_t c[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    double y[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    uint64_t m = 1, zero = 0, odd = 3;
    struct dev_point p;
    assert_int_equal(dev_counts(DEV_KINDS, c, 8, 1.0, 1.0, &m, 1, &p), -EINVAL);
    assert_int_equal(dev_counts(DEV_MDEV, c, 8, 0.0, 1.0, &m, 1, &p), -EINVAL);
    assert_int_equal(dev_counts(DEV_MDEV, c, 8, 1.0, NAN, &m, 1, &p), -EINVAL);
    assert_int_equal(dev_counts(DEV_MDEV, c, 8, 1.0, 1.0, &zero, 1, &p), -EINVAL);
    assert_int_equal(dev_counts(DEV_MDEV, NULL, 8, 1.0, 1.0, &m, 1, &p), -EINVAL);
    assert_int_equal(dev_rate(DEV_HDEV, y, 8, -1.0, &m, 1, &p), -EINVAL);
    assert_int_equal(dev_phase(DEV_HDEV, y, 8, 1.0, &m, 1, NULL), -EINVAL);
    assert_int_equal(dev_counts(DEV_THEO1, c, 8, 1.0, 1.0, &odd, 1, &p), 0);
    assert_true(p.terms == 0 && isnan(p.var) && p.tau_s == 2.25);
    assert_int_equal(dev_phase(DEV_OADEV, y, 0, 1.0, &m, 1, &p), 0);
    assert_true(p.terms == 0 && isnan(p.var));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dev_nbs14_10pt),        cmocka_unit_test(test_dev_nbs14_1000pt),
        cmocka_unit_test(test_dev_counts_exact),      cmocka_unit_test(test_dev_counts_lost),
        cmocka_unit_test(test_dev_counts_rate_phase), cmocka_unit_test(test_dev_closed_forms),
        cmocka_unit_test(test_dev_names_limits),      cmocka_unit_test(test_dev_invalid_args),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * test_avar.c - Allan variance core (analysis/avar.c).
 *
 * External truth: the NBS14 10-point and 1000-point tables (W. J. Riley, "The Calculation
 * of Time Domain Frequency Stability"; NIST SP 1065 pp. 107-108), through tests/data.
 * Printed reference values are checked to half a unit of their last printed digit (the
 * tightest their rounding allows; e.g. 0.2922319 +- 5e-8, i.e. 1.7e-7 relative; 91.22945
 * +- 5e-6, 5.5e-8 relative), from both the frequency and the phase files.
 *
 * Internal truth: a slow textbook oracle (angle prefix sums in long double), exact integer
 * rationals, closed forms, and explicit validity checks for lost samples.
 */
#include "testutil.h"

#include "analysis/avar.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>

__extension__ typedef unsigned __int128 u128;

#define ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))

/* |got - printed| <= half a unit of the printed value's last decimal. */
static void assert_printed(double got, const char *printed)
{
    const char *dot = strchr(printed, '.');
    int decimals = dot ? (int)strlen(dot + 1) : 0;
    double tol = 0.5 * pow(10.0, -decimals) * (1.0 + 1e-9);
    assert_abs(got, strtod(printed, NULL), tol);
}

static double *read_data(const char *name, size_t *n)
{
    char path[256];
    double *v = NULL;
    *n = test_read_column(test_data_path(name, path, sizeof path), &v);
    assert_non_null(v);
    return v;
}

/*
 * Textbook oracle: theta_k = sum_{i<k} c_i (long double, exact for these sizes),
 * AVAR = sum (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2 / (2 m^2 C) over the clusters whose
 * samples c[k .. k+2m) are all present (checked one by one).
 */
static double oracle_avar(const int16_t *c, size_t n, size_t m, enum avar_estimator est,
                          uint64_t *clusters)
{
    long double *th = malloc((n + 1) * sizeof *th), sum = 0.0L;
    size_t step = est == AVAR_OVERLAPPING ? 1 : m;
    assert_non_null(th);
    th[0] = 0.0L;
    for (size_t i = 0; i < n; i++)
        th[i + 1] = th[i] + (c[i] == AVAR_MISSING ? 0 : c[i]);
    *clusters = 0;
    for (size_t k = 0; k + 2 * m <= n; k += step) {
        bool ok = true;
        for (size_t i = k; i < k + 2 * m; i++)
            ok = ok && c[i] != AVAR_MISSING;
        if (!ok)
            continue;
        long double d = th[k + 2 * m] - 2.0L * th[k + m] + th[k];
        sum += d * d;
        (*clusters)++;
    }
    free(th);
    if (*clusters == 0)
        return NAN;
    return (double)(sum / (2.0L * (long double)m * (long double)m * (long double)*clusters));
}

/* ---- (a) NBS14 10-point ---- */

static void test_avar_nbs14_10pt_freq(void **state)
{
    (void)state;
    size_t n;
    double *y = read_data("nbs14_10pt_freq.txt", &n);
    uint64_t m[2] = {1, 2};
    struct avar_point a[2], o[2];
    assert_int_equal(n, 9);
    assert_int_equal(avar_rate(y, n, 1.0, AVAR_NON_OVERLAPPING, m, 2, a), 0);
    assert_int_equal(avar_rate(y, n, 1.0, AVAR_OVERLAPPING, m, 2, o), 0);
    assert_printed(sqrt(a[0].avar), "91.22945");
    assert_printed(sqrt(a[1].avar), "115.8082");
    assert_printed(sqrt(o[0].avar), "91.22945");
    assert_printed(sqrt(o[1].avar), "85.95287");
    assert_int_equal(a[0].clusters, 8);
    assert_int_equal(a[1].clusters, 3);
    assert_int_equal(o[1].clusters, 6);
    assert_rel(a[1].tau_s, 2.0, 0.0);
    free(y);
}

/*
 * The 10 phase points are themselves printed to 5 decimals (x = cumulative y - mean); the
 * deviations from them still land within half a unit of the table's last digit (their
 * errors are 2e-6, 3e-6 and 2e-6 against tolerances of 5e-6, 5e-5 and 5e-6).
 */
static void test_avar_nbs14_10pt_phase(void **state)
{
    (void)state;
    size_t n;
    double *x = read_data("nbs14_10pt_phase.txt", &n);
    uint64_t m[2] = {1, 2};
    struct avar_point a[2], o[2];
    assert_int_equal(n, 10);
    assert_int_equal(avar_phase(x, n, 1.0, AVAR_NON_OVERLAPPING, m, 2, a), 0);
    assert_int_equal(avar_phase(x, n, 1.0, AVAR_OVERLAPPING, m, 2, o), 0);
    assert_printed(sqrt(a[0].avar), "91.22945");
    assert_printed(sqrt(a[1].avar), "115.8082");
    assert_printed(sqrt(o[0].avar), "91.22945");
    assert_printed(sqrt(o[1].avar), "85.95287");
    assert_int_equal(a[0].clusters, 8);
    assert_int_equal(a[1].clusters, 3);
    assert_int_equal(o[1].clusters, 6);
    free(x);
}

/* ---- (b) NBS14 1000-point ---- */

static void check_1000pt(const struct avar_point *ovl, const struct avar_point *non)
{
    assert_printed(sqrt(ovl[0].avar), "0.2922319");
    assert_printed(sqrt(ovl[1].avar), "0.09159953");
    assert_printed(sqrt(ovl[2].avar), "0.03241343");
    assert_printed(sqrt(non[0].avar), "0.2922319");
    assert_printed(sqrt(non[1].avar), "0.09965736");
    assert_printed(sqrt(non[2].avar), "0.03897804");
}

static void test_avar_nbs14_1000pt(void **state)
{
    (void)state;
    size_t ny, nx;
    double *y = read_data("nbs14_1000pt_freq.txt", &ny);
    double *x = read_data("nbs14_1000pt_phase.txt", &nx);
    uint64_t m[3] = {1, 10, 100};
    struct avar_point o[3], a[3];
    assert_int_equal(ny, 1000);
    assert_int_equal(nx, 1001);
    assert_int_equal(avar_rate(y, ny, 1.0, AVAR_OVERLAPPING, m, 3, o), 0);
    assert_int_equal(avar_rate(y, ny, 1.0, AVAR_NON_OVERLAPPING, m, 3, a), 0);
    check_1000pt(o, a);
    assert_int_equal(o[2].clusters, 801);
    assert_int_equal(a[2].clusters, 9);
    assert_int_equal(avar_phase(x, nx, 1.0, AVAR_OVERLAPPING, m, 3, o), 0);
    assert_int_equal(avar_phase(x, nx, 1.0, AVAR_NON_OVERLAPPING, m, 3, a), 0);
    check_1000pt(o, a);
    assert_int_equal(o[2].clusters, 801);
    assert_int_equal(a[2].clusters, 9);
    free(y);
    free(x);
}

/* ---- (c) counts against the oracle ---- */

static void check_against_oracle(const int16_t *c, size_t n, const uint64_t *m, size_t nm,
                                 double rel)
{
    struct avar_point p[16];
    for (int e = 0; e < 2; e++) {
        enum avar_estimator est = (enum avar_estimator)e;
        assert_int_equal(avar_counts(c, n, 1.0, 1.0, est, m, nm, p), 0);
        for (size_t i = 0; i < nm; i++) {
            uint64_t cl;
            double want = oracle_avar(c, n, (size_t)m[i], est, &cl);
            assert_int_equal(p[i].clusters, cl);
            assert_int_equal(p[i].m, m[i]);
            if (cl == 0)
                assert_true(isnan(p[i].avar));
            else
                assert_rel(p[i].avar, want, rel);
        }
    }
}

static void test_avar_counts_oracle(void **state)
{
    (void)state;
    const size_t n = 10007;
    const uint64_t m[] = {1, 2, 3, 7, 100, 257, n / 4, (n - 1) / 2, n / 2 + 1}; /* last: none */
    int16_t *c = test_random_counts(n, 8191, 20240611UL);
    check_against_oracle(c, n, m, ARRAY_LEN(m), 1e-12);
    free(c);
    /* full 16-bit range (the scalar path) */
    c = test_random_counts(n, 32767, 7UL);
    check_against_oracle(c, n, m, ARRAY_LEN(m), 1e-12);
    free(c);
}

/* Short records: fewer steps than one SIMD block, and m at the n/2 limit. */
static void test_avar_counts_short(void **state)
{
    (void)state;
    const uint64_t m[] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
    for (size_t n = 1; n < 300; n += 7) {
        int16_t *c = test_random_counts(n, 8191, (unsigned long)n);
        check_against_oracle(c, n, m, ARRAY_LEN(m), 1e-12);
        free(c);
    }
}

/* ---- (d) exactness where a floating path would lose digits ---- */

/* Exact sum D^2 and cluster count from int64 prefix sums. */
static void exact_rational(const int16_t *c, size_t n, size_t m, enum avar_estimator est,
                           uint64_t *num, uint64_t *den)
{
    int64_t *p = malloc((n + 1) * sizeof *p);
    uint64_t s = 0, cl = 0;
    size_t step = est == AVAR_OVERLAPPING ? 1 : m;
    assert_non_null(p);
    p[0] = 0;
    for (size_t i = 0; i < n; i++)
        p[i + 1] = p[i] + c[i];
    for (size_t k = 0; k + 2 * m <= n; k += step, cl++) {
        int64_t d = p[k + 2 * m] - 2 * p[k + m] + p[k];
        s += (uint64_t)(d * d);
    }
    free(p);
    *num = s;
    *den = 2 * (uint64_t)m * m * cl;
}

/*
 * num / den (den > 0) rounded to the nearest double, ties to even, by schoolbook binary
 * division: the integer part, then one fraction bit at a time until the quotient has 55
 * bits (the result is a normal double here), the remainder as the sticky bit.
 */
static double ref_quotient(uint64_t num, uint64_t den)
{
    if (num == 0)
        return 0.0;
    uint64_t q = num / den;
    u128 r = num % den;
    int e = 0; /* num / den = (q + r / den) 2^e */
    bool sticky = false;
    while (q < ((uint64_t)1 << 54)) {
        r <<= 1;
        q <<= 1;
        if (r >= den) {
            q |= 1;
            r -= den;
        }
        e--;
    }
    while (q >= ((uint64_t)1 << 55)) {
        sticky = sticky || (q & 1);
        q >>= 1;
        e++;
    }
    sticky = sticky || r != 0 || (q & 1);
    uint64_t keep = q >> 2;
    if (((q >> 1) & 1) && (sticky || (keep & 1)))
        keep++;
    return ldexp((double)keep, e + 2);
}

static void check_exact(int16_t offset)
{
    const size_t n = 100003;
    const uint64_t m[] = {1, 2, 3, 10, 255, 256, 1000, 4096};
    int16_t *c = test_random_counts(n, 1, 99UL);
    struct avar_point p[ARRAY_LEN(m)], q[ARRAY_LEN(m)];
    for (size_t i = 0; i < n; i++)
        c[i] = (int16_t)(c[i] + offset); /* offset + {-1, 0, 1} */
    for (int e = 0; e < 2; e++) {
        enum avar_estimator est = (enum avar_estimator)e;
        assert_int_equal(avar_counts(c, n, 1.0, 1.0, est, m, ARRAY_LEN(m), p), 0);
        assert_int_equal(avar_counts(c, n, 0.07326, 0.01, est, m, ARRAY_LEN(m), q), 0);
        for (size_t i = 0; i < ARRAY_LEN(m); i++) {
            uint64_t num, den;
            exact_rational(c, n, (size_t)m[i], est, &num, &den);
            double want = ref_quotient(num, den);
            assert_true(p[i].avar == want); /* bit for bit: the rational, rounded once */
            assert_rel(q[i].avar, want * 0.07326 * 0.07326, 3e-16);
        }
    }
    free(c);
}

static void test_avar_counts_exact_offset(void **state)
{
    (void)state;
    check_exact(8190);  /* 8189..8191: the 14-bit (SIMD) path */
    check_exact(32766); /* 32765..32767: the general path */
    check_exact(-8190);
}

/*
 * The 14-bit block kernel (SSE2, or AVX2 when the CPU has it) against the general scalar
 * path, bit for bit: 2c has |2c| <= 16382 > 8191, so it takes the scalar path, and its
 * exact sum is 4 S(c); the AVAR, rounded once, is then exactly 4 times c's. Full-range
 * 14-bit counts, n not a multiple of the 256-step block, m across both scalar regimes
 * (64-bit squares below 2^32, 128-bit above: 2 * 16382 * m >= 2^32 from m = 131077).
 */
static void test_avar_counts_block_kernel_vs_scalar(void **state)
{
    (void)state;
    const size_t n = 600011;
    const uint64_t m[] = {1, 2, 3, 15, 16, 17, 255, 256, 257, 4099, 65536, 131077, 150000};
    struct avar_point p[ARRAY_LEN(m)], q[ARRAY_LEN(m)];
    int16_t *c = test_random_counts(n, 8191, 424242UL), *c2 = malloc(n * sizeof *c2);
    assert_non_null(c2);
    for (size_t i = 0; i < n; i++)
        c2[i] = (int16_t)(2 * c[i]);
    assert_int_equal(avar_counts(c, n, 1.0, 1.0, AVAR_OVERLAPPING, m, ARRAY_LEN(m), p), 0);
    assert_int_equal(avar_counts(c2, n, 1.0, 1.0, AVAR_OVERLAPPING, m, ARRAY_LEN(m), q), 0);
    for (size_t i = 0; i < ARRAY_LEN(m); i++) {
        assert_int_equal(p[i].clusters, n - 2 * m[i] + 1);
        assert_true(q[i].avar == 4.0 * p[i].avar);
    }
    free(c2);
    free(c);
}

/* ---- (e) constant input ---- */

static void test_avar_constant_input(void **state)
{
    (void)state;
    const size_t n = 1000;
    const int16_t vals[] = {0, 1234, -8191, 8191, 32767, -32767};
    uint64_t m[500];
    struct avar_point p[500];
    int16_t *c = malloc(n * sizeof *c);
    double *y = malloc(n * sizeof *y);
    assert_non_null(c);
    assert_non_null(y);
    size_t nm = avar_grid(AVAR_GRID_ALL, 0, n / 2, m, ARRAY_LEN(m));
    assert_int_equal(nm, 500);
    for (size_t v = 0; v < ARRAY_LEN(vals); v++) {
        for (size_t i = 0; i < n; i++) {
            c[i] = vals[v];
            y[i] = 0.1 * vals[v] + 1e6;
        }
        for (int e = 0; e < 2; e++) {
            assert_int_equal(avar_counts(c, n, 0.07326, 0.01, (enum avar_estimator)e, m, nm, p), 0);
            for (size_t i = 0; i < nm; i++)
                assert_true(p[i].avar == 0.0 && p[i].clusters > 0);
            assert_int_equal(avar_rate(y, n, 0.01, (enum avar_estimator)e, m, nm, p), 0);
            for (size_t i = 0; i < nm; i++)
                assert_true(p[i].avar == 0.0);
            assert_int_equal(avar_phase(y, n, 0.01, (enum avar_estimator)e, m, nm - 1, p), 0);
            for (size_t i = 0; i < nm - 1; i++)
                assert_true(p[i].avar == 0.0);
        }
    }
    free(c);
    free(y);
}

/* ---- (f) lost samples ---- */

static void test_avar_missing_samples(void **state)
{
    (void)state;
    const size_t n = 3000;
    const size_t lost[] = {0, 17, 500, 501, 1499, 2999};
    const uint64_t m[] = {1, 2, 5, 16, 100, 256, 700, 1000, 1499, 1500};
    int16_t *c = test_random_counts(n, 8191, 3UL);
    double *y = malloc(n * sizeof *y);
    struct avar_point pc[ARRAY_LEN(m)], pr[ARRAY_LEN(m)];
    assert_non_null(y);
    for (size_t i = 0; i < ARRAY_LEN(lost); i++)
        c[lost[i]] = AVAR_MISSING;
    check_against_oracle(c, n, m, ARRAY_LEN(m), 1e-12);
    for (size_t i = 0; i < n; i++)
        y[i] = c[i] == AVAR_MISSING ? NAN : 0.5 * c[i];
    y[17] = INFINITY; /* non-finite counts as lost too */
    for (int e = 0; e < 2; e++) {
        enum avar_estimator est = (enum avar_estimator)e;
        assert_int_equal(avar_counts(c, n, 0.5, 1.0, est, m, ARRAY_LEN(m), pc), 0);
        assert_int_equal(avar_rate(y, n, 1.0, est, m, ARRAY_LEN(m), pr), 0);
        for (size_t i = 0; i < ARRAY_LEN(m); i++) {
            assert_int_equal(pr[i].clusters, pc[i].clusters);
            if (pc[i].clusters)
                assert_rel(pr[i].avar, pc[i].avar, 1e-12);
        }
    }
    free(c);
    free(y);
}

static void test_avar_missing_edge_cases(void **state)
{
    (void)state;
    int16_t c[10] = {5, -3, 7, 1, AVAR_MISSING, 2, 2, -8, 4, 0};
    double y[10];
    const uint64_t m[] = {1, 2, 3, 5};
    struct avar_point p[4];
    /* m = 3: every window [k, k+6), k = 0..4, holds sample 4 -> no cluster */
    assert_int_equal(avar_counts(c, 10, 1.0, 1.0, AVAR_OVERLAPPING, m, 4, p), 0);
    assert_int_equal(p[2].clusters, 0);
    assert_true(isnan(p[2].avar));
    assert_int_equal(p[0].clusters, 7); /* k = 0, 1, 2 and 5..8 */
    check_against_oracle(c, 10, m, 4, 1e-15);
    for (size_t i = 0; i < 10; i++) {
        c[i] = AVAR_MISSING;
        y[i] = NAN;
    }
    for (int e = 0; e < 2; e++) {
        assert_int_equal(avar_counts(c, 10, 1.0, 1.0, (enum avar_estimator)e, m, 4, p), 0);
        for (size_t i = 0; i < 4; i++)
            assert_true(p[i].clusters == 0 && isnan(p[i].avar));
        assert_int_equal(avar_rate(y, 10, 1.0, (enum avar_estimator)e, m, 4, p), 0);
        for (size_t i = 0; i < 4; i++)
            assert_true(p[i].clusters == 0 && isnan(p[i].avar));
        assert_int_equal(avar_phase(y, 10, 1.0, (enum avar_estimator)e, m, 4, p), 0);
        for (size_t i = 0; i < 4; i++)
            assert_true(p[i].clusters == 0 && isnan(p[i].avar));
    }
}

/* ---- (g) counts against rates ---- */

static void test_avar_counts_vs_rate(void **state)
{
    (void)state;
    const size_t n = 10007;
    const double lsb = 0.07326;
    uint64_t m[32];
    size_t nm = avar_grid(AVAR_GRID_OCTAVE, 0, n / 2, m, ARRAY_LEN(m));
    struct avar_point pc[32], pr[32];
    double *y = malloc(n * sizeof *y);
    assert_non_null(y);
    for (int pass = 0; pass < 2; pass++) {
        int16_t *c = test_random_counts(n, pass ? 1 : 8191, 11UL);
        for (size_t i = 0; pass && i < n; i++)
            c[i] = (int16_t)(c[i] + 8190); /* big offset, tiny signal */
        for (size_t i = 0; i < n; i++)
            y[i] = c[i] * lsb;
        for (int e = 0; e < 2; e++) {
            enum avar_estimator est = (enum avar_estimator)e;
            assert_int_equal(avar_counts(c, n, lsb, 0.01, est, m, nm, pc), 0);
            assert_int_equal(avar_rate(y, n, 0.01, est, m, nm, pr), 0);
            for (size_t i = 0; i < nm; i++) {
                assert_int_equal(pr[i].clusters, pc[i].clusters);
                assert_rel(pr[i].avar, pc[i].avar, 1e-12);
                assert_rel(pr[i].tau_s, 0.01 * (double)m[i], 1e-15);
            }
        }
        free(c);
    }
    free(y);
}

/* ---- (h) grids ---- */

static void check_grid(enum avar_grid_kind kind, unsigned k, uint64_t m_max, const uint64_t *want,
                       size_t nwant)
{
    uint64_t got[64];
    size_t n = avar_grid(kind, k, m_max, got, ARRAY_LEN(got));
    assert_int_equal(n, nwant);
    for (size_t i = 0; i < nwant; i++)
        assert_int_equal(got[i], want[i]);
}

static void test_avar_grids(void **state)
{
    (void)state;
    const uint64_t oct[] = {1, 2, 4, 8, 16, 32, 64};
    const uint64_t dec[] = {1, 2, 4, 10, 20, 40, 100};
    const uint64_t pd4[] = {1, 2, 3, 6, 10, 18, 32, 56, 100};
    const uint64_t pd10[] = {1, 2, 3, 4, 5, 6, 8, 10};
    const uint64_t all[] = {1, 2, 3, 4, 5};
    check_grid(AVAR_GRID_OCTAVE, 0, 100, oct, 7);
    check_grid(AVAR_GRID_OCTAVE, 0, 64, oct, 7);
    check_grid(AVAR_GRID_OCTAVE, 0, 63, oct, 6);
    check_grid(AVAR_GRID_OCTAVE, 0, 1, oct, 1);
    check_grid(AVAR_GRID_DECADE, 0, 100, dec, 7);
    check_grid(AVAR_GRID_DECADE, 0, 99, dec, 6);
    check_grid(AVAR_GRID_DECADE, 0, 4, dec, 3);
    check_grid(AVAR_GRID_DECADE, 0, 3, dec, 2);
    check_grid(AVAR_GRID_PER_DECADE, 4, 100, pd4, 9);
    check_grid(AVAR_GRID_PER_DECADE, 10, 10, pd10, 8);
    check_grid(AVAR_GRID_PER_DECADE, 1, 100, (const uint64_t[]){1, 10, 100}, 3);
    check_grid(AVAR_GRID_ALL, 0, 5, all, 5);
    for (int kind = 0; kind < 4; kind++)
        assert_int_equal(avar_grid((enum avar_grid_kind)kind, 5, 0, NULL, 0), 0);
    assert_int_equal(avar_grid(AVAR_GRID_PER_DECADE, 0, 100, NULL, 0), 0);
    assert_int_equal(avar_grid(AVAR_GRID_PER_DECADE, 1001, 100, NULL, 0), 0);
    assert_int_equal(avar_grid((enum avar_grid_kind)9, 0, 100, NULL, 0), 0);
    /* the whole uint64 range, no overflow */
    assert_int_equal(avar_grid(AVAR_GRID_OCTAVE, 0, UINT64_MAX, NULL, 0), 64);
    assert_int_equal(avar_grid(AVAR_GRID_DECADE, 0, UINT64_MAX, NULL, 0), 58);
    assert_int_equal(avar_grid(AVAR_GRID_PER_DECADE, 1, UINT64_MAX, NULL, 0), 20);
}

static void test_avar_grid_cap(void **state)
{
    (void)state;
    uint64_t m[5] = {0, 0, 0, 77, 77};
    /* 1..512: 10 points, only 3 written */
    assert_int_equal(avar_grid(AVAR_GRID_OCTAVE, 0, 1000, m, 3), 10);
    assert_int_equal(m[0], 1);
    assert_int_equal(m[2], 4);
    assert_int_equal(m[3], 77);
    assert_int_equal(avar_grid(AVAR_GRID_ALL, 0, 1000, m, 3), 1000);
    assert_int_equal(m[2], 3);
    assert_int_equal(m[3], 77);
    assert_int_equal(avar_grid(AVAR_GRID_PER_DECADE, 20, 1000, NULL, 0), 50);
    assert_int_equal(avar_grid(AVAR_GRID_DECADE, 0, 1000, m, 0), 10);
    assert_int_equal(m[0], 1);
}

static void test_avar_default_m_max(void **state)
{
    (void)state;
    assert_int_equal(avar_default_m_max(100, AVAR_OVERLAPPING), 25);
    assert_int_equal(avar_default_m_max(103, AVAR_OVERLAPPING), 25);
    assert_int_equal(avar_default_m_max(4, AVAR_OVERLAPPING), 1);
    assert_int_equal(avar_default_m_max(3, AVAR_OVERLAPPING), 0);
    assert_int_equal(avar_default_m_max(0, AVAR_OVERLAPPING), 0);
    assert_int_equal(avar_default_m_max(100, AVAR_NON_OVERLAPPING), 50);
    assert_int_equal(avar_default_m_max(2, AVAR_NON_OVERLAPPING), 1);
    assert_int_equal(avar_default_m_max(1, AVAR_NON_OVERLAPPING), 0);
}

/* ---- (i) invalid arguments ---- */

static void test_avar_invalid_args(void **state)
{
    (void)state;
    int16_t c[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    double y[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    uint64_t m[2] = {1, 2}, m0[2] = {1, 0};
    struct avar_point p[2];
    const enum avar_estimator ovl = AVAR_OVERLAPPING;
    assert_int_equal(avar_counts(NULL, 8, 1.0, 1.0, ovl, m, 2, p), -EINVAL);
    assert_int_equal(avar_counts(c, 8, 1.0, 1.0, ovl, NULL, 2, p), -EINVAL);
    assert_int_equal(avar_counts(c, 8, 1.0, 1.0, ovl, m, 2, NULL), -EINVAL);
    assert_int_equal(avar_counts(c, 8, 1.0, 0.0, ovl, m, 2, p), -EINVAL);
    assert_int_equal(avar_counts(c, 8, 1.0, -1.0, ovl, m, 2, p), -EINVAL);
    assert_int_equal(avar_counts(c, 8, 1.0, NAN, ovl, m, 2, p), -EINVAL);
    assert_int_equal(avar_counts(c, 8, 1.0, INFINITY, ovl, m, 2, p), -EINVAL);
    assert_int_equal(avar_counts(c, 8, 0.0, 1.0, ovl, m, 2, p), -EINVAL);
    assert_int_equal(avar_counts(c, 8, -0.1, 1.0, ovl, m, 2, p), -EINVAL);
    assert_int_equal(avar_counts(c, 8, NAN, 1.0, ovl, m, 2, p), -EINVAL);
    assert_int_equal(avar_counts(c, 8, INFINITY, 1.0, ovl, m, 2, p), -EINVAL);
    assert_int_equal(avar_counts(c, 8, 1.0, 1.0, ovl, m0, 2, p), -EINVAL);
    assert_int_equal(avar_counts(c, 8, 1.0, 1.0, (enum avar_estimator)5, m, 2, p), -EINVAL);
    assert_int_equal(avar_rate(NULL, 8, 1.0, ovl, m, 2, p), -EINVAL);
    assert_int_equal(avar_rate(y, 8, 0.0, ovl, m, 2, p), -EINVAL);
    assert_int_equal(avar_rate(y, 8, 1.0, ovl, m0, 2, p), -EINVAL);
    assert_int_equal(avar_rate(y, 8, 1.0, ovl, m, 2, NULL), -EINVAL);
    assert_int_equal(avar_phase(NULL, 8, 1.0, ovl, m, 2, p), -EINVAL);
    assert_int_equal(avar_phase(y, 8, NAN, ovl, m, 2, p), -EINVAL);
    assert_int_equal(avar_phase(y, 8, 1.0, ovl, m0, 2, p), -EINVAL);
    assert_int_equal(avar_phase(y, 8, 1.0, (enum avar_estimator) - 1, m, 2, p), -EINVAL);
    /* empty input and empty grid are fine */
    assert_int_equal(avar_counts(NULL, 0, 1.0, 1.0, ovl, m, 2, p), 0);
    assert_true(p[0].clusters == 0 && isnan(p[0].avar));
    assert_int_equal(avar_rate(NULL, 0, 1.0, ovl, m, 2, p), 0);
    assert_int_equal(avar_phase(NULL, 0, 1.0, ovl, m, 2, p), 0);
    assert_true(p[1].clusters == 0 && isnan(p[1].avar));
    assert_int_equal(avar_counts(c, 8, 1.0, 1.0, ovl, NULL, 0, NULL), 0);
}

/* ---- (j) the 192-bit sum ---- */

static void test_avar_sum192_carry(void **state)
{
    (void)state;
    const size_t n = ((size_t)1 << 17) + 3;
    int64_t *d = malloc(n * sizeof *d);
    uint64_t w[3];
    int64_t big = ((int64_t)1 << 56) - 1;
    assert_non_null(d);
    for (size_t i = 0; i < n; i++)
        d[i] = (i & 1) ? -big : big;
    avar_sum_squares(d, n, w);
    /* (2^17 + 3)(2^112 - 2^57 + 1) = 2^129 + 3 2^112 - 2^74 - 3 2^57 + 2^17 + 3 */
    u128 low = ((u128)3 << 112) - ((u128)1 << 74) - ((u128)3 << 57) + ((u128)1 << 17) + 3;
    assert_true(w[2] == 2);
    assert_true(w[1] == (uint64_t)(low >> 64));
    assert_true(w[0] == (uint64_t)low);
    /* 4 (2^63)^2 = 2^128 exactly: the carry word alone */
    for (size_t i = 0; i < 4; i++)
        d[i] = INT64_MIN;
    avar_sum_squares(d, 4, w);
    assert_true(w[0] == 0 && w[1] == 0 && w[2] == 1);
    avar_sum_squares(d, 3, w);
    assert_true(w[0] == 0 && w[1] == ((uint64_t)3 << 62) && w[2] == 0);
    avar_sum_squares(NULL, 0, w);
    assert_true(w[0] == 0 && w[1] == 0 && w[2] == 0);
    avar_sum_squares(d, 4, NULL);
    free(d);
}

/*
 * n = 2^20 counts in blocks of +-8191 of length m = n/4 (+ on [0, m), - on [m, 2m), ...):
 * D_k = 8191 (4k - 2m) for k <= m and 8191 (6m - 4k) above, so
 * sum D^2 = 4 8191^2 (2 m (m+1)(m+2)/3 - m^2) over C = 2m + 1 clusters (about 2^83: the
 * 128-bit path); non-overlapping: D = -+2m 8191 three times, AVAR = 2 8191^2.
 * Sample-alternating +-8191: 0 at even m, 2 8191^2 / m^2 at odd m.
 */
static void test_avar_big_closed_form(void **state)
{
    (void)state;
    const size_t n = (size_t)1 << 20, mq = n / 4;
    int16_t *c = malloc(n * sizeof *c);
    struct avar_point p[3];
    const long double a = 8191.0L, mm = (long double)mq;
    assert_non_null(c);
    for (size_t i = 0; i < n; i++)
        c[i] = (i / mq) % 2 ? -8191 : 8191;
    uint64_t m1[1] = {mq};
    assert_int_equal(avar_counts(c, n, 1.0, 1.0, AVAR_OVERLAPPING, m1, 1, p), 0);
    long double s = 4.0L * a * a * (2.0L * mm * (mm + 1) * (mm + 2) / 3.0L - mm * mm);
    assert_int_equal(p[0].clusters, 2 * mq + 1);
    assert_rel(p[0].avar, (double)(s / (2.0L * mm * mm * (2 * mm + 1))), 1e-15);
    assert_int_equal(avar_counts(c, n, 1.0, 1.0, AVAR_NON_OVERLAPPING, m1, 1, p), 0);
    assert_int_equal(p[0].clusters, 3);
    assert_rel(p[0].avar, 2.0 * 8191.0 * 8191.0, 1e-15);
    for (size_t i = 0; i < n; i++)
        c[i] = (i & 1) ? -8191 : 8191;
    uint64_t m3[3] = {mq, mq - 1, 1};
    assert_int_equal(avar_counts(c, n, 1.0, 1.0, AVAR_OVERLAPPING, m3, 3, p), 0);
    assert_true(p[0].avar == 0.0);
    assert_rel(p[1].avar, 2.0 * 8191.0 * 8191.0 / ((double)(mq - 1) * (double)(mq - 1)), 1e-15);
    assert_rel(p[2].avar, 2.0 * 8191.0 * 8191.0, 1e-15);
    free(c);
}

/* ---- (k) the conversion: S lsb^2 / (2 m^2 C) rounded once ---- */

/* w = v (a 192-bit number, w[0] low). */
static void w_set(uint64_t w[3], uint64_t v)
{
    w[0] = v;
    w[1] = 0;
    w[2] = 0;
}

/* w *= f (the product below 2^192). */
static void w_mul(uint64_t w[3], uint64_t f)
{
    u128 carry = 0;
    for (int i = 0; i < 3; i++) {
        u128 t = (u128)w[i] * f + carry;
        w[i] = (uint64_t)t;
        carry = t >> 64;
    }
    assert_true(carry == 0);
}

/* w <<= t, 0 <= t < 64 per call (the result below 2^192). */
static void w_shl(uint64_t w[3], int t)
{
    for (; t > 0; t -= 32)
        w_mul(w, (uint64_t)1 << (t < 32 ? t : 32));
}

/* w += d, d = +-1. */
static void w_add1(uint64_t w[3], int d)
{
    for (int i = 0; i < 3; i++) {
        uint64_t old = w[i];
        w[i] += (uint64_t)(int64_t)d;
        if ((d > 0 && w[i] > old) || (d < 0 && w[i] < old))
            return;
    }
}

/* S = 2 m^2 C x 2^t, x < 2^64. */
static void w_den_times(uint64_t w[3], uint64_t m, uint64_t cl, uint64_t x, int t)
{
    w_set(w, 2);
    w_mul(w, m);
    w_mul(w, m);
    w_mul(w, cl);
    w_mul(w, x);
    w_shl(w, t);
}

/* S = den q exactly with q a double: the result is q lsb^2 for lsb 1 or a power of two. */
static void test_avar_value_exact_quotient(void **state)
{
    (void)state;
    const uint64_t mant = 0x1b7e151628aed2u; /* 53 bits */
    const struct {
        uint64_t m, cl;
        int t;
    } k[] = {{1, 1, 0},
             {1, 1, 130},
             {3, 7, 100},
             {1000003, 12345, 40},
             {(1ULL << 40) + 5, 3, 0},
             {UINT64_MAX, 1, 0},
             {1, UINT64_MAX, 60}};
    const double lsb[] = {1.0, 0.5, 0x1p-30, 0x1p+20, 0x1p-500};
    uint64_t w[3];
    for (size_t i = 0; i < ARRAY_LEN(k); i++) {
        w_den_times(w, k[i].m, k[i].cl, mant, k[i].t);
        for (size_t j = 0; j < ARRAY_LEN(lsb); j++) {
            double want = ldexp((double)mant, k[i].t) * lsb[j] * lsb[j]; /* exact */
            assert_true(avar_counts_value(w, k[i].m, k[i].cl, lsb[j]) == want);
        }
    }
    /* m = C = 2^64 - 1: den = 2 (2^64 - 1)^3 ~ 2^193; S = (2^64 - 1)^3 = den / 2 */
    w_set(w, UINT64_MAX);
    w_mul(w, UINT64_MAX);
    w_mul(w, UINT64_MAX);
    assert_true(avar_counts_value(w, UINT64_MAX, UINT64_MAX, 1.0) == 0.5);
    assert_true(avar_counts_value(w, UINT64_MAX, UINT64_MAX, 0x1p-7) == 0x1p-15);
    /* S = 0 is exactly 0; no cluster, a zero m or a bad lsb is NaN */
    w_set(w, 0);
    assert_true(avar_counts_value(w, 5, 9, 0.07326) == 0.0);
    w_set(w, 1);
    assert_true(isnan(avar_counts_value(w, 5, 0, 1.0)));
    assert_true(isnan(avar_counts_value(w, 0, 5, 1.0)));
    assert_true(isnan(avar_counts_value(w, 5, 5, 0.0)));
    assert_true(isnan(avar_counts_value(w, 5, 5, INFINITY)));
}

/*
 * Ties: S = 2 m^2 C (2^53 + 1) 2^t gives exactly (2^53 + 1) 2^t, halfway between 2^(53+t)
 * (even) and (2^53 + 2) 2^t: it goes to the even one; S + 1 is just above the tie (up), S - 1
 * just below (down). (2^53 + 3) 2^t goes up to the even (2^53 + 4) 2^t. Sizes up to 2^187.
 */
static void test_avar_value_ties(void **state)
{
    (void)state;
    const uint64_t b53 = (uint64_t)1 << 53;
    const struct {
        uint64_t m, cl;
        int t;
    } k[] = {{1, 1, 0},  {1, 1, 100},          {1, 1, 137},
             {3, 7, 90}, {65537, 1000003, 40}, {(1ULL << 33) + 1, 5, 0}};
    const double lsb[] = {1.0, 0x1p-12, 0x1p+3};
    uint64_t w[3];
    for (size_t i = 0; i < ARRAY_LEN(k); i++) {
        for (size_t j = 0; j < ARRAY_LEN(lsb); j++) {
            double l2 = lsb[j] * lsb[j], lo = ldexp((double)b53, k[i].t) * l2;
            double hi = ldexp((double)(b53 + 2), k[i].t) * l2;
            w_den_times(w, k[i].m, k[i].cl, b53 + 1, k[i].t);
            assert_true(avar_counts_value(w, k[i].m, k[i].cl, lsb[j]) == lo);
            w_add1(w, 1);
            assert_true(avar_counts_value(w, k[i].m, k[i].cl, lsb[j]) == hi);
            w_add1(w, -1);
            w_add1(w, -1);
            assert_true(avar_counts_value(w, k[i].m, k[i].cl, lsb[j]) == lo);
            w_den_times(w, k[i].m, k[i].cl, b53 + 3, k[i].t);
            assert_true(avar_counts_value(w, k[i].m, k[i].cl, lsb[j]) ==
                        ldexp((double)(b53 + 4), k[i].t) * l2);
        }
    }
    /* subnormal ties: lsb = 2^-538, m = C = 1: the value is S 2^-1077 */
    const double tiny = 0x1p-538;
    w_set(w, 4); /* 2^-1075: half the smallest subnormal, to even 0 */
    assert_true(avar_counts_value(w, 1, 1, tiny) == 0.0);
    w_set(w, 5);
    assert_true(avar_counts_value(w, 1, 1, tiny) == 0x1p-1074);
    w_set(w, 3); /* 3 2^-1077 < half: rounds to 0 */
    assert_true(avar_counts_value(w, 1, 1, tiny) == 0.0);
    w_set(w, 12); /* 3 2^-1075: between 2^-1074 (odd) and 2^-1073: up */
    assert_true(avar_counts_value(w, 1, 1, tiny) == 0x1p-1073);
    w_set(w, 11);
    assert_true(avar_counts_value(w, 1, 1, tiny) == 0x1p-1074);
    w_set(w, 1); /* far below: 0 */
    assert_true(avar_counts_value(w, 1, 1, 0x1p-600) == 0.0);
    /* the top: lsb = 2^485, the value S 2^969; (2^54 - 1) 2^970 ties DBL_MAX (odd) with 2^1024 */
    w_set(w, 2 * (((uint64_t)1 << 54) - 1));
    assert_true(isinf(avar_counts_value(w, 1, 1, 0x1p+485)));
    w_add1(w, -1);
    assert_true(avar_counts_value(w, 1, 1, 0x1p+485) == DBL_MAX);
}

/*
 * Random and extreme cases against Python's exact rationals; each want is
 *   float(Fraction(S) * Fraction(lsb)**2 / (2*m*m*C))
 * (Python's int / int division is correctly rounded, subnormals included; inf for the two
 * whose rounded value passes DBL_MAX), S = s0 + 2^64 s1 + 2^128 s2. Rows 1-10: lsb =
 * 0.07326, S from 2^129 to 2^192 - 1 (seeded random.getrandbits); rows 11-16: lsb down to
 * 5e-324 and up to 1e200 (deep subnormal, zero and overflowed results); rows 17-21: lsb
 * chosen so that the value is near 1e-320, 3e-316, 2.2e-308, 1e307, 1.7e308.
 */
static void test_avar_value_python(void **state)
{
    (void)state;
    static const struct {
        uint64_t s[3], m, cl;
        double lsb, want;
    } k[] = {
        {{0x2bdc545d6b4b87u, 0x0u, 0x8000000000000000u},
         3u,
         1000003u,
         0.07326,
         9.358132553887954e+47},
        {{0x3ade68b1u, 0x0u, 0x400000u}, 1048576u, 1073741823u, 0.07326, 3.2441691231335366e+21},
        {{0xffffffffffffffffu, 0xffffffffffffffffu, 0xffffffffffffffffu},
         18446744073709551615u,
         18446744073709551615u,
         0.07326,
         0.0026835138000000005},
        {{0xffffffffffffffffu, 0xffffffffffffffffu, 0xffffffffffffffffu},
         1u,
         1u,
         0.07326,
         1.684468913091411e+55},
        {{0x1u, 0x0u, 0x2u}, 12345u, 67890u, 0.07326, 1.7651648733628867e+23},
        {{0x4ddfcaf0f9efa36fu, 0x196fe94848dd59b7u, 0x7e6279ef0u},
         1444235u,
         4993895637582754388u,
         0.07326,
         2974146605084455.5},
        {{0x217f76ff154fc542u, 0xbe5266b75dd32c5fu, 0x1u},
         795781554u,
         15102644328658416462u,
         0.07326,
         0.16646033307301744},
        {{0x955482734b75497au, 0x825390e71920c43au, 0x119186ef54facu},
         6086968429895414250u,
         12265926697u,
         0.07326,
         621.0040695853461},
        {{0x18470d6993d6e6e8u, 0xcb7589f51741e162u, 0xaaec5caf99u},
         554814u,
         11031092085276u,
         0.07326,
         1.97419954876719e+23},
        {{0x24a6b92cea8ea4c5u, 0x9ed9cc45d2d9499au, 0x12d65u},
         12986201u,
         15040u,
         0.07326,
         2.777857903478696e+22},
        {{0x1a2fd17803209c3du, 0x1ddad5204295da58u, 0x6822729411043u},
         444352u,
         674306158971u,
         1e-160,
         2.3410610719122457e-290},
        {{0xc431c8cbc50e365au, 0xb2df7f5c42ba9989u, 0x827cceb606204u},
         547171u,
         721415058261u,
         3.3e-170,
         1.96922254491024e-309},
        {{0xe18a02ebc4c2798fu, 0x998bb7188fcba75u, 0x22f83590f7615u},
         368826u,
         293125815352u,
         1e-300,
         0.0},
        {{0xfcb839ceb2aa5bcdu, 0x675abddf6b9c59b5u, 0xa91e9723cab96u},
         828938u,
         228482333781u,
         5e-324,
         0.0},
        {{0xd7c8e72e5a3c25dau, 0xbf1c5dd3d6f1a3f3u, 0x15b7c14a99420u},
         983214u,
         1032348863349u,
         1.5e+150,
         INFINITY},
        {{0xfd36648141b95662u, 0x474a67b946b97d54u, 0xd4a267ceb8d96u},
         280286u,
         506047413534u,
         1e+200,
         INFINITY},
        {{0x5ec3e3f9f77e7393u, 0x73663f9339d6c608u, 0x2c3ffe79873u},
         186191u,
         912071645u,
         2.472120148439307e-176,
         1e-320},
        {{0x8c13efcc214b2c3eu, 0x16c9c7ce51436963u, 0x21382877391u},
         527207u,
         937732559u,
         1.4188646448701575e-173,
         3e-316},
        {{0xe216679eaed728d5u, 0x562184e0b2b49baeu, 0x351fff0dc32u},
         218991u,
         344247023u,
         2.4181244297751865e-170,
         2.2e-308},
        {{0xa8aa2f2f7c5f5dc8u, 0x630845a854df2fe0u, 0x332629c33b8u},
         254546u,
         657877442u,
         8.442581013521849e+137,
         1e+307},
        {{0x8260a6f80c2a6c66u, 0x3607cd194fce23e5u, 0x85a8c9db07u},
         785969u,
         771988451u,
         2.881051251504205e+139,
         1.7000000000000001e+308},
        /* rows 22-27: found by a seeded search (random.seed(7), 16331 draws) for cases the
         * old long double path (S, 2 m^2 C, lsb^2, the quotient and the product each rounded
         * to 64 bits, then to double; emulated with Fraction) gets one ulp wrong */
        {{0xca554daf268489cau, 0x33aaf4b8c63e3557u, 0x167u},
         667u,
         11872734u,
         0.07326,
         6.2098256892200095e+25}, /* old: 6.20982568922001e+25 */
        {{0x2cbd232232b4999du, 0xc1b0801db7a27779u, 0x82c51u},
         625145091627u,
         154293656u,
         0.07326,
         8111506044.270802}, /* old: 8111506044.270801 */
        {{0xf7a70987325f27afu, 0x84a78c844a2a1e5u, 0x42b5d443u},
         1u,
         13302671957768u,
         0.07326,
         7.682755133178337e+31}, /* old: 7.682755133178338e+31 */
        {{0xc02fae6902f08b9eu, 0x396d741827e54140u, 0x79a18198615u},
         31981684709u,
         934092597221u,
         0.07326,
         7988668111610916.0}, /* old: 7988668111610917.0 */
        {{0xd46e6eea74cd8d85u, 0x7d3d02851ab28256u, 0x1c1defcf57u},
         1356536u,
         349876338566427442u,
         0.07326,
         1.7127500156898762e+17}, /* old: 1.7127500156898765e+17 */
        {{0x39a3d9296fd69585u, 0x2914f46c4db5363du, 0x29ecc5u},
         58249u,
         11620412141278u,
         0.07326,
         6.3635079795184e+19}, /* old: 6.363507979518401e+19 */
    };
    for (size_t i = 0; i < ARRAY_LEN(k); i++) {
        double got = avar_counts_value(k[i].s, k[i].m, k[i].cl, k[i].lsb);
        if (got != k[i].want)
            print_message("row %zu: got %.17g want %.17g\n", i + 1, got, k[i].want);
        assert_true(got == k[i].want);
    }
}

/*
 * End to end through avar_counts(): the block record of test_avar_big_closed_form at m = 2^18,
 * S = 4 8191^2 (2 m (m+1)(m+2)/3 - m^2) = 3223033614931479930863616 (82 bits), C = 2m + 1;
 * Python: float(Fraction(S) * Fraction(0.07326)**2 / (2*m*m*C)) = 240059.04727398828 and,
 * with lsb = 1, 44728491.29264553.
 */
static void test_avar_value_counts_python(void **state)
{
    (void)state;
    const size_t n = (size_t)1 << 20, mq = n / 4;
    int16_t *c = malloc(n * sizeof *c);
    struct avar_point p[1];
    uint64_t m1[1] = {mq};
    assert_non_null(c);
    for (size_t i = 0; i < n; i++)
        c[i] = (i / mq) % 2 ? -8191 : 8191;
    assert_int_equal(avar_counts(c, n, 0.07326, 0.01, AVAR_OVERLAPPING, m1, 1, p), 0);
    assert_true(p[0].avar == 240059.04727398828);
    assert_int_equal(avar_counts(c, n, 1.0, 0.01, AVAR_OVERLAPPING, m1, 1, p), 0);
    assert_true(p[0].avar == 44728491.29264553);
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_avar_nbs14_10pt_freq),
        cmocka_unit_test(test_avar_nbs14_10pt_phase),
        cmocka_unit_test(test_avar_nbs14_1000pt),
        cmocka_unit_test(test_avar_counts_oracle),
        cmocka_unit_test(test_avar_counts_short),
        cmocka_unit_test(test_avar_counts_exact_offset),
        cmocka_unit_test(test_avar_counts_block_kernel_vs_scalar),
        cmocka_unit_test(test_avar_constant_input),
        cmocka_unit_test(test_avar_missing_samples),
        cmocka_unit_test(test_avar_missing_edge_cases),
        cmocka_unit_test(test_avar_counts_vs_rate),
        cmocka_unit_test(test_avar_grids),
        cmocka_unit_test(test_avar_grid_cap),
        cmocka_unit_test(test_avar_default_m_max),
        cmocka_unit_test(test_avar_invalid_args),
        cmocka_unit_test(test_avar_sum192_carry),
        cmocka_unit_test(test_avar_big_closed_form),
        cmocka_unit_test(test_avar_value_exact_quotient),
        cmocka_unit_test(test_avar_value_ties),
        cmocka_unit_test(test_avar_value_python),
        cmocka_unit_test(test_avar_value_counts_python),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests(tests, NULL, NULL);
}

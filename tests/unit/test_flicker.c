/*
 * test_flicker.c - Kasdin's flicker generator (flicker.h): the filter, the overlap-save
 * convolution against a direct one, split invariance, and a seeded statistical test of
 * its AVAR.
 *
 * Tolerances are derived, not tuned (4 standard deviations of the estimator, as in
 * test_noise.c). Spread of the overlapping AVAR of flicker FM at cluster size m from n
 * rate samples: Greenhall & Riley (2003), the large-r asymptote for d = 2, alpha = -1,
 *   1/EDF ~ (1/r) (0.852 - 0.375/r),   r = M/S, M = n - 2m + 1 terms, S = m,
 * relative sd sqrt(2/EDF), divided by sqrt(S) for the mean over S independent records.
 *
 * The expected AVAR of a record is known exactly (no statistics): with y = sigma h * w,
 * zero history, the m-cluster difference d_j = sum_u g(u) w_{j+2m-1-u} with
 * g(u) = C(u) - 2C(u-m) + C(u-2m), C(u) = sum_{k<=u} h_k = (2u+1) h_u (the coefficients of
 * (1-z)^(-3/2)), C(<0) = 0; w_t = 0 for t < 0 cuts the sum at u = j + 2m - 1, so
 *   E AVAR(m) = sigma^2 / (2 m^2 M) sum_{j=0}^{n-2m} G(j + 2m - 1),  G(U) = sum_{u<=U} g(u)^2.
 */
#include "testutil.h"

#include "sim/flicker.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>

#define SIGMAS 4.0 /* bound in estimator standard deviations */

static gsl_rng *rng_seeded(unsigned long seed)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);

    assert_non_null(r);
    gsl_rng_set(r, seed);
    return r;
}

/* n samples of a fresh generator for a record of @record samples. */
static double *generate(double sigma, uint64_t record, unsigned long seed, size_t n)
{
    gsl_rng *r = rng_seeded(seed);
    struct flicker *f = flicker_create(sigma, record, r);
    double *y = malloc(n * sizeof *y);

    assert_non_null(f);
    assert_non_null(y);
    assert_int_equal(flicker_fill(f, y, n), 0);
    flicker_destroy(f);
    gsl_rng_free(r);
    return y;
}

/* Relative 4-sigma bound of the AVAR averaged over S records (Greenhall-Riley, above). */
static double avar_bound(size_t n, size_t m, int S)
{
    double r = (double)(n - 2 * m + 1) / (double)m, inv_edf = (0.852 - 0.375 / r) / r;

    return SIGMAS * sqrt(2.0 * inv_edf) / sqrt((double)S);
}

/* Exact expected AVAR of a record of n <= filter length samples, sigma = 1 (above). */
static double exact_avar(size_t n, size_t m)
{
    double *C = malloc(n * sizeof *C), G = 0.0, acc = 0.0;

    assert_non_null(C);
    flicker_coefs(C, n);
    for (size_t u = 0; u < n; u++)
        C[u] *= 2.0 * (double)u + 1.0;
    for (size_t u = 0; u < n; u++) {
        double g = C[u] - (u >= m ? 2.0 * C[u - m] : 0.0) + (u >= 2 * m ? C[u - 2 * m] : 0.0);

        G += g * g;
        if (u + 1 >= 2 * m)
            acc += G;
    }
    free(C);
    return acc / (2.0 * (double)m * (double)m * (double)(n - 2 * m + 1));
}

/* ---- the filter ------------------------------------------------------------------------ */

/* h_k = C(2k, k) / 4^k exactly (dyadic, 53 bits hold C(2k, k) for k <= 26). */
static void test_flicker_coefs_exact(void **state)
{
    enum { K = 26 };
    double h[K + 1];
    uint64_t c = 1; /* C(2k, k) */

    (void)state;
    flicker_coefs(h, K + 1);
    assert_true(h[0] == 1.0 && h[1] == 0.5 && h[2] == 0.375 && h[3] == 0.3125);
    assert_true(h[4] == 35.0 / 128.0);
    for (unsigned k = 0; k <= K; k++) {
        if (k > 0)
            c = c * (2u * k - 1u) * 2u / k; /* C(2k,k) = C(2k-2,k-1) 2(2k-1)/k, exact */
        assert_true(h[k] == ldexp((double)c, -2 * (int)k));
    }
    flicker_coefs(NULL, 3); /* no-op */
}

/*
 * The streamed output against the direct convolution of the same white stream (drawn
 * from an rng with the same seed): within the first block (k < L, the zero-start
 * fractional integral) and in later blocks (the filter truncated at L taps). The FFT's
 * rounding error is ~1e-16 log2(2P) of the output scale; 1e-12 of sum |h_j| is ample.
 */
static void test_flicker_matches_direct_convolution(void **state)
{
    const size_t L = 1000, n = 3500; /* P = 1024: four blocks */
    const double sigma = 0.37;
    double *y = generate(sigma, L, 99, n), *w = malloc(n * sizeof *w), h[1000], hsum = 0.0;
    gsl_rng *r = rng_seeded(99);

    (void)state;
    assert_non_null(w);
    for (size_t k = 0; k < n; k++)
        w[k] = gsl_ran_gaussian_ziggurat(r, 1.0);
    flicker_coefs(h, L);
    for (size_t j = 0; j < L; j++)
        hsum += h[j];
    for (size_t k = 0; k < n; k++) {
        double s = 0.0;

        for (size_t j = 0; j < L && j <= k; j++)
            s += h[j] * w[k - j];
        assert_abs(y[k], sigma * s, 1e-12 * sigma * hsum * 4.0);
    }
    assert_abs(y[0], sigma * w[0], 1e-15);
    gsl_rng_free(r);
    free(w);
    free(y);
}

static void test_flicker_split_invariance(void **state)
{
    const size_t n = 20011, chunk[] = {1, 2, 3, 0, 5, 7, 11, 13, 97, 1000, 4999, 8191};
    double *whole = generate(1.0, 5000, 7, n), *parts = malloc(n * sizeof *parts);
    gsl_rng *r = rng_seeded(7);
    struct flicker *f = flicker_create(1.0, 5000, r);
    size_t done = 0;

    (void)state;
    assert_non_null(f);
    assert_non_null(parts);
    assert_int_equal(flicker_block(f), 8192);
    for (size_t c = 0; done < n; c++) {
        size_t k = chunk[c % (sizeof chunk / sizeof chunk[0])];

        k = k > n - done ? n - done : k;
        assert_int_equal(flicker_fill(f, parts + done, k), 0);
        done += k;
    }
    assert_memory_equal(whole, parts, n * sizeof *whole);
    flicker_destroy(f);
    gsl_rng_free(r);
    free(whole);
    free(parts);
}

/* ---- the scale ------------------------------------------------------------------------- */

/*
 * The exact expected AVAR (no statistics), relative to the asymptote 2 ln2 / pi: m = 1 is
 * the stationary 2/pi (ratio 1/ln2, +44.3 %), m = 2..5 read high by 15.4, 8.0, 5.0, 3.4 %,
 * then within 3 % up to n/4 (the zero start costs -1.85 % there). Checked at n = 2^17.
 */
static void test_flicker_exact_avar_flat(void **state)
{
    const size_t n = (size_t)1 << 17;
    const double flat = 2.0 * log(2.0) / M_PI;
    const double low[] = {1.0 / log(2.0), 1.1542, 1.0804, 1.0500, 1.0344};

    (void)state;
    for (size_t m = 1; m <= 5; m++)
        assert_rel(exact_avar(n, m) / flat, low[m - 1], 1e-4);
    for (size_t m = 6; m <= n / 4; m = m < 64 ? m + 1 : m + m / 8)
        assert_rel(exact_avar(n, m) / flat, 1.0, 0.03);
    assert_rel(exact_avar(n, n / 4) / flat, 1.0 - 0.0185, 0.001);
}

/*
 * 16 seeds x 2^17 samples: the mean AVAR against the exact expectation at every m tested
 * (the estimator bound only), and against (0.664 B)^2 within 3 % + the bound for
 * 6 <= m <= n/128; m = 1 reads above +10 % (it is +44 %).
 */
static void test_flicker_avar_statistics(void **state)
{
    enum { SEEDS = 16, NM = 11 };
    const size_t n = (size_t)1 << 17, ms[NM] = {1, 2, 4, 6, 8, 16, 64, 128, 256, 512, 1024};
    const double B = 0.02, flat = B * B * 2.0 * log(2.0) / M_PI;
    double acc[NM] = {0};

    (void)state;
    for (int s = 0; s < SEEDS; s++) {
        double *y = generate(B, n, 300 + (unsigned long)s, n);

        for (size_t i = 0; i < NM; i++)
            acc[i] += test_avar_textbook(y, n, ms[i]) / SEEDS;
        free(y);
    }
    for (size_t i = 0; i < NM; i++) {
        double tol = avar_bound(n, ms[i], SEEDS);

        assert_rel(acc[i], B * B * exact_avar(n, ms[i]), tol);
        if (ms[i] >= 6)
            assert_rel(acc[i], flat, 0.03 + tol);
    }
    assert_true(acc[0] > 1.10 * flat);
}

/* ---- parameters ------------------------------------------------------------------------ */

static void expect_einval(double sigma, uint64_t record, gsl_rng *r)
{
    errno = 0;
    assert_null(flicker_create(sigma, record, r));
    assert_int_equal(errno, EINVAL);
}

static void test_flicker_create_rejects_and_cap(void **state)
{
    const double bad[] = {0.0, -1.0, NAN, INFINITY};
    gsl_rng *r = rng_seeded(1);
    struct flicker *f;
    double y[4];

    (void)state;
    for (size_t i = 0; i < 4; i++)
        expect_einval(bad[i], 100, r);
    expect_einval(1.0, 0, r);
    expect_einval(1.0, 100, NULL);
    f = flicker_create(1.0, 1, r); /* one tap: y = sigma w */
    assert_non_null(f);
    assert_int_equal(flicker_block(f), 1);
    assert_int_equal(flicker_fill(f, y, 4), 0);
    flicker_destroy(f);
    gsl_rng_set(r, 1);
    for (size_t i = 0; i < 4; i++) /* FFT of 2: rounding of w_{k-1} + w_k, |w| < 10 */
        assert_abs(y[i], gsl_ran_gaussian_ziggurat(r, 1.0), 1e-14);
    f = flicker_create(1.0, FLICKER_MAX_FILTER + 1, r); /* truncated at the cap */
    assert_non_null(f);
    assert_int_equal(flicker_block(f), FLICKER_MAX_FILTER);
    assert_int_equal(flicker_fill(f, y, 0), 0);
    flicker_destroy(f);
    flicker_destroy(NULL);
    assert_int_equal(flicker_block(NULL), 0);
    gsl_rng_free(r);
}

/*
 * flicker_fill() reports its status: 0 over several blocks (each one a forward and an
 * inverse GSL FFT, whose status is checked), -EINVAL for a NULL generator or output with
 * nothing written and no draw taken. (A failing FFT cannot be provoked through the API:
 * the block lengths are powers of two.)
 */
static void test_flicker_fill_status(void **state)
{
    gsl_rng *r = rng_seeded(3);
    struct flicker *f = flicker_create(1.0, 64, r);
    double y[3 * 64 + 5], z[3 * 64 + 5];

    (void)state;
    assert_non_null(f);
    assert_int_equal(flicker_block(f), 64);
    y[0] = 12345.0;
    assert_int_equal(flicker_fill(f, NULL, 4), -EINVAL);
    assert_int_equal(flicker_fill(NULL, y, 4), -EINVAL);
    assert_true(y[0] == 12345.0);
    assert_int_equal(flicker_fill(f, y, sizeof y / sizeof y[0]), 0); /* 4 blocks */
    flicker_destroy(f);
    gsl_rng_set(r, 3); /* the refused calls drew nothing: the same run again */
    f = flicker_create(1.0, 64, r);
    assert_non_null(f);
    assert_int_equal(flicker_fill(f, z, sizeof z / sizeof z[0]), 0);
    assert_memory_equal(y, z, sizeof y);
    flicker_destroy(f);
    gsl_rng_free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flicker_coefs_exact),
        cmocka_unit_test(test_flicker_matches_direct_convolution),
        cmocka_unit_test(test_flicker_split_invariance),
        cmocka_unit_test(test_flicker_exact_avar_flat),
        cmocka_unit_test(test_flicker_avar_statistics),
        cmocka_unit_test(test_flicker_create_rejects_and_cap),
        cmocka_unit_test(test_flicker_fill_status),
    };

    gsl_set_error_handler_off();
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * test_avarall.c - all-tau overlapping AVAR (analysis/avarall.c).
 *
 * Truth: avar_counts() (the exact per-tau kernel): every value must be the same double,
 * bit for bit, with the same cluster count, at every m up to n / 2 and beyond.
 */
#include "testutil.h"

#include "analysis/avarall.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

__extension__ typedef unsigned __int128 u128;

#define LSB  0.07326
#define TAU0 (1.0 / 256.0)

/* Every m from 1 to n / 2 + 2 (the last two have no cluster) against avar_counts(). */
static void check_all(const int16_t *c, size_t n)
{
    size_t nm = n / 2 + 2;
    uint64_t *m = malloc(nm * sizeof *m);
    struct avar_point *a = malloc(nm * sizeof *a), *b = malloc(nm * sizeof *b);
    assert_non_null(m);
    assert_non_null(a);
    assert_non_null(b);
    for (size_t i = 0; i < nm; i++)
        m[i] = nm - i; /* decreasing: any order */
    assert_int_equal(avarall_counts(c, n, LSB, TAU0, m, nm, a), 0);
    assert_int_equal(avar_counts(c, n, LSB, TAU0, AVAR_OVERLAPPING, m, nm, b), 0);
    for (size_t i = 0; i < nm; i++) {
        assert_int_equal(a[i].m, b[i].m);
        assert_int_equal(a[i].clusters, b[i].clusters);
        assert_true(a[i].tau_s == b[i].tau_s);
        if (isnan(b[i].avar))
            assert_true(isnan(a[i].avar));
        else
            assert_memory_equal(&a[i].avar, &b[i].avar, sizeof a[i].avar);
    }
    free(m);
    free(a);
    free(b);
}

static void test_avarall_random_lengths(void **state)
{
    (void)state;
    static const size_t len[] = {0,   1,   2,   3,    4,    5,    6,    7,   8,   9,
                                 10,  17,  63,  64,   65,   127,  128,  129, 130, 255,
                                 256, 257, 511, 1000, 1023, 1024, 1025, 4097};
    for (size_t k = 0; k < sizeof len / sizeof len[0]; k++)
        for (unsigned long seed = 1; seed <= 3; seed++) {
            int16_t *c = test_random_counts(len[k] ? len[k] : 1, 8191, seed + 100 * k);
            check_all(c, len[k]);
            free(c);
        }
}

/* A random walk of the rate (large phase, far from its mean) and small amplitudes. */
static void test_avarall_walk_and_small(void **state)
{
    (void)state;
    size_t n = 6001;
    int16_t *c = test_random_counts(n, 3, 7);
    check_all(c, n);
    int v = 0;
    for (size_t i = 0; i < n; i++) {
        v += c[i];
        v = v > 8191 ? 8191 : v < -8191 ? -8191 : v;
        c[i] = (int16_t)v;
    }
    check_all(c, n);
    free(c);
}

/* Extremes: all +8191, all -8191, alternating, a single step, all constant, all zero. */
static void test_avarall_extremes(void **state)
{
    (void)state;
    size_t n = 3001;
    int16_t *c = malloc(n * sizeof *c);
    assert_non_null(c);
    for (int pat = 0; pat < 6; pat++) {
        for (size_t i = 0; i < n; i++) {
            int16_t v[6] = {
                8191, -8191, (int16_t)(i % 2 ? 8191 : -8191), (int16_t)(i < n / 3 ? -8191 : 8191),
                1234, 0};
            c[i] = v[pat];
        }
        check_all(c, n);
        check_all(c, 7);
    }
    /* int16 beyond the device range: INT16_MAX and INT16_MIN + 1 */
    for (size_t i = 0; i < n; i++)
        c[i] = (int16_t)(i % 3 ? INT16_MAX : INT16_MIN + 1);
    check_all(c, n);
    free(c);
}

/* Lost samples: the per-tau fallback, still equal; avarall_sums() says -ENOTSUP. */
static void test_avarall_lost_fallback(void **state)
{
    (void)state;
    size_t n = 500;
    int16_t *c = test_random_counts(n, 8191, 11);
    c[123] = AVAR_MISSING;
    uint64_t s[4][3];
    assert_int_equal(avarall_sums(c, n, 4, s), -ENOTSUP);
    check_all(c, n);
    free(c);
}

/* The numerators themselves against a direct 128-bit sum, and the zeros beyond n / 2. */
static void test_avarall_sums_direct(void **state)
{
    (void)state;
    size_t n = 301;
    int16_t *c = test_random_counts(n, 8191, 5);
    uint64_t(*s)[3] = malloc(200 * sizeof *s);
    assert_non_null(s);
    assert_int_equal(avarall_sums(c, n, 200, s), 0);
    for (size_t m = 1; m <= 200; m++) {
        u128 want = 0;
        for (size_t k = 0; m <= n / 2 && k + 2 * m <= n; k++) {
            long long d = 0;
            for (size_t i = k; i < k + 2 * m; i++)
                d += i < k + m ? -c[i] : c[i];
            want += (unsigned long long)(d * d);
        }
        assert_true(s[m - 1][0] == (uint64_t)want);
        assert_true(s[m - 1][1] == (uint64_t)(want >> 64));
        assert_int_equal(s[m - 1][2], 0);
    }
    free(s);
    free(c);
}

static uint64_t powmod(uint64_t b, uint64_t e, uint64_t p)
{
    u128 r = 1, x = b % p;
    for (; e; e >>= 1, x = x * x % p)
        if (e & 1)
            r = r * x % p;
    return (uint64_t)r;
}

/* The primes: p = k 2^32 + 1 (transforms to 2^32 points), g of full order (p - 1 = 2^32 k:
 * g^((p-1)/q) != 1 for q = 2 and every prime factor q of k), and p prime (Fermat and
 * Miller-Rabin, bases 2..37: deterministic below 3.3e24). */
static void test_avarall_primes(void **state)
{
    (void)state;
    assert_null(avarall_prime(AVARALL_NPRIMES));
    for (int i = 0; i < AVARALL_NPRIMES; i++) {
        uint64_t p = avarall_prime(i)[0], g = avarall_prime(i)[1];
        assert_true(p < (1ULL << 62) && (p - 1) % (1ULL << 32) == 0);
        static const uint64_t bases[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37};
        for (size_t b = 0; b < 12; b++) {
            uint64_t x = powmod(bases[b], (p - 1) >> 32, p);
            int ok = x == 1 || x == p - 1;
            for (int r = 1; r < 32 && !ok; r++) {
                x = (uint64_t)((u128)x * x % p);
                ok = x == p - 1;
            }
            assert_true(ok);
        }
        uint64_t k = (p - 1) >> 32, f = 2;
        assert_int_not_equal(powmod(g, (p - 1) / 2, p), 1);
        for (; f * f <= k; f++)
            if (k % f == 0) {
                assert_int_not_equal(powmod(g, (p - 1) / f, p), 1);
                while (k % f == 0)
                    k /= f;
            }
        if (k > 1)
            assert_int_not_equal(powmod(g, (p - 1) / k, p), 1);
    }
}

static void test_avarall_bad_args(void **state)
{
    (void)state;
    uint64_t m[2] = {1, 0};
    struct avar_point p[2];
    int16_t c[8] = {0};
    assert_int_equal(avarall_counts(NULL, 8, LSB, TAU0, m, 1, p), -EINVAL);
    assert_int_equal(avarall_counts(c, 8, LSB, TAU0, m, 2, p), -EINVAL);
    assert_int_equal(avarall_counts(c, 8, -1.0, TAU0, m, 1, p), -EINVAL);
    assert_int_equal(avarall_counts(c, 8, LSB, NAN, m, 1, p), -EINVAL);
    assert_int_equal(avarall_sums(NULL, 8, 1, NULL), -EINVAL);
}

/* The cost model: a few taus stay per-tau, every tau of a long record goes all-tau. */
static void test_avarall_faster_model(void **state)
{
    (void)state;
    uint64_t few[3] = {1, 100, 1000}, *all = malloc(250000 * sizeof *all);
    assert_non_null(all);
    for (uint64_t i = 0; i < 250000; i++)
        all[i] = i + 1;
    assert_false(avarall_faster(1000000, few, 3));
    assert_true(avarall_faster(1000000, all, 250000));
    assert_false(avarall_faster(1000000, NULL, 0));
    free(all);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_avarall_random_lengths),
        cmocka_unit_test(test_avarall_walk_and_small),
        cmocka_unit_test(test_avarall_extremes),
        cmocka_unit_test(test_avarall_lost_fallback),
        cmocka_unit_test(test_avarall_sums_direct),
        cmocka_unit_test(test_avarall_primes),
        cmocka_unit_test(test_avarall_bad_args),
        cmocka_unit_test(test_avarall_faster_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

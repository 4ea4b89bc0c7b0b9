/*
 * check_extremes.c - the exact integer Allan variance (analysis/avar.c) at n = 2^31 counts
 * (4 GiB of int16), against closed forms and exact int128 oracles. A plain C program (no
 * cmocka, no sanitizers, release flags): `make check-extremes`.
 *
 *   build/rel/check_extremes [LOG2N]     LOG2N = 22..31, default 31 (smaller: a quick run)
 *
 * (a) A square wave of half-period p = 2^20 and amplitude a = 8191 (the 14-bit limit, so
 *     the SSE2 block kernel runs; |D| reaches 2 a p ~ 2^34, the sum of squares ~ 2^99):
 *       overlapping m = p:  with j = k mod p, D_k^2 = 4 a^2 (p - 2j)^2, k = 0 .. n - 2p, so
 *                           S = 4 a^2 [(n/p - 2) T + p^2], T = sum_{j<p} (p - 2j)^2
 *                             = p^3 - 2p^2(p - 1) + 4 p(p - 1)(2p - 1)/6     (u128 integers),
 *                           also summed by the slow loop below (the closed form checked);
 *       overlapping m = 2p, m = n/2:  whole periods in each half, AVAR exactly 0;
 *       non-overlapping m = p:  every D = +-2ap, AVAR = 2 a^2 lsb^2 exactly; m = 2p: 0.
 *     The AVAR must equal S / (2 m^2 C) rounded the way avar.h says (once; formerly long double
 * division, one multiplication by lsb^2, then double) bit for bit, and C must be exact. (b) Uniform
 * random counts in -8191..8191 (xorshift64*, fixed seed): overlapping m = 1, 2^12, 2^16, 2^20: the
 * exact sum over ALL n - 2m + 1 clusters by a slow int128 loop (two sliding window sums, a
 * formulation independent of avar.c's recurrence and SIMD kernel) must give avar_counts' value bit
 * for bit. The loop's per-cluster terms are checked too: on the strided subsample k = 0, 4096,
 * 8192, ... (m a multiple of 4096) its sum of squares must equal, as an integer, the one from angle
 * prefix sums theta_{4096 j} kept separately; and the long-double AVAR of that subsample, and the
 * expectation sigma^2 / m of white counts (sigma^2 = (16383^2 - 1)/12), must agree with avar_counts
 * within 6 standard errors (EDF 3n/(2m), the subsample's at most its cluster count; the seed is
 * fixed, so this is deterministic); overlapping m = n/2 (one cluster) and non-overlapping m = 2^12,
 * 2^16 from the prefix sums, exactly. (c) Memory: the peak RSS before and after every avar_counts()
 * call: the estimator holds nothing per sample beyond the input (asserted: the growth stays under 1
 * MiB, the code and stack pages it touches, whatever n; printed as bytes per sample). Prints each
 * check, the wall time, the peak RSS and the estimator's speed, and last check-extremes: N passed,
 * M failed Exit 0 when every check passed, 1 otherwise (2: bad argument or no memory).
 */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <time.h>

#include "analysis/avar.h"
#include "measure.h"

__extension__ typedef unsigned __int128 u128;

#define LSB    0.07326 /* deg/s per count, +-320 deg/s range */
#define AMP    8191    /* the 14-bit limit */
#define STRIDE 4096u   /* the prefix-sum subsample */
#define TAU0   (1.0 / 256.0)
#define HUGE   ((size_t)2 << 20) /* transparent huge page */

static unsigned passed, failed;
static double t_start;
static double avar_seconds;  /* time spent in avar_counts() */
static double avar_sample_m; /* samples x taus it processed */
static long rss_avar_growth; /* KiB the peak RSS grew during avar_counts() calls */

static double now(void)
{
    return measure_now_s();
}

static long peak_rss_kib(void)
{
    return measure_peak_rss_kib();
}

__attribute__((format(printf, 2, 3))) static void check(bool ok, const char *fmt, ...)
{
    va_list ap;
    printf("%s [%6.1f s] ", ok ? "ok  " : "FAIL", now() - t_start);
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    putchar('\n');
    fflush(stdout);
    if (ok)
        passed++;
    else
        failed++;
}

/* avar_counts() with its time and peak-RSS growth accounted. */
static int timed_avar(const int16_t *c, size_t n, enum avar_estimator est, const uint64_t *m,
                      size_t nm, struct avar_point *out)
{
    long before = peak_rss_kib();
    double t = now();
    int rc = avar_counts(c, n, LSB, TAU0, est, m, nm, out);
    avar_seconds += now() - t;
    for (size_t i = 0; i < nm; i++)
        avar_sample_m += (double)n;
    long after = peak_rss_kib();
    if (after - before > rss_avar_growth)
        rss_avar_growth = after - before;
    return rc;
}

/* S / (2 m^2 C) * lsb^2 rounded once, as avar.h documents (its tested conversion). */
static double rounded(u128 s, uint64_t m, uint64_t cl)
{
    const uint64_t w[3] = {(uint64_t)s, (uint64_t)(s >> 64), 0};
    return avar_counts_value(w, m, cl, LSB);
}

static u128 square(int64_t d)
{
    uint64_t u = d < 0 ? (uint64_t)0 - (uint64_t)d : (uint64_t)d;
    return (u128)u * u;
}

static double u128_ld(u128 v)
{
    return (double)(long double)v;
}

/*
 * The slow exact loop: window sums s1 = sum c[k, k+m), s2 = sum c[k+m, k+2m), slid by one
 * sample per step; D_k = s2 - s1. Every square is added to *all, the ones at k = 0 mod
 * STRIDE also to *sub (their number in *nsub). Returns the number of clusters.
 */
static uint64_t slow_sums(const int16_t *c, size_t n, size_t m, u128 *all, u128 *sub,
                          uint64_t *nsub)
{
    int64_t s1 = 0, s2 = 0;
    u128 a = 0, b = 0;
    uint64_t cl = 0, ns = 0;
    for (size_t i = 0; i < m; i++) {
        s1 += c[i];
        s2 += c[i + m];
    }
    for (size_t k = 0;; k++) {
        u128 sq = square(s2 - s1);
        a += sq;
        cl++;
        if ((k & (STRIDE - 1)) == 0) {
            b += sq;
            ns++;
        }
        if (k + 2 * m == n)
            break;
        s1 += (int64_t)c[k + m] - c[k];
        s2 += (int64_t)c[k + 2 * m] - c[k + m];
    }
    *all = a;
    *sub = b;
    *nsub = ns;
    return cl;
}

/* theta[j] = sum c[0 .. j STRIDE), j = 0 .. n / STRIDE. */
static void prefix_sums(const int16_t *c, size_t n, int64_t *theta)
{
    int64_t s = 0;
    theta[0] = 0;
    for (size_t j = 0; j < n / STRIDE; j++) {
        for (size_t i = j * STRIDE; i < (j + 1) * STRIDE; i++)
            s += c[i];
        theta[j + 1] = s;
    }
}

/* xorshift64* (Vigna), mapped to -8191..8191 by a multiply-high. */
static void fill_random(int16_t *c, size_t n, uint64_t seed)
{
    uint64_t x = seed;
    for (size_t i = 0; i < n; i++) {
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        uint64_t r = (x * UINT64_C(2685821657736338717)) >> 32;
        c[i] = (int16_t)((int64_t)((r * (2 * AMP + 1)) >> 32) - AMP);
    }
}

/* ---- (a) square wave ---- */

static void square_wave(int16_t *c, size_t n)
{
    const size_t p = (size_t)1 << 20;
    const int64_t a = AMP;
    double t = now();
    for (size_t b = 0; b < n / p; b++) {
        int16_t v = (int16_t)(b % 2 ? -a : a);
        for (size_t i = b * p; i < (b + 1) * p; i++)
            c[i] = v;
    }
    printf("(a) square wave, half-period 2^20, amplitude %d: filled in %.1f s\n", AMP, now() - t);

    u128 P = p, A2 = (u128)(a * a);
    u128 T = P * P * P - 2 * P * P * (P - 1) + 4 * (P * (P - 1) * (2 * P - 1) / 6);
    u128 S = 4 * A2 * ((u128)(n / p - 2) * T + P * P);
    uint64_t C = n - 2 * p + 1;

    const uint64_t m[] = {p, 2 * p, n / 2};
    struct avar_point o[3], q[2];
    int rc = timed_avar(c, n, AVAR_OVERLAPPING, m, 3, o);
    check(rc == 0, "avar_counts overlapping m = 2^20, 2^21, n/2: rc %d", rc);
    check(o[0].clusters == C && o[0].avar == rounded(S, p, C),
          "overlapping m = p: clusters %" PRIu64 " (want %" PRIu64 "), AVAR %.17g, closed form "
          "%.17g (S = %.6Le ~ 2^%.2f)",
          o[0].clusters, C, o[0].avar, rounded(S, p, C), (long double)S, log2(u128_ld(S)));
    check(o[1].clusters == n - 4 * p + 1 && o[1].avar == 0.0,
          "overlapping m = 2p: clusters %" PRIu64 ", AVAR %.17g (want exactly 0)", o[1].clusters,
          o[1].avar);
    check(o[2].clusters == 1 && o[2].avar == 0.0,
          "overlapping m = n/2: clusters %" PRIu64 " (want 1), AVAR %.17g (want exactly 0)",
          o[2].clusters, o[2].avar);
    rc = timed_avar(c, n, AVAR_NON_OVERLAPPING, m, 2, q);
    /* 2 a^2 lsb^2 rounded once: S = 2 a^2 * 2 m^2 C with m = 1, C = 1 */
    double want = rounded((u128)4 * (u128)(a * a), 1, 1);
    check(rc == 0 && q[0].clusters == n / p - 1 && q[0].avar == want &&
              q[0].avar == rounded((n / p - 1) * 4 * A2 * P * P, p, n / p - 1),
          "non-overlapping m = p: clusters %" PRIu64 ", AVAR %.17g, want 2 a^2 lsb^2 = %.17g",
          q[0].clusters, q[0].avar, want);
    check(q[1].clusters == n / (2 * p) - 1 && q[1].avar == 0.0,
          "non-overlapping m = 2p: clusters %" PRIu64 ", AVAR %.17g (want exactly 0)",
          q[1].clusters, q[1].avar);

    u128 all, sub;
    uint64_t nsub;
    t = now();
    uint64_t cl = slow_sums(c, n, p, &all, &sub, &nsub);
    check(cl == C && all == S, "slow int128 loop, m = p: S %s the closed form (%.1f s)",
          all == S ? "equals" : "DIFFERS FROM", now() - t);
}

/* ---- (b) random counts ---- */

/* 6 standard errors of an AVAR estimate with @edf degrees of freedom, relative. */
static double six_se(double edf)
{
    return 6.0 * sqrt(2.0 / edf);
}

static void random_overlapping(const int16_t *c, size_t n, const int64_t *theta, size_t m)
{
    struct avar_point o;
    uint64_t mm = m;
    int rc = timed_avar(c, n, AVAR_OVERLAPPING, &mm, 1, &o);
    u128 all, sub;
    uint64_t nsub;
    double t = now();
    uint64_t cl = slow_sums(c, n, m, &all, &sub, &nsub);
    double ts = now() - t;
    check(rc == 0 && o.clusters == cl && cl == n - 2 * m + 1 && o.avar == rounded(all, m, cl),
          "overlapping m = %zu: AVAR %.17g, exact int128 sum over all %" PRIu64
          " clusters (2^%.2f) rounded %.17g (slow loop %.1f s)",
          m, o.avar, cl, log2(u128_ld(all)), rounded(all, m, cl), ts);

    double var = ((double)(2 * AMP + 1) * (2 * AMP + 1) - 1.0) / 12.0 * LSB * LSB;
    double expect = var / (double)m;
    double edf = m == 1 ? 2.0 * (double)n / 3.0 : 1.5 * (double)n / (double)m;
    check(fabs(o.avar / expect - 1.0) < six_se(edf),
          "overlapping m = %zu: AVAR / (sigma^2 / m) - 1 = %+.3e (6 se: %.1e)", m,
          o.avar / expect - 1.0, six_se(edf));
    if (m % STRIDE)
        return;

    u128 pref = 0;
    long double pref_ld = 0.0L;
    uint64_t npref = 0;
    size_t jm = m / STRIDE;
    for (size_t j = 0; (j + 2 * jm) * STRIDE <= n; j++, npref++) {
        int64_t d = theta[j + 2 * jm] - 2 * theta[j + jm] + theta[j];
        pref += square(d);
        pref_ld += (long double)d * (long double)d;
    }
    check(npref == nsub && pref == sub,
          "overlapping m = %zu: the loop's %" PRIu64 " strided terms (every %uth k) sum to the "
          "prefix-sum oracle's integer %s",
          m, nsub, STRIDE, pref == sub ? "exactly" : "NOT exactly");
    double a_sub =
        (double)(pref_ld / (2.0L * (long double)m * (long double)m * (long double)npref) *
                 ((long double)LSB * (long double)LSB));
    double edf_sub = fmin((double)npref, edf);
    check(fabs(a_sub / o.avar - 1.0) < six_se(edf_sub),
          "overlapping m = %zu: long-double oracle on the strided clusters %.10g, relative %+.3e "
          "(6 se: %.1e)",
          m, a_sub, a_sub / o.avar - 1.0, six_se(edf_sub));
}

static void random_counts(int16_t *c, size_t n, int64_t *theta)
{
    double t = now();
    fill_random(c, n, UINT64_C(0x9E3779B97F4A7C15));
    prefix_sums(c, n, theta);
    printf("(b) uniform random counts in +-%d: filled and prefix-summed in %.1f s\n", AMP,
           now() - t);
    const size_t ms[] = {1, (size_t)1 << 12, (size_t)1 << 16, (size_t)1 << 20};
    for (size_t i = 0; i < sizeof ms / sizeof ms[0]; i++)
        if (2 * ms[i] <= n)
            random_overlapping(c, n, theta, ms[i]);

    /* one cluster: m = n/2 */
    struct avar_point o;
    uint64_t mh = n / 2;
    int rc = timed_avar(c, n, AVAR_OVERLAPPING, &mh, 1, &o);
    size_t J = n / STRIDE;
    int64_t d = theta[J] - 2 * theta[J / 2] + theta[0];
    check(rc == 0 && o.clusters == 1 && o.avar == rounded(square(d), mh, 1),
          "overlapping m = n/2: clusters %" PRIu64 ", AVAR %.17g, exact D = %" PRId64
          " gives %.17g",
          o.clusters, o.avar, d, rounded(square(d), mh, 1));

    /* non-overlapping from block sums of the prefix */
    const uint64_t mn[] = {(uint64_t)1 << 12, (uint64_t)1 << 16};
    struct avar_point q[2];
    rc = timed_avar(c, n, AVAR_NON_OVERLAPPING, mn, 2, q);
    for (size_t i = 0; i < 2; i++) {
        size_t jm = (size_t)mn[i] / STRIDE, nb = n / (size_t)mn[i];
        u128 s = 0;
        for (size_t b = 0; b + 1 < nb; b++) {
            int64_t b0 = theta[(b + 1) * jm] - theta[b * jm];
            int64_t b1 = theta[(b + 2) * jm] - theta[(b + 1) * jm];
            s += square(b1 - b0);
        }
        check(rc == 0 && q[i].clusters == nb - 1 && q[i].avar == rounded(s, mn[i], nb - 1),
              "non-overlapping m = %" PRIu64 ": clusters %" PRIu64 ", AVAR %.17g, exact %.17g",
              mn[i], q[i].clusters, q[i].avar, rounded(s, mn[i], nb - 1));
    }
}

int main(int argc, char **argv)
{
    unsigned log2n = 31;
    if (argc > 2 ||
        (argc == 2 && (sscanf(argv[1], "%u", &log2n) != 1 || log2n < 22 || log2n > 31))) {
        fprintf(stderr, "usage: %s [LOG2N]   (22..31, default 31)\n", argv[0]);
        return 2;
    }
    t_start = now();
    size_t n = (size_t)1 << log2n;
    printf("check-extremes: n = 2^%u counts (%.2f GiB of int16), lsb %g deg/s\n", log2n,
           (double)n * 2.0 / 1073741824.0, LSB);
    int16_t *c = malloc(n * sizeof *c);
    int64_t *theta = malloc((n / STRIDE + 1) * sizeof *theta);
    if (c) {
        /* transparent huge pages for the 4 GiB (best effort): 2 MiB faults instead of 4 KiB */
        uintptr_t lo = ((uintptr_t)c + HUGE - 1) & ~(uintptr_t)(HUGE - 1);
        uintptr_t hi = ((uintptr_t)c + n * sizeof *c) & ~(uintptr_t)(HUGE - 1);
        if (hi > lo)
            (void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
    }
    if (!c || !theta) {
        fprintf(stderr, "check_extremes: cannot allocate %zu bytes: %s\n", n * sizeof *c,
                strerror(errno));
        printf("check-extremes: 0 passed, 1 failed\n");
        free(c);
        free(theta);
        return 2;
    }

    square_wave(c, n);
    random_counts(c, n, theta);

    double bps = (double)rss_avar_growth * 1024.0 / (double)n;
    check(rss_avar_growth < 1024,
          "estimator memory: peak RSS grew by %ld KiB over the avar_counts calls (code and stack "
          "pages; under 1 MiB whatever n): %.5f bytes per sample beyond the input's 2",
          rss_avar_growth, bps);
    free(theta);
    free(c);

    double wall = now() - t_start;
    printf("avar_counts: %.2f s for %.3g sample-taus, %.3f ns per sample per tau\n", avar_seconds,
           avar_sample_m, 1e9 * avar_seconds / avar_sample_m);
    printf("wall time %.1f s, peak RSS %.1f MiB\n", wall, (double)peak_rss_kib() / 1024.0);
    printf("check-extremes: %u passed, %u failed\n", passed, failed);
    return failed ? 1 : 0;
}

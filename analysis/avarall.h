/*
 * avarall.h - the overlapping Allan variance of integer counts at EVERY cluster size
 * m = 1..m_max at once, exact, in O(n log n + m_max log^2 m_max) instead of O(n) per m.
 *
 * Algorithm. With the phase S_0 = 0, S_k = sum_{i<k} c_i (N = n + 1 points) and the
 * C = N - 2m clusters of size m, D_k = S_{k+2m} - 2 S_{k+m} + S_k and
 *   sum_{k<C} D_k^2 = [Z(N) - Z(2m)] + 4 [Z(N-m) - Z(m)] + Z(N-2m)
 *                     - 4 [A(m) - T(m)] - 4 [A(m) - H(m)] + 2 A(2m),
 * where Z(L) = sum_{j<L} S_j^2 (prefix sums), A(l) = sum_{j=0}^{N-1-l} S_j S_{j+l} (the
 * full autocorrelation, one convolution for every lag), H(m) = sum_{j<m} S_j S_{j+m} (the
 * head: the lag-m autocorrelation of the prefix S_0..S_{2m-1}) and T(m) = sum_{j=N-2m}
 * ^{N-m-1} S_j S_{j+m} (the tail: H of the reversed sequence). H for every m is a
 * triangle of products {(j, m): j < m}; it is tiled dyadically: a triangle of side b is
 * two triangles of side b/2 and one b/2 x b/2 square, and a square is one correlation
 * (a transform of b points); below side 64 the triangle is summed directly. log2(m_max)
 * levels of m_max transform points each: O(m_max log^2 m_max).
 *
 * Exactness. The counts less their rounded mean rate r (an integer) give S'_k = S_k - r k:
 * the second differences are unchanged exactly (a linear term cancels) and S' stays small.
 * Every piece is an integer below N max|S'|^2 < 2^120 (checked; else the per-tau kernel);
 * the correlations are computed by number-theoretic transforms modulo two primes
 * p = k 2^32 + 1 < 2^62 (Montgomery multiplication) and recombined by the Chinese
 * remainder theorem into signed 128-bit integers (p0 p1 > 2^123), the pieces summed in
 * 128 bits, so sum D_k^2 is the exact integer, and avar_counts_value() rounds it: every
 * value equals avar_counts() bit for bit (test_avarall).
 *
 * Cost, per prime: the autocorrelation takes 3 transforms of L >= N + 2
 * m_max points, each triangle 3 transforms of 2q points per q x q square, bt / 2q squares
 * at each of log2(bt) levels (bt >= m_max + 1 a power of two). Measured (one thread,
 * `build/rel/bench_perf --only all`, 2 shared cores at load ~20, docs/benchmarks.md):
 * 1e6 counts, every m up to n/4 (250,000 taus): 1.94 s of CPU (20.9 s wall under that
 * load), against 96 s of CPU for the per-tau kernel (extrapolated from every 1000th m):
 * 49x. Memory: about 130 bytes per sample (int64 phase, 128-bit prefix sums and
 * autocorrelation, two transform buffers of L words).
 *
 * Lost samples (AVAR_MISSING) break the identity (clusters are dropped one by one):
 * avarall_counts() then falls back to the per-tau kernel, avar_counts().
 */
#ifndef GB_AVARALL_H
#define GB_AVARALL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "analysis/avar.h"

/** Number of NTT primes (their product bounds the exact range). */
#define AVARALL_NPRIMES 2

/**
 * avarall_sums() - the exact overlapping numerators sum_k D_k^2 for m = 1..@m_max into
 * @sum[m - 1] (192-bit, @sum[.][0] the low word, as avar_counts_value() takes them); 0 for
 * m > n / 2 (no cluster).
 * Return: 0; -EINVAL (NULL with n or m_max > 0); -ENOTSUP (a lost sample); -ERANGE (the
 * record's phase too large for the exact range, N max|S'|^2 >= 2^120); -ENOMEM.
 */
int avarall_sums(const int16_t *c, size_t n, uint64_t m_max, uint64_t (*sum)[3]);

/**
 * avarall_counts() - avar_counts(c, n, lsb, tau0, AVAR_OVERLAPPING, m, nm, out), the same
 * values bit for bit, from one avarall_sums() up to the largest m; any -ENOTSUP/-ERANGE/
 * -ENOMEM from it falls back to avar_counts() itself (lost samples always do).
 * Return: 0 or -EINVAL as avar_counts().
 */
int avarall_counts(const int16_t *c, size_t n, double lsb, double tau0, const uint64_t *m,
                   size_t nm, struct avar_point *out);

/**
 * avarall_faster() - whether avarall_counts() is expected to beat the per-tau kernel for
 * these cluster sizes on n counts: a cost model, per-tau 0.51 ns per cluster against
 * 3 ns per NTT butterfly (constants measured with bench_perf --only all; their ratio
 * decides). E.g. 1e6 counts: 250,000 taus go all-tau, 128 log-spaced ones stay per-tau.
 */
bool avarall_faster(size_t n, const uint64_t *m, size_t nm);

/** avarall_prime() - the @i-th NTT prime and its generator {p, g}; NULL out of range. */
const uint64_t *avarall_prime(int i);

#endif

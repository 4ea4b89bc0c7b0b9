/*
 * avar.h - Allan variance of a rate record: overlapping and non-overlapping estimators,
 * exact for integer device counts, on log-spaced tau grids.
 *
 * Rate convention: the input is an angular RATE Omega_i sampled every tau0 (the device's
 * GYRO_OUT counts, or rate values). With the angle theta_k = tau0 * sum_{i<k} Omega_i,
 *   AVAR(tau = m tau0) = sum_k (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2 / (2 tau^2 C)
 * over the C clusters k = 0, 1, ... (overlapping) or k = 0, m, 2m, ... (non-overlapping)
 * with k + 2m <= n. In counts the second difference is the integer
 *   D_k = sum_{i=k+m}^{k+2m-1} c_i - sum_{i=k}^{k+m-1} c_i,
 * updated in O(1) per step (D_{k+1} = D_k + c_{k+2m} - 2 c_{k+m} + c_k), its square
 * accumulated exactly in 192 bits (a 128-bit sum with a 64-bit carry word), so
 *   AVAR = lsb^2 * sum D_k^2 / (2 m^2 C)
 * is the exact value (lsb^2 the exact square of the double lsb, not its rounded product)
 * rounded once to the nearest double, ties to even, for every sum below 2^192 and every m,
 * C < 2^64 and finite lsb > 0 (an exact integer division to 56 bits plus a sticky bit,
 * once per tau: avar_counts_value()). No extra memory: one pass over the data per tau.
 *
 * Lost samples are marked AVAR_MISSING in the counts; they are never interpolated: a
 * cluster whose span [k, k+2m) touches one is left out, and C counts only the clusters
 * used (the EDF follows C).
 *
 * Workload: n up to 2^40 counts (the 192-bit sum cannot overflow below that; |D| < 2^56
 * for any array that fits in memory). Overlapping, no lost sample, when every |c| <= 8191
 * (the device's 14-bit range): an exact SIMD block kernel, AVX2 when the CPU has it
 * (chosen at run time), else SSE2; about 0.3 ns per sample per tau on one core with
 * AVX2 (0.45 ns with SSE2), about 0.8 ns for wider counts; 1e7 counts on the octave grid
 * up to n/4 (22 taus) take ~0.06 s of CPU (docs/benchmarks.md, `make bench`). Non-overlapping: one
 * summing pass per tau (~0.3 ns per sample). avar_counts() is re-entrant (no state): callers may
 * spread taus over threads.
 */
#ifndef GB_AVAR_H
#define GB_AVAR_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/** A count value no 14-bit device word can take: marks a lost sample. */
#define AVAR_MISSING INT16_MIN

enum avar_estimator {
    AVAR_OVERLAPPING = 0,
    AVAR_NON_OVERLAPPING,
};

enum avar_grid_kind {
    AVAR_GRID_OCTAVE = 0, /* m = 1, 2, 4, 8, ... */
    AVAR_GRID_DECADE,     /* m = 1, 2, 4, 10, 20, 40, ... (1-2-4, as Stable32, allantools) */
    AVAR_GRID_PER_DECADE, /* k points per decade, m = round(10^(i/k)), duplicates dropped */
    AVAR_GRID_ALL,        /* every m */
};

/** One point of an Allan-variance curve. */
struct avar_point {
    uint64_t m;        /* cluster size, samples */
    double tau_s;      /* m * tau0, s */
    uint64_t clusters; /* second differences used (C above) */
    double avar;       /* (unit of the input rate)^2, e.g. (deg/s)^2; NaN when clusters == 0 */
};

/**
 * avar_default_m_max() - the default largest cluster size for n samples:
 * floor(n / 4) for overlapping (Stable32's stop ratio), floor(n / 2) for non-overlapping
 * (at least one cluster). 0 when n < 4 (overlapping) or n < 2 (non-overlapping).
 */
uint64_t avar_default_m_max(uint64_t n, enum avar_estimator est);

/**
 * avar_grid() - cluster sizes of a grid, increasing, 1 <= m <= m_max.
 * @per_decade: points per decade for AVAR_GRID_PER_DECADE (1..1000), else ignored.
 * @m: output array of @cap entries (may be NULL when @cap is 0).
 * Return: the number of grid points (may exceed @cap: then only @cap were written, and
 * the caller can allocate and call again). 0 for m_max == 0 or a bad @per_decade.
 */
size_t avar_grid(enum avar_grid_kind kind, unsigned per_decade, uint64_t m_max, uint64_t *m,
                 size_t cap);

/**
 * avar_counts() - Allan variance of integer counts at the given cluster sizes.
 * @c: n counts (any int16 value except AVAR_MISSING is a sample; AVAR_MISSING is lost).
 * @lsb: value of one count in the output rate unit (e.g. 0.07326 deg/s).
 * @tau0: sample period, s (> 0).
 * @m, @nm: cluster sizes (each >= 1; any order).
 * @out: @nm points, caller-owned; a point with no usable cluster gets clusters 0, avar NaN.
 * Return: 0, or -EINVAL (NULL pointers with n > 0, tau0 or lsb not finite and > 0, an m of 0).
 */
int avar_counts(const int16_t *c, size_t n, double lsb, double tau0, enum avar_estimator est,
                const uint64_t *m, size_t nm, struct avar_point *out);

/**
 * avar_rate() - Allan variance of real-valued rate samples (NaN marks a lost sample; so
 * does +-Inf, which would otherwise poison every later running sum).
 * Second differences from compensated (Neumaier) running sums in long double; the sum of
 * squares is compensated too. tau0 only sets tau_s (it cancels in the AVAR of a rate).
 * Same conventions and returns as avar_counts(), without @lsb.
 */
int avar_rate(const double *y, size_t n, double tau0, enum avar_estimator est, const uint64_t *m,
              size_t nm, struct avar_point *out);

/**
 * avar_phase() - Allan variance of phase (angle) samples x_0..x_{n-1} taken every tau0:
 * second differences x_{k+2m} - 2x_{k+m} + x_k directly (n phase points = n - 1 rates),
 * AVAR = sum z^2 / (2 m^2 tau0^2 C); k = 0, 1, .. (overlapping) or 0, m, .. with
 * k + 2m <= n - 1, so m <= (n - 1) / 2. A non-finite phase point is lost: the clusters
 * using it are skipped. For reference data given as phase (NIST SP 1065). Same returns
 * as avar_rate().
 */
int avar_phase(const double *x, size_t n, double tau0, enum avar_estimator est, const uint64_t *m,
               size_t nm, struct avar_point *out);

/**
 * avar_sum_squares() - the exact sum of squares of @n signed 64-bit integers (any value,
 * INT64_MIN included) as a 192-bit unsigned integer, @w[0] the low word, @w[2] the high
 * one. It is the accumulator avar_counts() uses for sum D_k^2 (a 128-bit sum and a 64-bit
 * carry word), exposed so that the carry past 2^128 can be tested directly.
 * @d may be NULL when @n is 0; nothing is written when @w is NULL.
 */
void avar_sum_squares(const int64_t *d, size_t n, uint64_t w[3]);

/**
 * avar_counts_value() - the conversion avar_counts() applies to each sum: the exact real
 * value S lsb^2 / (2 m^2 C), with S = @s[0] + 2^64 @s[1] + 2^128 @s[2] (any value below
 * 2^192) and lsb^2 the exact square of the double @lsb, rounded once to the nearest double
 * (ties to even; subnormal results rounded the same way; +Inf only when the rounded value
 * reaches 2^1024, which needs lsb > 2^416, about 1e125). 0 exactly when S = 0; NaN when
 * @m or @clusters is 0 or @lsb is not finite and > 0. Exposed so that sums no test record
 * can reach (beyond 2^128) can be checked directly.
 */
double avar_counts_value(const uint64_t s[3], uint64_t m, uint64_t clusters, double lsb);

#endif

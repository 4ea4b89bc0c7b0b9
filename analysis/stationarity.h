/*
 * stationarity.h - the stationarity checks of the seed paper (Istomin & Khatsko, ADIS16250
 * measurements) for one gyro record: zero offset (mean) with a confidence interval, linear
 * trend (least-squares slope, a rate-ramp estimate) with its interval, a moving-average
 * curve, and two-sample Kolmogorov-Smirnov tests between consecutive segments.
 *
 * Input: int16 device counts, AVAR_MISSING (avar.h) for a lost sample; lost samples are
 * excluded everywhere, never interpolated. Sample i is taken at t_i = i * tau0 (s).
 * Units: rate deg/s (counts * lsb), slope deg/s^2, time s.
 *
 * Mean: the exact integer sum (int64) of the valid counts, divided once. Slope: ordinary
 * least squares of rate on time, in double with the time centred on the valid samples'
 * mean time (no cancellation between large sums).
 *
 * Intervals (mean and slope) - a noise-model ("AVAR-fitted sandwich") method, not sigma/sqrt(n)
 * and not batch means:
 *   The samples are autocorrelated when the bias wanders, so sigma/sqrt(n) is too narrow.
 *   For white rate noise and for rate random walk alike, Var(mean over T) = AVAR(tau = T)
 *   (white: N^2/T both; random walk: ~K^2 T/3 both): the mean's uncertainty is the Allan
 *   variance at the full record length, which no record of length T measures (its largest
 *   tau is T/2, one cluster), and AVAR(T/2) alone is off by 2x either way (2x high for
 *   white, 2x low for a walk). Batch means (the spread of B segment means) do not rescue
 *   it: for a random walk E[s_b^2 / B] = K^2 T / (6 B) while Var(mean) = K^2 T / 3, 2B times
 *   too small (a 16-batch interval is ~5.7 times too narrow).
 *   So the record's overlapping AVAR (exact from the counts, octave grid m = 1 .. n/4) is
 *   fitted with N (white) and K (random walk) by fit_nnls(), i.e. extrapolated from T/4 to
 *   T along the two power laws, and the variances of the two linear estimators follow
 *   exactly from that covariance model, for the actual pattern of lost samples:
 *     estimator  sum_i w_i y_i over valid i (mean: w_i = 1/n_v; slope: (t_i - tbar)/Sxx),
 *     Var = (N^2 / tau0) sum_i w_i^2 + K^2 tau0 sum_{j=0}^{n-1} (sum_{valid i >= j} w_i)^2
 *   (the walk b_i = sum_{j<=i} K sqrt(tau0) g_j is referred to the rate just before the
 *   first sample, the simulator's convention: the mean's target is the bias there, the
 *   walk's expectation). Interval: estimate -+ z_{(1+confidence)/2} * se.
 *   A ramp is signal, not noise: its AVAR R^2 tau^2 / 2 would be read as a walk and widen
 *   both intervals without bound (a strong ramp would never look significant). So N + K + R
 *   is fitted too; when R > 0 lowers the fit's chi2 by >= chi2_0.99(1) = 6.63 the ramp is
 *   significant (.noise_ramp), and N and K are refitted to the AVAR of the least-squares
 *   residuals instead (exactly invariant to any added linear trend). Without a significant
 *   ramp the raw AVAR is kept: detrending would also remove the walk's own drift, the very
 *   part of the walk that moves the mean (K^2 ~25 % low at T = 18 crossover times).
 *   Flicker (B) is represented by whatever N/K mix fits it (its mean has no finite
 *   variance); quantization and the count rounding go into N.
 *   Measured 95 % coverage, mean / slope (1000 seeds, n = 4096, tau0 = 1/256 s, LSB
 *   0.07326 deg/s, N = 0.05 deg/sqrt(s); tests/unit/test_stationarity.c runs 200 of them):
 *     white noise                                  97.2 % / 97.6 %  (the fitted K >= 0)
 *     + walk K = 0.1 deg/s/sqrt(s) (quick scene)    93.8 % / 97.5 %  (sigma/sqrt(n): 7 %,
 *                                                                    16 batch means: 24 %)
 *     + walk K = 0.3 / K = 1                       95.2 / 96.9 %, 94.6 / 96.1 %
 *     white + ramp R = 1 or 10 deg/s^2             97.4 % / 95.7 %  (trend-invariant)
 *     walk K = 0.1 + ramp R = 1                    86 % / 84 %  (a walk's drift and a ramp
 *                                                  are not separable in one record)
 *   Limitation: between "no walk" and "walk identified" (crossover sqrt(3) N/K from ~T/8 to
 *   a few T, here K = 0.01 .. 0.03) the walk dominates Var(mean) while the AVAR barely
 *   shows it: the mean's interval covers only ~78 %. No single-record method avoids that
 *   without widening every white-noise interval several times (the walk's possible share
 *   would have to be bounded from the few longest-tau clusters).
 *
 * Segments and the KS test: the index range [0, n) is cut into S contiguous segments of
 * equal length (segment s covers [floor(s n / S), floor((s+1) n / S))). For each pair of
 * consecutive segments the two-sample Kolmogorov-Smirnov statistic D = max |F1 - F2| of the
 * valid counts (ties handled exactly: the empirical CDFs are compared after each distinct
 * value) and its asymptotic p-value Q_KS(lambda), lambda = (sqrt(ne) + 0.12 + 0.11/sqrt(ne)) D,
 * ne = n1 n2 / (n1 + n2) (Stephens' small-sample correction). The record is flagged
 * non-stationary when some pair has p < alpha / (S - 1): a Bonferroni correction, so the
 * probability of flagging a stationary record of independent samples is at most alpha
 * over all S - 1 pairs.
 * Limitations: the KS distribution assumes independent samples with a continuous
 * distribution. Discrete counts have ties, which make the test conservative (true level
 * below alpha). Autocorrelated records violate independence: a random walk (rate random
 * walk, K) IS non-stationary in the mean and is flagged - that is the point of the check
 * - but so is a stationary process correlated over many samples: flicker (B) at long
 * tau, and the SENS_AVG filter, whose correlated neighbours shrink the effective sample
 * size (white noise through M = 2 was flagged in 43 % of the records at n = 4096). Set
 * .ks_stride = 2^(M+1) for a filtered record: its every 2^(M+1)-th samples are independent
 * for white input (measured, 400 seeds: 0 % flagged at M = 2, 0.75 % at M = 4).
 *
 * Moving average: a decimated curve of at most STATIONARITY_CURVE_MAX points; point k is
 * the mean of the valid samples in the window [s_k, s_k + w) with the starts s_k spread
 * evenly over 0 .. n - w, reported at the window's centre time (s_k + (w - 1)/2) tau0.
 */
#ifndef GB_STATIONARITY_H
#define GB_STATIONARITY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "analysis/avar.h"

#define STATIONARITY_MAX_SEGMENTS 64   /* segments per record, 2 .. 64 */
#define STATIONARITY_CURVE_MAX    1000 /* moving-average points */
#define STATIONARITY_REASON_LEN   128  /* reason string, NUL included */

#define STATIONARITY_DEFAULT_SEGMENTS   4
#define STATIONARITY_DEFAULT_CONFIDENCE 0.95
#define STATIONARITY_DEFAULT_ALPHA      0.01

/** Options; a zero field takes its default (a NULL pointer: all defaults). */
struct stationarity_options {
    unsigned segments; /* S, 2 .. STATIONARITY_MAX_SEGMENTS; 0 -> 4 */
    size_t window;     /* moving-average window, samples, 1 .. n; 0 -> max(1, n / 100) */
    double confidence; /* two-sided interval probability in (0, 1); 0 -> 0.95 */
    double alpha;      /* family-wise significance of the flag in (0, 1); 0 -> 0.01,
                          each of the S - 1 pairs is tested at alpha / (S - 1) */
    size_t ks_stride;  /* the KS tests use every ks_stride-th sample of a segment (the rest
                          of the analysis uses all); 0 -> 1. Samples this far apart must be
                          nearly independent: 2^(M+1) with the SENS_AVG filter M (its two
                          cascaded 2^M boxcars correlate 2^(M+1) - 1 neighbours) */
};

/** One segment. */
struct stationarity_segment {
    size_t start;    /* first sample index */
    size_t len;      /* samples in the segment, lost ones included */
    size_t valid;    /* samples used */
    double mean_dps; /* mean of the valid samples, deg/s */
};

/** One consecutive segment pair (s, s + 1). */
struct stationarity_pair {
    double d; /* KS statistic D in [0, 1] */
    double p; /* asymptotic p-value Q_KS(lambda) in [0, 1] */
};

/** Result; caller-owned, about 20 KB. */
struct stationarity_result {
    size_t n_valid, n_missing;
    /* the options actually used */
    unsigned segments;
    size_t window;
    double confidence, alpha, alpha_pair; /* alpha_pair = alpha / (segments - 1) */
    size_t ks_stride;

    double mean_dps;                 /* zero offset, deg/s */
    double mean_se_dps;              /* its standard error, deg/s */
    double mean_lo_dps, mean_hi_dps; /* interval, deg/s */

    double slope_dps2;                   /* least-squares trend, deg/s^2 */
    double slope_se_dps2;                /* its standard error, deg/s^2 */
    double slope_lo_dps2, slope_hi_dps2; /* interval, deg/s^2 */
    double intercept_dps;                /* fitted rate at t = 0, deg/s */

    /* the noise model behind both intervals (fit_nnls on the record's AVAR) */
    double noise_n;  /* white rate noise N, deg/sqrt(s) */
    double noise_k;  /* rate random walk K, deg/s/sqrt(s) */
    bool noise_ramp; /* a significant ramp: N and K came from the detrended record */
    double noise_r;  /* the N + K + R fit's R when noise_ramp, deg/s^2 (else 0) */

    struct stationarity_segment seg[STATIONARITY_MAX_SEGMENTS];
    struct stationarity_pair pair[STATIONARITY_MAX_SEGMENTS - 1]; /* segments - 1 used */

    size_t curve_len;                         /* moving-average points, 1 .. 1000 */
    double curve_t_s[STATIONARITY_CURVE_MAX]; /* window centre time, s */
    double curve_dps[STATIONARITY_CURVE_MAX]; /* window mean, deg/s; NaN: no valid sample */

    bool stationary;
    char reason[STATIONARITY_REASON_LEN]; /* e.g. "segment 2 vs 3: KS p = 1e-09 < 0.00333"
                                             (segments numbered from 1) */
};

/**
 * stationarity_analyze() - the stationarity checks of one record (see the file comment).
 * @c: @n counts, AVAR_MISSING for a lost sample. @lsb: deg/s per count (> 0, finite).
 * @tau0: sample period, s (> 0, finite). @opt: options, NULL for the defaults.
 * @res: caller-owned; zeroed first, and all zero again on any error.
 * Work: O(n log n) (the AVAR on the octave grid), a few passes otherwise.
 * Return: 0; -EINVAL (NULL @c or @res, lsb or tau0 not finite and > 0, an option out of
 * range, window > n); -EDOM (fewer than 2 valid samples in some segment - n < 2 S
 * included - or among a segment's every ks_stride-th samples); -ENOMEM (scratch: two
 * 65536-entry histograms, n doubles for the detrended curve, the fit's blocks).
 */
int stationarity_analyze(const int16_t *c, size_t n, double lsb, double tau0,
                         const struct stationarity_options *opt, struct stationarity_result *res);

/**
 * stationarity_ks_q() - the Kolmogorov distribution's tail,
 * Q_KS(lambda) = 2 sum_{k>=1} (-1)^(k-1) exp(-2 k^2 lambda^2): 1 for lambda <= 0, ->0 as
 * lambda grows (Q(0.5) = 0.9639, Q(1) = 0.2700, Q(1.36) = 0.0494, Q(2) = 0.000671).
 * For lambda < 1.18 the equivalent theta-function form
 * 1 - sqrt(2 pi)/lambda sum_{k>=1} exp(-(2k-1)^2 pi^2 / (8 lambda^2)), which converges fast
 * where the alternating series does not. NaN for NaN.
 */
double stationarity_ks_q(double lambda);

/**
 * stationarity_ks_pvalue() - the asymptotic two-sample p-value of a KS statistic @d for
 * sample sizes @n1, @n2: Q_KS((sqrt(ne) + 0.12 + 0.11/sqrt(ne)) d), ne = n1 n2/(n1 + n2).
 * NaN when n1 or n2 is 0 or d is not in [0, 1].
 */
double stationarity_ks_pvalue(double d, size_t n1, size_t n2);

#endif

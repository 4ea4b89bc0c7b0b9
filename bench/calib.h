/*
 * calib.h - calibration of the coefficient intervals: do the 95 % intervals of many
 * seeded runs hold the effective truth 95 % of the time, and is the estimator unbiased?
 * From the tradeoff summary of the base setting (tradeoff.h), per gyro and term.
 *
 * Acceptance, from the binomial distribution of the number of covering runs X ~ Bin(n,
 * p) with p = the nominal confidence 0.95 (independent runs: every run has its own seed):
 *   k_min(n, alpha) the largest k with P(X < k) < alpha: a count below it is evidence at
 *                   level alpha that the coverage is below nominal (n = 50, alpha = 0.001:
 *                   k_min = 42, i.e. at least 42/50 = 84 %: P(X < 42) = 0.00076);
 *   k_max(n, alpha) the smallest k with P(X > k) < alpha: above it, evidence that the
 *                   intervals are too wide (n = 50: k_max = 50, as P(X = 50) = 0.077:
 *                   over-coverage cannot be shown with 50 runs; n = 200: 200 as well).
 * Bias: the mean relative error (estimate - effective) / effective over the runs, its
 * standard error sd / sqrt(n); |bias| > z SE (z = 3.29: two-sided 0.1 %) fails.
 * The range the table prints beside the coverage is the central binomial 95 % range of X
 * at p = 0.95 (where 95 % of honest n-run experiments land) and the Clopper-Pearson 95 %
 * interval of the measured coverage.
 */
#ifndef GB_CALIB_H
#define GB_CALIB_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "bench/tradeoff.h"

#define CALIB_P     0.95  /* the nominal coverage */
#define CALIB_ALPHA 0.001 /* false-alarm level of the checks */
#define CALIB_Z     3.29  /* two-sided normal quantile at CALIB_ALPHA */

/** calib_k_min() - as above; 0 when even k = 1 fails P(X < 1) < alpha. */
unsigned calib_k_min(unsigned n, double p, double alpha);

/** calib_k_max() - as above; n when no count is too high to be chance. */
unsigned calib_k_max(unsigned n, double p, double alpha);

/**
 * calib_range() - the central binomial range [*lo, *hi] of X ~ Bin(n, p) holding at least
 * @conf of the probability: lo the largest k with P(X < k) <= (1 - conf)/2, hi the
 * smallest with P(X > hi) <= (1 - conf)/2.
 */
void calib_range(unsigned n, double p, double conf, unsigned *lo, unsigned *hi);

/** calib_clopper_pearson() - the exact @conf interval of a proportion x/n. */
void calib_clopper_pearson(unsigned x, unsigned n, double conf, double *lo, double *hi);

/**
 * calib_check() - whether @s passes: covered >= k_min(runs, CALIB_ALPHA), covered <=
 * k_max, and |bias_rel| <= CALIB_Z se_rel.
 */
bool calib_check(const struct tradeoff_stat *s);

/**
 * calib_table() - the table of @n stats to @f: per gyro and term the coverage with its
 * binomial ranges, the bias and its SE, and the checks; and whether the target
 * (coverage 93..97 %, |bias| <= 1 SE) is met, said separately (it is not a test: an
 * honest 200-run experiment misses 93..97 % about one time in five).
 * Return: the number of stats failing calib_check().
 */
size_t calib_table(FILE *f, const struct tradeoff_stat *st, size_t n);

#endif

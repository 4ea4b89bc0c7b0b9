/*
 * ramp.h - the sawtooth of a rounded rate ramp: the part of a counts record's Allan
 * variance that the rounding of a slow linear input adds, computed from the record.
 *
 * A ramp r_i = c + a i (counts; a = R tau0 / lsb per sample) rounded to counts is a
 * staircase: ramp plus the rounding error e_i = round(r_i) - r_i, a deterministic
 * sawtooth of period 1/a samples, not white noise. Its AVAR is not R^2 tau^2 / 2: for
 * 2 tau below the period P = lsb / R the staircase's AVAR is lsb R tau / 3 (one step of
 * lsb at a uniform place in the two clusters), a K-shaped line with K_saw^2 = lsb R
 * (R = 0.01 deg/s^2 at LSB 0.07326: K_saw = 0.027, what --fit auto fitted as K; at tau = kP
 * the excess is 0). White noise of sd s LSB beyond the rounding dithers the sawtooth
 * away: the mean of round(r + s g) is r + e_s(r), harmonic k of the sawtooth damped by
 * exp(-2 pi^2 k^2 s^2) (0.03 at s = 0.3 for k = 1).
 *
 * ramp_fit() recognises such a record: the least-squares line through its counts, and
 * the residual about it. A record is a rounded ramp when the residual's variance is at
 * most 1/12 + var(first differences) LSB^2: the rounding error of a ramp (1/12) plus white
 * scatter (a white sd s adds s^2 to the residual and 2 s^2 to the differences), not a
 * random walk or flicker (their residual about a line grows with the record, their
 * differences do not). The dither: s^2 = min(var_res - 1/12, (var_diff - a(1 - a)) / 2)
 * (0 if negative; the residual alone is noisy by ~1/12 per period of the sawtooth).
 * ramp_excess() gives the expected AVAR of the staircase minus that of the ramp, exactly
 * on the record's estimator, grid and gaps: the AVAR of the dithered mean c + a i +
 * e_s(c + a i) (deg/s, NaN where the record lost a sample) minus the AVAR of c + a i.
 * Valid without SENS_AVG filter, host reads or re-quantization (the caller's to check).
 */
#ifndef GB_RAMP_H
#define GB_RAMP_H

#include <stddef.h>
#include <stdint.h>

#include "analysis/avar.h"

/** A record's line and scatter (counts per sample, counts, LSB). */
struct ramp_line {
    double slope;  /* counts per sample */
    double icpt;   /* counts at sample 0 */
    double dither; /* white sd beyond the rounding, LSB */
    int rounded;   /* the record is a rounded ramp (above) with 0 < |slope| < 1/2 */
};

/**
 * ramp_fit() - the line through the @n counts @c (AVAR_MISSING skipped) and whether they
 * are a rounded ramp (above). Return: 0; -EINVAL (NULL, fewer than 3 samples).
 */
int ramp_fit(const int16_t *c, size_t n, struct ramp_line *out);

/**
 * ramp_excess() - the sawtooth's AVAR @S (nm values, (deg/s)^2) of the line @l on the
 * grid @m, for n samples of LSB @lsb and tau0 @tau0, estimator @est, lost where
 * @pattern is AVAR_MISSING (NULL: none). @work: caller's n doubles. All 0 when
 * !l->rounded. Return: 0; -EINVAL; -ENOMEM; the errors of avar_rate().
 */
int ramp_excess(const struct ramp_line *l, const int16_t *pattern, size_t n, double lsb,
                double tau0, enum avar_estimator est, const uint64_t *m, size_t nm, double *work,
                double *S);

#endif

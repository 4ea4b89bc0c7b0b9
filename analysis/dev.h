/*
 * dev.h - the frequency-stability deviations of NIST SP 1065 (Stable32's set): ADEV, OADEV,
 * MDEV, TDEV, HDEV, OHDEV, TOTDEV and Theo1, from integer counts (exact), rate samples or
 * phase samples. Pure: no I/O, no state; re-entrant.
 *
 * Vocabulary. A gyro rate record is "frequency" data y_i (one value per tau0); its angle
 * is "phase", x_k = tau0 sum_{i<k} y_i (n rate samples make N = n + 1 phase points).
 * Every estimator below is a sum of squared differences of the phase:
 *   ADEV   (non-overlapping) second differences x_{k+2m} - 2x_{k+m} + x_k, k = 0, m, 2m, ..
 *   OADEV  the same at every k;             AVAR  = sum z^2 / (2 tau^2 C)
 *   MDEV   z averaged over m consecutive k; MVAR  = sum (sum_j z_j)^2 / (2 m^2 tau^2 C)
 *   TDEV   TVAR = tau^2 MVAR / 3 (the time deviation; an ANGLE variance, see units)
 *   HDEV   (non-overlapping) third differences x_{k+3m} - 3x_{k+2m} + 3x_{k+m} - x_k
 *   OHDEV  the same at every k;             HVAR  = sum w^2 / (6 tau^2 C)
 *   TOTDEV OADEV's second differences at every centre 1 .. N-2 of the phase extended by
 *          reflection at both ends (x*_{-j} = 2x_0 - x_j, x*_{N-1+j} = 2x_{N-1} - x_{N-1-j});
 *          TOTVAR = sum z^2 / (2 tau^2 (N - 2)); no drift removal (SP 1065 eq. 25)
 *   THEO1  Howe's Theo1 without bias correction, m even, tau = 0.75 m tau0 (SP 1065 eq. 30):
 *          sum_{i<N-m} sum_{d<m/2} [x_i - x_{i+m/2-d} + x_{i+m} - x_{i+m/2+d}]^2 / (m/2 - d)
 *          divided by 0.75 (N - m) (m tau0)^2
 * with tau = m tau0 (Theo1: 0.75 m tau0) and C the number of terms (struct dev_point.terms).
 * Stable32's "n" column is terms (PHASE.DAT, tests/data/expected_values.csv).
 *
 * Units. dev_point.var is in (rate unit)^2 for every kind except TDEV, whose var is in
 * (rate unit * s)^2: (deg/s)^2 -> deg^2 for a gyro, and for fractional frequency (a
 * dimensionless rate) s^2, Stable32's TDEV in seconds. The deviation is sqrt(var).
 *
 * Lost samples (AVAR_MISSING in counts; NaN or +-Inf in rates and phases) are never
 * interpolated. ADEV, OADEV, MDEV, TDEV, HDEV and OHDEV skip every term whose span touches
 * one (terms counts only the terms used; a point with none gets terms 0, var NaN). TOTDEV
 * (the reflection needs both ends and every centre) and Theo1 (every term spans m samples
 * at several lags) have no skipping rule that keeps their meaning: -EDOM.
 */
#ifndef GB_DEV_H
#define GB_DEV_H

#include <stddef.h>
#include <stdint.h>

/* The deviations. New kinds are appended before DEV_KINDS; the values never change. */
enum dev_kind {
    DEV_ADEV = 0,
    DEV_OADEV,
    DEV_MDEV,
    DEV_TDEV,
    DEV_HDEV,
    DEV_OHDEV,
    DEV_TOTDEV,
    DEV_THEO1,
    DEV_KINDS
};

/** One point of a deviation table. */
struct dev_point {
    uint64_t m;     /* averaging factor (samples) */
    double tau_s;   /* dev_tau_factor(kind) * m * tau0, s */
    uint64_t terms; /* squared terms in the sum (C above); 0 when m is out of range */
    double var;     /* the variance (units above); NaN when terms == 0 */
};

/** dev_name() - "adev", "oadev", "mdev", "tdev", "hdev", "ohdev", "totdev", "theo1"; NULL
 * for a value outside the enum. */
const char *dev_name(enum dev_kind kind);

/** dev_from_name() - the kind named @name (as dev_name(), case-insensitive), or -1. */
int dev_from_name(const char *name);

/**
 * dev_m_max() - the estimator's largest averaging factor for @n RATE samples (N = n + 1
 * phase points): the largest m with at least one term. ADEV, OADEV: n / 2; MDEV, TDEV:
 * (n + 1) / 3; HDEV, OHDEV: n / 3; TOTDEV: n / 2 (tau up to half the record, SP 1065);
 * THEO1: the largest even m <= n (m >= 2).
 * 0 when no m has a term (or an invalid kind). For phase input pass n_phase - 1.
 */
uint64_t dev_m_max(enum dev_kind kind, uint64_t n);

/**
 * dev_m_stop() - Stable32's default last averaging factor for @n rate samples (the end of
 * its octave/decade/all runs): n / 4 for ADEV, OADEV, MDEV, TDEV, HDEV, OHDEV; n / 2 for
 * TOTDEV; for THEO1 the largest even m <= n (its tau reaches 0.75 of the record). Never
 * above dev_m_max(). 0 for an invalid kind or too short a record.
 */
uint64_t dev_m_stop(enum dev_kind kind, uint64_t n);

/** dev_tau_factor() - tau / (m tau0): 0.75 for THEO1, 1 for the others (0 if invalid). */
double dev_tau_factor(enum dev_kind kind);

/**
 * dev_counts() - a deviation of integer counts, exact.
 * @c: n counts; AVAR_MISSING (analysis/avar.h) marks a lost sample.
 * @lsb: value of one count in the rate unit (finite, > 0). @tau0: sample period, s (> 0).
 * @m, @nm: averaging factors (each >= 1, any order); an m above dev_m_max(), or an odd m
 * for THEO1, gives a point with terms 0 and var NaN (not an error).
 * @out: @nm points, caller-owned.
 * The differences of the phase of integer counts are integers, their squares are summed
 * exactly (192 bits); the result is the exact rational value rounded once to the nearest
 * double for ADEV, OADEV, MDEV, HDEV, OHDEV, TOTDEV, and for TDEV when lsb * tau0 is exact
 * in double (else MVAR correctly rounded times tau^2/3: within 2 ulp). THEO1: the integer
 * sum of each lag d is exact; the sum over d of S_d / (m/2 - d) is formed in long double
 * (relative error below 2^-60 before the final rounding).
 * Return: 0; -EINVAL (NULL pointers with n > 0 or nm > 0, an m of 0, lsb or tau0 not
 * finite and > 0, a kind outside the enum); -EDOM (TOTDEV or THEO1 with a lost sample);
 * -ERANGE (MDEV/TDEV with m > 2^23, where the inner sum could leave 64 bits).
 */
int dev_counts(enum dev_kind kind, const int16_t *c, size_t n, double lsb, double tau0,
               const uint64_t *m, size_t nm, struct dev_point *out);

/**
 * dev_rate() - a deviation of real-valued rate samples @y (n of them; NaN/Inf lost).
 * The phase is accumulated with compensated (Neumaier) sums in long double; the
 * differences and the sum of squares are formed in long double, the sum compensated.
 * Error bound and workspace: see the implementation notes in docs/analysis.md
 * ("Deviations"); tau0 only sets tau_s except for TDEV. Same arguments and returns as
 * dev_counts() without @lsb, plus -ENOMEM (a workspace of 16 bytes per sample).
 */
int dev_rate(enum dev_kind kind, const double *y, size_t n, double tau0, const uint64_t *m,
             size_t nm, struct dev_point *out);

/**
 * dev_phase() - a deviation of phase samples @x (n_phase of them, in rate unit * s, e.g.
 * s for time-error data, deg for an angle; NaN/Inf lost), every tau0. The same estimators
 * on the n_phase - 1 rates the phase implies (dev_m_max(kind, n_phase - 1)). Same returns
 * as dev_rate().
 */
int dev_phase(enum dev_kind kind, const double *x, size_t n_phase, double tau0, const uint64_t *m,
              size_t nm, struct dev_point *out);

#endif

/*
 * slope.h - the IEEE Std 952-1997 (Annex C) slope-line estimates of the noise coefficients,
 * the graphical method of the MATLAB allanvar example "Noise Analysis of an IMU", kept for
 * comparison with the NNLS fit (fit.h).
 *
 * On the Allan DEVIATION curve adev = sqrt(avar) in log-log, each term is a straight line:
 *   term  slope  line                    read at tau_ref   coefficient
 *   Q     -1     sqrt(3) Q / tau         sqrt(3) s         adev line at sqrt(3) s
 *   N     -1/2   N / sqrt(tau)           1 s               adev line at 1 s
 *   B      0     B sqrt(2 ln2 / pi)      (any)             adev at the point / 0.66428
 *   K     +1/2   K sqrt(tau / 3)         3 s               adev line at 3 s
 *   R     +1     R tau / sqrt(2)         sqrt(2) s         adev line at sqrt(2) s
 * For a term with target slope s: the local slope of ln adev against ln tau is taken at
 * every usable point (below), the point i whose slope is closest to s is chosen (the
 * first, i.e. smallest tau, on a tie), the line of slope s is laid through that point,
 * b = ln adev_i - s ln tau_i, and the coefficient is exp(s ln tau_ref + b) (divided by
 * sqrt(2 ln2/pi) for B). This is the MATLAB example's rule (there in log10 with forward
 * differences: the index of min |gradient - s|, b = log10(adev) - s log10(tau) there,
 * 10^(s log10(tau_ref) + b)); only the local slope differs: here central differences
 * (ln adev_{i+1} - ln adev_{i-1}) / (ln tau_{i+1} - ln tau_{i-1}) on interior points,
 * one-sided differences at the two ends.
 *
 * What it measures: the line goes through a measured point, so the estimate is whatever
 * the WHOLE curve is at that tau, read as if one term made all of it. Where terms overlap
 * (B between N and K, K near the N/K crossover on a short record) it reads high, never
 * low (on a noiseless curve), and its scatter is that of one or two points. For context
 * only (not a test here): on a 100 Hz, 5.8 h record with N, B and K known, the slope
 * method is reported to give N 1.002 +- 0.003, B 1.40 +- 0.22 and K 1.11 +- 0.32 times
 * the truth, where the fit gives the coefficients jointly.
 * Exactness on noiseless single-term curves: N, B, R and Q exact (their discrete AVARs are
 * the pure power laws); K reads sqrt(1 + 1/(2 m^2)) high at the chosen point (the
 * sampled random walk's (2m^2 + 1) tau0/(6m), model.h; its slope approaches +1/2 from
 * below, so the chosen point is the curve's longest tau), below 1e-6 once m > 500.
 */
#ifndef GB_SLOPE_H
#define GB_SLOPE_H

#include <stddef.h>

#include "analysis/avar.h"
#include "core/terms.h"

/** Half-width of the slope window: a term is found when some local slope is within it. */
#define SLOPE_WINDOW 0.25

/**
 * slope_estimate() - the slope-line estimate of each term of @mask.
 * @pts, @n: the Allan-variance curve (any order). Usable points: clusters > 0, tau_s
 *   finite and > 0, avar finite and > 0 (a zero AVAR has no logarithm); the rest are
 *   skipped. Points are sorted by tau; of several with the same tau the first in that
 *   order (the smallest avar) is kept.
 * @mask: terms to estimate (TERM_BIT mask, at least one term, only the five of TERM_IEEE:
 *   G and V have no slope line).
 * @coef: out, TERM_COUNT coefficients in terms.h units (N deg/sqrt(s), K deg/s/sqrt(s),
 *   B deg/s, R deg/s^2, Q deg, for avar in (deg/s)^2). A term outside @mask, or not
 *   found, gets 0.
 * @found: out (may be NULL), the terms of @mask for which a point with a local slope
 *   within +-SLOPE_WINDOW of the target exists; the others get coefficient 0.
 * Nothing is written on error.
 * Return: 0; -EINVAL (NULL @pts with @n > 0, NULL @coef, bad @mask); -EDOM fewer than 3
 * usable points of distinct tau; -ENOMEM.
 */
int slope_estimate(const struct avar_point *pts, size_t n, unsigned mask, double coef[TERM_COUNT],
                   unsigned *found);

#endif

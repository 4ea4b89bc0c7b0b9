/*
 * edf.h - equivalent degrees of freedom of Allan-variance estimates and their chi-square
 * confidence intervals.
 *
 * EDF by Greenhall & Riley, "Uncertainty of stability variances based on finite
 * differences" (PTTI 2003), the algorithm Stable32 uses: d = 2 (AVAR), F = m
 * (unmodified), S = m (overlapping) or 1 (non-overlapping), N phase points;
 * L = m/F + m d, M = 1 + floor(S (N - L) / m), J = min(M, (d + 1) S); the exact BasicSum
 * for J <= 100, otherwise the asymptotic forms.
 *
 * Noise type alpha in the frequency-stability convention, rate = "frequency":
 *   +2 white angle (Q), +1 flicker angle, 0 white rate (N), -1 flicker rate (B),
 *   -2 random-walk rate (K).
 */
#ifndef GB_EDF_H
#define GB_EDF_H

#include <stdint.h>

#include "analysis/avar.h"

/**
 * edf_avar() - EDF of an Allan variance at cluster size @m from @n_phase phase points
 * (= rate samples + 1) for noise type @alpha (-2..2).
 * White FM (alpha 0) gives 782.03 at m = 1 from 1001 points (Stable32's value); at m = 1
 * the overlapping and non-overlapping estimators coincide, and G&R give about 0.78 (N - 2),
 * not N - 2 (F = m models the phase as averaged over tau0). The EDF falls with m for
 * alpha <= 0 (non-overlapping: in steps, constant where M is), but where r = M/S crosses
 * 3 (the switch between the paper's approximations) it steps up by 0.03 % for alpha = -2
 * and ~2 % for alpha = 1; for alpha = 2 with the overlapping estimator it genuinely rises
 * near m = 0.3 N.
 * Return: the EDF (> 0), or NaN for alpha out of range, m == 0, n_phase < 2m + 1, or an
 * invalid @est.
 */
double edf_avar(int alpha, uint64_t m, uint64_t n_phase, enum avar_estimator est);

/**
 * edf_interval() - chi-square interval of a variance: with probability @confidence the
 * true variance lies in [edf * avar / chi2_{(1+c)/2}(edf), edf * avar / chi2_{(1-c)/2}(edf)]
 * (NIST SP 1065 eq. 45). Bounds are on the VARIANCE; take square roots for deviations.
 * Stable32's "0.683" is the 1-sigma probability erf(1/sqrt 2) = 0.6826894921370859.
 * For very small EDF (below ~0.3) the interval is legitimately huge and need not contain
 * @avar; @hi is +inf when the lower quantile underflows (EDF below ~0.02).
 * Return: 0, or -EINVAL (avar < 0 or not finite, edf <= 0 or not finite, confidence not in
 * (0,1), @lo or @hi NULL); nothing is written on error.
 */
int edf_interval(double avar, double edf, double confidence, double *lo, double *hi);

#endif

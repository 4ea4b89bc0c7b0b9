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

#include <stdbool.h>
#include <stdint.h>

#include "analysis/avar.h"
#include "analysis/dev.h"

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
 * edf_greenhall() - Greenhall & Riley's EDF for any of their variances: difference order
 * @d (1 first difference, 2 Allan, 3 Hadamard), @modified (F = 1: MVAR, TVAR; else
 * F = m), @overlapping (S = m; else S = 1), cluster size @m, @n_phase phase points
 * (= rate samples + 1), noise @alpha (2 .. 2 - 2d + 1: -2 for d = 2, -4 for d = 3).
 * L = m/F + d m, M = 1 + floor(S (N - L) / m), J = min(M, (d + 1) S); the exact BasicSum
 * for J <= 100, else the paper's tables 1 (modified), 2 and 3 (unmodified; 3 for alpha 1,
 * b0 + b1 ln m), or the BasicSum at J = M = 100 with m' = 100/r where r = M/S <= d + 1.
 * Unmodified alpha = 2 (sampled white phase): 1/edf = (1/M) sum_{|k| < min(ceil r, d+1)}
 * (1 - |k|/r) rho_k^2, rho_k = C(2d, d-k)/C(2d, d), the paper's (1/M)(a0 - a1/r) for
 * ceil r > d. edf_avar() is the d = 2, unmodified case (bit-identical).
 * Return: the EDF (> 0), or NaN for d outside 1..3, alpha outside its range, m == 0, or
 * n_phase < L + 1.
 */
double edf_greenhall(int alpha, int d, bool modified, bool overlapping, uint64_t m,
                     uint64_t n_phase);

/**
 * edf_totdev() - EDF of the total variance (TOTDEV) at cluster size @m from @n_phase
 * phase points: NIST SP 1065 Table 7, b (T/tau) - c with T/tau = (n_phase - 1)/m and
 * (b, c) = (1.50, 0) white FM, (1.17, 0.22) flicker FM, (0.93, 0.36) random-walk FM. For
 * white and flicker PM (no entry in the table) SP 1065 Table 5's simple forms (as
 * allantools): (N + 1)(N - 2m) / (2 (N - m)) and exp(sqrt(ln((N-1)/(2m)) ln((2m+1)(N-1)/4))).
 * Return: the EDF (> 0), or NaN for alpha outside -2..2, m == 0, n_phase < 2m + 1, or a
 * formula that gives no positive value there.
 */
double edf_totdev(int alpha, uint64_t m, uint64_t n_phase);

/**
 * edf_theo1() - EDF of Theo1 at averaging factor @m (even, >= 2; Theo1's tau is
 * 0.75 m tau0) from @n_phase phase points: NIST SP 1065's empirical formulas per noise
 * with r = 0.75 m (Theo1's tau over tau0), N = n_phase:
 *   white PM   0.86 (N+1)(N - 4r/3) / (N - r) * r / (r + 1.14)
 *   flicker PM (4.798 N^2 - 6.374 r N + 12.387 r) / (sqrt(r + 36.6) (N - r)) * r / (r + 0.3)
 *   white FM   ((4.1 N + 0.8)/r - (3.1 N + 6.5)/N) * r^1.5 / (r^1.5 + 5.2)
 *   flicker FM (2 N^2 - 1.3 N r - 3.5 r) / (N r) * r^3 / (r^3 + 2.3)
 *   RW FM      (4.4N - 2)/(2.9 r) * ((4.4N-1)^2 - 8.6 r (4.4N-1) + 11.4 r^2) / (4.4N - 3)^2
 * These are checked against no published Theo1 interval (tests/data has Theo1 values
 * without bounds); the RW FM form turns negative for r above ~0.63 N.
 * Return: the EDF (> 0), or NaN for alpha outside -2..2, m odd or < 2, n_phase < m + 1,
 * or where the formula gives no positive value.
 */
double edf_theo1(int alpha, uint64_t m, uint64_t n_phase);

/**
 * edf_dev() - the EDF of deviation @k at cluster size @m from @n_phase phase points (=
 * rate samples + 1) for noise @alpha, Stable32's choice per deviation: ADEV, OADEV:
 * edf_greenhall(d 2, unmodified, non-overlapping / overlapping) = edf_avar(); MDEV, TDEV:
 * d 2, modified, overlapping; HDEV, OHDEV: d 3, unmodified (alpha down to -4); TOTDEV:
 * edf_totdev(); THEO1: edf_theo1() (m the Theo1 averaging factor). Variances and their
 * deviations share the EDF. Return: the EDF, or NaN for an unknown @k or what the
 * function behind it refuses.
 */
double edf_dev(enum dev_kind k, int alpha, uint64_t m, uint64_t n_phase);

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

/*
 * fit.h - the noise coefficients from an Allan-variance curve by weighted non-negative
 * least squares on the exact discrete basis (model.h).
 *
 * Minimises sum_i w_i^2 (avar_i - sum_t x_t basis_t(m_i))^2 over x_t >= 0, x_t = coef_t^2,
 * for the terms in the mask only. Weights: w_i = sqrt(edf_i / 2) / model_avar_i, the
 * inverse standard deviation of the estimate (Var[avar] = 2 avar^2 / edf); the model AVAR
 * comes from the previous iterate (iteratively reweighted; the first pass uses the data).
 * The design matrix is scaled: rows by w_i, columns to unit norm, so coefficients from
 * 1e-12 to 1e3 in one fit neither underflow nor lose digits. NNLS by Lawson-Hanson active
 * sets, the passive subproblem by QR (GSL).
 *
 * Bias. The fixed point of the reweighting is the score equation of a gamma (scaled
 * chi-square) likelihood, sum_i (edf_i / 2) (avar_i - model_i) basis_t(m_i) / model_i^2
 * = 0, which is unbiased: the squared coefficients x_t come out unbiased. The first
 * pass alone (weights from the data, correlated with it) is not: K^2 -22 %, B^2 -28 % on
 * short records (tests/unit/test_fit.c (i)), and the passes after it remove that. The
 * coefficient sqrt(x_t) is then low by Jensen, E[sqrt(x)] = sqrt(x) (1 - v / 8 + ...),
 * v = Var(x_hat) / x^2, i.e. about -(sd/coef)^2 / 2: quick.ini's K (sd 10 %) -0.6 %,
 * calib-b.ini's B (sd 12 %) -0.7 %, K at sd 19 % -1.9 % (the "K and B lean 1-2 % low" of
 * issue 12; measured, docs/analysis.md). Kept on purpose: a mean-unbiased coefficient
 * would make its square, the fitted curve, high by v / 4; the intervals (bootstrap.h,
 * on the log scale) do not depend on this bias. With few EDF the x_t >= 0 bound also
 * raises the mean of x_t (long-haul.ini, 24 h: R^2 +25 % +- 11 %, 31 % of fits R = 0).
 * The same bound on a nuisance term biases the terms it trades with: the device floor's
 * N_q (and B_q) of a K- or B-only scene is near 0 against its own noise, NNLS sets it to
 * 0 in 40-80 % of the fits, its mean rises and K^2 or B^2 falls. Such terms are free
 * (fit_options.free_mask: any sign, always passive; coef 0 when negative). Measured (400
 * seeds, 256 Hz, +-320 deg/s, octave grid, fit only; hypothesis (a) refuted first: 4 and
 * 50 passes agree to 1e-5, the loop converges), bias of c^2 bounded -> free:
 *   K1-120s -1.06 % (-6.9 SE) -> -0.16 % (-0.8)   K5-30s  -1.30 % (-6.4) -> -0.10 % (-0.2)
 *   K1-480s -0.47 % (-6.1)    -> +0.03 % (+0.2)   K5-480s -0.26 % (-4.6) -> +0.02 % (+0.2)
 *   B1-30s  -1.08 % (-8.0)    -> -0.00 % (-0.0)   B1-120s -0.76 % (-9.9) -> -0.33 % (-3.3)
 * (K's sd rises 0.031 -> 0.040, 0.040 -> 0.079: the bound traded bias for variance; with
 * the exact staircase floor below, analyze.c fits K alone: sd 0.012, 0.021.) What stays
 * is the B generator's ripple (sim/noise.h: one AR(1) per decade, E[avar] / model 0.986
 * at m = 8, 1.015 at 16, 0.977 at 64; model.h leaves it unmodelled on purpose): without
 * rounding, B alone -0.06 % (-2.7 SE), with a free N (absent) -0.25 % (-5.1 SE) at B0.1-480s,
 * -0.33 % at B1-120s, and the same with fixed oracle weights from the truth, so neither the
 * reweighting nor the EDF: the fitted N takes the ripple's short-tau part. Inherent to the
 * simulator's flicker, not the fit.
 *
 * The staircase (fit_options.round_lsb). Rounding a Gaussian input x to counts adds the
 * error e = round(x) - x = sum_j (-1)^(j+1) (lsb / (pi j)) sin(2 pi j x / lsb). When x's
 * phase (x mod lsb) is uniform and its increments Gaussian with variance D(l) over l
 * samples, e is uncorrelated with x's increments and E e_i e_(i+l) = sum_j (lsb^2 /
 * (2 pi^2 j^2)) exp(-2 pi^2 j^2 D(l) / lsb^2), l >= 1 (lsb^2 / 12 at l = 0). For a rate
 * random walk D(l) = l K^2 tau0: a sum of AR(1) processes, phi_j = exp(-2 pi^2 j^2 K^2
 * tau0 / lsb^2), exactly. Dithered (K sqrt(tau0) >> lsb) it is Sheppard's white
 * lsb^2 / 12; at K = 0.1 deg/s/sqrt(s), 256 Hz, 0.07326 deg/s (0.085 LSB per sample)
 * phi_1 = 0.87: the flicker-like staircase that analyze.h's floor terms N_q and B_q only
 * approximated (K^2 +1.7 % +- 0.18 %, 400 seeds at 480 s, the map's K0.1-480s). Measured
 * (the fit-only runs of docs/calibration-map.md, 100 seeds, 480 s): E[avar] /
 * (K^2 basis + this floor) = 0.997 .. 1.002 at m = 1 .. 128 (+-0.2 %), against 5.9 at m = 1
 * without it.
 *
 * G and V. V's frequency is known (opt->shape.vib_hz): V is one more column (A^2). G is
 * linear in sigma^2 only for a given Tc: with opt->shape.gm_tc_s = 0 the fit profiles Tc,
 * i.e. minimises the chi2 of the fit at fixed Tc over u = ln Tc, first on a grid of
 * FIT_TC_PER_DECADE points per decade from tau_lo / FIT_TC_MARGIN to tau_hi FIT_TC_MARGIN
 * (tau_lo, tau_hi: the smallest and largest tau of the usable points), then by golden
 * section between the grid neighbours of the best point (to 1e-6 in u). At a grid edge there is
 * no refinement. Tc is identifiable only inside [tau_lo, tau_hi] (fit_result.gm_tc_inside):
 * beyond, G is a random walk (Tc >> tau: only G^2/Tc shows) or white (Tc << tau: only
 * G^2 Tc shows) on the whole curve.
 */
#ifndef GB_FIT_H
#define GB_FIT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "analysis/avar.h"
#include "analysis/model.h"
#include "core/terms.h"

/** Fit options. */
struct fit_options {
    unsigned mask;      /* terms to fit (TERM_BIT mask), at least one */
    uint64_t n_samples; /* record length in samples, for the EDF (phase points = n + 1);
                           0 or too small: the least length the cluster counts imply */
    enum avar_estimator est;
    uint64_t m_min;    /* points with m < m_min are left out (e.g. filter span); 0 = none */
    unsigned filter_m; /* the record went through the SENS_AVG filter M (0..7): the basis
                          is model_basis_filtered(); m_min must then be at least
                          model_filter_m_min(M) (smaller points are left out) */
    const struct model_decim *decim; /* a record of host reads (model.h): the basis is
                                        model_basis_decim() (N in the read-rate convention)
                                        and only m_min applies; G and V keep
                                        model_basis_filtered_sh() at the read tau0 (exact
                                        for integer r); NULL: one entry per internal sample */
    unsigned free_mask;      /* terms of mask whose x_t = coef_t^2 may come out negative (the device
                                floor's nuisance terms, "Bias" above); coef_t is then 0 */
    double round_lsb;        /* > 0: the record is a Gaussian input of K alone rounded to counts of
                                this LSB; the model adds the rounding's exact AVAR
                                (fit_rounding_avar()) at the previous pass's K (first pass:
                                Sheppard's white lsb^2 tau0 / 12), "The staircase" above */
    unsigned iterations;     /* reweighting passes after the first solve (0 -> 4); stops
                                early once no x_t moves by more than 1e-12 relative */
    struct term_shape shape; /* V: vib_hz, required (> 0) with V in the mask; G: gm_tc_s > 0
                                fixes Tc, 0 profiles it (above) */
};

#define FIT_ROUND_PASSES  12 /* reweighting passes with round_lsb (the floor moves with K) */
#define FIT_TC_PER_DECADE 8
#define FIT_TC_MARGIN     10.0

/** Fit result. */
struct fit_result {
    double coef[TERM_COUNT]; /* fitted coefficients (terms.h units), 0 for terms not fitted */
    double xsq[TERM_COUNT];  /* the fitted x_t = coef_t^2, negative only for free_mask terms */
    unsigned active;         /* terms that came out > 0 */
    size_t points_used;
    double chi2;       /* sum of squared weighted residuals, with the weights of the last pass
                          (~1 per point when the model fits; points are correlated, so it is not
                          a chi-square variate) */
    double gm_tc_s;    /* G fitted: its Tc, s (fixed or profiled); else 0 */
    bool gm_tc_inside; /* G fitted: tau_lo <= Tc <= tau_hi of the usable points */
};

/**
 * fit_nnls() - fit the terms of @opt->mask to @n points of @pts.
 *
 * Usable points: m >= 1, m >= m_min, clusters > 0, avar finite and >= 0 (any order); the
 * rest are skipped. A point with avar exactly 0 (quantised data below one LSB) has no
 * first-pass weight: it is left out of the first solve and weighted by the model from
 * the second pass on (it still counts in points_used).
 * Passes: the first with alpha 0 and model = data, then @opt->iterations reweightings with
 * the model's dominant alpha (model_alpha()) and AVAR. Each NNLS solve is capped at
 * 3 p + 10 Lawson-Hanson steps (p = terms); at the cap (rounding-induced cycling, not
 * seen in practice) the current feasible iterate is used as it is (best effort).
 * @res (when not NULL) is zeroed first; on error it stays zero.
 * Return: 0; -EINVAL bad arguments (NULL, empty mask or bits beyond TERM_ALL, tau0 not
 * finite or <= 0, unknown estimator, V without a frequency, a negative or non-finite
 * gm_tc_s); -EDOM fewer usable points, or fewer usable points
 * with avar > 0, than terms; -ERANGE all usable points have avar == 0 (a constant input),
 * or the weighted basis overflows; -ENOMEM.
 * Allocation: two blocks sized to the usable points per fit (a profile of Tc makes
 * about 10 (decades + 2) + 30 fits), nothing from GSL.
 */
int fit_nnls(const struct avar_point *pts, size_t n, double tau0, const struct fit_options *opt,
             struct fit_result *res);

/**
 * fit_rounding_avar() - the exact AVAR at cluster size @m of the error of rounding to
 * @lsb a rate random walk of coefficient @k (deg/s/sqrt(s); step variance k^2 tau0) with
 * a uniform phase ("The staircase" above): sum_j (lsb^2 / (2 pi^2 j^2)) G(m; Tc_j), G the
 * unit AR(1) basis (model.h), Tc_j = lsb^2 / (2 pi^2 j^2 k^2); the terms whose phi_j is
 * below FIT_ROUND_PHI_MIN and the tail beyond j = FIT_ROUND_TERMS as white (variance summed).
 * @k = 0: Sheppard's white lsb^2 / (12 m). NaN for bad arguments.
 */
double fit_rounding_avar(double lsb, double k, uint64_t m, double tau0);

#define FIT_ROUND_TERMS   256
#define FIT_ROUND_PHI_MIN 1e-4

#endif

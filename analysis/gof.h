/*
 * gof.h - goodness of fit of a fitted noise model to its Allan-variance curve, with the
 * reference distribution measured by the parametric bootstrap's own replicas.
 *
 * The statistic. chi2 = sum_i (edf_i / 2) (avar_i - model_i)^2 / model_i^2 over the
 * points the fit uses (fit.h: m >= 1, m >= m_min and the filter's span, clusters > 0,
 * avar finite and >= 0), model_i the fitted model's AVAR at m_i on the fit's own basis
 * (filtered, decimated, G's Tc, V's frequency) and edf_i the Greenhall-Riley EDF of the
 * model's dominant noise type there (edf.h): each residual in units of the estimate's
 * standard deviation at the model (Var[avar] = 2 avar^2 / edf). This is the fit's
 * criterion evaluated at its solution with weights from the solution itself (fit.c's
 * chi2 uses the previous pass's), computed the same way for the record and for every
 * replica, so it depends only on the coefficients and the curve, for NNLS and slope
 * fits alike. A point where the model is 0 (a term the fit left at 0 alone covers it)
 * is left out. dof = points used - parameters (the terms fitted, and G's Tc).
 *
 * Its reference. The AVAR points of one record overlap and are correlated, and the EDF is
 * an approximation, so chi2 is not a chi-square variate with dof degrees of freedom
 * (correct quick-scene records, 146 gyro-records: chi2/dof 0.13 / 0.53 / 1.35 at the 5 /
 * 50 / 95 % points, where chi2(11)/11 has 0.42 / 0.94 / 1.79): the chi-square table is
 * not used. The reference is the bootstrap's: each replica, simulated from the
 * fitted model and estimated the original way, gives its own chi2_b (bootstrap.h,
 * bootstrap_setup.rep_chi2); the p-value is the Monte-Carlo one
 *   p = (1 + #{b : chi2_b >= chi2}) / (R + 1)
 * exact (P(p <= a) <= a) when the record is exchangeable with the replicas, i.e. when
 * the fitted model describes it. Its floor is 1 / (R + 1): a level a needs R >= 1/a - 1.
 *
 * The largest deviation: over the points used, the model's deviation sqrt(model_i)
 * against the data's sqrt(avar_i) in units of the point's own band half-width (the
 * curve's error bar, analyze.h ANALYZE_CURVE_CONFIDENCE): (sqrt(model) - adev) /
 * (hi - adev) when the model lies above the data, (sqrt(model) - adev) / (adev - lo)
 * below; signed, the largest in magnitude, and its tau.
 */
#ifndef GB_GOF_H
#define GB_GOF_H

#include <stdbool.h>
#include <stddef.h>

#include "analysis/avar.h"
#include "analysis/fit.h"
#include "core/terms.h"

/* p-value at or below which a gyro's model misfits (analysis.md: why 0.01) */
#define GOF_MISFIT_LEVEL 0.01

/** One fit's goodness of fit (gof_evaluate()); NaN where not known. */
struct gof_result {
    bool has;           /* computed (a fit with at least one point where the model > 0) */
    double chi2;        /* the statistic above */
    size_t points;      /* points used */
    unsigned params;    /* terms fitted (+ 1 for G's Tc) */
    double chi2_dof;    /* chi2 / (points - params); NaN when dof <= 0 */
    double p;           /* Monte-Carlo p-value against the replicas; NaN without them */
    size_t replicas;    /* R: replicas whose chi2 is known */
    double worst;       /* signed largest deviation in band half-widths (above) */
    double worst_tau_s; /* its tau, s */
    bool testable;      /* 1 / (R + 1) <= the level: the replicas can show a misfit */
    bool by_chi2;       /* testable and p <= the level */
    bool outside;       /* (set by the caller) an estimate lies outside its own interval */
    bool misfit;        /* by_chi2 or outside: the model does not describe the record */
};

/**
 * gof_chi2() - the statistic of @coef (terms.h units, the terms of @fo->mask; @gm_tc_s:
 * G's Tc, s, when G is in the mask) against @n points @pts with the fit options @fo
 * (mask, estimator, m_min, filter, decim, n_samples, V's frequency), sample period @tau0.
 * @used (may be NULL): the points counted.
 * Return: chi2 >= 0; NaN for bad arguments or no point with a model > 0.
 */
double gof_chi2(const struct avar_point *pts, size_t n, double tau0, const struct fit_options *fo,
                const double coef[TERM_COUNT], double gm_tc_s, size_t *used);

/**
 * gof_model_avar() - the model's AVAR ((deg/s)^2) at cluster size @m on the fit's basis
 * (as gof_chi2()).
 */
double gof_model_avar(const struct fit_options *fo, const double coef[TERM_COUNT], double gm_tc_s,
                      uint64_t m, double tau0);

/**
 * gof_pvalue() - (1 + #{rep[b] >= obs}) / (R + 1) over the @r finite entries of @rep
 * (non-finite ones are not counted in R); @r_used (may be NULL) gets R.
 * Return: the p-value; NaN when @obs is not finite or R = 0.
 */
double gof_pvalue(double obs, const double *rep, size_t r, size_t *r_used);

/**
 * gof_worst() - the signed largest deviation of the model from the data (above) over the
 * points used (as gof_chi2()) with finite band bounds @dev_lo, @dev_hi (deg/s, one per
 * point). @tau_s gets its tau.
 * Return: the deviation in band half-widths; NaN when no point qualifies.
 */
double gof_worst(const struct avar_point *pts, const double *dev_lo, const double *dev_hi, size_t n,
                 double tau0, const struct fit_options *fo, const double coef[TERM_COUNT],
                 double gm_tc_s, double *tau_s);

/**
 * gof_evaluate() - everything above for one fit into @out: chi2, points, params (the
 * terms of @fo->mask, and Tc when G is fitted with @fo->shape.gm_tc_s 0), chi2/dof,
 * the p-value against @r replica statistics @rep (may be NULL), the largest deviation
 * (with @dev_lo, @dev_hi; may be NULL: NaN), and misfit = by_chi2 = testable and
 * p <= @level.
 * Return: 0; -EINVAL bad arguments; -EDOM no point with a model > 0 (out->has false).
 */
int gof_evaluate(const struct avar_point *pts, const double *dev_lo, const double *dev_hi, size_t n,
                 double tau0, const struct fit_options *fo, const double coef[TERM_COUNT],
                 double gm_tc_s, const double *rep, size_t r, double level, struct gof_result *out);

#endif

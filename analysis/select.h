/*
 * select.h - which noise terms an Allan-variance curve supports: stepwise selection by a
 * chi-square difference test on the weighted NNLS fit (fit.h), for `--fit auto`.
 *
 * Statistic: chi2(S) = fit_result.chi2 of fit_nnls() on the term set S, the sum of the
 * squared residuals weighted by w_i = sqrt(edf_i / 2) / model_i (1/sd of each AVAR point
 * under the chi-square model of the estimate, EDF from edf.h). Removing one term from a
 * model that fits raises chi2 by about a chi-square variate with 1 degree of freedom
 * when the term is truly absent, so a term is significant when
 *   dchi2 >= L = chi2_{1-alpha}(1)      (alpha = 0.01: L = 6.6349)
 * Caveats, all making the nominal alpha approximate: the AVAR points of one record are
 * correlated (overlapping clusters, shared samples across taus), which the statistic
 * ignores; each fit is iteratively reweighted with its own model, so the two chi2 of a
 * difference are taken with slightly different weights (a dchi2 may even come out < 0:
 * not significant); the EDF model is chi-square, skewed at the long taus where the EDF is
 * a few; and an absent term sits on the NNLS boundary (x_t = 0 about half the time, then
 * dchi2 = 0), which alone would make its false-keep rate about alpha/2.
 * Measured (the curves of tests/unit/test_select.c: 4.55 h at 256 Hz, octave grid to n/4,
 * independent chi-square scatter with the Greenhall-Riley EDF, 2000 seeds, alpha 0.01):
 * an absent term is kept in 0.15 % to 4.4 % of the records (R and B the most often), not
 * 0.5 %: the last points have EDF 2..13 and their upward chi-square tail is heavier than
 * the Gaussian weighting assumes; with a 16 times longer record (EDF >= 36 everywhere) it
 * is 0.25 % to 1.35 %. Treat a long-tau term (R, K) kept by a few points with caution.
 *
 * Algorithm (S: current set, C: the candidates, base->mask; each "fit" is fit_nnls() with
 * *base but mask S; a share is max_i c_t^2 basis_t(m_i) / avar_i over the fit's usable
 * points with avar_i > 0, i.e. the term's largest fraction of the MEASURED AVAR):
 *   S = C; fit S.
 *   repeat, taking the first rule that applies:
 *   1. free drop: a term of S the NNLS set to 0 is dropped (all such at once; chi2 does
 *      not change), unless that would empty S;
 *   2. negligible: if |S| > 1 and some term's share is below SELECT_MIN_SHARE (1 %) at
 *      every tau, the one with the smallest share is dropped, whatever its dchi2 (a floor
 *      of practical significance: at short tau the EDF is so large that 0.1 % is
 *      "significant");
 *   3. backward: if |S| > 1, fit S - {t} for each t in S; the t with the smallest
 *      dchi2 = chi2(S - {t}) - chi2(S) is dropped if dchi2 < L;
 *   4. forward: for each t in C - S, fit S + {t}; among those where t comes out > 0 with
 *      a share >= 1 % and S + {t} has never been the current set, the t with the largest
 *      dchi2 = chi2(S) - chi2(S + {t}) is added back if dchi2 >= L (a term dropped while
 *      a correlated one was still in the model may become significant later);
 *   5. otherwise stop: S is the selection and its fit the result.
 *   A set once current is never re-entered by rule 4 and rules 1-3 only shrink S, so it
 *   ends after fewer than 2^p additions for p candidates (at most 2 p fits per step).
 */
#ifndef GB_SELECT_H
#define GB_SELECT_H

#include <stddef.h>

#include "analysis/avar.h"
#include "analysis/fit.h"
#include "core/terms.h"

/** A kept term must carry at least this fraction of the measured AVAR at some tau. */
#define SELECT_MIN_SHARE 0.01

/**
 * select_terms() - choose the terms of @base->mask that the curve supports (above).
 * @pts, @n, @tau0: the curve and sample period (s), as for fit_nnls().
 * @base: fit options; its mask is the candidate set (e.g. TERM_ALL), the rest is used for
 *   every fit unchanged.
 * @alpha: nominal significance level of each test, in (0, 1) (0.01 recommended).
 * @mask_out: out, the selected terms (non-empty, a subset of @base->mask).
 * @res: out (may be NULL), the fit of the selected terms (coefficients in terms.h units).
 * Nothing is written on error (@res zeroed).
 * Return: 0; -EINVAL (NULL @base or @mask_out, @alpha not in (0, 1), an empty mask or
 * bits beyond TERM_ALL, and whatever else fit_nnls() refuses); the errors of the first fit_nnls()
 * on the full candidate set
 * (-EDOM fewer usable points than candidates, -ERANGE, -ENOMEM); -ENOMEM later.
 */
int select_terms(const struct avar_point *pts, size_t n, double tau0,
                 const struct fit_options *base, double alpha, unsigned *mask_out,
                 struct fit_result *res);

#endif

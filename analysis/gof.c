/*
 * gof.c - goodness of fit of the AVAR model, referred to the bootstrap replicas (gof.h).
 */
#include "analysis/gof.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "analysis/edf.h"
#include "analysis/model.h"

/* The smallest m the fit uses: its m_min, and the filtered basis's (as fit.c). */
static uint64_t used_m_min(const struct fit_options *fo)
{
    uint64_t f = fo->filter_m && !fo->decim ? model_filter_m_min(fo->filter_m) : 0;
    return fo->m_min > f ? fo->m_min : f;
}

static bool usable(const struct avar_point *p, uint64_t m_min)
{
    return p->m >= 1 && p->m >= m_min && p->clusters > 0 && isfinite(p->avar) && p->avar >= 0.0;
}

/* Phase points of the record: n_samples + 1, at least what the cluster counts imply. */
static uint64_t phase_points(const struct avar_point *pts, size_t n, const struct fit_options *fo)
{
    uint64_t np = fo->n_samples + 1, m_min = used_m_min(fo);
    for (size_t i = 0; i < n; i++) {
        if (!usable(&pts[i], m_min))
            continue;
        uint64_t k = fo->est == AVAR_OVERLAPPING ? pts[i].clusters + 2 * pts[i].m
                                                 : (pts[i].clusters + 1) * pts[i].m + 1;
        np = k > np ? k : np;
    }
    return np;
}

double gof_model_avar(const struct fit_options *fo, const double coef[TERM_COUNT], double gm_tc_s,
                      uint64_t m, double tau0)
{
    struct term_shape sh = {gm_tc_s, fo->shape.vib_hz};
    double s = 0.0;

    for (int t = 0; t < TERM_COUNT; t++) {
        if (!(fo->mask & TERM_BIT(t)) || !(coef[t] > 0.0))
            continue;
        double b = fo->decim && t != TERM_G && t != TERM_V
                       ? model_basis_decim((enum term)t, m, tau0, fo->decim)
                       : model_basis_filtered_sh((enum term)t, m, tau0, fo->filter_m, &sh);
        s += coef[t] * coef[t] * b;
    }
    if (fo->round_lsb > 0.0) /* the rounding's exact AVAR (fit.h, "The staircase") */
        s += fit_rounding_avar(fo->round_lsb, coef[TERM_K], m, tau0);
    return s;
}

static bool args_ok(const struct avar_point *pts, size_t n, double tau0,
                    const struct fit_options *fo, const double *coef)
{
    return pts && n > 0 && fo && coef && tau0 > 0.0 && isfinite(tau0) && fo->mask != 0 &&
           !(fo->mask & ~TERM_ALL);
}

/* One point's model AVAR and EDF; false when the model is not > 0 there. */
static bool point_model(const struct avar_point *p, double tau0, const struct fit_options *fo,
                        const double *coef, double gm_tc_s, uint64_t n_phase, double *model,
                        double *edf)
{
    struct term_shape sh = {gm_tc_s, fo->shape.vib_hz};
    *model = gof_model_avar(fo, coef, gm_tc_s, p->m, tau0);
    if (!(*model > 0.0) || !isfinite(*model))
        return false;
    int alpha = model_alpha_sh(coef, fo->mask, p->m, tau0, &sh);
    *edf = edf_avar(alpha, p->m, n_phase, fo->est);
    if (!(*edf > 0.0) || !isfinite(*edf))
        *edf = 1.0; /* as fit.c: keep the point, lightly */
    return true;
}

double gof_chi2(const struct avar_point *pts, size_t n, double tau0, const struct fit_options *fo,
                const double coef[TERM_COUNT], double gm_tc_s, size_t *used)
{
    double chi2 = 0.0, model, edf;
    size_t k = 0;

    if (used)
        *used = 0;
    if (!args_ok(pts, n, tau0, fo, coef))
        return NAN;
    uint64_t n_phase = phase_points(pts, n, fo), m_min = used_m_min(fo);
    for (size_t i = 0; i < n; i++) {
        if (!usable(&pts[i], m_min) ||
            !point_model(&pts[i], tau0, fo, coef, gm_tc_s, n_phase, &model, &edf))
            continue;
        double r = (pts[i].avar - model) / model;
        chi2 += 0.5 * edf * r * r;
        k++;
    }
    if (used)
        *used = k;
    return k ? chi2 : NAN;
}

double gof_pvalue(double obs, const double *rep, size_t r, size_t *r_used)
{
    size_t k = 0, ge = 0;

    for (size_t b = 0; rep && b < r; b++) {
        if (!isfinite(rep[b]))
            continue;
        k++;
        ge += rep[b] >= obs;
    }
    if (r_used)
        *r_used = k;
    if (!isfinite(obs) || k == 0)
        return NAN;
    return (1.0 + (double)ge) / ((double)k + 1.0);
}

double gof_worst(const struct avar_point *pts, const double *dev_lo, const double *dev_hi, size_t n,
                 double tau0, const struct fit_options *fo, const double coef[TERM_COUNT],
                 double gm_tc_s, double *tau_s)
{
    double worst = NAN;

    if (tau_s)
        *tau_s = NAN;
    if (!args_ok(pts, n, tau0, fo, coef) || !dev_lo || !dev_hi)
        return NAN;
    uint64_t m_min = used_m_min(fo);
    for (size_t i = 0; i < n; i++) {
        double model = gof_model_avar(fo, coef, gm_tc_s, pts[i].m, tau0);
        double adev = sqrt(pts[i].avar), lo = dev_lo[i], hi = dev_hi[i];
        if (!usable(&pts[i], m_min) || !(model >= 0.0) || !isfinite(lo) || !isfinite(hi))
            continue;
        double d = sqrt(model) - adev, half = d > 0.0 ? hi - adev : adev - lo;
        if (!(half > 0.0))
            continue;
        double z = d / half;
        if (isnan(worst) || fabs(z) > fabs(worst)) {
            worst = z;
            if (tau_s)
                *tau_s = pts[i].tau_s;
        }
    }
    return worst;
}

/* Parameters of the fit: its terms, and G's Tc when profiled. */
static unsigned fit_params(const struct fit_options *fo)
{
    unsigned p = 0;
    for (int t = 0; t < TERM_COUNT; t++)
        p += (fo->mask & TERM_BIT(t)) != 0;
    return p + ((fo->mask & TERM_BIT(TERM_G)) && fo->shape.gm_tc_s == 0.0);
}

int gof_evaluate(const struct avar_point *pts, const double *dev_lo, const double *dev_hi, size_t n,
                 double tau0, const struct fit_options *fo, const double coef[TERM_COUNT],
                 double gm_tc_s, const double *rep, size_t r, double level, struct gof_result *out)
{
    if (!out)
        return -EINVAL;
    *out = (struct gof_result){
        .chi2 = NAN, .chi2_dof = NAN, .p = NAN, .worst = NAN, .worst_tau_s = NAN};
    if (!args_ok(pts, n, tau0, fo, coef) || !(level > 0.0 && level < 1.0))
        return -EINVAL;
    out->chi2 = gof_chi2(pts, n, tau0, fo, coef, gm_tc_s, &out->points);
    if (!out->points)
        return -EDOM;
    out->has = true;
    out->params = fit_params(fo);
    if (out->points > out->params)
        out->chi2_dof = out->chi2 / (double)(out->points - out->params);
    out->p = gof_pvalue(out->chi2, rep, r, &out->replicas);
    out->testable = out->replicas > 0 && 1.0 / ((double)out->replicas + 1.0) <= level;
    out->misfit = out->by_chi2 = out->testable && out->p <= level;
    if (dev_lo && dev_hi)
        out->worst = gof_worst(pts, dev_lo, dev_hi, n, tau0, fo, coef, gm_tc_s, &out->worst_tau_s);
    return 0;
}

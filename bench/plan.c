/*
 * plan.c - record length from the EDF model (plan.h).
 */
#include "bench/plan.h"

#include <errno.h>
#include <math.h>

#include "analysis/analyze.h"
#include "analysis/edf.h"
#include "analysis/model.h"

/* The gyro's coefficients as the record shows them (N effective). */
static void effective_coef(const struct scene_gyro *g, double tau0, double c[TERM_COUNT])
{
    for (int t = 0; t < TERM_COUNT; t++)
        c[t] = g->coef[t];
    if (g->terms & TERM_BIT(TERM_N))
        c[TERM_N] = analyze_effective_n(g->coef[TERM_N], g->lsb_dps, tau0);
}

/* The relative half-width of a coefficient whose square has @d degrees of freedom. */
static double halfwidth(double d, double conf)
{
    double lo, hi;
    if (d < 0.05 || edf_interval(1.0, d, conf, &lo, &hi) != 0) /* below: GSL's inverse fails */
        return INFINITY;
    return (sqrt(hi) - sqrt(lo)) / 2.0;
}

int plan_term(const struct scene_gyro *g, double tau0, uint64_t n, enum term t, double conf,
              struct plan_term *out)
{
    double c[TERM_COUNT];

    if (!g || !out || (unsigned)t >= TERM_COUNT || !(g->terms & TERM_BIT(t)) || n < 16 ||
        !(tau0 > 0.0) || !(conf > 0.0 && conf < 1.0))
        return -EINVAL;
    uint64_t m_min = g->filter_m ? 4u << g->filter_m : 1;
    effective_coef(g, tau0, c);
    *out = (struct plan_term){.edf_eff = 0.0};
    uint64_t m_max = avar_default_m_max(n, AVAR_OVERLAPPING);
    for (uint64_t m = 1; m <= m_max; m *= 2) {
        if (m < m_min)
            continue;
        double part = c[t] * c[t] * model_basis_sh(t, m, tau0, &g->shape);
        double share = part / model_avar_sh(c, g->terms, m, tau0, &g->shape);
        int alpha = model_alpha_sh(c, g->terms, m, tau0, &g->shape);
        double d = edf_avar(alpha, m, n + 1, AVAR_OVERLAPPING) * share * share;
        if (isfinite(d) && d > out->edf_eff)
            *out = (struct plan_term){.edf_eff = d, .m_best = m, .alpha = alpha};
    }
    if (!(out->edf_eff > 0.0))
        return -EDOM;
    out->halfwidth = halfwidth(out->edf_eff, conf);
    return 0;
}

/* Half-width at @n, +inf when the term does not show. */
static double hw_at(const struct scene_gyro *g, double tau0, enum term t, double conf, uint64_t n)
{
    struct plan_term p;
    int err = plan_term(g, tau0, n, t, conf, &p);
    return err || !isfinite(p.halfwidth) ? INFINITY : p.halfwidth; /* tiny EDF: NaN */
}

int plan_length(const struct scene_gyro *g, double tau0, enum term t, double conf, double target,
                uint64_t *n)
{
    struct plan_term p;
    int err = plan_term(g, tau0, 16, t, conf, &p);
    if (err == -EINVAL || !(target > 0.0))
        return -EINVAL;
    uint64_t lo = 16, hi = 16;
    while (!(hw_at(g, tau0, t, conf, hi) <= target)) {
        if (hi >= PLAN_MAX_SAMPLES)
            return -ERANGE;
        lo = hi;
        hi = hi * 2 > PLAN_MAX_SAMPLES ? PLAN_MAX_SAMPLES : hi * 2;
    }
    while (hi - lo > lo / 100 + 1) { /* hw not quite monotone (EDF steps): the first found */
        uint64_t mid = lo + (hi - lo) / 2;
        if (!(hw_at(g, tau0, t, conf, mid) <= target))
            lo = mid;
        else
            hi = mid;
    }
    *n = hi;
    return 0;
}

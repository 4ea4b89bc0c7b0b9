/*
 * family.c - the model family of a characterized record: filter M and a Gauss-Markov
 * term, by a penalized chi2 over select_terms() per family (family.h).
 */
#include "analysis/family.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "analysis/model.h"
#include "analysis/select.h"

static unsigned count_bits(unsigned mask)
{
    unsigned c = 0;
    for (; mask; mask &= mask - 1u)
        c++;
    return c;
}

/* Usable points (as fit_nnls() counts them, m_min 0). */
static size_t usable_points(const struct avar_point *pts, size_t n)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        k += pts[i].m >= 1 && pts[i].clusters > 0 && isfinite(pts[i].avar) && pts[i].avar >= 0.0;
    return k;
}

/* The shortest admissible Tc of family M: the filter's span, 2^(M+1) samples. */
static double family_min_tc(unsigned m, double tau0)
{
    return (double)(2u << m) * tau0;
}

/* Family (M, gm): select_terms() on the exact filtered basis at every point. 0 (f->ok
 * says whether it is admissible), or < 0 an error other than too few points. */
static int fit_family(const struct avar_point *pts, size_t n, double tau0,
                      const struct family_options *opt, unsigned m, bool gm, struct family_fit *f)
{
    struct model_decim dm;
    struct fit_options fo = opt->base;
    struct fit_result r;
    unsigned mask;

    memset(f, 0, sizeof *f);
    if (model_decim_init(&dm, 1.0 / tau0, 1.0 / tau0, m) != 0)
        return -EINVAL;
    fo.filter_m = 0;
    fo.m_min = 0;
    fo.decim = m ? &dm : NULL; /* M = 0: the plain basis (the same numbers, exactly) */
    fo.shape.gm_tc_s = 0.0;    /* Tc profiled */
    fo.mask = opt->base.mask | (gm ? TERM_BIT(TERM_G) : 0u);
    int rc = select_terms(pts, n, tau0, &fo, opt->alpha, &mask, &r);
    if (rc == -EDOM)
        return 0; /* more terms than points: not admissible (-ERANGE, a constant record,
                     is the record's error and is returned) */
    if (rc)
        return rc;
    if (gm && (!(mask & TERM_BIT(TERM_G)) || !r.gm_tc_inside || r.gm_tc_s < family_min_tc(m, tau0)))
        return 0; /* G dropped (the non-G family), a K/N in disguise, or the filter's */
    f->ok = true;
    f->mask = mask;
    f->chi2 = r.chi2;
    f->gm_tc_s = gm ? r.gm_tc_s : 0.0;
    f->k = count_bits(mask) + (m > 0) + (gm ? 1u : 0u);
    f->crit = r.chi2 + opt->penalty * (double)f->k;
    return 0;
}

static bool options_valid(const struct family_options *opt, double tau0)
{
    return opt && opt->max_filter_m <= FAMILY_MAX_FILTER && opt->alpha > 0.0 && opt->alpha < 1.0 &&
           opt->penalty > 0.0 && isfinite(opt->penalty) && tau0 > 0.0 && isfinite(tau0) &&
           opt->base.mask != 0 && (opt->base.mask & ~TERM_ALL) == 0 &&
           !(opt->base.mask & TERM_BIT(TERM_G));
}

/* The best admissible family into res (and the margin to the runner-up). */
static int pick_best(struct family_result *res)
{
    const struct family_fit *best = NULL;
    double second = INFINITY;
    for (unsigned m = 0; m <= res->max_filter_m; m++)
        for (int g = 0; g < 2; g++) {
            const struct family_fit *f = &res->fam[m][g];
            if (!f->ok)
                continue;
            if (!best || f->crit < best->crit) {
                if (best)
                    second = best->crit;
                best = f;
                res->filter_m = m;
                res->gm = g != 0;
            } else if (f->crit < second) {
                second = f->crit;
            }
        }
    if (!best)
        return -EDOM;
    res->gm_tc_s = best->gm_tc_s;
    res->mask = best->mask;
    res->crit = best->crit;
    res->margin = second - best->crit;
    return 0;
}

int family_choose(const struct avar_point *pts, size_t n, double tau0,
                  const struct family_options *opt, struct family_result *res)
{
    if (!pts || !res || !options_valid(opt, tau0))
        return -EINVAL;
    memset(res, 0, sizeof *res);
    res->max_filter_m = opt->max_filter_m;
    res->tried_gm = opt->gm;
    res->points = usable_points(pts, n);
    for (unsigned m = 0; m <= opt->max_filter_m; m++)
        for (int g = 0; g < (opt->gm ? 2 : 1); g++) {
            int rc = fit_family(pts, n, tau0, opt, m, g != 0, &res->fam[m][g]);
            if (rc)
                return rc;
        }
    return pick_best(res);
}

void family_describe(const struct family_result *res, char *buf, size_t len)
{
    if (!buf || len == 0)
        return;
    if (!res) {
        buf[0] = '\0';
        return;
    }
    char gm[64];
    if (res->gm)
        snprintf(gm, sizeof gm, "a Gauss-Markov term G (Tc %.4g s)", res->gm_tc_s);
    else
        snprintf(gm, sizeof gm, "no Gauss-Markov term%s", res->tried_gm ? "" : " (not tried)");
    if (res->filter_m)
        snprintf(buf, len, "filter SENS_AVG M=%u (%u taps), %s", res->filter_m,
                 2u * (1u << res->filter_m) - 1u, gm);
    else
        snprintf(buf, len, "no filter, %s", gm);
}

/*
 * autofit.c - calibrated `--fit auto` (autofit.h): pre-screen by select_terms(), then a
 * Monte Carlo test of every kept term against replicas of the fit without it, and upper
 * bounds for the dropped candidates from replicas of the final fit.
 */
#include "analysis/autofit.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_sort.h>

#include "analysis/select.h"

struct autofit_ctx {
    const struct autofit_setup *s;
    struct fit_options opt;
    struct bootstrap_setup boot;
    struct avar_point *rp; /* a replica's curve, boot.nm points */
    unsigned floor;        /* B_q after a staircase drop: fitted, simulated as 0, untested */
};

static int fit_mask(struct autofit_ctx *cx, const struct avar_point *pts, size_t n, unsigned mask,
                    struct fit_result *r)
{
    cx->opt.mask = mask;
    return fit_nnls(pts, n, cx->s->tau0, &cx->opt, r);
}

/* Replica @rep of the model @coef on @mask into cx->rp (seeded per test by @salt);
 * -EINTR once boot.stop is set (a signal: the caller stops, it does not count a miss). */
static int null_curve(struct autofit_ctx *cx, unsigned mask, const double *coef, unsigned stair,
                      unsigned salt, unsigned rep)
{
    if (cx->s->boot.stop && *cx->s->boot.stop)
        return -EINTR;
    cx->boot.fit = cx->s->base;
    cx->boot.fit.mask = mask;
    /* the forced N is the device floor: only its white noise beyond the rounding is
     * simulated, so that a sub-LSB input keeps its staircase (analyze.h); N alone stays
     * a regular term (the exact rounded-Gaussian replica, bootstrap.h) */
    unsigned fl = mask != TERM_BIT(TERM_N) ? cx->s->forced & TERM_BIT(TERM_N) : 0u;
    cx->boot.floor_mask = (cx->s->boot.floor_mask | stair | fl) & mask;
    cx->boot.seed = cx->s->boot.seed ^ (0xA5A5F17Eull * (salt + 1u));
    return bootstrap_curve(&cx->boot, coef, rep, cx->rp);
}

/* The Monte Carlo test of dropping the terms @drop from @mask (fit @full): the replicas
 * simulate @null (coefficients on mask - drop); @obs the record's dchi2. 1 keep, 0 drop, < 0 error.
 */
static int keep_set(struct autofit_ctx *cx, unsigned mask, unsigned drop, const double *null,
                    unsigned salt, double obs, double *p)
{
    unsigned sub = mask & ~drop;
    /* B_q is the staircase's only beside the inputs that make it (K, R): a null without
     * one of them (K's or R's own test) simulates B as the flicker it then describes */
    unsigned stair = drop & (TERM_BIT(TERM_K) | TERM_BIT(TERM_R)) ? 0u : cx->floor;
    struct fit_result a, b;
    unsigned allowed = (unsigned)floor(AUTOFIT_ALPHA * (AUTOFIT_REPS + 1) + 1e-9) - 1u, hits = 0;
    for (unsigned rep = 0; rep < AUTOFIT_REPS && hits <= allowed; rep++) {
        int err = null_curve(cx, sub, null, stair, salt, rep);
        if (err == -ENOMEM || err == -EINTR)
            return err;
        bool ok = !err && !fit_mask(cx, cx->rp, cx->boot.nm, sub, &a) &&
                  !fit_mask(cx, cx->rp, cx->boot.nm, mask, &b);
        hits += !ok || a.chi2 - b.chi2 >= obs;
    }
    *p = (1.0 + hits) / (AUTOFIT_REPS + 1.0);
    return hits <= allowed;
}

/* The Monte Carlo test of term @t in @mask (fit @full) against the fit without it. */
static int keep_term(struct autofit_ctx *cx, unsigned mask, const struct fit_result *full, int t,
                     double *p)
{
    struct fit_result r0;
    int err = fit_mask(cx, cx->s->pts, cx->s->n, mask & ~TERM_BIT(t), &r0);
    if (err)
        return err == -EDOM ? 1 : err; /* no smaller model to test against: kept */
    return keep_set(cx, mask, TERM_BIT(t), r0.coef, (unsigned)t, r0.chi2 - full->chi2, p);
}

/* The input of the fit @f moves less than half an LSB per sample (autofit.h, "The
 * staircase"): white beyond the rounding, K and R per sample, B and Q left out; K or R
 * fitted (the input that makes the staircase). */
static bool staircase(const struct autofit_ctx *cx, const struct fit_result *f)
{
    const struct bootstrap_setup *b = &cx->s->boot;
    double t0 = cx->s->tau0, q2 = (b->lsb * b->lsb + b->device_lsb * b->device_lsb) * t0 / 12.0;
    if (!b->pattern || !(b->lsb > 0.0) || !(f->coef[TERM_K] > 0.0 || f->coef[TERM_R] > 0.0))
        return false; /* no moving input: white below an LSB is rounded exactly (bootstrap.h) */
    double w2 = f->coef[TERM_N] * f->coef[TERM_N] - q2;
    double v = (w2 > 0.0 ? w2 / t0 : 0.0) + f->coef[TERM_K] * f->coef[TERM_K] * t0 +
               f->coef[TERM_R] * f->coef[TERM_R] * t0 * t0;
    return v < 0.25 * b->lsb * b->lsb;
}

/* The joint test of the staircase's nuisances B and Q in @mask (fit @fit): against replicas
 * of the same fit with them set to 0 (the device's rounding makes the staircase). 1 keep
 * (test them one by one), 0 drop them all, < 0 error. */
static int keep_staircase(struct autofit_ctx *cx, unsigned mask, const struct fit_result *fit,
                          unsigned *drop)
{
    struct fit_result r0;
    double p;
    *drop = mask & (TERM_BIT(TERM_B) | TERM_BIT(TERM_Q)) & ~cx->s->forced;
    if (!*drop || *drop == mask || !staircase(cx, fit))
        return 1;
    int err = fit_mask(cx, cx->s->pts, cx->s->n, mask & ~*drop, &r0);
    if (err)
        return err == -EDOM ? 1 : err;
    return keep_set(cx, mask, *drop, fit->coef, TERM_COUNT + 2u, r0.chi2 - fit->chi2, &p);
}

/* One pass over the tested terms of @mask, weakest first: the first dropped, or -1. */
static int weakest_dropped(struct autofit_ctx *cx, unsigned mask, const struct fit_result *fit,
                           struct autofit_out *out)
{
    double d[TERM_COUNT];
    int order[TERM_COUNT], k = 0;
    for (int t = 0; t < TERM_COUNT; t++) {
        struct fit_result r;
        if (!(mask & TERM_BIT(t)) || ((cx->s->forced | cx->floor) & TERM_BIT(t)) ||
            mask == TERM_BIT(t))
            continue;
        d[t] = fit_mask(cx, cx->s->pts, cx->s->n, mask & ~TERM_BIT(t), &r) ? INFINITY
                                                                           : r.chi2 - fit->chi2;
        int j = k++;
        for (; j > 0 && d[order[j - 1]] > d[t]; j--)
            order[j] = order[j - 1];
        order[j] = t;
    }
    for (int j = 0; j < k; j++) {
        int rc = keep_term(cx, mask, fit, order[j], &out->pvalue[order[j]]);
        if (rc < 0)
            return rc;
        if (rc == 0)
            return order[j];
    }
    return -1;
}

/* The upper bound of each dropped candidate (autofit.h). */
static int drop_bounds(struct autofit_ctx *cx, struct autofit_out *out)
{
    double *c2 = malloc(AUTOFIT_REPS * TERM_COUNT * sizeof *c2), obs[TERM_COUNT] = {0};
    size_t got[TERM_COUNT] = {0};
    struct fit_result r;
    if (!c2)
        return -ENOMEM;
    for (int t = 0; t < TERM_COUNT; t++)
        if ((out->dropped & TERM_BIT(t)) &&
            !fit_mask(cx, cx->s->pts, cx->s->n, out->mask | TERM_BIT(t), &r))
            obs[t] = r.coef[t];
    for (unsigned rep = 0; rep < AUTOFIT_REPS; rep++) {
        int err = null_curve(cx, out->mask, out->fit.coef, cx->floor, TERM_COUNT + 1u, rep);
        if (err == -ENOMEM || err == -EINTR) {
            free(c2);
            return err;
        }
        for (int t = 0; !err && t < TERM_COUNT; t++)
            if ((out->dropped & TERM_BIT(t)) &&
                !fit_mask(cx, cx->rp, cx->boot.nm, out->mask | TERM_BIT(t), &r))
                c2[(size_t)t * AUTOFIT_REPS + got[t]++] = r.coef[t] * r.coef[t];
    }
    for (int t = 0; t < TERM_COUNT; t++) {
        if (!(out->dropped & TERM_BIT(t)))
            continue;
        double *v = c2 + (size_t)t * AUTOFIT_REPS, q = INFINITY;
        size_t k = (size_t)ceil((double)(got[t] + 1) * AUTOFIT_BOUND_CL);
        if (got[t] > 0 && k <= got[t]) {
            gsl_sort(v, 1, got[t]);
            q = v[k - 1];
        }
        out->bound[t] = sqrt(obs[t] * obs[t] + q);
    }
    free(c2);
    return 0;
}

int autofit_select(const struct autofit_setup *s, struct autofit_out *out)
{
    if (out)
        memset(out, 0, sizeof *out);
    if (!s || !out || !s->pts || s->base.mask == 0 || !(s->pre_alpha > 0.0 && s->pre_alpha < 1.0))
        return -EINVAL;
    struct autofit_ctx cx = {s, s->base, s->boot, malloc(s->boot.nm * sizeof *cx.rp), 0u};
    unsigned mask = 0;
    int err = cx.rp ? select_terms(s->pts, s->n, s->tau0, &s->base, s->pre_alpha, &mask, &out->fit)
                    : -ENOMEM;
    cx.boot.method = BOOTSTRAP_NNLS;
    if (!err && (mask | s->forced) != mask) {
        mask |= s->forced;
        err = fit_mask(&cx, s->pts, s->n, mask, &out->fit);
    }
    unsigned stair_n = 0;
    if (!err) { /* the staircase's nuisances first, together (autofit.h) */
        unsigned stair;
        int rc = keep_staircase(&cx, mask, &out->fit, &stair);
        if (rc < 0)
            err = rc;
        else if (rc == 0) { /* B stays as the floor's B_q, as in a scene fit (analyze.h) */
            cx.floor = stair & TERM_BIT(TERM_B);
            stair_n = s->forced & TERM_BIT(TERM_N);
            mask &= ~(stair & ~cx.floor);
            err = fit_mask(&cx, s->pts, s->n, mask, &out->fit);
        }
    }
    while (!err) {
        int t = weakest_dropped(&cx, mask, &out->fit, out);
        if (t < 0) {
            err = t == -1 ? 0 : t;
            break;
        }
        mask &= ~TERM_BIT(t);
        memset(out->pvalue, 0, sizeof out->pvalue);
        err = fit_mask(&cx, s->pts, s->n, mask, &out->fit);
    }
    out->mask = mask;
    out->floor = cx.floor | stair_n;
    out->dropped = s->base.mask & ~mask;
    if (!err && out->dropped)
        err = drop_bounds(&cx, out);
    free(cx.rp);
    return err;
}

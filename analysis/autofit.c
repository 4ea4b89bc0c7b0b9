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

#include "analysis/ramp.h"
#include "analysis/select.h"

struct autofit_ctx {
    const struct autofit_setup *s;
    struct fit_options opt;
    struct bootstrap_setup boot;
    struct avar_point *rp; /* a replica's curve, boot.nm points */
    unsigned floor;        /* B_q after a staircase drop: fitted, simulated as 0, untested */
    /* the rounded ramp (autofit.h, "The rounded ramp"; ramp.h): each curve's sawtooth, the
     * record's and the current replica's (NULL: none), subtracted in the fits with R */
    bool saw_on;
    const double *saw_rec, *saw_rep;
    double *saw_buf, *work;
    int16_t *rep_counts;
    struct avar_point *tmp;
    uint64_t *mb;
};

/* @pts less the sawtooth @saw (each point kept above 1e-6 of itself: the fit's weights
 * need a positive AVAR) into cx->tmp. */
static const struct avar_point *less_saw(struct autofit_ctx *cx, const struct avar_point *pts,
                                         size_t n, const double *saw)
{
    for (size_t i = 0; i < n; i++) {
        cx->tmp[i] = pts[i];
        cx->tmp[i].avar = fmax(pts[i].avar - saw[i], 1e-6 * pts[i].avar);
    }
    return cx->tmp;
}

static int fit_mask(struct autofit_ctx *cx, const struct avar_point *pts, size_t n, unsigned mask,
                    struct fit_result *r)
{
    const double *saw = pts == cx->rp ? cx->saw_rep : cx->saw_rec;
    cx->opt.mask = mask;
    if (saw && (mask & TERM_BIT(TERM_R)))
        pts = less_saw(cx, pts, n, saw);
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
    int err = bootstrap_curve(&cx->boot, coef, rep, cx->rp);
    cx->saw_rep = NULL;
    if (!err && cx->saw_on) { /* the replica is tested for a ramp as the record is */
        struct ramp_line l;
        const struct bootstrap_setup *b = &cx->s->boot;
        err = ramp_fit(cx->rep_counts, b->n, &l);
        if (!err && l.rounded)
            err = ramp_excess(&l, b->pattern, b->n, b->lsb, cx->s->tau0, cx->s->base.est, b->m,
                              b->nm, cx->work, cx->saw_buf);
        cx->saw_rep = !err && l.rounded ? cx->saw_buf : NULL;
    }
    return err;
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

/* The rounded ramp (autofit.h): on when the record is counts of a plain device (no
 * filter, reads or re-quantization) with R a candidate, and its own sawtooth when its
 * counts are a rounded ramp (ramp.h). Return: 0, -ENOMEM, the errors of ramp.h. */
static int saw_setup(struct autofit_ctx *cx, double **saw_rec)
{
    const struct autofit_setup *s = cx->s;
    const struct bootstrap_setup *b = &s->boot;
    struct ramp_line l;
    *saw_rec = NULL;
    cx->saw_on = b->pattern && b->lsb > 0.0 && !(b->device_lsb > 0.0) && !b->fit.filter_m &&
                 !b->fit.decim && (s->base.mask & TERM_BIT(TERM_R));
    if (!cx->saw_on)
        return 0;
    size_t nm = s->n > b->nm ? s->n : b->nm;
    cx->saw_buf = malloc(b->nm * sizeof *cx->saw_buf);
    cx->work = malloc(b->n * sizeof *cx->work);
    cx->rep_counts = malloc(b->n * sizeof *cx->rep_counts);
    cx->tmp = malloc(nm * sizeof *cx->tmp);
    cx->mb = malloc(s->n * sizeof *cx->mb);
    *saw_rec = malloc(s->n * sizeof **saw_rec);
    if (!cx->saw_buf || !cx->work || !cx->rep_counts || !cx->tmp || !cx->mb || !*saw_rec)
        return -ENOMEM;
    cx->boot.curve_counts = cx->rep_counts;
    int err = ramp_fit(b->pattern, b->n, &l);
    for (size_t i = 0; !err && i < s->n; i++)
        cx->mb[i] = s->pts[i].m;
    if (!err && l.rounded)
        err = ramp_excess(&l, b->pattern, b->n, b->lsb, s->tau0, s->base.est, cx->mb, s->n,
                          cx->work, *saw_rec);
    cx->saw_rec = !err && l.rounded ? *saw_rec : NULL;
    return err;
}

static void saw_free(struct autofit_ctx *cx, double *saw_rec)
{
    free(cx->saw_buf);
    free(cx->work);
    free(cx->rep_counts);
    free(cx->tmp);
    free(cx->mb);
    free(saw_rec);
}

int autofit_select(const struct autofit_setup *s, struct autofit_out *out)
{
    if (out)
        memset(out, 0, sizeof *out);
    if (!s || !out || !s->pts || s->base.mask == 0 || !(s->pre_alpha > 0.0 && s->pre_alpha < 1.0))
        return -EINVAL;
    struct autofit_ctx cx = {.s = s, .opt = s->base, .boot = s->boot};
    cx.rp = malloc(s->boot.nm * sizeof *cx.rp);
    unsigned mask = 0;
    double *saw_rec;
    int err = saw_setup(&cx, &saw_rec);
    if (!err)
        err = cx.rp ? select_terms(s->pts, s->n, s->tau0, &s->base, s->pre_alpha, &mask, &out->fit)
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
    saw_free(&cx, saw_rec);
    free(cx.rp);
    return err;
}

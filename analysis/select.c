/*
 * select.c - stepwise selection of the noise terms by a chi-square difference test on
 * fit_nnls() (see select.h for the algorithm and its caveats).
 *
 * A selection context carries the curve, the options with a variable mask, the
 * threshold L = chi2_{1-alpha}(1) and the sets already visited (one bit per mask: there
 * are 2^TERM_COUNT = 128 of them). Every step refits from scratch; nothing is allocated
 * here beyond what fit_nnls() allocates per call.
 */
#include "analysis/select.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include <gsl/gsl_cdf.h>

#include "analysis/model.h"

struct select_ctx {
    const struct avar_point *pts;
    size_t n;
    double tau0;
    struct fit_options opt;                    /* *base, the mask set per fit */
    unsigned cand;                             /* base->mask */
    double limit;                              /* chi2_{1-alpha}(1) */
    uint64_t visited[(1u << TERM_COUNT) / 64]; /* bit s: mask s has been the current set */
};

/* A move from select_step(): the next set and its fit. */
struct select_move {
    unsigned mask;
    struct fit_result fit;
};

static bool was_visited(const struct select_ctx *cx, unsigned mask)
{
    return (cx->visited[mask / 64] >> (mask % 64)) & 1u;
}

static int fit_set(struct select_ctx *cx, unsigned mask, struct fit_result *r)
{
    cx->opt.mask = mask;
    return fit_nnls(cx->pts, cx->n, cx->tau0, &cx->opt, r);
}

static unsigned count_bits(unsigned mask)
{
    unsigned c = 0;
    for (; mask; mask &= mask - 1u)
        c++;
    return c;
}

/* Largest fraction of the measured AVAR that term @t of @r carries, over the points the
 * fit uses that have avar > 0. */
static double term_share(const struct select_ctx *cx, const struct fit_result *r, enum term t)
{
    double best = 0.0, x = r->coef[t] * r->coef[t];
    struct term_shape sh = {r->gm_tc_s, cx->opt.shape.vib_hz}; /* G's Tc as fitted */
    for (size_t i = 0; i < cx->n; i++) {
        const struct avar_point *p = &cx->pts[i];
        if (p->m < 1 || p->m < cx->opt.m_min || p->clusters == 0 || !isfinite(p->avar) ||
            !(p->avar > 0.0))
            continue;
        double s = x * model_basis_sh(t, p->m, cx->tau0, &sh) / p->avar;
        best = s > best ? s : best;
    }
    return best;
}

/* Rule 2: the term of @mask with the smallest share if it is below the floor, else -1. */
static int negligible_term(const struct select_ctx *cx, unsigned mask, const struct fit_result *r)
{
    int worst = -1;
    double worst_s = SELECT_MIN_SHARE;
    for (int t = 0; t < TERM_COUNT; t++) {
        if (!(mask & TERM_BIT(t)))
            continue;
        double s = term_share(cx, r, (enum term)t);
        if (s < worst_s) {
            worst_s = s;
            worst = t;
        }
    }
    return worst;
}

/* Rule 3: the cheapest removal if it is not significant. 1 moved, 0 not, < 0 error. */
static int try_drop(struct select_ctx *cx, unsigned mask, double chi2, struct select_move *mv)
{
    struct fit_result r;
    double best = INFINITY;
    for (int t = 0; t < TERM_COUNT; t++) {
        unsigned sub = mask & ~TERM_BIT(t);
        if (sub == mask)
            continue;
        int rc = fit_set(cx, sub, &r);
        if (rc)
            return rc;
        if (r.chi2 - chi2 < best) {
            best = r.chi2 - chi2;
            *mv = (struct select_move){sub, r};
        }
    }
    return best < cx->limit ? 1 : 0;
}

/* Rule 4: the most significant re-entry of a candidate. 1 moved, 0 not, < 0 error. */
static int try_add(struct select_ctx *cx, unsigned mask, double chi2, struct select_move *mv)
{
    struct fit_result r;
    double best = -INFINITY;
    for (int t = 0; t < TERM_COUNT; t++) {
        unsigned sup = mask | TERM_BIT(t);
        if (!(cx->cand & TERM_BIT(t)) || sup == mask || was_visited(cx, sup))
            continue;
        int rc = fit_set(cx, sup, &r);
        if (rc == -EDOM)
            continue; /* more terms than usable points: not a candidate */
        if (rc)
            return rc;
        if (!(r.active & TERM_BIT(t)) || term_share(cx, &r, (enum term)t) < SELECT_MIN_SHARE)
            continue;
        if (chi2 - r.chi2 > best) {
            best = chi2 - r.chi2;
            *mv = (struct select_move){sup, r};
        }
    }
    return best >= cx->limit ? 1 : 0;
}

/* One step from set @mask with fit @r: 1 with the move in @mv, 0 stop, < 0 error. */
static int select_step(struct select_ctx *cx, unsigned mask, const struct fit_result *r,
                       struct select_move *mv)
{
    unsigned live = mask & r->active;
    if (live != 0 && live != mask) {
        mv->mask = live;
        int rc = fit_set(cx, live, &mv->fit);
        return rc ? rc : 1;
    }
    int rc;
    if (count_bits(mask) > 1) {
        int t = negligible_term(cx, mask, r);
        if (t >= 0) {
            mv->mask = mask & ~TERM_BIT(t);
            rc = fit_set(cx, mv->mask, &mv->fit);
            return rc ? rc : 1;
        }
        rc = try_drop(cx, mask, r->chi2, mv);
        if (rc != 0)
            return rc;
    }
    return try_add(cx, mask, r->chi2, mv);
}

int select_terms(const struct avar_point *pts, size_t n, double tau0,
                 const struct fit_options *base, double alpha, unsigned *mask_out,
                 struct fit_result *res)
{
    if (res)
        memset(res, 0, sizeof *res);
    if (!base || !mask_out || !(alpha > 0.0 && alpha < 1.0) || base->mask == 0 ||
        (base->mask & ~TERM_ALL) != 0)
        return -EINVAL;
    struct select_ctx cx = {pts, n, tau0, *base, base->mask, gsl_cdf_chisq_Qinv(alpha, 1.0), {0}};
    if (!(cx.limit > 0.0) || !isfinite(cx.limit))
        return -EINVAL;
    struct select_move cur = {.mask = base->mask};
    int rc = fit_set(&cx, cur.mask, &cur.fit);
    while (rc == 0) {
        cx.visited[cur.mask / 64] |= UINT64_C(1) << (cur.mask % 64);
        struct select_move next;
        rc = select_step(&cx, cur.mask, &cur.fit, &next);
        if (rc != 1)
            break;
        cur = next;
        rc = 0;
    }
    if (rc)
        return rc;
    *mask_out = cur.mask;
    if (res)
        *res = cur.fit;
    return 0;
}

/*
 * slope.c - slope-line estimates of the noise coefficients on the Allan deviation curve
 * (see slope.h).
 *
 * The usable points are copied as (ln tau, ln adev) pairs, sorted by tau, de-duplicated;
 * the local slope of each is a central difference (one-sided at the ends); per term the
 * point with the slope closest to the target carries the line. One allocation per call.
 */
#include "analysis/slope.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>

/* One usable point in log-log: natural logarithms (the slope is base-free). */
struct slope_pt {
    double tau;   /* s, for sorting */
    double avar;  /* for the tie-break of equal taus */
    double ltau;  /* ln tau */
    double ladev; /* ln adev = ln(avar) / 2 */
    double slope; /* local d ln adev / d ln tau */
};

/* The straight line of one term: its slope on the deviation curve, the tau it is read
 * at, and the factor the reading is divided by. */
struct slope_line {
    double slope, tau_ref, divisor;
};

static struct slope_line line_of(enum term t)
{
    switch (t) {
    case TERM_N:
        return (struct slope_line){-0.5, 1.0, 1.0};
    case TERM_K:
        return (struct slope_line){0.5, 3.0, 1.0};
    case TERM_B:
        return (struct slope_line){0.0, 1.0, sqrt(2.0 * M_LN2 / M_PI)};
    case TERM_R:
        return (struct slope_line){1.0, sqrt(2.0), 1.0};
    default: /* TERM_Q */
        return (struct slope_line){-1.0, sqrt(3.0), 1.0};
    }
}

static bool point_usable(const struct avar_point *p)
{
    return p->clusters > 0 && isfinite(p->tau_s) && p->tau_s > 0.0 && isfinite(p->avar) &&
           p->avar > 0.0;
}

static int cmp_pt(const void *a, const void *b)
{
    const struct slope_pt *x = a, *y = b;
    if (x->tau != y->tau)
        return x->tau < y->tau ? -1 : 1;
    if (x->avar != y->avar)
        return x->avar < y->avar ? -1 : 1;
    return 0;
}

/* Usable points of @pts into @q, sorted by tau, one per tau. Returns how many. */
static size_t collect(const struct avar_point *pts, size_t n, struct slope_pt *q)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        if (!point_usable(&pts[i]))
            continue;
        q[k++] = (struct slope_pt){pts[i].tau_s, pts[i].avar, log(pts[i].tau_s),
                                   0.5 * log(pts[i].avar), 0.0};
    }
    if (k > 1)
        qsort(q, k, sizeof *q, cmp_pt);
    size_t u = 0;
    for (size_t i = 0; i < k; i++)
        if (u == 0 || q[i].tau != q[u - 1].tau)
            q[u++] = q[i];
    return u;
}

/* Central differences inside, one-sided at the ends (k >= 3, taus strictly increasing). */
static void local_slopes(struct slope_pt *q, size_t k)
{
    for (size_t i = 0; i < k; i++) {
        size_t lo = i > 0 ? i - 1 : i, hi = i + 1 < k ? i + 1 : i;
        q[i].slope = (q[hi].ladev - q[lo].ladev) / (q[hi].ltau - q[lo].ltau);
    }
}

/* The index whose slope is closest to @s (the first on a tie). */
static size_t closest(const struct slope_pt *q, size_t k, double s)
{
    size_t best = 0;
    for (size_t i = 1; i < k; i++)
        if (fabs(q[i].slope - s) < fabs(q[best].slope - s))
            best = i;
    return best;
}

int slope_estimate(const struct avar_point *pts, size_t n, unsigned mask, double coef[TERM_COUNT],
                   unsigned *found)
{
    if ((!pts && n > 0) || !coef || mask == 0 || (mask & ~TERM_IEEE) != 0)
        return -EINVAL;
    if (n < 3)
        return -EDOM;
    struct slope_pt *q = n <= SIZE_MAX / sizeof *q ? malloc(n * sizeof *q) : NULL;
    if (!q)
        return -ENOMEM;
    size_t k = collect(pts, n, q);
    if (k < 3) {
        free(q);
        return -EDOM;
    }
    local_slopes(q, k);
    unsigned got = 0;
    for (int t = 0; t < TERM_COUNT; t++) {
        coef[t] = 0.0;
        if (!(mask & TERM_BIT(t)))
            continue;
        struct slope_line ln = line_of((enum term)t);
        size_t i = closest(q, k, ln.slope);
        if (!(fabs(q[i].slope - ln.slope) <= SLOPE_WINDOW))
            continue;
        double b = q[i].ladev - ln.slope * q[i].ltau;
        coef[t] = exp(ln.slope * log(ln.tau_ref) + b) / ln.divisor;
        got |= TERM_BIT(t);
    }
    if (found)
        *found = got;
    free(q);
    return 0;
}

/*
 * dev_real.c - the deviations of real-valued rates and phases (dev_rate(), dev_phase();
 * analysis/dev.h): a long-double phase, compensated sums.
 *
 * The rate record's phase X_k = sum_{i<k} y_i is accumulated with a Neumaier-compensated
 * long-double sum and stored in long double (16 bytes a point: the workspace), so each
 * X_k is within 2^-64 |X_k| (plus the compensated sum's n 2^-128 sum|y|). Each term is
 * formed directly from X (no running recurrence whose errors could pile up), except MDEV's
 * inner sum, which moves by one third difference a step and is re-formed from scratch
 * every 16 m steps. With z a term (a second or third difference, or MDEV's sum of m of
 * them), |error of z| <= about 8 2^-64 max|X| (MDEV: 17 m times that), so the variance's
 * relative error is about 2^-59 max|X| / rms(z) (MDEV: 17 m 2^-60 max|X| / rms(S)), plus
 * the final rounding to double. Squares are summed compensated.
 */
#include "analysis/dev.h"
#include "analysis/dev_impl.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>

/* ---- real-valued data: a long-double phase, compensated sums ---- */

/* Compensated long-double sum (Neumaier): the value is s + c. */
struct ks {
    long double s, c;
};

static inline void ks_add(struct ks *k, long double v)
{
    long double t = k->s + v;
    k->c += fabsl(k->s) >= fabsl(v) ? (k->s - t) + v : (v - t) + k->s;
    k->s = t;
}

static inline long double ks_val(const struct ks *k)
{
    return k->s + k->c;
}

/* The phase of a real record: N = n + 1 points, lost ones 0, and where they are. */
struct rphase {
    const long double *x; /* x[0 .. n], in rate * samples (rates) or as given (phase) */
    size_t n;             /* rate samples */
    const size_t *lp;     /* NULL, or lp[k] = lost items among the first k */
    bool phase;           /* items are phase points (else rates) */
};

/*
 * Whether the term at k spanning phase points [k, k + W] touches a lost item: a rate in
 * [k, k + W); in phase mode a point in [k, k + W] when @span (MDEV), else one of the
 * points k, k + m, .., k + W (W = order m).
 */
static bool r_clean(const struct rphase *r, size_t k, size_t w, size_t m, bool span)
{
    if (!r->lp)
        return true;
    if (!r->phase)
        return r->lp[k + w] == r->lp[k];
    if (span)
        return r->lp[k + w + 1] == r->lp[k];
    for (size_t p = k; p <= k + w; p += m) {
        if (r->lp[p + 1] != r->lp[p])
            return false;
    }
    return true;
}

static inline long double r_d2(const long double *x, size_t k, size_t m)
{
    return x[k + 2 * m] - 2.0L * x[k + m] + x[k];
}

static inline long double r_d3(const long double *x, size_t k, size_t m)
{
    return x[k + 3 * m] - 3.0L * x[k + 2 * m] + 3.0L * x[k + m] - x[k];
}

/* Second (order 2) or third differences at k = 0, stride, .. (ADEV .. OHDEV). */
static uint64_t r_diffs(const struct rphase *r, size_t m, int order, size_t stride, struct ks *sq)
{
    size_t w = (size_t)order * m;
    uint64_t used = 0;
    for (size_t k = 0; k + w <= r->n; k += stride) {
        if (!r_clean(r, k, w, m, false))
            continue;
        long double z = order == 2 ? r_d2(r->x, k, m) : r_d3(r->x, k, m);
        ks_add(sq, z * z);
        used++;
    }
    return used;
}

/* MDEV's inner sum S_j from scratch (an anchor): sum_{i=j}^{j+m-1} of second differences. */
static long double r_mdev_anchor(const long double *x, size_t j, size_t m)
{
    struct ks s = {0, 0};
    for (size_t i = j; i < j + m; i++)
        ks_add(&s, r_d2(x, i, m));
    return ks_val(&s);
}

/*
 * MDEV: S_{j+1} = S_j + (third difference at j), compensated, re-anchored from scratch every
 * 16 m steps so that the errors of the steps cannot pile up over the record.
 */
static uint64_t r_mdev(const struct rphase *r, size_t m, struct ks *sq)
{
    size_t terms = r->n + 2 - 3 * m, every = 16 * m;
    struct ks s = {0, 0};
    uint64_t used = 0;
    for (size_t j = 0; j < terms; j++) {
        if (j % every == 0)
            s = (struct ks){r_mdev_anchor(r->x, j, m), 0};
        else
            ks_add(&s, r_d3(r->x, j - 1, m));
        if (!r_clean(r, j, 3 * m - 1, m, true))
            continue;
        long double v = ks_val(&s);
        ks_add(sq, v * v);
        used++;
    }
    return used;
}

/* The phase reflected at both ends: x*_t, 1 - n <= t <= 2n - 1 (N = n + 1 points). */
static inline long double r_refl(const long double *x, size_t n, ptrdiff_t t)
{
    if (t < 0)
        return 2.0L * x[0] - x[-t];
    if ((size_t)t > n)
        return 2.0L * x[n] - x[2 * n - (size_t)t];
    return x[t];
}

static uint64_t r_totdev(const struct rphase *r, size_t m, struct ks *sq)
{
    ptrdiff_t pm = (ptrdiff_t)m;
    for (ptrdiff_t i = 1; i < (ptrdiff_t)r->n; i++) {
        long double z = r_refl(r->x, r->n, i + pm) - 2.0L * r->x[i] + r_refl(r->x, r->n, i - pm);
        ks_add(sq, z * z);
    }
    return r->n - 1;
}

/* Theo1: sum over d of (sum_i A_{i,d}^2) / (m/2 - d), each inner sum compensated. */
static uint64_t r_theo1(const struct rphase *r, size_t m, struct ks *sq)
{
    size_t h = m / 2, terms = r->n + 1 - m;
    const long double *x = r->x;
    for (size_t d = 0; d < h; d++) {
        struct ks s = {0, 0};
        for (size_t i = 0; i < terms; i++) {
            long double a = x[i] - x[i + h - d] + x[i + m] - x[i + h + d];
            ks_add(&s, a * a);
        }
        ks_add(sq, ks_val(&s) / (long double)(h - d));
    }
    return terms;
}

/* One point from a real phase; @g converts sum / kind_den into the kind's unit. */
static struct dev_point real_point(enum dev_kind kind, const struct rphase *r, uint64_t m,
                                   double tau0)
{
    struct ks sq = {0, 0};
    uint64_t used = 0;
    size_t mm = (size_t)m;
    if (!dev_m_ok(kind, m, r->n))
        return dev_make_point(kind, m, tau0, 0, NAN);
    if (kind == DEV_ADEV || kind == DEV_OADEV)
        used = r_diffs(r, mm, 2, kind == DEV_ADEV ? mm : 1, &sq);
    else if (kind == DEV_HDEV || kind == DEV_OHDEV)
        used = r_diffs(r, mm, 3, kind == DEV_HDEV ? mm : 1, &sq);
    else if (kind == DEV_MDEV || kind == DEV_TDEV)
        used = r_mdev(r, mm, &sq);
    else if (kind == DEV_TOTDEV)
        used = r_totdev(r, mm, &sq);
    else
        used = r_theo1(r, mm, &sq);
    long double t2 = (long double)tau0 * (long double)tau0, g = 1.0L;
    if (r->phase && kind != DEV_TDEV)
        g = 1.0L / t2;
    else if (!r->phase && kind == DEV_TDEV)
        g = t2;
    double var = used ? (double)(ks_val(&sq) / dev_kind_den(kind, m, used) * g) : NAN;
    return dev_make_point(kind, m, tau0, used, var);
}

/* Runs the points over @r, owning (and freeing) its arrays. */
static int real_run(enum dev_kind kind, struct rphase *r, long double *x, size_t *lp, double tau0,
                    const uint64_t *m, size_t nm, struct dev_point *out)
{
    r->x = x;
    r->lp = lp;
    int err = 0;
    if (lp && (kind == DEV_TOTDEV || kind == DEV_THEO1))
        err = -EDOM;
    for (size_t i = 0; !err && i < nm; i++)
        out[i] = real_point(kind, r, m[i], tau0);
    free(x);
    free(lp);
    return err;
}

/* Prefix counts of the lost items (@bad[i] non-zero) when there is one, else NULL. */
static int lost_prefix(const double *v, size_t count, size_t **lp)
{
    size_t any = 0;
    *lp = NULL;
    for (size_t i = 0; i < count; i++)
        any += isfinite(v[i]) ? 0u : 1u;
    if (!any)
        return 0;
    if (!(*lp = malloc((count + 1) * sizeof(**lp))))
        return -ENOMEM;
    (*lp)[0] = 0;
    for (size_t i = 0; i < count; i++)
        (*lp)[i + 1] = (*lp)[i] + (isfinite(v[i]) ? 0u : 1u);
    return 0;
}

int dev_rate(enum dev_kind kind, const double *y, size_t n, double tau0, const uint64_t *m,
             size_t nm, struct dev_point *out)
{
    int err = dev_check_args(kind, n, y, tau0, m, nm, out);
    if (err)
        return err;
    struct rphase r = {NULL, n, NULL, false};
    size_t *lp = NULL;
    long double *x = malloc((n + 1) * sizeof(*x));
    if (!x || lost_prefix(y, n, &lp)) {
        free(x);
        return -ENOMEM;
    }
    struct ks s = {0, 0};
    x[0] = 0.0L;
    for (size_t i = 0; i < n; i++) {
        ks_add(&s, isfinite(y[i]) ? (long double)y[i] : 0.0L);
        x[i + 1] = ks_val(&s);
    }
    return real_run(kind, &r, x, lp, tau0, m, nm, out);
}

int dev_phase(enum dev_kind kind, const double *x, size_t n_phase, double tau0, const uint64_t *m,
              size_t nm, struct dev_point *out)
{
    int err = dev_check_args(kind, n_phase, x, tau0, m, nm, out);
    if (err)
        return err;
    if (n_phase == 0) {
        for (size_t i = 0; i < nm; i++)
            out[i] = dev_make_point(kind, m[i], tau0, 0, NAN);
        return 0;
    }
    struct rphase r = {NULL, n_phase - 1, NULL, true};
    size_t *lp = NULL;
    long double *xl = malloc(n_phase * sizeof(*xl));
    if (!xl || lost_prefix(x, n_phase, &lp)) {
        free(xl);
        return -ENOMEM;
    }
    for (size_t i = 0; i < n_phase; i++)
        xl[i] = isfinite(x[i]) ? (long double)x[i] : 0.0L;
    return real_run(kind, &r, xl, lp, tau0, m, nm, out);
}

/*
 * dev.c - the SP 1065 deviations (dev.h): names, limits, and the kernels.
 */
#include "analysis/dev.h"
#include "analysis/avar.h"
#include "analysis/avar_simd.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <strings.h>

static const char *const dev_names[DEV_KINDS] = {
    "adev", "oadev", "mdev", "tdev", "hdev", "ohdev", "totdev", "theo1",
};

const char *dev_name(enum dev_kind kind)
{
    return (unsigned)kind < DEV_KINDS ? dev_names[kind] : NULL;
}

int dev_from_name(const char *name)
{
    for (int k = 0; name && k < DEV_KINDS; k++) {
        if (strcasecmp(name, dev_names[k]) == 0)
            return k;
    }
    return -1;
}

uint64_t dev_m_max(enum dev_kind kind, uint64_t n)
{
    switch (kind) {
    case DEV_ADEV:
    case DEV_OADEV:
    case DEV_TOTDEV:
        return n / 2;
    case DEV_MDEV:
    case DEV_TDEV:
        return (n + 1) / 3;
    case DEV_HDEV:
    case DEV_OHDEV:
        return n / 3;
    case DEV_THEO1:
        return n >= 2 ? n & ~(uint64_t)1 : 0;
    default:
        return 0;
    }
}

uint64_t dev_m_stop(enum dev_kind kind, uint64_t n)
{
    if ((unsigned)kind >= DEV_KINDS)
        return 0;
    if (kind == DEV_TOTDEV || kind == DEV_THEO1)
        return dev_m_max(kind, n);
    uint64_t s = n / 4, mx = dev_m_max(kind, n);
    return s < mx ? s : mx;
}

double dev_tau_factor(enum dev_kind kind)
{
    if ((unsigned)kind >= DEV_KINDS)
        return 0.0;
    return kind == DEV_THEO1 ? 0.75 : 1.0;
}

/* ---- common ---- */

/* var = sum * g / (K T m^p), by kind: K and the power p of m (tau^2 = m^2 tau0^2 folded). */
static long double kind_den(enum dev_kind kind, uint64_t m, uint64_t terms)
{
    long double lm = (long double)m, lt = (long double)terms;
    switch (kind) {
    case DEV_MDEV:
        return 2.0L * lm * lm * lm * lm * lt;
    case DEV_TDEV:
    case DEV_HDEV:
    case DEV_OHDEV:
        return 6.0L * lm * lm * lt;
    case DEV_THEO1:
        return 0.75L * lm * lm * lt;
    default:
        return 2.0L * lm * lm * lt;
    }
}

/* Whether @m has terms for @kind with n rate samples. */
static bool m_ok(enum dev_kind kind, uint64_t m, size_t n)
{
    if (kind == DEV_THEO1 && (m & 1))
        return false;
    return m <= dev_m_max(kind, n);
}

static int check_args(enum dev_kind kind, size_t n, const void *data, double tau0,
                      const uint64_t *m, size_t nm, const struct dev_point *out)
{
    if ((unsigned)kind >= DEV_KINDS || (n > 0 && !data) || (nm > 0 && (!m || !out)))
        return -EINVAL;
    if (!isfinite(tau0) || tau0 <= 0.0)
        return -EINVAL;
    for (size_t i = 0; i < nm; i++) {
        if (m[i] == 0)
            return -EINVAL;
    }
    return 0;
}

static struct dev_point make_point(enum dev_kind kind, uint64_t m, double tau0, uint64_t terms,
                                   double var)
{
    struct dev_point p = {m, dev_tau_factor(kind) * (double)m * tau0, terms, NAN};
    if (terms > 0)
        p.var = var;
    return p;
}

/* ---- counts: exact integer sums ---- */

typedef avar_u128 u128;
__extension__ typedef __int128 s128;

static inline int64_t cv(int16_t v)
{
    return v == AVAR_MISSING ? 0 : (int64_t)v;
}

static inline size_t cl(int16_t v)
{
    return v == AVAR_MISSING;
}

static inline void acc_sq(struct avar_sum192 *a, int64_t v)
{
    avar_sum192_add(a, (u128)((s128)v * v));
}

/* Sum of c[a..b) (lost as 0); *lost counts the lost samples in it. */
static int64_t csum(const int16_t *c, size_t a, size_t b, size_t *lost)
{
    int64_t s = 0;
    for (size_t i = a; i < b; i++) {
        s += cv(c[i]);
        *lost += cl(c[i]);
    }
    return s;
}

/* Largest |c| (lost samples excluded) and whether any sample is lost. */
static int64_t cscan(const int16_t *c, size_t n, bool *lost)
{
    int64_t mx = 0;
    *lost = false;
    for (size_t i = 0; i < n; i++) {
        if (c[i] == AVAR_MISSING) {
            *lost = true;
            continue;
        }
        int64_t a = c[i] < 0 ? -(int64_t)c[i] : c[i];
        mx = a > mx ? a : mx;
    }
    return mx;
}

/* H_k's step: the third difference of the phase moves by this from k to k + 1. */
static inline int64_t h_step(const int16_t *c, size_t k, size_t m)
{
    return cv(c[k + 3 * m]) - 3 * cv(c[k + 2 * m]) + 3 * cv(c[k + m]) - cv(c[k]);
}

/*
 * The overlapping third differences H_k = P_{k+3m} - 3P_{k+2m} + 3P_{k+m} - P_k
 * (k = 0 .. n - 3m, window c[k, k+3m)) and, when @mdev, MDEV's inner sums
 * S_j = sum_{i=j}^{j+m-1} (P_{i+2m} - 2P_{i+m} + P_i) (j = 0 .. n + 1 - 3m, window
 * c[j, j+3m-1)), which move by S_{j+1} = S_j + H_j. Squares of the wanted kind into @acc;
 * returns the terms used.
 */
static uint64_t third_counts(const int16_t *c, size_t n, size_t m, bool mdev,
                             struct avar_sum192 *acc)
{
    size_t w = mdev ? 3 * m - 1 : 3 * m, terms = n + 1 - w, lost = 0, dummy = 0;
    int64_t d = csum(c, m, 2 * m, &dummy) - csum(c, 0, m, &dummy), s = 0, h = 0;
    for (size_t i = 0; i < m; i++) { /* S_0 = sum of the first m second differences */
        s += d;
        if (i + 1 < m)
            d += cv(c[i + 2 * m]) - 2 * cv(c[i + m]) + cv(c[i]);
    }
    if (3 * m <= n)
        h = csum(c, 2 * m, 3 * m, &dummy) - 2 * csum(c, m, 2 * m, &dummy) + csum(c, 0, m, &dummy);
    for (size_t i = 0; i < w; i++)
        lost += cl(c[i]);
    uint64_t used = 0;
    for (size_t k = 0; k < terms; k++) {
        if (lost == 0) {
            acc_sq(acc, mdev ? s : h);
            used++;
        }
        if (k + 1 == terms)
            break;
        s += h;
        if (k + 3 * m < n)
            h += h_step(c, k, m);
        lost += cl(c[k + w]);
        lost -= cl(c[k]);
    }
    return used;
}

/* Non-overlapping Hadamard: block sums b_j over [jm, (j+1)m), H = b_{j+2} - 2b_{j+1} + b_j. */
static uint64_t hdev_counts(const int16_t *c, size_t n, size_t m, struct avar_sum192 *acc)
{
    size_t nb = n / m, l0 = 0, l1 = 0;
    int64_t b0 = csum(c, 0, m, &l0), b1 = csum(c, m, 2 * m, &l1);
    uint64_t used = 0;
    for (size_t j = 2; j < nb; j++) {
        size_t l2 = 0;
        int64_t b2 = csum(c, j * m, (j + 1) * m, &l2);
        if (l0 + l1 + l2 == 0) {
            acc_sq(acc, b2 - 2 * b1 + b0);
            used++;
        }
        b0 = b1, b1 = b2, l0 = l1, l1 = l2;
    }
    return used;
}

/* The rate of the phase reflected at both ends (TOTDEV): c*_t, 1 - n <= t < 2n. */
static inline int64_t c_refl(const int16_t *c, size_t n, ptrdiff_t t)
{
    if (t < 0)
        return c[-t - 1];
    if ((size_t)t >= n)
        return c[2 * n - 1 - (size_t)t];
    return c[t];
}

/*
 * TOTDEV: D_i = x*_{i+m} - 2x*_i + x*_{i-m} at every centre i = 1 .. n - 1 of the reflected
 * phase, D_{i+1} = D_i + c*_{i+m} - 2c*_i + c*_{i-m}; no lost sample (checked before).
 */
static uint64_t totdev_counts(const int16_t *c, size_t n, size_t m, struct avar_sum192 *acc)
{
    ptrdiff_t pm = (ptrdiff_t)m;
    int64_t d = 0;
    for (ptrdiff_t t = 1; t <= pm; t++)
        d += c_refl(c, n, t) - c_refl(c, n, t - pm);
    for (ptrdiff_t i = 1; i < (ptrdiff_t)n; i++) {
        acc_sq(acc, d);
        d += c_refl(c, n, i + pm) - 2 * c_refl(c, n, i) + c_refl(c, n, i - pm);
    }
    return n - 1;
}

/* An exact 192-bit sum as a long double (relative error <= 2^-64). */
static long double sum192_ld(const struct avar_sum192 *a)
{
    return ldexpl((long double)a->hi, 128) + ldexpl((long double)(uint64_t)(a->lo >> 64), 64) +
           (long double)(uint64_t)a->lo;
}

/*
 * Theo1's inner sum for lag d: sum_{i < N-m} (P_i + P_{i+m} - P_{i+h-d} - P_{i+h+d})^2, with
 * h = m / 2 and P the integer phase (n + 1 points); |term| <= m max|c|, so 64-bit squares
 * in a 128-bit sum while that is below 2^31, else 128-bit squares into 192 bits.
 */
static void theo1_lag(const int64_t *p, size_t n, size_t m, size_t d, int64_t amax,
                      struct avar_sum192 *acc)
{
    size_t h = m / 2, terms = n + 1 - m;
    const int64_t *a = p + h - d, *b = p + h + d, *e = p + m;
    if ((u128)m * (u128)amax < ((u128)1 << 31)) {
        u128 s = 0;
        for (size_t i = 0; i < terms; i++) {
            int64_t v = p[i] + e[i] - a[i] - b[i];
            s += (uint64_t)(v * v);
        }
        avar_sum192_add(acc, s);
        return;
    }
    for (size_t i = 0; i < terms; i++)
        acc_sq(acc, p[i] + e[i] - a[i] - b[i]);
}

/* Theo1 of the integer phase: sum_d S_d / (h - d), in long double (compensated). */
static long double theo1_counts(const int64_t *p, size_t n, size_t m, int64_t amax)
{
    long double s = 0.0L, comp = 0.0L;
    for (size_t d = 0; d < m / 2; d++) {
        struct avar_sum192 acc = {0, 0};
        theo1_lag(p, n, m, d, amax, &acc);
        long double v = sum192_ld(&acc) / (long double)(m / 2 - d), t = s + v;
        comp += fabsl(s) >= fabsl(v) ? (s - t) + v : (v - t) + s;
        s = t;
    }
    return s + comp;
}

/* The exact sum of squares, scaled to the kind's variance and rounded once (TDEV: see h). */
static double counts_value(enum dev_kind kind, const struct avar_sum192 *acc, uint64_t m,
                           uint64_t terms, double lsb, double tau0)
{
    uint64_t s[3] = {(uint64_t)acc->lo, (uint64_t)(acc->lo >> 64), acc->hi};
    double p = lsb * tau0;
    switch (kind) {
    case DEV_MDEV:
        return avar_counts_value(s, m * m, terms, lsb);
    case DEV_HDEV:
    case DEV_OHDEV:
        return avar_counts_value(s, m, 3 * terms, lsb);
    case DEV_TDEV:
        if (isfinite(p) && p >= DBL_MIN && fma(lsb, tau0, -p) == 0.0)
            return avar_counts_value(s, m, 3 * terms, p);
        return (double)((long double)avar_counts_value(s, m, 3 * terms, lsb) * tau0 * tau0);
    default:
        return avar_counts_value(s, m, terms, lsb);
    }
}

/* One point of a kind other than ADEV, OADEV (those go to avar_counts()). */
static int counts_point(enum dev_kind kind, const int16_t *c, size_t n, double lsb, double tau0,
                        uint64_t m, int64_t amax, const int64_t *p, struct dev_point *out)
{
    struct avar_sum192 acc = {0, 0};
    uint64_t used = 0;
    size_t mm = (size_t)m;
    *out = make_point(kind, m, tau0, 0, NAN);
    if (!m_ok(kind, m, n))
        return 0;
    if ((kind == DEV_MDEV || kind == DEV_TDEV) && (u128)2 * m * m * (u128)amax >= (u128)1 << 63)
        return -ERANGE;
    if (kind == DEV_THEO1) {
        long double v = theo1_counts(p, n, mm, amax) * (long double)lsb * (long double)lsb;
        *out = make_point(kind, m, tau0, n + 1 - m, (double)(v / kind_den(kind, m, n + 1 - m)));
        return 0;
    }
    if (kind == DEV_HDEV)
        used = hdev_counts(c, n, mm, &acc);
    else if (kind == DEV_TOTDEV)
        used = totdev_counts(c, n, mm, &acc);
    else
        used = third_counts(c, n, mm, kind != DEV_OHDEV, &acc);
    *out = make_point(kind, m, tau0, used, counts_value(kind, &acc, m, used, lsb, tau0));
    return 0;
}

/* ADEV, OADEV: analysis/avar.c's exact kernels. */
static int counts_allan(enum dev_kind kind, const int16_t *c, size_t n, double lsb, double tau0,
                        const uint64_t *m, size_t nm, struct dev_point *out)
{
    struct avar_point *ap = malloc((nm ? nm : 1) * sizeof(*ap));
    if (!ap)
        return -ENOMEM;
    enum avar_estimator est = kind == DEV_ADEV ? AVAR_NON_OVERLAPPING : AVAR_OVERLAPPING;
    int err = avar_counts(c, n, lsb, tau0, est, m, nm, ap);
    for (size_t i = 0; !err && i < nm; i++)
        out[i] = make_point(kind, m[i], tau0, ap[i].clusters, ap[i].avar);
    free(ap);
    return err;
}

/* The integer phase P_k = sum_{i<k} c_i, k = 0 .. n (THEO1's workspace). */
static int64_t *counts_phase(const int16_t *c, size_t n)
{
    int64_t *p = malloc((n + 1) * sizeof(*p));
    if (!p)
        return NULL;
    p[0] = 0;
    for (size_t i = 0; i < n; i++)
        p[i + 1] = p[i] + c[i];
    return p;
}

int dev_counts(enum dev_kind kind, const int16_t *c, size_t n, double lsb, double tau0,
               const uint64_t *m, size_t nm, struct dev_point *out)
{
    int err = check_args(kind, n, c, tau0, m, nm, out);
    if (err || !isfinite(lsb) || lsb <= 0.0)
        return err ? err : -EINVAL;
    if (kind == DEV_ADEV || kind == DEV_OADEV)
        return counts_allan(kind, c, n, lsb, tau0, m, nm, out);
    bool lost;
    int64_t amax = cscan(c, n, &lost);
    if (lost && (kind == DEV_TOTDEV || kind == DEV_THEO1))
        return -EDOM;
    int64_t *p = NULL;
    if (kind == DEV_THEO1 && nm > 0 && !(p = counts_phase(c, n)))
        return -ENOMEM;
    for (size_t i = 0; !err && i < nm; i++)
        err = counts_point(kind, c, n, lsb, tau0, m[i], amax, p, &out[i]);
    free(p);
    return err;
}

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
    if (!m_ok(kind, m, r->n))
        return make_point(kind, m, tau0, 0, NAN);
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
    double var = used ? (double)(ks_val(&sq) / kind_den(kind, m, used) * g) : NAN;
    return make_point(kind, m, tau0, used, var);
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
    int err = check_args(kind, n, y, tau0, m, nm, out);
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
    int err = check_args(kind, n_phase, x, tau0, m, nm, out);
    if (err)
        return err;
    if (n_phase == 0) {
        for (size_t i = 0; i < nm; i++)
            out[i] = make_point(kind, m[i], tau0, 0, NAN);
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

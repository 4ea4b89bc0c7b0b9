/*
 * noiseid.c - lag-1 autocorrelation noise identification with the B1 / R(n) fallback
 * (see noiseid.h for the method and its references).
 *
 * One source type (rate, counts, phase) is read through struct src; the averaged series
 * is built into a scratch array, detrended, then identified. R(n) streams the second
 * differences z_k at lag m (O(1) per step, as avar.c) and their running m-sums, so it
 * needs no memory beyond the scratch.
 */
#include "analysis/noiseid.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>

#include "analysis/avar.h"

#define DELTA_STOP 0.25

enum src_kind { SRC_RATE, SRC_COUNTS, SRC_PHASE };

struct src {
    enum src_kind kind;
    const double *v;  /* rate or phase */
    const int16_t *c; /* counts */
    size_t n;
};

/* Sample i as a double; false when it is lost. */
static bool src_at(const struct src *s, size_t i, double *v)
{
    if (s->kind == SRC_COUNTS) {
        if (s->c[i] == AVAR_MISSING)
            return false;
        *v = (double)s->c[i];
        return true;
    }
    *v = s->v[i];
    return isfinite(*v);
}

/* Block means of m (rate, counts; a block with a lost sample dropped) or every m-th point
 * (phase; lost points dropped) into @out. Return: the number written. */
static size_t averaged(const struct src *s, uint64_t m, double *out)
{
    size_t k = 0;
    if (s->kind == SRC_PHASE) {
        for (size_t i = 0; i < s->n; i += m) {
            double v;
            if (src_at(s, i, &v))
                out[k++] = v;
            if (s->n - i <= m)
                break;
        }
        return k;
    }
    for (size_t b = 0; b + m <= s->n; b += m) {
        long double sum = 0.0L;
        int64_t isum = 0;
        bool ok = true;
        for (size_t i = b; i < b + m && ok; i++) {
            double v;
            ok = src_at(s, i, &v);
            if (s->kind == SRC_COUNTS)
                isum += (int64_t)v;
            else
                sum += v;
        }
        if (ok)
            out[k++] = (double)((s->kind == SRC_COUNTS ? (long double)isum : sum) / m);
    }
    return k;
}

/* Remove the least-squares polynomial of degree 1 or 2 in t = 0..n-1 (orthogonal basis
 * 1, u, u^2 - (n^2 - 1)/12 with u = t - (n - 1)/2). Return: the sum of the result (the
 * same long double sum lag1() would form: its mean pass fused here). */
static long double detrend(double *x, size_t n, int deg)
{
    long double nn = (long double)n, c = (nn * nn - 1.0L) / 12.0L, tb = (nn - 1.0L) / 2.0L;
    long double s0 = 0, s1 = 0, s2 = 0, q1 = 0, q2 = 0, sum = 0;
    for (size_t i = 0; i < n; i++) {
        long double u = (long double)i - tb, p2 = u * u - c;
        s0 += x[i];
        s1 += x[i] * u;
        s2 += x[i] * p2;
        q1 += u * u;
        q2 += p2 * p2;
    }
    long double b0 = s0 / nn, b1 = q1 > 0 ? s1 / q1 : 0, b2 = deg > 1 && q2 > 0 ? s2 / q2 : 0;
    for (size_t i = 0; i < n; i++) {
        long double u = (long double)i - tb;
        x[i] = (double)(x[i] - b0 - b1 * u - b2 * (u * u - c));
        sum += x[i];
    }
    return sum;
}

/* Lag-1 autocorrelation about the mean (Riley & Greenhall eq. 2) of @x, whose long double
 * sum is @sum; NaN for a constant. */
static double lag1(const double *x, size_t n, long double sum)
{
    long double mu = sum / (long double)n, num = 0, den = 0;
    for (size_t i = 0; i < n; i++) {
        long double a = x[i] - mu;
        den += a * a;
        if (i + 1 < n)
            num += a * (x[i + 1] - mu);
    }
    return den > 0 ? (double)(num / den) : NAN;
}

/* @x[0..n-2] = the first differences of @x. Return: their long double sum. */
static long double difference(double *x, size_t n)
{
    long double sum = 0;
    for (size_t i = 0; i + 1 < n; i++) {
        x[i] = x[i + 1] - x[i];
        sum += x[i];
    }
    return sum;
}

static int clampi(int v, int lo, int hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

/* The lag-1 result with @d differences and final @delta, for difference order @d_max. */
static void lag1_result(int d, double delta, int d_max, bool phase, struct noiseid *out)
{
    int add = phase ? 2 : 0;
    out->method = NOISEID_LAG1;
    out->d = d;
    out->stat = delta;
    out->alpha_est = -2.0 * (delta + d) + add;
    out->alpha = clampi((int)-lround(2.0 * delta) - 2 * d + add, 2 - 2 * d_max, 2);
}

/*
 * The lag-1 method for difference orders 1 .. @d_max at once: rc[j], out[j] is the result
 * with d_max = j + 1 (the series and its differences are the same for every order; an
 * order stops where it would stop alone). Return: rc[d_max - 1].
 */
static int id_lag1(double *x, size_t n, int d_max, bool phase, struct noiseid *out, int *rc)
{
    long double sum = detrend(x, n, phase ? 2 : 1);
    int d = 0, done = 0; /* orders 1..done are decided */
    while (done < d_max) {
        double r1 = lag1(x, n, sum);
        if (!isfinite(r1)) {
            for (; done < d_max; done++)
                rc[done] = -ERANGE;
            break;
        }
        double delta = r1 / (1.0 + r1);
        for (; done < d_max && (delta < DELTA_STOP || d >= done + 1 || n < 3); done++) {
            out[done] = out[d_max - 1];
            lag1_result(d, delta, done + 1, phase, &out[done]);
            rc[done] = 0;
        }
        if (done >= d_max)
            break;
        sum = difference(x, n);
        n--;
        d++;
    }
    return rc[d_max - 1];
}

double noiseid_b1_theory(uint64_t n, int mu)
{
    if (n < 2 || mu < -2 || mu > 3)
        return NAN;
    double nn = (double)n;
    if (mu == 0)
        return nn * log(nn) / (2.0 * (nn - 1.0) * log(2.0));
    return nn * (1.0 - pow(nn, mu)) / (2.0 * (nn - 1.0) * (1.0 - pow(2.0, mu)));
}

/* B1 for real mu (continuous in mu; the mu = 0 limit within 1e-9 of it). */
static double b1_real(double nn, double mu)
{
    if (fabs(mu) < 1e-9)
        return nn * log(nn) / (2.0 * (nn - 1.0) * log(2.0));
    return nn * (1.0 - pow(nn, mu)) / (2.0 * (nn - 1.0) * (1.0 - pow(2.0, mu)));
}

/* mu solving B1(N, mu) = b on [-2, 1] (B1 increases with mu), clamped to the ends. */
static double b1_solve(double nn, double b)
{
    double lo = -2.0, hi = 1.0;
    if (b <= b1_real(nn, lo))
        return lo;
    if (b >= b1_real(nn, hi))
        return hi;
    for (int i = 0; i < 60; i++) {
        double mid = 0.5 * (lo + hi);
        if (b1_real(nn, mid) < b)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* The second difference z_k at lag m, streamed: rate/counts by the O(1) update. */
struct zs {
    const struct src *s;
    uint64_t m;
    size_t k;
    long double z;
};

static bool z_init(struct zs *z, const struct src *s, uint64_t m, size_t k)
{
    z->s = s;
    z->m = m;
    z->k = k;
    z->z = 0.0L;
    double v;
    if (s->kind == SRC_PHASE) {
        double a, b;
        if (!src_at(s, k, &a) || !src_at(s, k + m, &b) || !src_at(s, k + 2 * m, &v))
            return false;
        z->z = (long double)v - 2.0L * b + a;
        return true;
    }
    for (size_t i = k; i < k + 2 * m; i++) {
        if (!src_at(s, i, &v))
            return false;
        z->z += i < k + m ? -(long double)v : (long double)v;
    }
    return true;
}

static bool z_next(struct zs *z)
{
    size_t k = z->k;
    if (z->s->kind == SRC_PHASE)
        return z_init(z, z->s, z->m, k + 1);
    double a, b, c;
    if (!src_at(z->s, k, &a) || !src_at(z->s, k + z->m, &b) || !src_at(z->s, k + 2 * z->m, &c))
        return false;
    z->z += (long double)c - 2.0L * b + a;
    z->k = k + 1;
    return true;
}

/* R(n) = MVAR / AVAR (overlapping) at m; NaN when a sample is lost or too few points. */
static double rn_ratio(const struct src *s, uint64_t m)
{
    /* phase points: n (phase) or n + 1 (rate: x_0 = 0, x_{i+1} = x_i + y_i) */
    size_t np = s->kind == SRC_PHASE ? s->n : s->n + 1;
    if (np < 3 || m > np / 3)
        return NAN;
    size_t ca = np - 2 * m, cm = np - 3 * m + 1;
    struct zs lead, lag;
    long double sa = 0, smod = 0, run = 0;
    if (!z_init(&lead, s, m, 0) || !z_init(&lag, s, m, 0))
        return NAN;
    for (size_t k = 0; k < ca; k++) { /* lead at z_k, lag at z_{k-m} */
        sa += lead.z * lead.z;
        run += lead.z;
        if (k >= m) {
            run -= lag.z;
            if (!z_next(&lag))
                return NAN;
        }
        if (k + 1 >= m)
            smod += run * run;
        if (k + 1 < ca && !z_next(&lead))
            return NAN;
    }
    if (!(sa > 0))
        return NAN;
    return (double)(smod * (long double)ca / ((long double)m * m * (long double)cm * sa));
}

static double rn_flicker(uint64_t m)
{
    const double pi = 3.14159265358979323846;
    double mvar = 3.0 * log(256.0 / 27.0) / (8.0 * pi * pi);
    double avar = (1.038 + 3.0 * log(pi * (double)m)) / (4.0 * pi * pi);
    return mvar / avar;
}

/*
 * Split PM by R(n): white PM (1/m) against flicker PM (rn_flicker), the boundary their
 * geometric mean; above the geometric mean of flicker PM's and white FM's (1/2) R(n), the
 * data are not PM at all: B1 (from few averages) erred, and white FM, B1's next class, is
 * taken (R(n) uses every sample, B1 only N averages).
 */
static int id_rn(const struct src *s, uint64_t m, struct noiseid *out)
{
    double rn = rn_ratio(s, m), rw = 1.0 / (double)m, rf = rn_flicker(m);
    out->rn = rn;
    if (!isfinite(rn) || !(rf > rw) || !(rf < 0.5))
        return -ERANGE;
    out->method = NOISEID_B1_RN;
    if (rn > sqrt(rf * 0.5)) {
        out->alpha = 0;
        out->alpha_est = 0.0;
        return 0;
    }
    double t = (log(rn) - log(rf)) / (log(rw) - log(rf)); /* 0 flicker, 1 white */
    out->alpha = t >= 0.5 ? 2 : 1;
    out->alpha_est = 1.0 + fmin(1.0, fmax(0.0, t));
    return 0;
}

/* The B1 ratio of the N frequency averages @y (phase: differences of the decimated
 * points, computed here in place). */
static int id_b1(const struct src *s, uint64_t m, double *y, size_t n, bool phase,
                 struct noiseid *out)
{
    if (phase) {
        for (size_t i = 0; i + 1 < n; i++)
            y[i] = y[i + 1] - y[i];
        n = n > 0 ? n - 1 : 0;
    }
    if (n < NOISEID_MIN_B1)
        return -ERANGE;
    long double mu = 0, sv = 0, av = 0;
    for (size_t i = 0; i < n; i++)
        mu += y[i];
    mu /= (long double)n;
    for (size_t i = 0; i < n; i++) {
        sv += (y[i] - mu) * (y[i] - mu);
        if (i + 1 < n)
            av += ((long double)y[i + 1] - y[i]) * ((long double)y[i + 1] - y[i]);
    }
    if (!(av > 0))
        return -ERANGE;
    double b1 = (double)((sv / (n - 1)) / (av / (2.0L * (n - 1)))), nn = (double)n;
    int best = -2;
    for (int mu_i = -1; mu_i <= 1; mu_i++) {
        double edge = sqrt(noiseid_b1_theory(n, mu_i - 1) * noiseid_b1_theory(n, mu_i));
        if (b1 > edge)
            best = mu_i;
    }
    out->stat = b1;
    out->method = NOISEID_B1;
    out->alpha = -best - 1;
    out->alpha_est = -1.0 - b1_solve(nn, b1);
    return best == -2 ? id_rn(s, m, out) : 0;
}

/* Every difference order 1 .. @d_max at @m from one averaging: rc[j], out[j] for order
 * j + 1 (out[j] reset here). Return: rc[d_max - 1]. */
static int identify_orders(const struct src *s, uint64_t m, int d_max, struct noiseid *out, int *rc)
{
    if (!out || m == 0 || d_max < 1 || d_max > 3 || (s->n > 0 && !s->v && !s->c))
        return -EINVAL;
    for (int j = 0; j < d_max; j++)
        out[j] = (struct noiseid){
            .alpha = 0, .alpha_est = NAN, .method = NOISEID_NONE, .rn = NAN, .stat = NAN};
    bool phase = s->kind == SRC_PHASE;
    size_t cap = s->n / m + 1;
    double *x = malloc(cap * sizeof *x);
    if (!x)
        return -ENOMEM;
    size_t n = averaged(s, m, x);
    for (int j = 0; j < d_max; j++)
        out[j].points = n;
    if (n >= NOISEID_MIN_LAG1) {
        id_lag1(x, n, d_max, phase, out, rc);
    } else {
        rc[0] = id_b1(s, m, x, n, phase, &out[0]);
        for (int j = 1; j < d_max; j++) {
            out[j] = out[0];
            rc[j] = rc[0];
        }
    }
    free(x);
    for (int j = 0; j < d_max; j++)
        if (rc[j] != 0) {
            out[j].method = NOISEID_NONE;
            out[j].alpha_est = NAN;
        }
    return rc[d_max - 1];
}

static int identify(const struct src *s, uint64_t m, int d_max, struct noiseid *out)
{
    struct noiseid all[3];
    int rc[3];
    if (!out || d_max < 1 || d_max > 3)
        return -EINVAL;
    int err = identify_orders(s, m, d_max, all, rc);
    if (err != -EINVAL)
        *out = all[d_max - 1];
    return err;
}

int noiseid_rate(const double *y, size_t n, uint64_t m, int d_max, struct noiseid *out)
{
    struct src s = {SRC_RATE, y, NULL, n};
    return identify(&s, m, d_max, out);
}

int noiseid_counts(const int16_t *c, size_t n, uint64_t m, int d_max, struct noiseid *out)
{
    struct src s = {SRC_COUNTS, NULL, c, n};
    return identify(&s, m, d_max, out);
}

int noiseid_phase(const double *x, size_t n, uint64_t m, int d_max, struct noiseid *out)
{
    struct src s = {SRC_PHASE, x, NULL, n};
    return identify(&s, m, d_max, out);
}

int noiseid_memo_get(struct noiseid_memo *memo, const int16_t *c, const double *y, const double *x,
                     size_t n, uint64_t m, int d_max, struct noiseid *out)
{
    const void *data = c ? (const void *)c : y ? (const void *)y : (const void *)x;
    if (!memo || !out || d_max < 2 || d_max > 3 || !data)
        return -EINVAL;
    if (memo->data != data || memo->n != n || memo->phase != (x != NULL && data == x)) {
        memo->len = 0; /* another record: forget the old one */
        memo->data = data;
        memo->n = n;
        memo->phase = x != NULL && data == x;
    }
    for (size_t i = 0; i < memo->len; i++)
        if (memo->e[i].m == m) {
            *out = memo->e[i].id[d_max - 2];
            return memo->e[i].rc[d_max - 2];
        }
    struct src s = {c             ? SRC_COUNTS
                    : memo->phase ? SRC_PHASE
                                  : SRC_RATE,
                    c ? NULL : (const double *)data, c, n};
    struct noiseid all[3];
    int rc[3];
    int err = identify_orders(&s, m, 3, all, rc);
    if (err == -EINVAL || err == -ENOMEM) {
        *out = all[d_max - 1];
        return err;
    }
    if (memo->len == memo->cap) {
        size_t cap = memo->cap ? 2 * memo->cap : 32;
        struct noiseid_memo_entry *e = realloc(memo->e, cap * sizeof *e);
        if (!e)
            return -ENOMEM;
        memo->e = e;
        memo->cap = cap;
    }
    struct noiseid_memo_entry *e = &memo->e[memo->len++];
    *e = (struct noiseid_memo_entry){m, {rc[1], rc[2]}, {all[1], all[2]}};
    *out = all[d_max - 1];
    return rc[d_max - 1];
}

void noiseid_memo_free(struct noiseid_memo *memo)
{
    if (!memo)
        return;
    free(memo->e);
    *memo = (struct noiseid_memo){0};
}

int noiseid_dmax(enum dev_kind k)
{
    if (k == DEV_HDEV || k == DEV_OHDEV)
        return 3;
    return (unsigned)k < DEV_KINDS ? 2 : 0;
}

const char *noiseid_method_name(enum noiseid_method method)
{
    switch (method) {
    case NOISEID_NONE:
        return "none";
    case NOISEID_LAG1:
        return "lag1";
    case NOISEID_B1:
        return "b1";
    case NOISEID_B1_RN:
        return "b1+rn";
    }
    return "?";
}

/*
 * stationarity.c - zero offset, trend, moving average and segment KS tests of one record
 * (stationarity.h has the methods and their reasons).
 */
#include "analysis/stationarity.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>

#include "analysis/fit.h"
#include "core/terms.h"

#define HIST_BINS    65536
#define HIST_OFFSET  32768
#define MAX_GRID     64
#define KS_SWITCH    1.18 /* below: the theta-function form of Q_KS */
#define KS_MAX_TERMS 100
#define RAMP_CHI2    6.6348966010212145 /* chi2_{0.99}(1): the ramp term's significance */
#define BIT_N        TERM_BIT(TERM_N)
#define BIT_K        TERM_BIT(TERM_K)
#define BIT_R        TERM_BIT(TERM_R)

/* The record, read-only. */
struct record {
    const int16_t *c;
    size_t n;
    double lsb, tau0;
};

/* Value histogram of one segment's valid counts, bins [lo, hi] in use. */
struct hist {
    size_t *h;
    int lo, hi;
    size_t total;
};

/* Variance of an estimator sum_i w_i y_i: white_f * sigma_w^2 + walk_f * step^2. */
struct var_factors {
    double white_f, walk_f;
};

static int resolve_options(const struct stationarity_options *opt, size_t n,
                           struct stationarity_result *res)
{
    struct stationarity_options o = opt ? *opt : (struct stationarity_options){0};

    if (o.segments == 0)
        o.segments = STATIONARITY_DEFAULT_SEGMENTS;
    if (o.window == 0)
        o.window = n / 100 > 0 ? n / 100 : 1;
    if (o.confidence == 0.0)
        o.confidence = STATIONARITY_DEFAULT_CONFIDENCE;
    if (o.alpha == 0.0)
        o.alpha = STATIONARITY_DEFAULT_ALPHA;
    if (o.ks_stride == 0)
        o.ks_stride = 1;
    if (o.segments < 2 || o.segments > STATIONARITY_MAX_SEGMENTS)
        return -EINVAL;
    if (!(o.confidence > 0.0 && o.confidence < 1.0) || !(o.alpha > 0.0 && o.alpha < 1.0))
        return -EINVAL;
    if (n > 0 && o.window > n)
        return -EINVAL;
    res->segments = o.segments;
    res->window = o.window;
    res->confidence = o.confidence;
    res->alpha = o.alpha;
    res->alpha_pair = o.alpha / (double)(o.segments - 1);
    res->ks_stride = o.ks_stride;
    return 0;
}

/* Segment bounds, valid counts and means; the record's exact integer mean. */
static int segments(const struct record *r, struct stationarity_result *res)
{
    int64_t total = 0;

    for (unsigned s = 0; s < res->segments; s++) {
        struct stationarity_segment *g = &res->seg[s];
        size_t end = (size_t)((uint64_t)(s + 1) * r->n / res->segments);
        int64_t sum = 0;
        g->start = (size_t)((uint64_t)s * r->n / res->segments);
        g->len = end - g->start;
        for (size_t i = g->start; i < end; i++) {
            if (r->c[i] != AVAR_MISSING) {
                sum += r->c[i];
                g->valid++;
            }
        }
        if (g->valid < 2)
            return -EDOM;
        g->mean_dps = (double)((long double)sum / (long double)g->valid) * r->lsb;
        total += sum;
        res->n_valid += g->valid;
    }
    res->n_missing = r->n - res->n_valid;
    res->mean_dps = (double)((long double)total / (long double)res->n_valid) * r->lsb;
    return 0;
}

/* Least squares on centred time; *ibar and *sxx (index units) for the slope weights. */
static void regression(const struct record *r, struct stationarity_result *res, double *ibar,
                       double *sxx)
{
    long double si = 0.0L, sxy = 0.0L, sxx_l = 0.0L;
    double ybar = res->mean_dps / r->lsb; /* counts */

    for (size_t i = 0; i < r->n; i++)
        if (r->c[i] != AVAR_MISSING)
            si += (long double)i;
    *ibar = (double)(si / (long double)res->n_valid);
    for (size_t i = 0; i < r->n; i++) {
        if (r->c[i] == AVAR_MISSING)
            continue;
        double d = (double)i - *ibar;
        sxx_l += (long double)d * d;
        sxy += (long double)d * ((double)r->c[i] - ybar);
    }
    *sxx = (double)sxx_l;
    res->slope_dps2 = (double)(sxy / sxx_l) * r->lsb / r->tau0;
    res->intercept_dps = res->mean_dps - res->slope_dps2 * *ibar * r->tau0;
}

/* Variance of the valid samples about the fitted line, (deg/s)^2 (n_valid - 2 dof). */
static double residual_variance(const struct record *r, const struct stationarity_result *res)
{
    long double ss = 0.0L;

    for (size_t i = 0; i < r->n; i++) {
        if (r->c[i] == AVAR_MISSING)
            continue;
        double d =
            (double)r->c[i] * r->lsb - res->intercept_dps - res->slope_dps2 * (double)i * r->tau0;
        ss += (long double)d * d;
    }
    return res->n_valid > 2 ? (double)(ss / (long double)(res->n_valid - 2)) : 0.0;
}

/* fit_nnls() of the terms in @mask to the curve. */
static int fit_mask(const struct avar_point *pts, size_t nm, const struct record *r, unsigned mask,
                    struct fit_result *fr)
{
    struct fit_options fo = {.mask = mask, .n_samples = r->n, .est = AVAR_OVERLAPPING};
    return fit_nnls(pts, nm, r->tau0, &fo, fr);
}

/* N + K (N alone when short); 1: not fittable (too few points, a constant curve). */
static int fit_noise(const struct avar_point *pts, size_t nm, const struct record *r,
                     struct fit_result *fr)
{
    int err = fit_mask(pts, nm, r, BIT_N | BIT_K, fr);
    if (err == -EDOM || err == -ERANGE)
        err = fit_mask(pts, nm, r, BIT_N, fr);
    return err == -EDOM || err == -ERANGE ? 1 : err;
}

/* Is a ramp significant: R > 0 and chi2 falls by >= RAMP_CHI2 against the N + K fit? */
static int ramp_significant(const struct avar_point *pts, size_t nm, const struct record *r,
                            const struct fit_result *nk, struct fit_result *nkr)
{
    int err = fit_mask(pts, nm, r, BIT_N | BIT_K | BIT_R, nkr);
    if (err == -EDOM || err == -ERANGE)
        return 0;
    if (err)
        return err;
    return nkr->coef[TERM_R] > 0.0 && nk->chi2 - nkr->chi2 >= RAMP_CHI2;
}

/* The AVAR curve of the least-squares residuals (lost samples NaN). */
static int residual_curve(const struct record *r, const struct stationarity_result *res,
                          const uint64_t *m, size_t nm, struct avar_point *pts)
{
    double *y = malloc(r->n * sizeof *y);
    if (!y)
        return -ENOMEM;
    for (size_t i = 0; i < r->n; i++) {
        double fit = res->intercept_dps + res->slope_dps2 * (double)i * r->tau0;
        y[i] = r->c[i] == AVAR_MISSING ? NAN : (double)r->c[i] * r->lsb - fit;
    }
    int err = avar_rate(y, r->n, r->tau0, AVAR_OVERLAPPING, m, nm, pts);
    free(y);
    return err;
}

/* The noise model behind the intervals (stationarity.h): N, K and the ramp decision. */
static int noise_model(const struct record *r, struct stationarity_result *res)
{
    uint64_t m[MAX_GRID];
    struct avar_point pts[MAX_GRID];
    struct fit_result nk, nkr;
    size_t nm =
        avar_grid(AVAR_GRID_OCTAVE, 0, avar_default_m_max(r->n, AVAR_OVERLAPPING), m, MAX_GRID);
    nm = nm > MAX_GRID ? MAX_GRID : nm;
    int err = avar_counts(r->c, r->n, r->lsb, r->tau0, AVAR_OVERLAPPING, m, nm, pts);
    if (err)
        return err;
    err = fit_noise(pts, nm, r, &nk);
    if (err == 0) {
        err = ramp_significant(pts, nm, r, &nk, &nkr);
        if (err == 1) {
            res->noise_ramp = true;
            res->noise_r = nkr.coef[TERM_R];
            err = residual_curve(r, res, m, nm, pts);
            err = err ? err : fit_noise(pts, nm, r, &nk);
        }
    }
    if (err < 0)
        return err;
    if (err == 1) { /* no usable curve: white noise of the residual variance */
        res->noise_n = sqrt(residual_variance(r, res) * r->tau0);
        return 0;
    }
    res->noise_n = nk.coef[TERM_N];
    res->noise_k = nk.coef[TERM_K];
    return 0;
}

/*
 * Variance factors of the estimator sum over valid i of w_i y_i, w_i = a + b i:
 * white_f = sum w_i^2; walk_f = sum_{j=0}^{n-1} (sum_{valid i >= j} w_i)^2.
 */
static struct var_factors var_factors(const struct record *r, double a, double b)
{
    long double s2 = 0.0L, tail = 0.0L, walk = 0.0L;

    for (size_t j = r->n; j-- > 0;) {
        if (r->c[j] != AVAR_MISSING) {
            long double w = (long double)a + (long double)b * (long double)j;
            s2 += w * w;
            tail += w;
        }
        walk += tail * tail;
    }
    return (struct var_factors){(double)s2, (double)walk};
}

/* Interval of an estimate with variance from the noise model: se and [lo, hi]. */
static void interval(double est, struct var_factors f, const struct stationarity_result *res,
                     double tau0, double scale, double *se, double *lo, double *hi)
{
    double white = res->noise_n * res->noise_n / tau0; /* per-sample variance, (deg/s)^2 */
    double step = res->noise_k * res->noise_k * tau0;  /* walk step variance, (deg/s)^2 */
    double var = white * f.white_f + step * f.walk_f;
    double z = gsl_cdf_ugaussian_Pinv(0.5 + 0.5 * res->confidence);

    *se = sqrt(var) * scale;
    *lo = est - z * *se;
    *hi = est + z * *se;
}

static void intervals(const struct record *r, struct stationarity_result *res, double ibar,
                      double sxx)
{
    struct var_factors fm = var_factors(r, 1.0 / (double)res->n_valid, 0.0);
    struct var_factors fs = var_factors(r, -ibar / sxx, 1.0 / sxx);

    interval(res->mean_dps, fm, res, r->tau0, 1.0, &res->mean_se_dps, &res->mean_lo_dps,
             &res->mean_hi_dps);
    /* slope weights are per sample index: deg/s per sample -> deg/s^2 */
    interval(res->slope_dps2, fs, res, r->tau0, 1.0 / r->tau0, &res->slope_se_dps2,
             &res->slope_lo_dps2, &res->slope_hi_dps2);
}

/* Add (sign +1) or remove (-1) the samples [from, to) to a window sum. */
static void window_update(const int16_t *c, size_t from, size_t to, int sign, int64_t *sum,
                          size_t *cnt)
{
    for (size_t i = from; i < to; i++) {
        if (c[i] == AVAR_MISSING)
            continue;
        *sum += sign * (int64_t)c[i];
        *cnt = sign > 0 ? *cnt + 1 : *cnt - 1;
    }
}

static void moving_average(const struct record *r, struct stationarity_result *res)
{
    size_t w = res->window, span = r->n - w;
    size_t pts = span < STATIONARITY_CURVE_MAX ? span + 1 : STATIONARITY_CURVE_MAX;
    size_t lo = 0, hi = 0, cnt = 0;
    int64_t sum = 0;

    for (size_t k = 0; k < pts; k++) {
        size_t s = pts == 1 ? 0 : (size_t)((uint64_t)k * span / (pts - 1));
        window_update(r->c, lo, s < hi ? s : hi, -1, &sum, &cnt);
        lo = s;
        hi = hi > s ? hi : s;
        window_update(r->c, hi, s + w, +1, &sum, &cnt);
        hi = s + w;
        res->curve_t_s[k] = ((double)s + 0.5 * (double)(w - 1)) * r->tau0;
        res->curve_dps[k] = cnt ? (double)sum / (double)cnt * r->lsb : NAN;
    }
    res->curve_len = pts;
}

/* The histogram of every stride-th sample of [from, to); -EDOM: fewer than 2 valid. */
static int hist_fill(struct hist *h, const int16_t *c, size_t from, size_t to, size_t stride)
{
    if (h->lo <= h->hi)
        memset(h->h + h->lo, 0, (size_t)(h->hi - h->lo + 1) * sizeof *h->h);
    h->lo = HIST_BINS;
    h->hi = -1;
    h->total = 0;
    for (size_t i = from; i < to; i += stride) {
        if (c[i] == AVAR_MISSING)
            continue;
        int b = c[i] + HIST_OFFSET;
        h->h[b]++;
        h->total++;
        h->lo = b < h->lo ? b : h->lo;
        h->hi = b > h->hi ? b : h->hi;
    }
    return h->total < 2 ? -EDOM : 0;
}

/* D = max over values of |F1 - F2|, compared after each distinct value (ties exact). */
static double ks_statistic(const struct hist *a, const struct hist *b)
{
    int lo = a->lo < b->lo ? a->lo : b->lo, hi = a->hi > b->hi ? a->hi : b->hi;
    long double na = (long double)a->total, nb = (long double)b->total, best = 0.0L;
    size_t ca = 0, cb = 0;

    for (int v = lo; v <= hi; v++) {
        ca += a->h[v];
        cb += b->h[v];
        long double diff = fabsl((long double)ca * nb - (long double)cb * na);
        best = diff > best ? diff : best;
    }
    return (double)(best / (na * nb));
}

static int ks_pairs(const struct record *r, struct stationarity_result *res)
{
    size_t *mem = calloc(2 * (size_t)HIST_BINS, sizeof *mem);
    if (!mem)
        return -ENOMEM;
    struct hist h[2] = {{mem, HIST_BINS, -1, 0}, {mem + HIST_BINS, HIST_BINS, -1, 0}};
    const struct stationarity_segment *g = res->seg;
    size_t st = res->ks_stride;

    int err = hist_fill(&h[0], r->c, g[0].start, g[0].start + g[0].len, st);
    for (unsigned s = 1; err == 0 && s < res->segments; s++) {
        struct hist *prev = &h[(s - 1) & 1u], *cur = &h[s & 1u];
        err = hist_fill(cur, r->c, g[s].start, g[s].start + g[s].len, st);
        res->pair[s - 1].d = ks_statistic(prev, cur);
        res->pair[s - 1].p = stationarity_ks_pvalue(res->pair[s - 1].d, prev->total, cur->total);
    }
    free(mem);
    return err;
}

static void verdict(struct stationarity_result *res)
{
    unsigned worst = 0;

    for (unsigned k = 1; k + 1 < res->segments; k++)
        if (res->pair[k].p < res->pair[worst].p)
            worst = k;
    double p = res->pair[worst].p;
    res->stationary = p >= res->alpha_pair;
    if (res->stationary)
        snprintf(res->reason, sizeof res->reason,
                 "every segment pair: KS p >= %.3g (lowest %.3g, segment %u vs %u)",
                 res->alpha_pair, p, worst + 1, worst + 2);
    else
        snprintf(res->reason, sizeof res->reason, "segment %u vs %u: KS p = %.3g < %.3g", worst + 1,
                 worst + 2, p, res->alpha_pair);
}

static int analyze(const struct record *r, const struct stationarity_options *opt,
                   struct stationarity_result *res)
{
    int err = resolve_options(opt, r->n, res);
    if (err)
        return err;
    if (r->n < 2 * (size_t)res->segments)
        return -EDOM;
    err = segments(r, res);
    if (err)
        return err;
    double ibar, sxx;
    regression(r, res, &ibar, &sxx);
    err = noise_model(r, res);
    if (err)
        return err;
    intervals(r, res, ibar, sxx);
    moving_average(r, res);
    err = ks_pairs(r, res);
    if (err)
        return err;
    verdict(res);
    return 0;
}

int stationarity_analyze(const int16_t *c, size_t n, double lsb, double tau0,
                         const struct stationarity_options *opt, struct stationarity_result *res)
{
    if (!res)
        return -EINVAL;
    memset(res, 0, sizeof *res);
    if (!c || !(isfinite(lsb) && lsb > 0.0) || !(isfinite(tau0) && tau0 > 0.0))
        return -EINVAL;
    const struct record r = {c, n, lsb, tau0};
    int err = analyze(&r, opt, res);
    if (err)
        memset(res, 0, sizeof *res);
    return err;
}

double stationarity_ks_q(double lambda)
{
    if (isnan(lambda))
        return NAN;
    if (lambda <= 0.0)
        return 1.0;
    double sum = 0.0;
    if (lambda < KS_SWITCH) {
        double a = M_PI * M_PI / (8.0 * lambda * lambda);
        for (int k = 1; k <= KS_MAX_TERMS; k++) {
            double t = exp(-(double)((2 * k - 1) * (2 * k - 1)) * a);
            sum += t;
            if (t <= 1e-17 * sum)
                break;
        }
        double q = 1.0 - sqrt(2.0 * M_PI) / lambda * sum;
        return q < 0.0 ? 0.0 : q > 1.0 ? 1.0 : q;
    }
    for (int k = 1; k <= KS_MAX_TERMS; k++) {
        double t = exp(-2.0 * (double)k * (double)k * lambda * lambda);
        sum += (k & 1) ? t : -t;
        if (t < 1e-17 * sum)
            break;
    }
    double q = 2.0 * sum;
    return q < 0.0 ? 0.0 : q > 1.0 ? 1.0 : q;
}

double stationarity_ks_pvalue(double d, size_t n1, size_t n2)
{
    if (n1 == 0 || n2 == 0 || !(d >= 0.0 && d <= 1.0))
        return NAN;
    double ne = (double)n1 * (double)n2 / ((double)n1 + (double)n2), se = sqrt(ne);
    return stationarity_ks_q((se + 0.12 + 0.11 / se) * d);
}

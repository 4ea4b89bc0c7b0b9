/*
 * bootstrap.c - parametric-bootstrap intervals of the fitted coefficients (bootstrap.h).
 */
#include "analysis/bootstrap.h"

#include <errno.h>
#include <stdbool.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_sort.h>

#include "sim/adis.h"
#include "core/j1939.h"
#include "sim/noise.h"
#include "core/readout.h"
#include "analysis/gof.h"
#include "analysis/slope.h"

#define BOOT_BLOCK 65536 /* samples generated at a time for a counts replica */

/*
 * A record that went through the SENS_AVG filter is re-simulated through the same device
 * model (adis.h), so that the replicas are filtered as the record was. The device needs
 * the range code of the record's LSB. NULL with errno EINVAL when no range has that LSB.
 */
static struct adis *filtered_device(const struct bootstrap_setup *s)
{
    double lsb = s->device_lsb > 0.0 ? s->device_lsb : s->lsb;

    for (unsigned code = 1; code <= 4; code <<= 1) {
        if (frame_range_lsb(code) == lsb) {
            struct adis_config ac = {.range_code = code,
                                     .sat_counts = s->sat_counts,
                                     .filter_m = s->fit.filter_m,
                                     .temp_c = 25.0};
            return adis_create(&ac);
        }
    }
    errno = EINVAL;
    return NULL;
}

/* A neutral device whose only use is its SENS_AVG filter of 2^M taps (adis_filter_rate). */
static struct adis *rate_filter(unsigned filter_m)
{
    /* sat_counts at its largest: no saturation, only the filter is used */
    struct adis_config ac = {.range_code = FRAME_RANGE_320,
                             .sat_counts = ADIS_SAT_MAX,
                             .filter_m = filter_m,
                             .temp_c = 25.0};
    return adis_create(&ac);
}

static int device_counts(struct adis *dev, double rate, int *over)
{
    struct frame_raw f;
    adis_step(dev, rate, &f);
    *over = (f.status & FRAME_ST_OVER_RANGE) != 0;
    return frame_gyro_counts(f.gyro_out);
}

/* Device counts @v as the J1939 ARI encoder sends them: 1/128 deg/s counts; beyond
 * +-250 deg/s clamped with FOM 2, which the stream stores as missing (*over). */
static int ari_requantize(int v, double device_lsb, int *over)
{
    double dps = v * device_lsb;

    if (fabs(dps) > J1939_RATE_CLAMP_DPS)
        *over = 1;
    return j1939_rate_counts(j1939_rate_raw(dps));
}

/*
 * A record of host reads (s->fit.decim): the replica is simulated at the internal rate,
 * block by block into @blk (BOOT_BLOCK), through the device (filter and rounding) for a
 * counts record, and read at K(j) as gyro-sim reads it (readout.h); a rate record takes
 * the internal rates as they are. Into @c (counts) or @rate (n reads).
 */
static int replica_reads(const struct bootstrap_setup *s, struct noise *g, int16_t *c, double *rate,
                         double *blk)
{
    const struct model_decim *d = s->fit.decim;
    struct adis *dev = s->pattern && s->fit.filter_m ? filtered_device(s) : NULL;
    size_t used = BOOT_BLOCK;
    uint64_t k = 0;
    double x = 0.0;
    int v = 0, over = 0;

    if (s->pattern && s->fit.filter_m && !dev)
        return -errno;
    for (size_t j = 0; j < s->n; j++) {
        for (uint64_t want = readout_sample(d->int_hz, d->read_hz, j); k <= want; k++) {
            if (used == BOOT_BLOCK) {
                noise_fill(g, blk, BOOT_BLOCK);
                used = 0;
            }
            x = blk[used++];
            if (s->pattern)
                v = dev ? device_counts(dev, x, &over)
                        : adis_quantize(x, s->lsb, s->sat_counts, &over);
        }
        if (s->pattern)
            c[j] = (s->pattern[j] == AVAR_MISSING || over) ? AVAR_MISSING : (int16_t)v;
        else
            rate[j] = isnan(s->rate_pattern[j]) ? NAN : x;
    }
    adis_destroy(dev);
    return 0;
}

/*
 * The replica's Allan variance. A counts record is generated block by block and rounded
 * into @c (2 bytes per sample: the replica never holds its rates); a rate record needs
 * the whole rate array (8 bytes per sample).
 */
static int replica_avar(const struct bootstrap_setup *s, struct noise *g, int16_t *c, double *rate,
                        double *blk, struct avar_point *pts)
{
    int over;

    if (s->fit.decim) {
        int err = replica_reads(s, g, c, rate, blk);
        if (err)
            return err;
        return s->pattern ? avar_counts(c, s->n, s->lsb, s->tau0, s->fit.est, s->m, s->nm, pts)
                          : avar_rate(rate, s->n, s->tau0, s->fit.est, s->m, s->nm, pts);
    }
    if (!s->pattern) {
        /* a filtered rate record: the replica goes through the same SENS_AVG filter */
        struct adis *flt = s->fit.filter_m ? rate_filter(s->fit.filter_m) : NULL;
        if (s->fit.filter_m && !flt)
            return -ENOMEM;
        noise_fill(g, rate, s->n);
        for (size_t i = 0; i < s->n; i++) {
            if (flt)
                rate[i] = adis_filter_rate(flt, rate[i]);
            if (isnan(s->rate_pattern[i]))
                rate[i] = NAN;
        }
        adis_destroy(flt);
        return avar_rate(rate, s->n, s->tau0, s->fit.est, s->m, s->nm, pts);
    }
    struct adis *dev = s->fit.filter_m ? filtered_device(s) : NULL;
    if (s->fit.filter_m && !dev)
        return -errno;
    for (size_t i0 = 0; i0 < s->n; i0 += BOOT_BLOCK) {
        size_t k = s->n - i0 < BOOT_BLOCK ? s->n - i0 : BOOT_BLOCK;
        noise_fill(g, rate, k);
        for (size_t i = 0; i < k; i++) {
            double dlsb = s->device_lsb > 0.0 ? s->device_lsb : s->lsb;
            int v = dev ? device_counts(dev, rate[i], &over)
                        : adis_quantize(rate[i], dlsb, s->sat_counts, &over);
            if (s->device_lsb > 0.0)
                v = ari_requantize(v, s->device_lsb, &over);
            c[i0 + i] = (s->pattern[i0 + i] == AVAR_MISSING || over) ? AVAR_MISSING : (int16_t)v;
        }
    }
    adis_destroy(dev);
    return avar_counts(c, s->n, s->lsb, s->tau0, s->fit.est, s->m, s->nm, pts);
}

/* One replica: simulate the fitted model, estimate it the original way into @out. */
static int replica(const struct bootstrap_setup *s, const struct noise_params *np, unsigned rep,
                   int16_t *c, double *rate, double *blk, struct avar_point *pts,
                   struct fit_result *out)
{
    struct noise *g = noise_create(np, s->seed, rep);
    unsigned found;
    int err;

    if (!g)
        return -errno;
    err = replica_avar(s, g, c, rate, blk, pts);
    noise_destroy(g);
    if (err)
        return err;
    if (s->method == BOOTSTRAP_NNLS)
        return fit_nnls(pts, s->nm, s->tau0, &s->fit, out);
    memset(out, 0, sizeof *out);
    return slope_estimate(pts, s->nm, s->fit.mask, out->coef, &found);
}

/*
 * The p quantile of @n replica values as the order statistic of 1-based rank (n + 1) p,
 * interpolated linearly between neighbours and clamped to [1, n]. For a replica value
 * exchangeable with the record's, P(record's < the k-th order statistic) = k / (n + 1),
 * so this rank puts exactly p below it. The usual (n - 1) p + 1 (GSL's
 * gsl_stats_quantile_from_sorted_data, type 7) lies inside it and shrinks the coverage of
 * a conf interval to conf (n - 1) / (n + 1): 93.1 % instead of 95 % with 100 replicas,
 * 94.1 % with 200 (quick scene, 1000 seeds, 100 replicas: N 93.1-93.3 %, K 93.5-94.2 %;
 * with this rank N 95.0-95.1 %, K 95.1-95.6 %). When (n + 1) p < 1 the nominal level cannot be
 * reached (the extreme replica is used): that needs n >= 2 / (1 - conf) - 1 replicas, 79 at 95 %.
 */
static double quantile(double *v, size_t n, double p)
{
    double h = (double)(n + 1) * p;

    gsl_sort(v, 1, n);
    if (!(h > 1.0))
        return v[0];
    if (h >= (double)n)
        return v[n - 1];
    size_t i = (size_t)h; /* 1 <= i < n: between v[i - 1] and v[i] */
    return v[i - 1] + (h - (double)i) * (v[i] - v[i - 1]);
}

/*
 * The p quantile of @n replica values (sorted) where the replicas are too few for it:
 * (n + 1) p < 1 below the smallest or (n + 1) p > n above the largest (a family-wise
 * verdict level, analyze.h: 99.66 % two-sided needs 585 replicas). The extreme order
 * statistic is extended by a normal tail on the log scale (the interval's own scale):
 * ln q_p = ln v_(1) + s (z_p - z_{1/(n+1)}), and mirrored at the top, s the standard
 * deviation of ln v over the positive values. Continuous with quantile() at the edge;
 * 0 when the edge value is not positive (the interval stays open).
 */
static double quantile_tail(const double *v, size_t n, double p)
{
    bool low = (double)(n + 1) * p < 1.0;
    double edge = low ? v[0] : v[n - 1], sum = 0.0, sum2 = 0.0;
    size_t k = 0;

    if (!(edge > 0.0))
        return edge;
    for (size_t i = 0; i < n; i++) {
        if (v[i] > 0.0) {
            double l = log(v[i]);
            sum += l;
            sum2 += l * l;
            k++;
        }
    }
    double var = k > 1 ? (sum2 - sum * sum / (double)k) / (double)(k - 1) : 0.0;
    double z_edge =
        gsl_cdf_ugaussian_Pinv(low ? 1.0 / (double)(n + 1) : (double)n / (double)(n + 1));
    return exp(log(edge) + sqrt(var > 0.0 ? var : 0.0) * (gsl_cdf_ugaussian_Pinv(p) - z_edge));
}

/* quantile(), extended beyond the replicas by quantile_tail() (@v sorted on return). */
static double quantile_ext(double *v, size_t n, double p)
{
    double q = quantile(v, n, p), h = (double)(n + 1) * p;
    return h < 1.0 || h > (double)n ? quantile_tail(v, n, p) : q;
}

/* @extend: quantiles beyond the replicas' reach by quantile_tail() (the verdict
 * interval), else the extreme replica (the estimate's interval, as it always was). */
static void term_interval(double c_hat, double *samples, size_t n, double conf, bool extend,
                          double *lo, double *hi)
{
    double a = (1.0 - conf) / 2.0;
    double (*q)(double *, size_t, double) = extend ? quantile_ext : quantile;

    if (!(c_hat > 0.0)) {
        *lo = 0.0;
        *hi = q(samples, n, 1.0 - a);
        return;
    }
    for (size_t i = 0; i < n; i++)
        samples[i] /= c_hat;
    double q_hi = q(samples, n, 1.0 - a), q_lo = q(samples, n, a);
    *lo = q_hi > 0.0 ? c_hat / q_hi : 0.0;
    *hi = q_lo > 0.0 ? c_hat / q_lo : INFINITY;
}

/* Pearson correlation of @n pairs; 0 when either is constant. */
static double correlation(const double *x, const double *y, size_t n)
{
    double mx = 0.0, my = 0.0, sxy = 0.0, sxx = 0.0, syy = 0.0;

    for (size_t i = 0; i < n; i++) {
        mx += x[i];
        my += y[i];
    }
    mx /= (double)n;
    my /= (double)n;
    for (size_t i = 0; i < n; i++) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (y[i] - my) * (y[i] - my);
    }
    return sxx > 0.0 && syy > 0.0 ? sxy / sqrt(sxx * syy) : 0.0;
}

/* The replicas' correlation matrix of the fitted terms (the others 0, the diagonal 1). */
static void tradeoffs(unsigned mask, double *const est[TERM_COUNT + 1], size_t n,
                      struct bootstrap_out *out)
{
    for (int t = 0; t < TERM_COUNT; t++)
        for (int u = 0; u < TERM_COUNT; u++)
            out->corr[t][u] = !(mask & TERM_BIT(t)) || !(mask & TERM_BIT(u)) ? 0.0
                              : t == u                                       ? 1.0
                                       : correlation(est[t], est[u], n);
}

/* Both intervals of one coefficient from its @n replicas (reordered). */
static void both_intervals(const struct bootstrap_setup *s, double c_hat, double *samples, size_t n,
                           double *copy, double *lo, double *hi, double *vlo, double *vhi)
{
    double vconf = s->verdict_confidence > 0.0 ? s->verdict_confidence : s->confidence;

    memcpy(copy, samples, n * sizeof *copy);
    term_interval(c_hat, samples, n, s->confidence, false, lo, hi);
    term_interval(c_hat, copy, n, vconf, true, vlo, vhi);
}

/*
 * The white-noise coefficient to simulate for a fitted N. The N fitted to a counts record
 * already contains the rounding noise (N_eff^2 = N^2 + lsb^2 tau0 / 12, analyze.h), and the
 * replica is rounded again: simulating N_hat would give replicas of effective N
 * sqrt(N_hat^2 + lsb^2 tau0 / 12), so the replica ratios r would be biased up by
 * lsb^2 tau0 / (24 N_hat^2) and the interval shifted down (quick scene: +3.5e-4 for X,
 * +5.4e-4 for Y, 0.09 and 0.13 of the sd of N_hat: the truth above hi in 2.9-3.0 % of
 * 1000 seeds, below lo in 1.6-1.8 %; with the correction 2.3-2.7 % and 2.2-2.7 %).
 * The rounding is therefore taken out: N_sim^2 = N_hat^2 - lsb^2 tau0 / 12. That is exact
 * in the dithered limit (N_sim per sample >= 0.5 LSB, i.e. N_hat^2 >= 4 lsb^2 tau0 / 12,
 * the condition of N_eff); below it the rounding adds less than lsb^2 / 12 per sample
 * and the subtraction is capped at a quarter of N_hat^2 (continuous at the limit).
 * Rate records are not rounded: N_hat as it is.
 */
static double simulated_n(const struct bootstrap_setup *s, double n_hat)
{
    double q2 = (s->lsb * s->lsb + s->device_lsb * s->device_lsb) * s->tau0 / 12.0;
    double n2 = n_hat * n_hat;
    /* a read record's N is at the read rate (model.h): the internal N is N_read / sqrt(r s) */
    double gain = s->fit.decim ? model_decim_n_gain(s->fit.decim) : 1.0;

    if (!s->pattern || !(q2 > 0.0) || !isfinite(q2))
        return n_hat / sqrt(gain);
    return sqrt((n2 - q2 > 0.75 * n2 ? n2 - q2 : 0.75 * n2) / gain);
}

/* The replica is white Gaussian rounded once (bootstrap.h): exact rounding applies. */
static bool white_rounded(const struct bootstrap_setup *s, const double coef[TERM_COUNT])
{
    double s2 = coef[TERM_N] * coef[TERM_N] / s->tau0 / (s->lsb * s->lsb) - 1.0 / 12.0;
    return s->pattern && s->fit.mask == TERM_BIT(TERM_N) && !s->floor_mask && !s->fit.filter_m &&
           !s->fit.decim && s->device_lsb == 0.0 && s->lsb > 0.0 && s2 < 1.5 * 1.5;
}

/* The replica's bias and N from the record's mean and N_hat by exact rounding. */
static void white_rounded_input(const struct bootstrap_setup *s, double n_hat,
                                struct noise_params *np)
{
    double var = n_hat * n_hat / s->tau0 / (s->lsb * s->lsb), mu, sd;
    if (model_rounded_input(s->mean_dps / s->lsb, var, &mu, &sd) != 0)
        return; /* non-finite numbers: the plain mean and N_hat stay */
    np->bias_dps = mu * s->lsb;
    np->coef[TERM_N] = sd * s->lsb * sqrt(s->tau0);
    if (!(np->coef[TERM_N] > 0.0))
        np->terms &= ~TERM_BIT(TERM_N);
}

/* The device floor's nuisance N: only the white noise beyond the rounding. */
static double floor_n(const struct bootstrap_setup *s, double n_hat)
{
    double q2 = (s->lsb * s->lsb + s->device_lsb * s->device_lsb) * s->tau0 / 12.0;
    double gain = s->fit.decim ? model_decim_n_gain(s->fit.decim) : 1.0;
    double w2 = s->pattern ? n_hat * n_hat - q2 : n_hat * n_hat;
    return w2 > 0.0 ? sqrt(w2 / gain) : 0.0;
}

static void model_params(const struct bootstrap_setup *s, const double coef[TERM_COUNT],
                         struct noise_params *np)
{
    memset(np, 0, sizeof *np);
    np->tau0_s = s->tau0;
    np->record_samples = s->n;
    if (s->fit.decim) { /* simulated at the internal rate, then read (replica_reads) */
        np->tau0_s = 1.0 / s->fit.decim->int_hz;
        np->record_samples =
            readout_sample(s->fit.decim->int_hz, s->fit.decim->read_hz, s->n - 1) + 1;
    }
    np->has_bias = true;
    np->bias_dps = s->mean_dps;
    np->shape.gm_tc_s = s->gm_tc_s;
    np->shape.vib_hz = s->fit.shape.vib_hz;
    for (int t = 0; t < TERM_COUNT; t++) {
        if ((s->fit.mask & TERM_BIT(t)) && coef[t] > 0.0) {
            np->terms |= TERM_BIT(t);
            np->coef[t] = t == TERM_B && (s->floor_mask & TERM_BIT(t)) ? 0.0
                          : t != TERM_N                                ? coef[t]
                          : s->floor_mask & TERM_BIT(t)                ? floor_n(s, coef[t])
                                                                       : simulated_n(s, coef[t]);
            if (!(np->coef[t] > 0.0))
                np->terms &= ~TERM_BIT(t);
        }
    }
    if (coef[TERM_N] > 0.0 && white_rounded(s, coef))
        white_rounded_input(s, coef[TERM_N], np);
}

/* est[TERM_COUNT]: each replica's Tc (G only). */
static int run_replicas(const struct bootstrap_setup *s, const struct noise_params *np,
                        double *est[TERM_COUNT + 1], size_t *good)
{
    int16_t *c = s->pattern ? malloc(s->n * sizeof *c) : NULL;
    size_t nrate = s->pattern ? (s->n < BOOT_BLOCK ? s->n : BOOT_BLOCK) : s->n;
    double *rate = malloc(nrate * sizeof *rate);
    struct avar_point *pts = malloc(s->nm * sizeof *pts);
    double *blk = s->fit.decim ? malloc(BOOT_BLOCK * sizeof *blk) : NULL;
    int err = 0;

    *good = 0;
    if ((s->pattern && !c) || !rate || !pts || (s->fit.decim && !blk)) {
        err = -ENOMEM;
        goto out;
    }
    for (unsigned rep = 0; rep < s->reps; rep++) {
        struct fit_result fr;
        if (s->stop && *s->stop) {
            err = -EINTR; /* a signal: stopped between replicas */
            goto out;
        }
        if (replica(s, np, rep, c, rate, blk, pts, &fr) < 0)
            continue;
        for (int t = 0; t < TERM_COUNT; t++)
            est[t][*good] = fr.coef[t];
        est[TERM_COUNT][*good] = fr.gm_tc_s;
        if (s->rep_chi2) /* the replica's misfit, the reference of gof.h's p-value */
            s->rep_chi2[*good] = gof_chi2(pts, s->nm, s->tau0, &s->fit, fr.coef, fr.gm_tc_s, NULL);
        (*good)++;
    }
out:
    free(blk);
    free(pts);
    free(rate);
    free(c);
    return err;
}

int bootstrap_intervals(const struct bootstrap_setup *s, const double coef[TERM_COUNT],
                        double lo[TERM_COUNT], double hi[TERM_COUNT])
{
    return bootstrap_intervals_tc(s, coef, lo, hi, NULL, NULL);
}

int bootstrap_intervals_tc(const struct bootstrap_setup *s, const double coef[TERM_COUNT],
                           double lo[TERM_COUNT], double hi[TERM_COUNT], double *tc_lo,
                           double *tc_hi)
{
    struct bootstrap_out out;
    int err;

    if (tc_lo)
        *tc_lo = 0.0;
    if (tc_hi)
        *tc_hi = 0.0;
    if (!lo || !hi)
        return -EINVAL;
    err = bootstrap_run(s, coef, &out);
    if (err)
        return err;
    for (int t = 0; t < TERM_COUNT; t++) {
        if (s->fit.mask & TERM_BIT(t)) {
            lo[t] = out.lo[t];
            hi[t] = out.hi[t];
        }
    }
    if (tc_lo)
        *tc_lo = out.tc_lo;
    if (tc_hi)
        *tc_hi = out.tc_hi;
    return 0;
}

static bool setup_valid(const struct bootstrap_setup *s)
{
    return s && (!s->pattern != !s->rate_pattern) && s->n > 0 && s->m && s->nm > 0 &&
           s->reps >= 20 && s->confidence > 0.0 && s->confidence < 1.0 &&
           (s->verdict_confidence == 0.0 ||
            (s->verdict_confidence >= s->confidence && s->verdict_confidence < 1.0)) &&
           (!(s->fit.mask & TERM_BIT(TERM_G)) || (s->gm_tc_s > 0.0 && isfinite(s->gm_tc_s)));
}

/* The intervals and trade-offs of the @good replicas in est (reordered); @copy: scratch. */
static void summarize(const struct bootstrap_setup *s, const double coef[TERM_COUNT],
                      double *est[TERM_COUNT + 1], size_t good, double *copy,
                      struct bootstrap_out *out)
{
    out->replicas = good;
    tradeoffs(s->fit.mask, est, good, out); /* before the intervals reorder the replicas */
    for (int t = 0; t < TERM_COUNT; t++)
        if (s->fit.mask & TERM_BIT(t))
            both_intervals(s, coef[t], est[t], good, copy, &out->lo[t], &out->hi[t], &out->vlo[t],
                           &out->vhi[t]);
    if (s->fit.mask & TERM_BIT(TERM_G))
        both_intervals(s, s->gm_tc_s, est[TERM_COUNT], good, copy, &out->tc_lo, &out->tc_hi,
                       &out->tc_vlo, &out->tc_vhi);
}

int bootstrap_run(const struct bootstrap_setup *s, const double coef[TERM_COUNT],
                  struct bootstrap_out *out)
{
    double *est[TERM_COUNT + 2] = {0}; /* the terms, Tc, and a scratch copy */
    struct noise_params np;
    size_t good = 0;
    int err = 0;

    if (out)
        memset(out, 0, sizeof *out);
    if (!setup_valid(s) || !coef || !out)
        return -EINVAL;
    for (int t = 0; t <= TERM_COUNT + 1; t++) {
        est[t] = malloc(s->reps * sizeof *est[t]);
        if (!est[t]) {
            err = -ENOMEM;
            goto out;
        }
    }
    model_params(s, coef, &np);
    err = run_replicas(s, &np, est, &good);
    if (err)
        goto out;
    if (good < s->reps / 2) {
        err = -EDOM;
        goto out;
    }
    summarize(s, coef, est, good, est[TERM_COUNT + 1], out);
out:
    for (int t = 0; t <= TERM_COUNT + 1; t++)
        free(est[t]);
    return err;
}

int bootstrap_curve(const struct bootstrap_setup *s, const double coef[TERM_COUNT], unsigned rep,
                    struct avar_point *pts)
{
    struct noise_params np;
    int err;

    if (!s || !(!s->pattern != !s->rate_pattern) || s->n == 0 || !s->m || s->nm == 0 || !coef ||
        !pts || ((s->fit.mask & TERM_BIT(TERM_G)) && !(s->gm_tc_s > 0.0)))
        return -EINVAL;
    int16_t *c = s->pattern ? malloc(s->n * sizeof *c) : NULL;
    size_t nrate = s->pattern ? (s->n < BOOT_BLOCK ? s->n : BOOT_BLOCK) : s->n;
    double *rate = malloc(nrate * sizeof *rate);
    double *blk = s->fit.decim ? malloc(BOOT_BLOCK * sizeof *blk) : NULL;
    struct noise *g = NULL;

    err = (s->pattern && !c) || !rate || (s->fit.decim && !blk) ? -ENOMEM : 0;
    if (!err) {
        model_params(s, coef, &np);
        g = noise_create(&np, s->seed, rep);
        err = g ? replica_avar(s, g, c, rate, blk, pts) : -errno;
    }
    if (!err && c && s->curve_counts)
        memcpy(s->curve_counts, c, s->n * sizeof *c);
    noise_destroy(g);
    free(blk);
    free(rate);
    free(c);
    return err;
}

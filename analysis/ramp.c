/*
 * ramp.c - the sawtooth of a rounded rate ramp (ramp.h): the line through a counts
 * record, and the exact expected AVAR excess of its rounding on the record's grid.
 */
#include "analysis/ramp.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>

#define RAMP_DITHER_MAX 2.0 /* LSB: beyond, e_s is below 1e-60 of the sawtooth (ramp.h) */

/* Sums of one pass: the line by least squares, then residual and difference variances. */
int ramp_fit(const int16_t *c, size_t n, struct ramp_line *out)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0, k = 0;
    if (!c || !out || n < 3)
        return -EINVAL;
    for (size_t i = 0; i < n; i++) {
        if (c[i] == AVAR_MISSING)
            continue;
        double x = (double)i, y = c[i];
        sx += x, sy += y, sxx += x * x, sxy += x * y, k += 1;
    }
    double den = k * sxx - sx * sx;
    out->slope = den > 0 ? (k * sxy - sx * sy) / den : 0.0;
    out->icpt = k > 0 ? (sy - out->slope * sx) / k : 0.0;
    double rr = 0, dd = 0, nd = 0, prev = NAN;
    for (size_t i = 0; i < n; i++) {
        if (c[i] == AVAR_MISSING) {
            prev = NAN;
            continue;
        }
        double r = c[i] - out->icpt - out->slope * (double)i;
        rr += r * r;
        if (!isnan(prev))
            dd += (r - prev) * (r - prev), nd += 1;
        prev = r;
    }
    double vres = k > 2 ? rr / (k - 2) : INFINITY, vdif = nd > 0 ? dd / nd : 0.0;
    /* s^2 twice: from the residual (1/12 + s^2, noisy by ~1/12 per period of the sawtooth)
     * and from the differences (a(1 - a) undithered, about 2 s^2 + a(1 - a) white): the
     * smaller, so that an undithered sawtooth's few periods do not fake a dither */
    double a = fabs(out->slope), s2 = fmin(vres - 1.0 / 12.0, (vdif - a * (1.0 - a)) / 2.0);
    out->dither = s2 > 0.0 ? sqrt(s2) : 0.0;
    out->rounded = k > 2 && vres <= 1.0 / 12.0 + vdif && fabs(out->slope) > 0.0 &&
                   fabs(out->slope) < 0.5 && out->dither < RAMP_DITHER_MAX;
    return 0;
}

/* The mean of round(r + s g), g standard normal (s = 0: round(r)). */
static double dithered_round(double r, double s)
{
    double j0 = nearbyint(r);
    if (!(s > 0.0))
        return j0;
    double sum = 0.0, w = ceil(8.0 * s) + 1.0;
    for (double j = j0 - w; j <= j0 + w; j += 1.0) {
        double p =
            0.5 * (erfc((j - 0.5 - r) / (s * M_SQRT2)) - erfc((j + 0.5 - r) / (s * M_SQRT2)));
        sum += j * p;
    }
    return sum;
}

int ramp_excess(const struct ramp_line *l, const int16_t *pattern, size_t n, double lsb,
                double tau0, enum avar_estimator est, const uint64_t *m, size_t nm, double *work,
                double *S)
{
    if (!l || !work || !S || !m || !(lsb > 0.0) || !(tau0 > 0.0))
        return -EINVAL;
    for (size_t j = 0; j < nm; j++)
        S[j] = 0.0;
    if (!l->rounded)
        return 0;
    struct avar_point *a = malloc(2 * nm * sizeof *a), *b = a + nm;
    if (!a)
        return -ENOMEM;
    for (size_t i = 0; i < n; i++) {
        double r = l->icpt + l->slope * (double)i;
        work[i] = pattern && pattern[i] == AVAR_MISSING ? NAN : lsb * dithered_round(r, l->dither);
    }
    int err = avar_rate(work, n, tau0, est, m, nm, a);
    for (size_t i = 0; !err && i < n; i++)
        if (!isnan(work[i]))
            work[i] = lsb * (l->icpt + l->slope * (double)i);
    if (!err)
        err = avar_rate(work, n, tau0, est, m, nm, b);
    for (size_t j = 0; !err && j < nm; j++)
        S[j] = isnan(a[j].avar) || isnan(b[j].avar) ? 0.0 : a[j].avar - b[j].avar;
    free(a);
    return err;
}

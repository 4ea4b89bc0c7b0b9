/*
 * edf.c - equivalent degrees of freedom of Allan variances (Greenhall & Riley) and the
 * chi-square confidence interval.
 *
 * C. A. Greenhall and W. J. Riley, "Uncertainty of stability variances based on finite
 * differences", Proc. 35th PTTI Meeting (2003) 267-280 - the algorithm of Stable32 - with
 * d = 2 (Allan variance), F = m (unmodified), S = m (overlapping) or 1 (non-overlapping):
 *
 *   sw(t, alpha): -|t| (alpha 2), t^2 ln|t| (1), |t|^3 (0), t^4 ln|t| (-1), |t|^5 (-2)
 *     (generalised autocovariance of the integrated phase; signs and constant factors
 *     cancel in every ratio below)
 *   sx(t, F, alpha) = F^2 [2 sw(t) - sw(t - 1/F) - sw(t + 1/F)],  sx(t, inf) = sw(t, alpha+2)
 *   sz(t, F, alpha) = 6 sx(t) - 4 sx(t-1) - 4 sx(t+1) + sx(t-2) + sx(t+2)        (d = 2)
 *   BasicSum(J, M, S, F) = sz(0)^2 + (1 - J/M) sz(J/S)^2 + 2 sum_{j<J} (1 - j/M) sz(j/S)^2
 *   1/edf = BasicSum / (M sz(0)^2)
 *
 * with L = m/F + 2m, M = 1 + floor(S (N - L) / m), J = min(M, 3S), r = M/S, Jmax = 100:
 *   alpha <= 0: J <= Jmax: the BasicSum with F = m if 3m <= Jmax, else F = inf;
 *               J > Jmax, r > 3: 1/edf = (a0 - a1/r)/r (table 2);
 *               otherwise: BasicSum(Jmax, Jmax, m', inf) with m' = Jmax/r.
 *   alpha = 1:  J <= Jmax: the BasicSum with F = m;
 *               J > Jmax, r > 3: 1/edf = (a0 - a1/r) / ((b0 + b1 ln m)^2 r) (tables 2, 3);
 *               otherwise: BasicSum(Jmax, Jmax, m', m') / (Jmax (b0 + b1 ln m)^2).
 *   alpha = 2:  sampled white phase: the second differences are correlated only at lags
 *               k m, |k| <= 2, with rho_k = C(4, 2-k) / C(4, 2); with K = ceil(r),
 *               1/edf = (1/M) sum_{|k| < min(K, 3)} (1 - |k|/r) rho_k^2, which for K > 2
 *               is the paper's (1/M)(35/18 - 1/r).
 *
 * For alpha = 1 and large F the second difference in sx is taken in scaled form,
 * sx(t, F) = sx(tF, 1) + 2 ln F, with sx(u, 1) from its asymptotic series for |u| >= 8,
 * so m up to 2^40 loses no digits.
 *
 * Confidence interval: NIST SP 1065 (Riley 2008) eq. 45; the chi-square quantiles are
 * solved from GSL's tail probabilities (see chisq_tail: GSL's own inverses fail in places).
 * GSL functions are called with valid arguments only; programs switch GSL's abort-on-error
 * handler off (gsl_set_error_handler_off) in any case.
 */
#include "analysis/edf.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>

#define JMAX     100
#define ORDER    2 /* d: Allan variance */
#define U_SERIES 8.0L

/* Table 2 (d = 2) for alpha = 2, 1, 0, -1, -2 and table 3 (alpha = 1, d = 2). */
static const long double tab2_a0[5] = {35.0L / 18.0L, 790.0L, 2.0L / 3.0L, 0.852L, 1.079L};
static const long double tab2_a1[5] = {1.0L, 410.0L, 1.0L / 3.0L, 0.375L, 0.368L};
static const long double tab3_b0 = 15.23L, tab3_b1 = 12.0L;

static long double sw(long double t, int alpha)
{
    long double a = fabsl(t);
    switch (alpha) {
    case 2:
        return -a;
    case 1:
        return a == 0.0L ? 0.0L : t * t * logl(a);
    case 0:
        return a * a * a;
    case -1:
        return a == 0.0L ? 0.0L : t * t * t * t * logl(a);
    default:
        return a * a * a * a * a;
    }
}

/* 2 g(u) - g(u-1) - g(u+1) for g(u) = u^2 ln|u|: direct, or the series for |u| >= 8. */
static long double sx1_flicker(long double u)
{
    long double a = fabsl(u);
    if (a < U_SERIES)
        return 2.0L * sw(u, 1) - sw(u - 1.0L, 1) - sw(u + 1.0L, 1);
    /* -(2 ln|u| + 3) + 4 sum_{k>=2} u^-(2k-2) / ((2k)(2k-1)(2k-2)) */
    long double inv2 = 1.0L / (a * a), p = inv2, s = 0.0L;
    for (int k = 2; k < 14; k++, p *= inv2)
        s += p / ((long double)(2 * k) * (2 * k - 1) * (2 * k - 2));
    return -(2.0L * logl(a) + 3.0L) + 4.0L * s;
}

/* sx(t, F, alpha); F = INFINITY for the F -> inf limit. */
static long double sx(long double t, long double f, int alpha)
{
    if (isinf(f))
        return sw(t, alpha + 2);
    if (alpha == 1)
        return sx1_flicker(t * f) + 2.0L * logl(f);
    long double h = 1.0L / f;
    return f * f * (2.0L * sw(t, alpha) - sw(t - h, alpha) - sw(t + h, alpha));
}

static long double sz(long double t, long double f, int alpha)
{
    return 6.0L * sx(t, f, alpha) - 4.0L * sx(t - 1.0L, f, alpha) - 4.0L * sx(t + 1.0L, f, alpha) +
           sx(t - 2.0L, f, alpha) + sx(t + 2.0L, f, alpha);
}

/* BasicSum(J, M, S, F) / sz(0)^2 (J an integer). */
static long double basic_ratio(long double jj, long double mm, long double s, long double f,
                               int alpha)
{
    long double z0 = sz(0.0L, f, alpha);
    long double zj = sz(jj / s, f, alpha);
    long double sum = z0 * z0 + (1.0L - jj / mm) * zj * zj;
    for (long double j = 1.0L; j < jj; j += 1.0L) {
        long double z = sz(j / s, f, alpha);
        sum += 2.0L * (1.0L - j / mm) * z * z;
    }
    return sum / (z0 * z0);
}

/* Sampled white phase (alpha = 2): 1/edf from the lag-km correlations. */
static long double inv_edf_white_pm(long double mm, long double r)
{
    static const long double rho2[3] = {1.0L, 16.0L / 36.0L, 1.0L / 36.0L};
    long double kk = ceill(r), s = rho2[0];
    for (int k = 1; k <= ORDER && (long double)k < kk; k++)
        s += 2.0L * (1.0L - (long double)k / r) * rho2[k];
    return s / mm;
}

static long double inv_edf_fpm(uint64_t m, long double jj, long double mm, long double s)
{
    long double r = mm / s;
    long double b = tab3_b0 + tab3_b1 * logl((long double)m);
    if (jj <= JMAX)
        return basic_ratio(jj, mm, s, (long double)m, 1) / mm;
    if (r > ORDER + 1)
        return (tab2_a0[1] - tab2_a1[1] / r) / (b * b * r);
    long double mp = JMAX / r;
    long double z0 = sz(0.0L, mp, 1);
    return basic_ratio(JMAX, JMAX, mp, mp, 1) * z0 * z0 / (JMAX * b * b);
}

static long double inv_edf_fm(int alpha, uint64_t m, long double jj, long double mm, long double s)
{
    long double r = mm / s;
    if (jj <= JMAX) {
        long double f = (long double)m * (ORDER + 1) <= JMAX ? (long double)m : INFINITY;
        return basic_ratio(jj, mm, s, f, alpha) / mm;
    }
    if (r > ORDER + 1)
        return (tab2_a0[2 - alpha] - tab2_a1[2 - alpha] / r) / r;
    return basic_ratio(JMAX, JMAX, JMAX / r, INFINITY, alpha) / JMAX;
}

double edf_avar(int alpha, uint64_t m, uint64_t n_phase, enum avar_estimator est)
{
    if (alpha < -2 || alpha > 2 || m == 0 || n_phase < 3 || m > (n_phase - 1) / 2)
        return NAN;
    if (est != AVAR_OVERLAPPING && est != AVAR_NON_OVERLAPPING)
        return NAN;
    bool ovl = est == AVAR_OVERLAPPING;
    uint64_t span = n_phase - 1 - 2 * m; /* N - L >= 0 */
    uint64_t mi = ovl ? span + 1 : 1 + span / m;
    long double mm = (long double)mi;
    long double s = ovl ? (long double)m : 1.0L;
    long double jj = fminl(mm, (ORDER + 1) * s);
    long double inv;
    if (alpha == 2)
        inv = inv_edf_white_pm(mm, mm / s);
    else if (alpha == 1)
        inv = inv_edf_fpm(m, jj, mm, s);
    else
        inv = inv_edf_fm(alpha, m, jj, mm, s);
    return (double)(1.0L / inv);
}

/*
 * Chi-square quantiles. GSL 2.7's gsl_cdf_chisq_Pinv/Qinv are only a starting point: they
 * return NaN for edf < ~0.2 (lower tail) and silently wrong values for large edf in the
 * upper tail (edf = 1e5, tail 0.05: 132866 instead of 100737). Up to edf = 1e6 the quantile
 * is therefore solved from GSL's tail probabilities P (lower) or Q (upper), accurate there,
 * by Newton's method on u = ln x, h(u) = +-(ln tail(e^u) - ln t) (increasing in u), kept
 * inside a bracket, from the GSL (or Wilson-Hilferty, or small-x series) estimate; above,
 * by the Cornish-Fisher expansion.
 */
#define U_MIN (-745.0) /* e^U_MIN: the smallest subnormal */
#define U_MAX 709.0
#define CF_NU 1e6 /* above: the Cornish-Fisher expansion */

struct gap {
    double h;  /* +-(ln tail(x) - ln t) */
    double dh; /* dh/du > 0 (0 when the density underflows) */
};

static struct gap tail_gap(double u, double lt, double nu, bool upper)
{
    double x = exp(u);
    double t = upper ? gsl_cdf_chisq_Q(x, nu) : gsl_cdf_chisq_P(x, nu);
    double d = t > 0.0 ? x * gsl_ran_chisq_pdf(x, nu) / t : 0.0;
    double g = log(t) - lt;
    struct gap r = {upper ? -g : g, isfinite(d) ? d : 0.0};
    return r;
}

/* Widen [*a, *b] around u0 until h(a) < 0 < h(b) (or the double range ends). */
static void bracket(double u0, double lt, double nu, bool upper, double *a, double *b)
{
    double step = 1e-6 * fmax(1.0, fabs(u0));
    *a = u0;
    *b = u0;
    while (*b < U_MAX && !(tail_gap(*b, lt, nu, upper).h > 0.0)) {
        *b = fmin(U_MAX, *b + step);
        step *= 4.0;
    }
    step = 1e-6 * fmax(1.0, fabs(u0));
    while (*a > U_MIN && !(tail_gap(*a, lt, nu, upper).h < 0.0)) {
        *a = fmax(U_MIN, *a - step);
        step *= 4.0;
    }
}

/* Starting estimate of ln x: GSL, else Wilson-Hilferty, else the small-x series of P. */
static double chisq_guess(double t, double nu, bool upper)
{
    double q = upper ? gsl_cdf_chisq_Qinv(t, nu) : gsl_cdf_chisq_Pinv(t, nu);
    if (isfinite(q) && q > 0.0)
        return log(q);
    double z = gsl_cdf_ugaussian_Qinv(t), v = 2.0 / (9.0 * nu);
    double c = 1.0 - v + (upper ? z : -z) * sqrt(v);
    if (c > 0.0)
        return log(nu) + 3.0 * log(c);
    /* P(x) ~ (x/2)^(nu/2) / Gamma(nu/2 + 1) for small x */
    return fmax(U_MIN, log(2.0) + 2.0 / nu * (log(t) + lgamma(nu / 2.0 + 1.0)));
}

/*
 * Cornish-Fisher: x = nu + z s + (2/3)(z^2 - 1) + (z^3 - 7 z)/(9 s), s = sqrt(2 nu); the
 * next term is O(z^4/nu), below 1e-12 relative for nu > 1e6 (and GSL's regularised gamma
 * is unreliable above the mean for a = nu/2 > 1e6: P = 0.9593 where 0.95 at nu = 1e8).
 */
static double chisq_cornish_fisher(double t, double nu, bool upper)
{
    double z = gsl_cdf_ugaussian_Qinv(t), s = sqrt(2.0 * nu);
    z = upper ? z : -z;
    return nu + z * s + 2.0 / 3.0 * (z * z - 1.0) + (z * z * z - 7.0 * z) / (9.0 * s);
}

/*
 * Newton steps on x itself: ln x resolves x only to |ln x| * 2^-52 relative, too coarse
 * for large nu, where the tail probability changes by x pdf(x) ~ sqrt(nu) per relative x.
 */
static double chisq_polish(double x, double t, double nu, bool upper)
{
    for (int i = 0; i < 3; i++) {
        double tx = upper ? gsl_cdf_chisq_Q(x, nu) : gsl_cdf_chisq_P(x, nu);
        double d = gsl_ran_chisq_pdf(x, nu);
        if (!(d > 0.0) || !isfinite(d))
            break;
        double xn = x + (upper ? tx - t : t - tx) / d;
        if (!(xn > 0.5 * x && xn < 2.0 * x) || xn == x)
            break;
        x = xn;
    }
    return x;
}

/* The chi2(nu) quantile with probability @t below it (@upper: above it); 0 if it underflows. */
static double chisq_tail(double t, double nu, bool upper)
{
    if (nu > CF_NU)
        return chisq_cornish_fisher(t, nu, upper);
    double lt = log(t), a, b;
    double u = fmin(U_MAX, fmax(U_MIN, chisq_guess(t, nu, upper)));
    bracket(u, lt, nu, upper, &a, &b);
    u = fmin(b, fmax(a, u));
    for (int i = 0; i < 200; i++) {
        struct gap g = tail_gap(u, lt, nu, upper);
        if (g.h == 0.0)
            break;
        if (g.h < 0.0)
            a = u;
        else
            b = u;
        double un = g.dh > 0.0 ? u - g.h / g.dh : NAN;
        if (!(un > a && un < b))
            un = 0.5 * (a + b);
        bool done = fabs(un - u) <= 1e-15 * fmax(1.0, fabs(u));
        u = un;
        if (done || b - a <= 1e-15 * fmax(1.0, fabs(u)))
            break;
    }
    return u <= U_MIN ? 0.0 : chisq_polish(exp(u), t, nu, upper);
}

int edf_interval(double avar, double edf, double confidence, double *lo, double *hi)
{
    if (!lo || !hi || !isfinite(avar) || avar < 0.0 || !isfinite(edf) || edf <= 0.0)
        return -EINVAL;
    if (!(confidence > 0.0 && confidence < 1.0))
        return -EINVAL;
    double tail = (1.0 - confidence) / 2.0;
    double q_hi = chisq_tail(tail, edf, true);
    double q_lo = chisq_tail(tail, edf, false);
    if (!(q_hi > 0.0) || isnan(q_lo))
        return -EINVAL;
    *lo = edf * avar / q_hi;
    *hi = q_lo > 0.0 ? edf * avar / q_lo : (avar > 0.0 ? INFINITY : 0.0);
    return 0;
}

/*
 * edf.c - equivalent degrees of freedom of Allan variances (Greenhall & Riley) and the
 * chi-square confidence interval.
 *
 * C. A. Greenhall and W. J. Riley, "Uncertainty of stability variances based on finite
 * differences", Proc. 35th PTTI Meeting (2003) 267-280 - the algorithm of Stable32 - for
 * difference order d = 1..3 (AVAR d = 2, HVAR d = 3), F = m (unmodified) or 1 (modified:
 * MVAR, TVAR), S = m (overlapping) or 1 (non-overlapping):
 *
 *   sw(t, alpha): -|t| (alpha 2), t^2 ln|t| (1), |t|^3 (0), t^4 ln|t| (-1), |t|^5 (-2),
 *     t^6 ln|t| (-3), |t|^7 (-4) (generalised autocovariance of the integrated phase;
 *     signs and constant factors cancel in every ratio below)
 *   sx(t, F, alpha) = F^2 [2 sw(t) - sw(t - 1/F) - sw(t + 1/F)],  sx(t, inf) = sw(t, alpha+2)
 *   sz(t, F, alpha) = sum_{|k| <= d} (-1)^k C(2d, d-k) sx(t + k)
 *                     (d = 2: 6 sx(t) - 4 sx(t-1) - 4 sx(t+1) + sx(t-2) + sx(t+2))
 *   BasicSum(J, M, S, F) = sz(0)^2 + (1 - J/M) sz(J/S)^2 + 2 sum_{j<J} (1 - j/M) sz(j/S)^2
 *   1/edf = BasicSum / (M sz(0)^2)
 *
 * with L = m/F + d m, M = 1 + floor(S (N - L) / m), J = min(M, (d+1) S), r = M/S, Jmax = 100:
 *   modified:   J <= Jmax: the BasicSum with F = 1; J > Jmax, r > d + 1: (a0 - a1/r)/r
 *               (table 1); otherwise BasicSum(Jmax, Jmax, m', 1) with m' = Jmax/r.
 *   alpha <= 0: J <= Jmax: the BasicSum with F = m if (d+1) m <= Jmax, else F = inf;
 *               J > Jmax, r > d + 1: 1/edf = (a0 - a1/r)/r (table 2);
 *               otherwise: BasicSum(Jmax, Jmax, m', inf) with m' = Jmax/r.
 *   alpha = 1:  J <= Jmax: the BasicSum with F = m;
 *               J > Jmax, r > d + 1: 1/edf = (a0 - a1/r) / ((b0 + b1 ln m)^2 r) (tables 2, 3);
 *               otherwise: BasicSum(Jmax, Jmax, m', m') / (Jmax (b0 + b1 ln m)^2).
 *   alpha = 2:  sampled white phase: the d-th differences are correlated only at lags
 *               k m, |k| <= d, with rho_k = C(2d, d-k) / C(2d, d); with K = ceil(r),
 *               1/edf = (1/M) sum_{|k| < min(K, d+1)} (1 - |k|/r) rho_k^2, which for K > d
 *               is the paper's (1/M)(a0 - a1/r) (d = 2: 35/18 - 1/r).
 * The tables' entries are the paper's printed three digits (what Stable32 uses).
 *
 * For alpha = 1 and large F the second difference in sx is taken in scaled form,
 * sx(t, F) = sx(tF, 1) + 2 ln F, with sx(u, 1) from its asymptotic series for |u| >= 8,
 * so m up to 2^40 loses no digits.
 *
 * TOTDEV and Theo1: NIST SP 1065's EDF approximations (edf.h).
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
#define U_SERIES 8.0L
#define D_MAX    3

/* Greenhall & Riley's tables, rows alpha = 2, 1, 0, ..., -4 (index 2 - alpha), columns
 * d = 1, 2, 3; 0 where the paper has no entry (alpha + 2d <= 1). Table 1: modified
 * variances (F = 1); table 2: unmodified (F = m); table 3: alpha = 1 unmodified, b0 + b1 ln m. */
struct gr_ab {
    long double a0, a1;
};
static const struct gr_ab tab1[7][D_MAX] = {
    {{2.0L / 3.0L, 1.0L / 3.0L}, {7.0L / 9.0L, 0.5L}, {22.0L / 25.0L, 2.0L / 3.0L}},
    {{0.840L, 0.345L}, {0.997L, 0.616L}, {1.141L, 0.843L}},
    {{1.079L, 0.368L}, {1.033L, 0.607L}, {1.184L, 0.848L}},
    {{0, 0}, {1.048L, 0.534L}, {1.180L, 0.816L}},
    {{0, 0}, {1.302L, 0.535L}, {1.175L, 0.777L}},
    {{0, 0}, {0, 0}, {1.194L, 0.703L}},
    {{0, 0}, {0, 0}, {1.489L, 0.702L}},
};
static const struct gr_ab tab2[7][D_MAX] = {
    {{1.5L, 0.5L}, {35.0L / 18.0L, 1.0L}, {231.0L / 100.0L, 1.5L}},
    {{78.6L, 25.2L}, {790.0L, 410.0L}, {9950.0L, 6520.0L}},
    {{2.0L / 3.0L, 1.0L / 6.0L}, {2.0L / 3.0L, 1.0L / 3.0L}, {7.0L / 9.0L, 0.5L}},
    {{0, 0}, {0.852L, 0.375L}, {0.997L, 0.617L}},
    {{0, 0}, {1.079L, 0.368L}, {1.033L, 0.607L}},
    {{0, 0}, {0, 0}, {1.053L, 0.553L}},
    {{0, 0}, {0, 0}, {1.302L, 0.535L}},
};
static const struct gr_ab tab3[D_MAX] = {{6.0L, 4.0L}, {15.23L, 12.0L}, {47.8L, 40.0L}};

/* Binomial coefficients C(2d, d - k) of the d-th difference's autocorrelation, k = 0..d. */
static const long double binom2d[D_MAX + 1][D_MAX + 1] = {
    {1.0L}, {2.0L, 1.0L}, {6.0L, 4.0L, 1.0L}, {20.0L, 15.0L, 6.0L, 1.0L}};

/* One estimator: difference order d, noise alpha, filter factor F, stride S. */
struct gr {
    int d;
    int alpha;
};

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
    case -2:
        return a * a * a * a * a;
    case -3:
        return a == 0.0L ? 0.0L : t * t * t * t * t * t * logl(a);
    default:
        return a * a * a * a * a * a * a;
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

/* sz(t, F, alpha, d) = sum_{|k| <= d} (-1)^k C(2d, d - k) sx(t + k). */
static long double sz(long double t, long double f, struct gr g)
{
    long double z = binom2d[g.d][0] * sx(t, f, g.alpha);
    for (int k = 1; k <= g.d; k++) {
        long double c = (k & 1) ? -binom2d[g.d][k] : binom2d[g.d][k];
        z += c * (sx(t - (long double)k, f, g.alpha) + sx(t + (long double)k, f, g.alpha));
    }
    return z;
}

/* BasicSum(J, M, S, F) / sz(0)^2 (J an integer). */
static long double basic_ratio(long double jj, long double mm, long double s, long double f,
                               struct gr g)
{
    long double z0 = sz(0.0L, f, g);
    long double zj = sz(jj / s, f, g);
    long double sum = z0 * z0 + (1.0L - jj / mm) * zj * zj;
    for (long double j = 1.0L; j < jj; j += 1.0L) {
        long double z = sz(j / s, f, g);
        sum += 2.0L * (1.0L - j / mm) * z * z;
    }
    return sum / (z0 * z0);
}

/* Sampled white phase (alpha = 2, unmodified): 1/edf from the lag-km correlations
 * rho_k = C(2d, d-k) / C(2d, d); for K = ceil(r) > d it is the paper's (1/M)(a0 - a1/r). */
static long double inv_edf_white_pm(long double mm, long double r, int d)
{
    long double kk = ceill(r), s = 1.0L;
    for (int k = 1; k <= d && (long double)k < kk; k++) {
        long double rho = binom2d[d][k] / binom2d[d][0];
        s += 2.0L * (1.0L - (long double)k / r) * rho * rho;
    }
    return s / mm;
}

static long double inv_edf_fpm(uint64_t m, long double jj, long double mm, long double s,
                               struct gr g)
{
    long double r = mm / s;
    long double b = tab3[g.d - 1].a0 + tab3[g.d - 1].a1 * logl((long double)m);
    if (jj <= JMAX)
        return basic_ratio(jj, mm, s, (long double)m, g) / mm;
    if (r > g.d + 1)
        return (tab2[1][g.d - 1].a0 - tab2[1][g.d - 1].a1 / r) / (b * b * r);
    long double mp = JMAX / r;
    long double z0 = sz(0.0L, mp, g);
    return basic_ratio(JMAX, JMAX, mp, mp, g) * z0 * z0 / (JMAX * b * b);
}

static long double inv_edf_fm(uint64_t m, long double jj, long double mm, long double s,
                              struct gr g)
{
    long double r = mm / s;
    if (jj <= JMAX) {
        long double f = (long double)m * (g.d + 1) <= JMAX ? (long double)m : INFINITY;
        return basic_ratio(jj, mm, s, f, g) / mm;
    }
    if (r > g.d + 1)
        return (tab2[2 - g.alpha][g.d - 1].a0 - tab2[2 - g.alpha][g.d - 1].a1 / r) / r;
    return basic_ratio(JMAX, JMAX, JMAX / r, INFINITY, g) / JMAX;
}

/* Modified variances (F = 1): every alpha alike (the paper's case 1). */
static long double inv_edf_mod(long double jj, long double mm, long double s, struct gr g)
{
    long double r = mm / s;
    if (jj <= JMAX)
        return basic_ratio(jj, mm, s, 1.0L, g) / mm;
    if (r > g.d + 1)
        return (tab1[2 - g.alpha][g.d - 1].a0 - tab1[2 - g.alpha][g.d - 1].a1 / r) / r;
    return basic_ratio(JMAX, JMAX, JMAX / r, 1.0L, g) / JMAX;
}

double edf_greenhall(int alpha, int d, bool modified, bool overlapping, uint64_t m,
                     uint64_t n_phase)
{
    if (d < 1 || d > D_MAX || alpha > 2 || alpha + 2 * d <= 1 || m == 0)
        return NAN;
    /* L = m/F + m d phase points per term: 1 + d m (F = m) or (d + 1) m (F = 1) */
    uint64_t per = modified ? (uint64_t)d + 1 : (uint64_t)d;
    if (m > (UINT64_MAX - 1) / per)
        return NAN;
    uint64_t len = per * m + (modified ? 0 : 1);
    if (n_phase < len)
        return NAN;
    uint64_t span = n_phase - len; /* N - L >= 0 */
    uint64_t mi = overlapping ? span + 1 : 1 + span / m;
    long double mm = (long double)mi;
    long double s = overlapping ? (long double)m : 1.0L;
    long double jj = fminl(mm, (long double)(d + 1) * s);
    struct gr g = {d, alpha};
    long double inv;
    if (modified)
        inv = inv_edf_mod(jj, mm, s, g);
    else if (alpha == 2)
        inv = inv_edf_white_pm(mm, mm / s, d);
    else if (alpha == 1)
        inv = inv_edf_fpm(m, jj, mm, s, g);
    else
        inv = inv_edf_fm(m, jj, mm, s, g);
    return (double)(1.0L / inv);
}

double edf_avar(int alpha, uint64_t m, uint64_t n_phase, enum avar_estimator est)
{
    if (alpha < -2 || n_phase < 3 || (est != AVAR_OVERLAPPING && est != AVAR_NON_OVERLAPPING))
        return NAN;
    return edf_greenhall(alpha, 2, false, est == AVAR_OVERLAPPING, m, n_phase);
}

/* NIST SP 1065 Table 5's simple EDF for white (alpha 2) and flicker (1) PM, N phase points. */
static double edf_simple_pm(int alpha, double n, double m)
{
    if (alpha == 2)
        return (n + 1.0) * (n - 2.0 * m) / (2.0 * (n - m));
    double a = log((n - 1.0) / (2.0 * m)), b = log((2.0 * m + 1.0) * (n - 1.0) / 4.0);
    return a > 0.0 && b > 0.0 ? exp(sqrt(a * b)) : NAN;
}

double edf_totdev(int alpha, uint64_t m, uint64_t n_phase)
{
    static const double b[3] = {1.50, 1.17, 0.93}, c[3] = {0.0, 0.22, 0.36};
    if (alpha < -2 || alpha > 2 || m == 0 || n_phase < 3 || m > (n_phase - 1) / 2)
        return NAN;
    double t = (double)(n_phase - 1) / (double)m; /* T / tau: record length over tau */
    double e =
        alpha > 0 ? edf_simple_pm(alpha, (double)n_phase, (double)m) : b[-alpha] * t - c[-alpha];
    return e > 0.0 ? e : NAN;
}

double edf_theo1(int alpha, uint64_t m, uint64_t n_phase)
{
    if (alpha < -2 || alpha > 2 || m < 2 || (m & 1) || n_phase < m + 1)
        return NAN;
    double n = (double)n_phase, r = 0.75 * (double)m, e;
    switch (alpha) {
    case 2:
        e = 0.86 * (n + 1.0) * (n - 4.0 * r / 3.0) / (n - r) * r / (r + 1.14);
        break;
    case 1:
        e = (4.798 * n * n - 6.374 * r * n + 12.387 * r) / (sqrt(r + 36.6) * (n - r)) * r /
            (r + 0.3);
        break;
    case 0:
        e = ((4.1 * n + 0.8) / r - (3.1 * n + 6.5) / n) * pow(r, 1.5) / (pow(r, 1.5) + 5.2);
        break;
    case -1:
        e = (2.0 * n * n - 1.3 * n * r - 3.5 * r) / (n * r) * r * r * r / (r * r * r + 2.3);
        break;
    default: {
        double a = 4.4 * n - 1.0;
        e = (4.4 * n - 2.0) / (2.9 * r) * (a * a - 8.6 * r * a + 11.4 * r * r) /
            ((4.4 * n - 3.0) * (4.4 * n - 3.0));
    }
    }
    return e > 0.0 && isfinite(e) ? e : NAN;
}

double edf_dev(enum dev_kind k, int alpha, uint64_t m, uint64_t n_phase)
{
    switch (k) {
    case DEV_ADEV:
    case DEV_OADEV:
        return edf_greenhall(alpha, 2, false, k == DEV_OADEV, m, n_phase);
    case DEV_MDEV:
    case DEV_TDEV:
        return edf_greenhall(alpha, 2, true, true, m, n_phase);
    case DEV_HDEV:
    case DEV_OHDEV:
        return edf_greenhall(alpha, 3, false, k == DEV_OHDEV, m, n_phase);
    case DEV_TOTDEV:
        return edf_totdev(alpha, m, n_phase);
    case DEV_THEO1:
        return edf_theo1(alpha, m, n_phase);
    default:
        return NAN;
    }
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

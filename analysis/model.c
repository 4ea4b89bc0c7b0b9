/*
 * model.c - exact discrete Allan-variance basis of the noise-model terms (see model.h).
 *
 * Each basis is the AVAR per unit squared coefficient at tau = m tau0 (B with the
 * generator's small-m excess, see model.h); the sums and the dominant-term lookup used
 * by the fit (fit.c) for its EDF weights.
 */
#include "analysis/model.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "core/readout.h"

/* B: e(m), the exact AVAR excess of the sim/noise.c generator over 2 ln2/pi at m = 1..4
 * (J -> infinity; model.h), computed in long double as
 *   e(m) = ln10 / (2 ln2 m^2) sum_{j>=0} sum_{l=1}^{2m-1} c_l expm1(-l 10^-j) - 1,
 * c_l = 2m - 3l (l <= m), -(2m - l) (l > m). test_model recomputes it. */
static const double b_excess[5] = {
    0.0, 0.22636269459172069, 0.096171927216924084, 0.045091421390636882, 0.013486674286270584,
};

/* alpha (edf.h convention) of each term: N white rate, K random-walk rate, B flicker
 * rate, R ramp (treated as the steepest rate noise), Q white angle. */
static const int term_alpha[TERM_COUNT] = {
    [TERM_N] = 0, [TERM_K] = -2, [TERM_B] = -1, [TERM_R] = -2, [TERM_Q] = 2, [TERM_V] = 0,
};

#define GM_SERIES_BELOW 0.1 /* m eps under which G's basis is summed as a series (model.h) */

/* G, m eps < GM_SERIES_BELOW: (1/m^2) sum_{k>=3} (-1)^(k+1) [C(2m+1,k) - 4 C(m+1,k)] eps^(k-2),
 * the binomials times eps^(k-2) carried from k = 2; stops when a term no longer counts
 * (terms fall at least as (2 m eps) / k) or at k = 2m + 1, the polynomial's degree. */
static double gm_series(double md, double eps)
{
    double a = (2.0 * md + 1.0) * md, b = (md + 1.0) * md / 2.0; /* C(2m+1,2), C(m+1,2) */
    double sum = 0.0;

    for (double k = 3.0; k <= 2.0 * md + 1.0; k += 1.0) {
        a *= (2.0 * md + 2.0 - k) / k * eps;
        b *= (md + 2.0 - k) / k * eps;
        double term = a - 4.0 * b;
        sum += fmod(k, 2.0) == 1.0 ? term : -term;
        if (fabs(term) <= 1e-18 * fabs(sum))
            break;
    }
    return sum / (md * md);
}

/* G: the exact AR(1) AVAR per unit process variance (model.h). */
static double gm_basis(uint64_t m, double tau0, double tc)
{
    double md = (double)m, h = tau0 / tc, eps = -expm1(-h);

    if (!(eps > 0.0) || !isfinite(h))
        return NAN;
    if (md * eps < GM_SERIES_BELOW)
        return gm_series(md, eps);
    double phi = exp(-h), pm = -expm1(-md * h); /* 1 - phi^m; 3 - phi^m = 2 + pm */
    return (md * -expm1(-2.0 * h) - phi * pm * (2.0 + pm)) / (md * md * eps * eps);
}

/* sin(pi x) with x reduced modulo 2 first (x = m f tau0 can be large). */
static double sin_pi(double x)
{
    return sin(M_PI * fmod(x, 2.0));
}

/* V: sin^4(m omega/2) / (m^2 sin^2(omega/2)), omega/2 = pi f tau0. */
static double vib_basis(uint64_t m, double tau0, double f)
{
    double c = f * tau0, md = (double)m, s1 = sin_pi(c), sm = sin_pi(md * c);

    if (!(f > 0.0) || !isfinite(c))
        return NAN;
    if (s1 == 0.0)
        return 0.0; /* f a multiple of the sample rate: every sample is the same */
    return sm * sm * sm * sm / (md * md * s1 * s1);
}

double model_vib_gain(double vib_hz, double tau0, unsigned filter_m)
{
    double c = vib_hz * tau0, L = ldexp(1.0, (int)(filter_m > 7 ? 0 : filter_m));

    if (filter_m > 7 || !(vib_hz > 0.0) || !(tau0 > 0.0) || !isfinite(c))
        return NAN;
    if (filter_m == 0)
        return 1.0;
    double s1 = sin_pi(c), d = s1 == 0.0 ? 1.0 : sin_pi(L * c) / (L * s1);
    return d * d;
}

double model_basis(enum term t, uint64_t m, double tau0)
{
    return model_basis_sh(t, m, tau0, NULL);
}

double model_basis_sh(enum term t, uint64_t m, double tau0, const struct term_shape *sh)
{
    if (m == 0 || !(tau0 > 0.0) || !isfinite(tau0))
        return NAN;
    double md = (double)m;
    double tau = md * tau0;
    switch (t) {
    case TERM_N:
        return 1.0 / tau;
    case TERM_K:
        /* (2m^2 + 1) tau0 / (6m) = tau/3 + tau0/(6m): no cancellation, no overflow of m^2 */
        return tau / 3.0 + tau0 / (6.0 * md);
    case TERM_B:
        return 2.0 * M_LN2 / M_PI * (1.0 + (m <= 4 ? b_excess[m] : 0.0));
    case TERM_R:
        return 0.5 * tau * tau;
    case TERM_Q:
        return 3.0 / (tau * tau);
    case TERM_G:
        return sh && sh->gm_tc_s > 0.0 && isfinite(sh->gm_tc_s) ? gm_basis(m, tau0, sh->gm_tc_s)
                                                                : NAN;
    case TERM_V:
        return sh && isfinite(sh->vib_hz) ? vib_basis(m, tau0, sh->vib_hz) : NAN;
    default:
        return NAN;
    }
}

double model_avar(const double coef[TERM_COUNT], unsigned mask, uint64_t m, double tau0)
{
    return model_avar_sh(coef, mask, m, tau0, NULL);
}

double model_avar_sh(const double coef[TERM_COUNT], unsigned mask, uint64_t m, double tau0,
                     const struct term_shape *sh)
{
    double sum = 0.0;
    for (int t = 0; t < TERM_COUNT; t++)
        if (mask & TERM_BIT(t))
            sum += coef[t] * coef[t] * model_basis_sh((enum term)t, m, tau0, sh);
    return sum;
}

int model_alpha(const double coef[TERM_COUNT], unsigned mask, uint64_t m, double tau0)
{
    return model_alpha_sh(coef, mask, m, tau0, NULL);
}

int model_alpha_sh(const double coef[TERM_COUNT], unsigned mask, uint64_t m, double tau0,
                   const struct term_shape *sh)
{
    int best = -1;
    double best_v = -1.0;
    for (int t = 0; t < TERM_COUNT; t++) {
        if (!(mask & TERM_BIT(t)) || t == TERM_V)
            continue;
        double v = coef[t] * coef[t] * model_basis_sh((enum term)t, m, tau0, sh);
        if (v > best_v) { /* first term wins a tie; NaN never wins */
            best_v = v;
            best = t;
        }
    }
    if (best == TERM_G)
        return (double)m * tau0 < sh->gm_tc_s ? -2 : 0;
    return best < 0 ? 0 : term_alpha[best];
}

/* The autocorrelation acf[l] = sum_i h_i h_{i+l}, l = 0..n-1, of the SENS_AVG filter M
 * (the cascade of two L-tap boxcars: a triangle of n = 2L - 1 taps, sum 1); returns n. */
static size_t filter_acf(unsigned filter_m, double acf[MODEL_FILTER_TAPS])
{
    double h[MODEL_FILTER_TAPS];
    size_t L = (size_t)1 << filter_m, n = 2 * L - 1;

    for (size_t i = 0; i < n; i++)
        h[i] = (double)(i < L ? i + 1 : n - i) / (double)(L * L);
    for (size_t l = 0; l < n; l++) {
        double r = 0.0;
        for (size_t i = 0; i + l < n; i++)
            r += h[i] * h[i + l];
        acf[l] = r;
    }
    return n;
}

double model_filter_s1(unsigned filter_m)
{
    double acf[MODEL_FILTER_TAPS], s1 = 0.0;

    if (filter_m > 7)
        return NAN;
    size_t n = filter_acf(filter_m, acf);
    for (size_t l = 1; l < n; l++)
        s1 += 2.0 * (double)l * acf[l]; /* lags +l and -l */
    return s1;
}

uint64_t model_filter_m_min(unsigned filter_m)
{
    uint64_t m = filter_m > 7 ? 0 : ((uint64_t)2 << filter_m) - 2;
    return m < 1 ? 1 : m;
}

double model_basis_filtered(enum term t, uint64_t m, double tau0, unsigned filter_m)
{
    return model_basis_filtered_sh(t, m, tau0, filter_m, NULL);
}

double model_basis_filtered_sh(enum term t, uint64_t m, double tau0, unsigned filter_m,
                               const struct term_shape *sh)
{
    if (filter_m == 0)
        return model_basis_sh(t, m, tau0, sh);
    if (filter_m > 7 || m < model_filter_m_min(filter_m))
        return NAN;
    double b = model_basis_sh(t, m, tau0, sh);
    if (t == TERM_N)
        b *= 1.0 - 3.0 * model_filter_s1(filter_m) / (2.0 * (double)m);
    if (t == TERM_V) {
        double g = model_vib_gain(sh->vib_hz, tau0, filter_m);
        b *= g * g;
    }
    return b;
}

/* ---- host reads ---------------------------------------------------------------------- */

/* The filter's autocorrelation at any lag (0 beyond its span). */
static double acf_at(const double *acf, size_t n, int64_t d)
{
    uint64_t a = d < 0 ? (uint64_t)(-d) : (uint64_t)d;
    return a < n ? acf[a] : 0.0;
}

/* Lag covariance of the filtered rate of each term's internal-rate input, at lag d in
 * internal samples, per unit coefficient^2 times tau_int (N) or tau_int^2 (Q): white
 * input: acf(d); Q (the difference of a white angle error): 2 acf(d) - acf(d-1) - acf(d+1). */
static double lag_cov(int q, const double *acf, size_t n, int64_t d)
{
    if (!q)
        return acf_at(acf, n, d);
    return 2.0 * acf_at(acf, n, d) - acf_at(acf, n, d - 1) - acf_at(acf, n, d + 1);
}

/* The read pattern's period in reads (K(P) = P r exactly), or 0 when none <= the cap. */
static uint64_t read_period(double int_hz, double read_hz)
{
    for (uint64_t p = 1; p <= MODEL_DECIM_PERIOD_MAX; p++) {
        long double x = (long double)p * (long double)int_hz / (long double)read_hz;
        if (x == floorl(x))
            return p;
    }
    return 0;
}

int model_decim_init(struct model_decim *d, double int_hz, double read_hz, unsigned filter_m)
{
    double acf[MODEL_FILTER_TAPS];

    if (!d || !(int_hz > 0.0) || !(read_hz > 0.0) || !isfinite(int_hz) || !isfinite(read_hz) ||
        read_hz > int_hz || int_hz / read_hz > READOUT_MAX_RATIO || filter_m > 7)
        return -EINVAL;
    memset(d, 0, sizeof *d);
    d->int_hz = int_hz;
    d->read_hz = read_hz;
    d->filter_m = filter_m;
    size_t n = filter_acf(filter_m, acf);
    uint64_t period = read_period(int_hz, read_hz);
    d->exact = period != 0;
    d->positions = period ? period : MODEL_DECIM_PERIOD_MAX;
    /* reads k apart are >= k internal samples apart (r >= 1): nothing beyond lag n + 1 */
    d->nlag = n + 2 < MODEL_DECIM_LAGS ? n + 2 : MODEL_DECIM_LAGS;
    for (int q = 0; q < 2; q++) {
        double *rho = q ? d->rho_q : d->rho_n;
        for (size_t k = 0; k < d->nlag; k++) {
            long double sum = 0.0L;
            for (uint64_t j = 0; j < d->positions; j++) {
                uint64_t a = readout_sample(int_hz, read_hz, j);
                uint64_t b = readout_sample(int_hz, read_hz, j + k);
                sum += lag_cov(q, acf, n, (int64_t)(b - a));
            }
            rho[k] = (double)(sum / (long double)d->positions);
        }
    }
    d->s_n = d->rho_n[0];
    for (size_t k = 1; k < d->nlag; k++)
        d->s_n += 2.0 * d->rho_n[k];
    return 0;
}

/* (1/(2 m^2)) [2 m rho(0) + 2 sum_{k=1}^{2m-1} w(k) rho(k)], w(k) = 2 max(m - k, 0) -
 * min(k, 2m - k): E[D^2] / (2 m^2) of the +-1 cluster kernel over reads of covariance rho. */
static double cluster_avar(const double *rho, size_t nlag, uint64_t m)
{
    long double sum = 2.0L * (long double)m * rho[0];
    for (uint64_t k = 1; k < nlag && k < 2 * m; k++) {
        int64_t w = 2 * (k < m ? (int64_t)(m - k) : 0) - (int64_t)(k < 2 * m - k ? k : 2 * m - k);
        sum += 2.0L * (long double)w * rho[k];
    }
    return (double)(sum / (2.0L * (long double)m * (long double)m));
}

double model_decim_white(const struct model_decim *d, uint64_t m)
{
    if (!d || m == 0)
        return NAN;
    return cluster_avar(d->rho_n, d->nlag, m);
}

double model_decim_n_gain(const struct model_decim *d)
{
    return d->int_hz / d->read_hz * d->s_n;
}

double model_basis_decim(enum term t, uint64_t m, double tau0, const struct model_decim *d)
{
    if (!d || m == 0 || !(tau0 > 0.0) || !isfinite(tau0))
        return NAN;
    switch (t) {
    case TERM_N: /* per unit N_read^2 = N^2 r s: -> 1/tau at large m */
        return cluster_avar(d->rho_n, d->nlag, m) / (tau0 * d->s_n);
    case TERM_Q: /* per unit Q^2: the covariances are per Q^2 / tau_int^2 */
        return cluster_avar(d->rho_q, d->nlag, m) * d->int_hz * d->int_hz;
    case TERM_B: { /* the generator's excess at the same tau in internal samples */
        double mi = nearbyint((double)m * d->int_hz / d->read_hz);
        return model_basis(TERM_B, mi < 1.0 ? 1u : (uint64_t)mi, 1.0 / d->int_hz);
    }
    case TERM_K:
    case TERM_R:
        return model_basis(t, m, tau0);
    default:
        return NAN;
    }
}

/* ---- rounding to counts ------------------------------------------------------------- */

/* P(round(X) = k) for X ~ N(mu, s^2), s > 0: the Gaussian mass of [k - 1/2, k + 1/2), each
 * side by erfc on its own tail so that far tails keep their digits. */
static double round_mass(double k, double mu, double s)
{
    double a = (k - 0.5 - mu) / (s * M_SQRT2), b = (k + 0.5 - mu) / (s * M_SQRT2);
    if (a >= 0.0)
        return 0.5 * (erfc(a) - erfc(b));
    if (b <= 0.0)
        return 0.5 * (erfc(-b) - erfc(-a));
    return 1.0 - 0.5 * (erfc(-a) + erfc(b));
}

int model_rounded_moments(double mu, double s, double *mean, double *var)
{
    if (!isfinite(mu) || !isfinite(s) || s < 0.0 || !mean || !var)
        return -EINVAL;
    if (s == 0.0) {
        *mean = nearbyint(mu);
        *var = 0.0;
        return 0;
    }
    if (s > MODEL_ROUND_SHEPPARD_S) {
        *mean = mu;
        *var = s * s + 1.0 / 12.0;
        return 0;
    }
    /* moments about c = round(mu): no cancellation for a large offset */
    double c = nearbyint(mu), span = ceil(40.0 * s) + 1.0;
    long double m1 = 0.0L, m2 = 0.0L;
    for (double j = -span; j <= span; j += 1.0) {
        double p = round_mass(c + j, mu, s);
        m1 += (long double)p * j;
        m2 += (long double)p * j * j;
    }
    *mean = c + (double)m1;
    *var = (double)(m2 - m1 * m1);
    return 0;
}

/* The mu whose rounded output at @s has mean @mean (|E round(X) - mu| <= 1/2). */
static double rounded_mu(double mean, double s)
{
    double lo = mean - 1.0, hi = mean + 1.0, m, v;
    for (int it = 0; it < 60; it++) {
        double mid = 0.5 * (lo + hi);
        model_rounded_moments(mid, s, &m, &v);
        if (m < mean)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

int model_rounded_input(double mean, double var, double *mu, double *s)
{
    double m, v, lo = 0.0, hi = sqrt(var > 0.0 ? var : 0.0) + 1.0;

    if (!isfinite(mean) || !isfinite(var) || var < 0.0 || !mu || !s)
        return -EINVAL;
    for (int it = 0; it < 60; it++) {
        double mid = 0.5 * (lo + hi);
        model_rounded_moments(rounded_mu(mean, mid), mid, &m, &v);
        if (v < var)
            lo = mid;
        else
            hi = mid;
    }
    *s = 0.5 * (lo + hi);
    *mu = rounded_mu(mean, *s);
    return 0;
}

/*
 * model.h - the exact discrete Allan variance of each noise-model term (terms.h), the
 * basis the fit uses and the truth the tests check against.
 *
 * For a term with coefficient c, AVAR_term(m) = c^2 * model_basis(term, m, tau0), in
 * (deg/s)^2 with c in terms.h units:
 *   N  white rate, per-sample variance N^2/tau0:       basis 1/tau                (exact)
 *   K  sampled random walk, step variance K^2 tau0:    basis (2m^2 + 1) tau0/(6m) (exact;
 *      = tau/3 + tau0^2/(6 tau): the continuous tau/3 is 33 % low at m = 1)
 *   B  flicker rate, the sim/noise.c generator:        basis (2 ln2 / pi)(1 + e(m))
 *      (exact for m <= 4, asymptotic beyond: see below)
 *   R  ramp Omega_k = R k tau0:                        basis tau^2 / 2            (exact)
 *   Q  white angle error of variance Q^2:              basis 3 / tau^2            (exact)
 *   G  stationary AR(1) of variance G^2, phi = exp(-tau0/Tc) (first-order Gauss-Markov,
 *      Zhang 2008), with eps = 1 - phi:                basis
 *        [m (1 - phi^2) - phi (1 - phi^m)(3 - phi^m)] / (m^2 eps^2)        (exact)
 *      evaluated as written when m eps >= 0.1, else as the same polynomial expanded in
 *      eps (exact identity, every coefficient by the binomial theorem):
 *        (1/m^2) sum_{k=3}^{2m+1} (-1)^(k+1) [C(2m+1, k) - 4 C(m+1, k)] eps^(k-2)
 *      (the closed form loses 2 log10(1/(m eps)) digits to cancellation; the series
 *      converges like (2 m eps)^k / k!). Limits: tau << Tc a random walk of K^2 = 2 G^2/Tc,
 *      tau >> Tc white of N^2 = 2 G^2 Tc; sigma peaks at tau = 1.893 Tc at 0.6174 G.
 *   V  sampled sinusoid A sin(omega k + theta), omega = 2 pi f tau0, averaged over a
 *      uniform phase theta:                            basis
 *        sin^4(m omega / 2) / (m^2 sin^2(omega / 2))                        (exact)
 *      (the continuous A^2 sin^4(pi f tau) / (pi f tau)^2 is its limit for f tau0 -> 0).
 *      A is the PEAK amplitude (RMS = A / sqrt 2). The form is periodic and even in
 *      omega: a frequency above Nyquist gives its alias's AVAR (scenes refuse f >= 1/(2
 *      tau0)). Unlike the noise terms a sinusoid's AVAR estimate scatters little about
 *      this expectation (its phase is averaged over the clusters of the record).
 * with tau = m tau0. G and V need their struct term_shape (the _sh functions below);
 * without one (the plain functions) their basis is NaN.
 *
 * B at small m. The asymptotic flicker AVAR B^2 2 ln2/pi is not what a discrete flicker
 * record shows at the first cluster sizes, and a fit of N and B on the asymptotic basis
 * pushes the excess into N (1/tau) and B. The basis carries the exact excess e(m) of the
 * project's own B generator (sim/noise.h: J + 1 AR(1) processes, variance B^2 ln10/pi
 * each, phi_j = exp(-10^-j)) in the limit J -> infinity:
 *   e(1) = +22.636 %, e(2) = +9.617 %, e(3) = +4.509 %, e(4) = +1.349 %, e(m > 4) = 0
 * (for J >= 3, i.e. records of more than 100 samples, the finite-J excess is lower by
 * at most 5.1e-4 at m <= 4). Beyond m = 4 the generator ripples within +-3 % about the
 * asymptote (-0.5 % at m = 5, -1.6 % at m = 7, +1.4 % at 16, ...; a roll-off near the
 * record length): an artefact of the decade spacing, not modelled, so B keeps its
 * IEEE 952 meaning there.
 * Why modelled and not cut: measured on simulated records (sim/noise.c, 50 Hz, 25 min,
 * rounded to counts by adis_quantize, avar_counts on the octave grid to n/4, fit_nnls
 * of the generated terms, 1000 seeds; bias/sd in % of N_est/N_eff and B_est/B):
 *                                 (a) X axis: N 0.0516, B 0.0144  (c) N 0.01, B 0.2
 *                                     N             B                N           B
 *   asymptotic basis, all m         +0.00/0.28   -0.8/12.8        +38.1/2.0   -1.72/0.63
 *   m < 8 left out when B is fitted -0.02/0.63   -0.8/13.0        -41.8/51.5  +0.27/1.26
 *   m < 4 left out when B is fitted -0.01/0.45   -0.7/12.9         +9.6/15.8  -0.30/1.10
 *   e(m) as above                   -0.00/0.28   -0.8/12.8         +0.40/3.23 -0.10/0.64
 * On the paper's X axis B is 0.07 % of the m = 1 AVAR and every choice gives the same N
 * and B (also with K and Q fitted); a cut only costs precision (N sd x1.6 to x2.3, Q sd
 * x4 to x11 with K and Q). Where B dominates the short taus a cut leaves N unidentified:
 * select_terms() (candidates N K B R Q, 500 seeds) then drops N (m < 8: N kept in 5 %
 * of the records) or takes Q for it (m < 4: Q kept in 65 %); with e(m) the exact set is
 * chosen in 88 % (75 % on the asymptotic basis). A cut that depends on the mask also
 * makes the chi2 of fits with and without B cover different points: an absent B is
 * kept in 18 % (m < 8) or 15 % (m < 4) of X-axis N+K+Q records instead of 10 %.
 * Limit: the excess depends on how the flicker is generated. Kasdin's discrete flicker
 * (fractional integration, d = 1/2) has an AVAR excess of +44.3, +15.4, +5.0 % at
 * m = 1, 2, 4 (the published +20, +7.4, +2.5 % are its ADEV excess); a device that
 * averages a physical 1/f rate over each sample shows none. Where such a B dominates at
 * m <= 4 the fit biases N (case c: +35 % for Kasdin flicker, -62 % for flicker averaged
 * from 16x the rate; no basis and no cut is right for all three). Elsewhere e(m) moves
 * the model by e(m) times B's share of the AVAR (0.017 % at m = 1 on the X axis).
 */
#ifndef GB_MODEL_H
#define GB_MODEL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "core/terms.h"

#define MODEL_FILTER_TAPS      255u /* the SENS_AVG cascade at M = 7: 2 * 128 - 1 taps */
#define MODEL_DECIM_LAGS       (MODEL_FILTER_TAPS + 2u)
#define MODEL_DECIM_PERIOD_MAX 10000u /* read positions averaged when no period is found */

/** model_basis() - AVAR per unit squared coefficient; NaN for a bad term, m == 0 or tau0 <= 0,
 * and for G and V (they need a shape: model_basis_sh()). */
double model_basis(enum term t, uint64_t m, double tau0);

/**
 * model_basis_sh() - model_basis() with the second parameters of G and V: G needs
 * sh->gm_tc_s finite and > 0, V sh->vib_hz finite and > 0 (else NaN; @sh NULL: NaN for G
 * and V). Other terms ignore @sh.
 */
double model_basis_sh(enum term t, uint64_t m, double tau0, const struct term_shape *sh);

/**
 * model_vib_gain() - the SENS_AVG filter M's amplitude gain at V's frequency: two cascaded
 * boxcars of L = 2^M taps, D^2 with D = sin(L omega/2) / (L sin(omega/2)), omega =
 * 2 pi f tau0 (1 for M = 0; NaN for M > 7 or a bad f, tau0). A sinusoid comes out of
 * the filter as a sinusoid of amplitude gain x A (after 2 (L - 1) samples).
 */
double model_vib_gain(double vib_hz, double tau0, unsigned filter_m);

/**
 * model_avar() - the model's AVAR at m: sum over the terms in @mask of coef[t]^2 * basis.
 * @coef: TERM_COUNT coefficients in terms.h units (entries outside @mask are ignored).
 */
double model_avar(const double coef[TERM_COUNT], unsigned mask, uint64_t m, double tau0);

/** model_avar_sh() - model_avar() with G's and V's shape (see model_basis_sh()). */
double model_avar_sh(const double coef[TERM_COUNT], unsigned mask, uint64_t m, double tau0,
                     const struct term_shape *sh);

/**
 * model_alpha() - the noise type (edf.h convention) that dominates the model at m: the
 * alpha of the largest term (N 0, K -2, B -1, R -2, Q +2). 0 when @mask is empty.
 */
int model_alpha(const double coef[TERM_COUNT], unsigned mask, uint64_t m, double tau0);

/**
 * model_alpha_sh() - model_alpha() with G and V: G counts as random-walk rate (-2) at
 * tau < Tc and white rate (0) beyond (its two limits; an approximation near the peak);
 * V never dominates (a sinusoid is not a power-law noise and its estimate scatters less
 * than any: the EDF is that of the largest other term, 0 when V is alone).
 */
int model_alpha_sh(const double coef[TERM_COUNT], unsigned mask, uint64_t m, double tau0,
                   const struct term_shape *sh);

/**
 * model_filter_s1() - S1 = sum over lags l of |l| r(l), where r is the autocorrelation of
 * the device's SENS_AVG filter (two cascaded boxcars of 2^M taps at the sample rate,
 * unit DC gain), in samples; 0 for M = 0; NaN for M > 7.
 */
double model_filter_s1(unsigned filter_m);

/**
 * model_filter_m_min() - the smallest m for which model_basis_filtered() is exact:
 * 2^(M+1) - 2 (the filter's autocorrelation spans |l| <= 2^(M+1) - 2), at least 1.
 */
uint64_t model_filter_m_min(unsigned filter_m);

/**
 * model_basis_filtered() - model_basis() of a record that went through the SENS_AVG filter
 * M. White rate noise becomes exactly (1/tau)(1 - 3 S1 / (2m)) for m >= the minimum above:
 * with c the +-1 cluster kernel, Var D = s^2 sum_l r(l) (2m - 3|l|) = s^2 (2m - 3 S1). The
 * other terms change only below that minimum (their spectra are concentrated far below
 * the filter's cut-off) and keep their basis. NaN for m below the minimum.
 */
double model_basis_filtered(enum term t, uint64_t m, double tau0, unsigned filter_m);

/**
 * model_basis_filtered_sh() - model_basis_filtered() with G's and V's shape: V's basis
 * times model_vib_gain()^2 (exact for a sinusoid), G's unchanged (exact in the limit
 * Tc >> 2^M tau0, like the other low-frequency terms).
 */
double model_basis_filtered_sh(enum term t, uint64_t m, double tau0, unsigned filter_m,
                               const struct term_shape *sh);
/*
 * Host reads (core/readout.h): a record of reads at f_read of a device sampling at f_int,
 * r = f_int / f_read >= 1; read j returns internal sample K(j) = floor(j r) of the
 * SENS_AVG-filtered output (kernel h, autocorrelation a(l) = sum_i h_i h_{i+l}, sum 1).
 *
 * White rate noise of per-sample variance s_w^2 = N^2 / tau_int: reads j and j + k have
 * covariance s_w^2 a(K(j+k) - K(j)); it depends on j when r is not an integer, and the
 * overlapping estimator averages over positions, so the model uses the position average
 *   rho(k) = mean_j a(K(j+k) - K(j))          (per unit s_w^2)
 * and AVAR(m) = s_w^2 (1/(2 m^2)) [2 m rho(0) + 2 sum_{k=1}^{2m-1} w(k) rho(k)],
 * w(k) = 2 max(m - k, 0) - min(k, 2m - k) (E[D^2] of the +-1 cluster kernel c: sum over
 * pairs c_i c_l rho(|i - l|), and sum_i c_i c_{i+k} = w(k)). Exact for every m when r is
 * an integer, and for non-integer r the expectation averaged over a whole period of the
 * read pattern (25 reads at r = 5.12; when no period <= MODEL_DECIM_PERIOD_MAX exists,
 * that many positions: exact = false). Without a filter rho = (1, 0, ...): the reads are
 * white with the per-sample variance, the aliased level N_read^2 = N^2 r. With one,
 * reads overlap when the filter spans more than floor(r) samples (2L - 1 > floor(r)).
 * (The cascade's a(l) is used, not the single boxcar's max(0, L - l) / L^2.)
 *
 * Convention (read rate): the N the record shows is its long-tau white level,
 *   N_read^2 = N^2 r s,  s = rho(0) + 2 sum_{k>=1} rho(k)
 * (AVAR -> N_read^2 / tau at tau >> the filter; s = 1 at r = 1: the filter keeps the
 * level; s = rho(0) = sum h^2 without overlap: N_read^2 = s_int^2 tau_read, s_int^2 the
 * filtered per-sample variance). model_basis_decim(N) is AVAR per unit N_read^2.
 * Rounding adds lsb^2 / 12 per read, white: N_eff^2 = N_read^2 + lsb^2 tau_read / 12.
 *
 * The other terms, by what their internal-rate AVAR becomes at tau = m tau_read:
 *   Q  the difference of a white angle error: covariance 2a(d) - a(d-1) - a(d+1) per
 *      Q^2 / tau_int^2, the same position average (exact like N). Decimation does not
 *      telescope the angle differences: Q's 3 Q^2 / tau^2 turns into white aliasing,
 *      ~ 2 Q^2 r / (tau_int tau) without a filter, and N and Q can no longer be told apart;
 *   K  a sampled random walk is one at the read rate: (2m^2 + 1) tau_read / (6m), exact for
 *      integer r without a filter (the filter changes it below its span only);
 *   R  the ramp: tau^2 / 2 (for non-integer r the cluster sums jitter by <= 1 sample in
 *      m r: relative 1 / (m r), not modelled);
 *   B  the generator's excess e(m') at the same tau in internal samples, m' = round(m r)
 *      (its slow processes are sampled as they are; its fastest, correlation time
 *      tau_int, aliases into white: B^2 ln10/pi per read at most, not modelled).
 */
struct model_decim {
    double int_hz, read_hz; /* internal and read rates, Hz; read_hz <= int_hz */
    unsigned filter_m;
    uint64_t positions;             /* read positions averaged (the period when exact) */
    bool exact;                     /* positions is a whole period of the read pattern */
    size_t nlag;                    /* rho_*[k] for k < nlag; 0 beyond */
    double rho_n[MODEL_DECIM_LAGS]; /* white input: rho(k) per unit s_w^2 */
    double rho_q[MODEL_DECIM_LAGS]; /* Q input, per unit Q^2 / tau_int^2 */
    double s_n;                     /* rho_n(0) + 2 sum rho_n(k) */
};

/**
 * model_decim_init() - the read structure of @int_hz read at @read_hz (read_hz <= int_hz,
 * ratio <= READOUT_MAX_RATIO) through filter M. Costs nlag x positions x 2 K(j) pairs
 * (<= 257 x 10^4). Return: 0 or -EINVAL.
 */
int model_decim_init(struct model_decim *d, double int_hz, double read_hz, unsigned filter_m);

/** model_decim_white() - AVAR(m) of the reads per unit s_w^2 (the bracket above). */
double model_decim_white(const struct model_decim *d, uint64_t m);

/** model_decim_n_gain() - N_read^2 / N^2 = r s. */
double model_decim_n_gain(const struct model_decim *d);

/**
 * model_basis_decim() - model_basis() of a read record (tau0 = 1 / read_hz): N per unit
 * N_read^2, the others per unit coefficient^2, as above. NaN for m == 0, a bad term or
 * tau0.
 */
double model_basis_decim(enum term t, uint64_t m, double tau0, const struct model_decim *d);

/*
 * Rounding to counts (the device's last step, sim/adis.c adis_quantize), in LSB units.
 * For X ~ Normal(mu, s^2) the output round(X) takes the value k with probability
 *   P(k) = Phi((k + 1/2 - mu) / s) - Phi((k - 1/2 - mu) / s)
 * and for iid input it is iid: its variance is exactly sum P(k) k^2 - (sum P(k) k)^2. The
 * offset's fractional LSB matters: at s = 0.1, mu = 0 gives 1.5e-7, mu = 0.5 gives 0.25.
 * Sheppard's s^2 + 1/12 is the large-s limit (the difference is below
 * 2 exp(-2 pi^2 s^2) / pi^2: 1e-5 at s = 0.5, far below a double's epsilon beyond s = 1.5).
 */

/**
 * model_rounded_moments() - the exact mean and variance of round(X), X ~ N(@mu, @s^2), in
 * LSB (@s >= 0; s = 0: the constant round(mu)). Summed over k within mu +- 40 s (+ 1);
 * for s > MODEL_ROUND_SHEPPARD_S the limit mu, s^2 + 1/12 (exact to double precision).
 * Return: 0, or -EINVAL (a non-finite @mu or @s, or @s < 0).
 */
#define MODEL_ROUND_SHEPPARD_S 8.0
int model_rounded_moments(double mu, double s, double *mean, double *var);

/**
 * model_rounded_input() - the input (mu, s) whose rounded output has mean @mean and
 * variance @var (LSB, LSB^2): the inverse of model_rounded_moments() (bisection on s,
 * mu for each s by bisection on the mean; both monotone). @var below what s -> 0 gives
 * for the nearest mu (a constant output): s = 0. Return: 0 or -EINVAL.
 */
int model_rounded_input(double mean, double var, double *mu, double *s);

#endif

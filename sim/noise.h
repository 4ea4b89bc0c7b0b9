/*
 * noise.h - the sensor-error rate of one gyro: only the terms a scene lists, each from its
 * own seeded generator, summed per sample (deg/s).
 *
 * Generators, sample period tau0, global sample index k = 0, 1, ... (t_k = k tau0), g_k
 * standard Gaussian deviates:
 *   N  white rate noise: sigma_N g_k, per-sample sigma_N = N / sqrt(tau0)
 *      (AVAR N^2 / tau)
 *   K  bias random walk b_k = b_{k-1} + K sqrt(tau0) g_k, b_0 = K sqrt(tau0) g_0
 *      (i.e. b_{-1} = 0; exact AVAR (2m^2+1) K^2 tau0 / (6m))
 *   B  bias instability (flicker), b_generator NOISE_B_GM (the default): a sum of J + 1
 *      first-order Gauss-Markov processes, one per decade of correlation time,
 *      T_j = tau0 10^j for j = 0..J, J the smallest with T_J >= record_samples tau0.
 *      Each is an AR(1), x_k = phi_j x_{k-1} + w_k with
 *      phi_j = exp(-tau0/T_j) and Var w = s^2 (1 - phi_j^2), of process variance
 *      s^2 = B^2 ln(10) / pi (so that the summed PSD approximates the one-sided flicker
 *      PSD B^2 / (pi f) of IEEE 952), started in its stationary distribution (x_{-1} drawn
 *      from N(0, s^2)). O(J) work and state per sample; J = 6 for a 10^6-sample record.
 *      Flat range, measured from the exact discrete AVAR of the sum (the AR(1) AVAR of
 *      Zhang 2008 summed over j) relative to (0.664 B)^2 = B^2 2 ln2 / pi, cluster size
 *      m = tau / tau0, for J = 2..6 in the narrowest case T_J = record:
 *        within +-3 %:  4 <= m <= 0.3 T_J/tau0 (at least 0.3 of the record; ripple
 *                       about +-2 %, the worst point -2.8 % near 0.07 T_J)
 *        within +-10 %: 2 <= m <= 0.68 T_J/tau0
 *        m = 1 is +22.6 %, m = 2 +9.6 %, m = 3 +4.5 %; beyond ~0.3 T_J the AVAR falls.
 *      When T_J is well above the record (e.g. a record of 2 10^5 samples, T_J = 10^6) the
 *      flat range extends to the largest m = n/2 the record allows.
 *      Cost: J + 1 Gaussian draws and multiply-adds per sample, 24 (J + 1) bytes of state
 *      (7 draws, 168 bytes for a 10^6-sample record); stationary from the first sample.
 *   B, b_generator NOISE_B_KASDIN: Kasdin's (1995) flicker generator (flicker.h): white
 *      w_k of sd B filtered by (1 - z^-1)^(-1/2) (h_0 = 1, h_j = h_{j-1} (j - 1/2)/j),
 *      zero history before k = 0, filter length L = min(record_samples, 2^22), by
 *      overlap-save FFT convolution in blocks of P (the power of two >= L). The one-sided
 *      PSD is B^2/(pi f), so the AVAR asymptote is exactly (0.664 B)^2 (derivation in
 *      flicker.c). Exact expected AVAR of a record of n <= L samples relative to
 *      (0.664 B)^2 (from h, the same for n = 2^17 and 2^20):
 *        m = 1 +44.3 %, m = 2 +15.4 %, m = 3 +8.0 %, m = 4 +5.0 %, m = 5 +3.4 %;
 *        within +-3 %:  6 <= m <= n/4 (-1.85 % at n/4; -0.04 % at n/128),
 *      i.e. flat up to the largest m of the record. Past the first block (a run longer
 *      than record_samples, or than 2^22) the filter is truncated at L: stationary, within
 *      3 % for 6 <= m <= L/9, then high (+7 % at L/4, +44 % at L), white-like beyond.
 *      Cost: 1 Gaussian draw per sample plus one forward and one inverse radix-2 FFT of 2P
 *      per P samples, O(log P) per sample (about 0.5 us per sample at 2^20 with -O2; the
 *      whole record on the first noise_fill() when it fits one block); memory 40 bytes per
 *      block sample (40..80 bytes per record sample, 160 MiB at the cap). The first
 *      sample is B g_0 (variance B^2): the process starts with the record, not stationary.
 *   R  rate ramp R tau0 k (the product (R tau0) k; k as double is exact for k < 2^53)
 *   Q  angle quantization in its dithered limit: a white angle error e_k, uniform on
 *      [-q/2, q/2) with q = sqrt(12) Q, enters the rate as (e_k - e_{k-1}) / tau0; e_{-1} is
 *      drawn at creation, so the first sample is like every other (AVAR exactly
 *      3 Q^2 / tau^2 in expectation)
 *   G  first-order Gauss-Markov bias of stationary sd G and correlation time Tc
 *      (shape.gm_tc_s): the exact discrete AR(1) x_k = phi x_{k-1} + G sqrt(1 - phi^2) g_k,
 *      phi = exp(-tau0/Tc), x_{-1} drawn from N(0, G^2) at creation (stationary from the
 *      first sample; exact AVAR model.h). One draw and one multiply-add per sample.
 *   V  vibration A sin(2 pi f k tau0 + theta), A the PEAK amplitude (deg/s), f =
 *      shape.vib_hz, theta uniform on [0, 2 pi) drawn at creation. The phase is taken as
 *      2 pi frac(f tau0 k) + theta (error at most 2^-53 f tau0 k cycles: 1e-7 cycles after
 *      1e9 cycles). No draw per sample. Any f > 0 is generated; above 1/(2 tau0) the
 *      samples are those of the alias (scenes refuse such an f).
 *   bias  constant, deg/s
 * The sample is bias + N + K + B + R + Q + G + V, added in that order.
 *
 * Each term draws from its own gsl_rng (mt19937), seeded by noise_seed(seed, gyro, term),
 * so adding or removing a term never changes another term's realization, and absent terms
 * cost nothing. Gaussian deviates by the ziggurat method (gsl_ran_gaussian_ziggurat),
 * uniforms by gsl_rng_uniform. Note: GSL's mt19937 keeps only the low 32 bits of its seed
 * (and maps 0 to 4357), so two of a run's streams coincide with probability about
 * streams^2 / 2^33 (1.5e-6 for 16 gyros x 7 terms).
 */
#ifndef GB_NOISE_H
#define GB_NOISE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "core/terms.h"

/** The generator of the B term (bias instability). */
enum noise_b_generator {
    NOISE_B_GM = 0, /* sum of Gauss-Markov processes, one per decade (the default) */
    NOISE_B_KASDIN  /* Kasdin's fractional-integration flicker generator (flicker.h) */
};

/** What to generate. */
struct noise_params {
    double tau0_s;           /* sample period, s (> 0) */
    uint64_t record_samples; /* record length, for B's slowest process (>= 1 with B) */
    unsigned terms;          /* TERM_BIT mask */
    double coef[TERM_COUNT]; /* terms.h units, > 0 for terms in the mask */
    bool has_bias;
    double bias_dps;
    enum noise_b_generator b_generator; /* B's generator; 0 (zero-initialized) = GM sum */
    struct term_shape shape;            /* G's Tc and V's f (terms.h), for G and V only */
};

struct noise;

/**
 * noise_seed() - the seed of one term's generator from the run seed and the gyro index,
 * so every gyro and term has an independent stream: with mix(x) the splitmix64 output
 * function of the state x + 0x9E3779B97F4A7C15,
 *   noise_seed = mix(mix(mix(run_seed) ^ gyro_index) ^ t).
 */
uint64_t noise_seed(uint64_t run_seed, unsigned gyro_index, enum term t);

/**
 * noise_create() - a generator for one gyro. Draws the start values (B's x_{-1} (GM
 * sum; Kasdin's B draws nothing at creation), Q's e_{-1}, G's x_{-1}, V's phase) from the terms'
 * own streams. Coefficients of terms not in the mask are ignored. Return: the generator, or NULL
 * with errno EINVAL (bad parameters: @p NULL, tau0 not finite and > 0, a mask bit outside TERM_ALL,
 * a coefficient in the mask not finite and > 0, a per-sample scale that overflows (e.g. N /
 * sqrt(tau0)), B in the mask with record_samples 0, G with shape.gm_tc_s or V with shape.vib_hz not
 * finite and > 0, has_bias with a non-finite bias, an unknown b_generator) or ENOMEM (with GSL's
 * default error handler an allocation failure inside gsl_rng_alloc aborts instead; the programs and
 * tests call gsl_set_error_handler_off()).
 */
struct noise *noise_create(const struct noise_params *p, uint64_t run_seed, unsigned gyro_index);

/** noise_destroy() - free; NULL does nothing. */
void noise_destroy(struct noise *g);

/**
 * noise_fill() - the next @n samples of the error rate (deg/s) into @out (caller-owned).
 * The sample index continues across calls; the output of a run does not depend on how it
 * is split into calls (bit-identical). @n = 0, or a NULL @g or @out, does nothing.
 */
void noise_fill(struct noise *g, double *out, size_t n);

/**
 * noise_fill_parts() - as noise_fill(), and each term's own contribution (deg/s) into
 * parts[t] when parts and parts[t] are not NULL (n doubles each; zeros for a term not in
 * the mask). @out is bit-identical to noise_fill()'s: bias, then each term added in
 * TERM order. For --truth files.
 */
void noise_fill_parts(struct noise *g, double *out, double *const parts[TERM_COUNT], size_t n);

#endif

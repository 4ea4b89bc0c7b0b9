/*
 * flicker.h - Kasdin's (1995) flicker (1/f) noise generator: white noise w_k (sd
 * sigma_white) through the fractional integrator (1 - z^-1)^(-1/2), streamed.
 *
 * Definition, k = 0, 1, ... the global output index:
 *   y_k = sum_{j=0}^{min(k, L-1)} h_j w_{k-j},   w_{-1} = w_{-2} = ... = 0 (zero start),
 *   h_0 = 1, h_j = h_{j-1} (j - 1/2) / j   (= C(2j, j) / 4^j, alpha = 1 in Kasdin's notation),
 *   L = min(record_samples, FLICKER_MAX_FILTER) the filter length.
 * For k < L this is Kasdin's exact flicker process of a bounded record (the fractional
 * integral of the white stream since its start); past the cap the filter is truncated, so
 * the output stays stationary but loses the flicker content below ~1/(L tau0).
 *
 * Scale (derivation in flicker.c): the one-sided PSD is sigma_white^2 / (pi f) for
 * f << 1/tau0, independent of tau0, so the AVAR's asymptote is 2 ln2 sigma_white^2 / pi
 * = (0.664 sigma_white)^2: sigma_white = B gives IEEE 952's bias instability B exactly.
 * The exact expected AVAR of a record of n <= L samples (computed from h, see
 * tests/unit/test_flicker.c), relative to that asymptote, cluster size m:
 *   m = 1: +44.3 % (the stationary 2 sigma^2/pi, ratio 1/ln2), m = 2: +15.4 %,
 *   m = 3: +8.0 %, m = 4: +5.0 %, m = 5: +3.4 %; within +-3 % for 6 <= m <= n/4 (the zero
 *   start costs -0.04 % at n/128, -0.35 % at n/16, -1.85 % at n/4); the same for n = 2^17
 *   and 2^20. Past the first block (outputs k >= P) the filter is truncated at L taps:
 *   the output is stationary, within +-3 % for 6 <= m <= L/9, then reads high (+3.2 % at
 *   L/8, +7 % at L/4, +44 % at m = L) as it turns white-like for m >> L.
 *
 * Method: overlap-save FFT convolution with one block of P output samples, P the power of
 * two >= L: per block, the previous P and the next P white deviates (2P real values) are
 * transformed (GSL radix-2, in place), multiplied by the transform of h zero-padded to 2P,
 * and transformed back; the last P values are the outputs. For a record of n <= P samples
 * the first call therefore computes the whole record at once (one forward + one inverse
 * FFT of 2P, O(log P) per sample); longer runs continue in blocks of P.
 * Memory: 5P doubles = 40 bytes per block sample (filter spectrum 2P, work 2P, previous
 * inputs P), i.e. 40..80 bytes per record sample (P < 2L); at the cap 160 MiB.
 * Draws: P standard Gaussians (gsl_ran_gaussian_ziggurat) per block, in output order, from
 * the caller's rng, only when a block is needed; the output of a run does not depend on
 * how it is split into flicker_fill() calls (bit-identical).
 */
#ifndef GB_FLICKER_H
#define GB_FLICKER_H

#include <stddef.h>
#include <stdint.h>

#include <gsl/gsl_rng.h>

/* Longest filter: records beyond 2^22 samples get a filter truncated at 2^22 taps (the
 * truncated-filter case above: AVAR flat to m ~ 2^22/9 = 4.7e5 samples, high beyond). */
#define FLICKER_MAX_FILTER ((uint64_t)1 << 22)

struct flicker;

/** flicker_coefs() - h_0 .. h_{n-1} of the filter by the recurrence above (unit scale). */
void flicker_coefs(double *h, size_t n);

/**
 * flicker_create() - a generator of driving sd @sigma_white (finite, > 0) for a record of
 * @record_samples (>= 1; above FLICKER_MAX_FILTER the filter is truncated there). @rng is
 * borrowed, not owned: it must outlive the generator and is advanced only by
 * flicker_fill(). Draws nothing at creation.
 * Return: the generator, or NULL with errno EINVAL (bad parameter, NULL @rng), ENOMEM, or
 * EDOM (GSL's FFT of the filter failed; with GSL's error handler off).
 */
struct flicker *flicker_create(double sigma_white, uint64_t record_samples, gsl_rng *rng);

/** flicker_block() - the block length P (0 for NULL). */
size_t flicker_block(const struct flicker *f);

/**
 * flicker_fill() - write the next @n samples into @out (overwrites). @n = 0 does nothing.
 * Return: 0; -EINVAL for a NULL @f or @out (nothing done); or -EDOM / -ENOMEM when GSL's
 * FFT of a block fails (with GSL's error handler off): @out is then written only up to
 * the failed block and the generator's later output is undefined (destroy it).
 */
int flicker_fill(struct flicker *f, double *out, size_t n);

/** flicker_destroy() - free (not the rng); NULL does nothing. */
void flicker_destroy(struct flicker *f);

#endif

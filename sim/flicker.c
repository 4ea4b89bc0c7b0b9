/*
 * flicker.c - Kasdin's fractional-integration flicker generator (see flicker.h).
 *
 * Scaling. With w white of variance s^2 at period tau0, its two-sided PSD is s^2 tau0 on
 * |f| < 1/(2 tau0). The filter (1 - z^-1)^(-1/2) has |H|^2 = 1 / |1 - e^{-i omega}|
 * = 1 / (2 sin(omega/2)), omega = 2 pi f tau0, so the output's two-sided PSD is
 * s^2 tau0 / (2 sin(pi f tau0)) -> s^2 / (2 pi f) for f << 1/tau0, i.e. one-sided
 * h_{-1} / f with h_{-1} = s^2 / pi, tau0 cancelling (flicker is scale free). The AVAR of
 * flicker FM is 2 ln2 h_{-1}; directly from the discrete PSD, with the AVAR's transfer
 * function 4 sin^4(m omega/2) / (m^2 sin^2(omega/2)):
 *   AVAR(m) = (s^2 / 2pi) int_0^pi 4 sin^4(m omega/2) / (m^2 sin^2(omega/2)) d omega
 *                                    / (2 sin(omega/2))
 *           -> (2 s^2 / pi) int_0^inf sin^4(x) / x^3 dx = 2 ln2 s^2 / pi   (m -> inf,
 *              x = m omega / 2, sin(omega/2) ~ omega/2).
 * So s = B gives (0.664 B)^2 = B^2 2 ln2 / pi; the same integral at m = 1 gives 2 s^2/pi,
 * 1/ln2 = 1.443 times the asymptote. The record's finite start lowers the AVAR at large m
 * (flicker.h gives the measured range; tests/unit/test_flicker.c computes the exact
 * expectation from h and checks both).
 *
 * Overlap-save: block b produces y for k = bP .. bP + P - 1 from w_{(b-1)P} .. w_{bP+P-1}
 * (the first block's history is zero). The circular convolution of length 2P of that
 * window with h (L <= P taps) equals the linear one on the last P points, since
 * L - 1 <= P. GSL's radix-2 halfcomplex layout: r_0, r_1, .., r_{n/2}, i_{n/2-1}, .., i_1.
 *
 * Reference: N. J. Kasdin, "Discrete simulation of colored noise and stochastic processes
 * and 1/f^alpha power law noise generation", Proc. IEEE 83(5), 802-827, 1995.
 */
#include "sim/flicker.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_halfcomplex.h>
#include <gsl/gsl_fft_real.h>
#include <gsl/gsl_randist.h>

struct flicker {
    gsl_rng *rng; /* borrowed */
    size_t len;   /* L, filter taps */
    size_t P;     /* block length, power of two >= L */
    size_t pos;   /* next output in work[P + pos]; P = block used up */
    double *H;    /* 2P: halfcomplex transform of sigma h, zero-padded */
    double *work; /* 2P: window, then its convolution (outputs in the second half) */
    double *prev; /* P: the previous block's white deviates */
};

void flicker_coefs(double *h, size_t n)
{
    if (!h || n == 0)
        return;
    h[0] = 1.0;
    for (size_t j = 1; j < n; j++) /* h_{j-1} (2j - 1) first: exact while it fits 53 bits */
        h[j] = h[j - 1] * (double)(2 * j - 1) / (double)(2 * j);
}

/*
 * A GSL FFT status as 0 or -errno (with GSL's error handler off, as the programs set it).
 * The radix-2 transforms fail only with GSL_EDOM, for a length that is not a power of two;
 * the lengths here (2P) always are.
 */
static int fft_status(int status)
{
    if (status == GSL_SUCCESS)
        return 0;
    return status == GSL_ENOMEM ? -ENOMEM : -EDOM;
}

static size_t pow2_at_least(size_t n)
{
    size_t p = 1;

    while (p < n)
        p <<= 1;
    return p;
}

struct flicker *flicker_create(double sigma_white, uint64_t record_samples, gsl_rng *rng)
{
    struct flicker *f;
    uint64_t len = record_samples < FLICKER_MAX_FILTER ? record_samples : FLICKER_MAX_FILTER;

    if (!rng || !isfinite(sigma_white) || !(sigma_white > 0.0) || record_samples == 0) {
        errno = EINVAL;
        return NULL;
    }
    f = calloc(1, sizeof *f);
    if (!f) {
        errno = ENOMEM;
        return NULL;
    }
    f->rng = rng;
    f->len = (size_t)len;
    f->P = pow2_at_least(f->len);
    f->pos = f->P;
    f->H = calloc(2 * f->P, sizeof *f->H);
    f->work = calloc(2 * f->P, sizeof *f->work);
    f->prev = calloc(f->P, sizeof *f->prev); /* zero start: w_k = 0 for k < 0 */
    if (!f->H || !f->work || !f->prev) {
        flicker_destroy(f);
        errno = ENOMEM;
        return NULL;
    }
    flicker_coefs(f->H, f->len);
    for (size_t j = 0; j < f->len; j++)
        f->H[j] *= sigma_white;
    int err = fft_status(gsl_fft_real_radix2_transform(f->H, 1, 2 * f->P));
    if (err) {
        flicker_destroy(f);
        errno = -err;
        return NULL;
    }
    return f;
}

size_t flicker_block(const struct flicker *f)
{
    return f ? f->P : 0;
}

void flicker_destroy(struct flicker *f)
{
    if (!f)
        return;
    free(f->H);
    free(f->work);
    free(f->prev);
    free(f);
}

/* The next P outputs into work[P .. 2P-1]. Return: 0, or -errno of a failed FFT. */
static int next_block(struct flicker *f)
{
    const size_t P = f->P, n = 2 * P;
    double *w = f->work;
    const double *H = f->H;

    memcpy(w, f->prev, P * sizeof *w);
    for (size_t i = 0; i < P; i++)
        w[P + i] = gsl_ran_gaussian_ziggurat(f->rng, 1.0);
    memcpy(f->prev, w + P, P * sizeof *w);
    int err = fft_status(gsl_fft_real_radix2_transform(w, 1, n));
    if (err)
        return err;
    w[0] *= H[0];
    w[P] *= H[P];
    for (size_t i = 1; i < P; i++) {
        double a = w[i], b = w[n - i], c = H[i], d = H[n - i];

        w[i] = a * c - b * d;
        w[n - i] = a * d + b * c;
    }
    err = fft_status(gsl_fft_halfcomplex_radix2_inverse(w, 1, n));
    if (err)
        return err;
    f->pos = 0;
    return 0;
}

int flicker_fill(struct flicker *f, double *out, size_t n)
{
    if (!f || !out)
        return -EINVAL;
    while (n > 0) {
        size_t k;

        if (f->pos == f->P) {
            int err = next_block(f);
            if (err)
                return err;
        }
        k = f->P - f->pos < n ? f->P - f->pos : n;
        memcpy(out, f->work + f->P + f->pos, k * sizeof *out);
        f->pos += k;
        out += k;
        n -= k;
    }
    return 0;
}

/*
 * terms.h - the names, units and order of the gyro noise-model terms.
 *
 * The Allan-variance model of IEEE Std 952-1997 Annex C:
 *   AVAR(tau) = R^2 tau^2/2 + K^2 tau/3 + B^2 (2 ln2/pi) + N^2/tau + 3 Q^2/tau^2
 * Every coefficient is kept in degree/second based units (rate convention: the
 * input is an angular RATE, never an angle):
 *   N  angle random walk (white rate noise)   deg/sqrt(s)   (x60 -> deg/sqrt(h))
 *   K  rate random walk (bias random walk)    deg/s/sqrt(s)
 *   B  bias instability (flicker rate noise)  deg/s
 *   R  rate ramp                              deg/s^2
 *   Q  angle quantization                     deg
 * and two terms outside IEEE 952, each with a second, known or fitted, parameter
 * (struct term_shape):
 *   G  first-order Gauss-Markov bias: sigma   deg/s  (stationary sd of the process;
 *      correlation time Tc in s, fitted)       AVAR exact discrete AR(1) (model.h)
 *   V  sinusoidal vibration: amplitude A      deg/s  (PEAK amplitude, not RMS: the rate is
 *      A sin(2 pi f t + phase); frequency f in Hz, known)
 * N is a density (sqrt of the two-sided PSD), not a per-sample sigma: the per-sample
 * standard deviation of white rate noise sampled every tau0 is N/sqrt(tau0).
 *
 * A set of terms is a bit mask (1u << TERM_x); a scene names the terms it needs and
 * nothing else is simulated or fitted.
 */
#ifndef GB_TERMS_H
#define GB_TERMS_H

enum term { TERM_N = 0, TERM_K, TERM_B, TERM_R, TERM_Q, TERM_G, TERM_V, TERM_COUNT };

#define TERM_BIT(t) (1u << (unsigned)(t))
#define TERM_ALL    ((1u << TERM_COUNT) - 1u) /* every term: the valid bits of a mask */
/* The five IEEE 952 terms N K B R Q: the default candidates when no scene names the terms
 * (G needs no known parameter but is not a default; V needs its frequency). */
#define TERM_IEEE                                                                                  \
    (TERM_BIT(TERM_N) | TERM_BIT(TERM_K) | TERM_BIT(TERM_B) | TERM_BIT(TERM_R) | TERM_BIT(TERM_Q))

/** The second parameter of the two-parameter terms (0 when the term is absent). */
struct term_shape {
    double gm_tc_s; /* G: correlation time Tc, s (> 0) */
    double vib_hz;  /* V: frequency f, Hz (0 < f < the Nyquist frequency 1/(2 tau0)) */
};

/** term_name() - "N", "K", "B", "R", "Q", "G" or "V"; NULL for a value out of range. */
const char *term_name(enum term t);

/** term_unit() - canonical unit of the coefficient, e.g. "deg/sqrt(s)"; NULL if out of range. */
const char *term_unit(enum term t);

/** term_describe() - a few words, e.g. "angle random walk"; NULL if out of range. */
const char *term_describe(enum term t);

/** term_from_name() - TERM_x for "N".."V" (case-sensitive); -1 when the name is not a term. */
int term_from_name(const char *name);

#endif

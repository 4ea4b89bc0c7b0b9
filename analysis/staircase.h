/*
 * staircase.h - the sub-LSB staircase criterion of a scene fit's verdict (analyze.h, "The
 * staircase"). A record whose input is not dithered at the rounding (the white noise beyond
 * the rounding below STAIRCASE_DITHER_LSB per sample) and moves less than an LSB is rounded
 * to a staircase whose excess AVAR is not white: flat over the taus at which the input
 * crosses LSBs, a flicker shape. A term that itself moves less than STAIRCASE_MOVE_LSB at
 * every tau of the fit, beside another long-tau input (K, B or R: the staircase is then not
 * the term's own, and its replicas' is not the record's), cannot be told from that excess: its pass
 * or fail would be the staircase's. Measured (gyro-bench map, 50 runs, 80 replicas, 256 Hz, 320
 * deg/s, 30 s, no N): B 0.02 beside K 0.01 or 0.1 and B 0.016 beside R 0.001 or 0.01 (B moves 0.18
 * and 0.145 LSB) fail in 10-15 of 50 runs with c^2 biased +15 to +31 % (docs/calibration-map.md). B
 * alone at 0.01 (0.09 LSB) is not biased over 120 and 480 s: its own staircase is the replicas'
 * too, so a term alone is not flagged. Every quantity comes from the record's fit: the fitted
 * coefficients and the tau grid.
 */
#ifndef GB_STAIRCASE_H
#define GB_STAIRCASE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "analysis/avar.h"
#include "core/terms.h"

#define STAIRCASE_DITHER_LSB                                                                       \
    0.5                        /* white noise per sample beyond the rounding, LSB: below it        \
                                  the rounding is not dithered (Sheppard's validity) */
#define STAIRCASE_MOVE_LSB 0.5 /* a term's deviation at every tau of the fit below it, LSB */

/**
 * staircase_dither_lsb() - the white noise per sample beyond the rounding, in LSB @lsb:
 * sqrt(max(0, N^2 / tau0 + 3 Q^2 / tau0^2 - lsb^2 / 12)) / lsb from the fitted N and Q
 * (@coef, present in @mask; N the scene's or the device floor's N_q). NaN for lsb <= 0 or
 * tau0 <= 0.
 */
double staircase_dither_lsb(const double coef[TERM_COUNT], unsigned mask, double lsb, double tau0);

/**
 * staircase_move_lsb() - term @t's movement per tau in LSB: the largest over the points
 * @pts (@npts) of sqrt(coef^2 model_basis(t, m, tau0)) / lsb, coef = @coef[t] (B: 0.664 B
 * at every tau; K, R: at the longest tau; Q: at the shortest). NaN without points or for
 * lsb <= 0.
 */
double staircase_move_lsb(enum term t, const double coef[TERM_COUNT], const struct avar_point *pts,
                          size_t npts, double lsb, double tau0);

/**
 * staircase_term() - whether term @t (K, B or R, fitted in @mask, device-floor terms
 * @floor_mask aside) is the staircase's (above): the record not dithered, @t moving less
 * than STAIRCASE_MOVE_LSB, and another of K, B, R in the fit (whatever its estimate: the
 * staircase is then not @t's own; a K at 0.01 deg/s/sqrt(s) over 30 s is often fitted as 0
 * beside B, whose estimate then holds the staircase). False for other terms, lsb <= 0 or a bad
 * tau0.
 */
bool staircase_term(enum term t, const double coef[TERM_COUNT], unsigned mask, unsigned floor_mask,
                    const struct avar_point *pts, size_t npts, double lsb, double tau0);

#endif

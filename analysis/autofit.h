/*
 * autofit.h - `--fit auto` with a selection whose false-inclusion rate is calibrated on
 * the record's own sampling, the device floor always in the model, and an upper bound for
 * every candidate it drops.
 *
 * Why the plain chi-square-difference test (select.h) keeps absent terms too often: its
 * threshold chi2_{0.99}(1) assumes independent Gaussian points, but the long-tau AVAR
 * points of one record are few, correlated and chi-square skewed (EDF 2..13), and a
 * record rounded to counts with an input that moves less than an LSB per sample carries
 * the rounding staircase, a flicker-shaped excess (analyze.h, "The device floor") that B
 * and Q absorb. Measured before this module (build/rel/check_select 40 20, the cases of
 * tests/stats/check_select.c): R kept in 10 % of N + K records of 33 min (quick X's
 * values), K 17.5 % on N + B, B 100 % and Q 75 % on K alone (2 min, the staircase).
 *
 * The test here (a parametric-bootstrap, i.e. Monte Carlo, test; Davison & Hinkley
 * 1997, 4.2.5): select_terms() at ANALYZE_AUTO_ALPHA pre-screens the candidates; then
 * every kept term t that is not forced is tested against the null "t absent": the record
 * is re-simulated AUTOFIT_REPS times from the fit of S - {t} exactly as the bootstrap does
 * (bootstrap_curve(): the same length, gaps, rounding, filter, reads), each replica is
 * fitted with S - {t} and with S, and its dchi2* = chi2(S - {t}) - chi2(S) is compared with
 * the record's. t is kept when p = (1 + #{dchi2* >= dchi2}) / (reps + 1) <= AUTOFIT_ALPHA
 * (49 replicas, 0.02: no replica may reach the record's dchi2; the replicas stop at the
 * first that does). Tested in increasing order of the record's dchi2; when one is
 * dropped the set is refitted and the tests start again. Whatever the correlation of the
 * points, the EDF tail or the staircase, the replicas have them too, so the false-keep
 * rate of an absent term is about AUTOFIT_ALPHA = 2 % (nominal; exact if the fitted null
 * were the truth). Measured: docs/analysis.md ("--fit auto: false inclusion").
 *
 * The device floor: a record with a resolution always contains white noise (the
 * rounding, lsb^2 tau0 / 12): N is forced into the model (autofit_setup.forced), never
 * tested nor dropped; without N among the candidates it is the floor's nuisance N_q (and
 * B_q without B) as in a scene fit (analyze.h). In every null replica the forced N is
 * simulated as the white noise beyond the rounding only (bootstrap.h, floor_mask).
 *
 * The staircase. An input that moves less than an LSB per sample (K or R fitted, and
 * (N^2 - lsb^2 tau0 / 12)+ / tau0 + K^2 tau0 + R^2 tau0^2 < (lsb / 2)^2: K = 0.1 at 256 Hz,
 * +-320 deg/s moves 0.085 LSB) is rounded to a staircase whose excess B and Q absorb
 * (analyze.h, "The device floor"). Measured cause of their false keeps there (K alone,
 * 2 min, by instrumenting keep_term): not the forced N (its fitted value, 0.0008, is below
 * the rounding's own 0.0013, so the replicas carry no white noise at all), but the null
 * fit: without B, K absorbs the staircase's excess (0.145-0.150 for 0.1), and replicas of
 * K = 0.15 move 0.127 LSB per sample, a weaker staircase (their dchi2 of B 330-540 against
 * the record's 550-660); without Q, the fitted B (0.0165) is simulated as real flicker,
 * which dithers the staircase away (every replica's dchi2 of Q 0 against the record's
 * 5). So in that regime B and Q are first tested together, against replicas of the full
 * fit with both set to 0 (K, R as fitted, N beyond the rounding: the device makes the
 * staircase, as in a scene fit's floor). When no replica reaches the record's
 * dchi2(B, Q), each is then tested alone as above; otherwise both are dropped, B stays
 * in the model as the floor's B_q and the forced N becomes N_q (autofit_out.floor:
 * fitted, simulated as the floor, reported as the device floor, not selected), so that K
 * is not inflated by the excess. In the tests that follow, B_q is simulated as 0 except
 * in the null of K or R (without them B describes real flicker: simulated as fitted).
 * Measured (build/rel/check_select 30 20, 30 seeds): K alone 2 min B 93.3 -> 0 %, Q 63.3
 * -> 0 %, the forced N 100 -> 0 % (now N_q), K 0.096-0.102 (was 0.145-0.150); N + K, N,
 * sub-LSB N, large N (2 min) and B + R (33 min) unchanged; the dithered records take the
 * old path (N + K, N + B 33 min: identical over 20 seeds).
 *
 * The rounded ramp (ramp.h). A rate ramp rounded to counts is a staircase: the ramp plus
 * a deterministic sawtooth whose AVAR below half its period P = lsb / R is lsb R tau / 3,
 * K-shaped (K_saw^2 = lsb R). Measured cause of the calibration map's R cells keeping K
 * in 50/50 runs (R0.01-120s, one record through gyro-analyze --fit auto, by instrumenting
 * keep_set): the record's fit of {N, K, R} has K = 0.0267 = sqrt(lsb R) and R = 0.0057;
 * the null of K's test, {N, R}, fits R = 0.144 (R^2 tau^2 / 2 must reach the sawtooth's
 * line), and its replicas, ramps of 0.144 rounded, give dchi2(K) 3532 against the record's
 * 4015: K kept. So when R is a candidate and the record is counts of a plain device (no
 * filter, reads, re-quantization), every curve whose counts are a rounded ramp (the
 * record's by ramp_fit() on them; each replica's on its own counts, bootstrap_setup.
 * curve_counts, so record and replicas are judged alike) is fitted, in every fit with R,
 * less its own sawtooth (ramp_excess(): exact expected excess on the curve's estimator,
 * grid and gaps, dithered by the white the curve's scatter shows); the fits without R see
 * the curve as it is (the sawtooth is part of R's shape). The criterion is the record's:
 * its residual about its line must be the rounding plus white scatter, which a random
 * walk (K cells) or white noise far above an LSB (dither: excess 0) does not change.
 * Measured (the record above): K's dchi2 2e-8 (dropped at the first replica), R 0.0100023
 * (the ramp's slope; out.fit is this fit). Map cells, 30 runs (gyro-bench map, FILE.grid
 * --workers 1; docs/calibration-map.md): R0.01-120s K kept 100 -> 0 % (30 runs), R1-30s
 * 100 -> 0 % (10 runs, B and Q 0 %); R0.001-480s (6.5 periods) still {N, K} in its first run: open.
 *
 * Bound of a dropped candidate d: with S the final set, c_obs = d's coefficient in the fit
 * of S + {d} to the record (0 when NNLS sets it to 0), and c*_d the same coefficient in
 * the fits of S + {d} to AUTOFIT_REPS replicas of the fit of S (where d is 0), the bound
 * is sqrt(c_obs^2 + q_{0.95}(c*_d^2)) (the AVAR is linear in c^2: the record's excess plus
 * what noise alone makes at 95 %). It is a bound at about 95 %, measured on dropped
 * present terms in check_select.
 */
#ifndef GB_AUTOFIT_H
#define GB_AUTOFIT_H

#include <stddef.h>

#include "analysis/avar.h"
#include "analysis/bootstrap.h"
#include "analysis/fit.h"
#include "core/terms.h"

#define AUTOFIT_REPS     49   /* replicas per test and for the bounds */
#define AUTOFIT_ALPHA    0.02 /* nominal false-keep level: 1 / (AUTOFIT_REPS + 1) */
#define AUTOFIT_BOUND_CL 0.95 /* confidence of the dropped terms' upper bounds */

/** What autofit_select() needs. */
struct autofit_setup {
    const struct avar_point *pts; /* the record's curve */
    size_t n;
    double tau0;
    struct fit_options base;     /* fit options; base.mask the candidates */
    unsigned forced;             /* terms always fitted, never tested (the device floor) */
    double pre_alpha;            /* select_terms()' level for the pre-screen, (0, 1) */
    struct bootstrap_setup boot; /* the record's sampling (pattern, lsb, m, nm, seed, mean,
                                    floor_mask ...); its fit and method are set here */
};

/** What it gives. */
struct autofit_out {
    unsigned mask;             /* the selected terms, forced ones and floor included */
    unsigned floor;            /* of mask: after a staircase drop (above) the floor's terms:
                                  B as B_q (fitted, simulated as 0), the forced N as N_q
                                  (its white beyond the rounding only); not selected */
    struct fit_result fit;     /* their NNLS fit */
    unsigned dropped;          /* candidates not selected */
    double bound[TERM_COUNT];  /* dropped terms: the upper bound (terms.h units), else 0 */
    double pvalue[TERM_COUNT]; /* kept, tested terms: the calibrated p; else 0 */
};

/**
 * autofit_select() - the selection and bounds above.
 * Return: 0; -EINVAL (NULL arguments, empty candidates, bad alpha); the errors of
 * select_terms() and of the first fit_nnls(); -ENOMEM; -EINTR once s->boot.stop was set
 * (a signal: stopped before the next replica). A replica that fails to simulate
 * or fit counts as reaching the record's dchi2 (the term is then kept only on evidence).
 */
int autofit_select(const struct autofit_setup *s, struct autofit_out *out);

#endif

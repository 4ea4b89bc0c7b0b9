/*
 * analyze.h - one gyro's record from counts to verdicts: Allan variance on a log-spaced
 * grid (exact, from the integer counts), weighted NNLS fit of the scene's terms,
 * parametric-bootstrap intervals, and the comparison with what was injected.
 *
 * Effective truth. The device does not output the injected process exactly: rounding the
 * rate to counts adds white rate noise of variance lsb^2/12 per sample, so the N the
 * record can show is N_eff = sqrt(N^2 + lsb^2 tau0 / 12) (Sheppard; valid when the signal
 * is dithered by >= ~0.5 LSB of noise). Where the input at the rounding is exactly white
 * Gaussian plus a known constant offset (a counts record of a scene with N alone, no
 * filter, no host reads, no re-quantization, the device's offset known:
 * analyze_options.offset_known) the rounded output is iid and its variance is known
 * exactly (model_rounded_moments(), model.h): N_eff = sqrt(Var_exact tau0), right also
 * below 0.5 LSB where Sheppard overstates it (N = 0.001 deg/sqrt(s) at 256 Hz and 320
 * deg/s, offset 0: 0.000680 against Sheppard's 0.001657). Where the scene's other terms,
 * the filter or the read-out make the input non-white at the sample scale, Sheppard's
 * floor is what is known and is used. The other terms' effective values are the injected
 * ones.
 *
 * The device floor. The rounding adds its noise whatever the scene says. A scene fit
 * (ANALYZE_FIT_SCENE) of a record with a resolution (rec->lsb > 0) whose terms lack N
 * fits N as well, as a nuisance: the device floor N_q (analyze_result.floor), fitted and
 * given its interval, never verdicted; its replicas simulate only the white noise beyond
 * the rounding (bootstrap.h), the rounding itself comes from the device. The floor is
 * white only when the input is dithered (>= ~0.5 LSB of noise per sample); an input that
 * moves less than an LSB per sample is rounded to a random staircase whose AVAR excess is
 * flat over the taus at which the input crosses LSBs (K = 0.1 deg/s/sqrt(s) at 256 Hz,
 * 320 deg/s: 0.085 LSB per sample; excess 1.7, 1.4, 1.3, 1.4, 1.4, 1.2e-4 (deg/s)^2 at
 * m = 1 .. 32), a flicker shape. So B enters the floor too when the scene lacks it (B_q,
 * simulated as 0 in the replicas: the device's rounding makes it). Measured (k.ini,
 * seeds 1-10, 100 replicas): N_q alone K 0.145-0.152 (all 10 inconclusive), N_q and
 * B_q 0.093-0.103 (9 of 10 pass). N_q and B_q are free in sign (fit.h, "Bias": their
 * bound biased K^2 and B^2 by -0.3 .. -1.3 %). The floor terms only approximate the
 * staircase: K^2 +1.7 % (+9.3 SE, 400 seeds, 480 s), the map's K0.1-480s (+2.96 %, +7.4
 * SE at 50 runs). For a rate random walk the staircase is known exactly (fit.h, "The
 * staircase": a sum of AR(1) terms, phi_j = exp(-2 pi^2 j^2 K^2 tau0 / lsb^2)), so a scene
 * fit of K alone on the device's counts (no filter, no host reads, no second rounding) whose
 * floor-term fit moves at least ANALYZE_STAIR_STEP LSB per sample and ANALYZE_STAIR_SPAN
 * LSB over the record (the phase uniform) is refitted with that exact floor and no floor
 * terms (floor_mask 0): K^2 -0.16 % (-1.2 SE) at 480 s with sd 0.028 (was 0.036); K1,
 * K5 +0.02 .. +0.07 % (sd / 3). Below the step (K0.01, K0.001: the phase is not uniform
 * over the record) the floor terms stay. A deterministic input (R alone) rounded to a
 * staircase fits neither shape: its intervals have no width and its verdict is
 * inconclusive (below).
 *
 * Consistency. After the intervals are formed every verdicted term (and Tc) is checked:
 * an estimate outside its own interval means the model does not describe the record (a
 * parametric bootstrap that cannot reproduce the estimator); the term's verdict is then
 * inconclusive, never pass or fail. A record re-quantized once more (J1939 ARI: the device's 14-bit
 * counts to deg/s, then to 1/128 deg/s, analyze_record.device_lsb) carries both rounding noises, of
 * independent errors when dithered: N_eff = sqrt(N^2 + (lsb_dev^2 + lsb^2) tau0 / 12),
 * and its bootstrap replicas go through the device and the J1939 quantizer (bootstrap.h).
 * With a SENS_AVG filter (M > 0) the points with m < 4 * 2^M are left out of the fit.
 *
 * Misfit (analyze_result.gof, gof.h). The fit's goodness of fit on the AVAR curve, chi2
 * of the residuals in units of each point's standard deviation, is referred to the same
 * statistic of every bootstrap replica's own fit: p = (1 + #{chi2_b >= chi2}) / (R + 1).
 * The gyro's model misfits (gof.misfit) when p <= GOF_MISFIT_LEVEL (0.01 per gyro, which
 * needs R >= 99 replicas to be reachable: gof.testable), and whenever any fitted estimate
 * (a judged term, a device-floor term, Tc; with or without injected values) lies outside
 * its own interval (gof.outside): that cannot happen without the flag. A flagged gyro has
 * no pass: every term (and Tc) that would pass is inconclusive (analyze_term.misfit,
 * reason "model misfit"), a fail stays fail, and the gyro's verdict is inconclusive
 * unless it is fail (or none: no injected values). Measured: docs/analysis.md.
 *
 * Estimates only (analyze_options.intervals = ANALYZE_INTERVALS_NONE): the coefficients
 * without intervals. No bootstrap, no goodness of fit against replicas, no stationarity
 * analysis; the intervals (lo, hi, vlo, vhi, Tc's) are NaN. --fit auto then selects by
 * select_terms() alone (select.h: the chi-square difference test at ANALYZE_AUTO_ALPHA, a
 * penalized criterion of 6.63 per term), with N forced in for a record with a resolution
 * (the device floor) but without autofit.h's Monte Carlo calibration: no replicas, so no
 * bounds for the dropped candidates (drop_bound 0) and select.h's false-keep rates (0.15
 * to 4.4 % per absent term, more on a sub-LSB staircase), not autofit.h's 2 %. A term with
 * an injected value is VERDICT_NOT_JUDGED, and the gyro's verdict inconclusive (none
 * without injected values): no interval, nothing is judged.
 *
 * Host reads (opt->int_rate_hz > 1 / tau0: the device sampled faster than the record):
 * the basis is model_basis_decim() and N is reported at the read rate (model.h):
 * N_eff^2 = N^2 r s + lsb^2 tau_read / 12, r = f_int / f_read, s the filter's overlap
 * factor (r s = 5.12 without a filter: aliasing). Points with m < 4 * 2^M / r reads are
 * left out with a filter. K, B, R keep their injected values (model.h says why); Q
 * aliases into white at the read rate and is not separable from N there.
 *
 * Verdict per term. The interval [lo, hi] at the chosen confidence (default 95 %) is the
 * estimate's; the verdict is family-wise (Sidak): each of the m terms the run judges
 * (analyze_options.family_m, every gyro's) is judged on its interval [vlo, vhi] at
 * confidence^(1/m), from the same bootstrap replicas, so that a correct record fails
 * with probability at most 1 - confidence when the terms are independent.
 *   unidentifiable  hi / lo > ANALYZE_UNIDENTIFIABLE_RATIO (the record cannot pin the
 *                   term down to within a factor of 10); record_needed_s says how long
 *                   a record would; or the term trades off with another (below)
 *   pass            the effective truth lies in [vlo, vhi]
 *   fail            otherwise
 *   inconclusive    the estimate lies outside its own interval (above); or the sub-LSB
 *                   staircase decides it (analyze_term.staircase, reason "sub-LSB
 *                   staircase", staircase.h): a K, B or R that moves less than 0.5 LSB at
 *                   every tau of the fit (its own deviation sqrt(c^2 basis(m)), from its
 *                   estimate), beside another of K, B, R in the fit, in a record whose white
 *                   noise beyond the rounding (fitted N, Q) is below 0.5 LSB per sample. The
 *                   rounding of such an input is a staircase whose flicker-shaped excess the
 *                   fit takes for B: B 0.02 beside K, B 0.016 beside R (0.18, 0.145 LSB, 30 s,
 *                   no N) had c^2 +15 to +31 % and failed in 10-15 of 50 runs; now 0-1
 *                   (gyro-bench map, docs/calibration-map.md). A pass or fail becomes
 *                   inconclusive; the interval is unchanged (its coverage too). B alone is
 *                   not flagged (its staircase is its own, the replicas' too: B 0.01 over
 *                   120 s, 0.09 LSB, covers 48/50 with bias +3.8 %).
 * K/B/R trade-off: K, B and R share the long-tau end of the curve. When one of them is
 * not pinned down by its own interval (lo = 0, hi = inf or hi / lo over the ratio) and
 * another's bootstrap replicas correlate with it (|r| >= ANALYZE_TRADEOFF_CORR and
 * significant at ANALYZE_AUTO_ALPHA; analyze_term.corr, .corr_with), the other's
 * interval holds only at the partner's point estimate, which the record does not fix:
 * that term (when narrow itself) is unidentifiable too (analyze_term.tradeoff), [vlo,
 * vhi] its bound, and its record_needed_s NaN (the rule of thumb does not hold for a
 * trade-off). Device-floor nuisance terms are neither judged nor partners.
 * G has two verdicts, one for sigma and one for its correlation time Tc (analyze_result.
 * gm_tc, in s, interval from the same bootstrap with Tc re-estimated in every replica);
 * both are unidentifiable when the fitted Tc lies outside the tau range of the fitted
 * points (fit.h: only G^2/Tc or G^2 Tc shows there). V's verdict is on its peak amplitude;
 * its frequency is known, not estimated.
 * The gyro's verdict is pass when every term (and Tc) passes, fail when any fails, else
 * inconclusive when any term is, else unidentifiable. Without injected values (a real
 * sensor) there is no verdict.
 */
#ifndef GB_ANALYZE_H
#define GB_ANALYZE_H

#include <signal.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "analysis/avar.h"
#include "analysis/family.h"
#include "analysis/fit.h"
#include "analysis/gof.h"
#include "analysis/stationarity.h"
#include "analysis/taugrid.h"
#include "core/terms.h"

#define ANALYZE_MAX_POINTS           128
#define ANALYZE_UNIDENTIFIABLE_RATIO 10.0
/* |replica correlation| from which a term trades off with a partner (analyze.c: why 0.3) */
#define ANALYZE_TRADEOFF_CORR    0.3
#define ANALYZE_CURVE_CONFIDENCE 0.682689 /* error bars of the AVAR curve: 1 sigma, as Stable32 */
#define ANALYZE_AUTO_ALPHA       0.01     /* significance level of --fit auto's term test */
#define ANALYZE_STAIR_STEP       0.02     /* K sqrt(tau0) / lsb from which K's floor is exact */
#define ANALYZE_STAIR_SPAN       4.0      /* and K sqrt(T) / lsb (the phase uniform) */

enum verdict {
    VERDICT_NONE = 0, /* nothing to compare with */
    VERDICT_PASS,
    VERDICT_FAIL,
    VERDICT_UNIDENTIFIABLE,
    VERDICT_INCONCLUSIVE, /* an estimate outside its own interval: the model misfits */
    VERDICT_NOT_JUDGED,   /* a term of an estimates-only run (ANALYZE_INTERVALS_NONE): an
                             injected value but no interval to judge it on */
};

/** How the coefficients' intervals are formed (an enum: closed-form ones will join). */
enum analyze_intervals {
    ANALYZE_INTERVALS_BOOTSTRAP = 0, /* the parametric bootstrap (bootstrap.h): the default */
    ANALYZE_INTERVALS_NONE,          /* estimates only (below, "Estimates only") */
};

/** How the coefficients are estimated. */
enum analyze_fit {
    ANALYZE_FIT_SCENE = 0, /* weighted NNLS of exactly the terms in mask */
    ANALYZE_FIT_AUTO,      /* the terms of mask kept by select_terms() (select.h), then NNLS */
    ANALYZE_FIT_SLOPE,     /* IEEE/MATLAB slope-line estimates (slope.h), for comparison */
};

/** One record: exact device counts, or real-valued rates. */
struct analyze_record {
    const int16_t *counts; /* counts, AVAR_MISSING = lost; or NULL and: */
    const double *rate;    /* rates in deg/s, NaN = lost */
    size_t n;
    double lsb;        /* deg/s per count (counts records); for rate records the data's
                          resolution when known (it enters N_eff), else 0 */
    double tau0;       /* s */
    double device_lsb; /* counts re-quantized from a device's (J1939 ARI: device counts
                          x device LSB rounded to lsb = 1/128 deg/s): the device's LSB,
                          deg/s; 0 = the counts are the device's own */
};

struct noiseid_memo;

/** How to analyze. */
struct analyze_options {
    unsigned mask; /* terms to fit (ANALYZE_FIT_AUTO: the candidates) */
    enum analyze_fit fit;
    enum avar_grid_kind grid;
    unsigned per_decade;  /* for AVAR_GRID_PER_DECADE */
    const double *taus_s; /* an explicit grid instead (ntaus > 0): tau values in s, each
                             rounded to the nearest m >= 1 and kept when m <= the stop */
    size_t ntaus;
    enum avar_estimator est;
    double confidence;                /* of the coefficient intervals, e.g. 0.95 */
    unsigned family_m;                /* terms the run judges (every gyro's): the verdict's level is
                                         confidence^(1/family_m); 0 or 1: confidence */
    enum analyze_intervals intervals; /* ANALYZE_INTERVALS_NONE: bootstrap is not used */
    unsigned bootstrap;               /* replicas, >= 20 */
    uint64_t seed;                    /* of the bootstrap */
    unsigned filter_m;                /* device SENS_AVG M of the record */
    int sat_counts;                   /* device saturation, LSB */
    struct term_shape shape;          /* vib_hz: V's frequency, known, required with V in mask;
                                         gm_tc_s: G's injected Tc for its verdict (0: none); the
                                         fit always estimates Tc */
    double int_rate_hz;               /* a record of host reads slower than the device: its internal
                                         rate, Hz; 0: the record is at the internal rate */
    double read_rate_hz;              /* its read rate exactly as the scene gives it (the K(j) of
                                         readout.h must match the sender's); 0: 1 / tau0 */
    bool offset_known;                /* the device's input at the rounding has the constant offset
                                         offset_dps besides the scene's noise (no gain, no drift):
                                         N_eff may be the exact rounded value (above) */
    double offset_dps;                /* deg/s, with offset_known */
    const volatile sig_atomic_t *stop; /* set by a signal: the bootstrap stops, -EINTR */
    bool curve_only;                   /* the curve alone (pts, EDF, bounds): no fit, no bootstrap,
                                          no stationarity, no verdict (a deviation table alone) */
    double curve_confidence;         /* of the curve's bounds curve_lo, curve_hi (--confidence when
                                        given); 0: ANALYZE_CURVE_CONFIDENCE */
    bool family;                     /* ANALYZE_FIT_AUTO of a record at its internal rate whose
                                        filter is not known (a characterization): the model family
                                        (filter M 0..7, a Gauss-Markov term G) is chosen first by
                                        family_choose() (family.h), then the terms within it are
                                        selected with filter_m = the chosen M (filter_m ignored) */
    struct noiseid_memo *noise_memo; /* the curve's noise identifications kept here for the
                                        deviation tables of the same record (noiseid.h), or
                                        NULL: identified afresh */
};

/** One term's outcome. */
struct analyze_term {
    bool present;
    bool has_injected;
    double injected, effective; /* terms.h units */
    double estimate, lo, hi;    /* the estimate's interval, at analyze_options.confidence */
    double vlo, vhi;            /* the verdict's (family-wise) interval, analyze_result.
                                   verdict_level */
    bool tradeoff;              /* K/B/R trading with an unpinned partner (above) */
    double corr;                /* then the replicas' correlation with it, else 0 */
    int corr_with;              /* and the partner (enum term), else -1 */
    enum verdict verdict;
    bool misfit;            /* inconclusive because the gyro's model misfits (gof.misfit)
                               where it would have passed */
    bool staircase;         /* inconclusive where it would have passed or failed: a sub-LSB
                               staircase (staircase.h, reason "sub-LSB staircase") */
    double record_needed_s; /* unidentifiable terms: the record length that would bring
                               hi/lo to the ratio, assuming the log-width of the interval
                               shrinks as 1/sqrt(length) (a rule of thumb, exact for N and
                               for K once the record is much longer than the N-K crossover);
                               NaN when the interval is open (lo = 0 or hi = inf) or the
                               term is identifiable */
};

/** One gyro's outcome. */
struct analyze_result {
    size_t npts;
    struct avar_point pts[ANALYZE_MAX_POINTS];
    double edf[ANALYZE_MAX_POINTS];    /* Greenhall-Riley EDF, noise type identified at each m
                                          from the data (devtable.h), not from the fit */
    int alpha[ANALYZE_MAX_POINTS];     /* that noise type (edf.h's alpha) */
    double dev_lo[ANALYZE_MAX_POINTS]; /* ANALYZE_CURVE_CONFIDENCE bounds of the DEVIATION, deg/s
                                          (the fit's goodness of fit, the plot's band) */
    double dev_hi[ANALYZE_MAX_POINTS];
    double curve_lo[ANALYZE_MAX_POINTS]; /* the bounds at curve_confidence (--avar-out, JSON) */
    double curve_hi[ANALYZE_MAX_POINTS];
    double curve_confidence; /* analyze_options.curve_confidence or the default */
    int fit_error;           /* 0, or the fit's error: the curve is kept (npts > 0) */
    unsigned mask;           /* the terms fitted (after --fit auto's selection) */
    struct fit_result fit;
    struct analyze_term term[TERM_COUNT];
    struct analyze_term gm_tc; /* G's correlation time, s (present with G) */
    double vib_hz;             /* V's (known) frequency, Hz, when V is fitted */
    uint64_t samples, missing;
    double mean_dps; /* mean rate of the samples used, deg/s */
    enum verdict verdict;
    unsigned family_m;    /* as analyze_options.family_m, at least 1 */
    double verdict_level; /* confidence^(1 / family_m): the level of vlo, vhi */
    double n_gain;        /* N_eff^2 = n_gain N^2 + rounding: r s for a read record, else 1 */
    unsigned floor_mask;  /* nuisance terms fitted for the device floor (N, B) */
    double floor_round_lsb; /* > 0: the device floor is instead the exact rounding staircase
                               of K (fit_options.round_lsb, this LSB), in the model, not
                               fitted (analyze.c exact_staircase()); 0: not used */
    struct analyze_term floor[TERM_COUNT]; /* the device floor's N_q, B_q (present with
                                              floor_mask): estimate and interval in
                                              terms.h units; never verdicted */
    struct taugrid_note grid;              /* what became of the tau grid asked for */
    unsigned dropped_mask;                 /* --fit auto: the candidates it dropped */
    double drop_bound[TERM_COUNT];         /* their upper bounds at about 95 % (autofit.h),
                                              terms.h units; 0 for the others */
    struct gof_result gof;                 /* the fit's goodness of fit and the misfit flag
                                              (above, gof.h) */
    bool has_family;                       /* analyze_options.family: the chosen family */
    struct family_result family;
    enum analyze_intervals intervals; /* how the intervals were made (NONE: NaN, no verdict) */
    bool has_stationarity;            /* counts records: the paper's stationarity analysis */
    struct stationarity_result stationarity;
};

/** verdict_name() - "pass", "fail", "unidentifiable", "inconclusive" or "none". */
const char *verdict_name(enum verdict v);

/** analyze_effective_n() - N_eff as above, deg/sqrt(s). */
double analyze_effective_n(double n_injected, double lsb, double tau0);

/**
 * analyze_effective_n_rounded() - N_eff of white input N (deg/sqrt(s)) plus the constant
 * offset @offset_dps rounded to @lsb: sqrt(Var_exact tau0) (model_rounded_moments());
 * NaN for bad arguments.
 */
double analyze_effective_n_rounded(double n_injected, double lsb, double tau0, double offset_dps);

/**
 * analyze_effective_n_reads() - N_eff of a read record: sqrt(N^2 n_gain + lsb^2 tau0 / 12),
 * tau0 the read period, n_gain = model_decim_n_gain() (1: the plain N_eff).
 */
double analyze_effective_n_reads(double n_injected, double n_gain, double lsb, double tau0);

/**
 * analyze_record() - the whole analysis of one record (counts or rates).
 * @injected: as for analyze_gyro(). N_eff includes the rounding noise lsb^2 tau0/12
 * whenever rec->lsb > 0 (counts, or rates of known resolution).
 * The curve (res->pts, EDF, bounds) is formed first and kept when the fit fails: on an
 * error with res->npts > 0 only the coefficients are missing (res->fit_error). From 2
 * samples (the grid may be empty: -EDOM). opt->curve_only: the curve alone, return 0.
 * Return: as analyze_gyro().
 */
int analyze_record(const struct analyze_record *rec, const struct analyze_options *opt,
                   const double *injected, struct analyze_result *res);

/**
 * analyze_gyro() - the whole analysis of one record of counts (AVAR_MISSING = lost).
 * @injected: TERM_COUNT injected coefficients (terms.h units) for the terms of opt->mask,
 * or NULL (no verdicts).
 * Return: 0; -EINVAL bad options; -EDOM too few samples or points for the terms;
 * -ERANGE the record is constant (no noise above one LSB); -ENODATA the record varies but
 * the Allan variance (or a fitted term's basis, V) is 0 at every fitted tau: a periodic
 * part whose period divides every cluster size used (V at 12.5 Hz at 100 Hz with SENS_AVG
 * M = 2, whose fitted m >= 16 are all multiples of 8 samples); -ENOMEM.
 */
int analyze_gyro(const int16_t *c, size_t n, double lsb, double tau0,
                 const struct analyze_options *opt, const double *injected,
                 struct analyze_result *res);

#endif

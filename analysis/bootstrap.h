/*
 * bootstrap.h - confidence intervals of fitted noise coefficients by parametric bootstrap.
 *
 * The fitted model is re-simulated with the record's own sampling: the same length, tau0,
 * LSB, saturation and lost-sample pattern, the same generators as gyro-sim (noise.h) and,
 * for a counts record, the same rounding (adis_quantize), the measured mean as constant
 * bias; with fit.filter_m > 0 through the device's SENS_AVG filter as well (a counts
 * record whose LSB is a device range's). A rate record (real-valued input) is
 * re-simulated without rounding. Each replica
 * goes through the same estimator and fit. With r_b = c*_b / c_hat the replica-to-fit
 * ratio of a coefficient, the interval is the "basic" bootstrap on the log scale:
 *   [c_hat / q_{(1+conf)/2}(r), c_hat / q_{(1-conf)/2}(r)]
 * (coefficients are scale parameters: the ratio is close to pivotal and the bounds stay
 * positive). A coefficient fitted as 0 gets [0, q_{(1+conf)/2}(c*)]. Quantiles are taken at
 * rank (B + 1) p among the B replicas (exact for exchangeable replicas; at least 79
 * replicas reach 95 %), and a counts record's N is simulated without the rounding noise
 * it already contains (N_sim^2 = N_hat^2 - lsb^2 tau0 / 12; a re-quantized record, with
 * device_lsb: - (lsb^2 + device_lsb^2) tau0 / 12). Measured coverage: README.
 * Below the dithered limit that subtraction is wrong; where the replica is white
 * Gaussian rounded once (a counts record fitted with N alone, no filter, no reads, no
 * re-quantization) and its Sheppard level is under 1.5 LSB per sample, the replica's
 * input is instead the (mu, s) whose exactly rounded output has the record's mean and
 * the fitted N (model_rounded_input(), model.h): bias mu, N = s sqrt(tau0).
 * A record of host reads (fit.decim, model.h) is re-simulated as gyro-sim makes it: at the
 * internal rate (tau_int, K(n - 1) + 1 samples), through the device, read at K(j)
 * (readout.h); its fitted N, at the read rate, becomes N_int = N_sim / sqrt(r s) (after
 * the rounding correction with tau_read); K, B, R, Q are internal-rate coefficients.
 * (A re-quantized record of host reads, J1939 at a read_rate, is re-simulated without
 * the ARI rounding: its N_eff still has it.)
 * Cost: reps x (generation + AVAR + fit) of the record; reps = 200 is the default (r
 * times the generation for a read record).
 * Memory beyond the record: 2 bytes per sample for a counts record (the replica is
 * generated in blocks and rounded into counts at once), 8 bytes per sample for a rate
 * record.
 */
#ifndef GB_BOOTSTRAP_H
#define GB_BOOTSTRAP_H

#include <stddef.h>
#include <signal.h>
#include <stdint.h>

#include "analysis/avar.h"
#include "analysis/fit.h"
#include "core/terms.h"

/** How each replica is estimated (the same way as the original record). */
enum bootstrap_method {
    BOOTSTRAP_NNLS = 0, /* fit_nnls() with setup->fit */
    BOOTSTRAP_SLOPE,    /* slope_estimate() on setup->fit.mask */
};

/** What to re-simulate and how. */
struct bootstrap_setup {
    const int16_t *pattern;     /* a counts record (only its AVAR_MISSING positions are used), or */
    const double *rate_pattern; /* a rate record (only its NaN positions are used); n long */
    size_t n;
    double lsb;        /* deg/s per count (counts records only) */
    double device_lsb; /* > 0: a J1939 ARI record (lsb 1/128 deg/s) of a device of
                          this LSB: replicas are rounded by the device, then by the
                          ARI encoder (over +-250 deg/s: missing, as FOM 2) */
    int sat_counts;
    double tau0;
    double mean_dps;   /* measured mean rate, used as constant bias */
    const uint64_t *m; /* the tau grid of the original estimate */
    size_t nm;
    struct fit_options fit; /* the original fit's options */
    enum bootstrap_method method;
    unsigned reps;             /* replicas (>= 20) */
    double confidence;         /* (0, 1), e.g. 0.95 */
    double verdict_confidence; /* of the second, verdict interval (bootstrap_out.vlo, vhi):
                                  [confidence, 1); 0: confidence */
    uint64_t seed;
    double gm_tc_s;        /* G in fit.mask: the fitted Tc the replicas simulate (each
                              replica re-estimates it when fit.shape.gm_tc_s is 0);
                              V's frequency is fit.shape.vib_hz */
    unsigned floor_mask;   /* terms of fit.mask that are the device floor's nuisance (N, B;
                              analyze.h): N simulated as the white noise beyond the rounding
                              only, sqrt(max(N_hat^2 - lsb^2 tau0 / 12, 0)); B as 0 (the
                              replica's own rounding makes the staircase) */
    int16_t *curve_counts; /* caller-owned, n long, or NULL: bootstrap_curve() of a counts
                              record copies its replica's counts there (ramp.h's test of
                              the replica as of the record, autofit.h) */
    double *rep_chi2;      /* caller-owned, reps long, or NULL: each fitted replica's
                              goodness-of-fit statistic gof_chi2() (gof.h) of its own fit,
                              in the order of the replicas that fitted (bootstrap_out.
                              replicas of them are set) */
    const volatile sig_atomic_t *stop; /* non-NULL and set (a signal): stop before the
                                          next replica, -EINTR (gyro-analyze's SIGINT) */
};

/** Everything one bootstrap gives (bootstrap_run()); entries of terms not fitted are 0. */
struct bootstrap_out {
    double lo[TERM_COUNT], hi[TERM_COUNT];   /* at setup->confidence */
    double vlo[TERM_COUNT], vhi[TERM_COUNT]; /* at setup->verdict_confidence */
    double tc_lo, tc_hi, tc_vlo, tc_vhi;     /* G's Tc, s (G fitted) */
    double corr[TERM_COUNT][TERM_COUNT];     /* the replicas' Pearson correlation of two
                                                fitted terms' estimates (1 on the diagonal, 0
                                                where a term is not fitted) */
    size_t replicas;                         /* the replicas that fitted (the correlations' n) */
};

/**
 * bootstrap_intervals() - intervals of the coefficients in setup->fit.mask around @coef
 * (the fit of the original record). lo/hi entries of other terms are left 0.
 * Return: 0; -EINVAL bad setup; -ENOMEM; -EDOM when fewer than half the replicas fit.
 */
int bootstrap_intervals(const struct bootstrap_setup *setup, const double coef[TERM_COUNT],
                        double lo[TERM_COUNT], double hi[TERM_COUNT]);

/**
 * bootstrap_intervals_tc() - bootstrap_intervals(), and with G in setup->fit.mask the
 * interval of its Tc (s) in @tc_lo, @tc_hi from the replicas' re-estimated Tc (the same
 * log-scale basic bootstrap around setup->gm_tc_s); both 0 without G. @tc_lo, @tc_hi may
 * be NULL. Return: as bootstrap_intervals(); -EINVAL also for G with gm_tc_s not > 0.
 */
int bootstrap_intervals_tc(const struct bootstrap_setup *setup, const double coef[TERM_COUNT],
                           double lo[TERM_COUNT], double hi[TERM_COUNT], double *tc_lo,
                           double *tc_hi);

/**
 * bootstrap_run() - the replicas of bootstrap_intervals_tc() once, into @out: the
 * intervals at setup->confidence (exactly those of bootstrap_intervals_tc()) and at
 * setup->verdict_confidence (the same basic bootstrap, except that a quantile beyond the
 * replicas' reach, (B + 1) p < 1, extends the extreme replica by a normal tail on the
 * log scale, where the estimate's interval stops at the extreme replica), and the
 * correlations of the terms' estimates
 * over the replicas (the fit's trade-off between coefficients).
 * Return: as bootstrap_intervals_tc(); -EINTR when s->stop was set; -EINVAL also for
 * verdict_confidence outside
 * {0} and [confidence, 1), or @out NULL.
 */
int bootstrap_run(const struct bootstrap_setup *s, const double coef[TERM_COUNT],
                  struct bootstrap_out *out);

/**
 * bootstrap_curve() - the Allan-variance curve (s->nm points on the grid s->m) of replica
 * @rep of the model @coef on s->fit.mask, simulated exactly as bootstrap_run()'s replica
 * @rep (the same record pattern, rounding, filter, reads, device floor and seed), without
 * fitting it: for tests calibrated on the record's own sampling (autofit.h).
 * Return: 0; -EINVAL bad setup; -ENOMEM; the errors of the AVAR estimator.
 */
int bootstrap_curve(const struct bootstrap_setup *s, const double coef[TERM_COUNT], unsigned rep,
                    struct avar_point *pts);

#endif

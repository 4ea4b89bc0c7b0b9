/*
 * report.h - what the analyzer tells the user: a text table and a JSON report.
 *
 * JSON schema (version 1), every coefficient in degree/second based units (terms.h):
 * {
 *   "schema": "gyrobench-report", "schema_version": 1,
 *   "scene": "quick", "seed": 1, "source": "vcan0" | "log:FILE",
 *   "verdict": "pass" | "fail" | "unidentifiable" | "inconclusive" | "none" | "error",
 *   "confidence": 0.95, "bootstrap_replicas": 200,
 *   "family": null (no verdicts) | {"rule": "sidak", "m": 15, "level": 0.99658}: the
 *             verdict's family-wise rule, the m terms it judges, each at this level,
 *   "partial": false | true (a live capture cut short: SIGINT/SIGTERM or --save failed),
 *   "partial_reason": null | "SIGINT" | "SIGTERM" | "save failed",
 *   "resources": null | {"peak_rss_kib": 10240 (getrusage ru_maxrss, the whole process),
 *                        "bytes_per_sample": 4.2 (peak RSS bytes / samples of all gyros)},
 *   "bus": {"foreign_frames": 0, "error_frames": 0, "remote_frames": 0,
 *           "socket_drops": 0 | null, "end_of_run": true, "end_samples": 30720,
 *           "end_stopped": false (the end-of-run frame's flag: the simulator was stopped),
 *           "foreign_ids": [{"id", "id_hex", "extended", "fd", "frames", "rate_hz"}, ...]
 *           (the first 16 ids, busnote.h), "foreign_other": 0 (frames of further ids),
 *           "notes": ["gyro X: end of run not seen, 758 short (...)", ...] (busnote.h:
 *           counts beyond the scene, end of run not seen, simulator stopped, the ARI
 *           period used, log timestamps)},
 *   "gyros": [{
 *     "name": "X", "can_id": 592, "id_format": "standard" | "extended",
 *     "frames": 30720, "lost_samples": 0,
 *     "duplicates": 0, "crc_errors": 0, "bad_frames": 0, "saturated": 0,
 *     "samples": 30720, "tau0_s": 0.00390625, "lsb_dps": 0.07326 | null (a rate record
 *     of unknown resolution), "mean_dps": 0.0001,
 *     "verdict": "pass", "error": null | "message" (saturation: "saturated: X of Y
 *     samples ..."), "warning": null | "message" (an analyzed record with saturated
 *     samples left out),
 *     "misfit": false | true, "misfit_reason": null | "chi2 beyond the replicas" |
 *               "estimate outside its own interval" | both, "; "-joined,
 *     "fit_quality": null | {"chi2", "points", "params", "dof", "chi2_dof", "p",
 *               "replicas", "level": 0.01, "testable", "worst_deviation": {"bands",
 *               "tau_s"}} (gof.h; analyze.h "Misfit"),
 *     "terms": {"N": {"unit": "deg/sqrt(s)", "injected": 0.05, "effective": 0.05001,
 *                     "estimate": 0.0499, "ci": [0.0493, 0.0505], "verdict": "pass",
 *                     "verdict_interval": null (no verdict) | [0.0491, 0.0507] (at the
 *                     family's level: what the verdict judged),
 *                     "tradeoff": null | {"with": "B", "corr": -0.61} (K/B/R: why the term
 *                     is unidentifiable, analyze.h),
 *                     "record_needed_s": null | 3600,
 *                     "reason": "estimate outside its own interval" | "model misfit" |
 *                               "sub-LSB staircase" (staircase.h)
 *                               (inconclusive only),
 *                     "typical": null | {"value": 0.056, "source": "..."}}, ...,
 *               "G": {... as N, "tc": {"unit": "s", "injected", "effective", "estimate",
 *                     "ci", "verdict", "record_needed_s", "inside": true}},
 *               "V": {... as N, "frequency_hz": 12.5, "amplitude": "peak"}},
 *     "device_floor": {"N": {"unit": "deg/sqrt(s)", "estimate", "ci": [lo, hi]}, "B": ...}
 *                     (only when the scene lacks N: the rounding floor's nuisance terms),
 *     "model_family": {"filter_m": 3, "gm": false, "gm_tc_s": null | 12.5, "penalty": 25,
 *                      "points": 17, "margin": 2.3e4 | null, "candidates": [{"filter_m": 0,
 *                      "gm": false, "chi2": 5.4e5, "parameters": 1, "crit": 5.4e5}, ...]}
 *                     (only for a characterization that chose its family, family.h; the
 *                     candidates are the admissible families),
 *     "avar": [{"tau_s": 0.0039, "m": 1, "clusters": 30719, "avar": 0.64, "adev": 0.8,
 *               "edf": 20479.6, "ci": [0.79, 0.81]}, ...],
 *     "stationarity": null | {"mean_dps", "mean_ci": [lo, hi], "trend_dps2",
 *         "trend_ci": [lo, hi], "confidence", "stationary": true, "reason": "",
 *         "window_samples": 307,
 *         "segments": [{"start", "len", "mean_dps", "ks_d", "ks_p"}, ...],
 *         "moving_average": [[t_s, mean_dps], ...]}
 *   }, ...]
 * }
 * "avar" is in (deg/s)^2 and "adev" in deg/s (rate convention); "ci" bounds the deviation at
 * 68.3 %, or at --confidence when given (chi-square with the Greenhall-Riley EDF, noise type
 * identified at each tau from the data, devtable.h). A gyro without a fit (a table alone,
 * or a failed fit: "fit_failed": true, "error") has "verdict": "none", its "avar" and its
 * "deviations" (devtable_json(), docs/reports.md); "rate_unit": "1" at the top for a
 * dimensionless record.
 * Only present terms appear. Records that did not come from a CAN bus (CSV, raw files)
 * have no "bus" object (null) and no frame counters. "fit" is "scene", "auto" or "slope".
 *
 * The --avar-out CSV: one header line, then one line per gyro and tau:
 *   gyro,tau_s,m,clusters,avar,adev,edf,ci_lo,ci_hi
 * avar in (deg/s)^2, adev and ci_* in deg/s (the bounds of the deviation, as "ci" above).
 */
#ifndef GB_REPORT_H
#define GB_REPORT_H

#include <stdint.h>
#include <stdio.h>

#include "analysis/analyze.h"
#include "analysis/devtable.h"
#include "core/canif.h"
#include "analysis/stream.h"
#include "analysis/typical.h"

#define REPORT_SCHEMA_VERSION 1

/** One gyro in the report. */
struct report_gyro {
    const char *name;
    const struct stream_gyro *sg;    /* counters, or NULL for a record from a file */
    const struct analyze_result *ar; /* NULL when the analysis failed */
    const char *error;               /* why it failed, or NULL */
    const char *warning;             /* a caveat on an analyzed record (saturated samples
                                        left out), or NULL: text "warning:" line, JSON
                                        "warning" (null when none) */
    double tau0, lsb;
    const struct typical *typical;      /* characterization: typical values beside the
                                           estimates, or NULL */
    const struct analyze_result *curve; /* no fit (curve only, or the fit failed: error set):
                                           the AVAR curve alone, else NULL */
    const struct devtable *table;       /* the deviation tables (--deviation), or NULL */
};

/* Why an estimates-only run (--intervals none) judges nothing (text, JSON, JUnit). */
#define REPORT_NOT_JUDGED "no intervals (--intervals none)"

/** The whole report. */
struct report {
    const char *scene;
    const char *source;
    uint64_t seed;
    double confidence;
    unsigned bootstrap;
    enum analyze_intervals intervals;      /* ANALYZE_INTERVALS_NONE: estimates only (analyze.h) */
    const struct stream *st;               /* NULL for records from files */
    const char *fit;                       /* "scene", "auto" or "slope" */
    int64_t drops;                         /* socket drops, < 0 when not applicable */
    const struct canif_status *controller; /* live capture: the controller at the end
                                              (state n/a on vcan); NULL for a log */
    size_t ngyros;
    struct report_gyro g[STREAM_MAX_GYROS];
    enum verdict verdict;
    unsigned family_m;   /* the terms the run judges (Sidak, analyze.h); 0: no verdicts */
    double family_level; /* the level each is judged at: confidence^(1 / family_m) */
    int failed;          /* some gyro could not be analyzed */
    int fit_failed;      /* some gyro's coefficient fit failed (its curve and tables kept) */
    const char *unit;    /* the rate unit's label ("deg/s", "1": dimensionless); NULL: deg/s */
    const char *partial; /* the capture was cut short: why ("SIGINT", "SIGTERM", "save
                            failed"), or NULL (complete) */
    long peak_rss_kib;   /* the analyzer's peak resident set (getrusage), KiB; 0: not
                            reported */
    uint64_t scene_reads, scene_len; /* frames the scene sends per gyro, and the timeline
                                        positions it holds (0: no scene; busnote.h) */
    const char *log_note;            /* the log's timestamps going backwards or jumping, or
                                        NULL */
};

/** report_overall() - the run's verdict name: "error" when failed, else verdict_name(). */
const char *report_overall(const struct report *r);

/** report_text() - the human table to @f. Return: 0 or -EIO. */
int report_text(FILE *f, const struct report *r);

/**
 * report_json_write() - the JSON report to @path through outfile.h (a regular file:
 * PATH.tmp renamed over it; a device or FIFO: in place; a link: refused; "-": stdout).
 * Return: 0, -ENOMEM, or -errno of the failed file operation (outfile_strerror()).
 */
int report_json_write(const char *path, const struct report *r);

/**
 * report_avar_csv() - every gyro's Allan-variance curve to @path as CSV (format above),
 * through outfile.h. Return: 0 or -errno.
 */
int report_avar_csv(const char *path, const struct report *r);

#endif

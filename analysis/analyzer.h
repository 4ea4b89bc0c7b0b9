/*
 * analyzer.h - from a filled stream and its scene to a report: every gyro of the scene
 * analyzed (analyze.h) with the scene's terms only, the verdicts combined.
 */
#ifndef GB_ANALYZER_H
#define GB_ANALYZER_H

#include "analysis/analyze.h"
#include "analysis/devtable.h"
#include "analysis/report.h"
#include "core/scene.h"
#include "analysis/stream.h"

/** Analyzer settings shared by all gyros. */
struct analyzer_options {
    enum analyze_fit fit;
    unsigned terms; /* terms to fit when there is no scene gyro (0: all five, --fit auto) */
    enum avar_grid_kind grid;
    unsigned per_decade;
    const double *taus_s; /* explicit grid (see analyze_options) */
    size_t ntaus;
    enum avar_estimator est;
    double confidence;
    enum analyze_intervals intervals; /* --intervals: bootstrap (default) or none */
    unsigned bootstrap;
    uint64_t seed;      /* the run's seed (reported); the bootstrap derives its own */
    unsigned filter_m;  /* SENS_AVG M of a record without a scene gyro (--filter) */
    bool filter_given;  /* --filter was given: a record without a scene gyro keeps that M;
                           without it (and under --fit auto) its model family, M among
                           them, is chosen (family.h) */
    const char *source; /* "vcan0", "log:FILE" */
    double vib_hz;      /* V's frequency, Hz, when there is no scene gyro (--vib-hz) */
    const volatile sig_atomic_t *stop; /* set by a signal: each gyro's bootstrap stops
                                          (its error: "stopped by a signal") */
    bool curve_only;                   /* no coefficient fit: the curve (and tables) alone */
    double curve_confidence;           /* of the curve's and the tables' bounds; 0: 68.3 % */
    unsigned dev_kinds;  /* deviation tables (devtable.h: bit k = dev_kind k), 0: none */
    const double *phase; /* a file record given as phase or angle: its n_phase samples,
                            the tables' input (the record is their differences) */
    size_t n_phase;
};

/** Per-gyro results, caller-owned (large: keep it off the stack or static in main). */
struct analyzer_results {
    struct analyze_result r[STREAM_MAX_GYROS];
    char error[STREAM_MAX_GYROS][512];
    char warning[STREAM_MAX_GYROS][256];     /* report_gyro.warning's text */
    struct devtable table[STREAM_MAX_GYROS]; /* analyzer_options.dev_kinds' tables
                                                (analyzer_results_free()) */
};

/** analyzer_results_free() - the tables of @res (the rest is not allocated). */
void analyzer_results_free(struct analyzer_results *res);

/**
 * analyzer_run() - analyze every gyro of @sc in @st into @res and fill @rep.
 * Return: 0 (a gyro that cannot be analyzed is marked in the report, rep->failed set).
 */
int analyzer_run(const struct scene *sc, const struct stream *st,
                 const struct analyzer_options *opt, struct analyzer_results *res,
                 struct report *rep);

/**
 * analyzer_run_record() - analyze one record read from a file (CSV, raw) into res->r[0]
 * and fill @rep (no bus). @sc, @g: the scene and its gyro whose injected terms the record
 * is compared with, or NULL: characterization only (the terms of opt->terms, no verdict;
 * the plain "scene" fit then becomes "auto").
 * Return: 0 (a failed analysis is marked in the report).
 */
int analyzer_run_record(const char *name, const struct analyze_record *rec, const struct scene *sc,
                        const struct scene_gyro *g, const struct analyzer_options *opt,
                        struct analyzer_results *res, struct report *rep);

/**
 * analyzer_stream_open() - @st initialised for @sc's gyros as a capture of gyro-sim sees
 * them: raw gyros by their 11-bit id, J1939 gyros by their ARI id and axis, counters from
 * 0, the scene's read-out; @ari_period_s the ARI sender's period (0: no loss detection by
 * receive time). Return: stream_init()'s, stream_set_ari()'s or stream_set_readout()'s.
 */
int analyzer_stream_open(const struct scene *sc, struct stream *st, double ari_period_s);

/**
 * analyzer_exit_code() - 0 all verdicts pass, 1 a verdict fails, is unidentifiable or
 * inconclusive, or a gyro's coefficient fit failed (its curve kept: report.fit_failed),
 * 3 a gyro could not be analyzed (no data), ANALYZER_EXIT_NOT_JUDGED an estimates-only run
 * (--intervals none) with injected values: nothing was judged, neither pass nor fail.
 */
#define ANALYZER_EXIT_NOT_JUDGED 5
int analyzer_exit_code(const struct report *rep);

#endif

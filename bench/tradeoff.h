/*
 * tradeoff.h - the speed-accuracy trade of the analysis, measured: seeded realizations of
 * a scene simulated in memory (simrun.h, no bus: the frames go straight into a stream as a
 * capture would store them), analyzed (analyzer.h) under one setting each, and summarized
 * per setting, gyro and injected coefficient.
 *
 * Settings: one factor at a time around the base (the scene as written, analyzed with the
 * bench's defaults: octave grid, overlapping estimator, weighted NNLS of the scene's
 * terms, the scene's B generator):
 *   0 base        1 len=0.25x   2 len=4x        3 len=16x   (record length x the scene's)
 *   4 grid=decade 5 grid=10/dec 6 grid=all (every m: only when m_max <= ANALYZE_MAX_POINTS)
 *   7 est=non-overlapping        8 fit=slope (IEEE/MATLAB slope lines)
 *   9 bgen=kasdin or bgen=gm (the other B generator; only when a gyro has B)
 * A setting whose record exceeds the caps (samples per gyro, or samples x (bootstrap + 1)
 * x gyros, the work of one run) is skipped, with the reason in tradeoff_setting.why.
 *
 * Jobs: job (setting s, run r) simulates with seed tradeoff_seed(scene seed, s, r), and
 * the analysis's bootstrap derives its own seed from it (analyzer.h), so a job's numbers
 * depend on (scene, s, r, bootstrap replicas) only, wherever and in whatever order it runs.
 * Each job writes DIR/job-S-R.csv (written to .tmp, then renamed):
 *   setting,name,run,seed,gyro,term,injected,effective,estimate,lo,hi,verdict,samples,
 *   sim_s,analysis_s
 * one line per gyro and injected term (coefficients in terms.h units; effective = the
 * truth the record can show, analyze.h; lo, hi the interval at 95 %; sim_s and
 * analysis_s the job's wall time in s for simulating and for analyzing the whole scene;
 * an analysis that failed has estimate, lo, hi nan and verdict "error"). DIR/settings.csv
 * lists every setting (index,name,skipped,why) after a "# scene NAME runs M bootstrap R"
 * line.
 *
 * Summary per setting, gyro and term (tradeoff_stat): median relative error
 * |estimate - effective| / effective, median width hi / lo, coverage (runs whose interval
 * holds the effective truth; a failed analysis counts as not covered), mean relative bias
 * (estimate - effective) / effective with its standard error sd / sqrt(runs), and the
 * median wall time per run (simulation + analysis, s).
 */
#ifndef GB_TRADEOFF_H
#define GB_TRADEOFF_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "analysis/analyze.h"
#include "analysis/stream.h"
#include "core/scene.h"

#define TRADEOFF_MAX_SETTINGS 10
#define TRADEOFF_NAME_MAX     32
#define TRADEOFF_MAX_SAMPLES  (1ull << 23)  /* default cap: samples per gyro and record */
#define TRADEOFF_MAX_WORK     4000000000ull /* default cap: samples x (bootstrap + 1) x gyros */

/** One analysis setting. */
struct tradeoff_setting {
    char name[TRADEOFF_NAME_MAX]; /* "base", "len=4x", "grid=decade", ... (no commas) */
    double length_x;              /* record length / the scene's */
    enum avar_grid_kind grid;
    unsigned per_decade;
    enum avar_estimator est;
    enum analyze_fit fit;
    int b_generator; /* -1: the scene's, else enum scene_b_generator for every gyro */
    bool skipped;
    char why[96]; /* why it is skipped */
};

/** The caps of tradeoff_settings() (0: the defaults above). */
struct tradeoff_limits {
    uint64_t max_samples;
    uint64_t max_work;
    unsigned bootstrap; /* replicas per analysis (the work estimate uses it) */
};

/** One line of a job file. */
struct tradeoff_row {
    unsigned setting, run;
    char name[TRADEOFF_NAME_MAX];
    uint64_t seed;
    char gyro[SCENE_NAME_MAX];
    int term; /* enum term */
    double injected, effective, estimate, lo, hi;
    enum verdict verdict;
    bool failed;
    uint64_t samples;
    double sim_s, analysis_s;
};

/** The summary of one setting, gyro and term. */
struct tradeoff_stat {
    unsigned setting;
    char name[TRADEOFF_NAME_MAX];
    char gyro[SCENE_NAME_MAX];
    int term;
    size_t runs, covered;
    double injected, effective;
    double median_rel_err, median_width, coverage;
    double bias_rel, se_rel; /* mean (estimate - effective) / effective, its standard error */
    double median_wall_s;
    uint64_t samples;
};

/**
 * tradeoff_settings() - the settings above for @sc into @out (TRADEOFF_MAX_SETTINGS long),
 * the skipped ones marked. Return: how many (>= 1).
 */
size_t tradeoff_settings(const struct scene *sc, const struct tradeoff_limits *lim,
                         struct tradeoff_setting *out);

/**
 * tradeoff_seed() - the seed of job (@setting, @run): noise_seed() applied twice,
 * noise_seed(noise_seed(scene_seed ^ 0x7AD3, setting, N), run, N) (noise.h's splitmix64).
 */
uint64_t tradeoff_seed(uint64_t scene_seed, unsigned setting, unsigned run);

/**
 * tradeoff_scene() - @base as setting @s runs it into @out: duration x length_x (samples
 * and reads recomputed), the B generator replaced. Return: 0, or -EDOM (fewer than 16
 * samples or reads).
 */
int tradeoff_scene(const struct scene *base, const struct tradeoff_setting *s, struct scene *out);

/**
 * tradeoff_simulate() - the whole run of @sc with @seed into @st (opened by
 * analyzer_stream_open()), as a capture of gyro-sim would store it, then stream_finish().
 * Return: 0, -errno (simrun_create()), or stream_feed()'s / stream_finish()'s error.
 */
int tradeoff_simulate(const struct scene *sc, uint64_t seed, struct stream *st);

/**
 * tradeoff_job() - job (@si, @run): simulate @base under @s, analyze with @bootstrap
 * replicas, rows into @rows (SCENE_MAX_GYROS * TERM_COUNT long), *@nrows of them.
 * Return: 0, -EDOM (tradeoff_scene()), -ENOMEM, or -EINVAL (the simulation refused).
 */
int tradeoff_job(const struct scene *base, const struct tradeoff_setting *s, unsigned si,
                 unsigned run, unsigned bootstrap, struct tradeoff_row *rows, size_t *nrows);

/** tradeoff_write_rows() - the job file's lines (with the header) to @f. Return: 0 or -EIO. */
int tradeoff_write_rows(FILE *f, const struct tradeoff_row *rows, size_t n);

/**
 * tradeoff_read_rows() - append the rows of job file @path to *@rows (malloc'ed, grown;
 * *@n and *@cap updated). Return: 0, -errno, -EBADMSG (a malformed line; @err names
 * PATH:LINE), -ENOMEM.
 */
int tradeoff_read_rows(const char *path, struct tradeoff_row **rows, size_t *n, size_t *cap,
                       char *err, size_t errsz);

/**
 * tradeoff_summarize() - the statistics of @rows (any order) into @out (malloc'ed, caller
 * frees), sorted by setting, then gyro and term in the order of first appearance.
 * Return: how many, or -ENOMEM.
 */
long tradeoff_summarize(const struct tradeoff_row *rows, size_t n, struct tradeoff_stat **out);

/** tradeoff_write_csv() - the summary as CSV (header line first). Return: 0 or -EIO. */
int tradeoff_write_csv(FILE *f, const struct tradeoff_stat *st, size_t n);

/**
 * tradeoff_write_markdown() - the summary as a Markdown table, the skipped settings of
 * @set (may be NULL) listed below it. Return: 0 or -EIO.
 */
int tradeoff_write_markdown(FILE *f, const char *scene, const struct tradeoff_stat *st, size_t n,
                            const struct tradeoff_setting *set, size_t nset);

/**
 * tradeoff_plot() - DIR/tradeoff.dat, DIR/tradeoff.gp and, drawn by @gnuplot (NULL:
 * "gnuplot"), DIR/tradeoff.png: median relative error against median wall time per run,
 * one point per setting and term, labelled. Return: 0, -errno, -ENOENT (no gnuplot),
 * -EPROTO (gnuplot failed).
 */
int tradeoff_plot(const char *dir, const struct tradeoff_stat *st, size_t n, const char *gnuplot);

/**
 * tradeoff_write_settings() / tradeoff_read_settings() - DIR/settings.csv (above).
 * read: @set TRADEOFF_MAX_SETTINGS long; @scene SCENE_NAME_MAX; *@runs, *@bootstrap.
 * Return: 0, -errno, or -EBADMSG.
 */
int tradeoff_write_settings(const char *dir, const char *scene, unsigned runs, unsigned bootstrap,
                            const struct tradeoff_setting *set, size_t nset);
int tradeoff_read_settings(const char *dir, char *scene, unsigned *runs, unsigned *bootstrap,
                           struct tradeoff_setting *set, size_t *nset);

/**
 * tradeoff_run_jobs() - jobs (s, r) for every setting not skipped (or only @only_set,
 * when >= 0) and r = 0..@runs-1 (or only @only_run, when >= 0), in @workers forked
 * processes (each job in one of them: job j in worker j mod workers), each writing
 * DIR/job-S-R.csv. Return: 0, or -EIO when a worker failed (its message on stderr).
 */
int tradeoff_run_jobs(const struct scene *sc, const struct tradeoff_setting *set, size_t nset,
                      unsigned runs, unsigned bootstrap, int only_set, int only_run,
                      unsigned workers, const char *dir);

/**
 * tradeoff_merge() - read every DIR/job-*.csv and summarize (as tradeoff_summarize()).
 * @rows_out (may be NULL) gets the rows (malloc'ed), @nrows their count.
 * Return: the number of stats, or -errno / -EBADMSG (@err says where).
 */
long tradeoff_merge(const char *dir, struct tradeoff_stat **out, struct tradeoff_row **rows_out,
                    size_t *nrows, char *err, size_t errsz);

#endif

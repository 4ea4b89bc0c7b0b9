/*
 * grid.h - the calibration map (gyro-bench map): the verdict's calibration measured over
 * a grid of one-gyro scenes ("cells") instead of two presets. Each cell is simulated in
 * memory (tradeoff_simulate(), no bus) with M seeded runs; every run is analyzed twice:
 *   1. as the bench does (analyzer_run(): the scene's terms, octave grid, weighted NNLS,
 *      family-wise verdicts, R bootstrap replicas), and
 *   2. with the scene's terms unknown: --fit auto over the candidates N, K, B, R, Q (and
 *      the cell's G or V), GRID_AUTO_BOOTSTRAP replicas (the selection does not depend on
 *      them), to see which terms the selection keeps.
 *
 * Default grid (grid_default()): 256 Hz, range 320 deg/s (LSB 0.07326 deg/s), no
 * filter, record lengths 30 s (barely identifiable), 120 s and 480 s; each term alone over
 * five log-spaced magnitudes from well below one LSB per sample to near saturation
 *   N 0.001 0.01 0.1 1 5 deg/sqrt(s)  (0.22 .. 1100 LSB per sample; 5: 80 deg/s rms)
 *   K 0.001 0.01 0.1 1 5 deg/s/sqrt(s) (K sqrt(T) at 120 s: 0.011 .. 55 deg/s)
 *   B 0.001 0.01 0.1 1 10 deg/s
 *   R 1e-4 1e-3 0.01 0.1 1 deg/s^2      (R T at 480 s: 0.05 .. 480 deg/s, saturating)
 *   Q 1e-5 1e-4 1e-3 0.01 0.1 deg      (sqrt(3) Q / tau0: 0.06 .. 600 LSB)
 * and six pairs, the first term fixed, the second over three magnitudes:
 *   N+K (N 0.05; K 0.01 0.1 1), N+B (N 0.02; B 0.005 0.016 0.1), N+R (N 0.05; R 1e-3
 *   0.01 0.1), K+B (B 0.02; K 0.01 0.1 1), B+R (B 0.016; R 1e-3 0.01 0.1), N+Q (N 0.05;
 *   Q 1e-4 1e-3 0.01).
 * 129 cells. Cell names: TERMS-VALUES-LENGTH, e.g. "K0.1-120s", "N0.05+K0.1-480s".
 *
 * Grid file (grid_load()): '#' or ';' starts a comment, blank lines are ignored, and
 *   runs 100                 default runs per cell (the command line overrides)
 *   bootstrap 100            default replicas per analysis
 *   seed 1                   the map's seed
 *   cell NAME key=value ...  one cell; keys: rate (Hz, default 256), duration (s,
 *                            required), range (80, 160, 320 deg/s, default 320), filter
 *                            (SENS_AVG M, default 0), family (heat-map row, default the
 *                            term names joined by '+'), col (heat-map column, default
 *                            the cell's position in its family), expect=unresolved (every
 *                            term must end unidentifiable or inconclusive, never pass or
 *                            fail), and the terms N K B R Q (terms.h units), G=SIGMA:TC
 *                            (deg/s, s), V=AMP:HZ (deg/s peak, Hz).
 * DIR/grid.txt is the grid as run, in this format (the default grid, written out).
 *
 * Seeds: run r of cell NAME simulates with noise_seed(noise_seed(seed ^ fnv1a(NAME), 0,
 * N), r, N): a cell's runs depend on its name, the map's seed and r only, so a grid file
 * that repeats a cell of the default grid repeats its first runs exactly.
 *
 * The summary, the targets and the outputs: gridstat.h.
 */
#ifndef GB_GRID_H
#define GB_GRID_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "analysis/analyze.h"
#include "core/terms.h"

#define GRID_MAX_CELLS      512
#define GRID_NAME_MAX       48
#define GRID_FAMILY_MAX     16
#define GRID_AUTO_BOOTSTRAP 20 /* replicas of the --fit auto analysis (its mask is used) */
#define GRID_RESOLVED_FRAC  0.5

/** One cell: a one-gyro scene. */
struct grid_cell {
    char name[GRID_NAME_MAX];
    char family[GRID_FAMILY_MAX]; /* heat-map row: "N", "N+K", ... */
    unsigned col;                 /* heat-map column */
    double rate_hz, duration_s;
    unsigned range_dps, filter_m;
    unsigned terms;          /* TERM_BIT() mask */
    double coef[TERM_COUNT]; /* terms.h units */
    double gm_tc_s, vib_hz;  /* G's Tc, V's frequency */
    bool expect_unresolved;
};

/** A grid. */
struct grid {
    struct grid_cell cell[GRID_MAX_CELLS];
    size_t n;
    unsigned runs, bootstrap; /* the file's defaults (0: none given) */
    uint64_t seed;
};

/** One term of one run. */
struct grid_term_run {
    double effective, estimate, lo, hi; /* NaN when the analysis failed */
    enum verdict verdict;
    bool failed;
};

/** One run of one cell. */
struct grid_run {
    unsigned cell, run;
    uint64_t seed;
    enum verdict verdict; /* the run's (one gyro) */
    bool error;           /* the analysis failed */
    struct grid_term_run t[TERM_COUNT];
    unsigned auto_mask; /* --fit auto's selection */
    bool auto_error;
    double wall_s; /* simulation and both analyses */
};

/** grid_default() - the default grid above into @g. */
void grid_default(struct grid *g);

/**
 * grid_load() - read grid file @path into @g. Return: 0, -errno, -EBADMSG (@err says
 * PATH:LINE: what), -E2BIG (more than GRID_MAX_CELLS cells).
 */
int grid_load(const char *path, struct grid *g, char *err, size_t errsz);

/** grid_write() - @g in the grid file format to @f. Return: 0 or -EIO. */
int grid_write(FILE *f, const struct grid *g, unsigned runs, unsigned bootstrap);

/**
 * grid_scene_text() - cell @c as a scene INI into @buf. Return: its length, or -ENOSPC.
 */
int grid_scene_text(const struct grid_cell *c, uint64_t seed, char *buf, size_t size);

/** grid_seed() - the seed of run @run of cell @name (above). */
uint64_t grid_seed(uint64_t map_seed, const char *name, unsigned run);

/**
 * grid_job() - run @run of cell @ci of @g: simulate, analyze both ways, into @out.
 * Return: 0 (a failed analysis is marked in @out), -EINVAL (the cell's scene is invalid:
 * @err says why), -ENOMEM.
 */
int grid_job(const struct grid *g, unsigned ci, unsigned run, unsigned bootstrap,
             struct grid_run *out, char *err, size_t errsz);

/**
 * grid_run_all() - every (cell, run) job in @workers forked processes, each appending
 * its runs to DIR/runs-W.tsv (created), then read back into *@runs (malloc'ed, sorted by
 * cell and run; *@nruns). Return: 0, -errno, -EIO (a worker failed: said on stderr),
 * -EBADMSG (a malformed line), -ENOMEM.
 */
int grid_run_all(const struct grid *g, unsigned runs, unsigned bootstrap, unsigned workers,
                 const char *dir, struct grid_run **out, size_t *nruns);

#endif

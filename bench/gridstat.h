/*
 * gridstat.h - the calibration map's summary per cell (grid.h has the cells and runs),
 * its targets and its outputs (text or Markdown table, TSV, gnuplot heat map).
 *
 * Per cell (struct gridstat): the run verdicts (pass, fail, unidentifiable, inconclusive,
 * error); per term: the runs whose 95 % interval holds the effective truth (analyze.h),
 * the binomial 95 % range of that count at p = 0.95 (calib_range()) and its
 * Clopper-Pearson interval, the mean relative bias of the squared coefficient (c^2, which
 * the fit estimates without bias; fit.h) and its SE, the term verdicts; per
 * candidate the runs in which --fit auto kept it. N is never absent from a counts record
 * (the rounding is white noise of N_q = LSB sqrt(tau0 / 12) = 0.0013 deg/sqrt(s) here,
 * the device floor): its inclusion is reported, not counted as false.
 *
 * Targets (gridstat_check(), at false-alarm level a; the map's default a = 0.05):
 *   resolved   a term is resolved in a cell when fewer than half of its runs end
 *              unidentifiable or inconclusive (else the coverage and bias targets do not
 *              apply: the record cannot resolve it)
 *   coverage   a resolved term's covered count lies in calib_range(n, 0.95, 1 - a)
 *   bias       a resolved term's |bias| <= max(2, z_{a/2}) SE
 *   false fail the cell's fail count <= the upper end of calib_range(n, 0.05, 1 - a): the
 *              verdict is family-wise at 95 %, so a correct simulation fails <= 5 %
 *   inclusion  --fit auto's count of every absent term (K, B, R, Q, not N) <= the same
 *              bound: a false-inclusion rate of at most 5 % (nominal per test:
 *              ANALYZE_AUTO_ALPHA = 1 %, select.h)
 *   expect     expect=unresolved cells: no run passes or fails
 * At a = 0.05 about 5 % of honest cells miss each target by chance; the table says how
 * many misses chance alone would give.
 */
#ifndef GB_GRIDSTAT_H
#define GB_GRIDSTAT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "bench/grid.h"

/** One term's summary in one cell. */
struct gridstat_term {
    size_t covered, pass, fail, unid, inconc, ok; /* ok: analyses with an estimate */
    double bias, se; /* of the squared coefficient, relative: mean (c/c_eff)^2 - 1 (fit.h) */
    unsigned range_lo, range_hi;                  /* calib_range(runs, 0.95, 0.95) */
    double cp_lo, cp_hi;                          /* Clopper-Pearson 95 % of covered/runs */
    bool resolved, cov_ok, bias_ok;
};

/** One cell's summary. */
struct gridstat {
    size_t runs, pass, fail, unid, inconc, errors;
    struct gridstat_term t[TERM_COUNT];
    size_t auto_runs, auto_incl[TERM_COUNT];
    double ff_cp_lo, ff_cp_hi; /* Clopper-Pearson 95 % of fail / runs */
    double incl_cp_lo[TERM_COUNT], incl_cp_hi[TERM_COUNT];
    bool ff_ok, auto_ok, expect_ok, ok;
    double median_wall_s;
    char why[256]; /* the targets missed, with the numbers */
};

/**
 * gridstat_summarize() - @st[0..g->n-1] from @runs (any order) with the targets checked at
 * level @alpha (gridstat_check()). Return: the number of cells missing a target.
 */
size_t gridstat_summarize(const struct grid *g, const struct grid_run *runs, size_t n, double alpha,
                          struct gridstat *st);

/** gridstat_check() - the targets above for cell @c's summary @s at level @alpha. */
void gridstat_check(const struct grid_cell *c, struct gridstat *s, double alpha);

/**
 * gridstat_table() - the per-cell table to @f: text (@markdown false) or Markdown, the cells
 * that miss listed after it with their numbers. Return: 0 or -EIO.
 */
int gridstat_table(FILE *f, const struct grid *g, const struct gridstat *st, double alpha,
                   bool markdown);

/** gridstat_write_tsv() - one line per cell and term (header first). Return: 0 or -EIO. */
int gridstat_write_tsv(FILE *f, const struct grid *g, const struct gridstat *st);

/**
 * gridstat_plot() - DIR/map.dat, DIR/map.gp and, drawn by @gnuplot (NULL: "gnuplot"),
 * DIR/map.png: two heat maps, rows the families, columns the cells of a family: the
 * lowest coverage of a resolved term (white: none resolved) and the false-fail rate.
 * Return: 0, -errno, -ENOENT (no gnuplot), -EPROTO (gnuplot failed).
 */
int gridstat_plot(const char *dir, const struct grid *g, const struct gridstat *st,
                  const char *gnuplot);

#endif

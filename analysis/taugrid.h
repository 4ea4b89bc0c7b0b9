/*
 * taugrid.h - the tau grid of one analysis as cluster sizes m (analyze.h: --taus), and
 * what became of the grid asked for, so that nothing is dropped, rounded or thinned
 * without a word (issue 13).
 *
 * A named grid (avar.h: octave, decade, K per decade, all) runs from m = 1 to the stop
 * m_max (n/4 overlapping, n/2 non-overlapping). When it has more points than the
 * analysis holds (@cap, ANALYZE_MAX_POINTS = 128: `--taus all` of a 2-minute record at
 * 256 Hz has 7680, 1000/decade 2000), @cap of them are kept spread evenly in log tau over
 * the whole range, first and last included (before: the first 128, tau <= 0.5 s of a
 * 120 s record, which leaves the long-tau terms unfitted); the note counts those left out.
 * An explicit list of tau values (any number) is rounded to the nearest m (tau = m tau0);
 * values below tau0 / 2 or beyond the stop are dropped and values that round onto the same
 * m merged; the note counts each, and the largest relative move of a rounded value. A list
 * with more than @cap distinct m in range is thinned as a named grid is. A deviation table
 * (devtable.h) takes the whole grid (taugrid_full()), uncapped.
 */
#ifndef GB_TAUGRID_H
#define GB_TAUGRID_H

#include <stddef.h>
#include <stdint.h>

#include "analysis/avar.h"

/** What became of the grid asked for (all 0: used as asked). */
struct taugrid_note {
    size_t asked;      /* points asked: the list's values, or the named grid's up to the stop */
    size_t used;       /* points analyzed */
    size_t thinned;    /* named grid: points left out above the cap */
    size_t below;      /* list: values below tau0 / 2 (m would be 0), dropped */
    size_t beyond;     /* list: values beyond the stop, dropped */
    size_t merged;     /* list: values rounded onto the m of another */
    size_t rounded;    /* list: values kept whose tau moved (|m tau0 - tau| > 1e-9 tau) */
    double max_move;   /* the largest relative move |m tau0 - tau| / tau of those */
    double stop_tau_s; /* the stop: m_max tau0, s */
    double first_tau_s, last_tau_s; /* the first and last point used, s (0: none) */
};

/**
 * taugrid_build() - the cluster sizes of an analysis, increasing and unique, into @m
 * (@cap entries): the explicit list @taus (@ntaus values in s, > 0) when @ntaus > 0, else
 * the named grid @kind (@per_decade for AVAR_GRID_PER_DECADE), each 1 <= m <= @m_max, for
 * a record of period @tau0 s. @note (may be NULL) says what became of the grid asked for.
 * Return: the number of points (0: none in range, or no memory for thinning a large
 * per-decade grid).
 */
size_t taugrid_build(enum avar_grid_kind kind, unsigned per_decade, const double *taus,
                     size_t ntaus, double tau0, uint64_t m_max, uint64_t *m, size_t cap,
                     struct taugrid_note *note);

/**
 * taugrid_full() - the whole grid, uncapped: as taugrid_build() without @cap, into a new
 * array *@m (malloc'ed, the caller frees; NULL when *@nm is 0) of *@nm points.
 * Return: 0, or -ENOMEM (*@m NULL, *@nm 0).
 */
int taugrid_full(enum avar_grid_kind kind, unsigned per_decade, const double *taus, size_t ntaus,
                 double tau0, uint64_t m_max, uint64_t **m, size_t *nm, struct taugrid_note *note);

/**
 * taugrid_note_text() - @note in words into @buf (@size bytes), e.g. "--taus: 7680
 * points asked, 128 analyzed (spread over tau 0.0039 .. 30 s; the cap is 128)"; "" when
 * the grid was used as asked. Return: @buf.
 */
const char *taugrid_note_text(const struct taugrid_note *note, double tau0, char *buf, size_t size);

#endif

/*
 * devtable.h - Stable32-grade deviation tables: for each deviation asked (dev.h: ADEV,
 * OADEV, MDEV, TDEV, HDEV, OHDEV, TOTDEV, Theo1) and each tau of the grid, the deviation,
 * its terms, the noise type identified at that tau from the data, the EDF and the
 * chi-square bounds at a confidence. No coefficient fit: a table never fails because a
 * fit would.
 *
 * Input: exact integer counts (the deviations are then exact, dev_counts()), real rate
 * samples, or phase samples (dev_phase(): time error in s, or an angle in the rate unit
 * times s). n rate samples are N = n + 1 phase points.
 *
 * Grid, per deviation: a named grid (octave, decade 1-2-4, K/decade, all) from m = 1 to
 * Stable32's stop for that deviation (dev_m_stop(): n/4, TOTDEV n/2, Theo1 the largest
 * even m); an explicit list of tau values (taugrid.h: rounded to m, any number of them) up
 * to the estimator's own limit (dev_m_max()). What is dropped, rounded or merged is
 * counted per deviation (devtable.note) and said (devtable_note_text()). Theo1's tau is
 * 0.75 m tau0 with m even: a list's tau values are rounded to m = tau / (0.75 tau0), odd
 * m of a named grid are left out (counted in devtable.odd).
 *
 * Noise type and EDF (devtable_noise(), devtable_bounds()): the noise type alpha at each m
 * is identified from the data alone (noiseid.h, with the deviation's difference order: 3
 * for HDEV and OHDEV, else 2; "none" and no EDF where it cannot tell), never from
 * a fitted model or the other tau of the grid; the EDF is Greenhall-Riley's for the
 * deviation (edf.h) from alpha, m and the number of phase points only. So a tau's interval
 * does not depend on which other tau were asked for. Bounds: [sqrt(edf var /
 * chi2_{(1+c)/2}), sqrt(edf var / chi2_{(1-c)/2})] (edf_interval()).
 */
#ifndef GB_DEVTABLE_H
#define GB_DEVTABLE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <jansson.h>

#include "analysis/avar.h"
#include "analysis/dev.h"
#include "analysis/taugrid.h"
#include "core/terms.h"

/* No noise type identified (too few terms): the row's alpha. */
#define DEVTABLE_NO_ALPHA 99

struct noiseid_memo;

/** One record, in one of three forms. */
struct devtable_input {
    const int16_t *counts;     /* n exact counts (AVAR_MISSING lost), or NULL and: */
    const double *rate;        /* n rate samples (NaN lost), or NULL and: */
    const double *phase;       /* n phase samples (NaN lost) */
    size_t n;                  /* entries of the array given */
    double lsb;                /* counts: value of one count in the rate unit */
    double tau0;               /* s */
    struct noiseid_memo *memo; /* identifications shared with the curve (noiseid.h), or NULL */
};

/** The grid asked for (as analyze_options: a named grid or an explicit list). */
struct devtable_grid {
    enum avar_grid_kind kind;
    unsigned per_decade;
    const double *taus_s; /* ntaus > 0: the list, tau in s */
    size_t ntaus;
};

/** One row of a table. */
struct devtable_row {
    enum dev_kind kind;
    uint64_t m;
    double tau_s;       /* dev_tau_factor(kind) m tau0 */
    uint64_t terms;     /* the estimator's squared terms ("n") */
    int alpha;          /* noise type at m (edf.h's convention), or DEVTABLE_NO_ALPHA */
    const char *method; /* how alpha was found: a static string (devtable.c) */
    double edf;         /* NaN when not defined */
    double dev;         /* the deviation (sqrt of dev.h's var; TDEV in rate unit * s) */
    double lo, hi;      /* its bounds at the table's confidence; NaN without an EDF */
};

/** A table of several deviations. */
struct devtable {
    size_t nrows;
    struct devtable_row *rows; /* malloc'ed: devtable_free() */
    double confidence;
    unsigned kinds;                      /* bit k: dev_kind k asked for */
    struct taugrid_note note[DEV_KINDS]; /* per deviation: what became of the grid */
    size_t odd[DEV_KINDS];               /* Theo1: odd m of a named grid left out */
    double tau0;
};

/**
 * devtable_parse_kinds() - a --deviation list ("adev,oadev", "all") into the bit set
 * @kinds (bit k = enum dev_kind k). Return: 0, or -EINVAL with @why (@whysz bytes) set.
 */
int devtable_parse_kinds(const char *list, unsigned *kinds, char *why, size_t whysz);

/**
 * devtable_build() - the table of every kind in @kinds on grid @g at @confidence (0..1)
 * into @t (devtable_free() it). Return: 0; -EINVAL bad arguments; -ENOMEM; or a kernel's
 * error (dev.h: -EDOM TOTDEV/Theo1 with a lost sample).
 */
int devtable_build(const struct devtable_input *in, unsigned kinds, const struct devtable_grid *g,
                   double confidence, struct devtable *t);

/** devtable_free() - the rows of @t; @t zeroed (NULL is fine). */
void devtable_free(struct devtable *t);

/**
 * devtable_noise() - @row's alpha and method from the data @in at @row->m (the kind does
 * not enter: the same noise at the same tau). DEVTABLE_NO_ALPHA when it cannot be told.
 */
void devtable_noise(const struct devtable_input *in, struct devtable_row *row);

/**
 * devtable_bounds() - @row's EDF (from kind, alpha, m and the record's phase points) and
 * the bounds of row->dev at @confidence; NaN where the EDF is not defined. An alpha that
 * could not be told (DEVTABLE_NO_ALPHA) takes the least EDF over every alpha the kind
 * admits: the widest interval of any noise type (devtable.c row_edf()).
 */
void devtable_bounds(const struct devtable_input *in, double confidence, struct devtable_row *row);

/** devtable_note_text() - what became of the grid, per deviation, into @buf; "" if nothing. */
const char *devtable_note_text(const struct devtable *t, char *buf, size_t size);

/** devtable_csv_head() - the CSV header line (docs/reports.md). */
void devtable_csv_head(FILE *f);

/** devtable_csv_rows() - @t's rows as CSV lines for gyro @name, unit label @unit. */
void devtable_csv_rows(FILE *f, const char *name, const char *unit, const struct devtable *t);

/** devtable_text() - @t as an indented text table to @f. */
void devtable_text(FILE *f, const char *unit, const struct devtable *t);

/** devtable_json() - @t as a JSON object (docs/reports.md), or NULL without memory. */
json_t *devtable_json(const char *unit, const struct devtable *t);

/**
 * devtable_term_unit() - term @t's unit for a record whose rate unit is @unit: terms.h's
 * for deg/s; for a dimensionless rate ("1", fractional frequency) the same powers of s
 * without deg (deg/sqrt(s) = (deg/s) sqrt(s) -> sqrt(s)).
 */
const char *devtable_term_unit(enum term t, const char *unit);

/**
 * devtable_csv_write() - the tables @tables[i] (NULL: none) of the @n gyros @names[i] to
 * @path as CSV (devtable_csv_head()), through outfile.h. Return: 0 or -errno.
 */
int devtable_csv_write(const char *path, const char *const *names,
                       const struct devtable *const *tables, size_t n, const char *unit);

#endif

/*
 * input.h - rate records from any logger: CSV text (one sample per line, or a chosen
 * column) and little-endian binary samples (s16, s32, f32, f64), converted to deg/s or,
 * when the data are exact device counts, kept as int16 counts for the exact estimator.
 *
 * Two outcomes (struct input_record):
 *   counts  the unit is INPUT_LSB and every value is an integer in -8191..8191 (the
 *           ADIS16250's 14-bit range): the values are stored exactly as int16 counts, no
 *           floating point on the way, and lsb_dps is the value of one count. A lost
 *           sample (a missing value or a time gap, below) is AVAR_MISSING.
 *   rate    every other case: rates in deg/s, never infinite; NaN marks a lost sample. With the
 * unit LSB this happens when some integer lies outside -8191..8191 (e.g. 9000 LSB from a 32-bit
 * logger or another device): it is not an error, the whole record becomes rates = value * lsb_dps
 * (one rounding per sample). Only the unit INPUT_LSB gives counts. Integers written in a physical
 * unit (s16 in deg/h, say) become rates; a caller wanting the exact path for such data passes the
 * unit LSB with lsb_dps = one unit in deg/s.
 *
 * Conversions (the same factors as units.c: canonical = value * mul / div):
 *   deg/s  value;  deg/h  value / 3600;  rad/s  value * 180 / pi;  LSB  value * lsb_dps.
 *
 * CSV grammar (text, one record per line, '\n' or "\r\n" line ends, the last line may lack
 * its '\n'; a UTF-8 byte-order mark at the start of the file is ignored):
 *   - blank lines (only spaces and tabs) and lines whose first non-blank character is '#'
 *     are skipped and counted;
 *   - the first line that is neither is a header, skipped and counted, when some field of
 *     it does not begin with a number and its field in the chosen column is missing or does
 *     not begin with a number ("time,rate" is a header; "nan" or "1.5x" are data, hence
 *     errors). Only that first line can be a header;
 *   - the separator is fixed by the first data line (a header is split by its own): ';' if
 *     it contains one, else ',', else a tab, else runs of spaces and tabs. With ';' ',' or
 *     tab, fields may be empty ("1,,3" has 3 columns) and are trimmed of spaces and tabs
 *     ("1 , 2" is fine); with blanks, runs collapse. A tab is a separator of its own, not a
 *     blank, so that an empty TSV cell cannot shift the columns silently: a line mixing
 *     tabs and runs of spaces as separators is an error, not a guess;
 *   - the column read: --column's number (opt.column) or header name (opt.column_name);
 *     without either, the only numeric field of the first data line that is not the
 *     time column (below). Several numeric fields and no column given is an error listing
 *     the header's names ("ambiguous"), never a guess of the first;
 *   - every other line must have the chosen column, holding a finite decimal number
 *     (strtod syntax in the C locale, without hex, NaN or infinity) or a missing value:
 *     an empty field, "nan", "-nan", "NaN", "NA", "N/A", "null" (any case) is a lost sample
 *     (AVAR_MISSING in counts, NaN in rates), counted in input_record.missing;
 *   - decimal commas: with ';', a tab or blanks as the separator, a field of digits, one
 *     ',' and digits ("0,05", "-12,5") is the decimal 0.05, -12.5 (the European CSV
 *     export). With ',' as the separator a decimal comma cannot be told from two fields,
 *     so what it looks like is refused, naming the line: a data line with more fields
 *     than the header or than the first data line, or a field of digits followed by a
 *     field of two or more digits that begins with 0 ("0,05" read as 0 and 05), and a
 *     file whose every data line has an integer then a field of always the same number
 *     (two or more) of digits in the chosen column and the next ("1,25", "-2,50");
 *   - the time column: opt.time_column (a number or a header name, "none" for none), else
 *     the header field named t, time, timestamp, optionally with a unit s, sec, ms or us
 *     ("time_s", "t [ms]", "time (s)"). With opt.rate_hz > 0 each time step must be a
 *     whole number k >= 1 of periods 1 / rate_hz within 0.35 of a period: k - 1 lost
 *     samples are inserted for a step of k (input_record.time_gaps), at most
 *     INPUT_GAP_MAX at once; a step that is not near a whole number of periods, time
 *     that does not increase, and a rate that most steps (half or more) contradict are
 *     errors naming the time column and the rate. Without rate_hz the time column is
 *     only kept out of the column choice;
 *   - values absurd for a rate are refused: |rate| > INPUT_ABSURD_DPS deg/s or non-zero
 *     below INPUT_TINY_DPS deg/s after conversion (a wrong unit, column or, raw, format);
 *   - every line, skipped or not, is at most INPUT_LINE_MAX bytes (not counting "\r\n")
 *     and holds no NUL byte. Lines are read into a fixed buffer: a long line costs no
 *     memory.
 * Raw: the whole stream is samples of one format, little-endian on any host; no header.
 * A size that is not a multiple of the sample size, a NaN or infinity, and absurd values
 * (above; counted over the whole file) are errors that suggest a wrong --format; so are
 * binary32 samples read as s16 or f64, found from their exponent bytes (rawguess.h: an
 * error where certain, else input_record.warning).
 *
 * Errors are -errno with one line in @err naming the input:
 *   CSV  "NAME:LINE: column K: 'TEXT' is not a finite number"  (TEXT quoted with
 *        non-printable and non-ASCII bytes as \xHH, cut after 32 bytes)
 *        "NAME:LINE: N numeric columns and no column given: ... (1 't', 2 'rate_dps', ...)"
 *        "NAME:LINE: column K: '1E6' (1e+06 deg/s) is absurd for a rate ...: wrong --unit?"
 *   raw  "NAME: sample I (byte B): nan is not a finite number"  (I and B 0-based, B = I * size)
 *        "NAME: byte B: trailing partial sample (R of S bytes): wrong --format?"
 *        "NAME: N of M samples are absurd for a rate ...: wrong --format or --unit?"
 * Memory: the sample array grows geometrically (x2 from 4096 samples) and never beyond
 * max_samples entries, so no allocation is sized from what the file claims.
 */
#ifndef GB_INPUT_H
#define GB_INPUT_H

#include <signal.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define INPUT_LINE_MAX            65536u     /* bytes per CSV line, line end excluded */
#define INPUT_COLUMN_MAX          32768u     /* a line of INPUT_LINE_MAX has no more fields */
#define INPUT_COUNT_MAX           8191       /* |counts| kept exactly (14-bit device word) */
#define INPUT_MAX_SAMPLES_DEFAULT (1u << 28) /* 268 M samples: 2 GiB of rates */
#define INPUT_ERR_MAX             512        /* room for every message (a very long name is cut) */
#define INPUT_GAP_MAX             (1u << 24) /* lost samples one time step may stand for */
#define INPUT_ABSURD_DPS          1e5        /* |rate| beyond it is no gyro's, deg/s */
#define INPUT_TINY_DPS            1e-15      /* a non-zero |rate| below it is no gyro's, deg/s */
#define INPUT_NAME_MAX            64         /* bytes of a column name kept in the record */

/** The unit of the values in the file. */
enum input_unit {
    INPUT_DEG_S = 0, /* deg/s */
    INPUT_RAD_S,     /* rad/s */
    INPUT_DEG_H,     /* deg/h */
    INPUT_LSB,       /* device counts: integers, one count = lsb_dps deg/s */
    INPUT_ONE,       /* "1": dimensionless (fractional frequency, or any unit): as read,
                        labelled without deg; no bound on the magnitude */
};

/** The encoding of the file. */
enum input_format {
    INPUT_CSV = 0, /* text, see above */
    INPUT_S16,     /* int16 little-endian, two's complement */
    INPUT_S32,     /* int32 little-endian, two's complement */
    INPUT_F32,     /* IEEE 754 binary32 little-endian */
    INPUT_F64,     /* IEEE 754 binary64 little-endian */
};

/** How to read. A zero-initialized struct reads deg/s CSV, the only numeric column,
 *  the time column by header name, default bound. */
struct input_options {
    enum input_format format;
    enum input_unit unit;
    double lsb_dps;       /* deg/s per count: required (finite, > 0) for INPUT_LSB; for the
                             other units optional (0 = unknown, else finite > 0): the data's
                             resolution, only passed on to input_record.lsb_dps */
    unsigned column;      /* 1-based CSV column, 0 = by column_name or the only numeric one;
                             at most INPUT_COLUMN_MAX; raw: 0 or 1 */
    uint64_t max_samples; /* refuse more samples than this; 0 = INPUT_MAX_SAMPLES_DEFAULT */
    const volatile sig_atomic_t *stop; /* set (a signal): stop reading, -EINTR; NULL: never */
    const char *column_name;           /* CSV: the column by its header name (column 0), or NULL */
    const char *time_column;           /* CSV: the time column, a 1-based number or a header name;
                                          "none": none; NULL: by header name (above) */
    double rate_hz;     /* the rate the record is said to have, 0 = not given: with a time column,
                           steps become gaps or contradictions */
    double max_dps;     /* |rate| above it is absurd (a scene gyro's saturation, deg/s); 0 =
                           INPUT_ABSURD_DPS */
    bool any_magnitude; /* no absurd-value check: the values are no rates (angle or phase
                           samples, input_phase_to_rate()) or dimensionless (INPUT_ONE) */
};

/**
 * struct input_record - what input_read() read. The struct is the caller's; the arrays it
 * points to are malloc'ed by input_read() and released by input_record_free(). Exactly one
 * of @counts and @rate is non-NULL after a successful read (see the top of this file).
 */
struct input_record {
    int16_t *counts;                  /* n exact counts, |c| <= INPUT_COUNT_MAX, or NULL */
    double *rate;                     /* n finite rates, deg/s, or NULL */
    size_t n;                         /* samples, >= 1 on success */
    double lsb_dps;                   /* counts: value of one count, deg/s (> 0). rate: the options'
                                         lsb_dps (the count value for the unit LSB; for the other
                                         units the resolution given, 0 when unknown) */
    uint64_t lines;                   /* CSV: lines read (the last one even without '\n'); raw: 0 */
    uint64_t skipped;                 /* CSV: header, comment and blank lines among them; raw: 0 */
    uint64_t header_line;             /* CSV: line number of the header, 0 when there is none */
    uint64_t bytes;                   /* bytes read */
    uint64_t missing;                 /* lost samples among the n: missing values and time gaps */
    uint64_t missing_values;          /* CSV: of them, missing values (empty, nan, NA ...) */
    uint64_t time_gaps;               /* CSV: time steps of more than one period (their samples are
                                         among missing) */
    unsigned column;                  /* CSV: the column read (1-based); raw: 0 */
    unsigned time_column;             /* CSV: the time column (1-based), 0 none */
    char column_name[INPUT_NAME_MAX]; /* CSV: their header names, "" without a header */
    char time_name[INPUT_NAME_MAX];
    char warning[256]; /* raw: a format that may be another's (rawguess.h), "" none */
};

/**
 * input_options_default() - deg/s CSV, column 1, lsb_dps 0, max_samples 0 (the default).
 * @opt must not be NULL.
 */
void input_options_default(struct input_options *opt);

/**
 * input_parse_unit() - a unit as written on a command line: "deg/s" (or "dps"), "rad/s",
 * "deg/h", "LSB" (or "lsb"). Case-sensitive otherwise.
 * Return: 0 and *@u set; -EINVAL unknown or NULL (*@u untouched).
 */
int input_parse_unit(const char *s, enum input_unit *u);

/**
 * input_parse_format() - "csv", "s16", "s32", "f32" or "f64" (lower case).
 * Return: 0 and *@f set; -EINVAL unknown or NULL (*@f untouched).
 */
int input_parse_format(const char *s, enum input_format *f);

/** input_unit_name() - "deg/s", "rad/s", "deg/h", "LSB"; NULL for an invalid value. */
const char *input_unit_name(enum input_unit u);

/** input_format_name() - "csv", "s16", "s32", "f32", "f64"; NULL for an invalid value. */
const char *input_format_name(enum input_format f);

/**
 * input_read() - read every sample of @f (opened by the caller, binary mode for raw; read
 * to its end, not closed) into @rec.
 * @name: the input's name in messages (a path); NULL reads as "<input>".
 * @opt: how to read (see struct input_options).
 * @rec: overwritten (any previous contents are not freed: free them first). On error it
 *       is left empty (zeroed, nothing to free), whatever was read before the error is
 *       discarded; input_record_free() is harmless on it.
 * @err, @errsz: receives one line on error (see above; may be NULL or 0); "" on success.
 * Return: 0;
 *   -EINVAL  bad options (NULL @f, @opt or @rec; an invalid enum; lsb_dps missing,
 *            negative or not finite; a column beyond INPUT_COLUMN_MAX or given for raw), or
 *            a bad input: a line too long or with a NUL byte, a missing or empty column, a
 *            value that is not a finite decimal number, a value with unit LSB that is not
 *            an integer or beyond 2^53, a value that overflows on conversion to deg/s, a
 *            raw f32/f64 NaN or infinity, a trailing partial raw sample;
 *            a CSV column ambiguous or not in the header, a time column that does not
 *            increase, jumps or contradicts rate_hz, absurd values (above);
 *   -ENODATA no sample (an empty file, or only header, comments and blank lines, or only
 *            missing values);
 *   -EFBIG   more than max_samples samples;
 *   -ENOMEM  out of memory;
 *   -EIO     a read error on @f;
 *   -EINTR   opt->stop was set (a signal), checked per CSV line and per raw block.
 */
int input_read(FILE *f, const char *name, const struct input_options *opt, struct input_record *rec,
               char *err, size_t errsz);

/**
 * input_phase_to_rate() - @rec read as phase or angle samples (x_k every @tau0, in the rate
 * unit times s: deg for an angle, s for a time error) becomes its n - 1 rates
 * (x_{k+1} - x_k) / tau0, a lost point losing both rates it enters. Counts stay exact
 * counts (their differences; lsb_dps divided by tau0); a rate record's phase is handed
 * over in *@phase (malloc'ed, the caller frees; *@n_phase points), NULL for counts.
 * Return: 0; -EDOM fewer than 2 points or tau0 not > 0; -ENOMEM.
 */
int input_phase_to_rate(struct input_record *rec, double tau0, double **phase, size_t *n_phase);

/**
 * input_record_free() - free @rec's arrays and zero it. NULL and an already freed or
 * zeroed record are fine.
 */
void input_record_free(struct input_record *rec);

#endif

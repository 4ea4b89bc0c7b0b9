/*
 * input.c - rate records from CSV text and little-endian binary samples (see input.h).
 *
 * One reader serves both encodings: every value goes through input_put_value(), which keeps
 * exact int16 counts while the unit is LSB and every value fits the 14-bit range, and
 * converts the whole record to deg/s rates (promote()) at the first value that does not.
 * CSV text is read by inputcsv.c (through inputrd.h); raw samples are decoded here from
 * bytes, never by casting. Lost samples (CSV missing values, time gaps) go through
 * input_put_missing(); values absurd for a rate are counted and refused at the end.
 */
#include "analysis/input.h"

#include "analysis/avar.h"
#include "analysis/inputrd.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#define FIRST_CAP    4096u      /* samples in the first allocation */
#define INTEGER_MAX  0x1p53     /* |value| with unit LSB: every integer up to it is exact */
#define LSB_DPS_MAX  1e100      /* an LSB beyond it would overflow value * lsb */
#define RAW_BUF      (1u << 20) /* bytes per fread, a multiple of every sample size */
#define DEG_PER_RAD  180.0      /* deg/s = rad/s * 180 / pi (units.c's factors) */
#define SEC_PER_HOUR 3600.0

_Static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE 754 binary32/binary64 needed");

static const char *const unit_names[] = {"deg/s", "rad/s", "deg/h", "LSB", "1"};
static const char *const format_names[] = {"csv", "s16", "s32", "f32", "f64"};

void input_seterr(char *err, size_t errsz, const char *fmt, ...)
{
    va_list ap;

    if (!err || errsz == 0)
        return;
    va_start(ap, fmt);
    vsnprintf(err, errsz, fmt, ap);
    va_end(ap);
}

void input_options_default(struct input_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->format = INPUT_CSV;
    opt->unit = INPUT_DEG_S;
    opt->column = 0; /* the only numeric column, or ask */
}

int input_parse_unit(const char *s, enum input_unit *u)
{
    if (!s || !u)
        return -EINVAL;
    if (!strcmp(s, "dps"))
        s = "deg/s";
    if (!strcmp(s, "lsb"))
        s = "LSB";
    for (size_t i = 0; i < sizeof unit_names / sizeof unit_names[0]; i++) {
        if (!strcmp(s, unit_names[i])) {
            *u = (enum input_unit)i;
            return 0;
        }
    }
    return -EINVAL;
}

int input_parse_format(const char *s, enum input_format *f)
{
    if (!s || !f)
        return -EINVAL;
    for (size_t i = 0; i < sizeof format_names / sizeof format_names[0]; i++) {
        if (!strcmp(s, format_names[i])) {
            *f = (enum input_format)i;
            return 0;
        }
    }
    return -EINVAL;
}

const char *input_unit_name(enum input_unit u)
{
    size_t i = (size_t)u;
    return i < sizeof unit_names / sizeof unit_names[0] ? unit_names[i] : NULL;
}

const char *input_format_name(enum input_format f)
{
    size_t i = (size_t)f;
    return i < sizeof format_names / sizeof format_names[0] ? format_names[i] : NULL;
}

int input_phase_to_rate(struct input_record *rec, double tau0, double **phase, size_t *n_phase)
{
    *phase = NULL;
    *n_phase = 0;
    if (!rec || !(tau0 > 0.0) || rec->n < 2)
        return -EDOM;
    size_t n = rec->n - 1;
    rec->missing = 0;
    if (rec->counts) { /* differences of counts within 14 bits of each other: exact */
        for (size_t k = 0; k < n; k++) {
            int16_t a = rec->counts[k], b = rec->counts[k + 1];
            rec->counts[k] =
                a == AVAR_MISSING || b == AVAR_MISSING ? AVAR_MISSING : (int16_t)(b - a);
            rec->missing += rec->counts[k] == AVAR_MISSING;
        }
        rec->lsb_dps /= tau0;
        rec->n = n;
        return 0;
    }
    double *y = malloc(n * sizeof *y);
    if (!y)
        return -ENOMEM;
    for (size_t k = 0; k < n; k++) {
        y[k] = (rec->rate[k + 1] - rec->rate[k]) / tau0; /* NaN from a lost point */
        rec->missing += isnan(y[k]) ? 1u : 0u;
    }
    *phase = rec->rate;
    *n_phase = rec->n;
    rec->rate = y;
    rec->n = n;
    return 0;
}

void input_record_free(struct input_record *rec)
{
    if (!rec)
        return;
    free(rec->counts);
    free(rec->rate);
    memset(rec, 0, sizeof *rec);
}

/* ---- options ------------------------------------------------------------------------ */

static bool lsb_ok(const struct input_options *opt)
{
    double l = opt->lsb_dps;

    if (opt->unit != INPUT_LSB && l == 0.0)
        return true;
    return isfinite(l) && l > 0.0 && l <= LSB_DPS_MAX;
}

static int check_options(const FILE *f, const struct input_options *opt,
                         const struct input_record *rec, const char *name, char *err, size_t errsz)
{
    const char *why = NULL;

    if (!f || !opt || !rec)
        why = "no file, options or record";
    else if (!input_format_name(opt->format))
        why = "invalid format";
    else if (!input_unit_name(opt->unit))
        why = "invalid unit";
    else if (!lsb_ok(opt) && opt->unit == INPUT_LSB)
        why = "unit LSB needs the value of one LSB (0 < lsb_dps <= 1e100 deg/s)";
    else if (!lsb_ok(opt))
        why = "lsb_dps must be 0 (unknown) or 0 < lsb_dps <= 1e100 deg/s";
    else if (opt->column > INPUT_COLUMN_MAX)
        why = "column beyond 32768";
    else if (opt->format != INPUT_CSV && (opt->column > 1 || opt->column_name || opt->time_column))
        why = "a column applies to CSV input only";
    else if (!(isfinite(opt->rate_hz) && opt->rate_hz >= 0.0))
        why = "rate_hz must be 0 (not given) or finite > 0";
    else if (!(isfinite(opt->max_dps) && opt->max_dps >= 0.0))
        why = "max_dps must be 0 (the default) or finite > 0";
    if (!why)
        return 0;
    input_seterr(err, errsz, "%s: %s", name, why);
    return -EINVAL;
}

static void reader_init(struct input_reader *rd, const char *name, const struct input_options *opt,
                        struct input_record *rec, char *err, size_t errsz)
{
    uint64_t max = opt->max_samples ? opt->max_samples : INPUT_MAX_SAMPLES_DEFAULT;

    memset(rd, 0, sizeof *rd);
    rd->name = name;
    rd->opt = opt;
    rd->rec = rec;
    rd->err = err;
    rd->errsz = errsz;
    rd->max = max < SIZE_MAX / sizeof(double) ? (size_t)max : SIZE_MAX / sizeof(double);
    rd->counts_mode = opt->unit == INPUT_LSB;
    rd->max_dps = opt->max_dps > 0.0 ? opt->max_dps : INPUT_ABSURD_DPS;
    rd->mul = 1.0;
    rd->div = 1.0;
    if (opt->unit == INPUT_LSB)
        rd->mul = opt->lsb_dps;
    else if (opt->unit == INPUT_RAD_S) {
        rd->mul = DEG_PER_RAD;
        rd->div = M_PI;
    } else if (opt->unit == INPUT_DEG_H)
        rd->div = SEC_PER_HOUR;
}

/* ---- the sample array ----------------------------------------------------------------- */

/* The active array doubled (from FIRST_CAP), never beyond the bound: 0, -ENOMEM. */
static int enlarge(struct input_reader *rd)
{
    struct input_record *rec = rd->rec;
    size_t cap = rd->cap ? rd->cap * 2 : FIRST_CAP;

    if (cap > rd->max || cap < rd->cap)
        cap = rd->max;
    if (rd->counts_mode) {
        int16_t *c = realloc(rec->counts, cap * sizeof *c);
        if (!c)
            return -ENOMEM;
        rec->counts = c;
    } else {
        double *y = realloc(rec->rate, cap * sizeof *y);
        if (!y)
            return -ENOMEM;
        rec->rate = y;
    }
    rd->cap = cap;
    return 0;
}

/* Room for one more sample: -EFBIG at the bound, -ENOMEM. */
static int grow(struct input_reader *rd)
{
    if (rd->rec->n < rd->cap)
        return 0;
    if (rd->rec->n >= rd->max)
        return -EFBIG;
    return enlarge(rd);
}

/* Room for up to @k more samples within the bound: how many fit (0 when the allocation
 * failed: the per-sample path then says so). */
static size_t reserve(struct input_reader *rd, size_t k)
{
    size_t n = rd->rec->n;

    if (n >= rd->max)
        return 0;
    if (k > rd->max - n)
        k = rd->max - n;
    while (rd->cap < n + k)
        if (enlarge(rd) != 0)
            return 0;
    return k;
}

/* Counts so far into rates (value * lsb, exactly as input_put_value() converts a rate). */
static int promote(struct input_reader *rd)
{
    struct input_record *rec = rd->rec;
    double *y;

    rd->counts_mode = false;
    if (rd->cap == 0) /* nothing allocated yet: rates from the first value on */
        return 0;
    y = malloc(rd->cap * sizeof *y);
    if (!y)
        return -ENOMEM;
    for (size_t i = 0; i < rec->n; i++)
        y[i] = rec->counts[i] == AVAR_MISSING ? NAN : (double)rec->counts[i] * rd->mul / rd->div;
    free(rec->counts);
    rec->counts = NULL;
    rec->rate = y;
    return 0;
}

/*
 * One finite value in the file's unit. -EINVAL with *why (a static phrase that follows the
 * quoted value), -EFBIG, -ENOMEM.
 */
int input_put_value(struct input_reader *rd, double v, const char **why)
{
    double y;
    int r;

    if (rd->opt->unit == INPUT_LSB) {
        if (v != trunc(v)) {
            *why = "is not an integer (unit LSB)";
            return -EINVAL;
        }
        if (fabs(v) > INTEGER_MAX) {
            *why = "is beyond 2^53 (unit LSB)";
            return -EINVAL;
        }
        if (rd->counts_mode && fabs(v) > INPUT_COUNT_MAX && (r = promote(rd)) != 0)
            return r;
    }
    if ((r = grow(rd)) != 0)
        return r;
    if (rd->counts_mode) {
        rd->rec->counts[rd->rec->n++] = (int16_t)v;
        return 0;
    }
    y = v * rd->mul / rd->div;
    if (!isfinite(y)) {
        *why = "overflows on conversion to deg/s";
        return -EINVAL;
    }
    if (!rd->opt->any_magnitude &&
        (fabs(y) > rd->max_dps || (y != 0.0 && fabs(y) < INPUT_TINY_DPS)) && rd->absurd++ == 0) {
        rd->absurd_at = rd->opt->format == INPUT_CSV ? rd->rec->lines : rd->rec->n;
        rd->absurd_dps = y;
    }
    rd->rec->rate[rd->rec->n++] = y;
    return 0;
}

static size_t sample_size(enum input_format fmt);

/* One lost sample (a missing value, a time gap): AVAR_MISSING or NaN. -EFBIG, -ENOMEM. */
int input_put_missing(struct input_reader *rd)
{
    int r = grow(rd);

    if (r)
        return r;
    if (rd->counts_mode)
        rd->rec->counts[rd->rec->n++] = AVAR_MISSING;
    else
        rd->rec->rate[rd->rec->n++] = NAN;
    rd->rec->missing++;
    return 0;
}

/* What makes @y absurd for a rate, for a message. */
static const char *absurd_why(const struct input_reader *rd, double y, char *buf, size_t size)
{
    if (fabs(y) > rd->max_dps && rd->max_dps < INPUT_ABSURD_DPS) {
        snprintf(buf, size, "is beyond the scene gyro's range (|rate| <= %.6g deg/s)", rd->max_dps);
        return buf;
    }
    if (fabs(y) > rd->max_dps)
        return "is beyond any gyro's range (|rate| > 1e5 deg/s)";
    return fpclassify(y) == FP_SUBNORMAL ? "is a subnormal number (non-zero below 1e-15 deg/s)"
                                         : "is tiny (non-zero below 1e-15 deg/s)";
}

/* Absurd values (input.h) after the whole input: -EINVAL with the message, else 0. */
static int check_absurd(const struct input_reader *rd)
{
    const struct input_record *rec = rd->rec;
    unsigned long long a = (unsigned long long)rd->absurd, at = (unsigned long long)rd->absurd_at;
    unsigned long long n = (unsigned long long)(rec->n - rec->missing);
    char b[96];

    if (!rd->absurd)
        return 0;
    if (rd->opt->format == INPUT_CSV)
        input_seterr(rd->err, rd->errsz,
                     "%s:%llu: %llu of %llu values are absurd for a rate: this one, %.9g deg/s, "
                     "%s: wrong --unit or --column?",
                     rd->name, at, a, n, rd->absurd_dps,
                     absurd_why(rd, rd->absurd_dps, b, sizeof b));
    else
        input_seterr(rd->err, rd->errsz,
                     "%s: %llu of %llu samples are absurd for a rate: the first, sample %llu (byte "
                     "%llu), %.9g deg/s, %s: wrong --format or --unit?",
                     rd->name, a, n, at, at * (unsigned long long)sample_size(rd->opt->format),
                     rd->absurd_dps, absurd_why(rd, rd->absurd_dps, b, sizeof b));
    return -EINVAL;
}

/* Release the unused tail of the array (a failed shrink keeps the larger block). */
static void shrink(struct input_reader *rd)
{
    struct input_record *rec = rd->rec;

    if (rec->n == 0 || rec->n == rd->cap)
        return;
    if (rec->counts) {
        int16_t *c = realloc(rec->counts, rec->n * sizeof *c);
        if (c)
            rec->counts = c;
    } else if (rec->rate) {
        double *y = realloc(rec->rate, rec->n * sizeof *y);
        if (y)
            rec->rate = y;
    }
}

/* 0, or -EINTR with its message once the options' stop flag is set (a signal). */
int input_stopped(const struct input_reader *rd)
{
    if (!rd->opt->stop || !*rd->opt->stop)
        return 0;
    input_seterr(rd->err, rd->errsz, "%s: byte %llu: reading stopped by a signal", rd->name,
                 (unsigned long long)rd->rec->bytes);
    return -EINTR;
}

/* ---- raw ---------------------------------------------------------------------------- */

static size_t sample_size(enum input_format fmt)
{
    return fmt == INPUT_S16 ? 2 : fmt == INPUT_F64 ? 8 : 4;
}

/* One little-endian sample as a double (exact for every format). */
static double decode(enum input_format fmt, const unsigned char *p)
{
    uint64_t u = 0;
    size_t size = sample_size(fmt);
    float f32;
    double f64;
    uint32_t w;

    for (size_t i = size; i-- > 0;)
        u = u << 8 | p[i];
    switch (fmt) {
    case INPUT_S16:
        return (double)((int32_t)u - (u >= 0x8000u ? 0x10000 : 0));
    case INPUT_S32:
        return (double)((int64_t)u - (u >= 0x80000000u ? INT64_C(0x100000000) : 0));
    case INPUT_F32:
        w = (uint32_t)u;
        memcpy(&f32, &w, sizeof f32);
        return (double)f32;
    default:
        memcpy(&f64, &u, sizeof f64);
        return f64;
    }
}

static int raw_sample(struct input_reader *rd, const unsigned char *p, uint64_t index)
{
    enum input_format fmt = rd->opt->format;
    unsigned long long i = (unsigned long long)index;
    unsigned long long byte = i * sample_size(fmt);
    const char *why = "is not a finite number";
    double v = decode(fmt, p);

    if (fmt == INPUT_S16)
        rawguess_feed_s16(&rd->guess, p);
    else if (fmt == INPUT_F64)
        rawguess_feed_f64(&rd->guess, p);
    int r = isfinite(v) ? input_put_value(rd, v, &why) : -EINVAL;

    if (r == -EINVAL)
        input_seterr(rd->err, rd->errsz, "%s: sample %llu (byte %llu): %.*g %s%s", rd->name, i,
                     byte, fmt == INPUT_F32 ? 9 : 17, v, why,
                     fmt == INPUT_F32 || fmt == INPUT_F64 ? ": wrong --format?" : "");
    else if (r == -EFBIG)
        input_seterr(rd->err, rd->errsz, "%s: sample %llu (byte %llu): more than %zu samples",
                     rd->name, i, byte, rd->max);
    else if (r == -ENOMEM)
        input_seterr(rd->err, rd->errsz, "%s: sample %llu (byte %llu): out of memory", rd->name, i,
                     byte);
    return r;
}

/* One little-endian sample as a double, by memcpy (little-endian hosts only). */
static inline double le_value(enum input_format fmt, const unsigned char *p)
{
    int16_t a;
    int32_t b;
    float f;
    double d;

    switch (fmt) {
    case INPUT_S16:
        memcpy(&a, p, sizeof a);
        return a;
    case INPUT_S32:
        memcpy(&b, p, sizeof b);
        return b;
    case INPUT_F32:
        memcpy(&f, p, sizeof f);
        return f;
    default:
        memcpy(&d, p, sizeof d);
        return d;
    }
}

/* Is the rate @y (converted) one input_put_value() keeps without a note? */
static inline bool plain_rate(const struct input_reader *rd, double y)
{
    return isfinite(y) && fabs(y) <= rd->max_dps && (y == 0.0 || fabs(y) >= INPUT_TINY_DPS);
}

/*
 * The samples of @p (@count of them) that need none of input_put_value()'s notes or
 * errors, stored at once: the count stored. It stops before the first that does (a NaN,
 * an absurd value, a count beyond the 14-bit range, a fraction with unit LSB), which the
 * per-sample path then takes, and at the bound. The values are the same doubles.
 */
/* The format guess (rawguess.h) sees every sample the fast loop stores, as raw_sample()'s. */
static void raw_guess_feed(struct input_reader *rd, const unsigned char *p, size_t count)
{
    enum input_format fmt = rd->opt->format;
    size_t size = sample_size(fmt);

    for (size_t j = 0; j < count; j++)
        if (fmt == INPUT_S16)
            rawguess_feed_s16(&rd->guess, p + j * size);
        else if (fmt == INPUT_F64)
            rawguess_feed_f64(&rd->guess, p + j * size);
}

static size_t raw_fast(struct input_reader *rd, const unsigned char *p, size_t count)
{
    enum input_format fmt = rd->opt->format;
    size_t size = sample_size(fmt), k, i = 0;
    bool lsb = rd->opt->unit == INPUT_LSB;

    if (__BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__ || (k = reserve(rd, count)) == 0)
        return 0;
    if (rd->counts_mode) {
        int16_t *c = rd->rec->counts + rd->rec->n;
        for (; i < k; i++) {
            double v = le_value(fmt, p + i * size);
            if (!(fabs(v) <= INPUT_COUNT_MAX) || v != trunc(v))
                break;
            c[i] = (int16_t)v;
        }
    } else {
        double *y = rd->rec->rate + rd->rec->n;
        for (; i < k; i++) {
            double v = le_value(fmt, p + i * size);
            if (!isfinite(v) || (lsb && (v != trunc(v) || fabs(v) > INTEGER_MAX)))
                break;
            y[i] = v * rd->mul / rd->div;
            if (!plain_rate(rd, y[i]))
                break;
        }
    }
    rd->rec->n += i;
    raw_guess_feed(rd, p, i);
    return i;
}

static int raw_tail(struct input_reader *rd, FILE *f, size_t have)
{
    size_t size = sample_size(rd->opt->format);

    if (ferror(f)) {
        int e = errno ? errno : EIO;
        input_seterr(rd->err, rd->errsz, "%s: byte %llu: read error: %s", rd->name,
                     (unsigned long long)rd->rec->bytes, strerror(e));
        return -EIO;
    }
    if (have == 0)
        return 0;
    input_seterr(
        rd->err, rd->errsz,
        "%s: byte %llu: trailing partial sample (%zu of %zu bytes): the size, %llu bytes, is "
        "not a multiple of %s's %zu: wrong --format?",
        rd->name, (unsigned long long)(rd->rec->bytes - have), have, size,
        (unsigned long long)rd->rec->bytes, input_format_name(rd->opt->format), size);
    return -EINVAL;
}

/* The whole samples of @buf (@whole bytes), from sample @index on: 0 or an error. */
static int raw_block(struct input_reader *rd, const unsigned char *buf, size_t whole,
                     uint64_t *index)
{
    size_t size = sample_size(rd->opt->format), off = 0;
    int r = 0;

    while (off < whole && r == 0) {
        size_t k = raw_fast(rd, buf + off, (whole - off) / size);
        off += k * size;
        *index += k;
        if (off < whole) { /* a sample the fast loop leaves: noted or refused */
            r = raw_sample(rd, buf + off, (*index)++);
            off += size;
        }
    }
    return r ? r : input_stopped(rd);
}

static int read_raw(struct input_reader *rd, FILE *f)
{
    unsigned char *buf = malloc(RAW_BUF);
    size_t size = sample_size(rd->opt->format), have = 0, got;
    uint64_t index = 0;
    int r = 0;

    if (!buf) {
        input_seterr(rd->err, rd->errsz, "%s: out of memory", rd->name);
        return -ENOMEM;
    }
    do {
        size_t whole;
        errno = 0;
        got = fread(buf + have, 1, RAW_BUF - have, f);
        have += got;
        rd->rec->bytes += got;
        whole = have - have % size;
        if ((r = raw_block(rd, buf, whole, &index)) != 0)
            break;
        memmove(buf, buf + whole, have - whole);
        have -= whole;
    } while (got > 0);
    if (!r)
        r = raw_tail(rd, f, have);
    free(buf);
    return r;
}

/* Bytes of another format (rawguess.h): -EINVAL where certain, else a warning, or 0. */
static int raw_guess(struct input_reader *rd)
{
    char b[sizeof rd->rec->warning];
    int v = rawguess_judge(&rd->guess, input_format_name(rd->opt->format), b, sizeof b);

    if (v == 2) {
        input_seterr(rd->err, rd->errsz, "%s: %s", rd->name, b);
        return -EINVAL;
    }
    if (v == 1)
        snprintf(rd->rec->warning, sizeof rd->rec->warning, "%s", b);
    return 0;
}

/* ---- entry point -------------------------------------------------------------------- */

int input_read(FILE *f, const char *name, const struct input_options *opt, struct input_record *rec,
               char *err, size_t errsz)
{
    struct input_reader rd;
    int r;

    if (err && errsz)
        err[0] = '\0';
    if (!name)
        name = "<input>";
    if (rec)
        memset(rec, 0, sizeof *rec);
    r = check_options(f, opt, rec, name, err, errsz);
    if (r)
        return r;
    reader_init(&rd, name, opt, rec, err, errsz);
    r = opt->format == INPUT_CSV ? inputcsv_read(&rd, f) : read_raw(&rd, f);
    if (r == 0 && opt->format != INPUT_CSV)
        r = raw_guess(&rd);
    if (r == 0 && rec->n > 0 && (r = check_absurd(&rd)) != 0 && rec->warning[0] && err && errsz)
        snprintf(err + strlen(err), errsz - strlen(err), " (%s)", rec->warning);
    if (r == 0 && rec->n == 0) {
        if (opt->format == INPUT_CSV)
            input_seterr(err, errsz, "%s: no samples (%llu lines, %llu skipped)", name,
                         (unsigned long long)rec->lines, (unsigned long long)rec->skipped);
        else
            input_seterr(err, errsz, "%s: no samples (empty file)", name);
        r = -ENODATA;
    }
    if (r) {
        input_record_free(rec);
        return r;
    }
    shrink(&rd);
    rec->lsb_dps = opt->lsb_dps;
    return 0;
}

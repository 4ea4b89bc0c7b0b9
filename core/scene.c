/*
 * scene.c - read and validate a scene INI file (see scene.h).
 *
 * inih does the INI syntax. Both scene_load() and scene_parse() feed it from memory
 * through one line reader of ours (ini_parse_stream), which
 *   - counts lines, so that every message names the line it is about;
 *   - strips leading blanks, so that inih's multi-line continuation (an indented line
 *     continues the previous value) never applies: indented keys are plain keys;
 *   - opens each section at its header line, so that empty, duplicated and unknown
 *     sections are seen (inih reports only keys, and merges repeated sections);
 *   - rejects lines that are neither blank, comment, "[section]" nor "key = value".
 * The inih handler then checks one key against the key table of the current section.
 * Cross-key checks (rate/smpl_prd, sample count, temperature ramps, CAN ids) run after
 * the last line. All state lives in one struct parse_state, which is both inih's stream
 * and user pointer.
 *
 * The device error keys (temperature_slope, tempco, scale_error, asymmetry, nonlinearity)
 * have units of kinds that units.c does not know; a small table here (error_units) reads
 * them, with units.c's number rules (strtod, finite) and its normalisation of blanks and
 * "°". Their limits repeat sim/adis.h's (the scene layer does not include the simulator).
 */
#include "core/scene.h"

#include "core/frame.h"
#include "core/readout.h"
#include "core/j1939.h"
#include "core/units.h"

#include <ini.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SCENE_FILE_MAX          (1024L * 1024L) /* scene_load() rejects larger files */
#define SECTION_TEXT_MAX        49              /* inih keeps at most 49 bytes of a section name */
#define DEFAULT_SAT_COUNTS      4368
#define MAX_SAT_COUNTS          8191
#define DEFAULT_TEMP_C          25.0
#define DEFAULT_SEED            1u
#define MAX_CAN_ID              0x7FFu
#define DEFAULT_FD_DATA_BITRATE 2e6
#define MAX_FD_DATA_BITRATE     8e6
#define MAX_RATE_HZ             8192.0
#define MIN_SAMPLES             16.0
#define MAX_SAMPLES             1e9
#define MAX_SMPL_PRD            0xFFu
#define MAX_FILTER_M            7u
#define SMPL_PRD_TB_BIT         0x80u
#define SMPL_PRD_NS_MASK        0x7Fu
#define TB_FAST_S               1.953e-3 /* SMPL_PRD time base, bit 7 = 0 */
#define TB_SLOW_S               60.54e-3 /* SMPL_PRD time base, bit 7 = 1 */
#define DEFAULT_BITRATE         500e3
#define MIN_BITRATE             10e3
#define MAX_BITRATE             1e6
#define GYRO_OFF_MIN            (-2048) /* GYRO_OFF: 12-bit two's complement (sim/adis.h) */
#define GYRO_OFF_MAX            2047
#define GYRO_SCALE_DEFAULT      0x0800u /* GYRO_SCALE: x1.0 */
#define GYRO_SCALE_MAX          0x0FFFu /* 12-bit unsigned */
#define SCALE_ERROR_MAX         0.5     /* |scale_error| < 50 % */
#define ASYMMETRY_MAX           0.5     /* |asymmetry| < 50 % */
#define NONLINEARITY_MAX        0.1     /* 0..10 %FS */
#define TEMPCO_MAX              1.0     /* |tempco| < 1 deg/s/degC */
#define J1939_DEFAULT_SA        0x80u
#define ERR_UNIT_MAX            24 /* longest normalised unit text read by error_units */

enum section_kind { SECT_NONE, SECT_SCENE, SECT_GYRO };

enum scene_key {
    SK_NAME,
    SK_RATE,
    SK_SMPL_PRD,
    SK_DURATION,
    SK_SEED,
    SK_END_ID,
    SK_BITRATE,
    SK_READ_RATE,
    SK_FD_DATA_BITRATE,
    SK_COUNT
};

enum gyro_key {
    GK_CAN_ID,
    GK_RANGE,
    GK_SATURATION,
    GK_FILTER,
    GK_TEMPERATURE,
    GK_BIAS,
    GK_N,
    GK_K,
    GK_B,
    GK_R,
    GK_Q,
    GK_G,
    GK_V,
    GK_PROFILE,
    GK_B_GENERATOR,
    GK_TEMP_SLOPE,
    GK_TEMPCO,
    GK_SCALE_ERROR,
    GK_ASYMMETRY,
    GK_NONLINEARITY,
    GK_GYRO_SCALE,
    GK_GYRO_OFF,
    GK_FORMAT,
    GK_J1939_AXIS,
    GK_J1939_SA,
    GK_J1939_PRIORITY,
    GK_ID_FORMAT,
    GK_HOUSEKEEPING,
    GK_HOUSEKEEPING_ID,
    GK_SUPPLY,
    GK_AUX_ADC,
    GK_BATCH,
    GK_ALARM1,
    GK_ALARM2,
    GK_COUNT
};

struct parse_state {
    struct scene *sc;
    const char *origin;                           /* file name for messages */
    const char *pos;                              /* reader: next unread byte */
    int lineno;                                   /* reader: last line handed to inih */
    enum section_kind sect;                       /* current section */
    char sect_text[SECTION_TEXT_MAX + 1];         /* its header text, as inih reports it */
    struct scene_gyro *g;                         /* current gyro (SECT_GYRO) */
    int *key_line;                                /* current section's key lines */
    int scene_line;                               /* line of [scene]; 0 = absent */
    int scene_key_line[SK_COUNT];                 /* line of each key; 0 = absent */
    int gyro_key_line[SCENE_MAX_GYROS][GK_COUNT]; /* same, per gyro */
    int failed;                                   /* a message is in msg */
    int err_line;                                 /* its line (0: none applies) */
    char msg[SCENE_ERR_MAX];
};

struct key_def;
typedef int (*key_fn)(struct parse_state *st, const struct key_def *k, const char *value);

struct key_def {
    const char *name;
    key_fn fn;
    int arg; /* TERM_x for the coefficient keys */
};

/* ---- messages ---------------------------------------------------------------------- */

/* @s with every byte outside printable ASCII written as \xNN (a message never echoes raw
 * control or non-UTF-8 bytes of a hostile file), truncated to fit @size. */
static void escape_text(char *out, size_t size, const char *s)
{
    size_t o = 0;

    for (; *s && o + 1 < size; s++) {
        unsigned char c = (unsigned char)*s;
        if (c >= 0x20 && c < 0x7f)
            out[o++] = (char)c;
        else if (o + 5 < size)
            o += (size_t)snprintf(out + o, size - o, "\\x%02x", c);
        else
            break;
    }
    out[o] = '\0';
}

/* Record the first error: "ORIGIN:LINE: text" (line > 0) or "ORIGIN: text", escaped. */
static int vfail_at(struct parse_state *st, int line, const char *fmt, va_list ap)
    __attribute__((format(printf, 3, 0)));
static int vfail_at(struct parse_state *st, int line, const char *fmt, va_list ap)
{
    char raw[SCENE_ERR_MAX];
    int n;

    if (st->failed)
        return -EINVAL;
    if (line > 0)
        n = snprintf(raw, sizeof raw, "%s:%d: ", st->origin, line);
    else
        n = snprintf(raw, sizeof raw, "%s: ", st->origin);
    if (n >= 0 && (size_t)n < sizeof raw)
        vsnprintf(raw + n, sizeof raw - (size_t)n, fmt, ap);
    escape_text(st->msg, sizeof st->msg, raw);
    st->failed = 1;
    st->err_line = line;
    return -EINVAL;
}

static int fail_at(struct parse_state *st, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int fail_at(struct parse_state *st, int line, const char *fmt, ...)
{
    va_list ap;
    int rc;

    va_start(ap, fmt);
    rc = vfail_at(st, line, fmt, ap);
    va_end(ap);
    return rc;
}

/* An error on the line being parsed. */
static int fail(struct parse_state *st, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int fail(struct parse_state *st, const char *fmt, ...)
{
    va_list ap;
    int rc;

    va_start(ap, fmt);
    rc = vfail_at(st, st->lineno, fmt, ap);
    va_end(ap);
    return rc;
}

static void copy_err(char *err, size_t errsz, const char *msg)
{
    size_t n;

    if (!err || errsz == 0)
        return;
    n = strnlen(msg, errsz - 1);
    memcpy(err, msg, n);
    err[n] = '\0';
}

/* ---- value parsers ----------------------------------------------------------------- */

static int is_name_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
}

/* A scene or gyro name: 1..SCENE_NAME_MAX-1 of [A-Za-z0-9_.-]. */
static int valid_name(const char *s, size_t len)
{
    if (len == 0 || len >= SCENE_NAME_MAX)
        return 0;
    for (size_t i = 0; i < len; i++)
        if (!is_name_char(s[i]))
            return 0;
    return 1;
}

/* Unsigned integer, decimal or 0x hex, no sign, <= max. */
static int parse_uint(const char *s, unsigned long long max, unsigned long long *out)
{
    int base = 10;
    char *end;

    if (s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
        base = 16;
        s += 2;
    }
    /* strtoull would accept blanks, a sign or a second "0x": the first byte is a digit */
    if (base == 16 ? !isxdigit((unsigned char)s[0]) : !isdigit((unsigned char)s[0]))
        return -EINVAL;
    errno = 0;
    *out = strtoull(s, &end, base);
    if (errno == ERANGE || *end != '\0' || *out > max)
        return -ERANGE;
    return 0;
}

static int get_uint(struct parse_state *st, const struct key_def *k, const char *value,
                    unsigned long long max, unsigned long long *out)
{
    if (parse_uint(value, max, out) == 0)
        return 0;
    return fail(st, "%s = '%.40s': want an integer 0..%llu (0x%llX), decimal or 0x hex", k->name,
                value, max, max);
}

static int get_quantity(struct parse_state *st, const struct key_def *k, const char *value,
                        enum unit_kind kind, double *out)
{
    const char *why = "";

    if (unit_parse(value, kind, out, &why) == 0)
        return 0;
    return fail(st, "%s = '%.40s': %s", k->name, value, why);
}

/* Units of the device error keys (kinds units.c lacks): canonical = value * mul. */
enum err_kind { EK_TEMP_SLOPE, EK_TEMPCO, EK_FRACTION, EK_FRACTION_FS, EK_VOLTAGE };

static const struct err_unit {
    enum err_kind kind;
    const char *spelling; /* normalised: no blanks, "°" as "deg" */
    double mul;
} error_units[] = {
    {EK_TEMP_SLOPE, "degC/s", 1.0},
    {EK_TEMP_SLOPE, "degC/min", 1.0 / 60.0},
    {EK_TEMP_SLOPE, "degC/h", 1.0 / 3600.0},
    {EK_TEMPCO, "deg/s/degC", 1.0},
    {EK_TEMPCO, "dps/degC", 1.0},
    {EK_TEMPCO, "deg/h/degC", 1.0 / 3600.0},
    {EK_FRACTION, "%", 1e-2},
    {EK_FRACTION, "ppm", 1e-6},
    {EK_FRACTION_FS, "%FS", 1e-2},
    {EK_VOLTAGE, "V", 1.0},
    {EK_VOLTAGE, "mV", 1e-3},
};

static const char *const err_kind_example[] = {
    [EK_TEMP_SLOPE] = "a temperature slope; write e.g. 0.5 degC/min (or degC/s, degC/h)",
    [EK_TEMPCO] = "a bias temperature coefficient; write e.g. 0.01 deg/s/degC (or deg/h/degC)",
    [EK_FRACTION] = "a fraction; write e.g. 0.5 % (or ppm)",
    [EK_FRACTION_FS] = "a fraction of full scale; write e.g. 0.1 %FS",
    [EK_VOLTAGE] = "a voltage; write e.g. 5.0 V (or mV)",
};

/* The unit text after the number: blanks dropped, UTF-8 "°" as "deg"; 0 if too long. */
static int normalise_err_unit(const char *p, char out[ERR_UNIT_MAX])
{
    size_t n = 0;

    for (; *p; p++) {
        if (*p == ' ' || *p == '\t')
            continue;
        if (strncmp(p, "\xc2\xb0", 2) == 0) {
            if (n + 3 >= ERR_UNIT_MAX)
                return 0;
            memcpy(out + n, "deg", 3);
            n += 3;
            p++;
            continue;
        }
        if (n + 1 >= ERR_UNIT_MAX)
            return 0;
        out[n++] = *p;
    }
    out[n] = '\0';
    return 1;
}

/* A number and a unit of @kind from error_units, converted to the canonical unit. */
static int get_err_quantity(struct parse_state *st, const struct key_def *k, const char *value,
                            enum err_kind kind, double *out)
{
    char unit[ERR_UNIT_MAX];
    char *end;
    double x;

    errno = 0;
    x = strtod(value, &end);
    if (end == value)
        return fail(st, "%s = '%.40s': no number", k->name, value);
    if (errno == ERANGE || !isfinite(x))
        return fail(st, "%s = '%.40s': the number is not finite or out of range", k->name, value);
    if (!normalise_err_unit(end, unit))
        return fail(st, "%s = '%.40s': unknown unit for %s", k->name, value,
                    err_kind_example[kind]);
    if (unit[0] == '\0')
        return fail(st, "%s = '%.40s': missing unit for %s", k->name, value,
                    err_kind_example[kind]);
    for (size_t i = 0; i < sizeof error_units / sizeof error_units[0]; i++)
        if (error_units[i].kind == kind && strcmp(error_units[i].spelling, unit) == 0) {
            *out = x * error_units[i].mul;
            return 0;
        }
    return fail(st, "%s = '%.40s': unknown unit for %s", k->name, value, err_kind_example[kind]);
}

/* ---- [scene] keys ------------------------------------------------------------------ */

static int sk_name(struct parse_state *st, const struct key_def *k, const char *value)
{
    size_t len = strlen(value);

    if (!valid_name(value, len))
        return fail(st, "%s = '%.40s': want 1..%d characters of A-Z a-z 0-9 _ . -", k->name, value,
                    SCENE_NAME_MAX - 1);
    memcpy(st->sc->name, value, len + 1);
    return 0;
}

/* rate and smpl_prd exclude each other; @other is the key that must be absent. */
static int check_one_rate(struct parse_state *st, const struct key_def *k, enum scene_key other)
{
    int line = st->scene_key_line[other];

    if (line == 0)
        return 0;
    return fail(st, "%s: rate and smpl_prd both given (the other at line %d); write only one",
                k->name, line);
}

static int sk_rate(struct parse_state *st, const struct key_def *k, const char *value)
{
    double hz;

    if (check_one_rate(st, k, SK_SMPL_PRD) || get_quantity(st, k, value, UNIT_FREQ, &hz))
        return -EINVAL;
    if (!(hz > 0.0 && hz <= MAX_RATE_HZ))
        return fail(st, "%s = '%.40s': want > 0 and <= %g Hz", k->name, value, MAX_RATE_HZ);
    st->sc->rate_hz = hz;
    st->sc->tau0_s = 1.0 / hz;
    st->sc->smpl_prd = 0;
    return 0;
}

/* SMPL_PRD: bit 7 time base t_B, bits 6:0 N_S; tau0 = t_B (N_S + 1). */
static int sk_smpl_prd(struct parse_state *st, const struct key_def *k, const char *value)
{
    unsigned long long v = 0;
    double tb;

    if (check_one_rate(st, k, SK_RATE) || get_uint(st, k, value, MAX_SMPL_PRD, &v))
        return -EINVAL;
    tb = (v & SMPL_PRD_TB_BIT) ? TB_SLOW_S : TB_FAST_S;
    st->sc->tau0_s = tb * (double)((v & SMPL_PRD_NS_MASK) + 1u);
    st->sc->rate_hz = 1.0 / st->sc->tau0_s;
    st->sc->smpl_prd = (unsigned)v;
    return 0;
}

static int sk_duration(struct parse_state *st, const struct key_def *k, const char *value)
{
    double s;

    if (get_quantity(st, k, value, UNIT_TIME, &s))
        return -EINVAL;
    if (!(s > 0.0))
        return fail(st, "%s = '%.40s': want a duration > 0", k->name, value);
    st->sc->duration_s = s;
    return 0;
}

static int sk_seed(struct parse_state *st, const struct key_def *k, const char *value)
{
    unsigned long long v = 0;

    if (get_uint(st, k, value, UINT64_MAX, &v))
        return -EINVAL;
    st->sc->seed = (uint64_t)v;
    return 0;
}

static int sk_end_id(struct parse_state *st, const struct key_def *k, const char *value)
{
    unsigned long long v = 0;

    if (get_uint(st, k, value, MAX_CAN_ID, &v))
        return -EINVAL;
    st->sc->end_id = (uint32_t)v;
    return 0;
}

static int sk_bitrate(struct parse_state *st, const struct key_def *k, const char *value)
{
    double bps;

    if (get_quantity(st, k, value, UNIT_BITRATE, &bps))
        return -EINVAL;
    if (!(bps >= MIN_BITRATE && bps <= MAX_BITRATE))
        return fail(st, "%s = '%.40s': want 10 kbit/s..1 Mbit/s (classical CAN)", k->name, value);
    st->sc->bitrate_bps = bps;
    return 0;
}

/* The host read rate; checked against the internal rate in check_read_rate(). */
static int sk_read_rate(struct parse_state *st, const struct key_def *k, const char *value)
{
    double hz;

    if (get_quantity(st, k, value, UNIT_FREQ, &hz))
        return -EINVAL;
    if (!(hz > 0.0 && hz <= MAX_RATE_HZ))
        return fail(st, "%s = '%.40s': want > 0 and <= %g Hz", k->name, value, MAX_RATE_HZ);
    st->sc->read_rate_hz = hz;
    return 0;
}

/* ---- [gyro NAME] keys -------------------------------------------------------------- */

static int gk_can_id(struct parse_state *st, const struct key_def *k, const char *value)
{
    unsigned long long v = 0;

    if (get_uint(st, k, value, FRAME_EFF_MAX, &v)) /* 11-bit ones: check_ids() */
        return -EINVAL;
    st->g->can_id = (uint32_t)v;
    return 0;
}

static int gk_range(struct parse_state *st, const struct key_def *k, const char *value)
{
    static const unsigned codes[] = {FRAME_RANGE_80, FRAME_RANGE_160, FRAME_RANGE_320};
    double dps;

    if (get_quantity(st, k, value, UNIT_RATE, &dps))
        return -EINVAL;
    for (size_t i = 0; i < sizeof codes / sizeof codes[0]; i++) {
        double full = frame_range_dps(codes[i]);
        if (fabs(dps - full) <= 1e-9 * full) {
            st->g->range_code = codes[i];
            st->g->lsb_dps = frame_range_lsb(codes[i]);
            return 0;
        }
    }
    return fail(st, "%s = '%.40s': want 80, 160 or 320 deg/s", k->name, value);
}

static int gk_saturation(struct parse_state *st, const struct key_def *k, const char *value)
{
    double lsb;

    if (get_quantity(st, k, value, UNIT_COUNT_LSB, &lsb))
        return -EINVAL;
    if (!(lsb >= 1.0 && lsb <= MAX_SAT_COUNTS && lsb == floor(lsb)))
        return fail(st, "%s = '%.40s': want an integer 1..%d LSB", k->name, value, MAX_SAT_COUNTS);
    st->g->sat_counts = (int)lsb;
    return 0;
}

static int gk_filter(struct parse_state *st, const struct key_def *k, const char *value)
{
    unsigned long long v = 0;

    if (get_uint(st, k, value, MAX_FILTER_M, &v))
        return -EINVAL;
    st->g->filter_m = (unsigned)v;
    return 0;
}

/* The TEMP_OUT range: 12-bit two's complement around FRAME_TEMP_ZERO_C. */
#define TEMP_OUT_LO_C (FRAME_TEMP_ZERO_C - 2048.0 * FRAME_TEMP_LSB_C)
#define TEMP_OUT_HI_C (FRAME_TEMP_ZERO_C + 2047.0 * FRAME_TEMP_LSB_C)

/* The temperature must fit TEMP_OUT. */
static int gk_temperature(struct parse_state *st, const struct key_def *k, const char *value)
{
    const double lo = TEMP_OUT_LO_C;
    const double hi = TEMP_OUT_HI_C;
    double c;

    if (get_quantity(st, k, value, UNIT_TEMP, &c))
        return -EINVAL;
    if (!(c >= lo && c <= hi))
        return fail(st, "%s = '%.40s': want %.1f..%.1f degC (the TEMP_OUT range)", k->name, value,
                    lo, hi);
    st->g->temp_c = c;
    return 0;
}

/* alarm1/alarm2: a rate magnitude (ALM_MAG1/2 on the rate output), > 0. */
static int gk_alarm(struct parse_state *st, const struct key_def *k, const char *value)
{
    double dps;

    if (get_quantity(st, k, value, UNIT_RATE, &dps))
        return -EINVAL;
    if (!(dps > 0.0))
        return fail(st,
                    "%s = '%.40s': the alarm magnitude must be > 0 deg/s (leave it out for "
                    "no alarm)",
                    k->name, value);
    st->g->alarm_dps[k->arg] = dps;
    return 0;
}

static int gk_bias(struct parse_state *st, const struct key_def *k, const char *value)
{
    double dps;

    if (get_quantity(st, k, value, UNIT_RATE, &dps))
        return -EINVAL;
    st->g->has_bias = true;
    st->g->bias_dps = dps;
    return 0;
}

/*
 * Sane upper bounds of the coefficients, terms.h units: far beyond any MEMS gyro (the
 * ADIS16250's N is 0.056 deg/sqrt(s)), each below what turns a +-320 deg/s output into
 * pure saturation within one sample (N 10: 160 deg/s per sample at 256 SPS) or within a
 * second (K, R), B, G and V at the widest range. A larger value is a typo (1e300).
 */
static const double term_max[TERM_COUNT] = {
    [TERM_N] = 100.0, /* deg/sqrt(s): saturates any range at any rate */
    [TERM_K] = 100.0, /* deg/s/sqrt(s) */
    [TERM_B] = 320.0, /* deg/s */
    [TERM_R] = 100.0, /* deg/s^2 */
    [TERM_Q] = 100.0, /* deg */
    [TERM_G] = 320.0, /* deg/s (sigma) */
    [TERM_V] = 320.0, /* deg/s (peak amplitude) */
};

/* N, K, B, R, Q: a finite coefficient > 0 and <= term_max in the term's unit. */
static int gk_term(struct parse_state *st, const struct key_def *k, const char *value)
{
    static const enum unit_kind kinds[TERM_COUNT] = {
        [TERM_N] = UNIT_ARW,  [TERM_K] = UNIT_RRW,   [TERM_B] = UNIT_RATE,
        [TERM_R] = UNIT_RAMP, [TERM_Q] = UNIT_ANGLE,
    };
    double v;

    if (get_quantity(st, k, value, kinds[k->arg], &v))
        return -EINVAL;
    if (!(v > 0.0))
        return fail(st, "%s = '%.40s': a coefficient must be > 0 (leave the term out instead)",
                    k->name, value);
    if (!(v <= term_max[k->arg]))
        return fail(st, "%s = '%.40s': above the sane limit %g %s", k->name, value,
                    term_max[k->arg], term_unit((enum term)k->arg));
    st->g->coef[k->arg] = v;
    st->g->terms |= TERM_BIT(k->arg);
    return 0;
}

/* G and V: "QUANTITY QUANTITY"; the second starts at the first blank after the first
 * number that is followed by a digit, '.', '+' or '-'. 0, or -1 when there is no second. */
static int split_pair(const char *value, char *first, size_t size, const char **second)
{
    char *end;
    size_t len;

    (void)strtod(value, &end);
    if (end == value)
        return -1;
    for (const char *p = end; *p; p++) {
        if ((*p != ' ' && *p != '\t') || !strchr("0123456789.+-", p[1]))
            continue;
        len = (size_t)(p - value);
        if (len >= size)
            return -1;
        memcpy(first, value, len);
        first[len] = '\0';
        *second = p + 1;
        return 0;
    }
    return -1;
}

/* G = SIGMA deg/s TC s, V = AMPLITUDE deg/s FREQUENCY Hz: both > 0. The Nyquist limit of
 * V's frequency is checked after the last line (the rate may come later). */
static int gk_shaped(struct parse_state *st, const struct key_def *k, const char *value)
{
    const bool gm = k->arg == TERM_G;
    const char *example = gm ? "G = 0.005 deg/s 20 s (sigma, correlation time)"
                             : "V = 0.2 deg/s 12.5 Hz (peak amplitude, frequency)";
    const char *second = NULL, *why = "";
    char first[200];
    double c, p;

    if (split_pair(value, first, sizeof first, &second) != 0)
        return fail(st, "%s = '%.40s': want two quantities, e.g. %s", k->name, value, example);
    if (unit_parse(first, UNIT_RATE, &c, &why) != 0 ||
        unit_parse(second, gm ? UNIT_TIME : UNIT_FREQ, &p, &why) != 0)
        return fail(st, "%s = '%.40s': %s; write e.g. %s", k->name, value, why, example);
    if (!(c > 0.0) || !(p > 0.0))
        return fail(st, "%s = '%.40s': both must be > 0 (leave the term out instead)", k->name,
                    value);
    if (!(c <= term_max[k->arg]) || !(p <= 1e9))
        return fail(st, "%s = '%.40s': above the sane limits %g deg/s and 1e9 %s", k->name, value,
                    term_max[k->arg], gm ? "s" : "Hz");
    st->g->coef[k->arg] = c;
    st->g->terms |= TERM_BIT(k->arg);
    if (gm)
        st->g->shape.gm_tc_s = p;
    else
        st->g->shape.vib_hz = p;
    return 0;
}

/* The profile text verbatim (inih has trimmed it); parsed by the simulator. */
static int gk_profile(struct parse_state *st, const struct key_def *k, const char *value)
{
    size_t len = strlen(value);

    if (len >= SCENE_PROFILE_MAX)
        return fail(st, "%s = '%.40s...': %zu characters; at most %d", k->name, value, len,
                    SCENE_PROFILE_MAX - 1);
    memcpy(st->g->profile, value, len + 1);
    st->g->profile_line = st->lineno;
    return 0;
}

static int gk_b_generator(struct parse_state *st, const struct key_def *k, const char *value)
{
    if (strcmp(value, "gm") == 0)
        st->g->b_generator = SCENE_B_GM;
    else if (strcmp(value, "kasdin") == 0)
        st->g->b_generator = SCENE_B_KASDIN;
    else
        return fail(st, "%s = '%.40s': want gm or kasdin", k->name, value);
    return 0;
}

/* Temperature ramp, degC/s; whether it stays within TEMP_OUT is checked after the last line. */
static int gk_temp_slope(struct parse_state *st, const struct key_def *k, const char *value)
{
    return get_err_quantity(st, k, value, EK_TEMP_SLOPE, &st->g->temp_slope_c_per_s);
}

static int gk_tempco(struct parse_state *st, const struct key_def *k, const char *value)
{
    double c;

    if (get_err_quantity(st, k, value, EK_TEMPCO, &c))
        return -EINVAL;
    if (!(fabs(c) < TEMPCO_MAX))
        return fail(st, "%s = '%.40s': want |tempco| < %g deg/s/degC", k->name, value, TEMPCO_MAX);
    st->g->tempco_dps_per_c = c;
    return 0;
}

/* scale_error and asymmetry: a fraction in % or ppm, |x| < 50 %. */
static int gk_fraction(struct parse_state *st, const struct key_def *k, const char *value)
{
    double max = k->arg == GK_SCALE_ERROR ? SCALE_ERROR_MAX : ASYMMETRY_MAX;
    double x;

    if (get_err_quantity(st, k, value, EK_FRACTION, &x))
        return -EINVAL;
    if (!(fabs(x) < max))
        return fail(st, "%s = '%.40s': want |%s| < %g %%", k->name, value, k->name, 100.0 * max);
    if (k->arg == GK_SCALE_ERROR)
        st->g->scale_error = x;
    else
        st->g->asymmetry = x;
    return 0;
}

static int gk_nonlinearity(struct parse_state *st, const struct key_def *k, const char *value)
{
    double x;

    if (get_err_quantity(st, k, value, EK_FRACTION_FS, &x))
        return -EINVAL;
    if (!(x >= 0.0 && x <= NONLINEARITY_MAX))
        return fail(st, "%s = '%.40s': want 0..%g %%FS", k->name, value, 100.0 * NONLINEARITY_MAX);
    st->g->nonlinearity = x;
    return 0;
}

static int gk_gyro_scale(struct parse_state *st, const struct key_def *k, const char *value)
{
    unsigned long long v = 0;

    if (get_uint(st, k, value, GYRO_SCALE_MAX, &v))
        return -EINVAL;
    st->g->gyro_scale = (unsigned)v;
    return 0;
}

/* GYRO_OFF: a signed integer number of LSB. */
static int gk_gyro_off(struct parse_state *st, const struct key_def *k, const char *value)
{
    double lsb;

    if (get_quantity(st, k, value, UNIT_COUNT_LSB, &lsb))
        return -EINVAL;
    if (!(lsb >= GYRO_OFF_MIN && lsb <= GYRO_OFF_MAX && lsb == floor(lsb)))
        return fail(st, "%s = '%.40s': want an integer %d..%d LSB", k->name, value, GYRO_OFF_MIN,
                    GYRO_OFF_MAX);
    st->g->gyro_off = (int)lsb;
    return 0;
}

/* ---- output format keys ----------------------------------------------------------- */

#define J1939_SA_MAX   0xFDu /* 0xFE null address, 0xFF global: not a source */
#define J1939_PRIO_MAX 7u

static int gk_format(struct parse_state *st, const struct key_def *k, const char *value)
{
    if (strcmp(value, "raw") == 0)
        st->g->format = SCENE_FMT_RAW;
    else if (strcmp(value, "j1939") == 0)
        st->g->format = SCENE_FMT_J1939;
    else if (strcmp(value, "fd-batch") == 0)
        st->g->format = SCENE_FMT_FD_BATCH;
    else
        return fail(st, "%s = '%.40s': want raw, j1939 or fd-batch", k->name, value);
    return 0;
}

static int gk_j1939_axis(struct parse_state *st, const struct key_def *k, const char *value)
{
    static const char *const names[3] = {
        [J1939_PITCH] = "pitch", [J1939_ROLL] = "roll", [J1939_YAW] = "yaw"};
    for (unsigned a = 0; a < 3; a++)
        if (strcmp(value, names[a]) == 0) {
            st->g->j1939_axis = a;
            return 0;
        }
    return fail(st, "%s = '%.40s': want pitch, roll or yaw", k->name, value);
}

/* j1939_sa and j1939_priority: integers within their field. */
static int gk_j1939_uint(struct parse_state *st, const struct key_def *k, const char *value)
{
    unsigned long long v = 0;
    bool sa = k->arg == GK_J1939_SA;

    if (get_uint(st, k, value, sa ? J1939_SA_MAX : J1939_PRIO_MAX, &v))
        return -EINVAL;
    if (sa)
        st->g->j1939_sa = (unsigned)v;
    else
        st->g->j1939_priority = (unsigned)v;
    return 0;
}

static int gk_id_format(struct parse_state *st, const struct key_def *k, const char *value)
{
    if (strcmp(value, "standard") == 0)
        st->g->extended = false;
    else if (strcmp(value, "extended") == 0)
        st->g->extended = true;
    else
        return fail(st, "%s = '%.40s': want standard (11-bit) or extended (29-bit)", k->name,
                    value);
    return 0;
}

/* housekeeping: the housekeeping frame's rate (checked against read_rate at the end). */
static int gk_housekeeping(struct parse_state *st, const struct key_def *k, const char *value)
{
    double hz;

    if (get_quantity(st, k, value, UNIT_FREQ, &hz))
        return -EINVAL;
    if (!(hz > 0.0 && hz <= MAX_RATE_HZ))
        return fail(st, "%s = '%.40s': want > 0 and <= %g Hz", k->name, value, MAX_RATE_HZ);
    st->g->has_housekeeping = true;
    st->g->housekeeping_hz = hz;
    return 0;
}

static int gk_housekeeping_id(struct parse_state *st, const struct key_def *k, const char *value)
{
    unsigned long long v = 0;

    if (get_uint(st, k, value, FRAME_EFF_MAX, &v)) /* 11-bit ones: check_ids() */
        return -EINVAL;
    st->g->housekeeping_id = (uint32_t)v;
    return 0;
}

/* supply and aux_adc: a voltage the 12-bit register can hold (frame.h). */
static int gk_voltage(struct parse_state *st, const struct key_def *k, const char *value)
{
    bool supply = k->arg == GK_SUPPLY;
    double max = 4095.0 * (supply ? FRAME_SUPPLY_LSB_V : FRAME_AUX_LSB_V), v;

    if (get_err_quantity(st, k, value, EK_VOLTAGE, &v))
        return -EINVAL;
    if (!(v >= 0.0 && v <= max))
        return fail(st, "%s = '%.40s': want 0..%.4f V (%s, 12 bits)", k->name, value, max,
                    supply ? "SUPPLY_OUT" : "AUX_ADC");
    *(supply ? &st->g->supply_v : &st->g->aux_adc_v) = v;
    return 0;
}

/* fd_data_bitrate: the CAN FD data-phase bit rate (BRS), for the bus budget. */
static int sk_fd_data_bitrate(struct parse_state *st, const struct key_def *k, const char *value)
{
    double bps;

    if (get_quantity(st, k, value, UNIT_BITRATE, &bps))
        return -EINVAL;
    if (!(bps >= MIN_BITRATE && bps <= MAX_FD_DATA_BITRATE))
        return fail(st, "%s = '%.40s': want 10 kbit/s..%g Mbit/s", k->name, value,
                    MAX_FD_DATA_BITRATE / 1e6);
    st->sc->fd_data_bitrate_bps = bps;
    return 0;
}

/* batch: samples per CAN FD batch frame (frame.h). */
static int gk_batch(struct parse_state *st, const struct key_def *k, const char *value)
{
    unsigned long long v = 0;

    if (get_uint(st, k, value, FRAME_BATCH_MAX, &v))
        return -EINVAL;
    if (v == 0)
        return fail(st, "%s = '%.40s': want 1..%d samples per frame", k->name, value,
                    FRAME_BATCH_MAX);
    st->g->batch = (unsigned)v;
    return 0;
}

static const struct key_def scene_keys[SK_COUNT] = {
    [SK_NAME] = {"name", sk_name, 0},
    [SK_RATE] = {"rate", sk_rate, 0},
    [SK_SMPL_PRD] = {"smpl_prd", sk_smpl_prd, 0},
    [SK_DURATION] = {"duration", sk_duration, 0},
    [SK_SEED] = {"seed", sk_seed, 0},
    [SK_END_ID] = {"end_id", sk_end_id, 0},
    [SK_BITRATE] = {"bitrate", sk_bitrate, 0},
    [SK_READ_RATE] = {"read_rate", sk_read_rate, 0},
    [SK_FD_DATA_BITRATE] = {"fd_data_bitrate", sk_fd_data_bitrate, 0},
};

static const struct key_def gyro_keys[GK_COUNT] = {
    [GK_CAN_ID] = {"can_id", gk_can_id, 0},
    [GK_RANGE] = {"range", gk_range, 0},
    [GK_SATURATION] = {"saturation", gk_saturation, 0},
    [GK_FILTER] = {"filter", gk_filter, 0},
    [GK_TEMPERATURE] = {"temperature", gk_temperature, 0},
    [GK_BIAS] = {"bias", gk_bias, 0},
    [GK_N] = {"N", gk_term, TERM_N},
    [GK_K] = {"K", gk_term, TERM_K},
    [GK_B] = {"B", gk_term, TERM_B},
    [GK_R] = {"R", gk_term, TERM_R},
    [GK_Q] = {"Q", gk_term, TERM_Q},
    [GK_G] = {"G", gk_shaped, TERM_G},
    [GK_V] = {"V", gk_shaped, TERM_V},
    [GK_PROFILE] = {"profile", gk_profile, 0},
    [GK_B_GENERATOR] = {"b_generator", gk_b_generator, 0},
    [GK_TEMP_SLOPE] = {"temperature_slope", gk_temp_slope, 0},
    [GK_TEMPCO] = {"tempco", gk_tempco, 0},
    [GK_SCALE_ERROR] = {"scale_error", gk_fraction, GK_SCALE_ERROR},
    [GK_ASYMMETRY] = {"asymmetry", gk_fraction, GK_ASYMMETRY},
    [GK_NONLINEARITY] = {"nonlinearity", gk_nonlinearity, 0},
    [GK_GYRO_SCALE] = {"gyro_scale", gk_gyro_scale, 0},
    [GK_GYRO_OFF] = {"gyro_off", gk_gyro_off, 0},
    [GK_FORMAT] = {"format", gk_format, 0},
    [GK_J1939_AXIS] = {"j1939_axis", gk_j1939_axis, 0},
    [GK_J1939_SA] = {"j1939_sa", gk_j1939_uint, GK_J1939_SA},
    [GK_J1939_PRIORITY] = {"j1939_priority", gk_j1939_uint, GK_J1939_PRIORITY},
    [GK_ID_FORMAT] = {"id_format", gk_id_format, 0},
    [GK_HOUSEKEEPING] = {"housekeeping", gk_housekeeping, 0},
    [GK_HOUSEKEEPING_ID] = {"housekeeping_id", gk_housekeeping_id, 0},
    [GK_SUPPLY] = {"supply", gk_voltage, GK_SUPPLY},
    [GK_AUX_ADC] = {"aux_adc", gk_voltage, GK_AUX_ADC},
    [GK_ALARM1] = {"alarm1", gk_alarm, 0},
    [GK_ALARM2] = {"alarm2", gk_alarm, 1},
    [GK_BATCH] = {"batch", gk_batch, 0},
};

static const char scene_key_list[] =
    "name, rate, smpl_prd, duration, seed, end_id, bitrate, read_rate, fd_data_bitrate";
static const char gyro_key_list[] =
    "can_id, range, saturation, filter, temperature, bias, N, K, B, R, Q, G, V, profile, "
    "b_generator, temperature_slope, tempco, scale_error, asymmetry, nonlinearity, gyro_scale, "
    "gyro_off, format, j1939_axis, j1939_sa, j1939_priority, id_format, housekeeping, "
    "housekeeping_id, supply, aux_adc, batch, alarm1, alarm2";

/* ---- sections ---------------------------------------------------------------------- */

static int open_scene(struct parse_state *st)
{
    if (st->scene_line)
        return fail(st, "duplicated section [scene] (first at line %d)", st->scene_line);
    st->scene_line = st->lineno;
    st->sect = SECT_SCENE;
    st->g = NULL;
    st->key_line = st->scene_key_line;
    return 0;
}

static void gyro_defaults(struct scene_gyro *g, size_t index, int line)
{
    memset(g, 0, sizeof *g);
    g->can_id = FRAME_DEFAULT_BASE_ID + (uint32_t)index;
    g->range_code = FRAME_RANGE_320;
    g->lsb_dps = frame_range_lsb(FRAME_RANGE_320);
    g->sat_counts = DEFAULT_SAT_COUNTS;
    g->temp_c = DEFAULT_TEMP_C;
    g->gyro_scale = GYRO_SCALE_DEFAULT;
    g->j1939_sa = J1939_DEFAULT_SA;
    g->j1939_priority = J1939_ARI_PRIORITY;
    g->supply_v = FRAME_SUPPLY_NOMINAL_V;
    g->batch = SCENE_DEFAULT_BATCH;
    g->line = line;
}

static int open_gyro(struct parse_state *st, const char *name, size_t len)
{
    struct scene *sc = st->sc;

    if (!valid_name(name, len))
        return fail(st, "[gyro %.*s]: a gyro name is 1..%d characters of A-Z a-z 0-9 _ . -",
                    (int)len, name, SCENE_NAME_MAX - 1);
    for (size_t i = 0; i < sc->ngyros; i++)
        if (strlen(sc->gyro[i].name) == len && memcmp(sc->gyro[i].name, name, len) == 0)
            return fail(st, "duplicated section [gyro %.*s] (first at line %d)", (int)len, name,
                        sc->gyro[i].line);
    if (sc->ngyros == SCENE_MAX_GYROS)
        return fail(st, "[gyro %.*s]: too many gyros (at most %d)", (int)len, name,
                    SCENE_MAX_GYROS);
    st->g = &sc->gyro[sc->ngyros];
    gyro_defaults(st->g, sc->ngyros, st->lineno);
    memcpy(st->g->name, name, len);
    st->g->name[len] = '\0';
    st->key_line = st->gyro_key_line[sc->ngyros];
    sc->ngyros++;
    st->sect = SECT_GYRO;
    return 0;
}

static void trim(const char **s, size_t *len)
{
    while (*len > 0 && (**s == ' ' || **s == '\t')) {
        (*s)++;
        (*len)--;
    }
    while (*len > 0 && ((*s)[*len - 1] == ' ' || (*s)[*len - 1] == '\t'))
        (*len)--;
}

/* A "[...]" line of @len bytes (trailing blanks already cut). */
static int open_section(struct parse_state *st, const char *line, size_t len)
{
    const char *close = memchr(line, ']', len);
    const char *text = line + 1;
    const char *after;
    size_t tlen;

    if (!close)
        return fail(st, "'%.40s': section header without ']'", line);
    after = close + 1 + strspn(close + 1, " \t");
    if (after < line + len && *after != ';' && *after != '#')
        return fail(st, "'%.40s': unexpected text after ']'", line);
    tlen = (size_t)(close - text);
    if (tlen > SECTION_TEXT_MAX)
        return fail(st, "'%.40s...': section name too long", line);
    memcpy(st->sect_text, text, tlen);
    st->sect_text[tlen] = '\0';
    trim(&text, &tlen);
    if (tlen == 5 && memcmp(text, "scene", 5) == 0)
        return open_scene(st);
    if (tlen > 5 && memcmp(text, "gyro", 4) == 0 && (text[4] == ' ' || text[4] == '\t')) {
        const char *name = text + 4;
        size_t nlen = tlen - 4;
        trim(&name, &nlen);
        return open_gyro(st, name, nlen);
    }
    return fail(st, "unknown section [%.*s] (want [scene] or [gyro NAME])", (int)tlen, text);
}

/* ---- the reader and the inih handler ----------------------------------------------- */

/* Blank, comment, "[section]" or "key = value"; opens sections. */
static int check_line(struct parse_state *st, const char *line)
{
    size_t len = strlen(line);

    while (len > 0 && (line[len - 1] == ' ' || line[len - 1] == '\t' || line[len - 1] == '\r' ||
                       line[len - 1] == '\n'))
        len--;
    if (len == 0 || line[0] == ';' || line[0] == '#')
        return 0;
    if (line[0] == '[')
        return open_section(st, line, len);
    if (strcspn(line, "=:") >= len)
        return fail(st, "'%.*s': expected 'key = value' or '[section]'", len > 40 ? 40 : (int)len,
                    line);
    return 0;
}

/* inih's fgets-style reader over st->pos: one whole line per call, leading blanks cut. */
static char *read_line(char *str, int num, void *stream)
{
    struct parse_state *st = stream;
    const char *p = st->pos;
    const char *nl;
    size_t len;

    if (st->failed || *p == '\0')
        return NULL;
    nl = strchr(p, '\n');
    len = nl ? (size_t)(nl - p) + 1 : strlen(p);
    st->pos = p + len;
    st->lineno++;
    if (st->lineno == 1 && strncmp(p, "\xef\xbb\xbf", 3) == 0) {
        p += 3;
        len -= 3;
    }
    for (; len > 0 && (*p == ' ' || *p == '\t'); len--)
        p++;
    if (num < 3 || len >= (size_t)num) {
        fail(st, "line too long (at most %d characters)", num - 2);
        return NULL;
    }
    memcpy(str, p, len);
    str[len] = '\0';
    return check_line(st, str) ? NULL : str;
}

static int find_key(const struct key_def *keys, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(keys[i].name, name) == 0)
            return (int)i;
    return -1;
}

static int handle_key(void *user, const char *section, const char *name, const char *value)
{
    struct parse_state *st = user;
    int scene = st->sect == SECT_SCENE;
    const struct key_def *keys = scene ? scene_keys : gyro_keys;
    int i;

    if (st->failed)
        return 0;
    if (st->sect == SECT_NONE)
        return !fail(st, "key '%s' outside any section (write [scene] or [gyro NAME] first)", name);
    if (strcmp(section, st->sect_text) != 0)
        return !fail(st, "key '%s': section header [%s] not understood", name, section);
    i = find_key(keys, scene ? (size_t)SK_COUNT : (size_t)GK_COUNT, name);
    if (i < 0)
        return !fail(st, "unknown key '%s' in [%s] (known: %s)", name, st->sect_text,
                     scene ? scene_key_list : gyro_key_list);
    if (st->key_line[i])
        return !fail(st, "%s: duplicated key (first at line %d)", name, st->key_line[i]);
    st->key_line[i] = st->lineno;
    return keys[i].fn(st, &keys[i], value) == 0;
}

/* ---- checks after the last line ---------------------------------------------------- */

static int check_timing(struct parse_state *st)
{
    struct scene *sc = st->sc;
    double n;

    if (!st->scene_line)
        return fail_at(st, 0, "no [scene] section");
    if (!st->scene_key_line[SK_RATE] && !st->scene_key_line[SK_SMPL_PRD])
        return fail_at(st, st->scene_line, "[scene]: rate or smpl_prd required");
    if (!st->scene_key_line[SK_DURATION])
        return fail_at(st, st->scene_line, "[scene]: duration required");
    n = floor(sc->duration_s / sc->tau0_s + 0.5);
    if (!(n >= MIN_SAMPLES && n <= MAX_SAMPLES))
        return fail_at(st, st->scene_key_line[SK_DURATION],
                       "duration: %g s at %g Hz gives %.4g samples; want %.0f..%.0f",
                       sc->duration_s, sc->rate_hz, n, MIN_SAMPLES, MAX_SAMPLES);
    sc->samples = (uint64_t)n;
    return 0;
}

/*
 * The host reads (readout.h): read_rate defaults to the internal rate; r = rate / read_rate
 * at most READOUT_MAX_RATIO, so that one read's sequence advance (floor(r) or ceil(r))
 * stays below 256 and a wrap is never mistaken for a normal read; reads within MAX_SAMPLES.
 */
static int check_read_rate(struct parse_state *st)
{
    struct scene *sc = st->sc;
    int line = st->scene_key_line[SK_READ_RATE];
    double r;

    if (!line)
        sc->read_rate_hz = sc->rate_hz;
    r = sc->rate_hz / sc->read_rate_hz;
    if (!(r <= READOUT_MAX_RATIO))
        return fail_at(st, line,
                       "read_rate: %g Hz reads the %g Hz device every %.4g samples; want at most "
                       "%g (the 8-bit sequence counter must not wrap within one read), i.e. "
                       "read_rate >= %g Hz",
                       sc->read_rate_hz, sc->rate_hz, r, READOUT_MAX_RATIO,
                       sc->rate_hz / READOUT_MAX_RATIO);
    sc->read_tau_s = 1.0 / sc->read_rate_hz;
    if (!((double)sc->samples / r <= MAX_SAMPLES))
        return fail_at(st, line, "read_rate: %g Hz gives %.4g reads; want at most %.0f",
                       sc->read_rate_hz, (double)sc->samples / r, MAX_SAMPLES);
    sc->reads = readout_reads(sc->rate_hz, sc->read_rate_hz, sc->samples);
    return 0;
}

/* A temperature ramp must stay within TEMP_OUT up to the last sample (as sim/adis.c does it). */
static int check_temp_ramps(struct parse_state *st)
{
    const struct scene *sc = st->sc;

    for (size_t i = 0; i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];
        double t_end = (double)(sc->samples - 1) * sc->tau0_s;
        double temp_end = g->temp_c + g->temp_slope_c_per_s * t_end;

        if (g->temp_slope_c_per_s == 0.0)
            continue;
        if (!(temp_end >= TEMP_OUT_LO_C && temp_end <= TEMP_OUT_HI_C))
            return fail_at(st, st->gyro_key_line[i][GK_TEMP_SLOPE],
                           "temperature_slope: [gyro %s] reaches %.1f degC at the last sample "
                           "(t = %g s); want %.1f..%.1f degC (the TEMP_OUT range)",
                           g->name, temp_end, t_end, TEMP_OUT_LO_C, TEMP_OUT_HI_C);
    }
    return 0;
}

/* V's frequency below Nyquist: a sampled sinusoid above it is its alias (model.h). */
static int check_vibration(struct parse_state *st)
{
    const struct scene *sc = st->sc;

    for (size_t i = 0; i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];

        /* the record's rate: the reads when the host reads slower than the device */
        double f = sc->read_rate_hz < sc->rate_hz ? sc->read_rate_hz : sc->rate_hz;
        if ((g->terms & TERM_BIT(TERM_V)) && !(g->shape.vib_hz < 0.5 * f))
            return fail_at(st, st->gyro_key_line[i][GK_V],
                           "V: %g Hz of [gyro %s] is not below the Nyquist frequency %g Hz (%s "
                           "%g Hz): it would alias",
                           g->shape.vib_hz, g->name, 0.5 * f,
                           f < sc->rate_hz ? "read_rate" : "rate", f);
    }
    return 0;
}

/* Every id a scene sends, with what sends it (for messages). */
struct wire_id {
    uint32_t id; /* FRAME_ID_EXT | 29-bit id, or an 11-bit id */
    const char *what;
    const char *gyro; /* NULL: the scene's end_id */
    int line;
};

static int fail_id_range(struct parse_state *st, int line, const char *key,
                         const struct scene_gyro *g, uint32_t id)
{
    return fail_at(st, line,
                   "%s: 0x%X of [gyro %s] does not fit 11 bits (<= 0x7FF); write "
                   "id_format = extended for a 29-bit id",
                   key, (unsigned)id, g->name);
}

/* A gyro's raw and housekeeping ids into @w (*@n of them), checked for their id format. */
static int gyro_wire_ids(struct parse_state *st, size_t i, struct wire_id *w, size_t *n)
{
    const struct scene_gyro *g = &st->sc->gyro[i];
    const int *kl = st->gyro_key_line[i];
    int line = kl[GK_CAN_ID] ? kl[GK_CAN_ID] : g->line;
    int hline = kl[GK_HOUSEKEEPING_ID] ? kl[GK_HOUSEKEEPING_ID] : line;

    if (!g->extended && g->can_id > MAX_CAN_ID)
        return fail_id_range(st, line, "can_id", g, g->can_id);
    w[(*n)++] = (struct wire_id){scene_gyro_id(g), "can_id", g->name, line};
    if (!g->has_housekeeping)
        return 0;
    if (!g->extended && g->housekeeping_id > MAX_CAN_ID)
        return fail_id_range(st, hline, "housekeeping_id", g, g->housekeeping_id);
    w[(*n)++] = (struct wire_id){scene_gyro_housekeeping_id(g), "housekeeping_id", g->name, hline};
    return 0;
}

/* No two frames of the scene on one id: raw, housekeeping, end-of-run and ARI ids. */
static int check_ids(struct parse_state *st)
{
    const struct scene *sc = st->sc;
    struct wire_id w[2 * SCENE_MAX_GYROS + 1];
    size_t n = 0;

    if (sc->ngyros == 0)
        return fail_at(st, 0, "no [gyro NAME] section");
    w[n++] = (struct wire_id){sc->end_id, "end_id", NULL, st->scene_key_line[SK_END_ID]};
    for (size_t i = 0; i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];
        if (g->format != SCENE_FMT_J1939 && gyro_wire_ids(st, i, w, &n))
            return -EINVAL;
    }
    for (size_t a = 1; a < n; a++)
        for (size_t b = 0; b < a; b++) {
            if (w[a].id != w[b].id)
                continue;
            if (!w[b].gyro)
                return fail_at(st, w[a].line, "%s: 0x%03X of [gyro %s] equals end_id", w[a].what,
                               (unsigned)w[a].id, w[a].gyro);
            return fail_at(
                st, w[a].line, "%s: 0x%03X of [gyro %s] is already used by [gyro %s] (its %s)",
                w[a].what, (unsigned)(w[a].id & ~FRAME_ID_EXT), w[a].gyro, w[b].gyro, w[b].what);
        }
    for (size_t a = 1; a < n; a++)
        for (size_t i = 0; i < sc->ngyros; i++) {
            const struct scene_gyro *g = &sc->gyro[i];
            if (g->format == SCENE_FMT_J1939 && scene_gyro_id(g) == w[a].id)
                return fail_at(st, w[a].line,
                               "%s: 0x%08X of [gyro %s] is the J1939 ARI id of [gyro %s]",
                               w[a].what, (unsigned)(w[a].id & ~FRAME_ID_EXT), w[a].gyro, g->name);
        }
    return 0;
}

/* The j1939_* keys of gyro @i given without format = j1939: the line of the first, or 0. */
static int stray_j1939_key(const struct parse_state *st, size_t i)
{
    static const enum gyro_key keys[] = {GK_J1939_AXIS, GK_J1939_SA, GK_J1939_PRIORITY};
    for (size_t j = 0; j < sizeof keys / sizeof keys[0]; j++)
        if (st->gyro_key_line[i][keys[j]])
            return st->gyro_key_line[i][keys[j]];
    return 0;
}

/* A raw gyro's housekeeping keys: the id only with a rate, the rate at most read_rate. */
static int check_housekeeping(struct parse_state *st, size_t i)
{
    const struct scene_gyro *g = &st->sc->gyro[i];
    const int *kl = st->gyro_key_line[i];

    if (kl[GK_BATCH] && g->format != SCENE_FMT_FD_BATCH)
        return fail_at(st, kl[GK_BATCH], "batch: [gyro %s] needs format = fd-batch", g->name);
    if (g->format == SCENE_FMT_FD_BATCH && kl[GK_HOUSEKEEPING])
        return fail_at(st, kl[GK_HOUSEKEEPING],
                       "housekeeping: [gyro %s] has format = fd-batch (raw format only)", g->name);
    if (g->format == SCENE_FMT_FD_BATCH && st->sc->read_rate_hz != st->sc->rate_hz)
        return fail_at(st, st->scene_key_line[SK_READ_RATE],
                       "read_rate: [gyro %s] has format = fd-batch, whose frames carry every "
                       "internal sample: leave read_rate out",
                       g->name);
    if (kl[GK_HOUSEKEEPING_ID] && !g->has_housekeeping)
        return fail_at(st, kl[GK_HOUSEKEEPING_ID],
                       "housekeeping_id: [gyro %s] has no housekeeping rate (housekeeping = 1 Hz)",
                       g->name);
    if (g->has_housekeeping && g->housekeeping_hz > st->sc->read_rate_hz)
        return fail_at(st, kl[GK_HOUSEKEEPING],
                       "housekeeping: %g Hz for [gyro %s] is above the read rate %g Hz (one "
                       "housekeeping frame per read at most)",
                       g->housekeeping_hz, g->name, st->sc->read_rate_hz);
    return 0;
}

/* format = j1939: an axis, no can_id, one gyro per SA and axis, one priority per SA. */
static int check_formats(struct parse_state *st)
{
    const struct scene *sc = st->sc;

    for (size_t i = 0; i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];
        const int *kl = st->gyro_key_line[i];
        int stray = stray_j1939_key(st, i);
        if (g->format != SCENE_FMT_J1939) {
            if (stray)
                return fail_at(st, stray, "[gyro %s]: j1939_* keys need format = j1939", g->name);
            if (check_housekeeping(st, i))
                return -EINVAL;
            continue;
        }
        for (int k = GK_ID_FORMAT; k <= GK_BATCH; k++)
            if (kl[k] && k != GK_SUPPLY && k != GK_AUX_ADC) /* those set STATUS: FOM */
                return fail_at(st, kl[k], "%s: [gyro %s] has format = j1939 (raw format only)",
                               gyro_keys[k].name, g->name);
        if (kl[GK_CAN_ID])
            return fail_at(st, kl[GK_CAN_ID],
                           "can_id: [gyro %s] has format = j1939, whose id is j1939_priority << 26 "
                           "| 61482 << 8 | j1939_sa; leave can_id out",
                           g->name);
        if (!kl[GK_J1939_AXIS])
            return fail_at(st, kl[GK_FORMAT],
                           "[gyro %s]: format = j1939 needs j1939_axis "
                           "(pitch, roll or yaw)",
                           g->name);
        for (size_t j = 0; j < i; j++) {
            const struct scene_gyro *o = &sc->gyro[j];
            if (o->format != SCENE_FMT_J1939 || o->j1939_sa != g->j1939_sa)
                continue;
            if (o->j1939_axis == g->j1939_axis)
                return fail_at(st, kl[GK_J1939_AXIS],
                               "j1939_axis: [gyro %s] and [gyro %s] both send this axis from "
                               "j1939_sa 0x%02X",
                               g->name, o->name, g->j1939_sa);
            if (o->j1939_priority != g->j1939_priority)
                return fail_at(st, kl[GK_J1939_PRIORITY] ? kl[GK_J1939_PRIORITY] : g->line,
                               "j1939_priority: %u for [gyro %s] but %u for [gyro %s], which "
                               "shares its ARI message (j1939_sa 0x%02X)",
                               g->j1939_priority, g->name, o->j1939_priority, o->name, g->j1939_sa);
        }
    }
    return 0;
}

size_t scene_ari_messages(const struct scene *sc, struct scene_ari *msg)
{
    size_t n = 0;

    for (size_t i = 0; sc && msg && i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];
        size_t k = 0;
        if (g->format != SCENE_FMT_J1939)
            continue;
        while (k < n && msg[k].sa != g->j1939_sa)
            k++;
        if (k == n) {
            msg[n] = (struct scene_ari){
                .sa = g->j1939_sa, .priority = g->j1939_priority, .gyro = {-1, -1, -1}};
            n++;
        }
        msg[k].gyro[g->j1939_axis] = (int)i;
    }
    return n;
}

/* ---- entry points ------------------------------------------------------------------ */

/* Default scene name: @origin's base name without ".ini". */
static void default_name(char *name, const char *origin)
{
    const char *base = strrchr(origin, '/');
    size_t len;

    base = base ? base + 1 : origin;
    len = strlen(base);
    if (len > 4 && strcmp(base + len - 4, ".ini") == 0)
        len -= 4;
    if (len >= SCENE_NAME_MAX)
        len = SCENE_NAME_MAX - 1;
    memcpy(name, base, len);
    name[len] = '\0';
}

static void state_init(struct parse_state *st, struct scene *sc, const char *text,
                       const char *origin)
{
    memset(st, 0, sizeof *st);
    st->sc = sc;
    st->origin = origin;
    st->pos = text;
    memset(sc, 0, sizeof *sc);
    default_name(sc->name, origin);
    sc->seed = DEFAULT_SEED;
    sc->end_id = FRAME_DEFAULT_END_ID;
    sc->bitrate_bps = DEFAULT_BITRATE;
    sc->fd_data_bitrate_bps = DEFAULT_FD_DATA_BITRATE;
}

int scene_parse(const char *text, const char *origin, struct scene *sc, char *err, size_t errsz)
{
    struct parse_state st;
    int ret;

    if (!origin)
        origin = "scene";
    if (!text || !sc) {
        copy_err(err, errsz, "scene_parse: no text or no scene");
        return -EINVAL;
    }
    state_init(&st, sc, text, origin);
    ret = ini_parse_stream(read_line, &st, handle_key, &st);
    if (ret == -2) {
        copy_err(err, errsz, "out of memory");
        return -ENOMEM;
    }
    if (ret > 0 && (!st.failed || ret < st.err_line)) {
        st.failed = 0;
        fail_at(&st, ret, "syntax error: expected 'key = value' or '[section]'");
    }
    if (!st.failed && check_timing(&st) == 0 && check_read_rate(&st) == 0 &&
        check_formats(&st) == 0 && check_ids(&st) == 0 && check_temp_ramps(&st) == 0)
        check_vibration(&st);
    if (st.failed) {
        copy_err(err, errsz, st.msg);
        return -EINVAL;
    }
    copy_err(err, errsz, "");
    return 0;
}

/* Read at most SCENE_FILE_MAX bytes of @path into a NUL-terminated malloc'ed buffer. */
static int read_file(const char *path, char **out, char *err, size_t errsz)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    size_t n;
    int rc = 0;

    if (!f) {
        rc = errno ? -errno : -EIO;
        snprintf(err, errsz, "%s: cannot open: %s", path, strerror(-rc));
        return rc;
    }
    buf = malloc((size_t)SCENE_FILE_MAX + 2);
    if (!buf) {
        fclose(f);
        snprintf(err, errsz, "%s: out of memory", path);
        return -ENOMEM;
    }
    errno = 0;
    n = fread(buf, 1, (size_t)SCENE_FILE_MAX + 1, f);
    if (ferror(f)) {
        rc = errno ? -errno : -EIO;
        snprintf(err, errsz, "%s: cannot read: %s", path, strerror(-rc));
    } else if (n > (size_t)SCENE_FILE_MAX) {
        rc = -EFBIG;
        snprintf(err, errsz, "%s: larger than %ld bytes; not a scene", path, SCENE_FILE_MAX);
    }
    fclose(f);
    if (rc) {
        free(buf);
        return rc;
    }
    buf[n] = '\0';
    *out = buf;
    return (int)n;
}

/* Where the scene came from, and the directory relative paths in it refer to. */
static void scene_set_origin(struct scene *sc, const char *path)
{
    const char *slash = strrchr(path, '/');
    snprintf(sc->origin, sizeof sc->origin, "%s", path);
    if (!slash)
        snprintf(sc->base_dir, sizeof sc->base_dir, ".");
    else if (slash == path)
        snprintf(sc->base_dir, sizeof sc->base_dir, "/");
    else
        snprintf(sc->base_dir, sizeof sc->base_dir, "%.*s", (int)(slash - path), path);
}

int scene_load(const char *path, struct scene *sc, char *err, size_t errsz)
{
    char msg[SCENE_ERR_MAX];
    char *buf = NULL;
    const char *nul;
    int n, rc;

    if (!path) {
        copy_err(err, errsz, "scene_load: no path");
        return -EINVAL;
    }
    n = read_file(path, &buf, msg, sizeof msg);
    if (n < 0) {
        copy_err(err, errsz, msg);
        return n;
    }
    nul = memchr(buf, '\0', (size_t)n);
    if (nul) {
        int line = 1;
        for (const char *p = buf; p < nul; p++)
            line += *p == '\n';
        snprintf(msg, sizeof msg, "%s:%d: NUL byte; not a text file", path, line);
        copy_err(err, errsz, msg);
        free(buf);
        return -EINVAL;
    }
    rc = scene_parse(buf, path, sc, err, errsz);
    free(buf);
    if (rc == 0)
        scene_set_origin(sc, path);
    return rc;
}

bool scene_decimates(const struct scene *sc)
{
    return sc->read_rate_hz > 0.0 && sc->read_rate_hz < sc->rate_hz;
}

double scene_record_tau0(const struct scene *sc)
{
    return scene_decimates(sc) ? sc->read_tau_s : sc->tau0_s;
}

uint64_t scene_record_len(const struct scene *sc)
{
    return scene_decimates(sc) ? sc->reads : sc->samples;
}

uint32_t scene_gyro_id(const struct scene_gyro *g)
{
    if (g->format == SCENE_FMT_J1939)
        return FRAME_ID_EXT | j1939_id(g->j1939_priority, J1939_PGN_ARI, g->j1939_sa);
    return g->extended ? FRAME_ID_EXT | g->can_id : g->can_id;
}

uint64_t scene_housekeeping_period(const struct scene *sc, const struct scene_gyro *g)
{
    double read_hz = sc->read_rate_hz > 0.0 ? sc->read_rate_hz : sc->rate_hz;
    double p;

    if (!g->has_housekeeping || !(g->housekeeping_hz > 0.0))
        return 0;
    p = floor(read_hz / g->housekeeping_hz + 0.5);
    return p < 1.0 ? 1 : (uint64_t)p;
}

uint32_t scene_gyro_housekeeping_id(const struct scene_gyro *g)
{
    uint32_t id = g->housekeeping_id ? g->housekeeping_id : g->can_id + SCENE_HOUSEKEEPING_OFFSET;

    return g->extended ? FRAME_ID_EXT | id : id;
}

const struct scene_gyro *scene_find_gyro(const struct scene *sc, uint32_t can_id)
{
    for (size_t i = 0; sc && i < sc->ngyros; i++)
        if (sc->gyro[i].format != SCENE_FMT_J1939 && scene_gyro_id(&sc->gyro[i]) == can_id)
            return &sc->gyro[i];
    return NULL;
}

const struct scene_gyro *scene_find_gyro_name(const struct scene *sc, const char *name)
{
    for (size_t i = 0; sc && name && i < sc->ngyros; i++)
        if (strcmp(sc->gyro[i].name, name) == 0)
            return &sc->gyro[i];
    return NULL;
}

/*
 * scene_keys.c - the scene's keys (see scene.h): one table row per key, and one parser
 * per kind of value.
 *
 * A row names the key, the kind of its value (an unsigned integer, a quantity with a
 * units.c unit, a device quantity with a unit of error_units below, one of a list of
 * words, a noise coefficient, a pair of quantities), its bounds, the message when a bound
 * fails, and where the value goes: a field of struct scene ([scene] keys) or of struct
 * scene_gyro ([gyro NAME] keys), by type and offsetof. Only the keys that set more than
 * one field, or depend on another key, have a handler of their own (name, rate,
 * smpl_prd, range, profile).
 *
 * The device keys (temperature_slope, tempco, scale_error, asymmetry, nonlinearity,
 * supply, aux_adc) have units of kinds that units.c does not know; error_units reads
 * them, with units.c's number rules (strtod, finite) and its normalisation of blanks and
 * "°". Their limits are the device's own, from core/adis_limits.h.
 */
#include "core/scene_int.h"

#include "core/adis_limits.h"
#include "core/frame.h"
#include "core/j1939.h"
#include "core/units.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MIN_BITRATE         10e3
#define MAX_BITRATE         1e6
#define MAX_FD_DATA_BITRATE 8e6
#define J1939_SA_MAX        0xFDu /* 0xFE null address, 0xFF global: not a source */
#define J1939_PRIO_MAX      7u
#define SHAPE_PARAM_MAX     1e9 /* G's Tc (s) and V's frequency (Hz) at most */
#define ERR_UNIT_MAX        24  /* longest normalised unit text read by error_units */

/* How a key's value is read. */
enum key_kind {
    KK_UINT,     /* an unsigned integer 0..umax, decimal or 0x hex (bounds: a minimum) */
    KK_QUANTITY, /* a number with a units.c unit of kind `unit` */
    KK_DEVICE,   /* a number with an error_units unit of kind `unit` */
    KK_WORD,     /* one of `words`; the value is its index */
    KK_TERM,     /* noise coefficient `arg` (N, K, B, R, Q): > 0, at most term_max */
    KK_PAIR,     /* G or V (`arg`): two quantities */
    KK_CUSTOM,   /* the row's handler reads it (with the row's unit and bounds) */
};

/* The type of the field a value goes to. */
enum field_type { FT_NONE, FT_DOUBLE, FT_INT, FT_UNSIGNED, FT_U32, FT_U64, FT_BOOL, FT_ENUM };

/* Bounds: lo <= x <= hi, with these changes. */
enum bound_flag {
    KB_LO_OPEN = 1u, /* lo < x */
    KB_HI_OPEN = 2u, /* x < hi */
    KB_ABS = 4u,     /* the bounds hold |x| */
    KB_INTEGER = 8u, /* x an integer too */
};

/* The message of a failed bound (fail_bound() has their texts); W_NONE: no bounds. */
enum want {
    W_NONE,
    W_RATE,        /* > 0 and <= hi Hz */
    W_DURATION,    /* a duration > 0 */
    W_BITRATE,     /* lo..hi bit/s, then `text` */
    W_TEMP,        /* the TEMP_OUT range */
    W_ALARM,       /* an alarm magnitude > 0 */
    W_INT_LSB,     /* an integer lo..hi LSB */
    W_ABS,         /* |x| < hi, shown times `show`, in `text` */
    W_FRACTION_FS, /* 0..hi, shown in %FS */
    W_VOLTAGE,     /* 0..hi V of register `text` */
    W_BATCH,       /* 1..FRAME_BATCH_MAX samples */
};

/* Units of the device keys (kinds units.c lacks): canonical = value * mul. */
enum dev_kind { DK_TEMP_SLOPE, DK_TEMPCO, DK_FRACTION, DK_FRACTION_FS, DK_VOLTAGE };

struct key_def;
typedef int (*key_fn)(struct parse_state *st, const struct key_def *k, const char *value);

/* One key. */
struct key_def {
    const char *name;
    enum key_kind kind;
    int unit;                 /* KK_QUANTITY, KK_TERM: enum unit_kind; KK_DEVICE: dev_kind */
    int arg;                  /* KK_TERM, KK_PAIR: the term */
    enum want want;           /* the bounds' message; W_NONE: no bounds */
    double lo, hi;            /* the bounds */
    unsigned flags;           /* enum bound_flag */
    double show;              /* W_ABS: the factor hi is shown with */
    const char *text;         /* KK_WORD: what is wanted; W_BITRATE, W_ABS, W_VOLTAGE: above */
    unsigned long long umax;  /* KK_UINT, smpl_prd: the largest value */
    const char *const *words; /* KK_WORD: the words, NULL-terminated; index = value */
    enum field_type type;     /* the field's type */
    size_t off;               /* its offset in struct scene or struct scene_gyro */
    size_t has_off;           /* offset of a bool set with the value; 0: none */
    key_fn fn;                /* KK_CUSTOM: the handler */
};

/* ---- value parsers ----------------------------------------------------------------- */

static bool is_name_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
}

bool scene_valid_name(const char *s, size_t len)
{
    if (len == 0 || len >= SCENE_NAME_MAX)
        return false;
    for (size_t i = 0; i < len; i++)
        if (!is_name_char(s[i]))
            return false;
    return true;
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

static const struct err_unit {
    enum dev_kind kind;
    const char *spelling; /* normalised: no blanks, "°" as "deg" */
    double mul;
} error_units[] = {
    {DK_TEMP_SLOPE, "degC/s", 1.0},
    {DK_TEMP_SLOPE, "degC/min", 1.0 / 60.0},
    {DK_TEMP_SLOPE, "degC/h", 1.0 / 3600.0},
    {DK_TEMPCO, "deg/s/degC", 1.0},
    {DK_TEMPCO, "dps/degC", 1.0},
    {DK_TEMPCO, "deg/h/degC", 1.0 / 3600.0},
    {DK_FRACTION, "%", 1e-2},
    {DK_FRACTION, "ppm", 1e-6},
    {DK_FRACTION_FS, "%FS", 1e-2},
    {DK_VOLTAGE, "V", 1.0},
    {DK_VOLTAGE, "mV", 1e-3},
};

static const char *const dev_kind_example[] = {
    [DK_TEMP_SLOPE] = "a temperature slope; write e.g. 0.5 degC/min (or degC/s, degC/h)",
    [DK_TEMPCO] = "a bias temperature coefficient; write e.g. 0.01 deg/s/degC (or deg/h/degC)",
    [DK_FRACTION] = "a fraction; write e.g. 0.5 % (or ppm)",
    [DK_FRACTION_FS] = "a fraction of full scale; write e.g. 0.1 %FS",
    [DK_VOLTAGE] = "a voltage; write e.g. 5.0 V (or mV)",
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
                            enum dev_kind kind, double *out)
{
    char unit[ERR_UNIT_MAX];
    char *end;
    double x;

    errno = 0;
    x = strtod(value, &end);
    if (end == value)
        return scene_fail(st, "%s = '%.40s': no number", k->name, value);
    if (errno == ERANGE || !isfinite(x))
        return scene_fail(st, "%s = '%.40s': the number is not finite or out of range", k->name,
                          value);
    if (!normalise_err_unit(end, unit))
        return scene_fail(st, "%s = '%.40s': unknown unit for %s", k->name, value,
                          dev_kind_example[kind]);
    if (unit[0] == '\0')
        return scene_fail(st, "%s = '%.40s': missing unit for %s", k->name, value,
                          dev_kind_example[kind]);
    for (size_t i = 0; i < sizeof error_units / sizeof error_units[0]; i++)
        if (error_units[i].kind == kind && strcmp(error_units[i].spelling, unit) == 0) {
            *out = x * error_units[i].mul;
            return 0;
        }
    return scene_fail(st, "%s = '%.40s': unknown unit for %s", k->name, value,
                      dev_kind_example[kind]);
}

/* ---- bounds and fields ------------------------------------------------------------- */

static bool in_bounds(const struct key_def *k, double x)
{
    double v = (k->flags & KB_ABS) ? fabs(x) : x;
    bool lo = (k->flags & KB_LO_OPEN) ? v > k->lo : v >= k->lo;
    bool hi = (k->flags & KB_HI_OPEN) ? v < k->hi : v <= k->hi;

    return lo && hi && (!(k->flags & KB_INTEGER) || x == floor(x));
}

/* The row's message for a value outside its bounds. */
static int fail_bound(struct parse_state *st, const struct key_def *k, const char *value)
{
    const char *n = k->name;

    switch (k->want) {
    case W_RATE:
        return scene_fail(st, "%s = '%.40s': want > 0 and <= %g Hz", n, value, k->hi);
    case W_DURATION:
        return scene_fail(st, "%s = '%.40s': want a duration > 0", n, value);
    case W_BITRATE:
        return scene_fail(st, "%s = '%.40s': want %g kbit/s..%g Mbit/s%s", n, value, k->lo / 1e3,
                          k->hi / 1e6, k->text);
    case W_TEMP:
        return scene_fail(st, "%s = '%.40s': want %.1f..%.1f degC (the TEMP_OUT range)", n, value,
                          k->lo, k->hi);
    case W_ALARM:
        return scene_fail(st,
                          "%s = '%.40s': the alarm magnitude must be > 0 deg/s (leave it out "
                          "for no alarm)",
                          n, value);
    case W_INT_LSB:
        return scene_fail(st, "%s = '%.40s': want an integer %d..%d LSB", n, value, (int)k->lo,
                          (int)k->hi);
    case W_ABS:
        return scene_fail(st, "%s = '%.40s': want |%s| < %g %s", n, value, n, k->show * k->hi,
                          k->text);
    case W_FRACTION_FS:
        return scene_fail(st, "%s = '%.40s': want 0..%g %%FS", n, value, 100.0 * k->hi);
    case W_VOLTAGE:
        return scene_fail(st, "%s = '%.40s': want 0..%.4f V (%s, 12 bits)", n, value, k->hi,
                          k->text);
    case W_BATCH:
        return scene_fail(st, "%s = '%.40s': want 1..%d samples per frame", n, value,
                          FRAME_BATCH_MAX);
    case W_NONE:
        break;
    }
    return 0;
}

/* The field at @off in the scene ([scene] keys) or in the current gyro. */
static void *field(struct parse_state *st, size_t off)
{
    char *base = st->sect == SECT_SCENE ? (char *)st->sc : (char *)st->g;

    return base + off;
}

_Static_assert(sizeof(enum scene_format) == sizeof(unsigned) &&
                   sizeof(enum scene_b_generator) == sizeof(unsigned),
               "FT_ENUM fields are stored as unsigned");

static void store_uint(struct parse_state *st, const struct key_def *k, unsigned long long v)
{
    void *p = field(st, k->off);
    unsigned u = (unsigned)v;

    switch (k->type) {
    case FT_UNSIGNED:
    case FT_ENUM:
        memcpy(p, &u, sizeof u);
        break;
    case FT_U32:
        *(uint32_t *)p = (uint32_t)v;
        break;
    case FT_U64:
        *(uint64_t *)p = (uint64_t)v;
        break;
    case FT_BOOL:
        *(bool *)p = v != 0;
        break;
    default:
        break;
    }
}

static void store_double(struct parse_state *st, const struct key_def *k, double x)
{
    void *p = field(st, k->off);

    if (k->type == FT_INT)
        *(int *)p = (int)x;
    else
        *(double *)p = x;
    if (k->has_off)
        *(bool *)field(st, k->has_off) = true;
}

/* ---- the per-kind parsers ---------------------------------------------------------- */

static int read_uint(struct parse_state *st, const struct key_def *k, const char *value,
                     unsigned long long *v)
{
    if (parse_uint(value, k->umax, v) != 0)
        return scene_fail(st, "%s = '%.40s': want an integer 0..%llu (0x%llX), decimal or 0x hex",
                          k->name, value, k->umax, k->umax);
    if (k->want != W_NONE && !in_bounds(k, (double)*v))
        return fail_bound(st, k, value);
    return 0;
}

static int read_quantity(struct parse_state *st, const struct key_def *k, const char *value,
                         double *x)
{
    const char *why = "";

    if (unit_parse(value, (enum unit_kind)k->unit, x, &why) != 0)
        return scene_fail(st, "%s = '%.40s': %s", k->name, value, why);
    if (k->want != W_NONE && !in_bounds(k, *x))
        return fail_bound(st, k, value);
    return 0;
}

static int kind_uint(struct parse_state *st, const struct key_def *k, const char *value)
{
    unsigned long long v = 0;

    if (read_uint(st, k, value, &v))
        return -EINVAL;
    store_uint(st, k, v);
    return 0;
}

static int kind_quantity(struct parse_state *st, const struct key_def *k, const char *value)
{
    double x = 0.0;

    if (read_quantity(st, k, value, &x))
        return -EINVAL;
    store_double(st, k, x);
    return 0;
}

static int kind_device(struct parse_state *st, const struct key_def *k, const char *value)
{
    double x = 0.0;

    if (get_err_quantity(st, k, value, (enum dev_kind)k->unit, &x))
        return -EINVAL;
    if (k->want != W_NONE && !in_bounds(k, x))
        return fail_bound(st, k, value);
    store_double(st, k, x);
    return 0;
}

static int kind_word(struct parse_state *st, const struct key_def *k, const char *value)
{
    for (unsigned i = 0; k->words[i]; i++)
        if (strcmp(value, k->words[i]) == 0) {
            store_uint(st, k, i);
            return 0;
        }
    return scene_fail(st, "%s = '%.40s': want %s", k->name, value, k->text);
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
static int kind_term(struct parse_state *st, const struct key_def *k, const char *value)
{
    const char *why = "";
    double v;

    if (unit_parse(value, (enum unit_kind)k->unit, &v, &why) != 0)
        return scene_fail(st, "%s = '%.40s': %s", k->name, value, why);
    if (!(v > 0.0))
        return scene_fail(st,
                          "%s = '%.40s': a coefficient must be > 0 (leave the term out instead)",
                          k->name, value);
    if (!(v <= term_max[k->arg]))
        return scene_fail(st, "%s = '%.40s': above the sane limit %g %s", k->name, value,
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
static int kind_pair(struct parse_state *st, const struct key_def *k, const char *value)
{
    const bool gm = k->arg == TERM_G;
    const char *example = gm ? "G = 0.005 deg/s 20 s (sigma, correlation time)"
                             : "V = 0.2 deg/s 12.5 Hz (peak amplitude, frequency)";
    const char *second = NULL, *why = "", *n = k->name;
    char first[200];
    double c, p;

    if (split_pair(value, first, sizeof first, &second) != 0)
        return scene_fail(st, "%s = '%.40s': want two quantities, e.g. %s", n, value, example);
    if (unit_parse(first, UNIT_RATE, &c, &why) != 0 ||
        unit_parse(second, gm ? UNIT_TIME : UNIT_FREQ, &p, &why) != 0)
        return scene_fail(st, "%s = '%.40s': %s; write e.g. %s", n, value, why, example);
    if (!(c > 0.0) || !(p > 0.0))
        return scene_fail(st, "%s = '%.40s': both must be > 0 (leave the term out instead)", n,
                          value);
    if (!(c <= term_max[k->arg]) || !(p <= SHAPE_PARAM_MAX))
        return scene_fail(st, "%s = '%.40s': above the sane limits %g deg/s and 1e9 %s", n, value,
                          term_max[k->arg], gm ? "s" : "Hz");
    st->g->coef[k->arg] = c;
    st->g->terms |= TERM_BIT(k->arg);
    if (gm)
        st->g->shape.gm_tc_s = p;
    else
        st->g->shape.vib_hz = p;
    return 0;
}

/* ---- the keys with a handler ------------------------------------------------------- */

static int sk_name(struct parse_state *st, const struct key_def *k, const char *value)
{
    size_t len = strlen(value);

    if (!scene_valid_name(value, len))
        return scene_fail(st, "%s = '%.40s': want 1..%d characters of A-Z a-z 0-9 _ . -", k->name,
                          value, SCENE_NAME_MAX - 1);
    memcpy(st->sc->name, value, len + 1);
    return 0;
}

/* rate and smpl_prd exclude each other; @other is the key that must be absent. */
static int check_one_rate(struct parse_state *st, const struct key_def *k, enum scene_key other)
{
    int line = st->scene_key_line[other];

    if (line == 0)
        return 0;
    return scene_fail(st, "%s: rate and smpl_prd both given (the other at line %d); write only one",
                      k->name, line);
}

static int sk_rate(struct parse_state *st, const struct key_def *k, const char *value)
{
    double hz;

    if (check_one_rate(st, k, SK_SMPL_PRD) || read_quantity(st, k, value, &hz))
        return -EINVAL;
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

    if (check_one_rate(st, k, SK_RATE) || read_uint(st, k, value, &v))
        return -EINVAL;
    tb = (v & ADIS_SMPL_PRD_TB_BIT) ? ADIS_SMPL_TB_SLOW_S : ADIS_SMPL_TB_FAST_S;
    st->sc->tau0_s = tb * (double)((v & ADIS_SMPL_PRD_NS_MASK) + 1u);
    st->sc->rate_hz = 1.0 / st->sc->tau0_s;
    st->sc->smpl_prd = (unsigned)v;
    return 0;
}

static int gk_range(struct parse_state *st, const struct key_def *k, const char *value)
{
    static const unsigned codes[] = {FRAME_RANGE_80, FRAME_RANGE_160, FRAME_RANGE_320};
    double dps;

    if (read_quantity(st, k, value, &dps))
        return -EINVAL;
    for (size_t i = 0; i < sizeof codes / sizeof codes[0]; i++) {
        double full = frame_range_dps(codes[i]);
        if (fabs(dps - full) <= 1e-9 * full) {
            st->g->range_code = codes[i];
            st->g->lsb_dps = frame_range_lsb(codes[i]);
            return 0;
        }
    }
    return scene_fail(st, "%s = '%.40s': want 80, 160 or 320 deg/s", k->name, value);
}

/* The profile text verbatim (inih has trimmed it); parsed by the simulator. */
static int gk_profile(struct parse_state *st, const struct key_def *k, const char *value)
{
    size_t len = strlen(value);

    if (len >= SCENE_PROFILE_MAX)
        return scene_fail(st, "%s = '%.40s...': %zu characters; at most %d", k->name, value, len,
                          SCENE_PROFILE_MAX - 1);
    memcpy(st->g->profile, value, len + 1);
    st->g->profile_line = st->lineno;
    return 0;
}

/* ---- the key table ----------------------------------------------------------------- */

#define S_AT(f) offsetof(struct scene, f)
#define G_AT(f) offsetof(struct scene_gyro, f)

/* The fields of a row, by kind (used as {KEY_x(...)}); AT is the field's offset (S_AT,
 * G_AT), T its type. */
#define KEY_FN(nm, f)            .name = nm, .kind = KK_CUSTOM, .fn = f
#define KEY_UINT(nm, max, T, at) .name = nm, .kind = KK_UINT, .umax = max, .type = T, .off = at
#define KEY_QTY(nm, u, w, l, h, fl, at, has)                                                       \
    .name = nm, .kind = KK_QUANTITY, .unit = u, .want = w, .lo = l, .hi = h, .flags = fl,          \
    .type = FT_DOUBLE, .off = at, .has_off = has
#define KEY_LSB(nm, l, h, at)                                                                      \
    .name = nm, .kind = KK_QUANTITY, .unit = UNIT_COUNT_LSB, .want = W_INT_LSB, .lo = l, .hi = h,  \
    .flags = KB_INTEGER, .type = FT_INT, .off = at
#define KEY_BITRATE(nm, l, h, tx, at)                                                              \
    .name = nm, .kind = KK_QUANTITY, .unit = UNIT_BITRATE, .want = W_BITRATE, .lo = l, .hi = h,    \
    .text = tx, .type = FT_DOUBLE, .off = at
#define KEY_DEV(nm, u, w, l, h, fl, sh, tx, at)                                                    \
    .name = nm, .kind = KK_DEVICE, .unit = u, .want = w, .lo = l, .hi = h, .flags = fl,            \
    .show = sh, .text = tx, .type = FT_DOUBLE, .off = at
#define KEY_WORD(nm, list, what, T, at)                                                            \
    .name = nm, .kind = KK_WORD, .words = list, .text = what, .type = T, .off = at
#define KEY_TERM(nm, k, u, t) .name = nm, .kind = k, .unit = u, .arg = t

static const char *const b_generator_words[] = {
    [SCENE_B_GM] = "gm", [SCENE_B_KASDIN] = "kasdin", NULL};
static const char *const format_words[] = {
    [SCENE_FMT_RAW] = "raw", [SCENE_FMT_J1939] = "j1939", [SCENE_FMT_FD_BATCH] = "fd-batch", NULL};
static const char *const axis_words[] = {
    [J1939_PITCH] = "pitch", [J1939_ROLL] = "roll", [J1939_YAW] = "yaw", NULL};
static const char *const id_format_words[] = {"standard", "extended", NULL}; /* extended: 1 */

/* rate and smpl_prd have handlers that read the value as the row says. */
static const struct key_def scene_keys[SK_COUNT] = {
    [SK_NAME] = {KEY_FN("name", sk_name)},
    [SK_RATE] = {KEY_FN("rate", sk_rate), .unit = UNIT_FREQ, .want = W_RATE,
                 .hi = SCENE_MAX_RATE_HZ, .flags = KB_LO_OPEN},
    [SK_SMPL_PRD] = {KEY_FN("smpl_prd", sk_smpl_prd), .umax = ADIS_SMPL_PRD_MAX},
    [SK_DURATION] = {KEY_QTY("duration", UNIT_TIME, W_DURATION, 0.0, INFINITY, KB_LO_OPEN,
                             S_AT(duration_s), 0)},
    [SK_SEED] = {KEY_UINT("seed", UINT64_MAX, FT_U64, S_AT(seed))},
    [SK_END_ID] = {KEY_UINT("end_id", FRAME_SFF_MAX, FT_U32, S_AT(end_id))},
    [SK_BITRATE] = {KEY_BITRATE("bitrate", MIN_BITRATE, MAX_BITRATE, " (classical CAN)",
                                S_AT(bitrate_bps))},
    [SK_READ_RATE] = {KEY_QTY("read_rate", UNIT_FREQ, W_RATE, 0.0, SCENE_MAX_RATE_HZ, KB_LO_OPEN,
                              S_AT(read_rate_hz), 0)},
    [SK_FD_DATA_BITRATE] = {KEY_BITRATE("fd_data_bitrate", MIN_BITRATE, MAX_FD_DATA_BITRATE, "",
                                        S_AT(fd_data_bitrate_bps))},
};

/* "checks": a further bound that scene_check.c applies once every key is known. */
static const struct key_def gyro_keys[GK_COUNT] = {
    [GK_CAN_ID] = {KEY_UINT("can_id", FRAME_EFF_MAX, FT_U32, G_AT(can_id))}, /* 11-bit: checks */
    [GK_RANGE] = {KEY_FN("range", gk_range), .unit = UNIT_RATE},
    [GK_SATURATION] = {KEY_LSB("saturation", 1.0, ADIS_SAT_MAX, G_AT(sat_counts))},
    [GK_FILTER] = {KEY_UINT("filter", ADIS_FILTER_M_MAX, FT_UNSIGNED, G_AT(filter_m))},
    [GK_TEMPERATURE] = {KEY_QTY("temperature", UNIT_TEMP, W_TEMP, ADIS_TEMP_OUT_LO_C,
                                ADIS_TEMP_OUT_HI_C, 0u, G_AT(temp_c), 0)},
    [GK_BIAS] = {KEY_QTY("bias", UNIT_RATE, W_NONE, 0.0, 0.0, 0u, G_AT(bias_dps), G_AT(has_bias))},
    [GK_N] = {KEY_TERM("N", KK_TERM, UNIT_ARW, TERM_N)},
    [GK_K] = {KEY_TERM("K", KK_TERM, UNIT_RRW, TERM_K)},
    [GK_B] = {KEY_TERM("B", KK_TERM, UNIT_RATE, TERM_B)},
    [GK_R] = {KEY_TERM("R", KK_TERM, UNIT_RAMP, TERM_R)},
    [GK_Q] = {KEY_TERM("Q", KK_TERM, UNIT_ANGLE, TERM_Q)},
    [GK_G] = {KEY_TERM("G", KK_PAIR, UNIT_RATE, TERM_G)},
    [GK_V] = {KEY_TERM("V", KK_PAIR, UNIT_RATE, TERM_V)},
    [GK_PROFILE] = {KEY_FN("profile", gk_profile)},
    [GK_B_GENERATOR] = {KEY_WORD("b_generator", b_generator_words, "gm or kasdin", FT_ENUM,
                                 G_AT(b_generator))},
    [GK_TEMP_SLOPE] = {KEY_DEV("temperature_slope", DK_TEMP_SLOPE, W_NONE, 0.0, 0.0, 0u, 0.0, NULL,
                               G_AT(temp_slope_c_per_s))}, /* TEMP_OUT at the end: checks */
    [GK_TEMPCO] = {KEY_DEV("tempco", DK_TEMPCO, W_ABS, 0.0, ADIS_TEMPCO_MAX, KB_ABS | KB_HI_OPEN,
                           1.0, "deg/s/degC", G_AT(tempco_dps_per_c))},
    [GK_SCALE_ERROR] = {KEY_DEV("scale_error", DK_FRACTION, W_ABS, 0.0, ADIS_SCALE_ERROR_MAX,
                                KB_ABS | KB_HI_OPEN, 100.0, "%", G_AT(scale_error))},
    [GK_ASYMMETRY] = {KEY_DEV("asymmetry", DK_FRACTION, W_ABS, 0.0, ADIS_ASYMMETRY_MAX,
                              KB_ABS | KB_HI_OPEN, 100.0, "%", G_AT(asymmetry))},
    [GK_NONLINEARITY] = {KEY_DEV("nonlinearity", DK_FRACTION_FS, W_FRACTION_FS, 0.0,
                                 ADIS_NONLINEARITY_MAX, 0u, 0.0, NULL, G_AT(nonlinearity))},
    [GK_GYRO_SCALE] = {KEY_UINT("gyro_scale", ADIS_GYRO_SCALE_MAX, FT_UNSIGNED, G_AT(gyro_scale))},
    [GK_GYRO_OFF] = {KEY_LSB("gyro_off", ADIS_GYRO_OFF_MIN, ADIS_GYRO_OFF_MAX, G_AT(gyro_off))},
    [GK_FORMAT] = {KEY_WORD("format", format_words, "raw, j1939 or fd-batch", FT_ENUM,
                            G_AT(format))},
    [GK_J1939_AXIS] = {KEY_WORD("j1939_axis", axis_words, "pitch, roll or yaw", FT_UNSIGNED,
                                G_AT(j1939_axis))},
    [GK_J1939_SA] = {KEY_UINT("j1939_sa", J1939_SA_MAX, FT_UNSIGNED, G_AT(j1939_sa))},
    [GK_J1939_PRIORITY] = {KEY_UINT("j1939_priority", J1939_PRIO_MAX, FT_UNSIGNED,
                                    G_AT(j1939_priority))},
    [GK_ID_FORMAT] = {KEY_WORD("id_format", id_format_words,
                               "standard (11-bit) or extended (29-bit)", FT_BOOL, G_AT(extended))},
    [GK_HOUSEKEEPING] = {KEY_QTY("housekeeping", UNIT_FREQ, W_RATE, 0.0, SCENE_MAX_RATE_HZ,
                                 KB_LO_OPEN, G_AT(housekeeping_hz),
                                 G_AT(has_housekeeping))}, /* at most read_rate: checks */
    [GK_HOUSEKEEPING_ID] = {KEY_UINT("housekeeping_id", FRAME_EFF_MAX, FT_U32,
                                     G_AT(housekeeping_id))}, /* checks */
    [GK_SUPPLY] = {KEY_DEV("supply", DK_VOLTAGE, W_VOLTAGE, 0.0, ADIS_SUPPLY_MAX_V, 0u, 0.0,
                           "SUPPLY_OUT", G_AT(supply_v))},
    [GK_AUX_ADC] = {KEY_DEV("aux_adc", DK_VOLTAGE, W_VOLTAGE, 0.0, ADIS_AUX_MAX_V, 0u, 0.0,
                            "AUX_ADC", G_AT(aux_adc_v))},
    [GK_BATCH] = {KEY_UINT("batch", FRAME_BATCH_MAX, FT_UNSIGNED, G_AT(batch)), .want = W_BATCH,
                  .lo = 1.0, .hi = FRAME_BATCH_MAX},
    [GK_ALARM1] = {KEY_QTY("alarm1", UNIT_RATE, W_ALARM, 0.0, INFINITY, KB_LO_OPEN,
                           G_AT(alarm_dps[0]), 0)},
    [GK_ALARM2] = {KEY_QTY("alarm2", UNIT_RATE, W_ALARM, 0.0, INFINITY, KB_LO_OPEN,
                           G_AT(alarm_dps[1]), 0)},
};

_Static_assert(G_AT(has_bias) != 0 && G_AT(has_housekeeping) != 0, "has_off 0 means none");

static const key_fn kind_parser[] = {
    [KK_UINT] = kind_uint, [KK_QUANTITY] = kind_quantity, [KK_DEVICE] = kind_device,
    [KK_WORD] = kind_word, [KK_TERM] = kind_term,         [KK_PAIR] = kind_pair,
    [KK_CUSTOM] = NULL, /* the row's own fn */
};

/* ---- lookup ------------------------------------------------------------------------ */

static const struct key_def *section_keys(const struct parse_state *st, size_t *n)
{
    if (st->sect == SECT_SCENE) {
        *n = SK_COUNT;
        return scene_keys;
    }
    *n = GK_COUNT;
    return gyro_keys;
}

int scene_key_index(const struct parse_state *st, const char *name)
{
    size_t n;
    const struct key_def *keys = section_keys(st, &n);

    for (size_t i = 0; i < n; i++)
        if (strcmp(keys[i].name, name) == 0)
            return (int)i;
    return -1;
}

int scene_key_set(struct parse_state *st, int i, const char *value)
{
    size_t n;
    const struct key_def *k = &section_keys(st, &n)[i];

    return k->kind == KK_CUSTOM ? k->fn(st, k, value) : kind_parser[k->kind](st, k, value);
}

const char *scene_key_list(const struct parse_state *st, char *buf, size_t size)
{
    size_t n, o = 0;
    const struct key_def *keys = section_keys(st, &n);

    buf[0] = '\0';
    for (size_t i = 0; i < n && o < size; i++) {
        int w = snprintf(buf + o, size - o, "%s%s", i ? ", " : "", keys[i].name);
        if (w < 0)
            break;
        o += (size_t)w;
    }
    return buf;
}

const char *scene_gyro_key_name(enum gyro_key k)
{
    return gyro_keys[k].name;
}

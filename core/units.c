/*
 * units.c - quantities with units (see units.h).
 *
 * One explicit table maps every accepted spelling to its kind and to the factor that
 * converts it to the kind's canonical unit: canonical = value * mul / div. The unit text
 * is normalised before the look-up: blanks are dropped, UTF-8 "°" becomes "deg", "²"
 * becomes "^2", "√x" becomes "sqrt(x)" and "hz" becomes "Hz".
 */
#include "core/units.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEG_PER_RAD_MUL 180.0
#define DEG_PER_RAD_DIV M_PI
#define UNIT_TEXT_MAX   48

struct unit_def {
    enum unit_kind kind;
    const char *spelling;
    double mul; /* canonical = value * mul / div */
    double div;
};

static const struct unit_def unit_table[] = {
    /* angle random walk N: canonical deg/sqrt(s) */
    {UNIT_ARW, "deg/sqrt(s)", 1.0, 1.0},
    {UNIT_ARW, "deg/sqrt(h)", 1.0, 60.0},
    {UNIT_ARW, "deg/s/sqrt(Hz)", 1.0, 1.0},
    {UNIT_ARW, "deg/h/sqrt(Hz)", 1.0, 3600.0},
    {UNIT_ARW, "rad/sqrt(s)", DEG_PER_RAD_MUL, DEG_PER_RAD_DIV},
    {UNIT_ARW, "rad/s/sqrt(Hz)", DEG_PER_RAD_MUL, DEG_PER_RAD_DIV},
    /* rate random walk K: canonical deg/s/sqrt(s); 1 deg/h/sqrt(h) = 1/(3600*60) */
    {UNIT_RRW, "deg/s/sqrt(s)", 1.0, 1.0},
    {UNIT_RRW, "deg/s*sqrt(Hz)", 1.0, 1.0},
    {UNIT_RRW, "deg/h/sqrt(h)", 1.0, 216000.0},
    {UNIT_RRW, "deg/h*sqrt(Hz)", 1.0, 3600.0},
    {UNIT_RRW, "deg/s/sqrt(h)", 1.0, 60.0},
    {UNIT_RRW, "rad/s/sqrt(s)", DEG_PER_RAD_MUL, DEG_PER_RAD_DIV},
    {UNIT_RRW, "rad/s*sqrt(Hz)", DEG_PER_RAD_MUL, DEG_PER_RAD_DIV},
    /* rate (B, bias, range): canonical deg/s */
    {UNIT_RATE, "deg/s", 1.0, 1.0},
    {UNIT_RATE, "dps", 1.0, 1.0},
    {UNIT_RATE, "deg/h", 1.0, 3600.0},
    {UNIT_RATE, "rad/s", DEG_PER_RAD_MUL, DEG_PER_RAD_DIV},
    /* rate ramp R: canonical deg/s^2 */
    {UNIT_RAMP, "deg/s^2", 1.0, 1.0},
    {UNIT_RAMP, "deg/s/s", 1.0, 1.0},
    {UNIT_RAMP, "deg/h^2", 1.0, 12960000.0},
    {UNIT_RAMP, "deg/h/h", 1.0, 12960000.0},
    {UNIT_RAMP, "rad/s^2", DEG_PER_RAD_MUL, DEG_PER_RAD_DIV},
    /* angle (Q): canonical deg */
    {UNIT_ANGLE, "deg", 1.0, 1.0},
    {UNIT_ANGLE, "rad", DEG_PER_RAD_MUL, DEG_PER_RAD_DIV},
    {UNIT_ANGLE, "arcmin", 1.0, 60.0},
    {UNIT_ANGLE, "arcsec", 1.0, 3600.0},
    /* time: canonical s */
    {UNIT_TIME, "s", 1.0, 1.0},
    {UNIT_TIME, "ms", 1.0, 1000.0},
    {UNIT_TIME, "min", 60.0, 1.0},
    {UNIT_TIME, "h", 3600.0, 1.0},
    {UNIT_TIME, "d", 86400.0, 1.0},
    /* frequency: canonical Hz */
    {UNIT_FREQ, "Hz", 1.0, 1.0},
    {UNIT_FREQ, "kHz", 1000.0, 1.0},
    {UNIT_FREQ, "SPS", 1.0, 1.0},
    /* temperature: canonical degC */
    {UNIT_TEMP, "degC", 1.0, 1.0},
    /* bit rate: canonical bit/s */
    {UNIT_BITRATE, "bit/s", 1.0, 1.0},
    {UNIT_BITRATE, "kbit/s", 1000.0, 1.0},
    {UNIT_BITRATE, "Mbit/s", 1000000.0, 1.0},
    /* output counts: canonical LSB */
    {UNIT_COUNT_LSB, "LSB", 1.0, 1.0},
};

/* Per kind: canonical spelling, and the explanations for a missing or unknown unit. */
struct kind_def {
    const char *canonical;
    const char *unknown;
    const char *missing;
};

#define KIND(canon, what, example)                                                                 \
    {                                                                                              \
        canon, "unknown unit for " what "; write e.g. " example,                                   \
            "missing unit for " what "; write e.g. " example                                       \
    }

static const struct kind_def kind_table[UNIT_KIND_COUNT] = {
    [UNIT_ARW] = KIND("deg/sqrt(s)", "an angle random walk", "0.05 deg/sqrt(s)"),
    [UNIT_RRW] = KIND("deg/s/sqrt(s)", "a rate random walk", "0.01 deg/s/sqrt(s)"),
    [UNIT_RATE] = KIND("deg/s", "a rate", "0.01 deg/s"),
    [UNIT_RAMP] = KIND("deg/s^2", "a rate ramp", "1e-4 deg/s^2"),
    [UNIT_ANGLE] = KIND("deg", "an angle", "0.006 deg"),
    [UNIT_TIME] = KIND("s", "a time", "120 s"),
    [UNIT_FREQ] = KIND("Hz", "a frequency", "256 Hz"),
    [UNIT_TEMP] = KIND("degC", "a temperature", "25 degC"),
    [UNIT_BITRATE] = KIND("bit/s", "a bit rate", "500 kbit/s"),
    [UNIT_COUNT_LSB] = KIND("LSB", "a count", "4368 LSB"),
};

/* Append @s to @out (capacity UNIT_TEXT_MAX); false when it does not fit. */
static int append(char *out, size_t *len, const char *s, size_t n)
{
    if (*len + n >= UNIT_TEXT_MAX)
        return 0;
    memcpy(out + *len, s, n);
    *len += n;
    out[*len] = '\0';
    return 1;
}

/* "√x" without parentheses: the letters that follow form the radicand. */
static size_t sqrt_operand(const char *p)
{
    size_t n = 0;
    while ((p[n] >= 'a' && p[n] <= 'z') || (p[n] >= 'A' && p[n] <= 'Z'))
        n++;
    return n;
}

/* One normalisation step at @p into @out; returns the bytes of @p consumed, 0 on overflow. */
static size_t normalise_step(const char *p, char *out, size_t *len)
{
    if (strncmp(p, "\xc2\xb0", 2) == 0) /* ° */
        return append(out, len, "deg", 3) ? 2 : 0;
    if (strncmp(p, "\xc2\xb2", 2) == 0) /* ² */
        return append(out, len, "^2", 2) ? 2 : 0;
    if (strncmp(p, "hz", 2) == 0)
        return append(out, len, "Hz", 2) ? 2 : 0;
    if (strncmp(p, "\xe2\x88\x9a", 3) == 0) { /* √ */
        size_t n = sqrt_operand(p + 3);
        if (n == 0)
            return append(out, len, "sqrt", 4) ? 3 : 0;
        if (!append(out, len, "sqrt(", 5) || !append(out, len, p + 3, n) ||
            !append(out, len, ")", 1))
            return 0;
        return 3 + n;
    }
    return append(out, len, p, 1) ? 1 : 0;
}

/* Normalised unit text of @p into @out; false when it is too long to be any unit. */
static int normalise(const char *p, char out[UNIT_TEXT_MAX])
{
    size_t len = 0;

    out[0] = '\0';
    while (*p) {
        size_t used;
        if (*p == ' ' || *p == '\t') {
            p++;
            continue;
        }
        used = normalise_step(p, out, &len);
        if (used == 0)
            return 0;
        p += used;
    }
    return 1;
}

static const struct unit_def *unit_lookup(const char *spelling)
{
    for (size_t i = 0; i < sizeof unit_table / sizeof unit_table[0]; i++)
        if (strcmp(unit_table[i].spelling, spelling) == 0)
            return &unit_table[i];
    return NULL;
}

static int fail(const char **why, const char *msg, int rc)
{
    if (why)
        *why = msg;
    return rc;
}

/* The leading number of @text; *end receives the first byte after it. */
static int parse_number(const char *text, double *x, const char **end, const char **why)
{
    char *e;

    errno = 0;
    *x = strtod(text, &e);
    if (e == text)
        return fail(why, "no number", -EINVAL);
    if (errno == ERANGE)
        return fail(why, "the number is out of range (overflow or underflow)", -ERANGE);
    if (!isfinite(*x))
        return fail(why, "the number is not finite (NaN or infinity)", -ERANGE);
    *end = e;
    return 0;
}

int unit_parse(const char *text, enum unit_kind kind, double *value, const char **why)
{
    const struct kind_def *kd;
    const struct unit_def *u;
    char unit[UNIT_TEXT_MAX];
    const char *rest;
    double x, v;
    int rc;

    if (!text || !value || (unsigned)kind >= UNIT_KIND_COUNT)
        return fail(why, "invalid argument", -EINVAL);
    kd = &kind_table[kind];
    rc = parse_number(text, &x, &rest, why);
    if (rc)
        return rc;
    if (!normalise(rest, unit))
        return fail(why, kd->unknown, -EDOM);
    if (unit[0] == '\0')
        return fail(why, kd->missing, -EDOM);
    u = unit_lookup(unit);
    if (!u || u->kind != kind)
        return fail(why, kd->unknown, -EDOM);
    v = x * u->mul / u->div;
    if (!isfinite(v))
        return fail(why, "the value overflows after conversion", -ERANGE);
    *value = v;
    return 0;
}

const char *unit_canonical(enum unit_kind kind)
{
    if ((unsigned)kind >= UNIT_KIND_COUNT)
        return NULL;
    return kind_table[kind].canonical;
}

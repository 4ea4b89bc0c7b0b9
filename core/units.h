/*
 * units.h - quantities with units, as written in scenes ("0.05 deg/sqrt(s)", "25 min").
 *
 * Every quantity is converted to one canonical unit per kind (degree/second based, the
 * same units as terms.h). Accepted spellings are listed in units.c's table; spaces are
 * ignored, "^" powers, "sqrt(...)" and "/" are written as shown in the table, and
 * matching is case-sensitive except for the words "Hz" and "hz". UTF-8 "°" is read as
 * "deg", "²" as "^2" and "√" as "sqrt" ("deg/√h" = "deg/sqrt(h)").
 */
#ifndef GB_UNITS_H
#define GB_UNITS_H

#include <stddef.h>

enum unit_kind {
    UNIT_ARW, /* N: deg/sqrt(s)   also deg/sqrt(h), deg/s/sqrt(Hz), deg/h/sqrt(Hz), rad/sqrt(s),
                 rad/s/sqrt(Hz) */
    UNIT_RRW, /* K: deg/s/sqrt(s) also deg/h/sqrt(h), deg/s/sqrt(h), deg/s*sqrt(Hz), deg/h*sqrt(Hz),
                 rad/s/sqrt(s), rad/s*sqrt(Hz) */
    UNIT_RATE,      /* B, bias, range: deg/s  also dps, deg/h, rad/s */
    UNIT_RAMP,      /* R: deg/s^2       also deg/s/s, deg/h^2, deg/h/h, rad/s^2 */
    UNIT_ANGLE,     /* Q: deg           also rad, arcmin, arcsec */
    UNIT_TIME,      /* s                also ms, min, h, d */
    UNIT_FREQ,      /* Hz               also kHz, SPS */
    UNIT_TEMP,      /* degC */
    UNIT_BITRATE,   /* bit/s            also kbit/s, Mbit/s */
    UNIT_COUNT_LSB, /* LSB */
    UNIT_KIND_COUNT
};

/**
 * unit_parse() - a number followed by a unit of @kind, converted to the canonical unit.
 * The number is a C floating-point literal (strtod); everything after it is the unit,
 * which is mandatory for every kind.
 * Return: 0; -EINVAL no number (or NULL text/value, or an invalid @kind); -EDOM the unit
 * is missing, unknown or of another kind (@why then shows an example in the canonical
 * unit, e.g. "unknown unit for an angle random walk; write e.g. 0.05 deg/sqrt(s)");
 * -ERANGE NaN or infinity written as the number, strtod overflow or underflow, or
 * overflow after conversion. @value is only written on success. @why (may be NULL)
 * receives a static explanation on error (it does not quote @text: callers do).
 */
int unit_parse(const char *text, enum unit_kind kind, double *value, const char **why);

/** unit_canonical() - the canonical unit's spelling for @kind, e.g. "deg/sqrt(s)"; NULL if invalid.
 */
const char *unit_canonical(enum unit_kind kind);

#endif

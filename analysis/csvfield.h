/*
 * csvfield.h - what a CSV field means beyond its number, for the record reader (input.h):
 * missing-value tokens, time-column names with their unit, decimal commas, and the list
 * of a header's names for messages. Pure functions on (pointer, length) fields.
 */
#ifndef GB_CSVFIELD_H
#define GB_CSVFIELD_H

#include <stdbool.h>
#include <stddef.h>

/**
 * csvfield_missing() - is the field @s (@len bytes, trimmed) a missing value: empty,
 * "nan", "-nan", "NA", "N/A", "null" (any case)?
 */
bool csvfield_missing(const char *s, size_t len);

/**
 * csvfield_time_scale() - seconds per unit when the header name @s (@len bytes) names a
 * time column: t, time or timestamp (any case), alone or followed by a unit after '_', a
 * blank, '(' or '[': s or sec (1), ms (1e-3), us (1e-6). Return: that scale, 0 otherwise.
 */
double csvfield_time_scale(const char *s, size_t len);

/**
 * csvfield_decimal_comma() - is @s (@len bytes) a number with a decimal comma: an
 * optional sign, digits, one ',' and digits ("0,05", "-12,5")? Then @out (at least
 * @len + 1 bytes) receives it with a '.' ("0.05"), NUL-terminated.
 */
bool csvfield_decimal_comma(const char *s, size_t len, char *out);

/**
 * csvfield_digits() - is @s (@len bytes) one or more decimal digits and nothing else?
 */
bool csvfield_digits(const char *s, size_t len);

/**
 * csvfield_number() - the value of @s (@len bytes, trimmed) when it is a short decimal
 * number that converts exactly: an optional sign, digits with at most one '.' (or, when
 * @comma, at most one ',' between digits, the decimal comma of csvfield_decimal_comma()),
 * an optional exponent e/E[sign]digits, at most 19 significant digits whose integer is at
 * most 2^53 and a decimal exponent within -22..22. Such a number is one exact double
 * operation away from its digits (m * 10^e or m / 10^-e, Clinger's fast path), so *@v is
 * the correctly rounded value, the same double as strtod()'s in the C locale.
 * Return: true and *@v set; false for anything else (no number, or one that needs
 * strtod(): the caller falls back to it, which also words the errors).
 */
bool csvfield_number(const char *s, size_t len, bool comma, double *v);

/**
 * csvfield_name_add() - append "K 'NAME'" (a ", " before all but the first; NAME quoted
 * with non-printable bytes as '?', cut after 24 bytes) to the NUL-terminated list @list
 * of @size bytes; once it is full, "..." ends it and later names are dropped.
 */
void csvfield_name_add(char *list, size_t size, unsigned k, const char *s, size_t len);

#endif

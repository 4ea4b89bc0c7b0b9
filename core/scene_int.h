/*
 * scene_int.h - the private interface between the three files of the scene reader:
 *   scene.c        the line reader (inih), sections, messages, the public entry points;
 *   scene_keys.c   the key table, one row per key, and the per-kind value parsers;
 *   scene_check.c  the whole-scene checks that run after the last line.
 * Not part of the public API (core/scene.h); nothing outside these three includes it.
 */
#ifndef GB_SCENE_INT_H
#define GB_SCENE_INT_H

#include "core/scene.h"

#include <stddef.h>

#define SCENE_SECTION_TEXT_MAX 49     /* inih keeps at most 49 bytes of a section name */
#define SCENE_MAX_RATE_HZ      8192.0 /* rate, read_rate and housekeeping at most */

enum scene_section { SECT_NONE, SECT_SCENE, SECT_GYRO };

/* The [scene] keys, in the order of the key table and of the "known:" list. */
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

/* The [gyro NAME] keys, likewise. scene_check.c relies on GK_ID_FORMAT..GK_BATCH being the
 * raw-format keys (with GK_SUPPLY and GK_AUX_ADC among them). */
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

/* The whole state of one parse: inih's stream and user pointer. */
struct parse_state {
    struct scene *sc;
    const char *origin;                           /* file name for messages */
    const char *pos;                              /* reader: next unread byte */
    int lineno;                                   /* reader: last line handed to inih */
    enum scene_section sect;                      /* current section */
    char sect_text[SCENE_SECTION_TEXT_MAX + 1];   /* its header text, as inih reports it */
    struct scene_gyro *g;                         /* current gyro (SECT_GYRO) */
    int *key_line;                                /* current section's key lines */
    int scene_line;                               /* line of [scene]; 0 = absent */
    int scene_key_line[SK_COUNT];                 /* line of each key; 0 = absent */
    int gyro_key_line[SCENE_MAX_GYROS][GK_COUNT]; /* same, per gyro */
    int failed;                                   /* a message is in msg */
    int err_line;                                 /* its line (0: none applies) */
    char msg[SCENE_ERR_MAX];
};

/**
 * scene_fail_at() - record the first error of the parse: "ORIGIN:LINE: text" (@line > 0)
 * or "ORIGIN: text", bytes outside printable ASCII written as \xNN. Later errors are
 * dropped. Return: -EINVAL.
 */
int scene_fail_at(struct parse_state *st, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/** scene_fail() - scene_fail_at() on the line being parsed. Return: -EINVAL. */
int scene_fail(struct parse_state *st, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/** scene_valid_name() - true for 1..SCENE_NAME_MAX-1 bytes of A-Z a-z 0-9 _ . - at @s. */
bool scene_valid_name(const char *s, size_t len);

/**
 * scene_key_index() - the index of key @name in the current section's table (enum
 * scene_key or enum gyro_key), or -1 when the section has no such key.
 */
int scene_key_index(const struct parse_state *st, const char *name);

/**
 * scene_key_set() - parse @value for key @i (scene_key_index()) of the current section and
 * store it in the scene or the current gyro. Return: 0, or -EINVAL with the message set.
 */
int scene_key_set(struct parse_state *st, int i, const char *value);

/**
 * scene_key_list() - the current section's key names, ", "-separated, in table order,
 * into @buf (size @size, truncated to fit). Return: @buf.
 */
const char *scene_key_list(const struct parse_state *st, char *buf, size_t size);

/** scene_gyro_key_name() - the name of gyro key @k ("can_id", ...). */
const char *scene_gyro_key_name(enum gyro_key k);

/**
 * scene_check() - the cross-key checks after the last line, in order: timing (rate or
 * smpl_prd, duration, sample count), read rate, formats, ids, temperature ramps,
 * vibration; fills samples, read_rate_hz, read_tau_s and reads. Return: 0, or -EINVAL
 * with the message of the first failing check set.
 */
int scene_check(struct parse_state *st);

#endif

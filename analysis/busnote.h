/*
 * busnote.h - what a frame stream's counters mean, said in words: the foreign ids seen
 * (with counts and rates), and the notes a report must not leave out (the loss count
 * beyond what the scene holds, the end of run not seen and how many samples short, a
 * simulator stopped before the scene's end, the ARI period the losses were judged by,
 * timestamps of a log going backwards or jumping), and what the frames suggest of a scene
 * that does not match the bus: an id whose frames fail the CRC or the layout more often
 * than not ("0x18F does not carry the raw-mirror format"), CAN FD frames on the id of a
 * gyro that sends classic ones (format = fd-batch?), ARI frames from a source address no
 * gyro of the scene has while one of the scene's got fewer ("set j1939_sa = 0x81?").
 * Shared by the text and JSON reports.
 */
#ifndef GB_BUSNOTE_H
#define GB_BUSNOTE_H

#include <jansson.h>
#include <stdint.h>
#include <stdio.h>

#include "analysis/stream.h"

#define BUSNOTE_MAX        (4 * STREAM_MAX_GYROS + 6) /* notes at most */
#define BUSNOTE_LEN        320
#define BUSNOTE_NAMELEN    64
#define BUSNOTE_FORMAT_MIN 16 /* failed frames on an id before its format is doubted */

/** The notes of one stream. */
struct busnote {
    size_t n;
    char text[BUSNOTE_MAX][BUSNOTE_LEN];
};

/**
 * busnote_collect() - the notes of @st into @bn. @names: the gyros' names (st->ngyros of
 * them); @reads: frames the scene sends per gyro, @len: timeline positions it holds (0:
 * unknown, no count comparisons); @extra: one more note (the log's timestamps), or NULL.
 */
void busnote_collect(const struct stream *st, const char *const *names, uint64_t reads,
                     uint64_t len, const char *extra, struct busnote *bn);

/**
 * busnote_format_text() - when most frames on gyro @g's id failed its wire format, at
 * least BUSNOTE_FORMAT_MIN of them (a frame or two cut or corrupted say nothing of the
 * format: raw, fd-batch: CRC errors and bad frames more than the valid ones; J1939 ARI:
 * no valid frame and frames of another length), "0x18F does not carry the raw-mirror format: N of
 * its M frames failed the CRC (C) or the layout (L: length, fields) (...)" into @buf. Return: 1
 * when written, 0 when the frames mostly were valid (nothing written).
 */
int busnote_format_text(const struct stream_gyro *g, char *buf, size_t n);

/**
 * busnote_gyro_hint() - what the bus suggests for gyro @i of @st: busnote_format_text(),
 * else, for an ARI gyro, ARI frames of another source address, more than the gyro got
 * ("ARI frames seen from source address 0x81 (N frames, id ...): set j1939_sa = 0x81?"),
 * or, for a raw gyro, CAN FD frames on its id ("... format = fd-batch?").
 * Return: 1 when written into @buf, else 0.
 */
int busnote_gyro_hint(const struct stream *st, size_t i, char *buf, size_t n);

/**
 * busnote_foreign_text() - the foreign ids of @st on one line to @f ("foreign ids: 0x123
 * 1000 frames (100 /s), ..."); nothing when there are none.
 */
void busnote_foreign_text(FILE *f, const struct stream *st);

/**
 * busnote_foreign_json() - the foreign ids as [{"id": 291, "id_hex": "0x123", "extended":
 * false, "fd": false, "frames": 1000, "rate_hz": 100.0 | null}, ...] (rate: frames over
 * the time from the first to the last, null with fewer than 2 or no times). NULL: no memory.
 */
json_t *busnote_foreign_json(const struct stream *st);

#endif

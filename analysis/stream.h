/*
 * stream.h - per-gyro accounting of a received frame stream, and the sample timeline the
 * estimator reads.
 *
 * Every frame is classified exactly once:
 *   - an id of a scene gyro with a valid raw-mirror payload: a sample. The 8-bit
 *     sequence counter places it on the timeline; a jump of d > 1 records d - 1 lost
 *     samples (stored as AVAR_MISSING, never interpolated); the same counter twice in a
 *     row is a duplicate (dropped, counted). A loss of exactly 256k frames is invisible
 *     to the counter alone; the end-of-run frame's sample count catches a loss at the end.
 *   - the same id with a bad CRC: crc_errors; with a wrong length or invalid fields:
 *     bad_frames. Neither reaches the timeline (the sequence position is unknown).
 *   - the end-of-run id with a valid payload: the run's end (samples per gyro).
 *   - error frames (CAN_ERR_FLAG), remote frames, and every other id: counted, ignored.
 * Host reads (bench/readout.h; stream_set_readout()): a host that reads the device at
 * f_read != f_int. Decimated (f_read < f_int): one timeline position per read, at
 * tau0 = 1 / f_read; read j is expected to carry internal sample K(j) = floor(j r), so a
 * counter advance beyond that of the next read means lost reads: the first n with
 * K(j0 + n) - K(j0) >= the advance (mod 256) places the frame, n - 1 reads lost (r <= 128
 * keeps one read's advance below 256; more than about 255 / r reads lost in a row wrap
 * and are caught only by the end-of-run count). Reads at or above f_int: one position per
 * internal sample as above; a frame with ND = 0 and the previous counter is the same
 * sample read again: counted in stale and dropped (with ND = 1 it is a duplicate). The
 * end-of-run frame counts reads; stream_expected_len() turns that into positions.
 * A sample whose STATUS over-range bit is set is clipped by the device: it is counted as
 * saturated and stored as AVAR_MISSING, so the estimator never sees clipped values.
 * Memory: 2 bytes per sample and gyro, grown geometrically, bounded by max_samples (a
 * count from the bus never sizes an allocation beyond it).
 */
#ifndef GB_STREAM_H
#define GB_STREAM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <time.h>

#include "frame.h"

#define STREAM_MAX_GYROS 16

/** One gyro's counters and timeline. */
struct stream_gyro {
    uint32_t can_id;
    uint64_t frames;     /* valid sample frames accepted */
    uint64_t lost;       /* samples missing (sequence gaps, end-of-run shortfall) */
    uint64_t duplicates; /* repeated sequence numbers, dropped */
    uint64_t crc_errors;
    uint64_t bad_frames;           /* wrong length, invalid fields */
    uint64_t saturated;            /* over-range samples (stored as missing) */
    uint64_t stale;                /* frames with ND = 0: repeated reads of one sample (dropped), or
                                      the first read of a sample whose ND = 1 read was lost (kept) */
    int last_seq;                  /* -1 before the first frame */
    unsigned range_code, filter_m; /* from the first valid frame */
    unsigned status_seen;          /* OR of all STATUS bytes */
    int16_t last_temp;             /* TEMP_OUT counts of the last frame */
    struct timespec first_ts, last_ts;
    int16_t *counts; /* the timeline: GYRO_OUT counts or AVAR_MISSING */
    size_t n, cap;
};

/** The whole stream. */
struct stream {
    size_t ngyros;
    struct stream_gyro g[STREAM_MAX_GYROS];
    uint32_t end_id;
    uint64_t max_samples;    /* per gyro */
    bool seq_starts_at_zero; /* the sender's first counter value is 0 (gyro-sim): a first
                                frame with counter c means c samples lost before it */
    uint64_t foreign;        /* data frames with an id that is not ours */
    uint64_t error_frames;   /* CAN error frames */
    uint64_t remote_frames;
    uint64_t overflow;   /* samples refused because max_samples was reached */
    double int_rate_hz;  /* device internal rate, Hz; 0: reads = samples (the default) */
    double read_rate_hz; /* host read rate, Hz (stream_set_readout()) */
    bool ended;          /* an end-of-run frame arrived */
    struct frame_end end;
};

/**
 * stream_init() - an empty stream for the gyros with these CAN ids (11-bit, distinct).
 * Return: 0, or -EINVAL (too many gyros, bad or duplicated id, max_samples 0).
 */
int stream_init(struct stream *s, const uint32_t *ids, size_t nids, uint32_t end_id,
                uint64_t max_samples);

/** stream_free() - release the timelines; the counters stay readable. NULL does nothing. */
void stream_free(struct stream *s);

/**
 * stream_feed() - classify one frame.
 * @can_id: struct can_frame's can_id with its flag bits (CAN_EFF/RTR/ERR_FLAG).
 * @ts: receive time, or NULL.
 * Return: 0, or -ENOMEM (the timeline could not grow: the frame is counted in frames but
 * its sample is not stored; the capture should stop).
 */
int stream_feed(struct stream *s, uint32_t can_id, const uint8_t *data, uint8_t len,
                const struct timespec *ts);

/**
 * stream_finish() - at the end of the stream: when an end-of-run frame said how many
 * samples were sent, append the ones that never arrived as missing.
 * Return: 0, or -ENOMEM.
 */
int stream_finish(struct stream *s);

/**
 * stream_set_readout() - the host read @read_hz Hz a device sampling at @int_hz Hz
 * (call after stream_init(), before the first frame). Return: 0, or -EINVAL (a rate not
 * finite and > 0, or int_hz / read_hz > READOUT_MAX_RATIO).
 */
int stream_set_readout(struct stream *s, double int_hz, double read_hz);

/** stream_decimates() - true when the host reads slower than the device samples. */
bool stream_decimates(const struct stream *s);

/**
 * stream_expected_len() - timeline positions of @reads host reads: @reads when decimated
 * or without a readout, else the internal samples they returned, K(reads - 1) + 1.
 */
uint64_t stream_expected_len(const struct stream *s, uint64_t reads);

/** stream_complete() - true when every gyro has reached @samples timeline positions. */
bool stream_complete(const struct stream *s, uint64_t samples);

/** stream_gyro_index() - the index of the gyro with this 11-bit id, or -1. */
int stream_gyro_index(const struct stream *s, uint32_t id);

#endif

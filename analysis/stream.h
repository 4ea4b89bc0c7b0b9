/*
 * stream.h - per-gyro accounting of a received frame stream, and the sample timeline the
 * estimator reads.
 *
 * Every frame is classified exactly once:
 *   - an id of a scene gyro with a valid raw-mirror payload: a sample (11-bit, or 29-bit
 *     with CAN_EFF_FLAG: a raw gyro's id is looked for before an ARI's). The 8-bit
 *     sequence counter places it on the timeline; a jump of d > 1 records d - 1 lost
 *     samples (stored as AVAR_MISSING, never interpolated); the same counter twice in a
 *     row is a duplicate (dropped, counted). A loss of exactly 256k frames is invisible
 *     to the counter alone; the end-of-run frame's sample count catches a loss at the end.
 *     A counter 1..STREAM_LATE_WINDOW (16) steps behind the last one is a late frame
 *     (reordered): counted in duplicates and dropped, so an adjacent swap counts one lost
 *     and one duplicate, never a sample out of place (without the window it read as 255
 *     lost); a loss of 240..255 frames in a row is then read as late frames plus a
 *     counter wrap, and the end-of-run count adds its 256 missing. Not when decimated.
 *   - the same id with a bad CRC: crc_errors; with a wrong length or invalid fields:
 *     bad_frames. Neither reaches the timeline (the sequence position is unknown).
 *   - the end-of-run id with a valid payload: the run's end (samples per gyro).
 *   - a raw gyro's housekeeping id (stream_set_housekeeping()): its hk_* counters.
 *   - a J1939 ARI (29-bit id, PGN 61482) from the source address of a gyro set with
 *     stream_set_ari(): a sample of that gyro's axis, in counts of 1/128 deg/s
 *     (j1939_rate_counts(): raw - 32000), whatever the priority. ARI has no sequence
 *     counter: positions come from receive times (below) and the end-of-run count.
 *     FOM 2 (error, over-range) or an error indicator: saturated, stored as missing;
 *     not available (FOM 3): bad_frames, stored as missing (the position is known);
 *     FOM 1: kept (fom_seen says so); a length other than 8: bad_frames, no position.
 *   - error frames (CAN_ERR_FLAG), remote frames, and every other id: counted, ignored;
 *     the first STREAM_FOREIGN_IDS foreign ids are also counted one by one, with their
 *     first and last receive times (foreign_ids; the rest in foreign_other).
 * Host reads (core/readout.h; stream_set_readout()): a host that reads the device at
 * f_read != f_int. Decimated (f_read < f_int): one timeline position per read, at
 * tau0 = 1 / f_read; read j is expected to carry internal sample K(j) = floor(j r), so a
 * counter advance beyond that of the next read means lost reads: the first n with
 * K(j0 + n) - K(j0) >= the advance (mod 256) places the frame, n - 1 reads lost (r <= 128
 * keeps one read's advance below 256; more than about 255 / r reads lost in a row wrap
 * and are caught only by the end-of-run count). Reads at or above f_int: one position per
 * internal sample as above; a frame with ND = 0 and the previous counter is the same
 * sample read again: counted in stale and dropped (with ND = 1 it is a duplicate). The
 * end-of-run frame counts reads; stream_expected_len() turns that into positions.
 *
 * ARI losses by receive time, when ari_period_s > 0 (the sender's period assumed: tau0 /
 * speed; 0 for an unpaced sender, whose times say nothing). The frames' own timing is
 * checked against it: the median of a gyro's first STREAM_ARI_LEARN (32) receive
 * intervals is period_seen_s; when the assumed period is not within 25 % of it (a capture
 * analyzed with a --speed it was not sent at), the gap slots placed so far are removed
 * and period_seen_s is used from then on (period_from_frames; the report says so), so a
 * wrong --speed never turns every frame into a gap. A receive-time gap dt > 1.5
 * periods puts round(dt / period) - 1 missing samples before the frame (lost,
 * lost_by_time). A paced sender with absolute deadlines (gyro-sim) catches up after a
 * stall with frames back to back: each frame that follows such a gap within 0.5 period
 * of the previous one is a late sample, not a new position: it takes back one missing
 * slot (late; lost and lost_by_time go down by one), the frames since the gap filling
 * its slots in arrival order from the first, the slots not taken back staying missing at
 * its end - no value is ever invented. A gap of < 1.5 periods is never a loss.
 * stream_finish() then settles the gaps against the end-of-run count: when fewer frames
 * are missing (samples sent - frames received) than the gaps hold, the sender was late,
 * not lossy - every gap slot is removed (gaps_undone; lost and lost_by_time go down)
 * and the real shortfall, if any, appended at the end as for raw frames; otherwise (or
 * without an end-of-run frame) the gap slots stay as missing samples. Until then a gap
 * slot holds a private marker, not AVAR_MISSING: read the timeline after stream_finish().
 * Without receive times (ts NULL) only the end-of-run count finds losses.
 * A sample whose STATUS over-range bit is set is clipped by the device: it is counted as
 * saturated and stored as AVAR_MISSING, so the estimator never sees clipped values.
 * Memory: 2 bytes per sample and gyro, grown geometrically, bounded by max_samples (a
 * count from the bus never sizes an allocation beyond it); an ARI gyro's timeline may hold
 * as many receive-time gap slots again (2 max_samples positions; a gap is cut to fit).
 */
#ifndef GB_STREAM_H
#define GB_STREAM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <time.h>

#include "core/frame.h"

#define STREAM_MAX_GYROS   16
#define STREAM_LATE_WINDOW 16 /* counter steps back of a late (reordered) frame */
#define STREAM_FOREIGN_IDS 16 /* foreign ids counted one by one (stream.foreign_ids) */
#define STREAM_ARI_LEARN   32 /* ARI receive intervals whose median is the sender's period */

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
    bool ari;                      /* a J1939 ARI axis (stream_set_ari()) */
    bool batch;                    /* CAN FD batch frames (stream_set_batch()) */
    uint64_t batch_frames;         /* batch: valid CAN FD frames (frames counts samples) */
    unsigned ari_axis;             /* J1939_PITCH/ROLL/YAW */
    unsigned fom_seen;             /* ARI: OR of 1 << FOM of the samples */
    uint64_t lost_by_time;         /* ARI: of lost, found by receive-time gaps */
    uint64_t late;                 /* ARI: late frames that took a missing slot back */
    uint64_t gaps_undone;          /* ARI: gap slots removed by stream_finish() */
    uint64_t pending;              /* ARI: missing slots of the last gap, reclaimable */
    double period_s;               /* ARI: the period the gaps are judged by (0: none yet) */
    double period_seen_s;          /* ARI: the median of the first STREAM_ARI_LEARN receive
                                      intervals; 0 until they are in */
    bool period_from_frames;       /* ARI: period_s is period_seen_s, as the assumed one
                                      (ari_period_s) disagreed with it by more than 25 % */
    double learn_dt[STREAM_ARI_LEARN];
    unsigned nlearn;
    size_t gap_at;     /* ARI: timeline index of that gap's first slot */
    uint64_t gap_late; /* ARI: late frames placed in it so far */
    struct timespec first_ts, last_ts;
    int64_t count_sum; /* raw: sum of the GYRO_OUT counts of the samples accepted (clipped
                          ones included), for the ANGL_OUT check */
    /* housekeeping frames (stream_set_housekeeping()) */
    uint32_t hk_id; /* its id (CAN_EFF_FLAG for 29-bit); has_hk says if any */
    bool has_hk;
    uint64_t hk_frames;                    /* valid housekeeping frames */
    uint64_t hk_crc_errors;                /* bad CRC */
    uint64_t hk_bad_frames;                /* wrong length, reserved bits set */
    uint64_t hk_unaligned;                 /* frames whose counter is not that of the last raw frame
                                              (or a decimating host): no angle check across them */
    unsigned hk_supply_min, hk_supply_max; /* SUPPLY_OUT counts (1.8315 mV) */
    unsigned hk_aux;                       /* AUX_ADC counts (0.6105 mV) of the last frame */
    unsigned hk_angl_last;                 /* ANGL_OUT counts (0.03663 deg) of the last frame */
    int64_t hk_angl_advance; /* ANGL_OUT's advance from the first frame to the last, unwrapped
                                (each step taken in -8192..8191 counts), counts */
    int64_t hk_sum_first, hk_sum_last;    /* count_sum at the first and the last frame */
    uint64_t hk_lost_first, hk_lost_last; /* lost at the first and the last frame */
    int16_t *counts;                      /* the timeline: GYRO_OUT counts or AVAR_MISSING */
    size_t n, cap;
};

/** A foreign id seen (stream.foreign_ids). */
struct stream_foreign {
    uint32_t id; /* with CAN_EFF_FLAG for 29-bit */
    bool fd;     /* seen as a CAN FD frame */
    uint64_t frames;
    bool has_ts;
    struct timespec first_ts, last_ts;
};

/** The whole stream. */
struct stream {
    size_t ngyros;
    struct stream_gyro g[STREAM_MAX_GYROS];
    uint32_t end_id;
    uint64_t max_samples;    /* per gyro */
    double ari_period_s;     /* ARI sender's period, s; 0: no loss detection by time */
    bool seq_starts_at_zero; /* the sender's first counter value is 0 (gyro-sim): a first
                                frame with counter c means c samples lost before it */
    uint64_t foreign;        /* data frames with an id that is not ours */
    struct stream_foreign foreign_ids[STREAM_FOREIGN_IDS]; /* the first ones seen, by id */
    size_t nforeign_ids;
    uint64_t foreign_other; /* foreign frames of ids beyond the table */
    uint64_t fed;           /* every frame fed (stream_feed(), stream_feed_fd()) */
    uint64_t error_frames;  /* CAN error frames */
    uint64_t remote_frames;
    uint64_t overflow;   /* samples refused because max_samples was reached */
    double int_rate_hz;  /* device internal rate, Hz; 0: reads = samples (the default) */
    double read_rate_hz; /* host read rate, Hz (stream_set_readout()) */
    bool ended;          /* an end-of-run frame arrived */
    struct frame_end end;
};

/**
 * stream_init() - an empty stream for the gyros with these CAN ids: raw-mirror ids
 * (11-bit, not end_id, or 29-bit with CAN_EFF_FLAG; distinct), or J1939 ARI ids (29-bit,
 * PGN 61482) with CAN_EFF_FLAG set (several gyros share one; stream_set_ari() then names
 * each one's axis).
 * Return: 0, or -EINVAL (too many gyros, bad or duplicated id, max_samples 0).
 */
int stream_init(struct stream *s, const uint32_t *ids, size_t nids, uint32_t end_id,
                uint64_t max_samples);

/**
 * stream_set_ari() - gyro @i (initialised with the 29-bit ARI id CAN_EFF_FLAG |
 * j1939_id(priority, J1939_PGN_ARI, sa)) is the @axis (J1939_PITCH/ROLL/YAW) of the ARI
 * from that source address. Its timeline holds counts of 1/128 deg/s.
 * Return: 0, or -EINVAL (@i out of range, not an ARI id, axis > 2, or another gyro
 * already has this source address and axis).
 */
int stream_set_ari(struct stream *s, size_t i, unsigned axis);

/**
 * stream_set_batch() - raw gyro @i sends CAN FD batch frames (format = fd-batch,
 * frame.h) on its id: each valid frame's k samples go on the timeline as k raw frames
 * with counters seq, seq + 1, ... (the same gap, duplicate and over-range rules; frames
 * counts samples, batch_frames the CAN FD frames); a bad CRC is one crc_error, a bad
 * length or field one bad_frame (k samples' positions unknown until the next frame).
 * Return: 0, or -EINVAL (@i out of range, an ARI gyro).
 */
int stream_set_batch(struct stream *s, size_t i);

/**
 * stream_set_housekeeping() - raw gyro @i also sends housekeeping frames (frame.h) on
 * @id (11-bit, or CAN_EFF_FLAG | 29-bit). Each valid one updates the hk_* counters: supply
 * min/max, AUX_ADC and ANGL_OUT; its counter must equal the gyro's last raw frame's
 * (gyro-sim sends it right after that frame), else hk_unaligned counts it.
 * Return: 0, or -EINVAL (@i out of range, an ARI gyro, a bad id).
 */
int stream_set_housekeeping(struct stream *s, size_t i, uint32_t id);

/**
 * stream_hk_angle_check() - ANGL_OUT against the integral of the received GYRO_OUT
 * counts, between the first and the last housekeeping frame of @g: *@advance_deg =
 * hk_angl_advance x 0.03663 deg, *@integral_deg = (hk_sum_last - hk_sum_first) x @lsb_dps x
 * @tau0_s (the device's internal sample period), both may be NULL.
 * Return: advance - integral in deg; NaN when not available: fewer than 2 housekeeping
 * frames, a sample lost between them, or an unaligned frame. ANGL_OUT floors, so an
 * exact device gives |difference| < 0.03663 deg (one ANGL_OUT LSB).
 */
double stream_hk_angle_check(const struct stream_gyro *g, double lsb_dps, double tau0_s,
                             double *advance_deg, double *integral_deg);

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
 * stream_feed_fd() - classify one CAN FD frame: on an fd-batch gyro's id (stream_set_batch())
 * as stream_feed(); any other is foreign (the other formats are classic CAN).
 * Return: as stream_feed().
 */
int stream_feed_fd(struct stream *s, uint32_t can_id, const uint8_t *data, uint8_t len,
                   const struct timespec *ts);

/**
 * stream_finish() - at the end of the stream: settle the ARI gyros' receive-time gaps
 * (above); when an end-of-run frame said how many samples were sent, append the ones
 * that never arrived as missing.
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

/**
 * stream_complete() - true when every gyro has reached @samples timeline positions (ARI
 * gyros: @samples frames received, as their positions may hold gaps still to be undone).
 */
bool stream_complete(const struct stream *s, uint64_t samples);

/**
 * stream_scene_frames() - the frames fed that belong to the scene (its gyros' ids, valid
 * or not, their housekeeping and the end-of-run id): every frame but the foreign, error and
 * remote ones. A capture's timers count these, so other traffic cannot keep it alive.
 */
uint64_t stream_scene_frames(const struct stream *s);

/**
 * stream_gyro_index() - the index of the raw gyro with this id (11-bit, or CAN_EFF_FLAG |
 * 29-bit), or -1.
 */
int stream_gyro_index(const struct stream *s, uint32_t id);

#endif

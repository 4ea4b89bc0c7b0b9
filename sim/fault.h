/*
 * fault.h - seeded fault injection on gyro-sim's frames, applied per read before sending
 * (gyro-sim --fault SPEC). Pure: no clock, no socket; the same spec, seed and frames give
 * the same output, frame for frame.
 *
 * SPEC is a comma-separated list (--fault may be repeated):
 *   drop=P        each raw-mirror frame dropped with probability P (0..1)
 *   burst=L@K     the raw-mirror frames of reads K .. K+L-1 dropped (every gyro): a loss
 *                 of 256 in a row is invisible to the 8-bit counter; the end-of-run count
 *                 finds it
 *   dup=P         each raw-mirror frame sent twice with probability P
 *   reorder=P     with probability P a raw-mirror frame is held back and sent after the
 *                 same gyro's frame of the next read (adjacent swap; not while one is held)
 *   corrupt=P     with probability P one payload bit (of 64, uniform) flipped after the
 *                 CRC was computed: the CRC-8 detects every single-bit error
 *   stuck=G@K+N   gyro G (scene name) repeats its frame of read K-1 for reads K .. K+N-1:
 *                 the same words and sequence counter with ND = 0 (CRC recomputed)
 *   errframes=N   N error frames (CAN_ERR_FLAG | CAN_ERR_CRTL, RX warning) spread evenly
 *                 over the run, one after read floor((j + 1) reads / (N + 1)), j < N
 *   foreign=P     after each read, with probability P one frame with an id no scene frame
 *                 uses (the highest free 11-bit id), 8 random bytes
 * Faults touch raw-mirror frames (11-bit gyro ids) only: J1939 ARI frames and the
 * end-of-run frame pass unchanged. Each probabilistic fault draws its own uniform per
 * frame (a fixed number of draws per frame, whatever fires), from a gsl mt19937 seeded
 * with the run seed XOR FAULT_SEED_SALT; one frame takes the faults in the order burst,
 * drop, stuck, corrupt, dup, reorder.
 * Counts (struct fault_counts) are what was done, for comparison with the analyzer's.
 */
#ifndef GB_FAULT_H
#define GB_FAULT_H

#include <stddef.h>
#include <stdint.h>

#include "sim/simrun.h"

#define FAULT_NAME_MAX  64
#define FAULT_MAX_IDS   16              /* gyro ids with a held (reordered) frame */
#define FAULT_SEED_SALT 0x6661756C74ULL /* "fault" */
#define FAULT_ERR_MSG   256

/** What to inject (fault_parse()); all 0: nothing. */
struct fault_spec {
    double drop, dup, reorder, corrupt, foreign; /* probabilities per frame (foreign: per read) */
    uint64_t burst_len, burst_at;                /* reads burst_at .. burst_at + len - 1 */
    char stuck_gyro[FAULT_NAME_MAX];             /* "" none */
    uint32_t stuck_id;                           /* its CAN id, set by the caller */
    uint64_t stuck_at, stuck_len;
    uint64_t errframes;
};

/** What was injected. */
struct fault_counts {
    uint64_t dropped; /* by drop= */
    uint64_t burst;   /* by burst= */
    uint64_t duplicated, reordered, corrupted;
    uint64_t stuck; /* frames sent stuck */
    uint64_t error_frames, foreign;
};

struct fault;

/**
 * fault_parse() - add the faults of @text (see above) to @spec (keep earlier ones).
 * Return: 0, or -EINVAL with @err saying which item is wrong.
 */
int fault_parse(const char *text, struct fault_spec *spec, char *err, size_t errsz);

/** fault_active() - true when @spec injects anything. */
int fault_active(const struct fault_spec *spec);

/**
 * fault_create() - an injector for a run of @reads reads, with @seed (the run's), the
 * scene's 11-bit @ids in use (gyro ids and the end-of-run id: the foreign id avoids them).
 * Return: the injector, or NULL with errno EINVAL (no free id, a bad probability) or ENOMEM.
 */
struct fault *fault_create(const struct fault_spec *spec, uint64_t seed, uint64_t reads,
                           const uint32_t *ids, size_t nids);

/** fault_destroy() - free; NULL does nothing. */
void fault_destroy(struct fault *f);

/* Frames out per read of n frames in: 2 per frame (dup), a held one per id, foreign, error. */
#define FAULT_OUT_MAX(n) (2 * (n) + FAULT_MAX_IDS + 2)

/**
 * fault_apply() - the frames to send for read @k (reads in order, from 0) in place of
 * its @n frames @in: into @out (FAULT_OUT_MAX(n) long), *@nout of them. An error frame
 * has CAN_ERR_FLAG in its id (extended false, len 8).
 * Return: 0, or -EINVAL (reads out of order, more than FAULT_MAX_IDS gyro ids held).
 */
int fault_apply(struct fault *f, uint64_t k, const struct simrun_frame *in, size_t n,
                struct simrun_frame *out, size_t *nout);

/**
 * fault_flush() - after the last read: the frames still held back by reorder= (at most
 * FAULT_MAX_IDS) into @out, *@nout of them.
 */
void fault_flush(struct fault *f, struct simrun_frame *out, size_t *nout);

/** fault_counts() - what has been injected so far. */
const struct fault_counts *fault_counts(const struct fault *f);

/** fault_format_counts() - "dropped 3, burst 0, ..." into @buf (always NUL-terminated). */
void fault_format_counts(const struct fault_counts *c, char *buf, size_t size);

#endif

/*
 * capture.h - live capture from a CAN_RAW socket into a stream (stream.h).
 *
 * Receives in recvmmsg batches with kernel timestamps and feeds every frame to the
 * stream. Stops when the end-of-run frame arrives, when every gyro has @samples samples,
 * when no frame came for @idle_ms after the first one, when none came at all within
 * @start_ms, when *@stop becomes non-zero (a signal handler's flag), or when the batch
 * hook fails. The descriptor is the caller's (injectable: a test can hand in any socket).
 * Hooks (optional, NULL: none), called with @arg: on_batch with every received batch
 * before it is fed to the stream (the --save log; a non-zero return, a negative errno,
 * stops the capture after that batch is fed: end CAPTURE_HOOK_FAILED); on_tick after
 * every pass of the loop (each batch, or each CAPTURE_POLL_MS without one: progress).
 */
#ifndef GB_CAPTURE_H
#define GB_CAPTURE_H

#include <signal.h>
#include <stdint.h>

#include "core/cansock.h"
#include "analysis/stream.h"

/** Why a capture ended. */
enum capture_end {
    CAPTURE_END_FRAME = 0, /* end-of-run frame */
    CAPTURE_COMPLETE,      /* all samples counted */
    CAPTURE_IDLE,          /* the bus went quiet */
    CAPTURE_NO_START,      /* nothing arrived */
    CAPTURE_STOPPED,       /* signal */
    CAPTURE_HOOK_FAILED,   /* on_batch failed (e.g. the --save file could not be written) */
};

struct capture_stats;

/** Capture settings. */
struct capture_options {
    uint64_t samples; /* expected per gyro (0: unknown) */
    int idle_ms;      /* > 0 */
    int start_ms;     /* > 0 */
    int (*on_batch)(void *arg, const struct cansock_frame *fr, int n);
    void (*on_tick)(void *arg, const struct stream *st, const struct capture_stats *cs);
    void *arg;
};

/** Capture figures. */
struct capture_stats {
    uint64_t frames;  /* all frames received */
    uint64_t batches; /* recvmmsg calls that returned frames */
    uint64_t odd;     /* messages that were not classic CAN frames */
    enum capture_end end;
};

/**
 * capture_end_name() - "end-of-run frame", "complete", "idle", "no frames", "stopped",
 * "save failed".
 */
const char *capture_end_name(enum capture_end e);

/**
 * capture_run() - receive into @st until one of the stop conditions.
 * Return: 0, or a negative errno from the socket (-ENETDOWN when the interface went
 * down, ...), -ENOMEM, or on_batch's error (cs->end CAPTURE_HOOK_FAILED); what was
 * received so far stays in @st either way.
 */
int capture_run(int fd, struct stream *st, const struct capture_options *opt,
                volatile sig_atomic_t *stop, struct capture_stats *cs);

#endif

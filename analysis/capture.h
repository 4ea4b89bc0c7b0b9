/*
 * capture.h - live capture from a CAN_RAW socket into a stream (stream.h).
 *
 * Receives in recvmmsg batches with kernel timestamps and feeds every frame to the
 * stream. Stops when the end-of-run frame arrives, when every gyro has @samples samples,
 * when no frame of the scene came for @idle_ms after the first one, when none came at all
 * within @start_ms (both timers count the scene's frames only, stream_scene_frames():
 * other traffic on the bus neither starts nor extends the capture), when *@stop becomes non-zero (a
 * signal handler's flag), or when the batch hook fails. The descriptor is the caller's (injectable:
 * a test can hand in any socket). Hooks (optional, NULL: none), called with @arg: on_batch with
 * every received batch before it is fed to the stream (the --save log; a non-zero return, a
 * negative errno, stops the capture after that batch is fed: end CAPTURE_HOOK_FAILED); on_tick
 * after every pass of the loop (each batch, or each CAPTURE_POLL_MS without one: progress).
 *
 * capture_live() is gyro-analyze's live capture around that loop: it opens the socket
 * (and the --save log), signals the ready descriptor, shows the progress line, watches
 * the controller's state and says on stderr how the capture went.
 */
#ifndef GB_CAPTURE_H
#define GB_CAPTURE_H

#include <signal.h>
#include <stdint.h>

#include "core/canif.h"
#include "core/cansock.h"
#include "core/scene.h"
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
    uint64_t frames;       /* all frames received */
    uint64_t scene_frames; /* of them, the scene's (stream_scene_frames()) */
    uint64_t batches;      /* recvmmsg calls that returned frames */
    uint64_t odd;          /* messages that were not classic CAN frames */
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

/** A live capture's settings (gyro-analyze --iface and the options that go with it). */
struct capture_live_options {
    const char *iface;
    int rcvbuf;       /* socket receive buffer, bytes */
    int ready_fd;     /* one byte written to it (and closed) once the socket is bound; -1 */
    int idle_ms;      /* > 0 */
    int start_ms;     /* > 0 */
    const char *save; /* every frame received into this candump -L log (savelog.h); NULL */
    int progress;     /* 1: the progress line even when stderr is not a terminal */
    int quiet;        /* no summary lines, no progress line unless @progress */
};

/** What a live capture leaves for the report. */
struct capture_result {
    int64_t drops;            /* frames the socket dropped (cansock_drops()) */
    struct canif_status ctrl; /* the controller's state at the end (CANIF_STATE_NA: none) */
    const char *partial;      /* why the capture was cut short ("SIGINT", "save failed"), NULL */
};

/** capture_live()'s outcome: the values are gyro-analyze's exit statuses but the last. */
enum capture_status {
    CAPTURE_OK = 0,
    CAPTURE_IO_ERROR = 3,   /* the socket failed, nothing arrived, or --save failed */
    CAPTURE_PARTIAL = 4,    /* stopped by a signal (*@stop): what arrived is analyzed */
    CAPTURE_UNREADABLE = 5, /* the socket or the --save file could not be opened: no data */
};

/**
 * capture_live() - capture @sc's frames live into @st as @opt says, until one of the stop
 * conditions of capture_run() (*@stop: the signal that stopped it, or 0). Messages on
 * stderr (prefix "gyro-analyze: "): a socket or --save error, the controller's state when
 * it is not error-active, the summary unless quiet, a stop by signal. @res is written
 * (drops, controller, partial) unless CAPTURE_UNREADABLE is returned.
 * Return: an enum capture_status.
 */
int capture_live(const struct capture_live_options *opt, const struct scene *sc, struct stream *st,
                 volatile sig_atomic_t *stop, struct capture_result *res);

/**
 * capture_ready() - tell the process waiting on @fd that the source is open: one byte
 * written, then @fd closed. Nothing when @fd < 0.
 */
void capture_ready(int fd);

#endif

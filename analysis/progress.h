/*
 * progress.h - one progress line on stderr during a live capture, rewritten in place:
 *
 *   \rframes 61440 | samples X 30720 Y 30720 of 30720 | lost 0 | 1024 frames/s |
 *    elapsed 0:30 | remaining 0:00
 *
 * (one line). "samples" are timeline positions per gyro (received or lost), "of" the
 * scene's sample count; "lost" the lost samples of all gyros; "frames/s" the frames
 * received per second since the previous line; "elapsed" since the capture started
 * (m:ss, or h:mm:ss); "remaining" the time the slowest gyro needs for the rest of its
 * samples at its rate so far ("?" before its first sample or without a sample count).
 * gyro-analyze shows it when stderr is a terminal (isatty) and --quiet is not given, or
 * with --progress; never in a pipe otherwise. At most PROGRESS_PERIOD_MS apart.
 */
#ifndef GB_PROGRESS_H
#define GB_PROGRESS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "analysis/capture.h"
#include "analysis/stream.h"

#define PROGRESS_PERIOD_MS 500 /* 2 lines per second at most */

/** What one line shows. */
struct progress_view {
    uint64_t frames; /* all frames received */
    size_t ngyros;
    const char *const *names; /* gyro names, ngyros of them */
    const uint64_t *samples;  /* per gyro: timeline positions */
    uint64_t expected;        /* samples per gyro the scene sends (0: unknown) */
    uint64_t lost;            /* lost samples, all gyros */
    double frame_rate;        /* frames/s */
    double elapsed_s;         /* since the start */
};

/** The printer's state. Caller-owned. */
struct progress {
    FILE *f;
    const char *const *names;
    uint64_t expected;
    int64_t start_ms, last_ms; /* last_ms < 0: nothing shown yet */
    uint64_t last_frames;
    size_t last_len; /* of the line shown, for blanking a shorter one */
};

/**
 * progress_format() - the line for @v into @buf, starting with '\r', without a newline.
 * Pure. Return: its length, or -ENOSPC (@buf too small), -EINVAL.
 */
int progress_format(const struct progress_view *v, char *buf, size_t size);

/** progress_init() - a printer to @f for gyros @names; @now_ms: the capture's start. */
void progress_init(struct progress *p, FILE *f, const char *const *names, uint64_t expected,
                   int64_t now_ms);

/**
 * progress_update() - show the line for @st and @cs when PROGRESS_PERIOD_MS have passed
 * since the last one (or @force). Return: 1 a line was written, 0 not yet.
 */
int progress_update(struct progress *p, const struct stream *st, const struct capture_stats *cs,
                    int64_t now_ms, int force);

/** progress_end() - end the line (a newline) when one was shown. */
void progress_end(struct progress *p);

#endif

/*
 * logread.h - a can-utils log file (candump -L) into a stream (stream.h).
 *
 * Lines are parsed by canlog.h; comment, blank and DROPCOUNT lines are skipped and
 * counted; error and remote frames go to the stream's counters; CAN FD frames are counted
 * (fd_frames) and fed through stream_feed_fd() (fd-batch gyros; others are foreign). A malformed
 * line stops the read with a message naming the file and line; what was read before it stays in the
 * stream.
 */
#ifndef GB_LOGREAD_H
#define GB_LOGREAD_H

#include <stdint.h>
#include <stdio.h>

#include "stream.h"

#define LOGREAD_LINE_MAX 4096 /* longer lines are malformed */

/** Reading figures. */
struct logread_stats {
    uint64_t lines;
    uint64_t frames;
    uint64_t skipped; /* comments, blank lines, DROPCOUNT */
    uint64_t fd_frames;
};

/**
 * logread_stream() - read every line of @f (named @name in messages) into @st.
 * Return: 0; -EINVAL a malformed line (@err: "NAME:LINE: why"); -EIO a read error;
 * -ENOMEM.
 */
int logread_stream(FILE *f, const char *name, struct stream *st, struct logread_stats *ls,
                   char *err, size_t errsz);

#endif

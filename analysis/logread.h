/*
 * logread.h - a can-utils log file (candump -L) into a stream (stream.h).
 *
 * Lines are read through core/infile.h's block reader (struct infile_lines), at most
 * LOGREAD_LINE_MAX bytes each (a longer line is an error at its number, found without buffering the
 * rest of it); they are parsed by canlog.h; comment, blank and DROPCOUNT lines are skipped and
 * counted; error and remote frames go to the stream's counters; CAN FD frames are counted
 * (fd_frames) and fed through stream_feed_fd() (fd-batch gyros; others are foreign). A malformed
 * line stops the read with a message naming the file and line; what was read before it stays in the
 * stream.
 * One exception: a malformed last line without its '\n' is a write cut short (a writer
 * killed mid-write, a full disk): it is not fed, it is counted in truncated, and the read
 * succeeds (the caller warns). A cut that still parses (data cut at a byte boundary) is
 * read as the short frame it is (a gyro's: a bad frame). savelog.h never writes either.
 */
#ifndef GB_LOGREAD_H
#define GB_LOGREAD_H

#include <signal.h>
#include <stdint.h>
#include <stdbool.h>
#include <stdio.h>

#include "analysis/stream.h"

#define LOGREAD_LINE_MAX 4096 /* longer lines are malformed */

/** Reading figures. */
struct logread_stats {
    uint64_t lines;
    uint64_t frames;
    uint64_t skipped; /* comments, blank lines, DROPCOUNT */
    uint64_t fd_frames;
    uint64_t truncated; /* 1: the last line was cut (no '\n', malformed) and left out */
    /* timestamps: a frame stamped before the one before it (backwards), or more than
       LOGREAD_JUMP_S after it (a jump); the line of the first of each, 0: none */
    uint64_t ts_backwards, ts_jumps;
    uint64_t first_backwards_line, first_jump_line;
    double last_ts; /* the last frame's, s */
};

#define LOGREAD_JUMP_S 86400.0 /* a step forward beyond a day is a timestamp jump */

/**
 * logread_stream() - read every line of @f (named @name in messages) into @st.
 * Timestamps going backwards or jumping forward are counted (ls->ts_*), not refused.
 * A Vector ASC log (its "date ..." / "base hex timestamps ..." header) is refused with
 * -EINVAL and a message naming it and the conversion (can-utils asc2log).
 * Return: 0; -EINVAL a malformed line (@err: "NAME:LINE: why"); -EIO a read error;
 * -ENOMEM.
 */
int logread_stream(FILE *f, const char *name, struct stream *st, struct logread_stats *ls,
                   char *err, size_t errsz);

/**
 * logread_stream_until() - logread_stream(), stopping before the next line once *@stop
 * is set (a signal; @stop NULL: never): the lines read stay in @st, ls->lines counts them.
 * Return: as logread_stream(), or -EINTR when stopped.
 */
int logread_stream_until(FILE *f, const char *name, struct stream *st, struct logread_stats *ls,
                         const volatile sig_atomic_t *stop, char *err, size_t errsz);

/**
 * logread_ts_note() - the timestamp warning of @ls in words into @buf ("NAME: timestamps
 * go backwards 3 times (first at NAME:17), jump forward by more than a day 1 time (first at
 * NAME:40): times between them are not the sender's"), or "" when there is none.
 * Return: true when there is one.
 */
bool logread_ts_note(const char *name, const struct logread_stats *ls, char *buf, size_t size);

#endif

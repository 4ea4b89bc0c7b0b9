/*
 * savelog.h - the raw capture saved as it arrives (gyro-analyze --save FILE), in
 * can-utils' exact "candump -L" format (canlog.h):
 *
 *   (1700000000.123456) vcan0 250#55BF2280140007C3
 *
 * ten-digit seconds and six fractional digits of the kernel receive time (a frame without
 * one gets the time it is saved at, as candump does), the interface name, the frame.
 * Every frame received is saved: gyro, foreign, error (2000xxxx#...) and remote frames.
 * Durability: each recvmmsg batch is formatted into one buffer and handed to the kernel
 * with write(2) (no stdio buffer), so a process killed at any point (SIGKILL) leaves a
 * log complete up to its last batch, made of whole lines. A write that fails after part
 * of a batch went out (a full disk) is cut back to the last whole batch (ftruncate; where
 * the file cannot be truncated, e.g. a device, the tail may be a cut line, which
 * logread.h tolerates at the very end).
 * The file is opened (created, truncated) before the capture, so an unwritable path is
 * reported before the first frame.
 */
#ifndef GB_SAVELOG_H
#define GB_SAVELOG_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>
#include <time.h>

#include "core/canlog.h"
#include "core/cansock.h"

#define SAVELOG_BUF (CANSOCK_BATCH * CANLOG_LINE_MAX) /* one batch's lines, at most */

/** An open save file. Caller-owned (the buffer is inside: about 16 KiB). */
struct savelog {
    int fd;
    const char *path;              /* for messages; the caller's string */
    char iface[CANLOG_IFNAME_MAX]; /* written on every line */
    uint64_t frames;               /* frames saved */
    uint64_t bytes;                /* bytes in the file: whole batches only */
    char buf[SAVELOG_BUF];
};

/**
 * savelog_format() - the candump -L lines of @n frames (struct can_frame ids with their
 * EFF/RTR/ERR flags) received on @iface into @buf; a frame with a zero timestamp gets
 * @now. Pure.
 * Return: the bytes written (no NUL), -ENOSPC if @size is too small, -EINVAL a frame or
 * the interface name that canlog_format() refuses.
 */
ssize_t savelog_format(const char *iface, const struct cansock_frame *fr, int n,
                       const struct timespec *now, char *buf, size_t size);

/**
 * savelog_open() - create (truncate) @path for @iface's frames.
 * Return: 0, -EINVAL (a bad interface name), or -errno of open(2) (-EACCES, -ENOENT, ...).
 */
int savelog_open(struct savelog *sl, const char *path, const char *iface);

/**
 * savelog_write() - append a batch of @n frames with one write(2) (repeated only when
 * the kernel took part of it).
 * Return: 0, or -errno (-ENOSPC a full disk, -EIO, ...): the file then ends with the
 * previous batch where it could be truncated.
 */
int savelog_write(struct savelog *sl, const struct cansock_frame *fr, int n);

/**
 * savelog_close() - close the file. NULL, or a log already closed (or never opened), does
 * nothing. Return: 0, or -errno of close(2).
 */
int savelog_close(struct savelog *sl);

#endif

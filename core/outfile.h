/*
 * outfile.h - the programs' output files, written safely (issue 13).
 *
 * Every file a program writes for the user (--report, --junit, --avar-out, --decode-out,
 * the --plot directory's files, gyro-sim --truth, gyro-bench's tables) goes through here:
 *   "-"                   standard output (where the option allows it), flushed and checked
 *   a missing path or a   written to PATH.tmp (created exclusively, never through a link,
 *   regular file          mode 0666 & ~umask; a stale regular PATH.tmp is removed first),
 *                         fsync'd, then renamed over PATH: a reader sees the old file or
 *                         the whole new one, never half of it; on any error PATH.tmp is
 *                         removed and PATH is left as it was
 *   a character device    written in place, directly (no temporary file, no rename): the
 *   or a FIFO             node is never replaced; /dev/null discards, /dev/full fails with
 *                         ENOSPC; a FIFO is opened without blocking: no reader is -ENXIO
 *   a symbolic link       refused (-ELOOP): neither followed nor replaced; give the path
 *                         it points to (a link could aim a root run at any file)
 *   anything else         refused: a directory (-EISDIR), a socket or block device
 *                         (-ENOTSUP)
 * Every write, the flush, the fsync and the close are checked; the first failure's errno
 * is what outfile_commit() returns (a full device: -ENOSPC), so a program exits non-zero
 * with a message naming the path (outfile_strerror() words the refusals).
 */
#ifndef GB_OUTFILE_H
#define GB_OUTFILE_H

#include <limits.h>
#include <stdbool.h>
#include <stdio.h>

/* An output file being written: fill it through @f, then outfile_commit() or _abort(). */
struct outfile {
    FILE *f;          /* where to write (fprintf, fwrite, ...) */
    const char *path; /* the caller's path (not copied: it must outlive the outfile) */
    int fd;           /* the open descriptor, -1 for stdout */
    int err;          /* the first write error, -errno, or 0 */
    bool atomic;      /* writing tmp, renamed over path at commit */
    char tmp[PATH_MAX + 8];
};

/**
 * outfile_open() - start writing @path (see the rules above; "-" is stdout).
 * Return: 0 (@of->f is ready), or -errno: -ELOOP a symbolic link, -EISDIR a directory,
 * -ENOTSUP another kind of file, -ENXIO a FIFO without a reader, -ENAMETOOLONG, -EEXIST
 * a PATH.tmp that is not a regular file (left alone), or the error of creating it.
 */
int outfile_open(struct outfile *of, const char *path);

/**
 * outfile_commit() - finish @of: flush, check every write, fsync and close; rename the
 * temporary file over the path (atomic mode). @of is released either way.
 * Return: 0, or the first failure's -errno (the temporary file is then removed).
 */
int outfile_commit(struct outfile *of);

/** outfile_abort() - give up @of: close it and remove its temporary file (no rename). */
void outfile_abort(struct outfile *of);

/**
 * outfile_fail() - outfile_abort() after the caller's writer failed with @err (often a
 * bare -EIO from stdio or a library).
 * Return: the write error @of saw (it explains @err: a full device is -ENOSPC), else @err.
 */
int outfile_fail(struct outfile *of, int err);

/**
 * outfile_check() - before the work starts, whether @path could be written: the same
 * refusals as outfile_open() without creating anything; a regular or missing path needs
 * an existing, writable directory (-ENOENT: the directory is missing, -EACCES/-EROFS).
 * "-" is accepted. Return: 0 or -errno.
 */
int outfile_check(const char *path);

/**
 * outfile_check_dir() - the same for an output directory (--plot DIR): @dir is an
 * existing writable directory (a link to one is followed), or missing with an existing
 * writable parent (it will be created). Return: 0, -ENOTDIR, -ENOENT (the parent is
 * missing), -EACCES, -EROFS.
 */
int outfile_check_dir(const char *dir);

/**
 * outfile_strerror() - words for an error of this module: the refusals are said for what
 * they are ("a symbolic link: refused ..."), the rest is strerror(-@err).
 */
const char *outfile_strerror(int err);

#endif

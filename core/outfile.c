/*
 * outfile.c - output files written safely: atomically onto regular files, in place onto
 * devices and FIFOs, never through a symbolic link, every write checked (outfile.h).
 */
#include "core/outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The stream's writes: every byte or the first errno kept (stdio would lose it). */
static ssize_t cookie_write(void *cookie, const char *buf, size_t size)
{
    struct outfile *of = cookie;
    size_t done = 0;

    if (of->err)
        return -1;
    while (done < size) {
        ssize_t n = write(of->fd, buf + done, size - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            of->err = n < 0 ? -errno : -EIO;
            return done ? (ssize_t)done : -1;
        }
        done += (size_t)n;
    }
    return (ssize_t)done;
}

/* What lstat() says about @path: 0 missing or regular, 1 device or FIFO, or -errno. */
static int classify(const char *path)
{
    struct stat st;

    if (lstat(path, &st) != 0)
        return errno == ENOENT ? 0 : -errno;
    if (S_ISLNK(st.st_mode))
        return -ELOOP;
    if (S_ISDIR(st.st_mode))
        return -EISDIR;
    if (S_ISREG(st.st_mode))
        return 0;
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))
        return 1;
    return -ENOTSUP;
}

/* In place: a device or FIFO, opened without blocking and without following a link. */
static int open_direct(struct outfile *of)
{
    struct stat st;

    of->fd = open(of->path, O_WRONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (of->fd < 0)
        return -errno;
    if (fstat(of->fd, &st) != 0 || !(S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)))
        return -ENOTSUP; /* swapped since lstat */
    int fl = fcntl(of->fd, F_GETFL);
    if (fl < 0 || fcntl(of->fd, F_SETFL, fl & ~O_NONBLOCK) != 0)
        return -errno;
    return 0;
}

/* PATH.tmp, created exclusively; a stale regular one is removed first. */
static int open_tmp(struct outfile *of)
{
    struct stat st;
    int n = snprintf(of->tmp, sizeof of->tmp, "%s.tmp", of->path);

    if (n < 0 || (size_t)n >= sizeof of->tmp)
        return -ENAMETOOLONG;
    if (lstat(of->tmp, &st) == 0 && S_ISREG(st.st_mode))
        unlink(of->tmp);
    of->fd = open(of->tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (of->fd < 0) {
        of->tmp[0] = '\0';
        return -errno;
    }
    of->atomic = true;
    return 0;
}

int outfile_open(struct outfile *of, const char *path)
{
    static const cookie_io_functions_t io = {.write = cookie_write};
    int kind, err;

    *of = (struct outfile){.path = path, .fd = -1};
    if (strcmp(path, "-") == 0) {
        of->f = stdout;
        return 0;
    }
    kind = classify(path);
    if (kind < 0)
        return kind;
    err = kind ? open_direct(of) : open_tmp(of);
    if (!err && !(of->f = fopencookie(of, "w", io)))
        err = -ENOMEM;
    if (err)
        outfile_abort(of);
    return err;
}

/* Close and, on failure, remove the temporary file. Return: @err, or close's -errno. */
static int release(struct outfile *of, int err)
{
    if (of->f && of->f != stdout)
        fclose(of->f); /* flushes into cookie_write, which keeps the first error */
    if (!err)
        err = of->err;
    if (of->fd >= 0 && close(of->fd) != 0 && !err)
        err = -errno;
    if (err && of->atomic && of->tmp[0])
        unlink(of->tmp);
    of->f = NULL;
    of->fd = -1;
    return err;
}

int outfile_commit(struct outfile *of)
{
    int err = 0;

    if (!of->f)
        return -EBADF;
    if (fflush(of->f) != 0 || ferror(of->f))
        err = of->err ? of->err : -(errno ? errno : EIO);
    if (of->f == stdout) {
        of->f = NULL;
        return err;
    }
    if (!err && of->err)
        err = of->err;
    if (!err && of->atomic && fsync(of->fd) != 0)
        err = -errno;
    err = release(of, err);
    if (!err && of->atomic && rename(of->tmp, of->path) != 0) {
        err = -errno;
        unlink(of->tmp);
    }
    return err;
}

void outfile_abort(struct outfile *of)
{
    if (of->f == stdout) {
        of->f = NULL;
        return;
    }
    release(of, -ECANCELED);
}

int outfile_fail(struct outfile *of, int err)
{
    int seen = of->err;
    outfile_abort(of);
    return seen ? seen : err;
}

/* @path's directory, writable: 0, -ENOENT when it is missing, or access()'s -errno. */
static int dir_writable(const char *path)
{
    char buf[PATH_MAX];
    struct stat st;

    if ((size_t)snprintf(buf, sizeof buf, "%s", path) >= sizeof buf)
        return -ENAMETOOLONG;
    const char *dir = dirname(buf);
    if (stat(dir, &st) != 0)
        return -errno;
    if (!S_ISDIR(st.st_mode))
        return -ENOTDIR;
    return access(dir, W_OK | X_OK) == 0 ? 0 : -errno;
}

int outfile_check(const char *path)
{
    if (strcmp(path, "-") == 0)
        return 0;
    int kind = classify(path);
    if (kind != 0)
        return kind < 0 ? kind : 0; /* a device or FIFO: opened at write time */
    return dir_writable(path);
}

int outfile_check_dir(const char *dir)
{
    struct stat st;

    if (stat(dir, &st) != 0)
        return errno == ENOENT ? dir_writable(dir) : -errno;
    if (!S_ISDIR(st.st_mode))
        return -ENOTDIR;
    return access(dir, W_OK | X_OK) == 0 ? 0 : -errno;
}

const char *outfile_strerror(int err)
{
    switch (err) {
    case -ELOOP:
        return "a symbolic link: refused, neither followed nor replaced (give the path it "
               "points to)";
    case -ENXIO:
        return "a FIFO with no reader";
    case -ENOTSUP:
        return "not a regular file, a character device or a FIFO: refused";
    case -EISDIR:
        return "a directory, not a file";
    case -EEXIST:
        return "its temporary file PATH.tmp exists and is not a regular file (a link?): "
               "refused, remove it";
    default:
        return strerror(-err);
    }
}

/*
 * infile.c - input files: regular files only, opened without blocking; bounded lines
 * (infile.h).
 */
#include "core/infile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int infile_open(const char *path, FILE **out)
{
    struct stat st;
    int fd, err = 0;

    *out = NULL;
    fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0)
        return -errno;
    if (fstat(fd, &st) != 0)
        err = -errno;
    else if (S_ISDIR(st.st_mode))
        err = -EISDIR;
    else if (!S_ISREG(st.st_mode))
        err = -ESPIPE;
    if (!err) {
        int fl = fcntl(fd, F_GETFL);
        if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) != 0)
            err = -errno;
    }
    if (!err && !(*out = fdopen(fd, "rb")))
        err = -ENOMEM;
    if (err)
        close(fd);
    return err;
}

/* What @path is, for a message. */
static const char *kind_of(const char *path)
{
    struct stat st;

    if (stat(path, &st) != 0)
        return "not a regular file";
    if (S_ISFIFO(st.st_mode))
        return "a FIFO";
    if (S_ISCHR(st.st_mode))
        return "a character device";
    if (S_ISSOCK(st.st_mode))
        return "a socket";
    if (S_ISBLK(st.st_mode))
        return "a block device";
    return "not a regular file";
}

const char *infile_strerror(const char *path, int err)
{
    static char msg[160];

    if (err == -ESPIPE) {
        snprintf(msg, sizeof msg,
                 "%s, not a regular file: refused (a stream has no end to read to; "
                 "save it to a regular file first)",
                 kind_of(path));
        return msg;
    }
    if (err == -EISDIR)
        return "a directory, not a file";
    return strerror(-err);
}

int infile_line(FILE *f, char *buf, size_t size, size_t *len)
{
    size_t n = 0;
    int c = EOF;

    *len = 0;
    while (n + 2 <= size && (c = getc_unlocked(f)) != EOF) {
        if (c == '\n') {
            buf[n++] = '\n';
            break;
        }
        if (n + 2 == size) /* size - 2 bytes already and no '\n' yet */
            return -E2BIG;
        buf[n++] = (char)c;
    }
    if (c == EOF && ferror(f))
        return -EIO;
    buf[n] = '\0';
    *len = n;
    return n > 0 ? 1 : 0;
}

int infile_lines_open(struct infile_lines *lr, FILE *f, size_t max)
{
    memset(lr, 0, sizeof *lr);
    if (!f || max == 0 || max > ((size_t)1 << 30))
        return -EINVAL;
    lr->size = INFILE_BLOCK + max + 2;
    lr->buf = malloc(lr->size);
    if (!lr->buf)
        return -ENOMEM;
    lr->f = f;
    lr->max = max;
    return 0;
}

/* The unread bytes to the front and a block after them: 0, or -EIO (the end sets eof). */
static int lines_refill(struct infile_lines *lr)
{
    size_t avail = lr->tail - lr->head, got;

    memmove(lr->buf, lr->buf + lr->head, avail);
    lr->head = 0;
    lr->tail = avail;
    got = fread(lr->buf + avail, 1, lr->size - 1 - avail, lr->f); /* room for a NUL */
    lr->tail += got;
    if (got == 0 && ferror(lr->f))
        return -EIO;
    lr->eof = got == 0;
    return 0;
}

int infile_lines_next(struct infile_lines *lr, char **line, size_t *len, bool *nl)
{
    char *p, *end;
    size_t n;
    int r;

    for (;;) {
        p = lr->buf + lr->head;
        n = lr->tail - lr->head;
        end = memchr(p, '\n', n);
        if (end ? (size_t)(end - p) > lr->max : n > lr->max)
            return -E2BIG; /* max bytes and more, no '\n' among them */
        if (end || lr->eof)
            break;
        if ((r = lines_refill(lr)) != 0)
            return r;
    }
    if (end)
        n = (size_t)(end - p);
    if (!end && n == 0)
        return 0;
    p[n] = '\0';
    lr->head += n + (end != NULL);
    *line = p;
    *len = n;
    *nl = end != NULL;
    return 1;
}

void infile_lines_close(struct infile_lines *lr)
{
    if (!lr)
        return;
    free(lr->buf);
    lr->buf = NULL;
}

/* Whether the first bytes of @b hold NULs at every position of one parity, none at the other. */
static int alternating_nul(const unsigned char *b, size_t len)
{
    size_t n = len < 64 ? len : 64, at[2] = {0, 0};

    if (n < 8)
        return 0;
    n -= n % 2;
    for (size_t i = 0; i < n; i++)
        at[i % 2] += b[i] == 0;
    return (at[0] == 0 && at[1] == n / 2) || (at[1] == 0 && at[0] == n / 2);
}

const char *infile_nul_why(const char *buf, size_t len)
{
    const unsigned char *b = (const unsigned char *)buf;

    if ((len >= 2 && ((b[0] == 0xFF && b[1] == 0xFE) || (b[0] == 0xFE && b[1] == 0xFF))) ||
        alternating_nul(b, len))
        return "UTF-16 text, not UTF-8: convert it (iconv -f UTF-16 -t UTF-8 FILE >NEW)";
    return "NUL byte in line; not a text file";
}

/*
 * logread.c - candump -L logs into a stream (logread.h).
 */
#include "analysis/logread.h"

#include <errno.h>
#include <linux/can.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "core/canlog.h"
#include "core/infile.h"

static uint32_t socket_id(const struct canlog_frame *f)
{
    uint32_t id = f->can_id;
    if (f->extended)
        id |= CAN_EFF_FLAG;
    if (f->kind == CANLOG_REMOTE)
        id |= CAN_RTR_FLAG;
    if (f->kind == CANLOG_ERROR)
        id |= CAN_ERR_FLAG;
    return id;
}

static int feed_line(const char *line, struct stream *st, struct logread_stats *ls,
                     const char **why)
{
    struct canlog_frame f;
    int r = canlog_parse(line, &f, why);

    if (r == 1) {
        ls->skipped++;
        return 0;
    }
    if (r < 0)
        return r;
    ls->frames++;
    struct timespec ts = {.tv_sec = (time_t)f.sec, .tv_nsec = (long)f.nsec};
    if (f.kind == CANLOG_FD) {
        ls->fd_frames++;
        return stream_feed_fd(st, socket_id(&f), f.data, f.len, &ts);
    }
    return stream_feed(st, socket_id(&f), f.data, f.len, &ts);
}

static int check_line(const char *line, size_t len, const char *name, uint64_t no, char *err,
                      size_t errsz)
{
    if (strlen(line) < len) {
        snprintf(err, errsz, "%s:%llu: NUL byte in line", name, (unsigned long long)no);
        return -EINVAL;
    }
    return 0;
}

int logread_stream(FILE *f, const char *name, struct stream *st, struct logread_stats *ls,
                   char *err, size_t errsz)
{
    return logread_stream_until(f, name, st, ls, NULL, err, errsz);
}

int logread_stream_until(FILE *f, const char *name, struct stream *st, struct logread_stats *ls,
                         const volatile sig_atomic_t *stop, char *err, size_t errsz)
{
    char line[LOGREAD_LINE_MAX + 2]; /* a line, its '\n', a NUL */
    size_t len;
    int r = 0, got;

    memset(ls, 0, sizeof *ls);
    while ((got = infile_line(f, line, sizeof line, &len)) == 1) {
        const char *why = "malformed line";
        if (stop && *stop) {
            r = -EINTR; /* what was read stays in the stream */
            break;
        }
        ls->lines++;
        r = check_line(line, len, name, ls->lines, err, errsz);
        if (r)
            break;
        r = feed_line(line, st, ls, &why);
        if (r == -EINVAL && line[len - 1] != '\n' && feof(f)) {
            ls->truncated = 1; /* a cut final line: left out, the caller warns */
            r = 0;
            break;
        }
        if (r == -EINVAL)
            snprintf(err, errsz, "%s:%llu: %s", name, (unsigned long long)ls->lines, why);
        if (r)
            break;
    }
    if (!r && got == -E2BIG) { /* found at LOGREAD_LINE_MAX + 1 bytes: the rest is not read */
        snprintf(err, errsz, "%s:%llu: line longer than %d characters", name,
                 (unsigned long long)ls->lines + 1, LOGREAD_LINE_MAX);
        r = -EINVAL;
    }
    if (!r && got == -EIO) {
        snprintf(err, errsz, "%s: read error", name);
        r = -EIO;
    }
    return r;
}

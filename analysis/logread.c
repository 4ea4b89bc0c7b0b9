/*
 * logread.c - candump -L logs into a stream (logread.h).
 */
#include "analysis/logread.h"

#include <errno.h>
#include <stdbool.h>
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
    double t = (double)f.sec + 1e-9 * (double)f.nsec;
    if (ls->frames && t < ls->last_ts && !ls->ts_backwards++)
        ls->first_backwards_line = ls->lines;
    if (ls->frames && t - ls->last_ts > LOGREAD_JUMP_S && !ls->ts_jumps++)
        ls->first_jump_line = ls->lines;
    ls->last_ts = t;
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
    if (memchr(line, '\0', len)) {
        snprintf(err, errsz, "%s:%llu: %s", name, (unsigned long long)no,
                 infile_nul_why(line, len));
        return -EINVAL;
    }
    return 0;
}

/* A Vector ASC header line ("date Mon ...", "base hex  timestamps absolute", ...). */
static bool asc_line(const char *line)
{
    while (*line == ' ' || *line == '\t')
        line++;
    return !strncmp(line, "date ", 5) || !strncmp(line, "base hex", 8) ||
           !strncmp(line, "base dec", 8) || !strncmp(line, "internal events logged", 22) ||
           !strncmp(line, "Begin Triggerblock", 18) || !strncmp(line, "// version", 10);
}

static void asc_message(const char *name, uint64_t no, char *err, size_t errsz)
{
    snprintf(err, errsz,
             "%s:%llu: a Vector ASC log (its \"date\" / \"base hex timestamps\" header), not a "
             "candump -L log: convert it first, e.g. with can-utils: asc2log -I %s -O FILE.log",
             name, (unsigned long long)no, name);
}

int logread_stream(FILE *f, const char *name, struct stream *st, struct logread_stats *ls,
                   char *err, size_t errsz)
{
    return logread_stream_until(f, name, st, ls, NULL, err, errsz);
}

/* A read error, or a line found too long (at LOGREAD_LINE_MAX + 1 bytes: the rest is not
 * read), after the lines read: the message and -EINVAL / -EIO; 0 for the end. */
static int read_end(int got, const char *name, const struct logread_stats *ls, char *err,
                    size_t errsz)
{
    if (got == -E2BIG) {
        snprintf(err, errsz, "%s:%llu: line longer than %d characters", name,
                 (unsigned long long)ls->lines + 1, LOGREAD_LINE_MAX);
        return -EINVAL;
    }
    if (got == -EIO) {
        snprintf(err, errsz, "%s: read error", name);
        return -EIO;
    }
    return 0;
}

int logread_stream_until(FILE *f, const char *name, struct stream *st, struct logread_stats *ls,
                         const volatile sig_atomic_t *stop, char *err, size_t errsz)
{
    struct infile_lines lr;
    char *line;
    size_t len;
    bool nl;
    int r = 0, got;

    memset(ls, 0, sizeof *ls);
    if ((r = infile_lines_open(&lr, f, LOGREAD_LINE_MAX)) != 0) {
        snprintf(err, errsz, "%s: out of memory", name);
        return r;
    }
    while ((got = infile_lines_next(&lr, &line, &len, &nl)) == 1) {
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
        if (r == -EINVAL && !nl) {
            ls->truncated = 1; /* a cut final line: left out, the caller warns */
            r = 0;
            break;
        }
        if (r == -EINVAL && asc_line(line))
            asc_message(name, ls->lines, err, errsz);
        else if (r == -EINVAL)
            snprintf(err, errsz, "%s:%llu: %s", name, (unsigned long long)ls->lines, why);
        if (r)
            break;
    }
    infile_lines_close(&lr);
    return r ? r : read_end(got, name, ls, err, errsz);
}

bool logread_ts_note(const char *name, const struct logread_stats *ls, char *buf, size_t size)
{
    char back[160] = "", jump[160] = "";

    buf[0] = '\0';
    if (!ls->ts_backwards && !ls->ts_jumps)
        return false;
    if (ls->ts_backwards)
        snprintf(back, sizeof back, "go backwards %llu time%s (first at %s:%llu)",
                 (unsigned long long)ls->ts_backwards, ls->ts_backwards == 1 ? "" : "s", name,
                 (unsigned long long)ls->first_backwards_line);
    if (ls->ts_jumps)
        snprintf(jump, sizeof jump,
                 "jump forward by more than a day %llu time%s (first at %s:%llu)",
                 (unsigned long long)ls->ts_jumps, ls->ts_jumps == 1 ? "" : "s", name,
                 (unsigned long long)ls->first_jump_line);
    snprintf(buf, size,
             "%s: the timestamps %s%s%s: receive times across them are not the sender's (ARI "
             "losses by time, rates)",
             name, back, back[0] && jump[0] ? ", " : "", jump);
    return true;
}

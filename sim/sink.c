/*
 * sink.c - gyro-sim's socket or log (sink.h).
 */
#include "sim/sink.h"

#include <errno.h>
#include <linux/can.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include "core/canlog.h"

#define SEND_TIMEOUT_MS 2000

/* One frame as a candump -L line at the read instant of @k. */
static int sink_log(struct sink *s, const struct simrun_frame *fr, uint64_t k)
{
    bool error = (fr->id & CAN_ERR_FLAG) != 0; /* an injected error frame (fault.h) */
    struct canlog_frame f = {.kind = error    ? CANLOG_ERROR
                                     : fr->fd ? CANLOG_FD
                                              : CANLOG_DATA,
                             .can_id = error ? fr->id & CAN_ERR_MASK : fr->id,
                             .extended = fr->extended,
                             .len = fr->len,
                             .fd_flags = fr->fd ? 0x01u : 0u}; /* CANFD_BRS */
    char line[CANLOG_LINE_MAX];
    /* truncated to the microsecond, with 1 ns of slack: k * 0.02 s (not exact in binary)
     * must not print as .039999 */
    uint64_t us = (uint64_t)floorl(
        ((long double)s->t0 + (long double)k * (long double)s->tau0) * 1e6L + 1e-3L);

    f.sec = us / 1000000u;
    f.nsec = (uint32_t)(us % 1000000u) * 1000u;
    snprintf(f.iface, sizeof f.iface, "%s", s->log_iface);
    memcpy(f.data, fr->data, fr->len);
    int n = canlog_format(&f, line, sizeof line);
    if (n < 0)
        return n;
    if (fwrite(line, 1, (size_t)n, s->log) == (size_t)n)
        return 0;
    return s->out.err ? s->out.err : -EIO; /* the write's own error (a full disk: -ENOSPC) */
}

int sink_flush(struct sink *s)
{
    size_t sent = 0;
    int err = 0;

    if (s->npend)
        err = cansock_send_batch(s->fd, s->pend, s->npend, SEND_TIMEOUT_MS, &s->retries, &s->calls,
                                 &sent);
    s->frames += sent;
    memmove(s->pend, s->pend + sent, (s->npend - sent) * sizeof s->pend[0]);
    s->npend -= sent;
    return err;
}

int sink_put(struct sink *s, const struct simrun_frame *fr, uint64_t k)
{
    int err;

    if (s->log) {
        if ((err = sink_log(s, fr, k)) == 0)
            s->frames++;
        return err;
    }
    if (s->npend == CANSOCK_SEND_BATCH && (err = sink_flush(s)) != 0)
        return err;
    if (fr->len > sizeof s->pend[0].data)
        return -EINVAL;
    struct cansock_out *o = &s->pend[s->npend++];
    o->can_id = fr->id | (fr->extended ? CAN_EFF_FLAG : 0u);
    o->len = fr->len;
    memcpy(o->data, fr->data, fr->len);
    return s->npend == CANSOCK_SEND_BATCH ? sink_flush(s) : 0;
}

int sink_open(struct sink *s, const struct simopts *cf, double tau0)
{
    struct timespec now;

    *s =
        (struct sink){.fd = -1, .tau0 = tau0, .log_iface = cf->log_iface ? cf->log_iface : "vcan0"};
    if (cf->iface) {
        s->fd = cansock_open(cf->iface, 0, false);
        if (s->fd < 0) {
            fprintf(stderr, "gyro-sim: %s: cannot open CAN socket: %s%s\n", cf->iface,
                    strerror(-s->fd), cansock_hint(s->fd));
            return -1;
        }
        return 0;
    }
    clock_gettime(CLOCK_REALTIME, &now);
    s->t0 = cf->has_t0 ? cf->t0 : (double)now.tv_sec + (double)(now.tv_nsec / 1000) * 1e-6;
    int err = outfile_open(&s->out, cf->out); /* "-": stdout */
    if (err) {
        fprintf(stderr, "gyro-sim: %s: %s\n", cf->out, outfile_strerror(err));
        return -1;
    }
    s->log = s->out.f;
    return 0;
}

int sink_close(struct sink *s)
{
    int err = 0;
    if (s->log)
        err = outfile_commit(&s->out);
    s->log = NULL;
    cansock_close(s->fd);
    return err;
}

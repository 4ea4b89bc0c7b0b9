/*
 * savelog.c - the raw capture as a candump -L log (savelog.h).
 */
#include "analysis/savelog.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* A received frame as a log frame: the socket's flag bits become the kind. */
static void to_canlog(const char *iface, const struct cansock_frame *in, const struct timespec *ts,
                      struct canlog_frame *f)
{
    memset(f, 0, sizeof *f);
    f->sec = (uint64_t)ts->tv_sec;
    f->nsec = (uint32_t)ts->tv_nsec;
    snprintf(f->iface, sizeof f->iface, "%s", iface);
    f->len = in->len;
    if (in->can_id & CAN_ERR_FLAG) {
        f->kind = CANLOG_ERROR;
        f->can_id = in->can_id & CAN_ERR_MASK;
    } else {
        f->kind = in->can_id & CAN_RTR_FLAG ? CANLOG_REMOTE : CANLOG_DATA;
        f->extended = (in->can_id & CAN_EFF_FLAG) != 0;
        f->can_id = in->can_id & (f->extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    }
    if (f->kind != CANLOG_REMOTE)
        memcpy(f->data, in->data, in->len <= 8 ? in->len : 8);
}

ssize_t savelog_format(const char *iface, const struct cansock_frame *fr, int n,
                       const struct timespec *now, char *buf, size_t size)
{
    size_t used = 0;
    struct canlog_frame f;

    if (!iface || (n > 0 && (!fr || !now)) || !buf)
        return -EINVAL;
    for (int i = 0; i < n; i++) {
        const struct timespec *ts = fr[i].ts.tv_sec || fr[i].ts.tv_nsec ? &fr[i].ts : now;
        to_canlog(iface, &fr[i], ts, &f);
        int len = canlog_format(&f, buf + used, size - used);
        if (len < 0)
            return len;
        used += (size_t)len;
    }
    return (ssize_t)used;
}

int savelog_open(struct savelog *sl, const char *path, const char *iface)
{
    struct canlog_frame probe = {.kind = CANLOG_DATA};
    char line[CANLOG_LINE_MAX];

    memset(sl, 0, sizeof *sl);
    sl->fd = -1;
    sl->path = path;
    if (!path || !iface || strlen(iface) >= sizeof sl->iface)
        return -EINVAL;
    snprintf(probe.iface, sizeof probe.iface, "%s", iface);
    if (canlog_format(&probe, line, sizeof line) < 0)
        return -EINVAL; /* a name candump -L could not carry */
    snprintf(sl->iface, sizeof sl->iface, "%s", iface);
    sl->fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0666);
    return sl->fd < 0 ? -errno : 0;
}

int savelog_write(struct savelog *sl, const struct cansock_frame *fr, int n)
{
    struct timespec now = {0};
    size_t done = 0;

    for (int i = 0; i < n; i++)
        if (!fr[i].ts.tv_sec && !fr[i].ts.tv_nsec) { /* a frame without a kernel time */
            clock_gettime(CLOCK_REALTIME, &now);
            break;
        }
    ssize_t len = savelog_format(sl->iface, fr, n, &now, sl->buf, sizeof sl->buf);
    if (len < 0)
        return (int)len;
    while (done < (size_t)len) {
        ssize_t w = write(sl->fd, sl->buf + done, (size_t)len - done);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0) {
            int err = w < 0 ? -errno : -EIO;
            if (done && ftruncate(sl->fd, (off_t)sl->bytes) == 0)
                (void)lseek(sl->fd, (off_t)sl->bytes, SEEK_SET);
            return err;
        }
        done += (size_t)w;
    }
    sl->bytes += (uint64_t)len;
    sl->frames += (uint64_t)n;
    return 0;
}

int savelog_close(struct savelog *sl)
{
    if (!sl || sl->fd < 0)
        return 0;
    int r = close(sl->fd);
    sl->fd = -1;
    return r ? -errno : 0;
}

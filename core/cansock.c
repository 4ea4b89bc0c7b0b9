/*
 * cansock.c - SocketCAN raw sockets (see cansock.h).
 *
 * Receive: recvmmsg() fetches a batch per system call (a system call costs ~35 us in the
 * user-mode kernel, so batching is what keeps a capture loss-free at high rates); each
 * message carries an SCM_TIMESTAMPNS control message when timestamps are on.
 * Send: sendmmsg() of up to CANSOCK_SEND_BATCH struct can_frame (or canfd_frame for more than 8
 * bytes) per call, cansock_send() being a batch of one; ENOBUFS (a full qdisc, a real bus at
 * capacity) and EAGAIN are waited out with poll(POLLOUT) and retried from the first frame not
 * sent, never dropped. Drops: SO_MEMINFO's SK_MEMINFO_DROPS reads the kernel's per-socket drop
 * counter at any time (SO_RXQ_OVFL only reports through the next queued frame).
 */
#include "core/cansock.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/sock_diag.h>
#include <net/if.h>
#include <poll.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#ifndef SO_MEMINFO
#define SO_MEMINFO 55
#endif

static int set_rcvbuf(int fd, int bytes)
{
    if (bytes <= 0)
        return 0;
    if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &bytes, sizeof bytes) == 0)
        return 0;
    if (setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes) == 0)
        return 0;
    return -errno;
}

int cansock_open(const char *ifname, int rcvbuf, bool timestamps)
{
    struct sockaddr_can addr = {.can_family = AF_CAN};
    struct ifreq ifr;
    can_err_mask_t err_mask = CAN_ERR_MASK; /* error frames too: the stream counts them */
    int one = 1, fd, err;

    if (!ifname || strlen(ifname) >= IFNAMSIZ)
        return -EINVAL;
    fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0)
        return -errno;
    memset(&ifr, 0, sizeof ifr);
    strcpy(ifr.ifr_name, ifname);
    if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0)
        goto fail_errno;
    addr.can_ifindex = ifr.ifr_ifindex;
    err = set_rcvbuf(fd, rcvbuf);
    if (err)
        goto fail;
    if (timestamps && setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) < 0)
        goto fail_errno;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0)
        goto fail_errno;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one) < 0 &&
        errno != ENOPROTOOPT)
        goto fail_errno;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0)
        goto fail_errno;
    return fd;
fail_errno:
    err = -errno;
fail:
    close(fd);
    return err == -ENODEV || err == -ENXIO ? -ENODEV : err;
}

static void msg_timestamp(struct msghdr *mh, struct timespec *ts)
{
    ts->tv_sec = 0;
    ts->tv_nsec = 0;
    for (struct cmsghdr *c = CMSG_FIRSTHDR(mh); c; c = CMSG_NXTHDR(mh, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
            memcpy(ts, CMSG_DATA(c), sizeof *ts);
            return;
        }
    }
}

static int wait_fd(int fd, short events, int timeout_ms)
{
    struct pollfd p = {.fd = fd, .events = events};
    int r = poll(&p, 1, timeout_ms);
    if (r < 0)
        return -errno;
    if (r == 0)
        return 0;
    if (p.revents & (POLLERR | POLLNVAL))
        return p.revents & POLLNVAL ? -EBADF : -ENETDOWN;
    return 1;
}

int cansock_recv_batch(int fd, struct cansock_frame *out, int max, int timeout_ms, unsigned *odd)
{
    struct canfd_frame cf[CANSOCK_BATCH];
    struct iovec iov[CANSOCK_BATCH];
    struct mmsghdr mm[CANSOCK_BATCH];
    char ctl[CANSOCK_BATCH][CMSG_SPACE(sizeof(struct timespec)) + 64];
    int r, got = 0;

    if (max <= 0 || max > CANSOCK_BATCH || !out)
        return -EINVAL;
    r = wait_fd(fd, POLLIN, timeout_ms);
    if (r <= 0)
        return r;
    for (int i = 0; i < max; i++) {
        iov[i] = (struct iovec){.iov_base = &cf[i], .iov_len = sizeof cf[i]};
        mm[i].msg_hdr = (struct msghdr){.msg_iov = &iov[i],
                                        .msg_iovlen = 1,
                                        .msg_control = ctl[i],
                                        .msg_controllen = sizeof ctl[i]};
    }
    r = recvmmsg(fd, mm, (unsigned)max, MSG_DONTWAIT, NULL);
    if (r < 0)
        return errno == EAGAIN ? 0 : -errno;
    for (int i = 0; i < r; i++) {
        /* An empty message is the end of a connected peer (a socketpair handed in by a
           test): CAN_RAW never delivers one. */
        if (mm[i].msg_len == 0)
            return got ? got : -ECONNRESET;
        bool is_fd = mm[i].msg_len == CANFD_MTU;
        if ((mm[i].msg_len != CAN_MTU && !is_fd) || (mm[i].msg_hdr.msg_flags & MSG_TRUNC) ||
            cf[i].len > (is_fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN)) {
            if (odd)
                (*odd)++;
            continue;
        }
        out[got].can_id = cf[i].can_id;
        out[got].len = cf[i].len;
        out[got].fd = is_fd;
        out[got].fd_flags = is_fd ? cf[i].flags : 0;
        memcpy(out[got].data, cf[i].data, is_fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN);
        msg_timestamp(&mm[i].msg_hdr, &out[got].ts);
        got++;
    }
    return got;
}

/* @o as the frame the socket takes into @cf: its size (CAN_MTU or CANFD_MTU), 0 if bad. */
static size_t wire_frame(const struct cansock_out *o, struct canfd_frame *cf)
{
    if (o->len > CANFD_MAX_DLEN)
        return 0;
    memset(cf, 0, sizeof *cf);
    cf->can_id = o->can_id;
    cf->len = o->len;
    if (o->len > CAN_MAX_DLEN)
        cf->flags = CANFD_BRS;
    memcpy(cf->data, o->data, o->len);
    return o->len > CAN_MAX_DLEN ? CANFD_MTU : CAN_MTU;
}

/* ENOBUFS/EAGAIN: wait for room (0), or -ETIMEDOUT / the poll's error. */
static int wait_room(int fd, int timeout_ms, uint64_t *retries)
{
    if (retries)
        (*retries)++;
    int r = wait_fd(fd, POLLOUT, timeout_ms);
    if (r < 0)
        return r;
    if (r == 0)
        return -ETIMEDOUT;
    /* ENOBUFS with a writable socket means the qdisc is full: back off briefly. */
    struct timespec nap = {0, 200000};
    nanosleep(&nap, NULL);
    return 0;
}

int cansock_send_batch(int fd, const struct cansock_out *fr, size_t n, int timeout_ms,
                       uint64_t *retries, uint64_t *calls, size_t *sent)
{
    struct canfd_frame cf[CANSOCK_SEND_BATCH]; /* a struct can_frame is its first CAN_MTU bytes */
    struct iovec iov[CANSOCK_SEND_BATCH];
    struct mmsghdr mm[CANSOCK_SEND_BATCH];
    size_t done = 0;
    int err = 0;

    if (sent)
        *sent = 0;
    if (n > CANSOCK_SEND_BATCH || (n && !fr))
        return -EINVAL;
    for (size_t i = 0; i < n; i++) {
        iov[i] = (struct iovec){.iov_base = &cf[i], .iov_len = wire_frame(&fr[i], &cf[i])};
        if (iov[i].iov_len == 0)
            return -EINVAL;
        mm[i] = (struct mmsghdr){.msg_hdr = {.msg_iov = &iov[i], .msg_iovlen = 1}};
    }
    while (done < n && !err) {
        if (calls)
            (*calls)++;
        int w = sendmmsg(fd, mm + done, (unsigned)(n - done), 0);
        if (w > 0) {
            for (int i = 0; i < w && !err; i++)
                err = mm[done + (size_t)i].msg_len == iov[done + (size_t)i].iov_len ? 0 : -EIO;
            done += (size_t)w;
        } else if (w == 0) {
            err = -EIO; /* nothing taken and no error: not a socket's answer */
        } else if (errno == EINTR) {
            continue;
        } else if (errno != ENOBUFS && errno != EAGAIN) {
            err = -errno;
        } else {
            err = wait_room(fd, timeout_ms, retries);
        }
    }
    if (sent)
        *sent = done;
    return err;
}

int cansock_send(int fd, uint32_t can_id, const uint8_t *data, uint8_t len, int timeout_ms,
                 uint64_t *retries)
{
    struct cansock_out o = {.can_id = can_id, .len = len};

    if (len > CANFD_MAX_DLEN || (len && !data))
        return -EINVAL;
    if (len)
        memcpy(o.data, data, len);
    return cansock_send_batch(fd, &o, 1, timeout_ms, retries, NULL, NULL);
}

int64_t cansock_drops(int fd)
{
    uint32_t mem[SK_MEMINFO_VARS];
    socklen_t len = sizeof mem;

    if (getsockopt(fd, SOL_SOCKET, SO_MEMINFO, mem, &len) < 0)
        return -errno;
    if (len < (socklen_t)((SK_MEMINFO_DROPS + 1) * sizeof mem[0]))
        return -EPROTO;
    return mem[SK_MEMINFO_DROPS];
}

const char *cansock_hint(int err)
{
    if (err == -EAFNOSUPPORT)
        return " (this kernel has no CAN: run inside ./vcan-setup -- COMMAND)";
    if (err == -ENODEV)
        return " (no such interface: ./vcan-setup IFACE creates a vcan)";
    return "";
}

void cansock_close(int fd)
{
    if (fd >= 0)
        close(fd);
}

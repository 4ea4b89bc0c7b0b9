/*
 * cansock.h - thin SocketCAN raw-socket I/O for both nodes: open and bind, batched
 * receive with kernel timestamps (recvmmsg + SO_TIMESTAMPNS), sends that never lose a
 * frame to ENOBUFS, and the socket's drop counter (SO_MEMINFO).
 *
 * Sends go out in batches (sendmmsg: one system call for up to CANSOCK_SEND_BATCH frames,
 * a system call costing ~35 us in the sandbox's user-mode kernel).
 *
 * Everything else (frame layout, accounting) lives in pure modules; this file is the
 * only one that touches the CAN socket API. Errors are negative errno values; nothing
 * here prints or exits.
 */
#ifndef GB_CANSOCK_H
#define GB_CANSOCK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <time.h>

#define CANSOCK_BATCH      64 /* frames per recvmmsg call */
#define CANSOCK_SEND_BATCH 64 /* frames per sendmmsg call */

/** A received frame, classic or CAN FD. */
struct cansock_frame {
    uint32_t can_id;  /* struct can_frame.can_id verbatim: flags EFF/RTR/ERR included */
    uint8_t len;      /* 0..8, or 0..64 for a CAN FD frame */
    bool fd;          /* a CAN FD frame (struct canfd_frame) */
    uint8_t fd_flags; /* its flags (CANFD_BRS, CANFD_ESI) */
    uint8_t data[64];
    struct timespec ts; /* kernel receive time (CLOCK_REALTIME), 0 if none */
};

/**
 * cansock_open() - a CAN_RAW socket bound to @ifname, receiving error frames too
 * (CAN_RAW_ERR_FILTER = CAN_ERR_MASK; they carry CAN_ERR_FLAG), with CAN_RAW_FD_FRAMES on
 * (classic and CAN FD frames both arrive; on a kernel without CAN FD the option's
 * ENOPROTOOPT is ignored and only classic frames come).
 * @rcvbuf: receive buffer bytes wanted (0 = the kernel default); SO_RCVBUFFORCE is tried
 * first (needs CAP_NET_ADMIN), then SO_RCVBUF.
 * @timestamps: ask for kernel receive times (SO_TIMESTAMPNS).
 * Return: the descriptor (>= 0), or -ENODEV (no such interface), -ENETDOWN, -errno.
 */
int cansock_open(const char *ifname, int rcvbuf, bool timestamps);

/**
 * cansock_recv_batch() - receive up to @max frames (<= CANSOCK_BATCH) waiting at most
 * @timeout_ms (-1 forever) for the first.
 * Return: frames received (0 on timeout), or -EINTR, -ENETDOWN, -errno. Frames whose
 * size is neither a classic frame's (CAN_MTU) nor a CAN FD frame's (CANFD_MTU) are
 * counted in *@odd (may be NULL) and skipped.
 */
int cansock_recv_batch(int fd, struct cansock_frame *out, int max, int timeout_ms, unsigned *odd);

/**
 * cansock_send() - send one frame: classic for @len <= 8, CAN FD with BRS (struct
 * canfd_frame, CANFD_MTU) for 9..64 bytes (an interface with mtu 16 refuses it: -EINVAL);
 * on ENOBUFS or EAGAIN wait for the socket to
 * become writable (poll, at most @timeout_ms per wait) and retry, so no frame is lost.
 * @retries: incremented per ENOBUFS/EAGAIN seen (may be NULL).
 * Return: 0, or -ETIMEDOUT, -ENETDOWN, -errno.
 */
int cansock_send(int fd, uint32_t can_id, const uint8_t *data, uint8_t len, int timeout_ms,
                 uint64_t *retries);

/** A frame to send: classic for @len <= 8, CAN FD with BRS for 9..64 (as cansock_send()). */
struct cansock_out {
    uint32_t can_id; /* flags (EFF) included */
    uint8_t len;
    uint8_t data[64];
};

/**
 * cansock_send_batch() - send the @n frames of @fr (n <= CANSOCK_SEND_BATCH) in order with
 * as few sendmmsg() calls as the socket takes; ENOBUFS and EAGAIN are waited out as by
 * cansock_send() (poll at most @timeout_ms, retry), so no frame is lost.
 * @retries: incremented per ENOBUFS/EAGAIN seen; @calls: per sendmmsg() call (either may
 * be NULL). @sent: the frames that went out, also on error (may be NULL).
 * Return: 0 (all sent), or -EINVAL (a bad frame, n too large; nothing sent), -ETIMEDOUT,
 * -ENETDOWN, -errno.
 */
int cansock_send_batch(int fd, const struct cansock_out *fr, size_t n, int timeout_ms,
                       uint64_t *retries, uint64_t *calls, size_t *sent);

/** cansock_drops() - the socket's receive-queue drop counter (SO_MEMINFO), or -errno. */
int64_t cansock_drops(int fd);

/**
 * cansock_hint() - advice for a cansock_open() error, to append to its message: for
 * -EAFNOSUPPORT (the kernel has no CAN) and -ENODEV (no such interface) it names
 * vcan-setup; "" otherwise. A static string.
 */
const char *cansock_hint(int err);

/** cansock_close() - close; a negative fd does nothing. */
void cansock_close(int fd);

#endif

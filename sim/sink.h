/*
 * sink.h - where gyro-sim's frames go: a CAN_RAW socket (cansock_send_batch(): frames
 * gathered and sent CANSOCK_SEND_BATCH at a time by sendmmsg, ENOBUFS retried, never lost;
 * a paced run flushes the frames due at each deadline, --fast only full batches) or a
 * candump -L log whose timestamps are the read instants t0 + k * tau0, truncated to
 * the microsecond (an injected error frame is logged as one).
 */
#ifndef GB_SINK_H
#define GB_SINK_H

#include <stdint.h>
#include <stdio.h>

#include "core/cansock.h"
#include "core/outfile.h"
#include "sim/simopts.h"
#include "sim/simrun.h"

/** Where frames go: a socket (@fd >= 0) or a log file (@log). */
struct sink {
    int fd;
    FILE *log;          /* out.f, or NULL for a socket */
    struct outfile out; /* the log file (outfile.h: a regular file is renamed into place) */
    const char *log_iface;
    double t0, tau0;
    uint64_t frames, retries;
    uint64_t calls;                              /* send system calls (sendmmsg) */
    struct cansock_out pend[CANSOCK_SEND_BATCH]; /* socket: gathered, not yet sent */
    size_t npend;
};

/**
 * sink_open() - the sink of @cf: the socket of --iface, else the log --out ('-': stdout),
 * its timestamps from --t0 (default: now) in steps of @tau0 s, its interface name
 * --log-iface (default vcan0). Return: 0, or -1 after a message on stderr.
 */
int sink_open(struct sink *s, const struct simopts *cf, double tau0);

/**
 * sink_put() - log @fr, a frame of read @k, or gather it for the socket (sent once a batch
 * is full, or by sink_flush()); counted in s->frames when it went out.
 * Return: 0, or a negative errno (the socket's, or -EIO a log write).
 */
int sink_put(struct sink *s, const struct simrun_frame *fr, uint64_t k);

/**
 * sink_flush() - send the frames gathered for the socket, in as few system calls as it
 * takes (nothing for a log). Return: 0, or the socket's negative errno.
 */
int sink_flush(struct sink *s);

/**
 * sink_close() - close the sink (the log: outfile_commit()); frames still gathered for the
 * socket are not sent (sink_flush() first).
 * Return: 0, or the log's -errno (a write, flush, close or rename failed).
 */
int sink_close(struct sink *s);

#endif

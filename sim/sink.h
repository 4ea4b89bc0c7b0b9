/*
 * sink.h - where gyro-sim's frames go: a CAN_RAW socket (cansock_send(), ENOBUFS retried)
 * or a candump -L log whose timestamps are the read instants t0 + k * tau0, truncated to
 * the microsecond (an injected error frame is logged as one).
 */
#ifndef GB_SINK_H
#define GB_SINK_H

#include <stdint.h>
#include <stdio.h>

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
};

/**
 * sink_open() - the sink of @cf: the socket of --iface, else the log --out ('-': stdout),
 * its timestamps from --t0 (default: now) in steps of @tau0 s, its interface name
 * --log-iface (default vcan0). Return: 0, or -1 after a message on stderr.
 */
int sink_open(struct sink *s, const struct simopts *cf, double tau0);

/**
 * sink_put() - send or log @fr, a frame of read @k; counted in s->frames when it went out.
 * Return: 0, or a negative errno (the socket's, or -EIO a log write).
 */
int sink_put(struct sink *s, const struct simrun_frame *fr, uint64_t k);

/**
 * sink_close() - flush and close the sink (the log: outfile_commit()).
 * Return: 0, or the log's -errno (a write, flush, close or rename failed).
 */
int sink_close(struct sink *s);

#endif

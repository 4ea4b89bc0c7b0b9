/*
 * stream.c - frame classification, loss accounting and the sample timeline (stream.h).
 */
#include "stream.h"

#include <errno.h>
#include <linux/can.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "avar.h"
#include "readout.h"

int stream_set_readout(struct stream *s, double int_hz, double read_hz)
{
    if (!s || !(int_hz > 0.0) || !(read_hz > 0.0) || !isfinite(int_hz) || !isfinite(read_hz) ||
        !(int_hz / read_hz <= READOUT_MAX_RATIO))
        return -EINVAL;
    s->int_rate_hz = int_hz;
    s->read_rate_hz = read_hz;
    return 0;
}

bool stream_decimates(const struct stream *s)
{
    return s->int_rate_hz > 0.0 && s->read_rate_hz < s->int_rate_hz;
}

uint64_t stream_expected_len(const struct stream *s, uint64_t reads)
{
    if (s->int_rate_hz <= 0.0 || stream_decimates(s) || reads == 0)
        return reads;
    return readout_sample(s->int_rate_hz, s->read_rate_hz, reads - 1) + 1;
}

/*
 * Timeline positions from the last accepted read to a read with counter @seq in a
 * decimated stream (one position per read): the first n >= 1 whose expected internal
 * index K(j0 + n) is at least @seq's advance over K(j0) (mod 256: r <= 128 keeps one
 * read's advance below 256). n - 1 reads were lost. An advance the read pattern does not
 * produce (a sender out of phase) lands on the next read past it: counted lost, never
 * interpolated. 0: the same counter again (a duplicate).
 */
static uint64_t decimated_advance(const struct stream *s, const struct stream_gyro *g, unsigned seq)
{
    double fi = s->int_rate_hz, fr = s->read_rate_hz;
    uint64_t j0, k0, n = 1;
    unsigned a;

    if (g->last_seq < 0) {
        uint64_t j = 0;
        if (!s->seq_starts_at_zero)
            return 1;
        while (readout_sample(fi, fr, j) < seq) /* K(j) < 256 here: K mod 256 = K */
            j++;
        return j + 1;
    }
    j0 = g->n - 1;
    k0 = readout_sample(fi, fr, j0);
    a = (seq - (unsigned)g->last_seq) & 0xFFu;
    if (a == 0)
        return 0;
    while (readout_sample(fi, fr, j0 + n) - k0 < a)
        n++;
    return n;
}

int stream_init(struct stream *s, const uint32_t *ids, size_t nids, uint32_t end_id,
                uint64_t max_samples)
{
    if (!s || (!ids && nids) || nids > STREAM_MAX_GYROS || max_samples == 0 ||
        end_id > CAN_SFF_MASK)
        return -EINVAL;
    memset(s, 0, sizeof *s);
    for (size_t i = 0; i < nids; i++) {
        if (ids[i] > CAN_SFF_MASK || ids[i] == end_id)
            return -EINVAL;
        for (size_t j = 0; j < i; j++)
            if (ids[j] == ids[i])
                return -EINVAL;
        s->g[i].can_id = ids[i];
        s->g[i].last_seq = -1;
    }
    s->ngyros = nids;
    s->end_id = end_id;
    s->max_samples = max_samples;
    return 0;
}

void stream_free(struct stream *s)
{
    if (!s)
        return;
    for (size_t i = 0; i < s->ngyros; i++) {
        free(s->g[i].counts);
        s->g[i].counts = NULL;
        s->g[i].cap = 0;
    }
}

int stream_gyro_index(const struct stream *s, uint32_t id)
{
    for (size_t i = 0; i < s->ngyros; i++)
        if (s->g[i].can_id == id)
            return (int)i;
    return -1;
}

/* Append @k copies of @v to the timeline, within max_samples. */
static int timeline_push(struct stream *s, struct stream_gyro *g, int16_t v, uint64_t k)
{
    if (g->n + k > s->max_samples) {
        s->overflow += g->n + k - s->max_samples;
        k = s->max_samples - g->n;
    }
    if (g->n + k > g->cap) {
        size_t ncap = g->cap ? g->cap : 4096;
        if (ncap > s->max_samples) /* the first block too stays within max_samples */
            ncap = (size_t)s->max_samples;
        while (ncap < g->n + k)
            ncap = ncap > s->max_samples / 2 ? (size_t)s->max_samples : 2 * ncap;
        int16_t *nc = realloc(g->counts, ncap * sizeof *nc);
        if (!nc)
            return -ENOMEM;
        g->counts = nc;
        g->cap = ncap;
    }
    for (uint64_t i = 0; i < k; i++)
        g->counts[g->n++] = v;
    return 0;
}

static int feed_sample(struct stream *s, struct stream_gyro *g, const struct frame_raw *f)
{
    uint64_t first_gap = s->seq_starts_at_zero ? f->seq + 1u : 1u;
    uint64_t gap = g->last_seq < 0 ? first_gap : (unsigned)((f->seq - g->last_seq) & 0xFF);
    bool nd = (f->gyro_out & FRAME_WORD_ND) != 0;
    int16_t v = frame_gyro_counts(f->gyro_out);
    int err;

    if (stream_decimates(s))
        gap = decimated_advance(s, g, f->seq);
    if (gap == 0 && !nd && !stream_decimates(s)) {
        g->stale++; /* a host read faster than the device: the same sample again, dropped */
        return 0;
    }
    if (gap == 0) {
        g->duplicates++;
        return 0;
    }
    if (g->last_seq < 0) {
        g->range_code = f->range_code;
        g->filter_m = f->filter_m;
    }
    if (gap > 1) {
        g->lost += gap - 1;
        err = timeline_push(s, g, AVAR_MISSING, gap - 1);
        if (err)
            return err;
    }
    g->last_seq = f->seq;
    g->frames++;
    g->status_seen |= f->status;
    g->last_temp = frame_temp_counts(f->temp_out);
    if (!nd)
        g->stale++;
    if (f->status & FRAME_ST_OVER_RANGE) {
        g->saturated++;
        v = AVAR_MISSING;
    }
    return timeline_push(s, g, v, 1);
}

static void feed_end(struct stream *s, uint32_t id, const uint8_t *data, uint8_t len)
{
    struct frame_end e;
    if (frame_end_decode(id, data, len, &e) == 0) {
        s->ended = true;
        s->end = e;
    } else {
        s->foreign++;
    }
}

int stream_feed(struct stream *s, uint32_t can_id, const uint8_t *data, uint8_t len,
                const struct timespec *ts)
{
    struct frame_raw f;
    struct stream_gyro *g;
    int i, r;

    if (can_id & CAN_ERR_FLAG) {
        s->error_frames++;
        return 0;
    }
    if (can_id & CAN_RTR_FLAG) {
        s->remote_frames++;
        return 0;
    }
    if (can_id & CAN_EFF_FLAG) {
        s->foreign++;
        return 0;
    }
    if (can_id == s->end_id) {
        feed_end(s, can_id, data, len);
        return 0;
    }
    i = stream_gyro_index(s, can_id);
    if (i < 0) {
        s->foreign++;
        return 0;
    }
    g = &s->g[i];
    r = frame_raw_decode(can_id, data, len, &f);
    if (r == -EBADMSG) {
        g->crc_errors++;
        return 0;
    }
    if (r < 0) {
        g->bad_frames++;
        return 0;
    }
    if (ts) {
        if (g->frames == 0)
            g->first_ts = *ts;
        g->last_ts = *ts;
    }
    return feed_sample(s, g, &f);
}

int stream_finish(struct stream *s)
{
    if (!s->ended)
        return 0;
    uint64_t want = stream_expected_len(s, s->end.samples);
    for (size_t i = 0; i < s->ngyros; i++) {
        struct stream_gyro *g = &s->g[i];
        if (g->n < want) {
            uint64_t k = want - g->n;
            g->lost += k;
            int err = timeline_push(s, g, AVAR_MISSING, k);
            if (err)
                return err;
        }
    }
    return 0;
}

bool stream_complete(const struct stream *s, uint64_t samples)
{
    for (size_t i = 0; i < s->ngyros; i++)
        if (s->g[i].n < samples)
            return false;
    return s->ngyros > 0;
}

/*
 * stream.c - frame classification, loss accounting and the sample timeline (stream.h).
 */
#include "analysis/stream.h"

#include <errno.h>
#include <linux/can.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/avar.h"
#include "core/readout.h"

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

#include "core/j1939.h"

_Static_assert(FRAME_ID_EXT == CAN_EFF_FLAG, "frame.h's 29-bit flag is SocketCAN's");

/* An ARI receive-time gap slot until stream_finish() (no ARI count is this low). */
#define STREAM_GAP ((int16_t)(INT16_MIN + 1))

static bool ari_id(uint32_t id, unsigned *sa)
{
    struct j1939_idf f;

    if (!(id & CAN_EFF_FLAG) || j1939_id_parse(id & CAN_EFF_MASK, &f) || f.pgn != J1939_PGN_ARI)
        return false;
    *sa = f.sa;
    return true;
}

int stream_init(struct stream *s, const uint32_t *ids, size_t nids, uint32_t end_id,
                uint64_t max_samples)
{
    if (!s || (!ids && nids) || nids > STREAM_MAX_GYROS || max_samples == 0 ||
        end_id > CAN_SFF_MASK)
        return -EINVAL;
    memset(s, 0, sizeof *s);
    for (size_t i = 0; i < nids; i++) {
        bool eff = (ids[i] & CAN_EFF_FLAG) != 0;
        unsigned sa;
        if (eff ? (ids[i] & ~(CAN_EFF_FLAG | CAN_EFF_MASK)) != 0
                : ids[i] > CAN_SFF_MASK || ids[i] == end_id)
            return -EINVAL;
        for (size_t j = 0; j < i && !ari_id(ids[i], &sa); j++)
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

int stream_set_ari(struct stream *s, size_t i, unsigned axis)
{
    unsigned sa, sa2;

    if (!s || i >= s->ngyros || axis > J1939_YAW || !ari_id(s->g[i].can_id, &sa))
        return -EINVAL;
    for (size_t j = 0; j < s->ngyros; j++)
        if (j != i && s->g[j].ari && s->g[j].ari_axis == axis && ari_id(s->g[j].can_id, &sa2) &&
            sa2 == sa)
            return -EINVAL;
    s->g[i].ari = true;
    s->g[i].ari_axis = axis;
    return 0;
}

int stream_gyro_index(const struct stream *s, uint32_t id)
{
    for (size_t i = 0; i < s->ngyros; i++)
        if (!s->g[i].ari && s->g[i].can_id == id)
            return (int)i;
    return -1;
}

/*
 * The longest timeline of @g: max_samples, and for an ARI gyro as many gap slots again
 * (its receive-time gaps may be undone at the end, stream_finish(), and must not push
 * samples out meanwhile).
 */
static uint64_t timeline_max(const struct stream *s, const struct stream_gyro *g)
{
    return g->ari && s->max_samples <= UINT64_MAX / 2 ? 2 * s->max_samples : s->max_samples;
}

/* Append @k copies of @v to the timeline, within timeline_max(). */
static int timeline_push(struct stream *s, struct stream_gyro *g, int16_t v, uint64_t k)
{
    uint64_t max = timeline_max(s, g);

    if (g->n + k > max) {
        s->overflow += g->n + k - max;
        k = max - g->n;
    }
    if (g->n + k > g->cap) {
        size_t ncap = g->cap ? g->cap : 4096;
        if (ncap > max) /* the first block too stays within the bound */
            ncap = (size_t)max;
        while (ncap < g->n + k)
            ncap = ncap > max / 2 ? (size_t)max : 2 * ncap;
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
    else if (g->last_seq >= 0 && gap >= 256u - STREAM_LATE_WINDOW) {
        g->duplicates++; /* a late frame: its position is taken (stream.h), dropped */
        return 0;
    }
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
    g->count_sum += frame_gyro_counts(f->gyro_out);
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

/* A frame of an id that is not ours: counted, and by id in the first STREAM_FOREIGN_IDS. */
static void count_foreign(struct stream *s, uint32_t id, const struct timespec *ts, bool fd)
{
    struct stream_foreign *f = NULL;

    s->foreign++;
    id &= CAN_EFF_FLAG | CAN_EFF_MASK;
    for (size_t i = 0; i < s->nforeign_ids && !f; i++)
        if (s->foreign_ids[i].id == id)
            f = &s->foreign_ids[i];
    if (!f && s->nforeign_ids == STREAM_FOREIGN_IDS) {
        s->foreign_other++;
        return;
    }
    if (!f) {
        f = &s->foreign_ids[s->nforeign_ids++];
        *f = (struct stream_foreign){.id = id};
    }
    f->frames++;
    f->fd |= fd;
    if (ts) {
        if (!f->has_ts)
            f->first_ts = *ts;
        f->last_ts = *ts;
        f->has_ts = true;
    }
}

static double ts_diff(const struct timespec *a, const struct timespec *b)
{
    return (double)(a->tv_sec - b->tv_sec) + 1e-9 * (double)(a->tv_nsec - b->tv_nsec);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The gap slots placed so far removed (a wrong period assumed placed them). */
static void ari_drop_gaps(struct stream_gyro *g)
{
    size_t w = 0;

    for (size_t r = 0; r < g->n; r++)
        if (g->counts[r] != STREAM_GAP)
            g->counts[w++] = g->counts[r];
    g->lost -= g->n - w;
    g->lost_by_time -= g->n - w < g->lost_by_time ? g->n - w : g->lost_by_time;
    g->n = w;
    g->pending = 0;
}

/*
 * One receive interval @dt of ARI gyro @g: after STREAM_ARI_LEARN of them, their median
 * is the frames' period; the assumed one is replaced by it when 25 % off (stream.h).
 */
static void ari_learn(const struct stream *s, struct stream_gyro *g, double dt)
{
    double sorted[STREAM_ARI_LEARN], p = s->ari_period_s;

    if (g->period_seen_s > 0.0 || g->nlearn >= STREAM_ARI_LEARN || !(dt >= 0.0))
        return;
    g->learn_dt[g->nlearn++] = dt;
    if (g->nlearn < STREAM_ARI_LEARN)
        return;
    memcpy(sorted, g->learn_dt, sizeof sorted);
    qsort(sorted, STREAM_ARI_LEARN, sizeof sorted[0], cmp_double);
    double med = 0.5 * (sorted[STREAM_ARI_LEARN / 2 - 1] + sorted[STREAM_ARI_LEARN / 2]);
    if (!(med > 0.0))
        return; /* frames back to back: the times say nothing, the assumed period stays */
    g->period_seen_s = med;
    if (p <= 1.25 * med && p >= 0.8 * med)
        return;
    g->period_s = med;
    g->period_from_frames = true;
    ari_drop_gaps(g);
}

/*
 * A late ARI frame after a gap: the frames since the gap fill its slots in arrival order
 * from the first (the first of them moves there from its time position), the slots not
 * taken back stay missing at the end of the gap.
 */
static void ari_reclaim(struct stream_gyro *g, int16_t v)
{
    if (g->gap_late == 0) {
        g->counts[g->gap_at] = g->counts[g->n - 1];
        g->counts[g->n - 1] = STREAM_GAP;
    }
    g->gap_late++;
    g->counts[g->gap_at + g->gap_late] = v;
    g->pending--;
    g->lost--;
    g->lost_by_time--;
    g->late++;
    g->frames++;
}

/* One ARI sample of gyro @g, received at @ts (may be NULL); see stream.h. */
static int ari_sample(struct stream *s, struct stream_gyro *g, const struct j1939_ari *a,
                      const uint8_t *data, const struct timespec *ts)
{
    unsigned ax = g->ari_axis;
    uint16_t raw = (uint16_t)(data[2 * ax] | (data[2 * ax + 1] << 8));
    int16_t v = a->has[ax] ? j1939_rate_counts(raw) : AVAR_MISSING;
    uint64_t gap = 1;
    double p = s->ari_period_s;

    if (ts && p > 0.0 && g->frames > 0) {
        double dt = ts_diff(ts, &g->last_ts);
        ari_learn(s, g, dt);
        p = g->period_s > 0.0 ? g->period_s : p;
        if (dt < 0.5 * p && g->pending) {
            g->last_ts = *ts;
            g->fom_seen |= 1u << a->fom[ax];
            ari_reclaim(g, a->fom[ax] == J1939_FOM_ERROR ? AVAR_MISSING : v);
            g->saturated += a->has[ax] && a->fom[ax] == J1939_FOM_ERROR;
            g->bad_frames += !a->has[ax] && a->fom[ax] == J1939_FOM_NA;
            return 0;
        }
        g->pending = 0;
        if (dt > 1.5 * p)
            gap = (uint64_t)fmin(floor(dt / p + 0.5), 0x1p62);
    }
    /* the gap slots present stay within max_samples, so that samples keep theirs */
    uint64_t budget = s->max_samples > g->lost_by_time ? s->max_samples - g->lost_by_time : 0;
    if (gap - 1 > budget)
        gap = budget + 1;
    if (ts) {
        if (g->frames == 0)
            g->first_ts = *ts;
        g->last_ts = *ts;
    }
    if (gap > 1) {
        int err = timeline_push(s, g, STREAM_GAP, gap - 1);
        if (err)
            return err;
        g->lost += gap - 1;
        g->lost_by_time += gap - 1;
        g->pending = gap - 1;
        g->gap_at = g->n - (gap - 1);
        g->gap_late = 0;
    }
    g->frames++;
    g->fom_seen |= 1u << a->fom[ax];
    if (a->fom[ax] == J1939_FOM_ERROR) {
        g->saturated++;
        v = AVAR_MISSING;
    } else if (!a->has[ax]) {
        g->bad_frames++;
    }
    return timeline_push(s, g, v, 1);
}

/* A 29-bit frame: an ARI of our source addresses, or foreign. */
static int feed_ari(struct stream *s, uint32_t can_id, const uint8_t *data, uint8_t len,
                    const struct timespec *ts)
{
    struct j1939_ari a;
    unsigned sa, gsa;
    bool ours = false;
    int bad = 1, err = 0;

    if (!ari_id(can_id, &sa)) {
        count_foreign(s, can_id, ts, false);
        return 0;
    }
    if (data)
        bad = j1939_ari_decode(data, len, &a);
    for (size_t i = 0; i < s->ngyros && !err; i++) {
        struct stream_gyro *g = &s->g[i];
        if (!g->ari || !ari_id(g->can_id, &gsa) || gsa != sa)
            continue;
        ours = true;
        if (bad)
            g->bad_frames++;
        else
            err = ari_sample(s, g, &a, data, ts);
    }
    if (!ours)
        count_foreign(s, can_id, ts, false);
    return err;
}

static void feed_end(struct stream *s, uint32_t id, const uint8_t *data, uint8_t len,
                     const struct timespec *ts)
{
    struct frame_end e;
    if (frame_end_decode(id, data, len, &e) == 0) {
        s->ended = true;
        s->end = e;
    } else {
        count_foreign(s, id, ts, false);
    }
}

int stream_set_batch(struct stream *s, size_t i)
{
    if (!s || i >= s->ngyros || s->g[i].ari)
        return -EINVAL;
    s->g[i].batch = true;
    return 0;
}

/* A CAN FD batch frame of gyro @g: its samples through feed_sample(), oldest first. */
static int feed_batch(struct stream *s, struct stream_gyro *g, uint32_t id, const uint8_t *data,
                      uint8_t len)
{
    struct frame_batch b;
    int r = frame_batch_decode(id, data, len, &b);

    if (r == -EBADMSG)
        g->crc_errors++;
    else if (r < 0)
        g->bad_frames++;
    if (r < 0)
        return 0;
    g->batch_frames++;
    for (unsigned j = 0; j < b.count && !r; j++) {
        bool over = (b.over_mask >> j) & 1u;
        struct frame_raw f = {
            .gyro_out = b.gyro_out[j],
            .temp_out = b.temp_out,
            .range_code = b.range_code,
            .filter_m = b.filter_m,
            .status =
                (uint8_t)((b.status & ~FRAME_ST_OVER_RANGE) | (over ? FRAME_ST_OVER_RANGE : 0)),
            .seq = (uint8_t)(b.seq + j),
        };
        r = feed_sample(s, g, &f);
    }
    return r;
}

int stream_set_housekeeping(struct stream *s, size_t i, uint32_t id)
{
    bool eff = (id & CAN_EFF_FLAG) != 0;

    if (!s || i >= s->ngyros || s->g[i].ari || (eff && (id & ~(CAN_EFF_FLAG | CAN_EFF_MASK))) ||
        (!eff && id > CAN_SFF_MASK))
        return -EINVAL;
    s->g[i].hk_id = id;
    s->g[i].has_hk = true;
    return 0;
}

/* The gyro whose housekeeping id this is, or NULL. */
static struct stream_gyro *hk_gyro(struct stream *s, uint32_t id)
{
    for (size_t i = 0; i < s->ngyros; i++)
        if (s->g[i].has_hk && s->g[i].hk_id == id)
            return &s->g[i];
    return NULL;
}

/* ANGL_OUT's step from @from to @to counts, taken in -8192..8191 (it wraps at 2^14). */
static int64_t angle_step(unsigned from, unsigned to)
{
    int64_t d = ((int64_t)to - (int64_t)from) & (FRAME_ANGLE_WRAP - 1);

    return d >= (int64_t)FRAME_ANGLE_WRAP / 2 ? d - FRAME_ANGLE_WRAP : d;
}

static void feed_hk(const struct stream *s, struct stream_gyro *g, uint32_t id, const uint8_t *data,
                    uint8_t len)
{
    struct frame_hk h;
    int r = frame_hk_decode(id, data, len, &h);
    unsigned supply, angl;

    if (r) {
        g->hk_crc_errors += r == -EBADMSG;
        g->hk_bad_frames += r != -EBADMSG;
        return;
    }
    supply = h.supply_out & 0x0FFFu;
    angl = h.angl_out & (FRAME_ANGLE_WRAP - 1);
    if (g->last_seq < 0 || h.seq != (unsigned)g->last_seq || stream_decimates(s))
        g->hk_unaligned++;
    if (g->hk_frames == 0) {
        g->hk_supply_min = g->hk_supply_max = supply;
        g->hk_sum_first = g->count_sum;
        g->hk_lost_first = g->lost;
    } else {
        g->hk_angl_advance += angle_step(g->hk_angl_last, angl);
    }
    g->hk_supply_min = supply < g->hk_supply_min ? supply : g->hk_supply_min;
    g->hk_supply_max = supply > g->hk_supply_max ? supply : g->hk_supply_max;
    g->hk_aux = h.aux_adc & 0x0FFFu;
    g->hk_angl_last = angl;
    g->hk_sum_last = g->count_sum;
    g->hk_lost_last = g->lost;
    g->hk_frames++;
}

double stream_hk_angle_check(const struct stream_gyro *g, double lsb_dps, double tau0_s,
                             double *advance_deg, double *integral_deg)
{
    double adv = (double)g->hk_angl_advance * FRAME_ANGLE_LSB_DEG;
    double integral = (double)(g->hk_sum_last - g->hk_sum_first) * lsb_dps * tau0_s;

    if (advance_deg)
        *advance_deg = adv;
    if (integral_deg)
        *integral_deg = integral;
    if (g->hk_frames < 2 || g->hk_unaligned || g->hk_lost_last != g->hk_lost_first)
        return NAN;
    return adv - integral;
}

int stream_feed(struct stream *s, uint32_t can_id, const uint8_t *data, uint8_t len,
                const struct timespec *ts)
{
    struct frame_raw f;
    struct stream_gyro *g;
    int i, r;

    s->fed++;
    if (can_id & CAN_ERR_FLAG) {
        s->error_frames++;
        return 0;
    }
    if (can_id & CAN_RTR_FLAG) {
        s->remote_frames++;
        return 0;
    }
    if (can_id == s->end_id) {
        feed_end(s, can_id, data, len, ts);
        return 0;
    }
    i = stream_gyro_index(s, can_id);
    if (i < 0 && (g = hk_gyro(s, can_id)) != NULL) {
        feed_hk(s, g, can_id, data, len);
        return 0;
    }
    if (i < 0 && (can_id & CAN_EFF_FLAG))
        return feed_ari(s, can_id, data, len, ts);
    if (i < 0) {
        count_foreign(s, can_id, ts, false);
        return 0;
    }
    g = &s->g[i];
    if (g->batch) {
        if (ts) {
            if (g->frames == 0)
                g->first_ts = *ts;
            g->last_ts = *ts;
        }
        return feed_batch(s, g, can_id, data, len);
    }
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

int stream_feed_fd(struct stream *s, uint32_t can_id, const uint8_t *data, uint8_t len,
                   const struct timespec *ts)
{
    int i = (can_id & (CAN_ERR_FLAG | CAN_RTR_FLAG)) ? -1 : stream_gyro_index(s, can_id);

    if (i < 0 || !s->g[i].batch) {
        s->fed++;
        if (can_id & CAN_ERR_FLAG)
            s->error_frames++;
        else if (can_id & CAN_RTR_FLAG)
            s->remote_frames++;
        else
            count_foreign(s, can_id, ts, true); /* only fd-batch gyros send CAN FD frames */
        return 0;
    }
    return stream_feed(s, can_id, data, len, ts);
}

/*
 * An ARI gyro's receive-time gaps at the end (stream.h): undone when the end-of-run count
 * shows fewer frames lost than the gaps say (a late sender), else kept as missing.
 */
static void ari_settle_gaps(const struct stream *s, struct stream_gyro *g)
{
    uint64_t really_lost = s->end.samples > g->frames ? s->end.samples - g->frames : 0;
    bool undo = s->ended && g->lost_by_time > really_lost;
    size_t w = 0;

    for (size_t r = 0; r < g->n; r++) {
        if (g->counts[r] != STREAM_GAP)
            g->counts[w++] = g->counts[r];
        else if (!undo)
            g->counts[w++] = AVAR_MISSING;
    }
    if (undo) {
        g->gaps_undone += g->n - w;
        g->lost -= g->n - w;
        g->lost_by_time = 0;
    }
    g->n = w;
    g->pending = 0;
}

int stream_finish(struct stream *s)
{
    for (size_t i = 0; i < s->ngyros; i++)
        if (s->g[i].ari)
            ari_settle_gaps(s, &s->g[i]);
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

uint64_t stream_scene_frames(const struct stream *s)
{
    uint64_t other = s->foreign + s->error_frames + s->remote_frames;
    return s->fed > other ? s->fed - other : 0;
}

bool stream_complete(const struct stream *s, uint64_t samples)
{
    for (size_t i = 0; i < s->ngyros; i++)
        if ((s->g[i].ari ? s->g[i].frames : s->g[i].n) < samples)
            return false;
    return s->ngyros > 0;
}

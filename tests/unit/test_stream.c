/*
 * test_stream.c - stream accounting (analysis/stream.c): classification of every frame
 * kind, sequence gaps (wrap 255 -> 0 included) stored as AVAR_MISSING at the right
 * positions, duplicates, the first-frame rule (seq_starts_at_zero), saturated and stale
 * samples, the end-of-run shortfall, the max_samples bound, stream_init's checks,
 * stream_complete, exact stored values, and a seeded property test with random drops;
 * J1939 ARI: decoding per axis, losses by receive time, late catch-up frames, FOMs.
 */
#include "testutil.h"

#include "analysis/avar.h"
#include "core/crc8.h"
#include "core/frame.h"
#include "core/j1939.h"
#include "analysis/stream.h"

#include <errno.h>
#include <linux/can.h>
#include <math.h>
#include <string.h>

#define GX  0x250u
#define GY  0x251u
#define END FRAME_DEFAULT_END_ID

static const uint32_t ids2[] = {GX, GY};

/* A valid raw-mirror payload for @id. */
static void mk_raw(uint32_t id, int counts, uint8_t seq, uint8_t status, bool nd,
                   uint8_t b[FRAME_DLC])
{
    struct frame_raw f = {
        .gyro_out = frame_gyro_word(counts, nd, status != 0),
        .temp_out = frame_temp_word(34, nd, status != 0),
        .range_code = FRAME_RANGE_320,
        .filter_m = 2,
        .status = status,
        .seq = seq,
    };

    assert_int_equal(frame_raw_encode(id, &f, b), 0);
}

/* Feed one valid sample frame. */
static void feed_sample(struct stream *s, uint32_t id, int counts, uint8_t seq)
{
    uint8_t b[FRAME_DLC];

    mk_raw(id, counts, seq, 0, true, b);
    assert_int_equal(stream_feed(s, id, b, FRAME_DLC, NULL), 0);
}

static void feed_end(struct stream *s, uint8_t ngyros, uint32_t samples)
{
    struct frame_end e = {.ngyros = ngyros, .samples = samples};
    uint8_t b[FRAME_DLC];

    assert_int_equal(frame_end_encode(END, &e, b), 0);
    assert_int_equal(stream_feed(s, END, b, FRAME_DLC, NULL), 0);
}

/* Put a valid CRC on @b for @id. */
static void recrc(uint32_t id, uint8_t b[FRAME_DLC])
{
    uint8_t msg[FRAME_DLC + 1] = {(uint8_t)(id & 0xFFu), (uint8_t)(id >> 8)};

    memcpy(&msg[2], b, FRAME_DLC - 1);
    b[FRAME_DLC - 1] = crc8_j1850(msg, sizeof msg);
}

static void init2(struct stream *s)
{
    assert_int_equal(stream_init(s, ids2, 2, END, 1000000), 0);
}

/* Nothing but the bus counters touched. */
static void assert_gyros_untouched(const struct stream *s)
{
    for (size_t i = 0; i < s->ngyros; i++) {
        const struct stream_gyro *g = &s->g[i];
        assert_int_equal(g->frames + g->lost + g->duplicates + g->crc_errors + g->bad_frames +
                             g->saturated + g->stale,
                         0);
        assert_int_equal(g->n, 0);
        assert_int_equal(g->last_seq, -1);
    }
}

static void test_stream_valid_sample_on_timeline(void **state)
{
    struct stream s;
    uint8_t b[FRAME_DLC];
    struct timespec ts = {.tv_sec = 17, .tv_nsec = 5};

    (void)state;
    init2(&s);
    mk_raw(GY, -171, 0, 0, true, b);
    assert_int_equal(stream_feed(&s, GY, b, FRAME_DLC, &ts), 0);
    assert_int_equal(s.g[1].frames, 1);
    assert_int_equal(s.g[1].n, 1);
    assert_int_equal(s.g[1].counts[0], -171);
    assert_int_equal(s.g[1].last_seq, 0);
    assert_int_equal(s.g[1].range_code, FRAME_RANGE_320);
    assert_int_equal(s.g[1].filter_m, 2);
    assert_int_equal(s.g[1].last_temp, 34);
    assert_int_equal(s.g[1].first_ts.tv_sec, 17);
    assert_int_equal(s.g[1].last_ts.tv_nsec, 5);
    assert_int_equal(s.g[0].frames, 0);
    assert_int_equal(s.g[0].n, 0);
    assert_int_equal(s.foreign + s.error_frames + s.remote_frames + s.overflow, 0);
    assert_false(s.ended);
    stream_free(&s);
}

static void test_stream_bad_crc_not_on_timeline(void **state)
{
    struct stream s;
    uint8_t b[FRAME_DLC];

    (void)state;
    init2(&s);
    mk_raw(GX, 5, 0, 0, true, b);
    b[0] ^= 0x01;
    assert_int_equal(stream_feed(&s, GX, b, FRAME_DLC, NULL), 0);
    /* a frame valid for GY carried under GX's id: the id is in the CRC */
    mk_raw(GY, 5, 0, 0, true, b);
    assert_int_equal(stream_feed(&s, GX, b, FRAME_DLC, NULL), 0);
    assert_int_equal(s.g[0].crc_errors, 2);
    assert_int_equal(s.g[0].frames, 0);
    assert_int_equal(s.g[0].n, 0);
    assert_int_equal(s.g[0].last_seq, -1);
    assert_int_equal(s.g[0].bad_frames, 0);
    assert_int_equal(s.foreign, 0);
    stream_free(&s);
}

static void test_stream_wrong_length_is_bad_frame(void **state)
{
    struct stream s;
    uint8_t b[FRAME_DLC];

    (void)state;
    init2(&s);
    mk_raw(GX, 5, 0, 0, true, b);
    for (uint8_t len = 0; len < FRAME_DLC; len++)
        assert_int_equal(stream_feed(&s, GX, b, len, NULL), 0);
    assert_int_equal(s.g[0].bad_frames, FRAME_DLC);
    assert_int_equal(s.g[0].crc_errors, 0);
    assert_int_equal(s.g[0].frames, 0);
    assert_int_equal(s.g[0].n, 0);
    stream_free(&s);
}

static void test_stream_invalid_range_code_is_bad_frame(void **state)
{
    struct stream s;
    uint8_t b[FRAME_DLC];

    (void)state;
    init2(&s);
    mk_raw(GX, 5, 0, 0, true, b);
    b[4] = (uint8_t)((b[4] & ~0x07u) | 3u); /* range code 3 */
    recrc(GX, b);
    assert_int_equal(stream_feed(&s, GX, b, FRAME_DLC, NULL), 0);
    mk_raw(GX, 5, 0, 0, true, b);
    b[4] |= 0x40u; /* reserved bit */
    recrc(GX, b);
    assert_int_equal(stream_feed(&s, GX, b, FRAME_DLC, NULL), 0);
    assert_int_equal(s.g[0].bad_frames, 2);
    assert_int_equal(s.g[0].crc_errors, 0);
    assert_int_equal(s.g[0].n, 0);
    assert_int_equal(s.g[0].last_seq, -1);
    stream_free(&s);
}

static void test_stream_end_frame(void **state)
{
    struct stream s;
    uint8_t b[FRAME_DLC];
    struct frame_end e = {.ngyros = 2, .samples = 123456};

    (void)state;
    init2(&s);
    /* a corrupted end frame is not an end */
    assert_int_equal(frame_end_encode(END, &e, b), 0);
    b[2] ^= 0x10;
    assert_int_equal(stream_feed(&s, END, b, FRAME_DLC, NULL), 0);
    assert_false(s.ended);
    assert_int_equal(s.foreign, 1);
    feed_end(&s, 2, 123456);
    assert_true(s.ended);
    assert_int_equal(s.end.ngyros, 2);
    assert_int_equal(s.end.samples, 123456);
    assert_gyros_untouched(&s);
    stream_free(&s);
}

static void test_stream_error_remote_foreign(void **state)
{
    struct stream s;
    uint8_t b[FRAME_DLC];

    (void)state;
    init2(&s);
    mk_raw(GX, 5, 0, 0, true, b);
    assert_int_equal(stream_feed(&s, GX | CAN_ERR_FLAG, b, FRAME_DLC, NULL), 0);
    assert_int_equal(stream_feed(&s, CAN_ERR_FLAG | 0x40u, b, 8, NULL), 0);
    assert_int_equal(s.error_frames, 2);
    assert_int_equal(stream_feed(&s, GX | CAN_RTR_FLAG, b, 0, NULL), 0);
    assert_int_equal(stream_feed(&s, GX | CAN_RTR_FLAG, b, FRAME_DLC, NULL), 0);
    assert_int_equal(s.remote_frames, 2);
    /* a 29-bit id equal to a gyro's 11-bit id, and to the end id, is foreign */
    assert_int_equal(stream_feed(&s, GX | CAN_EFF_FLAG, b, FRAME_DLC, NULL), 0);
    assert_int_equal(stream_feed(&s, END | CAN_EFF_FLAG, b, FRAME_DLC, NULL), 0);
    assert_int_equal(stream_feed(&s, 0x1ABCDEFu | CAN_EFF_FLAG, b, FRAME_DLC, NULL), 0);
    /* unknown 11-bit ids */
    assert_int_equal(stream_feed(&s, 0x252, b, FRAME_DLC, NULL), 0);
    assert_int_equal(stream_feed(&s, 0x000, b, 0, NULL), 0);
    assert_int_equal(stream_feed(&s, 0x7FF, b, FRAME_DLC, NULL), 0);
    assert_int_equal(s.foreign, 6);
    assert_int_equal(s.error_frames, 2);
    assert_int_equal(s.remote_frames, 2);
    assert_false(s.ended);
    assert_gyros_untouched(&s);
    stream_free(&s);
}

static void test_stream_gap_stores_missing(void **state)
{
    struct stream s;

    (void)state;
    init2(&s);
    feed_sample(&s, GX, 10, 0);
    feed_sample(&s, GX, 11, 1);
    feed_sample(&s, GX, 14, 4); /* 2 and 3 lost */
    feed_sample(&s, GX, 15, 5);
    feed_sample(&s, GX, 25, 15); /* 6..14 lost */
    const struct stream_gyro *g = &s.g[0];
    assert_int_equal(g->lost, 2 + 9);
    assert_int_equal(g->frames, 5);
    assert_int_equal(g->n, 16);
    for (size_t i = 0; i < g->n; i++) {
        if ((i >= 2 && i <= 3) || (i >= 6 && i <= 14))
            assert_int_equal(g->counts[i], AVAR_MISSING);
        else
            assert_int_equal(g->counts[i], (int)i + 10);
    }
    stream_free(&s);
}

static void test_stream_wrap_and_gap_across_wrap(void **state)
{
    struct stream s;

    (void)state;
    init2(&s);
    /* clean wrap 253, 254, 255, 0, 1 */
    for (int k = 0; k < 5; k++)
        feed_sample(&s, GX, k, (uint8_t)(253 + k));
    assert_int_equal(s.g[0].lost, 0);
    assert_int_equal(s.g[0].n, 5);
    assert_int_equal(s.g[0].last_seq, 1);
    /* gap across the wrap on GY: 250, then 3 (251..255, 0..2 lost = 8) */
    feed_sample(&s, GY, 100, 250);
    feed_sample(&s, GY, 101, 3);
    feed_sample(&s, GY, 102, 4);
    const struct stream_gyro *g = &s.g[1];
    assert_int_equal(g->lost, 8);
    assert_int_equal(g->n, 11);
    assert_int_equal(g->counts[0], 100);
    for (size_t i = 1; i <= 8; i++)
        assert_int_equal(g->counts[i], AVAR_MISSING);
    assert_int_equal(g->counts[9], 101);
    assert_int_equal(g->counts[10], 102);
    /* 255 -> 0 exactly at a gap of one frame: 254, 0 (255 lost); 4 -> 254 in two steps
       (a step of 250 would be 6 back: a late frame, STREAM_LATE_WINDOW) */
    feed_sample(&s, GY, 0, 130);
    feed_sample(&s, GY, 0, 254);
    feed_sample(&s, GY, 0, 0);
    assert_int_equal(g->lost, 8 + 125 + 123 + 1);
    assert_int_equal(g->duplicates, 0);
    stream_free(&s);
}

static void test_stream_duplicates_dropped(void **state)
{
    struct stream s;

    (void)state;
    init2(&s);
    feed_sample(&s, GX, 1, 7);
    feed_sample(&s, GX, 99, 7); /* the same counter again: dropped */
    feed_sample(&s, GX, 2, 8);
    feed_sample(&s, GX, 2, 8);
    feed_sample(&s, GX, 2, 8);
    feed_sample(&s, GX, 3, 9);
    const struct stream_gyro *g = &s.g[0];
    assert_int_equal(g->duplicates, 3);
    assert_int_equal(g->frames, 3);
    assert_int_equal(g->lost, 0);
    assert_int_equal(g->n, 3);
    assert_int_equal(g->counts[0], 1);
    assert_int_equal(g->counts[1], 2);
    assert_int_equal(g->counts[2], 3);
    stream_free(&s);
}

/* A late (reordered) frame: one lost and one duplicate, never a sample out of place. */
static void test_stream_reordered_frame_dropped(void **state)
{
    struct stream s;

    (void)state;
    init2(&s);
    feed_sample(&s, GX, 1, 254);
    feed_sample(&s, GX, 3, 0); /* 255 comes late, after 0 */
    feed_sample(&s, GX, 2, 255);
    feed_sample(&s, GX, 4, 1);
    feed_sample(&s, GX, 5, 17); /* 15 lost */
    feed_sample(&s, GX, 9, 1);  /* 16 steps back: still late */
    feed_sample(&s, GX, 6, 18);
    const struct stream_gyro *g = &s.g[0];
    assert_int_equal(g->duplicates, 2);
    assert_int_equal(g->lost, 16);
    assert_int_equal(g->frames, 5);
    assert_int_equal(g->n, 21);
    assert_int_equal(g->counts[0], 1);
    assert_int_equal(g->counts[1], AVAR_MISSING);
    assert_int_equal(g->counts[2], 3);
    assert_int_equal(g->counts[3], 4);
    assert_int_equal(g->counts[19], 5);
    assert_int_equal(g->counts[20], 6);
    /* 17 steps back is a forward gap of 239 (a loss), not a late frame */
    feed_sample(&s, GX, 7, 1);
    assert_int_equal(g->lost, 16 + 238);
    assert_int_equal(g->duplicates, 2);
    stream_free(&s);
}

static void test_stream_seq_starts_at_zero(void **state)
{
    struct stream s;

    (void)state;
    init2(&s);
    s.seq_starts_at_zero = true;
    feed_sample(&s, GX, 42, 5);
    feed_sample(&s, GY, 43, 0);
    assert_int_equal(s.g[0].lost, 5);
    assert_int_equal(s.g[0].n, 6);
    for (size_t i = 0; i < 5; i++)
        assert_int_equal(s.g[0].counts[i], AVAR_MISSING);
    assert_int_equal(s.g[0].counts[5], 42);
    assert_int_equal(s.g[1].lost, 0);
    assert_int_equal(s.g[1].n, 1);
    stream_free(&s);

    init2(&s); /* the default: a capture may start anywhere in the run */
    assert_false(s.seq_starts_at_zero);
    feed_sample(&s, GX, 42, 5);
    assert_int_equal(s.g[0].lost, 0);
    assert_int_equal(s.g[0].n, 1);
    assert_int_equal(s.g[0].counts[0], 42);
    stream_free(&s);
}

static void test_stream_over_range_saturated_missing(void **state)
{
    struct stream s;
    uint8_t b[FRAME_DLC];

    (void)state;
    init2(&s);
    feed_sample(&s, GX, 100, 0);
    mk_raw(GX, 4368, 1, FRAME_ST_OVER_RANGE, true, b);
    assert_int_equal(stream_feed(&s, GX, b, FRAME_DLC, NULL), 0);
    mk_raw(GX, -4368, 2, FRAME_ST_OVER_RANGE | FRAME_ST_ALARM1, true, b);
    assert_int_equal(stream_feed(&s, GX, b, FRAME_DLC, NULL), 0);
    /* another STATUS bit alone does not make a sample missing */
    mk_raw(GX, 7, 3, FRAME_ST_SUPPLY_LOW, true, b);
    assert_int_equal(stream_feed(&s, GX, b, FRAME_DLC, NULL), 0);
    const struct stream_gyro *g = &s.g[0];
    assert_int_equal(g->saturated, 2);
    assert_int_equal(g->frames, 4);
    assert_int_equal(g->lost, 0);
    assert_int_equal(g->n, 4);
    assert_int_equal(g->counts[0], 100);
    assert_int_equal(g->counts[1], AVAR_MISSING);
    assert_int_equal(g->counts[2], AVAR_MISSING);
    assert_int_equal(g->counts[3], 7);
    assert_int_equal(g->status_seen, FRAME_ST_OVER_RANGE | FRAME_ST_ALARM1 | FRAME_ST_SUPPLY_LOW);
    stream_free(&s);
}

static void test_stream_nd_clear_is_stale_but_kept(void **state)
{
    struct stream s;
    uint8_t b[FRAME_DLC];

    (void)state;
    init2(&s);
    feed_sample(&s, GX, 3, 0);
    mk_raw(GX, 3, 1, 0, false, b);
    assert_int_equal(stream_feed(&s, GX, b, FRAME_DLC, NULL), 0);
    assert_int_equal(s.g[0].stale, 1);
    assert_int_equal(s.g[0].frames, 2);
    assert_int_equal(s.g[0].n, 2);
    assert_int_equal(s.g[0].counts[1], 3);
    stream_free(&s);
}

static void test_stream_finish_appends_shortfall(void **state)
{
    struct stream s;

    (void)state;
    init2(&s);
    s.seq_starts_at_zero = true;
    for (int k = 0; k < 10; k++)
        feed_sample(&s, GX, k, (uint8_t)k);
    for (int k = 0; k < 4; k++)
        feed_sample(&s, GY, k, (uint8_t)k);
    /* no end frame: finish changes nothing */
    assert_int_equal(stream_finish(&s), 0);
    assert_int_equal(s.g[0].n, 10);
    assert_int_equal(s.g[1].n, 4);
    feed_end(&s, 2, 12);
    assert_int_equal(stream_finish(&s), 0);
    assert_int_equal(s.g[0].lost, 2);
    assert_int_equal(s.g[0].n, 12);
    assert_int_equal(s.g[1].lost, 8);
    assert_int_equal(s.g[1].n, 12);
    for (size_t i = 10; i < 12; i++)
        assert_int_equal(s.g[0].counts[i], AVAR_MISSING);
    for (size_t i = 4; i < 12; i++)
        assert_int_equal(s.g[1].counts[i], AVAR_MISSING);
    assert_int_equal(s.g[0].counts[9], 9);
    /* a second finish adds nothing */
    assert_int_equal(stream_finish(&s), 0);
    assert_int_equal(s.g[0].lost, 2);
    assert_int_equal(s.g[1].lost, 8);
    assert_int_equal(s.g[1].n, 12);
    stream_free(&s);

    /* an end count below what arrived removes nothing */
    init2(&s);
    for (int k = 0; k < 5; k++)
        feed_sample(&s, GX, k, (uint8_t)k);
    feed_end(&s, 2, 3);
    assert_int_equal(stream_finish(&s), 0);
    assert_int_equal(s.g[0].n, 5);
    assert_int_equal(s.g[0].lost, 0);
    assert_int_equal(s.g[1].n, 3); /* a gyro never heard: all missing */
    assert_int_equal(s.g[1].lost, 3);
    stream_free(&s);
}

static void test_stream_max_samples_bounds_timeline(void **state)
{
    struct stream s;

    (void)state;
    assert_int_equal(stream_init(&s, ids2, 2, END, 10), 0);
    for (int k = 0; k < 8; k++)
        feed_sample(&s, GX, k, (uint8_t)k);
    feed_sample(&s, GX, 99, 12); /* 4 missing + 1 sample = 5 more: 3 refused */
    assert_int_equal(s.g[0].n, 10);
    assert_int_equal(s.overflow, 3);
    assert_true(s.g[0].cap <= 10);
    for (int k = 0; k < 8; k++)
        assert_int_equal(s.g[0].counts[k], k);
    assert_int_equal(s.g[0].counts[8], AVAR_MISSING);
    assert_int_equal(s.g[0].counts[9], AVAR_MISSING);
    for (int k = 13; k < 20; k++)
        feed_sample(&s, GX, k, (uint8_t)k);
    assert_int_equal(s.g[0].n, 10);
    assert_int_equal(s.overflow, 10);
    assert_true(s.g[0].cap <= 10);
    /* the end frame's shortfall is bounded too */
    feed_end(&s, 2, 1000000);
    assert_int_equal(stream_finish(&s), 0);
    assert_int_equal(s.g[1].n, 10);
    assert_true(s.g[1].cap <= 10);
    /* both gyros' shortfalls count as lost in full, their refused part as overflow */
    assert_int_equal(s.g[0].lost, 4 + 1000000 - 10);
    assert_int_equal(s.g[1].lost, 1000000);
    assert_int_equal(s.overflow, 10 + 2 * (1000000 - 10));
    stream_free(&s);

    /* a larger bound: growth stops exactly there */
    assert_int_equal(stream_init(&s, ids2, 1, END, 5000), 0);
    for (int k = 0; k < 6000; k++)
        feed_sample(&s, GX, k % 1000, (uint8_t)k);
    assert_int_equal(s.g[0].n, 5000);
    assert_true(s.g[0].cap <= 5000);
    assert_int_equal(s.overflow, 1000);
    assert_int_equal(s.g[0].counts[4999], 4999 % 1000);
    stream_free(&s);
}

/*
 * A 29-bit raw gyro beside an 11-bit one of the same number: each frame goes to its own
 * gyro, and a payload whose CRC was made for the other id format is a CRC error.
 */
static void test_stream_extended_raw_id(void **state)
{
    const uint32_t xid = CAN_EFF_FLAG | GX;
    const uint32_t ids[] = {GX, xid};
    struct stream s;
    uint8_t b[FRAME_DLC];

    (void)state;
    assert_int_equal(stream_init(&s, ids, 2, END, 100), 0);
    assert_int_equal(stream_gyro_index(&s, xid), 1);
    assert_int_equal(stream_gyro_index(&s, GX), 0);
    feed_sample(&s, xid, 100, 0);
    feed_sample(&s, xid, 101, 1);
    feed_sample(&s, GX, -5, 0);
    mk_raw(GX, 7, 2, 0, true, b); /* the 11-bit CRC on the 29-bit id */
    assert_int_equal(stream_feed(&s, xid, b, FRAME_DLC, NULL), 0);
    mk_raw(xid, 7, 1, 0, true, b); /* and the other way round */
    assert_int_equal(stream_feed(&s, GX, b, FRAME_DLC, NULL), 0);
    assert_int_equal(s.g[1].frames, 2);
    assert_int_equal(s.g[1].counts[1], 101);
    assert_int_equal(s.g[1].crc_errors, 1);
    assert_int_equal(s.g[0].frames, 1);
    assert_int_equal(s.g[0].counts[0], -5);
    assert_int_equal(s.g[0].crc_errors, 1);
    mk_raw(CAN_EFF_FLAG | 0x1FFFFFFFu, 7, 1, 0, true, b); /* another 29-bit id: foreign */
    assert_int_equal(stream_feed(&s, CAN_EFF_FLAG | 0x1FFFFFFFu, b, FRAME_DLC, NULL), 0);
    assert_int_equal(s.foreign, 1);
    stream_free(&s);
}

/* A housekeeping frame for gyro GX's sample @seq with ANGL_OUT @angl and SUPPLY_OUT @supply. */
static void feed_hk(struct stream *s, unsigned angl, unsigned supply, uint8_t seq)
{
    struct frame_hk h = {.supply_out = frame_u12_word((int)supply, true, false),
                         .aux_adc = frame_u12_word(100, true, false),
                         .angl_out = frame_angle_word(angl, true, false),
                         .seq = seq};
    uint8_t b[FRAME_DLC];

    assert_int_equal(frame_hk_encode(0x260, &h, b), 0);
    assert_int_equal(stream_feed(s, 0x260, b, FRAME_DLC, NULL), 0);
}

/*
 * Housekeeping: supply min/max, the wrapped ANGL_OUT advance against the sum of the counts
 * received between the first and the last frame; n/a after a loss or a misaligned frame.
 */
static void test_stream_housekeeping(void **state)
{
    struct stream s;
    uint8_t b[FRAME_DLC];
    double adv, integ;

    (void)state;
    assert_int_equal(stream_init(&s, ids2, 2, END, 100), 0);
    assert_int_equal(stream_set_housekeeping(&s, 0, 0x260), 0);
    assert_int_equal(stream_set_housekeeping(&s, 2, 0x261), -EINVAL);
    assert_int_equal(stream_set_housekeeping(&s, 1, 0x800), -EINVAL);
    feed_sample(&s, GX, 1000, 0);
    feed_hk(&s, 16000, 2730, 0);
    assert_true(isnan(stream_hk_angle_check(&s.g[0], 1.0, 1.0, NULL, NULL))); /* 1 frame */
    feed_sample(&s, GX, 300, 1);
    feed_sample(&s, GX, 200, 2);
    feed_hk(&s, 116, 2600, 2); /* 16000 + 500 wraps to 116 */
    assert_int_equal(s.g[0].hk_frames, 2);
    assert_int_equal(s.g[0].hk_angl_advance, 500);
    assert_int_equal(s.g[0].hk_supply_min, 2600);
    assert_int_equal(s.g[0].hk_supply_max, 2730);
    assert_int_equal(s.g[0].hk_aux, 100);
    assert_int_equal(s.g[0].hk_angl_last, 116);
    /* counts after the first frame: 500; at lsb x tau0 = 0.03663 deg the same angle */
    double d = stream_hk_angle_check(&s.g[0], 0.07326, 0.5, &adv, &integ);
    assert_abs(adv, 500 * 0.03663, 1e-9);
    assert_abs(integ, 500 * 0.03663, 1e-9);
    assert_abs(d, 0.0, 1e-9);
    /* a CRC error and a bad length are counted, not used */
    memset(b, 0, sizeof b);
    assert_int_equal(stream_feed(&s, 0x260, b, FRAME_DLC, NULL), 0);
    assert_int_equal(stream_feed(&s, 0x260, b, 5, NULL), 0);
    assert_int_equal(s.g[0].hk_crc_errors, 1);
    assert_int_equal(s.g[0].hk_bad_frames, 1);
    assert_int_equal(s.foreign, 0);
    /* a lost sample between the frames: n/a */
    feed_sample(&s, GX, 10, 4);
    feed_hk(&s, 126, 2730, 4);
    assert_true(isnan(stream_hk_angle_check(&s.g[0], 0.07326, 0.5, NULL, NULL)));
    stream_free(&s);
    /* a frame whose counter is not the last sample's: unaligned, n/a */
    assert_int_equal(stream_init(&s, ids2, 2, END, 100), 0);
    assert_int_equal(stream_set_housekeeping(&s, 0, 0x260), 0);
    feed_sample(&s, GX, 1, 0);
    feed_hk(&s, 0, 2730, 0);
    feed_sample(&s, GX, 1, 1);
    feed_hk(&s, 0, 2730, 0);
    assert_int_equal(s.g[0].hk_unaligned, 1);
    assert_true(isnan(stream_hk_angle_check(&s.g[0], 0.07326, 0.5, NULL, NULL)));
    stream_free(&s);
}

/* A batch of @k samples of gyro GX from counter @seq: counts seq*10 + j, @over marked. */
static void feed_batch_frame(struct stream *s, uint8_t seq, unsigned k, uint32_t over)
{
    struct frame_batch b = {.seq = seq,
                            .count = (uint8_t)k,
                            .range_code = FRAME_RANGE_320,
                            .filter_m = 2,
                            .temp_out = frame_temp_word(34, true, false),
                            .over_mask = over,
                            .status = over ? FRAME_ST_OVER_RANGE : 0};
    uint8_t d[FRAME_FD_MAX];

    for (unsigned j = 0; j < k; j++)
        b.gyro_out[j] = frame_gyro_word(seq * 10 + (int)j, true, (over >> j) & 1u);
    int len = frame_batch_encode(GX, &b, d);
    assert_true(len > 8);
    assert_int_equal(stream_feed_fd(s, GX, d, (uint8_t)len, NULL), 0);
}

/*
 * fd-batch: k samples per CAN FD frame on the timeline in order, a lost frame is k lost
 * samples, the over-range mask marks exactly its samples, a classic frame on the id is a
 * bad frame, and CAN FD frames of other gyros are foreign.
 */
static void test_stream_fd_batch(void **state)
{
    struct stream s;
    uint8_t b[FRAME_DLC];
    (void)state;

    assert_int_equal(stream_init(&s, ids2, 2, END, 1000), 0);
    s.seq_starts_at_zero = true;
    assert_int_equal(stream_set_batch(&s, 0), 0);
    assert_int_equal(stream_set_batch(&s, 2), -EINVAL);
    feed_batch_frame(&s, 0, 8, 0);
    feed_batch_frame(&s, 16, 8, 0x05); /* 8..15 lost */
    feed_batch_frame(&s, 24, 3, 0);    /* a short last batch */
    assert_int_equal(s.g[0].batch_frames, 3);
    assert_int_equal(s.g[0].frames, 19);
    assert_int_equal(s.g[0].lost, 8);
    assert_int_equal(s.g[0].saturated, 2);
    assert_int_equal(s.g[0].n, 27);
    for (int j = 0; j < 8; j++)
        assert_int_equal(s.g[0].counts[j], j);
    for (int j = 8; j < 16; j++)
        assert_int_equal(s.g[0].counts[j], AVAR_MISSING);
    assert_int_equal(s.g[0].counts[16], AVAR_MISSING); /* mask bit 0 */
    assert_int_equal(s.g[0].counts[17], 161);
    assert_int_equal(s.g[0].counts[18], AVAR_MISSING); /* mask bit 2 */
    assert_int_equal(s.g[0].counts[26], 242);
    mk_raw(GX, 1, 27, 0, true, b); /* a classic raw frame on a batch id: bad length */
    assert_int_equal(stream_feed(&s, GX, b, FRAME_DLC, NULL), 0);
    assert_int_equal(s.g[0].bad_frames, 1);
    mk_raw(GY, 1, 0, 0, true, b); /* a CAN FD frame on a raw gyro: foreign */
    assert_int_equal(stream_feed_fd(&s, GY, b, FRAME_DLC, NULL), 0);
    assert_int_equal(s.foreign, 1);
    assert_int_equal(s.g[1].frames, 0);
    stream_free(&s);
}

static void test_stream_init_rejects(void **state)
{
    struct stream s;
    uint32_t ids[STREAM_MAX_GYROS + 1];

    (void)state;
    for (uint32_t i = 0; i <= STREAM_MAX_GYROS; i++)
        ids[i] = 0x300 + i;
    assert_int_equal(stream_init(&s, ids, STREAM_MAX_GYROS, END, 10), 0);
    assert_int_equal(s.ngyros, STREAM_MAX_GYROS);
    for (size_t i = 0; i < STREAM_MAX_GYROS; i++) {
        assert_int_equal(s.g[i].can_id, ids[i]);
        assert_int_equal(s.g[i].last_seq, -1);
        assert_int_equal(stream_gyro_index(&s, ids[i]), (int)i);
    }
    assert_int_equal(stream_gyro_index(&s, 0x250), -1);
    stream_free(&s);
    assert_int_equal(stream_init(&s, ids, STREAM_MAX_GYROS + 1, END, 10), -EINVAL);

    const uint32_t too_big[] = {0x250, 0x800};
    assert_int_equal(stream_init(&s, too_big, 2, END, 10), -EINVAL);
    const uint32_t eff_bad[] = {0x250 | CAN_EFF_FLAG | CAN_RTR_FLAG};
    assert_int_equal(stream_init(&s, eff_bad, 1, END, 10), -EINVAL);
    const uint32_t eff_dup[] = {0x250 | CAN_EFF_FLAG, 0x250 | CAN_EFF_FLAG};
    assert_int_equal(stream_init(&s, eff_dup, 2, END, 10), -EINVAL);
    const uint32_t dup[] = {0x250, 0x251, 0x250};
    assert_int_equal(stream_init(&s, dup, 3, END, 10), -EINVAL);
    const uint32_t is_end[] = {0x250, END};
    assert_int_equal(stream_init(&s, is_end, 2, END, 10), -EINVAL);
    assert_int_equal(stream_init(&s, ids2, 2, 0x800, 10), -EINVAL);
    assert_int_equal(stream_init(&s, ids2, 2, END, 0), -EINVAL);
    assert_int_equal(stream_init(&s, NULL, 2, END, 10), -EINVAL);
    assert_int_equal(stream_init(NULL, ids2, 2, END, 10), -EINVAL);
    /* boundary ids are fine */
    const uint32_t edge[] = {0x000, 0x7FF};
    assert_int_equal(stream_init(&s, edge, 2, END, 10), 0);
    stream_free(&s);
    stream_free(NULL);
}

static void test_stream_complete(void **state)
{
    struct stream s;

    (void)state;
    init2(&s);
    assert_false(stream_complete(&s, 3));
    for (int k = 0; k < 3; k++)
        feed_sample(&s, GX, k, (uint8_t)k);
    assert_false(stream_complete(&s, 3));
    feed_sample(&s, GY, 0, 0);
    feed_sample(&s, GY, 0, 2); /* a gap counts as positions */
    assert_true(stream_complete(&s, 3));
    assert_false(stream_complete(&s, 4));
    stream_free(&s);
    assert_int_equal(stream_init(&s, NULL, 0, END, 10), 0);
    assert_false(stream_complete(&s, 0)); /* no gyros: never complete */
    stream_free(&s);
}

static void test_stream_values_exact(void **state)
{
    static const int counts[] = {-8192, -8191, -4368, -1, 0, 1, 4368, 8190, 8191};
    const size_t n = sizeof counts / sizeof counts[0];
    struct stream s;
    uint8_t b[FRAME_DLC];

    (void)state;
    init2(&s);
    for (size_t i = 0; i < n; i++) {
        for (int flags = 0; flags < 4; flags++) {
            struct frame_raw f = {
                .gyro_out = frame_gyro_word(counts[i], flags & 1, flags & 2),
                .temp_out = frame_temp_word(-2048 + (int)i, true, false),
                .range_code = FRAME_RANGE_80,
                .seq = (uint8_t)(4 * i + (size_t)flags),
            };
            assert_int_equal(frame_raw_encode(GY, &f, b), 0);
            assert_int_equal(stream_feed(&s, GY, b, FRAME_DLC, NULL), 0);
            assert_int_equal(s.g[1].counts[s.g[1].n - 1], frame_gyro_counts(f.gyro_out));
            assert_int_equal(s.g[1].counts[s.g[1].n - 1], counts[i]);
            assert_int_equal(s.g[1].last_temp, -2048 + (int)i);
        }
    }
    assert_int_equal(s.g[1].n, 4 * n);
    assert_int_equal(s.g[1].stale, 2 * n);
    assert_int_equal(s.g[1].range_code, FRAME_RANGE_80);
    assert_int_equal(s.g[1].lost, 0);
    stream_free(&s);
}

/* Read j of a 256 SPS device read at 50 Hz carries internal sample j * 128 / 25 (r = 5.12). */
static uint8_t paper_seq(uint64_t j)
{
    return (uint8_t)((j * 128 / 25) & 0xFFu);
}

/*
 * A decimated stream (r = 5.12): one timeline position per read; a missing read, a gap
 * across the counter's wrap (K 250 -> 261), a long gap of 45 reads (advance 230 < 256),
 * and the tail found by the end-of-run frame's read count. Each read's counts value is
 * its read index, so the position of every sample is checked.
 */
static void test_stream_decimated_reads_loss(void **state)
{
    struct stream s;
    const uint64_t reads = 400;
    bool sent[400];

    (void)state;
    init2(&s);
    s.seq_starts_at_zero = true;
    assert_int_equal(stream_set_readout(&s, 256.0, 50.0), 0);
    assert_true(stream_decimates(&s));
    for (uint64_t j = 0; j < reads; j++)
        sent[j] = true;
    sent[0] = sent[1] = false; /* the first two: found from the first counter (K(2) = 10) */
    sent[10] = false;          /* one read: advance 10 or 11 instead of 5 or 6 */
    for (uint64_t j = 48; j <= 50; j++)
        sent[j] = false; /* K(47) = 240 -> K(51) = 261: across the wrap */
    for (uint64_t j = 100; j < 145; j++)
        sent[j] = false; /* 45 reads: K(99) = 506 -> K(145) = 742, advance 236 */
    for (uint64_t j = 390; j < reads; j++)
        sent[j] = false; /* the tail: only the end-of-run count sees it */
    uint64_t want_lost = 0;
    for (uint64_t j = 0; j < reads; j++) {
        if (sent[j])
            feed_sample(&s, GX, (int)j, paper_seq(j));
        want_lost += !sent[j];
    }
    /* the same counter again is a duplicate */
    feed_sample(&s, GY, 1, paper_seq(0));
    feed_sample(&s, GY, 2, paper_seq(0));
    assert_int_equal(s.g[1].duplicates, 1);
    assert_int_equal(s.g[1].n, 1);
    feed_end(&s, 2, (uint32_t)reads);
    assert_int_equal(stream_finish(&s), 0);
    const struct stream_gyro *g = &s.g[0];
    assert_int_equal(g->n, reads);
    assert_int_equal(g->lost, want_lost);
    assert_int_equal(g->frames, reads - want_lost);
    assert_int_equal(g->duplicates, 0);
    for (uint64_t j = 0; j < reads; j++)
        assert_int_equal(g->counts[j], sent[j] ? (int)j : AVAR_MISSING);
    stream_free(&s);
}

/*
 * Reads twice as fast as the device (r = 0.5): ND = 0 repeats of a sample are dropped
 * (stale), the timeline is per internal sample; a lost ND = 1 read leaves its ND = 0 twin,
 * which is kept; the end-of-run frame's 2 S reads mean S positions.
 */
static void test_stream_fast_reads_drop_repeats(void **state)
{
    struct stream s;
    uint8_t b[FRAME_DLC];
    const uint64_t samples = 300;

    (void)state;
    init2(&s);
    s.seq_starts_at_zero = true;
    assert_int_equal(stream_set_readout(&s, 100.0, 200.0), 0);
    assert_false(stream_decimates(&s));
    for (uint64_t j = 0; j < 2 * samples; j++) {
        uint64_t k = j / 2;
        bool nd = j % 2 == 0;
        if (j == 20 || (j >= 100 && j < 104) || j >= 2 * samples - 10)
            continue; /* ND = 1 read of sample 10 lost; samples 50, 51 lost; the tail */
        mk_raw(GX, (int)k, (uint8_t)(k & 0xFFu), 0, nd, b);
        assert_int_equal(stream_feed(&s, GX, b, FRAME_DLC, NULL), 0);
    }
    feed_end(&s, 2, (uint32_t)(2 * samples));
    assert_int_equal(stream_finish(&s), 0);
    const struct stream_gyro *g = &s.g[0];
    assert_int_equal(stream_expected_len(&s, 2 * samples), samples);
    assert_int_equal(g->n, samples);
    assert_int_equal(g->duplicates, 0);
    assert_int_equal(g->lost, 2 + 5);
    assert_int_equal(g->frames, samples - 7);
    assert_int_equal(g->stale, (samples - 8) + 1); /* dropped repeats + the kept twin */
    for (uint64_t k = 0; k < samples; k++)
        assert_int_equal(g->counts[k],
                         (k == 50 || k == 51 || k >= samples - 5) ? AVAR_MISSING : (int)k);
    assert_int_equal(stream_set_readout(&s, 256.0, 1.99), -EINVAL); /* r > 128 */
    assert_int_equal(stream_set_readout(&s, 256.0, 2.0), 0);
    assert_int_equal(stream_set_readout(&s, 0.0, 2.0), -EINVAL);
    stream_free(&s);
}

/* A local 64-bit LCG (Knuth's MMIX constants); the high bits are used. */
static uint64_t lcg_state;

static uint32_t lcg_next(void)
{
    lcg_state = lcg_state * 6364136223846793005u + 1442695040888963407u;
    return (uint32_t)(lcg_state >> 33);
}

static void run_property(uint64_t seed, bool from_zero)
{
    enum { SAMPLES = 3000 };
    static int16_t want[SAMPLES];
    static bool sent[SAMPLES];
    struct stream s;
    uint64_t first = UINT64_MAX, last = 0, frames = 0, dups = 0;
    unsigned drop_pct, dup_pct, run = 0;

    lcg_state = seed;
    drop_pct = 1 + lcg_next() % 40;
    dup_pct = lcg_next() % 5;
    assert_int_equal(stream_init(&s, ids2, 2, END, 1000000), 0);
    s.seq_starts_at_zero = from_zero;
    for (uint64_t k = 0; k < SAMPLES; k++) {
        want[k] = (int16_t)((int)(lcg_next() % 16384u) - 8192);
        /* a drop run never reaches 255 frames (a gap of 256 is invisible to the counter) */
        sent[k] = lcg_next() % 100 >= drop_pct || run >= 254;
        run = sent[k] ? 0 : run + 1;
        /* GY interleaved, never dropped */
        feed_sample(&s, GY, (int)(k % 8192), (uint8_t)k);
        if (!sent[k])
            continue;
        feed_sample(&s, GX, want[k], (uint8_t)k);
        if (first == UINT64_MAX)
            first = k;
        last = k;
        frames++;
        if (lcg_next() % 100 < dup_pct) {
            feed_sample(&s, GX, want[k], (uint8_t)k);
            dups++;
        }
    }
    const struct stream_gyro *g = &s.g[0];
    uint64_t base = from_zero ? 0 : first;
    assert_true(first != UINT64_MAX);
    assert_int_equal(g->frames, frames);
    assert_int_equal(g->duplicates, dups);
    assert_int_equal(g->n, last + 1 - base);
    assert_int_equal(g->lost + g->frames, g->n);
    for (uint64_t k = base; k <= last; k++) {
        if (sent[k])
            assert_int_equal(g->counts[k - base], want[k]);
        else
            assert_int_equal(g->counts[k - base], AVAR_MISSING);
    }
    assert_int_equal(s.g[1].n, SAMPLES);
    assert_int_equal(s.g[1].lost, 0);
    /* with the end frame every position up to the run's count is accounted for */
    if (from_zero) {
        feed_end(&s, 2, SAMPLES);
        assert_int_equal(stream_finish(&s), 0);
        assert_int_equal(g->n, SAMPLES);
        assert_int_equal(g->lost + g->frames, SAMPLES);
    }
    stream_free(&s);
}

static void test_stream_property_random_drops(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 60; seed++)
        run_property(seed * 0x9E3779B97F4A7C15u, seed % 2 == 0);
}

/* ---- J1939 ARI ----------------------------------------------------------------------- */

#define ARI_SA     0x80u
#define ARI_ID     (CAN_EFF_FLAG | 0x0CF02A80u) /* priority 3, PGN 61482, SA 0x80 */
#define ARI_PERIOD 0.01                         /* s */

/* Gyros 0 and 1: pitch and yaw of SA 0x80; gyro 2: raw 0x250. */
static void init_ari(struct stream *s, double period)
{
    const uint32_t ids[] = {ARI_ID, ARI_ID, GX};

    assert_int_equal(stream_init(s, ids, 3, END, 1000), 0);
    assert_int_equal(stream_set_ari(s, 0, J1939_PITCH), 0);
    assert_int_equal(stream_set_ari(s, 1, J1939_YAW), 0);
    s->ari_period_s = period;
}

/* An ARI with pitch @p and yaw @y deg/s (NaN: absent), FOM @fom on both, fed at @t s. */
static int feed_ari_at(struct stream *s, uint32_t id, double p, double y, uint8_t fom, double t)
{
    struct j1939_ari a = {.has = {!isnan(p), false, !isnan(y)},
                          .rate_dps = {p, 0.0, y},
                          .fom = {fom, J1939_FOM_NA, fom},
                          .latency_ms = 10.0};
    struct timespec ts = {.tv_sec = (time_t)floor(t),
                          .tv_nsec = (long)((t - floor(t)) * 1e9 + 0.5)};
    uint8_t b[J1939_DLC];

    assert_int_equal(j1939_ari_encode(&a, b), 0);
    return stream_feed(s, id, b, J1939_DLC, t < 0 ? NULL : &ts);
}

static void test_stream_ari_axes_in_128th_counts(void **state)
{
    struct stream s;
    (void)state;

    init_ari(&s, ARI_PERIOD);
    assert_int_equal(feed_ari_at(&s, ARI_ID, 12.5, -0.0078125, J1939_FOM_OK, 100.0), 0);
    assert_int_equal(feed_ari_at(&s, ARI_ID, -250.0 + 1.0 / 128, 1.0, J1939_FOM_DEGRADED, 100.01),
                     0);
    /* counts of 1/128 deg/s: 12.5 * 128 = 1600, -1, then -31999 and 128 */
    assert_int_equal(s.g[0].n, 2);
    assert_int_equal(s.g[0].counts[0], 1600);
    assert_int_equal(s.g[0].counts[1], -31999);
    assert_int_equal(s.g[1].counts[0], -1);
    assert_int_equal(s.g[1].counts[1], 128);
    assert_int_equal(s.g[0].fom_seen, (1u << J1939_FOM_OK) | (1u << J1939_FOM_DEGRADED));
    assert_int_equal(s.g[0].lost + s.g[1].lost + s.g[2].frames, 0);
    /* the priority does not matter; another SA or PGN is foreign */
    assert_int_equal(feed_ari_at(&s, (ARI_ID & ~(7u << 26)) | (6u << 26), 1.0, 2.0, 0, 100.02), 0);
    assert_int_equal(s.g[0].n, 3);
    assert_int_equal(feed_ari_at(&s, ARI_ID + 1, 1.0, 2.0, 0, 100.03), 0);
    assert_int_equal(feed_ari_at(&s, CAN_EFF_FLAG | 0x0CF02B80u, 1.0, 2.0, 0, 100.03), 0);
    assert_int_equal(s.foreign, 2);
    assert_int_equal(s.g[0].n, 3);
    /* a raw frame on the 29-bit id's low bits does not reach the ARI gyros */
    feed_sample(&s, GX, 5, 0);
    assert_int_equal(s.g[2].n, 1);
    assert_int_equal(s.g[0].n, 3);
    stream_free(&s);
}

static void test_stream_ari_gap_by_receive_time(void **state)
{
    struct stream s;
    (void)state;

    init_ari(&s, ARI_PERIOD);
    feed_ari_at(&s, ARI_ID, 1.0, 1.0, 0, 10.0);
    feed_ari_at(&s, ARI_ID, 2.0, 2.0, 0, 10.0149); /* 1.49 periods: no loss */
    feed_ari_at(&s, ARI_ID, 3.0, 3.0, 0, 10.0451); /* 3.02 periods: 2 lost */
    feed_ari_at(&s, ARI_ID, 4.0, 4.0, 0, 10.0551); /* on time: the gap stands */
    feed_ari_at(&s, ARI_ID, 5.0, 5.0, 0, 10.0552); /* early, but no gap open: a sample */
    assert_int_equal(stream_finish(&s), 0);        /* no end-of-run frame: the gap stays */
    const int16_t want[] = {128, 256, AVAR_MISSING, AVAR_MISSING, 384, 512, 640};
    assert_int_equal(s.g[0].n, 7);
    for (size_t k = 0; k < 7; k++)
        assert_int_equal(s.g[0].counts[k], want[k]);
    assert_int_equal(s.g[0].lost, 2);
    assert_int_equal(s.g[0].lost_by_time, 2);
    assert_int_equal(s.g[1].lost_by_time, 2);
    assert_int_equal(s.g[0].frames, 5);
    /* the end-of-run count adds what is missing at the end */
    feed_end(&s, 2, 9);
    assert_int_equal(stream_finish(&s), 0);
    assert_int_equal(s.g[0].n, 9);
    assert_int_equal(s.g[0].lost, 4);
    assert_int_equal(s.g[0].lost_by_time, 2);
    stream_free(&s);
}

/* A sender that stalled 4 periods and then sent its backlog back to back loses nothing. */
static void test_stream_ari_late_frames_reclaim(void **state)
{
    struct stream s;
    (void)state;

    init_ari(&s, ARI_PERIOD);
    feed_ari_at(&s, ARI_ID, 1.0, 1.0, 0, 20.00);
    feed_ari_at(&s, ARI_ID, 2.0, 2.0, 0, 20.04);   /* due at 20.01: 3 slots open */
    feed_ari_at(&s, ARI_ID, 3.0, 3.0, 0, 20.0401); /* the backlog, 0.1 ms apart */
    feed_ari_at(&s, ARI_ID, 4.0, 4.0, 2, 20.0402); /* FOM 2: its slot stays missing */
    feed_ari_at(&s, ARI_ID, 5.0, 5.0, 0, 20.0403);
    feed_ari_at(&s, ARI_ID, 6.0, 6.0, 0, 20.05); /* on schedule again */
    assert_int_equal(stream_finish(&s), 0);
    const int16_t want[] = {128, 256, 384, AVAR_MISSING, 640, 768};
    assert_int_equal(s.g[0].n, 6);
    for (size_t k = 0; k < 6; k++)
        assert_int_equal(s.g[0].counts[k], want[k]);
    assert_int_equal(s.g[0].lost, 0);
    assert_int_equal(s.g[0].lost_by_time, 0);
    assert_int_equal(s.g[0].late, 3);
    assert_int_equal(s.g[0].saturated, 1);
    assert_int_equal(s.g[0].frames, 6);
    /* a partial backlog: 2 of 3 open slots taken back, 1 lost */
    feed_ari_at(&s, ARI_ID, 7.0, 7.0, 0, 20.09);
    feed_ari_at(&s, ARI_ID, 8.0, 8.0, 0, 20.0901);
    feed_ari_at(&s, ARI_ID, 9.0, 9.0, 0, 20.0902);
    feed_ari_at(&s, ARI_ID, 10.0, 10.0, 0, 20.1); /* 0.98 periods later: the gap closes */
    assert_int_equal(stream_finish(&s), 0);
    const int16_t tail[] = {896, 1024, 1152, AVAR_MISSING, 1280};
    assert_int_equal(s.g[0].n, 11);
    for (size_t k = 0; k < 5; k++)
        assert_int_equal(s.g[0].counts[6 + k], tail[k]);
    assert_int_equal(s.g[0].lost, 1);
    assert_int_equal(s.g[0].lost_by_time, 1);
    assert_int_equal(s.g[0].late, 5);
    stream_free(&s);
}

/* A sender late by 3 periods that never caught up fast enough: the end-of-run count says
 * nothing was lost, so the gap is undone; with one frame really lost, it stays. */
static void test_stream_ari_gaps_settled_by_end_count(void **state)
{
    struct stream s;
    (void)state;

    for (int lose = 0; lose <= 1; lose++) {
        init_ari(&s, ARI_PERIOD);
        feed_ari_at(&s, ARI_ID, 1.0, 1.0, 0, 30.00);
        feed_ari_at(&s, ARI_ID, 2.0, 2.0, 0, 30.04);  /* 3 slots open */
        feed_ari_at(&s, ARI_ID, 3.0, 3.0, 0, 30.048); /* 0.8 period: not a catch-up */
        feed_ari_at(&s, ARI_ID, 4.0, 4.0, 0, 30.056);
        feed_end(&s, 2, (uint32_t)(4 + lose));
        assert_int_equal(stream_finish(&s), 0);
        const struct stream_gyro *g = &s.g[0];
        if (!lose) {
            const int16_t want[] = {128, 256, 384, 512};
            assert_int_equal(g->n, 4);
            for (size_t k = 0; k < 4; k++)
                assert_int_equal(g->counts[k], want[k]);
            assert_int_equal(g->lost, 0);
            assert_int_equal(g->lost_by_time, 0);
            assert_int_equal(g->gaps_undone, 3);
        } else {
            /* 3 gap slots > 1 frame lost: undone too, the 1 appended at the end */
            assert_int_equal(g->n, 5);
            assert_int_equal(g->counts[4], AVAR_MISSING);
            assert_int_equal(g->lost, 1);
            assert_int_equal(g->gaps_undone, 3);
        }
        stream_free(&s);
    }
    /* an ARI gyro is complete by frames received, not by positions */
    const uint32_t one[] = {ARI_ID};
    assert_int_equal(stream_init(&s, one, 1, END, 100), 0);
    assert_int_equal(stream_set_ari(&s, 0, J1939_YAW), 0);
    s.ari_period_s = ARI_PERIOD;
    feed_ari_at(&s, ARI_ID, 1.0, 1.0, 0, 50.00);
    feed_ari_at(&s, ARI_ID, 2.0, 2.0, 0, 50.03); /* 4 positions, 2 frames */
    assert_int_equal(s.g[0].n, 4);
    assert_false(stream_complete(&s, 3));
    assert_true(stream_complete(&s, 2));
    stream_free(&s);
    /* gap slots do not push samples out of a tight max_samples: a sender 30 periods late */
    assert_int_equal(stream_init(&s, one, 1, END, 8), 0);
    assert_int_equal(stream_set_ari(&s, 0, J1939_YAW), 0);
    s.ari_period_s = ARI_PERIOD;
    for (int k = 0; k < 8; k++)
        feed_ari_at(&s, ARI_ID, k + 1.0, k + 1.0, 0, k < 2 ? 60.0 + 0.01 * k : 60.3 + 0.01 * k);
    assert_int_equal(s.g[0].n, 16); /* 2 x max_samples: the 30-slot gap cut to 8 */
    assert_int_equal(s.overflow, 0);
    feed_end(&s, 1, 8);
    assert_int_equal(stream_finish(&s), 0);
    assert_int_equal(s.g[0].n, 8);
    for (int k = 0; k < 8; k++)
        assert_int_equal(s.g[0].counts[k], 128 * (k + 1));
    assert_int_equal(s.g[0].lost, 0);
    stream_free(&s);
    /* as many frames lost as the gap holds: the gap is believed */
    init_ari(&s, ARI_PERIOD);
    feed_ari_at(&s, ARI_ID, 1.0, 1.0, 0, 40.00);
    feed_ari_at(&s, ARI_ID, 2.0, 2.0, 0, 40.03); /* 2 slots open */
    feed_end(&s, 2, 4);
    assert_int_equal(stream_finish(&s), 0);
    assert_int_equal(s.g[0].n, 4);
    assert_int_equal(s.g[0].counts[1], AVAR_MISSING);
    assert_int_equal(s.g[0].counts[2], AVAR_MISSING);
    assert_int_equal(s.g[0].counts[3], 256);
    assert_int_equal(s.g[0].lost, 2);
    assert_int_equal(s.g[0].gaps_undone, 0);
    stream_free(&s);
}

static void test_stream_ari_no_time_rule_without_period(void **state)
{
    struct stream s;
    (void)state;

    init_ari(&s, 0.0); /* an unpaced sender */
    feed_ari_at(&s, ARI_ID, 1.0, 1.0, 0, 1.0);
    feed_ari_at(&s, ARI_ID, 2.0, 2.0, 0, 9.0);
    assert_int_equal(s.g[0].n, 2);
    assert_int_equal(s.g[0].lost, 0);
    stream_free(&s);
    init_ari(&s, ARI_PERIOD); /* no receive times: no rule either */
    feed_ari_at(&s, ARI_ID, 1.0, 1.0, 0, -1.0);
    feed_ari_at(&s, ARI_ID, 2.0, 2.0, 0, -1.0);
    assert_int_equal(s.g[0].n, 2);
    assert_int_equal(s.g[0].lost, 0);
    stream_free(&s);
}

static void test_stream_ari_fom_and_bad_frames(void **state)
{
    struct stream s;
    uint8_t b[J1939_DLC] = {0};
    (void)state;

    init_ari(&s, ARI_PERIOD);
    feed_ari_at(&s, ARI_ID, 300.0, 1.0, 0, 1.00); /* pitch clamped, FOM 2 */
    feed_ari_at(&s, ARI_ID, NAN, 1.0, 0, 1.01);   /* pitch not available */
    assert_int_equal(s.g[0].n, 2);
    assert_int_equal(s.g[0].counts[0], AVAR_MISSING);
    assert_int_equal(s.g[0].counts[1], AVAR_MISSING);
    assert_int_equal(s.g[0].saturated, 1);
    assert_int_equal(s.g[0].bad_frames, 1);
    assert_int_equal(s.g[1].n, 2);
    assert_int_equal(s.g[1].counts[1], 128);
    /* a short ARI: bad for both axes of the SA, no position */
    assert_int_equal(stream_feed(&s, ARI_ID, b, 7, NULL), 0);
    assert_int_equal(s.g[0].bad_frames, 2);
    assert_int_equal(s.g[1].bad_frames, 1);
    assert_int_equal(s.g[0].n, 2);
    stream_free(&s);
}

static void test_stream_ari_init_rejects(void **state)
{
    struct stream s;
    const uint32_t ids[] = {ARI_ID, ARI_ID, GX};
    const uint32_t not_ari[] = {CAN_EFF_FLAG | 0x0CF02B80u};
    (void)state;

    assert_int_equal(stream_init(&s, not_ari, 1, END, 10), 0);    /* a 29-bit raw id */
    assert_int_equal(stream_set_ari(&s, 0, J1939_ROLL), -EINVAL); /* but not an ARI */
    assert_int_equal(stream_init(&s, ids, 3, END, 10), 0);
    assert_int_equal(stream_set_ari(&s, 0, J1939_ROLL), 0);
    assert_int_equal(stream_set_ari(&s, 1, J1939_ROLL), -EINVAL); /* same SA and axis */
    assert_int_equal(stream_set_ari(&s, 1, 3), -EINVAL);
    assert_int_equal(stream_set_ari(&s, 1, J1939_PITCH), 0);
    assert_int_equal(stream_set_ari(&s, 2, J1939_YAW), -EINVAL); /* a raw id */
    assert_int_equal(stream_set_ari(&s, 3, J1939_YAW), -EINVAL);
    assert_int_equal(stream_gyro_index(&s, ARI_ID), -1); /* raw lookups only */
    stream_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stream_valid_sample_on_timeline),
        cmocka_unit_test(test_stream_bad_crc_not_on_timeline),
        cmocka_unit_test(test_stream_wrong_length_is_bad_frame),
        cmocka_unit_test(test_stream_invalid_range_code_is_bad_frame),
        cmocka_unit_test(test_stream_end_frame),
        cmocka_unit_test(test_stream_error_remote_foreign),
        cmocka_unit_test(test_stream_gap_stores_missing),
        cmocka_unit_test(test_stream_wrap_and_gap_across_wrap),
        cmocka_unit_test(test_stream_duplicates_dropped),
        cmocka_unit_test(test_stream_reordered_frame_dropped),
        cmocka_unit_test(test_stream_decimated_reads_loss),
        cmocka_unit_test(test_stream_fast_reads_drop_repeats),
        cmocka_unit_test(test_stream_seq_starts_at_zero),
        cmocka_unit_test(test_stream_over_range_saturated_missing),
        cmocka_unit_test(test_stream_nd_clear_is_stale_but_kept),
        cmocka_unit_test(test_stream_finish_appends_shortfall),
        cmocka_unit_test(test_stream_max_samples_bounds_timeline),
        cmocka_unit_test(test_stream_init_rejects),
        cmocka_unit_test(test_stream_extended_raw_id),
        cmocka_unit_test(test_stream_housekeeping),
        cmocka_unit_test(test_stream_fd_batch),
        cmocka_unit_test(test_stream_complete),
        cmocka_unit_test(test_stream_values_exact),
        cmocka_unit_test(test_stream_property_random_drops),
        cmocka_unit_test(test_stream_ari_axes_in_128th_counts),
        cmocka_unit_test(test_stream_ari_gap_by_receive_time),
        cmocka_unit_test(test_stream_ari_late_frames_reclaim),
        cmocka_unit_test(test_stream_ari_gaps_settled_by_end_count),
        cmocka_unit_test(test_stream_ari_no_time_rule_without_period),
        cmocka_unit_test(test_stream_ari_fom_and_bad_frames),
        cmocka_unit_test(test_stream_ari_init_rejects),
    };
    return cmocka_run_group_tests_name("stream", tests, NULL, NULL);
}

/*
 * test_frame.c - the CAN wire format (core/frame.c): the frame.h example byte for byte,
 * round trips at every field boundary, ND/EA independence, CRC coverage (every single
 * bit flip, the CAN id), length/protocol/argument errors, and the end-of-run frame.
 */
#include "testutil.h"

#include "core/crc8.h"
#include "core/frame.h"

#include <errno.h>
#include <string.h>

#define ID FRAME_DEFAULT_BASE_ID

static const uint8_t example[FRAME_DLC] = {0x55, 0xBF, 0x22, 0x80, 0x14, 0x00, 0x07, 0xC3};

static struct frame_raw example_fields(void)
{
    struct frame_raw f = {
        .gyro_out = frame_gyro_word(-171, true, false),
        .temp_out = frame_temp_word(34, true, false),
        .range_code = FRAME_RANGE_320,
        .filter_m = 2,
        .status = 0,
        .seq = 7,
    };
    return f;
}

/* Put a valid CRC on @b for @id, as a (mis)behaving sender would. */
static void recrc(uint32_t id, uint8_t b[FRAME_DLC])
{
    uint8_t msg[FRAME_DLC + 1] = {(uint8_t)(id & 0xFFu), (uint8_t)(id >> 8)};

    memcpy(&msg[2], b, FRAME_DLC - 1);
    b[FRAME_DLC - 1] = crc8_j1850(msg, sizeof msg);
}

static void round_trip(uint32_t id, const struct frame_raw *in)
{
    uint8_t b[FRAME_DLC];
    struct frame_raw out;

    memset(&out, 0xA5, sizeof out);
    assert_int_equal(frame_raw_encode(id, in, b), 0);
    assert_int_equal(frame_raw_decode(id, b, FRAME_DLC, &out), 0);
    assert_int_equal(out.gyro_out, in->gyro_out);
    assert_int_equal(out.temp_out, in->temp_out);
    assert_int_equal(out.range_code, in->range_code);
    assert_int_equal(out.filter_m, in->filter_m);
    assert_int_equal(out.status, in->status);
    assert_int_equal(out.seq, in->seq);
}

static void test_frame_example_bytes(void **state)
{
    struct frame_raw f = example_fields();
    uint8_t b[FRAME_DLC];

    (void)state;
    assert_int_equal(f.gyro_out, 0xBF55);
    assert_int_equal(f.temp_out, 0x8022);
    assert_int_equal(frame_raw_encode(ID, &f, b), 0);
    assert_memory_equal(b, example, FRAME_DLC);
}

static void test_frame_example_decodes(void **state)
{
    struct frame_raw f;

    (void)state;
    assert_int_equal(frame_raw_decode(ID, example, FRAME_DLC, &f), 0);
    assert_int_equal(frame_gyro_counts(f.gyro_out), -171);
    assert_int_equal(frame_temp_counts(f.temp_out), 34);
    assert_true(f.gyro_out & FRAME_WORD_ND);
    assert_false(f.gyro_out & FRAME_WORD_EA);
    assert_int_equal(f.range_code, 4);
    assert_int_equal(f.filter_m, 2);
    assert_int_equal(f.status, 0);
    assert_int_equal(f.seq, 7);
    assert_rel(frame_gyro_counts(f.gyro_out) * frame_range_lsb(f.range_code), -12.52746, 1e-9);
    assert_rel(frame_temp_counts(f.temp_out) * FRAME_TEMP_LSB_C + FRAME_TEMP_ZERO_C, 29.9402, 1e-9);
}

static void test_frame_gyro_counts_boundaries(void **state)
{
    static const int counts[] = {-8192, -4368, -1, 0, 1, 4368, 8191};
    struct frame_raw f = example_fields();

    (void)state;
    for (size_t i = 0; i < sizeof counts / sizeof counts[0]; i++) {
        f.gyro_out = frame_gyro_word(counts[i], i % 2 == 0, i % 3 == 0);
        assert_int_equal(frame_gyro_counts(f.gyro_out), counts[i]);
        round_trip(ID, &f);
    }
    /* clamping outside the 14-bit range */
    assert_int_equal(frame_gyro_counts(frame_gyro_word(-8193, false, false)), -8192);
    assert_int_equal(frame_gyro_counts(frame_gyro_word(100000, false, false)), 8191);
    assert_int_equal(frame_gyro_word(-8192, false, false), 0x2000);
    assert_int_equal(frame_gyro_word(8191, false, false), 0x1FFF);
    assert_int_equal(frame_gyro_word(-1, false, false), 0x3FFF);
}

static void test_frame_temp_counts_boundaries(void **state)
{
    static const int counts[] = {-2048, -2047, -1, 0, 1, 2046, 2047};
    struct frame_raw f = example_fields();

    (void)state;
    for (size_t i = 0; i < sizeof counts / sizeof counts[0]; i++) {
        f.temp_out = frame_temp_word(counts[i], i % 2 == 1, i % 3 == 1);
        assert_int_equal(frame_temp_counts(f.temp_out), counts[i]);
        assert_int_equal(f.temp_out & 0x3000, 0);
        round_trip(ID, &f);
    }
    assert_int_equal(frame_temp_counts(frame_temp_word(-5000, false, false)), -2048);
    assert_int_equal(frame_temp_counts(frame_temp_word(5000, false, false)), 2047);
    assert_int_equal(frame_temp_word(-2048, false, false), 0x0800);
    assert_int_equal(frame_temp_word(-1, false, false), 0x0FFF);
}

static void test_frame_every_range_code(void **state)
{
    static const unsigned codes[] = {FRAME_RANGE_80, FRAME_RANGE_160, FRAME_RANGE_320};
    static const double dps[] = {80.0, 160.0, 320.0};
    static const double lsb[] = {0.01832, 0.03663, 0.07326};
    struct frame_raw f = example_fields();

    (void)state;
    for (size_t i = 0; i < 3; i++) {
        f.range_code = (uint8_t)codes[i];
        round_trip(ID, &f);
        assert_rel(frame_range_dps(codes[i]), dps[i], 0.0);
        assert_rel(frame_range_lsb(codes[i]), lsb[i], 0.0);
    }
    for (unsigned c = 0; c < 8; c++) {
        if (c == 1 || c == 2 || c == 4)
            continue;
        assert_rel(frame_range_dps(c), 0.0, 0.0);
        assert_rel(frame_range_lsb(c), 0.0, 0.0);
    }
}

static void test_frame_every_filter_m(void **state)
{
    struct frame_raw f = example_fields();

    (void)state;
    for (unsigned m = 0; m <= 7; m++) {
        f.filter_m = (uint8_t)m;
        round_trip(ID, &f);
    }
}

static void test_frame_every_status_bit(void **state)
{
    struct frame_raw f = example_fields();
    uint8_t b[FRAME_DLC];

    (void)state;
    for (unsigned bit = 0; bit < 8; bit++) {
        f.status = (uint8_t)(1u << bit);
        round_trip(ID, &f);
        assert_int_equal(frame_raw_encode(ID, &f, b), 0);
        assert_int_equal(b[5], 1u << bit);
    }
    f.status = 0xFF;
    round_trip(ID, &f);
}

static void test_frame_seq_limits(void **state)
{
    struct frame_raw f = example_fields();

    (void)state;
    f.seq = 0;
    round_trip(ID, &f);
    f.seq = 255;
    round_trip(ID, &f);
    round_trip(0x000, &f);
    round_trip(0x7FF, &f);
}

static void test_frame_nd_ea_independent_of_data(void **state)
{
    static const int gyro[] = {-8192, -1, 0, 8191};
    static const int temp[] = {-2048, -1, 0, 2047};

    (void)state;
    for (size_t i = 0; i < 4; i++) {
        for (unsigned fl = 0; fl < 4; fl++) {
            bool nd = fl & 1u, ea = fl & 2u;
            uint16_t g = frame_gyro_word(gyro[i], nd, ea);
            uint16_t t = frame_temp_word(temp[i], nd, ea);
            assert_int_equal(frame_gyro_counts(g), gyro[i]);
            assert_int_equal(frame_temp_counts(t), temp[i]);
            assert_int_equal(!!(g & FRAME_WORD_ND), nd);
            assert_int_equal(!!(g & FRAME_WORD_EA), ea);
            assert_int_equal(!!(t & FRAME_WORD_ND), nd);
            assert_int_equal(!!(t & FRAME_WORD_EA), ea);
            assert_int_equal(g & 0x3FFF, frame_gyro_word(gyro[i], false, false));
            assert_int_equal(t & 0x3FFF, frame_temp_word(temp[i], false, false));
        }
    }
    /* counts ignore the flag bits of arbitrary words */
    assert_int_equal(frame_gyro_counts(0xC000), 0);
    assert_int_equal(frame_gyro_counts(0xFFFF), -1);
    assert_int_equal(frame_temp_counts(0xC000), 0);
    assert_int_equal(frame_temp_counts(0xCFFF), -1);
}

static void test_frame_every_bit_flip_detected(void **state)
{
    struct frame_raw f;

    (void)state;
    for (unsigned bit = 0; bit < 64; bit++) {
        uint8_t b[FRAME_DLC];
        memcpy(b, example, sizeof b);
        b[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        assert_int_equal(frame_raw_decode(ID, b, FRAME_DLC, &f), -EBADMSG);
    }
}

static void test_frame_id_is_in_crc(void **state)
{
    struct frame_raw f;
    struct frame_end e = {.ngyros = 0};
    uint8_t b[FRAME_DLC];

    (void)state;
    assert_int_equal(frame_raw_decode(ID + 1, example, FRAME_DLC, &f), -EBADMSG);
    assert_int_equal(frame_raw_decode(ID ^ 0x400, example, FRAME_DLC, &f), -EBADMSG);
    assert_int_equal(frame_raw_decode(0x1250, example, FRAME_DLC, &f), -EBADMSG);
    for (unsigned bit = 0; bit < 11; bit++)
        assert_int_equal(frame_raw_decode(ID ^ (1u << bit), example, FRAME_DLC, &f), -EBADMSG);
    e.ngyros = 3;
    e.samples = 1000;
    assert_int_equal(frame_end_encode(FRAME_DEFAULT_END_ID, &e, b), 0);
    assert_int_equal(frame_end_decode(FRAME_DEFAULT_END_ID + 1, b, FRAME_DLC, &e), -EBADMSG);
}

static void test_frame_wrong_len(void **state)
{
    struct frame_raw f;
    struct frame_end e;

    (void)state;
    for (unsigned len = 0; len <= 64; len++) {
        if (len == FRAME_DLC)
            continue;
        /* a wrong length is refused before any byte is read */
        assert_int_equal(frame_raw_decode(ID, example, len, &f), -EMSGSIZE);
        assert_int_equal(frame_end_decode(FRAME_DEFAULT_END_ID, example, len, &e), -EMSGSIZE);
    }
}

static void test_frame_bad_range_code_is_eproto(void **state)
{
    struct frame_raw f;
    uint8_t b[FRAME_DLC];

    (void)state;
    for (unsigned code = 0; code < 8; code++) {
        if (code == 1 || code == 2 || code == 4)
            continue;
        memcpy(b, example, sizeof b);
        b[4] = (uint8_t)((b[4] & ~0x07u) | code);
        recrc(ID, b);
        memset(&f, 0, sizeof f);
        assert_int_equal(frame_raw_decode(ID, b, FRAME_DLC, &f), -EPROTO);
        assert_int_equal(f.seq, 0); /* not filled */
    }
}

static void test_frame_reserved_bits_are_eproto(void **state)
{
    struct frame_raw f;
    uint8_t b[FRAME_DLC];

    (void)state;
    for (unsigned bit = 6; bit < 8; bit++) { /* byte 4 bits 6-7 */
        memcpy(b, example, sizeof b);
        b[4] = (uint8_t)(b[4] | (1u << bit));
        recrc(ID, b);
        assert_int_equal(frame_raw_decode(ID, b, FRAME_DLC, &f), -EPROTO);
    }
    for (unsigned bit = 12; bit < 14; bit++) { /* TEMP_OUT bits 13..12 */
        memcpy(b, example, sizeof b);
        b[3] = (uint8_t)(b[3] | (1u << (bit - 8)));
        recrc(ID, b);
        assert_int_equal(frame_raw_decode(ID, b, FRAME_DLC, &f), -EPROTO);
    }
    /* the recrc helper itself reproduces a valid frame */
    memcpy(b, example, sizeof b);
    recrc(ID, b);
    assert_memory_equal(b, example, FRAME_DLC);
}

/* 29-bit ids: the frame.h example, the id's 4 bytes in the CRC, no confusion of formats. */
static void test_frame_extended_id(void **state)
{
    static const uint8_t ext[FRAME_DLC] = {0x55, 0xBF, 0x22, 0x80, 0x14, 0x00, 0x07, 0x93};
    const uint32_t xid = FRAME_ID_EXT | 0x1F000250u;
    struct frame_raw f = example_fields();
    struct frame_end e = {.ngyros = 2, .samples = 70000}, e2;
    uint8_t b[FRAME_DLC];

    (void)state;
    assert_int_equal(frame_raw_encode(xid, &f, b), 0);
    assert_memory_equal(b, ext, FRAME_DLC);
    round_trip(xid, &f);
    round_trip(FRAME_ID_EXT | FRAME_EFF_MAX, &f);
    round_trip(FRAME_ID_EXT, &f);
    for (unsigned bit = 0; bit < 29; bit++)
        assert_int_equal(frame_raw_decode(xid ^ (1u << bit), ext, FRAME_DLC, &f), -EBADMSG);
    /* 0x250 as a 29-bit id is another frame than 0x250 as an 11-bit id */
    assert_int_equal(frame_raw_encode(FRAME_ID_EXT | ID, &f, b), 0);
    assert_int_equal(frame_raw_decode(ID, b, FRAME_DLC, &f), -EBADMSG);
    assert_int_equal(frame_raw_decode(FRAME_ID_EXT | ID, example, FRAME_DLC, &f), -EBADMSG);
    assert_int_equal(frame_raw_encode(FRAME_ID_EXT | (FRAME_EFF_MAX + 1), &f, b), -EINVAL);
    assert_int_equal(frame_raw_decode(FRAME_ID_EXT | 0x20000000u, ext, FRAME_DLC, &f), -EBADMSG);
    assert_int_equal(frame_end_encode(xid, &e, b), 0);
    assert_int_equal(frame_end_decode(xid, b, FRAME_DLC, &e2), 0);
    assert_int_equal(e2.samples, 70000);
    assert_int_equal(frame_end_decode(xid & ~FRAME_ID_EXT, b, FRAME_DLC, &e2), -EBADMSG);
    assert_true(frame_id_valid(0x7FF));
    assert_false(frame_id_valid(0x800));
    assert_true(frame_id_valid(FRAME_ID_EXT | 0x800));
    assert_false(frame_id_valid(0x40000000u));
}

/* The housekeeping frame: frame.h's example, round trip, CRC over the id, checks. */
static void test_frame_housekeeping(void **state)
{
    static const uint8_t ex[FRAME_DLC] = {0xAA, 0x8A, 0x00, 0x80, 0x64, 0x80, 0x07, 0xFF};
    struct frame_hk h = {
        .supply_out = frame_u12_word(2730, true, false),
        .aux_adc = frame_u12_word(0, true, false),
        .angl_out = frame_angle_word(100, true, false),
        .seq = 7,
    };
    struct frame_hk o;
    uint8_t b[FRAME_DLC];

    (void)state;
    assert_int_equal(frame_hk_encode(0x260, &h, b), 0);
    assert_memory_equal(b, ex, FRAME_DLC);
    assert_int_equal(frame_hk_decode(0x260, ex, FRAME_DLC, &o), 0);
    assert_int_equal(o.supply_out, 0x8AAA);
    assert_int_equal(o.aux_adc, 0x8000);
    assert_int_equal(o.angl_out, 0x8064);
    assert_int_equal(o.seq, 7);
    assert_int_equal(frame_hk_decode(0x261, ex, FRAME_DLC, &o), -EBADMSG);
    assert_int_equal(frame_hk_decode(FRAME_ID_EXT | 0x260, ex, FRAME_DLC, &o), -EBADMSG);
    assert_int_equal(frame_hk_decode(0x260, ex, 7, &o), -EMSGSIZE);
    for (unsigned i = 0; i < 8 * FRAME_DLC; i++) {
        memcpy(b, ex, FRAME_DLC);
        b[i / 8] ^= (uint8_t)(1u << (i % 8));
        assert_int_equal(frame_hk_decode(0x260, b, FRAME_DLC, &o), -EBADMSG);
    }
    /* wrapping and clamping */
    assert_int_equal(frame_angle_word(16384, false, false), 0);
    assert_int_equal(frame_angle_word(-1, false, false), 16383);
    assert_int_equal(frame_angle_word(-16385, false, true), FRAME_WORD_EA | 16383);
    assert_int_equal(frame_u12_word(5000, false, false), 4095);
    assert_int_equal(frame_u12_word(-3, false, false), 0);
    /* reserved bits 13..12 of the 12-bit words */
    h.aux_adc |= 0x1000;
    assert_int_equal(frame_hk_encode(0x260, &h, b), -EINVAL);
    memcpy(b, ex, FRAME_DLC);
    b[1] |= 0x20;
    recrc(0x260, b);
    assert_int_equal(frame_hk_decode(0x260, b, FRAME_DLC, &o), -EPROTO);
    assert_int_equal(frame_hk_encode(0x800, &h, b), -EINVAL);
    assert_int_equal(frame_hk_decode(0x260, ex, FRAME_DLC, NULL), -EINVAL);
}

/* CAN FD batch frames: lengths for every k, the k = 8 layout byte by byte, round trips,
 * CRC over id and padding, and each check of the decoder. */
static void test_frame_batch(void **state)
{
    static const unsigned want_len[FRAME_BATCH_MAX + 1] = {
        0,  12, 12, 16, 16, 20, 20, 24, 24, 32, 32, 32, 48, 48, /* 7 + 2k + ceil(k/8) */
        48, 48, 48, 48, 48, 48, 64, 64, 64, 64, 64, 64, 64};
    struct frame_batch b = {.seq = 250,
                            .count = 8,
                            .range_code = 4,
                            .filter_m = 2,
                            .status = FRAME_ST_OVER_RANGE,
                            .temp_out = 0x8022,
                            .over_mask = 0x81};
    struct frame_batch o;
    uint8_t d[FRAME_FD_MAX], e[FRAME_FD_MAX];
    (void)state;

    for (unsigned k = 0; k <= FRAME_BATCH_MAX; k++)
        assert_int_equal(frame_batch_len(k), want_len[k]);
    assert_int_equal(frame_batch_len(FRAME_BATCH_MAX + 1), 0);
    for (unsigned j = 0; j < 8; j++)
        b.gyro_out[j] = frame_gyro_word((int)j * 1000 - 3000, true, j == 0 || j == 7);
    assert_int_equal(frame_batch_encode(0x280, &b, d), 24);
    assert_int_equal(d[0], 250);
    assert_int_equal(d[1], 8);
    assert_int_equal(d[2], 4 | 2 << 3);
    assert_int_equal(d[3], FRAME_ST_OVER_RANGE);
    assert_int_equal(d[4] | d[5] << 8, b.gyro_out[0]);
    assert_int_equal(d[18] | d[19] << 8, b.gyro_out[7]);
    assert_int_equal(d[20] | d[21] << 8, 0x8022);
    assert_int_equal(d[22], 0x81);
    uint8_t msg[2 + 23] = {0x80, 0x02};
    memcpy(&msg[2], d, 23);
    assert_int_equal(d[23], crc8_j1850(msg, sizeof msg));
    assert_int_equal(frame_batch_decode(0x280, d, 24, &o), 0);
    assert_int_equal(o.seq, 250);
    assert_int_equal(o.count, 8);
    assert_int_equal(o.over_mask, 0x81);
    assert_memory_equal(o.gyro_out, b.gyro_out, sizeof b.gyro_out[0] * 8);
    /* every k round-trips, 11- and 29-bit, and a bit flip anywhere is caught */
    for (unsigned k = 1; k <= FRAME_BATCH_MAX; k++) {
        b.count = (uint8_t)k;
        b.over_mask = 1u << (k - 1);
        uint32_t id = k % 2 ? 0x280 : FRAME_ID_EXT | 0x1F000300u;
        int len = frame_batch_encode(id, &b, d);
        assert_int_equal(len, (int)want_len[k]);
        assert_int_equal(frame_batch_decode(id, d, (unsigned)len, &o), 0);
        assert_int_equal(o.count, k);
        assert_int_equal(o.over_mask, b.over_mask);
        for (int bit = 0; bit < 8 * len; bit++) {
            memcpy(e, d, (size_t)len);
            e[bit / 8] ^= (uint8_t)(1u << (bit % 8));
            int r = frame_batch_decode(id, e, (unsigned)len, &o);
            assert_true(r == -EBADMSG || r == -EMSGSIZE); /* byte 1 changes the length */
        }
        assert_int_equal(frame_batch_decode(id ^ 1, d, (unsigned)len, &o), -EBADMSG);
    }
    /* the decoder's checks */
    b.count = 8;
    b.over_mask = 0;
    assert_int_equal(frame_batch_encode(0x280, &b, d), 24);
    assert_int_equal(frame_batch_decode(0x280, d, 32, &o), -EMSGSIZE);
    memcpy(e, d, 24);
    e[1] = 0;
    assert_int_equal(frame_batch_decode(0x280, e, 24, &o), -EMSGSIZE);
    b.count = 1; /* 12 bytes: 10 used, byte 10 padding */
    assert_int_equal(frame_batch_encode(0x280, &b, d), 12);
    d[10] = 1;
    uint8_t m2[2 + 11] = {0x80, 0x02};
    memcpy(&m2[2], d, 11);
    d[11] = crc8_j1850(m2, sizeof m2);
    assert_int_equal(frame_batch_decode(0x280, d, 12, &o), -EPROTO); /* padding not 0 */
    b.over_mask = 2;                                                 /* a mask bit beyond k */
    assert_int_equal(frame_batch_encode(0x280, &b, d), -EINVAL);
    b.over_mask = 0;
    b.count = 0;
    assert_int_equal(frame_batch_encode(0x280, &b, d), -EINVAL);
    b.count = FRAME_BATCH_MAX + 1;
    assert_int_equal(frame_batch_encode(0x280, &b, d), -EINVAL);
    b.count = 8;
    b.range_code = 3;
    assert_int_equal(frame_batch_encode(0x280, &b, d), -EINVAL);
    assert_int_equal(frame_batch_decode(0x280, NULL, 24, &o), -EINVAL);
}

static void test_frame_encode_rejects_bad_input(void **state)
{
    struct frame_raw f = example_fields();
    uint8_t b[FRAME_DLC];

    (void)state;
    assert_int_equal(frame_raw_encode(0x800, &f, b), -EINVAL);
    assert_int_equal(frame_raw_encode(0xFFFFFFFFu, &f, b), -EINVAL);
    for (unsigned code = 0; code < 256; code++) {
        if (code == 1 || code == 2 || code == 4)
            continue;
        f.range_code = (uint8_t)code;
        assert_int_equal(frame_raw_encode(ID, &f, b), -EINVAL);
    }
    f = example_fields();
    f.filter_m = 8;
    assert_int_equal(frame_raw_encode(ID, &f, b), -EINVAL);
    f = example_fields();
    f.temp_out = (uint16_t)(f.temp_out | 0x1000);
    assert_int_equal(frame_raw_encode(ID, &f, b), -EINVAL);
    f.temp_out = (uint16_t)(f.temp_out ^ 0x3000);
    assert_int_equal(frame_raw_encode(ID, &f, b), -EINVAL);
    f = example_fields();
    assert_int_equal(frame_raw_encode(ID, NULL, b), -EINVAL);
    assert_int_equal(frame_raw_encode(ID, &f, NULL), -EINVAL);
    assert_int_equal(frame_raw_decode(ID, NULL, FRAME_DLC, &f), -EINVAL);
    assert_int_equal(frame_raw_decode(ID, example, FRAME_DLC, NULL), -EINVAL);
}

static void test_frame_end_round_trip(void **state)
{
    static const uint32_t samples[] = {0, 1, 255, 256, 65536, 0x12345678u, 0xFFFFFFFFu};
    uint8_t b[FRAME_DLC];

    (void)state;
    for (size_t i = 0; i < sizeof samples / sizeof samples[0]; i++) {
        struct frame_end in = {.ngyros = (uint8_t)(i * 40u), .samples = samples[i]};
        struct frame_end out = {0};
        assert_int_equal(frame_end_encode(FRAME_DEFAULT_END_ID, &in, b), 0);
        assert_int_equal(b[0], FRAME_END_TYPE);
        assert_int_equal(b[1], in.ngyros);
        assert_int_equal(b[2], samples[i] & 0xFF); /* little-endian */
        assert_int_equal(b[5], samples[i] >> 24);
        assert_int_equal(b[6], 0);
        assert_int_equal(frame_end_decode(FRAME_DEFAULT_END_ID, b, FRAME_DLC, &out), 0);
        assert_int_equal(out.ngyros, in.ngyros);
        assert_int_equal(out.samples, in.samples);
    }
}

/* byte 6 bit 0: the run was stopped; an old frame (0) reads as complete */
static void test_frame_end_stopped_flag(void **state)
{
    struct frame_end e = {.ngyros = 2, .samples = 1234, .stopped = true}, d;
    uint8_t b[FRAME_DLC];

    (void)state;
    assert_int_equal(frame_end_encode(FRAME_DEFAULT_END_ID, &e, b), 0);
    assert_int_equal(b[6], FRAME_END_STOPPED);
    assert_int_equal(frame_end_decode(FRAME_DEFAULT_END_ID, b, FRAME_DLC, &d), 0);
    assert_true(d.stopped);
    assert_int_equal(d.samples, 1234);
    e.stopped = false;
    assert_int_equal(frame_end_encode(FRAME_DEFAULT_END_ID, &e, b), 0);
    assert_int_equal(b[6], 0);
    assert_int_equal(frame_end_decode(FRAME_DEFAULT_END_ID, b, FRAME_DLC, &d), 0);
    assert_false(d.stopped);
}

static void test_frame_end_type_checked(void **state)
{
    struct frame_end e = {.ngyros = 3, .samples = 4096};
    uint8_t b[FRAME_DLC];

    (void)state;
    assert_int_equal(frame_end_encode(0x800, &e, b), -EINVAL);
    assert_int_equal(frame_end_encode(FRAME_DEFAULT_END_ID, NULL, b), -EINVAL);
    assert_int_equal(frame_end_encode(FRAME_DEFAULT_END_ID, &e, b), 0);
    b[0] = 0x46;
    recrc(FRAME_DEFAULT_END_ID, b);
    assert_int_equal(frame_end_decode(FRAME_DEFAULT_END_ID, b, FRAME_DLC, &e), -EPROTO);
    b[0] = FRAME_END_TYPE;
    b[6] = 2; /* reserved (bit 0 is the stopped flag) */
    recrc(FRAME_DEFAULT_END_ID, b);
    assert_int_equal(frame_end_decode(FRAME_DEFAULT_END_ID, b, FRAME_DLC, &e), -EPROTO);
    /* a raw-mirror frame, re-CRC'd at the end id, is not an end frame */
    memcpy(b, example, sizeof b);
    recrc(FRAME_DEFAULT_END_ID, b);
    assert_int_equal(frame_end_decode(FRAME_DEFAULT_END_ID, b, FRAME_DLC, &e), -EPROTO);
    /* every bit flip of an end frame is caught too */
    assert_int_equal(frame_end_encode(FRAME_DEFAULT_END_ID, &e, b), 0);
    for (unsigned bit = 0; bit < 64; bit++) {
        uint8_t c[FRAME_DLC];
        memcpy(c, b, sizeof c);
        c[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        assert_int_equal(frame_end_decode(FRAME_DEFAULT_END_ID, c, FRAME_DLC, &e), -EBADMSG);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frame_example_bytes),
        cmocka_unit_test(test_frame_example_decodes),
        cmocka_unit_test(test_frame_gyro_counts_boundaries),
        cmocka_unit_test(test_frame_temp_counts_boundaries),
        cmocka_unit_test(test_frame_every_range_code),
        cmocka_unit_test(test_frame_every_filter_m),
        cmocka_unit_test(test_frame_every_status_bit),
        cmocka_unit_test(test_frame_seq_limits),
        cmocka_unit_test(test_frame_nd_ea_independent_of_data),
        cmocka_unit_test(test_frame_every_bit_flip_detected),
        cmocka_unit_test(test_frame_id_is_in_crc),
        cmocka_unit_test(test_frame_wrong_len),
        cmocka_unit_test(test_frame_bad_range_code_is_eproto),
        cmocka_unit_test(test_frame_reserved_bits_are_eproto),
        cmocka_unit_test(test_frame_end_stopped_flag),
        cmocka_unit_test(test_frame_extended_id),
        cmocka_unit_test(test_frame_housekeeping),
        cmocka_unit_test(test_frame_batch),
        cmocka_unit_test(test_frame_encode_rejects_bad_input),
        cmocka_unit_test(test_frame_end_round_trip),
        cmocka_unit_test(test_frame_end_type_checked),
    };
    return cmocka_run_group_tests_name("frame", tests, NULL, NULL);
}

/*
 * test_j1939.c - SAE J1939 identifiers and the ARI message (core/j1939.c): the
 * identifier of PGN 61482 and its parse back (PDU1 and PDU2), the rate scaling at
 * 0 / -250 / top of range, clamping with FOM 2, the yaw-only frame byte for byte, the
 * latency encodings, every valid raw value round trip, the J1939-71 indicator ranges,
 * and length/argument errors.
 */
#include "testutil.h"

#include "core/j1939.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#define SA 0x80u

/* yaw 12.5 deg/s (FOM ok), pitch and roll absent, latency 5 ms */
static const uint8_t yaw_only[J1939_DLC] = {0xFF, 0xFF, 0xFF, 0xFF, 0x40, 0x83, 0xCF, 0x0A};

static struct j1939_ari all_ok(double pitch, double roll, double yaw)
{
    struct j1939_ari a = {
        .has = {true, true, true},
        .rate_dps = {pitch, roll, yaw},
        .fom = {J1939_FOM_OK, J1939_FOM_OK, J1939_FOM_OK},
        .latency_ms = 5.0,
    };
    return a;
}

/* A frame with the same raw value on all three axes and FOM byte @b7. */
static void frame_of(uint16_t raw, uint8_t b7, uint8_t b[J1939_DLC])
{
    for (unsigned i = 0; i < 3; i++) {
        b[2 * i] = (uint8_t)(raw & 0xFFu);
        b[2 * i + 1] = (uint8_t)(raw >> 8);
    }
    b[6] = b7;
    b[7] = 10;
}

static void test_j1939_ari_id(void **state)
{
    struct j1939_idf f;

    (void)state;
    assert_int_equal(J1939_PGN_ARI, 0xF02A);
    assert_int_equal(j1939_id(J1939_ARI_PRIORITY, J1939_PGN_ARI, SA), 0x0CF02A80u);
    memset(&f, 0xA5, sizeof f);
    assert_int_equal(j1939_id_parse(0x0CF02A80u, &f), 0);
    assert_int_equal(f.priority, 3);
    assert_int_equal(f.pgn, 61482);
    assert_int_equal(f.da, J1939_DA_GLOBAL);
    assert_int_equal(f.sa, 0x80);
    assert_true(j1939_pgn_is_pdu2(J1939_PGN_ARI));
    /* the Honeywell TARS example id: priority 3, SA 0xE2 */
    assert_int_equal(j1939_id(3, J1939_PGN_ARI, 0xE2), 0x0CF02AE2u);
}

static void test_j1939_id_pdu1_pdu2(void **state)
{
    struct j1939_idf f;

    (void)state;
    /* PDU1: Request (PGN 59904 = 0xEA00) from 0xF9 to 0x00, priority 6 */
    assert_false(j1939_pgn_is_pdu2(0xEA00));
    assert_int_equal(j1939_id(6, 0xEA00 | 0x00, 0xF9), 0x18EA00F9u);
    assert_int_equal(j1939_id_parse(0x18EA00F9u, &f), 0);
    assert_int_equal(f.priority, 6);
    assert_int_equal(f.pgn, 0xEA00);
    assert_int_equal(f.da, 0x00);
    assert_int_equal(f.sa, 0xF9);
    /* PDU1 to a destination: PS is the DA, not part of the PGN */
    assert_int_equal(j1939_id_parse(j1939_id(7, 0xEC00 | 0x17, 0x80), &f), 0);
    assert_int_equal(f.pgn, 0xEC00);
    assert_int_equal(f.da, 0x17);
    assert_int_equal(f.priority, 7);
    /* PF 239 is PDU1, PF 240 PDU2 */
    assert_int_equal(j1939_id_parse(j1939_id(3, 0xEF42, 1), &f), 0);
    assert_int_equal(f.pgn, 0xEF00);
    assert_int_equal(f.da, 0x42);
    assert_int_equal(j1939_id_parse(j1939_id(3, 0xF042, 1), &f), 0);
    assert_int_equal(f.pgn, 0xF042);
    assert_int_equal(f.da, J1939_DA_GLOBAL);
    /* PDU2 with the group extension, e.g. EEC1 61444 (0xF004), priority 3, SA 0 */
    assert_int_equal(j1939_id(3, 61444, 0x00), 0x0CF00400u);
    /* EDP and DP are part of the 18-bit PGN */
    assert_int_equal(j1939_id(0, 0x3F02A, 0x80), 0x03F02A80u);
    assert_int_equal(j1939_id_parse(0x03F02A80u, &f), 0);
    assert_int_equal(f.pgn, 0x3F02A);
    assert_int_equal(f.priority, 0);
    /* every field extreme, and masking of out-of-range arguments */
    assert_int_equal(j1939_id(7, J1939_PGN_MAX, 0xFF), J1939_ID_MAX);
    assert_int_equal(j1939_id(8 + 3, J1939_PGN_ARI, SA), 0x0CF02A80u);
    assert_int_equal(j1939_id(3, 0x40000u | J1939_PGN_ARI, 0x100u | SA), 0x0CF02A80u);
    assert_int_equal(j1939_id_parse(J1939_ID_MAX + 1u, &f), -EINVAL);
    assert_int_equal(j1939_id_parse(0xFFFFFFFFu, &f), -EINVAL);
    assert_int_equal(j1939_id_parse(0x0CF02A80u, NULL), -EINVAL);
}

static void test_j1939_rate_scaling(void **state)
{
    (void)state;
    assert_int_equal(j1939_rate_raw(0.0), 0x7D00);
    assert_int_equal(j1939_rate_raw(-250.0), 0x0000);
    assert_int_equal(j1939_rate_raw(250.0), 0xFA00);
    assert_int_equal(j1939_rate_raw(12.5), 0x8340);
    assert_int_equal(j1939_rate_raw(-12.5), 0x76C0);
    assert_int_equal(j1939_rate_raw(1.0 / 128.0), 0x7D01);
    assert_int_equal(j1939_rate_raw(-1.0 / 128.0), 0x7CFF);
    /* half an LSB rounds up (the offset value is never negative) */
    assert_int_equal(j1939_rate_raw(1.0 / 256.0), 0x7D01);
    assert_int_equal(j1939_rate_raw(-1.0 / 256.0), 0x7D00);
    assert_int_equal(j1939_rate_raw(NAN), 0xFFFF);
    assert_rel(j1939_rate_dps(0x7D00), 0.0, 0.0);
    assert_rel(j1939_rate_dps(0x0000), -250.0, 0.0);
    assert_rel(j1939_rate_dps(0xFA00), 250.0, 0.0);
    /* "250.992" is (250.992 + 250) * 128 = 64126.98 -> 64127 = 0xFA7F, exactly 250.9921875;
     * 0xFAFF, the top of the J1939-71 valid range, is 251.9921875 deg/s */
    assert_int_equal(64127, 0xFA7F);
    assert_rel(j1939_rate_dps(0xFA7F), 250.9921875, 0.0);
    assert_rel(j1939_rate_dps(0xFAFF), 251.9921875, 0.0);
    assert_rel(J1939_RATE_LSB_DPS, 0.0078125, 0.0);
    assert_int_equal(j1939_rate_counts(0x7D00), 0);
    assert_int_equal(j1939_rate_counts(0x0000), -32000);
    assert_int_equal(j1939_rate_counts(0x8340), 1600);
    assert_int_equal(j1939_rate_counts(0xFA00), 32000);
    assert_int_equal(j1939_rate_counts(0xFAFF), 32255);
    assert_int_equal(j1939_rate_counts(0xFD7F), 32767);
    assert_int_equal(j1939_rate_counts(0xFFFF), INT16_MAX); /* saturated */
}

static void test_j1939_clamp_sets_fom_error(void **state)
{
    static const double over[] = {300.0,   -300.0,   250.0078125, -250.0078125,
                                  250.992, INFINITY, -INFINITY};
    struct j1939_ari a, d;
    uint8_t b[J1939_DLC];

    (void)state;
    for (size_t i = 0; i < sizeof over / sizeof over[0]; i++) {
        uint16_t want = over[i] > 0 ? 0xFA00 : 0x0000;
        a = all_ok(0.0, over[i], 0.0);
        a.fom[J1939_ROLL] = J1939_FOM_DEGRADED;
        assert_int_equal(j1939_ari_encode(&a, b), 0);
        assert_int_equal(b[2] | (b[3] << 8), want);
        assert_int_equal(b[6], 0xC0 | (J1939_FOM_ERROR << 2));
        assert_int_equal(j1939_ari_decode(b, J1939_DLC, &d), 0);
        assert_true(d.has[J1939_ROLL]);
        assert_rel(d.rate_dps[J1939_ROLL], over[i] > 0 ? 250.0 : -250.0, 0.0);
        assert_int_equal(d.fom[J1939_ROLL], J1939_FOM_ERROR);
        assert_int_equal(d.fom[J1939_PITCH], J1939_FOM_OK);
        assert_int_equal(d.fom[J1939_YAW], J1939_FOM_OK);
    }
    /* exactly +-250 is in range: not flagged */
    a = all_ok(-250.0, 250.0, 0.0);
    assert_int_equal(j1939_ari_encode(&a, b), 0);
    assert_int_equal(b[6], 0xC0);
    assert_int_equal(b[0] | (b[1] << 8), 0x0000);
    assert_int_equal(b[2] | (b[3] << 8), 0xFA00);
}

static void test_j1939_yaw_only_bytes(void **state)
{
    struct j1939_ari a = {
        .has = {false, false, true},
        .rate_dps = {0.0, 0.0, 12.5},
        .fom = {J1939_FOM_OK, J1939_FOM_OK, J1939_FOM_OK},
        .latency_ms = 5.0,
    };
    struct j1939_ari d;
    uint8_t b[J1939_DLC];

    (void)state;
    assert_int_equal(j1939_ari_encode(&a, b), 0);
    assert_memory_equal(b, yaw_only, J1939_DLC);
    /* absent: 0xFFFF and FOM 3 whatever the caller left in rate and fom */
    a.rate_dps[J1939_PITCH] = NAN;
    a.fom[J1939_PITCH] = 0xEE;
    assert_int_equal(j1939_ari_encode(&a, b), 0);
    assert_memory_equal(b, yaw_only, J1939_DLC);

    memset(&d, 0, sizeof d);
    assert_int_equal(j1939_ari_decode(yaw_only, J1939_DLC, &d), 0);
    assert_false(d.has[J1939_PITCH]);
    assert_false(d.has[J1939_ROLL]);
    assert_true(d.has[J1939_YAW]);
    assert_true(isnan(d.rate_dps[J1939_PITCH]));
    assert_true(isnan(d.rate_dps[J1939_ROLL]));
    assert_rel(d.rate_dps[J1939_YAW], 12.5, 0.0);
    assert_int_equal(d.fom[J1939_PITCH], J1939_FOM_NA);
    assert_int_equal(d.fom[J1939_ROLL], J1939_FOM_NA);
    assert_int_equal(d.fom[J1939_YAW], J1939_FOM_OK);
    assert_rel(d.latency_ms, 5.0, 0.0);
}

static void test_j1939_all_zero_example(void **state)
{
    /* The Honeywell TARS manual's 0 deg/s on all axes, fully functional (its unused bits
     * 7-8 sent as 00b; ours sends 11b and ignores them on receipt). Its example ends in
     * 0x05 for "5 ms" but its table in 0x0A: 5 ms at 0.5 ms per bit is 0x0A. */
    static const uint8_t tars[J1939_DLC] = {0x00, 0x7D, 0x00, 0x7D, 0x00, 0x7D, 0x00, 0x0A};
    struct j1939_ari a = all_ok(0.0, 0.0, 0.0), d;
    uint8_t b[J1939_DLC];

    (void)state;
    assert_int_equal(j1939_ari_encode(&a, b), 0);
    assert_memory_equal(b, tars, 6);
    assert_int_equal(b[6], 0xC0);
    assert_int_equal(b[7], 0x0A);
    assert_int_equal(j1939_ari_decode(tars, J1939_DLC, &d), 0);
    for (unsigned i = 0; i < 3; i++) {
        assert_true(d.has[i]);
        assert_rel(d.rate_dps[i], 0.0, 0.0);
        assert_int_equal(d.fom[i], J1939_FOM_OK);
    }
}

static void test_j1939_latency(void **state)
{
    static const struct {
        double ms;
        uint8_t raw;
    } cases[] = {
        {0.0, 0x00},     {0.5, 0x01},  {0.25, 0x01},   {0.2, 0x00},  {5.0, 0x0A},
        {10.0, 0x14},    {124.5, 249}, {125.0, 250},   {125.2, 250}, {200.0, 250},
        {INFINITY, 250}, {-3.0, 0x00}, {-INFINITY, 0},
    };
    struct j1939_ari a = all_ok(0.0, 0.0, 0.0), d;
    uint8_t b[J1939_DLC];

    (void)state;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        a.latency_ms = cases[i].ms;
        assert_int_equal(j1939_ari_encode(&a, b), 0);
        assert_int_equal(b[7], cases[i].raw);
        assert_int_equal(j1939_ari_decode(b, J1939_DLC, &d), 0);
        assert_rel(d.latency_ms, cases[i].raw * 0.5, 0.0);
    }
    a.latency_ms = NAN;
    assert_int_equal(j1939_ari_encode(&a, b), 0);
    assert_int_equal(b[7], 0xFF);
    /* 0xFB..0xFF: indicator, reserved, error, not available */
    for (unsigned raw = 0xFB; raw <= 0xFF; raw++) {
        b[7] = (uint8_t)raw;
        assert_int_equal(j1939_ari_decode(b, J1939_DLC, &d), 0);
        assert_true(isnan(d.latency_ms));
    }
}

static void test_j1939_every_raw_round_trips(void **state)
{
    struct j1939_ari a, d;
    uint8_t b[J1939_DLC];

    (void)state;
    /* every raw value the encoder can produce: 0x0000 (-250) .. 0xFA00 (+250) */
    for (unsigned raw = 0; raw <= 0xFA00; raw++) {
        double r = j1939_rate_dps((uint16_t)raw);
        assert_int_equal(j1939_rate_raw(r), raw);
        a = all_ok(r, -r, r);
        assert_int_equal(j1939_ari_encode(&a, b), 0);
        assert_int_equal(b[0] | (b[1] << 8), raw);
        assert_int_equal(j1939_ari_decode(b, J1939_DLC, &d), 0);
        assert_rel(d.rate_dps[J1939_PITCH], r, 0.0);
        assert_rel(d.rate_dps[J1939_ROLL], -r, 0.0);
        assert_int_equal(d.fom[J1939_PITCH], J1939_FOM_OK);
    }
    /* decode accepts the rest of the valid range, 0xFA01..0xFAFF (up to 251.99) */
    frame_of(0xFAFF, 0xC0, b);
    assert_int_equal(j1939_ari_decode(b, J1939_DLC, &d), 0);
    assert_true(d.has[J1939_YAW]);
    assert_rel(d.rate_dps[J1939_YAW], 251.9921875, 0.0);
    assert_int_equal(j1939_rate_counts((uint16_t)(b[4] | (b[5] << 8))), 32255);
}

static void test_j1939_fom_bits(void **state)
{
    struct j1939_ari a, d;
    uint8_t b[J1939_DLC];

    (void)state;
    for (unsigned axis = 0; axis < 3; axis++) {
        for (unsigned fom = 0; fom <= 3; fom++) {
            a = all_ok(1.0, 2.0, 3.0);
            a.fom[axis] = (uint8_t)fom;
            assert_int_equal(j1939_ari_encode(&a, b), 0);
            assert_int_equal(b[6], 0xC0u | (fom << (2 * axis)));
            assert_int_equal(j1939_ari_decode(b, J1939_DLC, &d), 0);
            for (unsigned i = 0; i < 3; i++) {
                assert_true(d.has[i]);
                assert_int_equal(d.fom[i], i == axis ? fom : 0);
            }
        }
    }
    /* bits 7-8 of byte 7 are ignored on receipt */
    a = all_ok(1.0, 2.0, 3.0);
    assert_int_equal(j1939_ari_encode(&a, b), 0);
    b[6] = (uint8_t)(0x00 | (1u << 2));
    assert_int_equal(j1939_ari_decode(b, J1939_DLC, &d), 0);
    assert_int_equal(d.fom[J1939_ROLL], J1939_FOM_DEGRADED);
    b[6] = (uint8_t)(0x80 | (1u << 2));
    assert_int_equal(j1939_ari_decode(b, J1939_DLC, &d), 0);
    assert_int_equal(d.fom[J1939_ROLL], J1939_FOM_DEGRADED);
    assert_int_equal(d.fom[J1939_PITCH], J1939_FOM_OK);
}

static void test_j1939_indicator_ranges(void **state)
{
    static const uint16_t error[] = {0xFB00, 0xFBFF, 0xFC00, 0xFDFF, 0xFE00, 0xFEFF};
    static const uint16_t na[] = {0xFF00, 0xFFFE, 0xFFFF};
    struct j1939_ari d;
    uint8_t b[J1939_DLC];

    (void)state;
    for (size_t i = 0; i < sizeof error / sizeof error[0]; i++) {
        frame_of(error[i], 0xC0, b); /* FOM bits say ok: the value wins */
        assert_int_equal(j1939_ari_decode(b, J1939_DLC, &d), 0);
        for (unsigned k = 0; k < 3; k++) {
            assert_false(d.has[k]);
            assert_true(isnan(d.rate_dps[k]));
            assert_int_equal(d.fom[k], J1939_FOM_ERROR);
        }
    }
    for (size_t i = 0; i < sizeof na / sizeof na[0]; i++) {
        frame_of(na[i], 0xC0, b);
        assert_int_equal(j1939_ari_decode(b, J1939_DLC, &d), 0);
        for (unsigned k = 0; k < 3; k++) {
            assert_false(d.has[k]);
            assert_true(isnan(d.rate_dps[k]));
            assert_int_equal(d.fom[k], J1939_FOM_NA);
        }
    }
    /* the last valid value and the first indicator */
    frame_of(0xFAFF, 0xFF, b);
    assert_int_equal(j1939_ari_decode(b, J1939_DLC, &d), 0);
    assert_true(d.has[J1939_PITCH]);
    assert_int_equal(d.fom[J1939_PITCH], J1939_FOM_NA); /* as sent */
    frame_of(0xFB00, 0xFF, b);
    assert_int_equal(j1939_ari_decode(b, J1939_DLC, &d), 0);
    assert_false(d.has[J1939_PITCH]);
}

static void test_j1939_wrong_len(void **state)
{
    struct j1939_ari d;

    (void)state;
    for (unsigned len = 0; len <= 64; len++) {
        if (len == J1939_DLC)
            continue;
        memset(&d, 0xA5, sizeof d);
        assert_int_equal(j1939_ari_decode(yaw_only, len, &d), -EMSGSIZE);
        assert_int_equal(d.fom[J1939_YAW], 0xA5); /* not written */
    }
}

static void test_j1939_rejects_bad_input(void **state)
{
    struct j1939_ari a = all_ok(0.0, 0.0, 0.0), d;
    uint8_t b[J1939_DLC];

    (void)state;
    assert_int_equal(j1939_ari_encode(NULL, b), -EINVAL);
    assert_int_equal(j1939_ari_encode(&a, NULL), -EINVAL);
    assert_int_equal(j1939_ari_decode(NULL, J1939_DLC, &d), -EINVAL);
    assert_int_equal(j1939_ari_decode(yaw_only, J1939_DLC, NULL), -EINVAL);
    a.fom[J1939_YAW] = 4;
    assert_int_equal(j1939_ari_encode(&a, b), -EINVAL);
    a.has[J1939_YAW] = false; /* an absent rate's FOM is not looked at */
    assert_int_equal(j1939_ari_encode(&a, b), 0);
    a = all_ok(0.0, NAN, 0.0);
    assert_int_equal(j1939_ari_encode(&a, b), -EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_j1939_ari_id),
        cmocka_unit_test(test_j1939_id_pdu1_pdu2),
        cmocka_unit_test(test_j1939_rate_scaling),
        cmocka_unit_test(test_j1939_clamp_sets_fom_error),
        cmocka_unit_test(test_j1939_yaw_only_bytes),
        cmocka_unit_test(test_j1939_all_zero_example),
        cmocka_unit_test(test_j1939_latency),
        cmocka_unit_test(test_j1939_every_raw_round_trips),
        cmocka_unit_test(test_j1939_fom_bits),
        cmocka_unit_test(test_j1939_indicator_ranges),
        cmocka_unit_test(test_j1939_wrong_len),
        cmocka_unit_test(test_j1939_rejects_bad_input),
    };
    return cmocka_run_group_tests_name("j1939", tests, NULL, NULL);
}

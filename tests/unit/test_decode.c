/*
 * test_decode.c - the analyzer's DBC-named decode (analysis/decode.c): the frame.h
 * examples (raw 11- and 29-bit, housekeeping) and an ARI as exact lines, the end-of-run
 * frame, frames of other ids skipped, invalid payloads, a short buffer, a log.
 */
#include "testutil.h"

#include "analysis/decode.h"
#include "core/frame.h"
#include "core/scene.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

static void parse(const char *text, struct scene *sc)
{
    char err[SCENE_ERR_MAX] = "";

    if (scene_parse(text, "decode.ini", sc, err, sizeof err) != 0) {
        print_error("scene_parse: %s\n", err);
        fail();
    }
}

#define SCENE                                                                                      \
    "[scene]\nrate = 100 Hz\nduration = 10 s\n"                                                    \
    "[gyro X]\nhousekeeping = 1 Hz\n"                                                              \
    "[gyro E]\nid_format = extended\ncan_id = 0x1F000250\n"                                        \
    "[gyro P]\nformat = j1939\nj1939_axis = yaw\n"

static void expect_line(const struct scene *sc, uint32_t id, const char *hex, const char *want)
{
    uint8_t b[8];
    char buf[DECODE_LINE_MAX];

    for (int i = 0; i < 8; i++)
        sscanf(hex + 2 * i, "%2hhx", &b[i]);
    assert_int_equal(decode_frame(sc, id, b, 8, buf, sizeof buf), 1);
    assert_string_equal(buf, want);
}

static void test_decode_examples(void **state)
{
    struct scene sc;
    (void)state;

    parse(SCENE, &sc);
    expect_line(&sc, 0x250, "55BF2280140007C3",
                "250 raw RANGE_CODE=4 GYRO_RATE_320=-171 GYRO_EA=0 GYRO_ND=1 TEMP=34 TEMP_EA=0 "
                "TEMP_ND=1 FILTER_M=2 SUPPLY_LOW=0 SUPPLY_HIGH=0 FLASH_FAIL=0 SPI_FAIL=0 "
                "OVER_RANGE=0 SELF_TEST_FAIL=0 ALARM1=0 ALARM2=0 SEQ=7 CRC=195 "
                "GYRO_RATE_320.phys=-12.52746 TEMP.phys=29.9402");
    expect_line(&sc, FRAME_ID_EXT | 0x1F000250u, "55BF228014000793",
                "1F000250 raw RANGE_CODE=4 GYRO_RATE_320=-171 GYRO_EA=0 GYRO_ND=1 TEMP=34 "
                "TEMP_EA=0 TEMP_ND=1 FILTER_M=2 SUPPLY_LOW=0 SUPPLY_HIGH=0 FLASH_FAIL=0 "
                "SPI_FAIL=0 OVER_RANGE=0 SELF_TEST_FAIL=0 ALARM1=0 ALARM2=0 SEQ=7 CRC=147 "
                "GYRO_RATE_320.phys=-12.52746 TEMP.phys=29.9402");
    expect_line(&sc, 0x260, "AA8A0080648007FF",
                "260 hk SUPPLY_OUT=2730 SUPPLY_EA=0 SUPPLY_ND=1 AUX_ADC=0 AUX_EA=0 AUX_ND=1 "
                "ANGL_OUT=100 ANGL_EA=0 ANGL_ND=1 HK_SEQ=7 HK_CRC=255 SUPPLY_OUT.phys=4.999995 "
                "AUX_ADC.phys=0 ANGL_OUT.phys=3.663");
    /* j1939.h's example: yaw 12.5 deg/s, pitch and roll not available, 5 ms */
    expect_line(&sc, FRAME_ID_EXT | 0x0CF02A80u, "FFFFFFFF4083CF0A",
                "0CF02A80 ari PITCH_RATE=65535 ROLL_RATE=65535 YAW_RATE=33600 PITCH_FOM=3 "
                "ROLL_FOM=3 YAW_FOM=0 LATENCY=10 PITCH_RATE.phys=261.992188 "
                "ROLL_RATE.phys=261.992188 YAW_RATE.phys=12.5 LATENCY.phys=5");
}

/* An fd-batch frame: BATCH_* signals per sample, as the DBC's GYRO_X_FD8 names them. */
static void test_decode_fd_batch(void **state)
{
    struct scene sc;
    struct frame_batch b = {.seq = 9,
                            .count = 2,
                            .range_code = FRAME_RANGE_160,
                            .filter_m = 1,
                            .status = FRAME_ST_OVER_RANGE,
                            .over_mask = 2,
                            .temp_out = frame_temp_word(-10, true, true)};
    uint8_t d[FRAME_FD_MAX];
    char buf[DECODE_LINE_MAX];
    (void)state;

    parse("[scene]\nrate = 100 Hz\nduration = 10 s\n[gyro F]\nformat = fd-batch\n"
          "can_id = 0x280\nrange = 160 deg/s\n",
          &sc);
    b.gyro_out[0] = frame_gyro_word(-100, true, false);
    b.gyro_out[1] = frame_gyro_word(4368, false, true);
    int len = frame_batch_encode(0x280, &b, d);
    assert_int_equal(len, 12);
    assert_int_equal(decode_frame(&sc, 0x280, d, (unsigned)len, buf, sizeof buf), 1);
    char want[DECODE_LINE_MAX];
    snprintf(want, sizeof want,
             "280 fd-batch BATCH_SEQ=9 BATCH_COUNT=2 RANGE_CODE=2 FILTER_M=1 SUPPLY_LOW=0 "
             "SUPPLY_HIGH=0 FLASH_FAIL=0 SPI_FAIL=0 OVER_RANGE=1 SELF_TEST_FAIL=0 ALARM1=0 "
             "ALARM2=0 BATCH_RATE_1_160=-100 BATCH_EA_1=0 BATCH_ND_1=1 BATCH_RATE_2_160=4368 "
             "BATCH_EA_2=1 BATCH_ND_2=0 TEMP=-10 TEMP_EA=1 TEMP_ND=1 OVER_MASK=2 BATCH_CRC=%u "
             "BATCH_RATE_1_160.phys=-3.663 BATCH_RATE_2_160.phys=159.99984 TEMP.phys=23.547",
             d[11]);
    assert_string_equal(buf, want);
    assert_int_equal(decode_frame(&sc, 0x280, d, 8, buf, sizeof buf), 1);
    assert_string_equal(buf, "280 fd-batch invalid length");
}

static void test_decode_end_foreign_invalid(void **state)
{
    struct scene sc;
    struct frame_end e = {.ngyros = 3, .samples = 1000};
    uint8_t b[8];
    char buf[DECODE_LINE_MAX];
    (void)state;

    parse(SCENE, &sc);
    assert_int_equal(frame_end_encode(0x24F, &e, b), 0);
    assert_int_equal(decode_frame(&sc, 0x24F, b, 8, buf, sizeof buf), 1);
    assert_string_equal(
        buf, "24F end END_TYPE=69 END_NGYROS=3 END_SAMPLES=1000 END_STOPPED=0 END_CRC=3");
    /* not the scene's: 0x251 (no gyro), 0x250 as a 29-bit id, 0x1F000260 (E has no hk) */
    assert_int_equal(decode_frame(&sc, 0x251, b, 8, buf, sizeof buf), 0);
    assert_int_equal(decode_frame(&sc, FRAME_ID_EXT | 0x250u, b, 8, buf, sizeof buf), 0);
    assert_int_equal(decode_frame(&sc, FRAME_ID_EXT | 0x1F000260u, b, 8, buf, sizeof buf), 0);
    /* the end frame's bytes on a raw id: bad CRC */
    assert_int_equal(decode_frame(&sc, 0x250, b, 8, buf, sizeof buf), 1);
    assert_string_equal(buf, "250 raw invalid crc");
    assert_int_equal(decode_frame(&sc, 0x260, b, 7, buf, sizeof buf), 1);
    assert_string_equal(buf, "260 hk invalid length");
    assert_int_equal(decode_frame(&sc, 0x24F, b, 8, buf, 10), -ENOSPC);
    assert_int_equal(decode_frame(NULL, 0x24F, b, 8, buf, sizeof buf), -EINVAL);
}

static void test_decode_log(void **state)
{
    struct scene sc;
    char err[256] = "", out[4096] = "";
    (void)state;

    parse(SCENE, &sc);
    FILE *in = fmemopen((void *)"(1.000000) vcan0 250#55BF2280140007C3\n"
                                "(1.000000) vcan0 300#0011\n"
                                "(1.000000) vcan0 260#AA8A0080648007FF\n",
                        strlen("(1.000000) vcan0 250#55BF2280140007C3\n"
                               "(1.000000) vcan0 300#0011\n"
                               "(1.000000) vcan0 260#AA8A0080648007FF\n"),
                        "r");
    FILE *o = fmemopen(out, sizeof out, "w");
    assert_int_equal(decode_log(&sc, in, "t.log", o, err, sizeof err), 0);
    fclose(o);
    fclose(in);
    assert_non_null(strstr(out, "250 raw RANGE_CODE=4"));
    assert_non_null(strstr(out, "\n260 hk SUPPLY_OUT=2730"));
    assert_null(strstr(out, "300"));
    in = fmemopen((void *)"(1.0) vcan0 250#55\n", 19, "r");
    o = fmemopen(out, sizeof out, "w");
    assert_int_equal(decode_log(&sc, in, "t.log", o, err, sizeof err), -EINVAL);
    fclose(o);
    fclose(in);
    assert_non_null(strstr(err, "t.log:1: "));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_decode_examples),
        cmocka_unit_test(test_decode_fd_batch),
        cmocka_unit_test(test_decode_end_foreign_invalid),
        cmocka_unit_test(test_decode_log),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

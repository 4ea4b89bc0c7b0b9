/*
 * test_busload.c - the CAN bus budget (core/busload.c): classical frame lengths against
 * ISO 11898-1 / the kernel's can_frame_bits() check values, frame rates at the standard
 * bit rates, CAN FD frame times against published worst-case rates, the scene budget
 * (quick scene, a refused 3-gyro 1 kHz scene with its suggestions), the limit's
 * boundary, the SMPL_PRD suggestion on both time bases, messages and argument errors.
 */
#include "testutil.h"

#include "core/busload.h"
#include "core/scene.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define TOL 1e-12

static void load_scene(const char *text, struct scene *sc)
{
    char err[SCENE_ERR_MAX] = "";

    if (scene_parse(text, "t/bus.ini", sc, err, sizeof err) != 0) {
        print_error("scene_parse: %s\n", err);
        fail();
    }
}

/* A scene of @ngyros empty gyros at @rate (a scene rate value with its unit). */
static void make_scene(size_t ngyros, const char *rate, struct scene *sc)
{
    char text[1024];
    size_t len;

    len = (size_t)snprintf(text, sizeof text, "[scene]\nrate = %s\nduration = 100 s\n", rate);
    for (size_t i = 0; i < ngyros; i++)
        len += (size_t)snprintf(text + len, sizeof text - len, "[gyro G%zu]\n", i);
    load_scene(text, sc);
}

static void expect_in(const char *msg, const char *part)
{
    if (!strstr(msg, part)) {
        print_error("message \"%s\" lacks \"%s\"\n", msg, part);
        fail();
    }
}

/* ---- classical frames -------------------------------------------------------------- */

static void test_busload_classical_check_values(void **state)
{
    (void)state;
    assert_int_equal(busload_frame_bits(8, false, false), 111);
    assert_int_equal(busload_frame_bits(8, false, true), 135);
    assert_int_equal(busload_frame_bits(8, true, true), 160);
    assert_int_equal(busload_frame_bits(8, true, false), 131); /* 39 + 64 + 16 + 12 */
    /* 0 bytes: 19 + 16 + 12 = 47 (the kernel's CAN_FRAME_OVERHEAD_SFF), + floor(34/4) */
    assert_int_equal(busload_frame_bits(0, false, false), 47);
    assert_int_equal(busload_frame_bits(0, false, true), 55);
    assert_int_equal(busload_frame_bits(0, true, false), 67); /* CAN_FRAME_OVERHEAD_EFF */
    /* every length: 8 bits a byte plus stuffing floor((H + 8n + 15) / 4) */
    for (unsigned n = 0; n <= 8; n++) {
        unsigned h = 19 + 8 * n + 16;
        assert_int_equal(busload_frame_bits(n, false, false), h + 12);
        assert_int_equal(busload_frame_bits(n, false, true), h + (h - 1) / 4 + 12);
        h += 20;
        assert_int_equal(busload_frame_bits(n, true, true), h + (h - 1) / 4 + 12);
    }
    assert_int_equal(busload_frame_bits(9, false, true), 0);
    assert_int_equal(busload_frame_bits(64, true, false), 0);
}

/* 926 / 1852 / 3704 / 7407 worst-case 8-byte frames/s at 125k / 250k / 500k / 1M. */
static void test_busload_classical_frame_rates(void **state)
{
    static const struct {
        double bps;
        double fps;
    } c[] = {{125e3, 926}, {250e3, 1852}, {500e3, 3704}, {1e6, 7407}};
    unsigned bits = busload_frame_bits(8, false, true);

    (void)state;
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++)
        assert_abs(c[i].bps / bits, c[i].fps, 0.5); /* the published values are rounded */
}

/* One 8-byte frame per sample at 256 SPS: 34.56 kbit/s, 13.82 % of 250 kbit/s. */
static void test_busload_one_gyro_256_sps(void **state)
{
    struct busload_result r;
    struct scene sc;
    char msg[BUSLOAD_MSG_MAX];

    (void)state;
    make_scene(1, "256 SPS", &sc);
    assert_int_equal(busload_scene(&sc, 250e3, &r), 0);
    assert_int_equal(r.frame_bits, 135);
    assert_rel(r.frames_per_s, 256.0, TOL);
    assert_rel(r.bits_per_s, 34560.0, TOL);
    assert_rel(r.load, 0.13824, TOL);
    assert_true(r.fits);
    assert_true(busload_fits(&r, msg, sizeof msg));
    assert_string_equal(msg, "bus load 13.8 % of 250 kbit/s worst case (256 frames/s)");
}

/* ---- CAN FD ------------------------------------------------------------------------ */

static void test_busload_fd_bits(void **state)
{
    unsigned nom = 0, dat = 0;

    (void)state;
    /* 64 bytes, 11-bit id, worst case: 17 + 4 stuff + 13 nominal; 5 + 512 + 129 + 32 data */
    assert_int_equal(busload_fd_frame_bits(64, false, true, &nom, &dat), 0);
    assert_int_equal(nom, 34);
    assert_int_equal(dat, 678);
    /* the kernel's totals: header 22 + data, stuffed, + CRC field + footer + IFS */
    for (unsigned n = 0; n <= 64; n++) {
        static const unsigned lens[] = {0,  1,  2,  3,  4,  5,  6,  7,  8,
                                        12, 12, 12, 12, 16, 16, 16, 16, 20};
        unsigned len = n < sizeof lens / sizeof lens[0] ? lens[n]
                       : n <= 20                        ? 20
                       : n <= 24                        ? 24
                       : n <= 32                        ? 32
                       : n <= 48                        ? 48
                                                        : 64;
        unsigned crc = len <= 16 ? 28 : 33, d = 22 + 8 * len, e = 41 + 8 * len;
        assert_int_equal(busload_fd_frame_bits(n, false, true, &nom, &dat), 0);
        assert_int_equal(nom + dat, d + (d - 1) / 4 + crc + 12);
        assert_int_equal(busload_fd_frame_bits(n, false, false, &nom, &dat), 0);
        assert_int_equal(nom + dat, d + crc + 12);
        assert_int_equal(nom, 17 + 13);
        assert_int_equal(busload_fd_frame_bits(n, true, true, &nom, &dat), 0);
        assert_int_equal(nom + dat, e + (e - 1) / 4 + crc + 12);
        assert_int_equal(nom, 36 + 8 + 13);
    }
    assert_int_equal(busload_fd_frame_bits(64, true, true, NULL, NULL), 0);
    nom = dat = 7;
    assert_int_equal(busload_fd_frame_bits(65, false, true, &nom, &dat), -EINVAL);
    assert_int_equal(nom, 7);
    assert_int_equal(dat, 7);
}

/*
 * 64 bytes, 11-bit id, worst case, 500 kbit/s arbitration: 2457 / 4912 / 6547 frames/s at
 * 2 / 5 / 8 Mbit/s data phase. The published rates are rounded to whole frames/s, so the
 * tolerance is 0.5 frames/s; the counts behind them (34 + 678 bits) are checked exactly.
 */
static void test_busload_fd_frame_rates(void **state)
{
    static const struct {
        double data_bps;
        double fps;
    } c[] = {{2e6, 2457}, {5e6, 4912}, {8e6, 6547}};

    (void)state;
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        double t = busload_fd_frame_s(64, false, true, 500e3, c[i].data_bps);
        assert_rel(t, 34.0 / 500e3 + 678.0 / c[i].data_bps, TOL);
        assert_abs(1.0 / t, c[i].fps, 0.5);
    }
    /* no bit-rate switch: all 712 bits at one rate */
    assert_rel(busload_fd_frame_s(64, false, true, 1e6, 1e6), 712e-6, TOL);
    assert_true(isnan(busload_fd_frame_s(65, false, true, 500e3, 2e6)));
    assert_true(isnan(busload_fd_frame_s(8, false, true, 0.0, 2e6)));
    assert_true(isnan(busload_fd_frame_s(8, false, true, 500e3, -1.0)));
    assert_true(isnan(busload_fd_frame_s(8, false, true, 500e3, INFINITY)));
    assert_true(isnan(busload_fd_frame_s(8, false, true, NAN, 2e6)));
}

/* ---- scenes ------------------------------------------------------------------------ */

/* The quick scene: 2 x 256 x 135 = 69120 bit/s = 27.648 % of 250 kbit/s; fits. */
static void test_busload_quick_scene_fits_250k(void **state)
{
    struct busload_result r;
    struct scene sc;
    char err[SCENE_ERR_MAX], msg[BUSLOAD_MSG_MAX];

    (void)state;
    assert_int_equal(scene_load("config/quick.ini", &sc, err, sizeof err), 0);
    assert_int_equal(busload_scene(&sc, 250e3, &r), 0);
    assert_rel(r.bitrate_bps, 250e3, TOL);
    assert_int_equal(r.ngyros, 2);
    assert_rel(r.rate_hz, 256.0, TOL);
    assert_rel(r.frames_per_s, 512.0, TOL);
    assert_rel(r.bits_per_s, 69120.0, TOL);
    assert_rel(r.load, 0.27648, TOL);
    assert_true(r.fits);
    assert_rel(r.min_bitrate_bps, 125e3, TOL); /* 55.3 % of 125 kbit/s */
    assert_rel(r.max_rate_hz, 0.8 * 250e3 / 270.0, 1e-15);
    assert_true(busload_fits(&r, msg, sizeof msg));
    assert_string_equal(msg, "bus load 27.6 % of 250 kbit/s worst case (512 frames/s)");
    /* at the scene's default bit rate, 500 kbit/s */
    assert_rel(sc.bitrate_bps, 500e3, TOL);
    assert_int_equal(busload_scene(&sc, sc.bitrate_bps, &r), 0);
    assert_rel(r.load, 0.13824, TOL);
}

/* 3 gyros at 1 kHz: 405 kbit/s = 81 % of 500 kbit/s, refused; suggestions checked. */
static void test_busload_three_gyros_1khz_refused_500k(void **state)
{
    struct busload_result r;
    struct scene sc;
    char msg[BUSLOAD_MSG_MAX];

    (void)state;
    make_scene(3, "1 kHz", &sc);
    assert_int_equal(busload_scene(&sc, 500e3, &r), 0);
    assert_rel(r.frames_per_s, 3000.0, TOL);
    assert_rel(r.bits_per_s, 405e3, TOL);
    assert_rel(r.load, 0.81, TOL);
    assert_false(r.fits);
    /* the highest rate that fits: 0.8 * 500000 / (3 * 135) = 987.65 Hz */
    assert_rel(r.max_rate_hz, 400e3 / 405.0, 1e-15);
    assert_true(3.0 * r.max_rate_hz * 135.0 / 500e3 <= BUSLOAD_LIMIT);
    /* the fastest SMPL_PRD at or below it: N_S = 0, tau0 = 1.953 ms, 512.03 Hz */
    assert_int_equal(r.max_smpl_prd, 0x00);
    assert_rel(r.max_smpl_prd_hz, 1.0 / 1.953e-3, TOL);
    /* the lowest standard bit rate that fits: 405 kbit/s / 0.8 = 506 kbit/s -> 1 Mbit/s */
    assert_rel(r.min_bitrate_bps, 1e6, TOL);
    assert_false(busload_fits(&r, msg, sizeof msg));
    assert_string_equal(msg, "bus load 81 % of 500 kbit/s worst case (3000 frames/s) exceeds the "
                             "80 % limit; would fit: rate <= 987.7 Hz for 3 gyros (smpl_prd = "
                             "0x00, 512 Hz), or bitrate 1000 kbit/s");
    /* the same scene fits at 1 Mbit/s: 40.5 % */
    assert_int_equal(busload_scene(&sc, 1e6, &r), 0);
    assert_true(r.fits);
    assert_rel(r.load, 0.405, TOL);
}

/* Frames go out per host read: three 1 kHz gyros read at 200 Hz load the bus 5x less. */
static void test_busload_read_rate(void **state)
{
    struct busload_result r;
    struct scene sc;

    (void)state;
    load_scene("[scene]\nrate = 1 kHz\nread_rate = 200 Hz\nduration = 100 s\n"
               "[gyro A]\n[gyro B]\n[gyro C]\n",
               &sc);
    assert_int_equal(busload_scene(&sc, 500e3, &r), 0);
    assert_rel(r.rate_hz, 200.0, TOL);
    assert_rel(r.frames_per_s, 600.0, TOL);
    assert_rel(r.load, 0.162, TOL); /* 600 * 135 / 500e3 */
    assert_true(r.fits);
}

/* Exactly at the limit fits; one bit/s less does not. */
static void test_busload_limit_boundary(void **state)
{
    struct busload_result r;
    struct scene sc;
    char msg[BUSLOAD_MSG_MAX];

    (void)state;
    make_scene(1, "1 kHz", &sc);
    /* 135000 bit/s is exactly 0.8 of 168750 bit/s */
    assert_int_equal(busload_scene(&sc, 168750.0, &r), 0);
    assert_true(r.load == BUSLOAD_LIMIT);
    assert_true(r.fits);
    assert_true(busload_fits(&r, msg, sizeof msg));
    assert_rel(r.max_rate_hz, 1000.0, 1e-15);
    assert_int_equal(busload_scene(&sc, 168749.0, &r), 0);
    assert_true(r.load > BUSLOAD_LIMIT);
    assert_false(r.fits);
    assert_false(busload_fits(&r, msg, sizeof msg));
    /* 80.0005 %: printed with enough digits not to look like the limit */
    expect_in(msg, "bus load 80.0005 % of 168.749 kbit/s");
    expect_in(msg, "exceeds the 80 % limit");
    expect_in(msg, "for 1 gyro (");
    assert_true(r.max_rate_hz < 1000.0 && r.max_rate_hz > 999.99);
    assert_true(r.max_rate_hz * 135.0 / 168749.0 <= BUSLOAD_LIMIT);
    assert_rel(r.min_bitrate_bps, 250e3, TOL);
    /* the standard bit rates' own boundaries: 0.8 * 125000 / 135 = 740.7 Hz */
    make_scene(1, "740 Hz", &sc);
    assert_int_equal(busload_scene(&sc, 100e3, &r), 0);
    assert_rel(r.min_bitrate_bps, 125e3, TOL);
    make_scene(1, "741 Hz", &sc);
    assert_int_equal(busload_scene(&sc, 100e3, &r), 0);
    assert_rel(r.min_bitrate_bps, 250e3, TOL);
}

/* SMPL_PRD suggestions on the fast base, the slow base, and none slow enough. */
static void test_busload_smpl_prd_suggestion(void **state)
{
    struct busload_result r;
    struct scene sc;
    char msg[BUSLOAD_MSG_MAX];

    (void)state;
    /* 1 gyro at 10 kbit/s: <= 59.26 Hz; 1.953 ms * 9 = 17.58 ms, 56.89 Hz -> 0x08 */
    make_scene(1, "100 Hz", &sc);
    assert_int_equal(busload_scene(&sc, 10e3, &r), 0);
    assert_false(r.fits);
    assert_int_equal(r.max_smpl_prd, 0x08);
    assert_rel(r.max_smpl_prd_hz, 1.0 / (9 * 1.953e-3), TOL);
    /* 16 gyros at 1 kbit/s: <= 0.370 Hz, below the fast base's 4 Hz: 60.54 ms * 45 */
    make_scene(16, "1 Hz", &sc);
    assert_int_equal(busload_scene(&sc, 1e3, &r), 0);
    assert_false(r.fits);
    assert_rel(r.max_rate_hz, 800.0 / (16 * 135.0), 1e-15);
    assert_int_equal(r.max_smpl_prd, 0x80 | 44);
    assert_rel(r.max_smpl_prd_hz, 1.0 / (45 * 60.54e-3), TOL);
    assert_false(busload_fits(&r, msg, sizeof msg));
    expect_in(msg, "(smpl_prd = 0xAC, 0.3671 Hz)");
    expect_in(msg, "or bitrate 125 kbit/s");
    /* 300 bit/s: not even SMPL_PRD 0xFF (0.129 Hz) fits 16 gyros */
    assert_int_equal(busload_scene(&sc, 300.0, &r), 0);
    assert_int_equal(r.max_smpl_prd, -1);
    assert_true(r.max_smpl_prd_hz == 0.0);
    assert_false(busload_fits(&r, msg, sizeof msg));
    expect_in(msg, "no smpl_prd is that slow");
    /* 16 gyros at 8192 Hz: 17.7 Mbit/s, no classical bit rate carries it */
    make_scene(16, "8192 Hz", &sc);
    assert_int_equal(busload_scene(&sc, 1e6, &r), 0);
    assert_false(r.fits);
    assert_true(r.min_bitrate_bps == 0.0);
    assert_int_equal(r.max_smpl_prd, 0x01); /* <= 370.4 Hz: 2 * 1.953 ms, 256 Hz */
    assert_false(busload_fits(&r, msg, sizeof msg));
    expect_in(msg, "no classical CAN bitrate up to 1000 kbit/s");
}

static void test_busload_bad_arguments(void **state)
{
    struct busload_result r, before;
    struct scene sc;
    char msg[8];

    (void)state;
    make_scene(1, "256 Hz", &sc);
    memset(&r, 0x5A, sizeof r);
    before = r;
    assert_int_equal(busload_scene(NULL, 500e3, &r), -EINVAL);
    assert_int_equal(busload_scene(&sc, 500e3, NULL), -EINVAL);
    assert_int_equal(busload_scene(&sc, 0.0, &r), -EINVAL);
    assert_int_equal(busload_scene(&sc, -500e3, &r), -EINVAL);
    assert_int_equal(busload_scene(&sc, NAN, &r), -EINVAL);
    assert_int_equal(busload_scene(&sc, INFINITY, &r), -EINVAL);
    sc.ngyros = 0;
    assert_int_equal(busload_scene(&sc, 500e3, &r), -EINVAL);
    assert_memory_equal(&r, &before, sizeof r);
    assert_false(busload_fits(NULL, msg, sizeof msg));
    assert_string_equal(msg, "no bus "); /* truncated to the caller's buffer */
    sc.ngyros = 1;
    assert_int_equal(busload_scene(&sc, 500e3, &r), 0);
    assert_true(busload_fits(&r, NULL, 0));
    assert_true(busload_fits(&r, msg, sizeof msg));
    assert_string_equal(msg, "bus loa");
}

static void test_busload_parse_bitrate(void **state)
{
    static const struct {
        const char *text;
        double bps; /* 0: refused */
    } cases[] = {
        {"500000", 500e3}, {"250k", 250e3}, {"1M", 1e6}, {"500 kbit/s", 500e3},
        {"1 Mbit/s", 1e6}, {"10000", 10e3}, {"9999", 0}, {"2M", 0},
        {"250 K", 0},      {"250kk", 0},    {"", 0},     {"k", 0},
        {"500 kbit", 0},   {"-250k", 0},    {"nan", 0},  {"125e3", 125e3},
    };
    (void)state;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double v = -1;
        int r = busload_parse_bitrate(cases[i].text, &v);
        if (cases[i].bps > 0) {
            assert_int_equal(r, 0);
            assert_true(v == cases[i].bps);
        } else {
            assert_int_equal(r, -EINVAL);
            assert_true(v == -1); /* untouched */
        }
    }
    assert_int_equal(busload_parse_bitrate(NULL, &(double){0}), -EINVAL);
    assert_int_equal(busload_parse_bitrate("250k", NULL), -EINVAL);
}

/* J1939 gyros of one SA share one 29-bit ARI (160 bits worst case); raw gyros 135 each. */
static void test_busload_j1939_ari(void **state)
{
    struct scene sc;
    struct busload_result r;
    (void)state;

    load_scene("[scene]\nrate = 100 Hz\nduration = 100 s\n"
               "[gyro P]\nformat = j1939\nj1939_axis = pitch\n"
               "[gyro R]\nformat = j1939\nj1939_axis = roll\n"
               "[gyro Y]\nformat = j1939\nj1939_axis = yaw\nj1939_sa = 0x81\n"
               "[gyro X]\n",
               &sc);
    assert_int_equal(busload_scene(&sc, 250e3, &r), 0);
    assert_int_equal(r.ngyros, 4);
    assert_int_equal(r.frames_per_period, 3);
    assert_abs(r.period_bits, 2 * 160 + 135, 0);
    assert_abs(r.frames_per_s, 300.0, 1e-9);
    assert_abs(r.bits_per_s, 100.0 * 455, 1e-6);
    assert_abs(r.load, 100.0 * 455 / 250e3, 1e-15);
    assert_abs(r.max_rate_hz, 0.8 * 250e3 / 455, 1e-9);
}

/* 29-bit raw ids cost 160 bits; housekeeping every P reads adds its share 1 / P. */
static void test_busload_extended_and_housekeeping(void **state)
{
    struct scene sc;
    struct busload_result r;
    (void)state;

    load_scene("[scene]\nrate = 256 Hz\nduration = 100 s\n"
               "[gyro X]\nid_format = extended\ncan_id = 0x1F000250\nhousekeeping = 1 Hz\n"
               "[gyro Y]\nhousekeeping = 2 Hz\n"
               "[gyro Z]\n",
               &sc);
    assert_int_equal(scene_housekeeping_period(&sc, &sc.gyro[0]), 256);
    assert_int_equal(scene_housekeeping_period(&sc, &sc.gyro[1]), 128);
    assert_int_equal(scene_housekeeping_period(&sc, &sc.gyro[2]), 0);
    assert_int_equal(busload_scene(&sc, 500e3, &r), 0);
    assert_int_equal(r.frames_per_period, 3);
    assert_abs(r.hk_frames_per_period, 1.0 / 256 + 1.0 / 128, 1e-15);
    assert_abs(r.period_bits, 160 + 135 + 135 + 160.0 / 256 + 135.0 / 128, 1e-12);
    assert_abs(r.frames_per_s, 3 * 256 + 1 + 2, 1e-9);
    assert_abs(r.bits_per_s, 256.0 * (160 + 135 + 135) + 160 + 2 * 135, 1e-9);
}

/*
 * fd-batch: one CAN FD frame of frame_batch_len(batch) bytes per batch reads, its
 * duration in nominal bits nominal + data x bitrate / fd_data_bitrate (busload.h).
 */
static void test_busload_fd_batch(void **state)
{
    struct scene sc;
    struct busload_result r;
    unsigned nom = 0, dat = 0;
    (void)state;

    load_scene("[scene]\nrate = 256 Hz\nduration = 100 s\nfd_data_bitrate = 4 Mbit/s\n"
               "[gyro X]\nformat = fd-batch\nbatch = 8\n[gyro Y]\n",
               &sc);
    assert_int_equal(busload_fd_frame_bits(24, false, true, &nom, &dat), 0);
    assert_int_equal(busload_scene(&sc, 500e3, &r), 0);
    assert_int_equal(r.frames_per_period, 1);
    assert_abs(r.fd_frames_per_period, 1.0 / 8, 0);
    assert_abs(r.period_bits, 135 + (nom + dat * 500e3 / 4e6) / 8, 1e-9);
    assert_abs(r.frames_per_s, 256.0 + 32.0, 1e-9);
    assert_abs(r.bits_per_s / 256.0, r.period_bits, 1e-9);
    /* the FD frame's time at 500 kbit/s nominal, 4 Mbit/s data */
    assert_abs((nom + dat * 500e3 / 4e6) / 500e3, busload_fd_frame_s(24, false, true, 500e3, 4e6),
               1e-15);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_busload_classical_check_values),
        cmocka_unit_test(test_busload_classical_frame_rates),
        cmocka_unit_test(test_busload_one_gyro_256_sps),
        cmocka_unit_test(test_busload_fd_bits),
        cmocka_unit_test(test_busload_fd_frame_rates),
        cmocka_unit_test(test_busload_quick_scene_fits_250k),
        cmocka_unit_test(test_busload_three_gyros_1khz_refused_500k),
        cmocka_unit_test(test_busload_read_rate),
        cmocka_unit_test(test_busload_limit_boundary),
        cmocka_unit_test(test_busload_smpl_prd_suggestion),
        cmocka_unit_test(test_busload_bad_arguments),
        cmocka_unit_test(test_busload_parse_bitrate),
        cmocka_unit_test(test_busload_j1939_ari),
        cmocka_unit_test(test_busload_extended_and_housekeeping),
        cmocka_unit_test(test_busload_fd_batch),
    };
    return cmocka_run_group_tests_name("busload", tests, NULL, NULL);
}

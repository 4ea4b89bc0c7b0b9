/*
 * test_simrun.c - a simulated run of a scene (sim/simrun.c): the same seed gives
 * byte-identical frames and another seed different ones, every gyro's frames carry its
 * own id's CRC, the sequence counter counts and wraps, the run ends after the scene's
 * samples, the end-of-run frame, exact counts for noise-free scenes (bias only, no terms,
 * saturation), and gyros as independent streams; J1939 ARI frames (simrun_step_frames):
 * exact bytes of a noise-free scene, and the ARI of a noisy run against its device fields.
 */
#include "testutil.h"

#include "core/frame.h"
#include "core/j1939.h"
#include "core/scene.h"
#include "sim/simrun.h"

#include <errno.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* 5000 samples at 100 Hz */
#define HDR "[scene]\nrate = 100 Hz\nduration = 50 s\nseed = 11\n"

#define ALL_TERMS                                                                                  \
    "N = 0.05 deg/sqrt(s)\nK = 0.01 deg/s/sqrt(s)\nB = 0.014 deg/s\nR = 1e-3 deg/s^2\n"            \
    "Q = 0.006 deg\n"

static void parse(const char *text, struct scene *sc)
{
    char err[SCENE_ERR_MAX] = "";
    int rc = scene_parse(text, "simrun.ini", sc, err, sizeof err);

    if (rc != 0) {
        print_error("scene_parse: rc %d: %s\n", rc, err);
        fail();
    }
}

static struct simrun *create(const struct scene *sc, uint64_t seed)
{
    struct simrun *r = simrun_create(sc, seed, false, NULL, 0);

    assert_non_null(r);
    return r;
}

/* Every frame of the whole run into @buf (samples x ngyros x 8 bytes). */
static void run_all(const struct scene *sc, uint64_t seed, uint8_t *buf)
{
    struct simrun *r = create(sc, seed);
    uint8_t out[SCENE_MAX_GYROS][FRAME_DLC];

    for (uint64_t k = 0; k < sc->samples; k++) {
        assert_int_equal(simrun_step(r, out, NULL), 0);
        memcpy(buf + k * sc->ngyros * FRAME_DLC, out, sc->ngyros * FRAME_DLC);
    }
    assert_int_equal(simrun_step(r, out, NULL), -ENODATA);
    simrun_destroy(r);
}

static void test_simrun_same_seed_identical(void **state)
{
    struct scene sc;

    (void)state;
    parse(HDR "[gyro X]\n" ALL_TERMS "bias = 0.2 deg/s\n[gyro Y]\nN = 0.1 deg/sqrt(s)\n"
              "[gyro Z]\nfilter = 2\n" ALL_TERMS,
          &sc);
    assert_int_equal(sc.samples, 5000);
    size_t size = sc.samples * sc.ngyros * FRAME_DLC;
    uint8_t *a = malloc(size), *b = malloc(size), *c = malloc(size);
    assert_non_null(a);
    assert_non_null(b);
    assert_non_null(c);
    run_all(&sc, 7, a);
    run_all(&sc, 7, b);
    assert_memory_equal(a, b, size);
    run_all(&sc, 8, c);
    /* another seed: every noisy gyro differs */
    for (size_t i = 0; i < sc.ngyros; i++) {
        size_t differ = 0;
        for (uint64_t k = 0; k < sc.samples; k++) {
            const uint8_t *fa = a + (k * sc.ngyros + i) * FRAME_DLC;
            const uint8_t *fc = c + (k * sc.ngyros + i) * FRAME_DLC;
            differ += memcmp(fa, fc, 2) != 0; /* GYRO_OUT */
        }
        assert_true(differ > sc.samples / 2);
    }
    free(a);
    free(b);
    free(c);
}

static void test_simrun_frames_carry_own_id_crc(void **state)
{
    struct scene sc;
    uint8_t out[SCENE_MAX_GYROS][FRAME_DLC];
    struct frame_raw raw[SCENE_MAX_GYROS];

    (void)state;
    parse(HDR "[gyro X]\n" ALL_TERMS "[gyro Y]\ncan_id = 0x7FF\nN = 1 deg/sqrt(s)\n"
              "[gyro Z]\ncan_id = 0x000\nrange = 80 deg/s\nfilter = 3\n" ALL_TERMS,
          &sc);
    assert_int_equal(sc.gyro[0].can_id, 0x250);
    struct simrun *r = create(&sc, 1);
    for (uint64_t k = 0; k < 700; k++) {
        assert_int_equal(simrun_step(r, out, raw), 0);
        for (size_t i = 0; i < sc.ngyros; i++) {
            struct frame_raw f;
            assert_int_equal(frame_raw_decode(sc.gyro[i].can_id, out[i], FRAME_DLC, &f), 0);
            /* @raw holds exactly what was encoded */
            assert_int_equal(f.gyro_out, raw[i].gyro_out);
            assert_int_equal(f.temp_out, raw[i].temp_out);
            assert_int_equal(f.range_code, raw[i].range_code);
            assert_int_equal(f.filter_m, raw[i].filter_m);
            assert_int_equal(f.status, raw[i].status);
            assert_int_equal(f.seq, raw[i].seq);
            assert_int_equal(f.range_code, sc.gyro[i].range_code);
            assert_int_equal(f.filter_m, sc.gyro[i].filter_m);
            /* under another gyro's id the CRC does not match */
            uint32_t other = sc.gyro[(i + 1) % sc.ngyros].can_id;
            assert_int_equal(frame_raw_decode(other, out[i], FRAME_DLC, &f), -EBADMSG);
        }
    }
    simrun_destroy(r);
}

static void test_simrun_seq_counts_and_wraps(void **state)
{
    struct scene sc;
    uint8_t out[SCENE_MAX_GYROS][FRAME_DLC];
    struct frame_raw raw[SCENE_MAX_GYROS];

    (void)state;
    parse(HDR "[gyro X]\nN = 0.05 deg/sqrt(s)\n[gyro Y]\n", &sc);
    struct simrun *r = create(&sc, 3);
    for (uint64_t k = 0; k < 1000; k++) {
        assert_int_equal(simrun_index(r), k);
        assert_int_equal(simrun_step(r, out, raw), 0);
        for (size_t i = 0; i < sc.ngyros; i++) {
            assert_int_equal(raw[i].seq, k % 256);
            assert_int_equal(out[i][6], k % 256);
        }
    }
    assert_int_equal(simrun_index(r), 1000);
    simrun_destroy(r);
}

static void test_simrun_enodata_after_samples(void **state)
{
    struct scene sc;
    uint8_t out[SCENE_MAX_GYROS][FRAME_DLC];

    (void)state;
    parse("[scene]\nrate = 10 Hz\nduration = 2 s\n[gyro X]\nN = 0.05 deg/sqrt(s)\n", &sc);
    assert_int_equal(sc.samples, 20);
    struct simrun *r = create(&sc, 1);
    for (int k = 0; k < 20; k++)
        assert_int_equal(simrun_step(r, out, NULL), 0);
    memset(out, 0xA5, sizeof out);
    assert_int_equal(simrun_step(r, out, NULL), -ENODATA);
    assert_int_equal(simrun_step(r, out, NULL), -ENODATA);
    assert_int_equal(out[0][0], 0xA5); /* nothing written */
    assert_int_equal(simrun_index(r), 20);
    simrun_destroy(r);
}

static void test_simrun_end_frame(void **state)
{
    struct scene sc;
    uint8_t out[SCENE_MAX_GYROS][FRAME_DLC], end[FRAME_DLC];
    struct frame_end e;

    (void)state;
    parse("[scene]\nrate = 10 Hz\nduration = 3 s\nend_id = 0x100\n"
          "[gyro X]\n[gyro Y]\n[gyro Z]\n",
          &sc);
    struct simrun *r = create(&sc, 1);
    simrun_end_frame(r, end);
    assert_int_equal(frame_end_decode(0x100, end, FRAME_DLC, &e), 0);
    assert_int_equal(e.ngyros, 3);
    assert_int_equal(e.samples, 0);
    for (int k = 0; k < 7; k++)
        assert_int_equal(simrun_step(r, out, NULL), 0);
    simrun_end_frame(r, end);
    assert_int_equal(frame_end_decode(0x100, end, FRAME_DLC, &e), 0);
    assert_int_equal(e.samples, 7);
    while (simrun_step(r, out, NULL) == 0)
        ;
    simrun_end_frame(r, end);
    assert_int_equal(frame_end_decode(0x100, end, FRAME_DLC, &e), 0);
    assert_int_equal(e.ngyros, 3);
    assert_int_equal(e.samples, sc.samples);
    assert_int_equal(e.samples, 30);
    assert_int_equal(frame_end_decode(FRAME_DEFAULT_END_ID, end, FRAME_DLC, &e), -EBADMSG);
    simrun_destroy(r);
}

/*
 * Host reads at @read_hz of a @rate_hz device (r = rate / read = @num / @den exactly): read
 * j returns internal sample K(j) = floor(j num / den), computed here in integers. Its
 * frame equals that sample's frame of the same scene read at the internal rate, except ND,
 * which is set iff K(j) != K(j - 1); seq = K(j) mod 256; the run makes sc.reads reads and
 * the end-of-run frame says so.
 */
static void check_reads(const char *rate, const char *read, uint64_t num, uint64_t den,
                        uint64_t want_reads)
{
    char text[512];
    struct scene full, sc;
    uint8_t out[SCENE_MAX_GYROS][FRAME_DLC], end[FRAME_DLC];
    struct frame_raw raw[SCENE_MAX_GYROS];
    struct frame_end e;
    const char *gyros = "[gyro X]\nN = 0.5 deg/sqrt(s)\nK = 0.1 deg/s/sqrt(s)\n"
                        "[gyro Y]\nfilter = 3\nN = 0.5 deg/sqrt(s)\n";

    snprintf(text, sizeof text, "[scene]\nrate = %s\nduration = 10 s\n%s", rate, gyros);
    parse(text, &full);
    snprintf(text, sizeof text, "[scene]\nrate = %s\nread_rate = %s\nduration = 10 s\n%s", rate,
             read, gyros);
    parse(text, &sc);
    assert_int_equal(sc.samples, full.samples);
    assert_int_equal(sc.reads, want_reads);
    uint8_t *ref = malloc(full.samples * full.ngyros * FRAME_DLC);
    assert_non_null(ref);
    struct simrun *r = create(&full, 5);
    for (uint64_t k = 0; k < full.samples; k++) {
        assert_int_equal(simrun_step(r, out, NULL), 0);
        memcpy(ref + k * full.ngyros * FRAME_DLC, out, full.ngyros * FRAME_DLC);
    }
    simrun_destroy(r);
    r = create(&sc, 5);
    uint64_t prev = UINT64_MAX, fresh = 0;
    for (uint64_t j = 0; j < sc.reads; j++) {
        uint64_t k = j * num / den;
        assert_int_equal(simrun_step(r, out, raw), 0);
        assert_int_equal(simrun_reads(r), j + 1);
        assert_int_equal(simrun_index(r), k + 1);
        for (size_t i = 0; i < sc.ngyros; i++) {
            struct frame_raw f;
            assert_int_equal(frame_raw_decode(sc.gyro[i].can_id,
                                              ref + (k * sc.ngyros + i) * FRAME_DLC, FRAME_DLC, &f),
                             0);
            bool nd = k != prev;
            assert_int_equal(raw[i].seq, k % 256);
            assert_int_equal(!!(raw[i].gyro_out & FRAME_WORD_ND), nd);
            assert_int_equal(!!(raw[i].temp_out & FRAME_WORD_ND), nd);
            assert_int_equal(raw[i].gyro_out | FRAME_WORD_ND, f.gyro_out);
            assert_int_equal(raw[i].temp_out | FRAME_WORD_ND, f.temp_out);
            assert_int_equal(raw[i].status, f.status);
        }
        fresh += k != prev;
        prev = k;
    }
    assert_int_equal(simrun_step(r, out, NULL), -ENODATA);
    /* the reads are those of the record's samples: the next one would be beyond it */
    assert_true(prev < sc.samples && sc.reads * num / den >= sc.samples);
    assert_int_equal(fresh, num >= den ? sc.reads : sc.samples);
    simrun_end_frame(r, end);
    assert_int_equal(frame_end_decode(sc.end_id, end, FRAME_DLC, &e), 0);
    assert_int_equal(e.samples, sc.reads);
    simrun_destroy(r);
    free(ref);
}

/* r = 5.12 (the paper: 256 SPS read at 50 Hz), 2, 1 (the default) and 0.5 (reads repeat). */
static void test_simrun_host_reads(void **state)
{
    (void)state;
    check_reads("256 Hz", "50 Hz", 128, 25, 500);
    check_reads("100 Hz", "50 Hz", 2, 1, 500);
    check_reads("100 Hz", "100 Hz", 1, 1, 1000);
    check_reads("100 Hz", "200 Hz", 1, 2, 2000);
}

/* Every sample of gyro @gi: counts @want, STATUS @status, EA iff STATUS, ND set. */
static void expect_constant(const struct scene *sc, size_t gi, int want, uint8_t status)
{
    struct simrun *r = create(sc, 5);
    uint8_t out[SCENE_MAX_GYROS][FRAME_DLC];
    struct frame_raw raw[SCENE_MAX_GYROS];

    for (uint64_t k = 0; k < sc->samples; k++) {
        assert_int_equal(simrun_step(r, out, raw), 0);
        const struct frame_raw *f = &raw[gi];
        assert_int_equal(frame_gyro_counts(f->gyro_out), want);
        assert_int_equal(f->status, status);
        assert_true(f->gyro_out & FRAME_WORD_ND);
        assert_true(f->temp_out & FRAME_WORD_ND);
        assert_int_equal(!!(f->gyro_out & FRAME_WORD_EA), status != 0);
        assert_int_equal(!!(f->temp_out & FRAME_WORD_EA), status != 0);
    }
    simrun_destroy(r);
}

static void test_simrun_bias_only_exact_counts(void **state)
{
    struct scene sc;

    (void)state;
    parse(HDR "[gyro X]\nbias = 0.5 deg/s\nrange = 320 deg/s\n"
              "[gyro Y]\nbias = -0.5 deg/s\nrange = 80 deg/s\nfilter = 4\n",
          &sc);
    assert_int_equal((int)lround(0.5 / 0.07326), 7);
    expect_constant(&sc, 0, 7, 0);
    expect_constant(&sc, 1, (int)lround(-0.5 / 0.01832), 0); /* -27, through the filter */
}

static void test_simrun_no_terms_zero_counts(void **state)
{
    struct scene sc;
    uint8_t out[SCENE_MAX_GYROS][FRAME_DLC];
    struct frame_raw raw[SCENE_MAX_GYROS];

    (void)state;
    parse(HDR "[gyro X]\n[gyro Y]\ntemperature = 30 degC\n", &sc);
    expect_constant(&sc, 0, 0, 0);
    expect_constant(&sc, 1, 0, 0);
    struct simrun *r = create(&sc, 1);
    assert_int_equal(simrun_step(r, out, raw), 0);
    assert_int_equal(frame_temp_counts(raw[0].temp_out), 0);
    assert_int_equal(frame_temp_counts(raw[1].temp_out), (int)lround(5.0 / FRAME_TEMP_LSB_C));
    simrun_destroy(r);
}

static void test_simrun_saturation(void **state)
{
    struct scene sc;

    (void)state;
    parse(HDR "[gyro X]\nbias = 400 deg/s\n[gyro Y]\nbias = -400 deg/s\n"
              "[gyro Z]\nbias = 10 deg/s\nsaturation = 100 LSB\n",
          &sc);
    assert_int_equal(sc.gyro[0].sat_counts, 4368);
    expect_constant(&sc, 0, 4368, FRAME_ST_OVER_RANGE);
    expect_constant(&sc, 1, -4368, FRAME_ST_OVER_RANGE);
    expect_constant(&sc, 2, 100, FRAME_ST_OVER_RANGE);
}

/* The forecast before a run: a constant beyond the range from t = 0, a ramp reaching it
 * (R = 100 deg/s^2 at range 320: t = 3.2 s, the rest of the run), a sine's peaks, none
 * for a gyro within its range; the after-run count of a ramp agrees with the share. */
static void test_simrun_forecast(void **state)
{
    struct scene sc;
    struct simrun_forecast fc;
    (void)state;

    parse("[scene]\nrate = 256 Hz\nduration = 20 s\n"
          "[gyro A]\nrange = 80 deg/s\nprofile = constant 200 deg/s\n"
          "[gyro B]\nR = 100 deg/s^2\n"
          "[gyro C]\nrange = 80 deg/s\nprofile = sine 100 deg/s 1 Hz\n"
          "[gyro D]\nbias = -0.02 deg/s\nN = 0.05 deg/sqrt(s)\nprofile = sine 300 deg/s 1 Hz\n",
          &sc);
    struct simrun *r = create(&sc, 1);
    assert_int_equal(simrun_forecast(r, 0, &fc), 1);
    assert_abs(fc.first_s, 0.0, 0.0);
    assert_abs(fc.rate_dps, 200.0, 1e-12);
    assert_abs(fc.share, 1.0, 0.0);
    assert_int_equal(simrun_forecast(r, 1, &fc), 1);
    double reach = fc.range_dps / 100.0; /* 320.04 deg/s at 100 deg/s^2 */
    assert_true(fc.first_s >= reach && fc.first_s < reach + 1.0 / 256);
    assert_abs(fc.share, (20.0 - fc.first_s) / 20.0, 2.0 / 5120);
    assert_int_equal(simrun_forecast(r, 2, &fc), 1);
    assert_abs(fc.first_s, asin(fc.range_dps / 100.0) / (2 * M_PI), 1.0 / 256);
    assert_int_equal(simrun_forecast(r, 3, &fc), 0);
    assert_int_equal(simrun_forecast(r, 4, &fc), 0); /* no such gyro */
    uint8_t out[SCENE_MAX_GYROS][FRAME_DLC];
    while (simrun_step(r, out, NULL) == 0)
        ;
    assert_true(simrun_forecast(r, 1, &fc));
    assert_abs((double)simrun_saturated(r, 1) / (double)sc.samples, fc.share, 0.01);
    simrun_destroy(r);
}

/* Gyro X's frames are the same whatever gyro Y simulates. */
static void test_simrun_gyros_independent(void **state)
{
    struct scene a, b;

    (void)state;
    parse(HDR "[gyro X]\n" ALL_TERMS "[gyro Y]\nN = 0.05 deg/sqrt(s)\n", &a);
    parse(HDR "[gyro X]\n" ALL_TERMS "[gyro Y]\nN = 0.05 deg/sqrt(s)\nK = 0.1 deg/s/sqrt(s)\n"
              "R = 0.01 deg/s^2\nbias = 3 deg/s\n",
          &b);
    size_t size = a.samples * 2 * FRAME_DLC;
    uint8_t *fa = malloc(size), *fb = malloc(size);
    assert_non_null(fa);
    assert_non_null(fb);
    run_all(&a, 42, fa);
    run_all(&b, 42, fb);
    size_t y_differ = 0;
    for (uint64_t k = 0; k < a.samples; k++) {
        assert_memory_equal(fa + 2 * k * FRAME_DLC, fb + 2 * k * FRAME_DLC, FRAME_DLC);
        y_differ += memcmp(fa + (2 * k + 1) * FRAME_DLC, fb + (2 * k + 1) * FRAME_DLC, 2) != 0;
    }
    assert_true(y_differ > a.samples / 2);
    free(fa);
    free(fb);
}

static void test_simrun_create_rejects(void **state)
{
    struct scene sc;

    (void)state;
    errno = 0;
    assert_null(simrun_create(NULL, 1, false, NULL, 0));
    assert_int_equal(errno, EINVAL);
    parse(HDR "[gyro X]\n", &sc);
    sc.ngyros = 0;
    errno = 0;
    assert_null(simrun_create(&sc, 1, false, NULL, 0));
    assert_int_equal(errno, EINVAL);
    sc.ngyros = SCENE_MAX_GYROS + 1;
    assert_null(simrun_create(&sc, 1, false, NULL, 0));
    assert_int_equal(errno, EINVAL);
    /* a device setting the scene would have refused: nothing of gyro X leaks (ASan) */
    parse(HDR "[gyro X]\n" ALL_TERMS "[gyro Y]\n", &sc);
    sc.gyro[1].sat_counts = 0;
    errno = 0;
    assert_null(simrun_create(&sc, 1, false, NULL, 0));
    assert_int_equal(errno, EINVAL);
    simrun_destroy(NULL);
}

/* A noise-free ARI: pitch 12.5 deg/s, yaw -300 deg/s (beyond the ARI's +-250), one raw gyro. */
static void test_simrun_ari_bytes_exact(void **state)
{
    struct scene sc;
    struct simrun_frame fr[SCENE_MAX_GYROS];
    size_t n = 0;
    (void)state;

    parse(HDR "[gyro P]\nformat = j1939\nj1939_axis = pitch\nprofile = constant 12.5 deg/s\n"
              "[gyro Y]\nformat = j1939\nj1939_axis = yaw\nfilter = 2\n"
              "profile = constant -300 deg/s\n"
              "[gyro R]\nprofile = constant 1 deg/s\n",
          &sc);
    struct simrun *r = create(&sc, 1);
    assert_int_equal(simrun_step_frames(r, fr, &n, NULL), 0);
    assert_int_equal(n, 2);
    /* the raw gyro's frame first, on its default id 0x250 + 2 */
    assert_int_equal(fr[0].id, 0x252);
    assert_false(fr[0].extended);
    assert_int_equal(fr[0].len, FRAME_DLC);
    /* pitch: 171 LSB x 0.07326 = 12.52746 deg/s -> round(262.52746 x 128) = 33604 = 0x8344;
       roll absent 0xFFFF; yaw -4095 LSB = -299.999 deg/s -> clamped 0x0000, FOM 2;
       byte 7 = 11b (unused) 10b (yaw FOM 2) 11b (roll n/a) 00b (pitch ok) = 0xEC;
       latency: yaw's 2^2 x 10 ms = 40 ms -> 80 = 0x50 */
    const uint8_t want[J1939_DLC] = {0x44, 0x83, 0xFF, 0xFF, 0x00, 0x00, 0xEC, 0x50};
    assert_int_equal(fr[1].id, 0x0CF02A80u);
    assert_true(fr[1].extended);
    assert_int_equal(fr[1].len, J1939_DLC);
    assert_memory_equal(fr[1].data, want, J1939_DLC);
    assert_abs(simrun_ari_latency_ms(2, 0.01), 40.0, 1e-12);
    simrun_destroy(r);
}

/* Every ARI of a noisy run carries j1939_rate_raw(counts x lsb) of the same seed's device. */
static void test_simrun_ari_matches_device(void **state)
{
    struct scene sc;
    struct simrun_frame fr[SCENE_MAX_GYROS];
    uint8_t out[SCENE_MAX_GYROS][FRAME_DLC];
    struct frame_raw raw[SCENE_MAX_GYROS];
    size_t n = 0;
    (void)state;

    parse(HDR "[gyro A]\nformat = j1939\nj1939_axis = roll\nj1939_sa = 0x10\nj1939_priority = 6\n"
              "N = 2 deg/sqrt(s)\n"
              "profile = sine 200 deg/s 1 Hz\n"
              "[gyro B]\nformat = j1939\nj1939_axis = yaw\nj1939_sa = 0x10\nj1939_priority = 6\n"
              "N = 0.05 deg/sqrt(s)\n",
          &sc);
    struct simrun *a = create(&sc, 5), *b = create(&sc, 5);
    unsigned clamped = 0;
    for (uint64_t k = 0; k < sc.samples; k++) {
        memset(fr, 0xFF, sizeof fr); /* every field of a frame is written, none left over */
        assert_int_equal(simrun_step_frames(a, fr, &n, NULL), 0);
        assert_int_equal(simrun_step(b, out, raw), 0);
        assert_int_equal(n, 1);
        assert_true(fr[0].extended);
        assert_false(fr[0].fd);
        assert_int_equal(fr[0].id, j1939_id(6, J1939_PGN_ARI, 0x10));
        struct j1939_ari got;
        assert_int_equal(j1939_ari_decode(fr[0].data, fr[0].len, &got), 0);
        assert_false(got.has[J1939_PITCH]);
        for (int ax = J1939_ROLL; ax <= J1939_YAW; ax++) {
            const struct frame_raw *f = &raw[ax - J1939_ROLL];
            double dps = frame_gyro_counts(f->gyro_out) * sc.gyro[ax - J1939_ROLL].lsb_dps;
            uint16_t w = (uint16_t)(fr[0].data[2 * ax] | fr[0].data[2 * ax + 1] << 8);
            assert_int_equal(w, j1939_rate_raw(dps));
            assert_int_equal(got.fom[ax], fabs(dps) > 250.0 ? J1939_FOM_ERROR : J1939_FOM_OK);
            clamped += fabs(dps) > 250.0;
        }
        assert_int_equal(fr[0].data[7], 20); /* 10 ms at M = 0 */
    }
    assert_true(clamped > 0); /* the 200 deg/s sine with 20 deg/s noise crosses 250 */
    assert_int_equal(simrun_step_frames(a, fr, &n, NULL), -ENODATA);
    simrun_destroy(a);
    simrun_destroy(b);
}

/*
 * id_format = extended and housekeeping: the raw frame on its 29-bit id (4-byte CRC), the
 * housekeeping frame right after it on reads 0, P, 2P, ... with the sample's counter, the
 * supply bit of a low supply, and ANGL_OUT = floor(S / 256) (+-160, 100 Hz is no power of
 * two: checked within one LSB) of the counts S sent so far.
 */
static void test_simrun_extended_and_housekeeping(void **state)
{
    struct scene sc;
    struct simrun_frame fr[SIMRUN_FRAMES_MAX];
    size_t n = 0;
    int64_t sum[2] = {0, 0};
    unsigned hk[2] = {0, 0};
    (void)state;

    parse(HDR "[gyro X]\nid_format = extended\ncan_id = 0x1F000250\nhousekeeping = 1 Hz\n"
              "range = 160 deg/s\nN = 0.5 deg/sqrt(s)\nprofile = constant 20 deg/s\n"
              "[gyro Y]\nhousekeeping = 25 Hz\nhousekeeping_id = 0x300\nsupply = 4.5 V\n"
              "[gyro Z]\n",
          &sc);
    struct simrun *r = create(&sc, 3);
    for (uint64_t k = 0; k < sc.reads; k++) {
        assert_int_equal(simrun_step_frames(r, fr, &n, NULL), 0);
        size_t j = 0;
        for (size_t i = 0; i < 3; i++) {
            struct frame_raw f;
            uint32_t id = scene_gyro_id(&sc.gyro[i]);
            assert_int_equal(fr[j].id | (fr[j].extended ? FRAME_ID_EXT : 0u), id);
            assert_int_equal(frame_raw_decode(id, fr[j].data, fr[j].len, &f), 0);
            assert_int_equal(f.status, i == 1 ? FRAME_ST_SUPPLY_LOW : 0);
            j++;
            if (i == 2)
                continue;
            sum[i] += frame_gyro_counts(f.gyro_out);
            if (k % (i == 0 ? 100 : 4) != 0)
                continue;
            struct frame_hk h;
            uint32_t hid = scene_gyro_housekeeping_id(&sc.gyro[i]);
            assert_int_equal(hid, i == 0 ? FRAME_ID_EXT | 0x1F000260u : 0x300u);
            assert_int_equal(fr[j].id | (fr[j].extended ? FRAME_ID_EXT : 0u), hid);
            assert_int_equal(frame_hk_decode(hid, fr[j].data, fr[j].len, &h), 0);
            assert_int_equal(h.seq, f.seq);
            assert_int_equal(h.supply_out & 0x0FFF, i == 1 ? 2457 : 2730); /* 4.5, 5.0 V */
            if (i == 0) { /* S x 0.03663 x 0.01 / 0.03663 = S / 100, floored, mod 2^14 */
                double want = floor((double)sum[0] / 100.0);
                assert_true(fabs((h.angl_out & 0x3FFF) - fmod(want, 16384.0)) <= 1.0);
            }
            hk[i]++;
            j++;
        }
        assert_int_equal(n, j);
    }
    assert_int_equal(hk[0], 50);   /* 50 s at 1 Hz */
    assert_int_equal(hk[1], 1250); /* 50 s at 25 Hz */
    simrun_destroy(r);
}

/*
 * fd-batch: gyro B's CAN FD frames carry exactly the samples a raw twin (same seed and
 * index, so the same noise) sends, batch 5 of them per frame (the last 5000 % 5 = 0; with
 * batch 7 the last frame holds 5000 % 7 = 2).
 */
static void test_simrun_fd_batch(void **state)
{
    static const unsigned batch[] = {5, 7};
    (void)state;

    for (size_t c = 0; c < 2; c++) {
        struct scene fd, raw;
        char text[512];
        struct simrun_frame fr[SIMRUN_FRAMES_MAX], rf[SIMRUN_FRAMES_MAX];
        struct frame_batch b;
        size_t n = 0, m = 0;
        unsigned got = 0, frames = 0;
        snprintf(text, sizeof text,
                 HDR "[gyro A]\nN = 0.1 deg/sqrt(s)\n[gyro B]\nformat = fd-batch\nbatch = %u\n"
                     "can_id = 0x280\nN = 20 deg/sqrt(s)\nprofile = sine 300 deg/s 1 Hz\n",
                 batch[c]);
        parse(text, &fd);
        parse(HDR "[gyro A]\nN = 0.1 deg/sqrt(s)\n[gyro B]\ncan_id = 0x280\n"
                  "N = 20 deg/sqrt(s)\nprofile = sine 300 deg/s 1 Hz\n",
              &raw);
        struct simrun *a = create(&fd, 8), *r = create(&raw, 8);
        uint16_t words[FRAME_BATCH_MAX];
        uint32_t over = 0;
        unsigned have = 0;
        for (uint64_t k = 0; k < fd.reads; k++) {
            struct frame_raw f;
            assert_int_equal(simrun_step_frames(a, fr, &n, NULL), 0);
            assert_int_equal(simrun_step_frames(r, rf, &m, NULL), 0);
            assert_int_equal(frame_raw_decode(0x280, rf[1].data, 8, &f), 0);
            over |= (f.status & FRAME_ST_OVER_RANGE) ? 1u << have : 0u;
            words[have++] = f.gyro_out;
            assert_int_equal(fr[0].id, 0x250); /* A's raw frame first */
            if (n == 1)
                continue;
            assert_int_equal(n, 2);
            assert_true(fr[1].fd);
            assert_int_equal(fr[1].id, 0x280);
            assert_int_equal(frame_batch_decode(0x280, fr[1].data, fr[1].len, &b), 0);
            assert_int_equal(b.count, have);
            assert_int_equal(b.seq, (uint8_t)(k + 1 - have));
            assert_memory_equal(b.gyro_out, words, have * sizeof words[0]);
            assert_int_equal(b.over_mask, over);
            got += have;
            frames++;
            have = 0;
            over = 0;
        }
        assert_int_equal(got, 5000);
        assert_int_equal(frames, (5000 + batch[c] - 1) / batch[c]);
        assert_int_equal(b.count, c == 0 ? 5 : 2);
        simrun_destroy(a);
        simrun_destroy(r);
    }
}

/* An alarm is EA for a reason other than over-range: the ARI FOM says degraded (1) while
 * the turntable's 5 deg/s exceeds alarm1 = 2 deg/s, ok (0) without the alarm. */
static void test_simrun_alarm_fom(void **state)
{
    (void)state;
    for (int with = 0; with < 2; with++) {
        struct scene sc;
        char text[512];
        struct simrun_frame fr[SIMRUN_FRAMES_MAX];
        size_t n = 0;
        snprintf(text, sizeof text,
                 "[scene]\nrate = 100 Hz\nduration = 1 s\n[gyro Y]\nformat = j1939\n"
                 "j1939_axis = yaw\nprofile = constant 5 deg/s\n%s",
                 with ? "alarm1 = 2 deg/s\n" : "");
        parse(text, &sc);
        struct simrun *r = create(&sc, 1);
        for (int k = 0; k < 100; k++) {
            struct j1939_ari a;
            assert_int_equal(simrun_step_frames(r, fr, &n, NULL), 0);
            assert_int_equal(n, 1);
            assert_int_equal(j1939_ari_decode(fr[0].data, fr[0].len, &a), 0);
            assert_int_equal(a.fom[J1939_YAW], with ? J1939_FOM_DEGRADED : J1939_FOM_OK);
        }
        simrun_destroy(r);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_simrun_alarm_fom),
        cmocka_unit_test(test_simrun_same_seed_identical),
        cmocka_unit_test(test_simrun_extended_and_housekeeping),
        cmocka_unit_test(test_simrun_fd_batch),
        cmocka_unit_test(test_simrun_frames_carry_own_id_crc),
        cmocka_unit_test(test_simrun_seq_counts_and_wraps),
        cmocka_unit_test(test_simrun_enodata_after_samples),
        cmocka_unit_test(test_simrun_host_reads),
        cmocka_unit_test(test_simrun_end_frame),
        cmocka_unit_test(test_simrun_bias_only_exact_counts),
        cmocka_unit_test(test_simrun_no_terms_zero_counts),
        cmocka_unit_test(test_simrun_saturation),
        cmocka_unit_test(test_simrun_forecast),
        cmocka_unit_test(test_simrun_gyros_independent),
        cmocka_unit_test(test_simrun_create_rejects),
        cmocka_unit_test(test_simrun_ari_bytes_exact),
        cmocka_unit_test(test_simrun_ari_matches_device),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests_name("simrun", tests, NULL, NULL);
}

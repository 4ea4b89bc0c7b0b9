/*
 * test_scene.c - scene_load() / scene_parse(): the two shipped scenes field by field,
 * defaults, SMPL_PRD timing, unit conversion, the device error keys (temperature ramp,
 * tempco, scale error, asymmetry, nonlinearity, GYRO_SCALE, GYRO_OFF) with their units,
 * and a catalogue of bad scenes that must each fail with -EINVAL and a message naming the
 * origin, the line and the key.
 */
#include "testutil.h"

#include "core/j1939.h"
#include "core/scene.h"
#include "core/frame.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define TOL 1e-12

static void expect_ok(const char *text, struct scene *sc)
{
    char err[SCENE_ERR_MAX] = "";
    int rc = scene_parse(text, "dir/ok.ini", sc, err, sizeof err);

    if (rc != 0) {
        print_error("scene_parse: rc %d: %s\n", rc, err);
        fail();
    }
}

static void check_gyro(const struct scene_gyro *g, const char *name, uint32_t can_id, double n,
                       double k)
{
    assert_string_equal(g->name, name);
    assert_int_equal(g->can_id, can_id);
    assert_int_equal(g->range_code, FRAME_RANGE_320);
    assert_rel(g->lsb_dps, 0.07326, 1e-4);
    assert_int_equal(g->sat_counts, 4368);
    assert_int_equal(g->filter_m, 0);
    assert_rel(g->temp_c, 25.0, TOL);
    assert_int_equal(g->terms, TERM_BIT(TERM_N) | TERM_BIT(TERM_K));
    assert_rel(g->coef[TERM_N], n, TOL);
    assert_rel(g->coef[TERM_K], k, TOL);
    assert_true(g->coef[TERM_B] == 0.0 && g->coef[TERM_R] == 0.0 && g->coef[TERM_Q] == 0.0);
    assert_true(g->line > 0);
}

/* No device error key written: every one at its neutral default. */
static void check_no_device_errors(const struct scene_gyro *g)
{
    assert_true(g->temp_slope_c_per_s == 0.0);
    assert_true(g->tempco_dps_per_c == 0.0);
    assert_true(g->scale_error == 0.0);
    assert_true(g->asymmetry == 0.0);
    assert_true(g->nonlinearity == 0.0);
    assert_int_equal(g->gyro_scale, 0x0800);
    assert_int_equal(g->gyro_off, 0);
}

static void test_scene_quick_ini_fields(void **state)
{
    struct scene sc;
    char err[SCENE_ERR_MAX];

    (void)state;
    assert_int_equal(scene_load("config/quick.ini", &sc, err, sizeof err), 0);
    assert_string_equal(err, "");
    assert_string_equal(sc.name, "quick");
    assert_rel(sc.rate_hz, 256.0, TOL);
    assert_rel(sc.tau0_s, 1.0 / 256.0, TOL);
    assert_int_equal(sc.smpl_prd, 0);
    assert_rel(sc.duration_s, 120.0, TOL);
    assert_int_equal(sc.samples, 30720);
    assert_int_equal(sc.seed, 1);
    assert_int_equal(sc.end_id, FRAME_DEFAULT_END_ID);
    assert_int_equal(sc.ngyros, 2);
    check_gyro(&sc.gyro[0], "X", 0x250, 0.05, 0.1);
    assert_false(sc.gyro[0].has_bias);
    assert_true(sc.gyro[0].bias_dps == 0.0);
    check_gyro(&sc.gyro[1], "Y", 0x251, 0.04, 0.08);
    check_no_device_errors(&sc.gyro[0]);
    check_no_device_errors(&sc.gyro[1]);
    assert_true(sc.gyro[1].has_bias);
    assert_rel(sc.gyro[1].bias_dps, -0.02, TOL);
    assert_true(sc.gyro[0].line < sc.gyro[1].line);
}

struct want_gyro {
    const char *name;
    uint32_t can_id;
    double bias;
    double coef[TERM_COUNT]; /* squares, as in the paper's Table 1: N, K, B, R, Q */
};

static void test_scene_seed_imu_ini_fields(void **state)
{
    static const struct want_gyro want[] = {
        {"X", 0x250, 0.0104009, {2.662e-3, 1.176e-5, 2.074e-4, 1.336e-8, 3.65e-5}},
        {"Y", 0x251, -0.000995936, {2.115e-3, 1.754e-5, 1.06e-6, 2.352e-8, 3.116e-5}},
        {"Z", 0x252, 0.00746764, {1.59e-3, 6.607e-5, 5.135e-4, 5.839e-8, 1.962e-5}},
    };
    struct scene sc;
    char err[SCENE_ERR_MAX];

    (void)state;
    assert_int_equal(scene_load("config/seed-imu.ini", &sc, err, sizeof err), 0);
    assert_string_equal(sc.name, "seed-imu");
    assert_rel(sc.rate_hz, 50.0, TOL);
    assert_rel(sc.tau0_s, 0.02, TOL);
    assert_rel(sc.duration_s, 1500.0, TOL);
    assert_int_equal(sc.samples, 75000);
    assert_int_equal(sc.seed, 1);
    assert_int_equal(sc.end_id, 0x24F);
    assert_int_equal(sc.ngyros, 3);
    for (size_t i = 0; i < 3; i++) {
        const struct scene_gyro *g = &sc.gyro[i];
        assert_string_equal(g->name, want[i].name);
        assert_int_equal(g->can_id, want[i].can_id);
        assert_int_equal(g->range_code, FRAME_RANGE_320);
        assert_int_equal(g->filter_m, 0);
        assert_int_equal(g->sat_counts, 4368);
        assert_rel(g->temp_c, 25.0, TOL);
        assert_true(g->has_bias);
        assert_rel(g->bias_dps, want[i].bias, TOL);
        assert_int_equal(g->terms, TERM_IEEE);
        for (int t = 0; t < TERM_COUNT; t++) /* 6 significant digits of the root */
            assert_rel(g->coef[t] * g->coef[t], want[i].coef[t], 1e-5);
    }
}

static void test_scene_defaults(void **state)
{
    struct scene sc;

    (void)state;
    expect_ok("[scene]\nrate = 100 Hz\nduration = 1 s\n"
              "[gyro A]\nN = 0.05 deg/sqrt(s)\n[gyro B]\n[gyro C]\nK = 1e-3 deg/s/sqrt(s)\n",
              &sc);
    assert_string_equal(sc.name, "ok"); /* base name of "dir/ok.ini" */
    assert_int_equal(sc.seed, 1);
    assert_int_equal(sc.end_id, 0x24F);
    assert_int_equal(sc.samples, 100);
    assert_int_equal(sc.ngyros, 3);
    for (size_t i = 0; i < 3; i++) {
        assert_int_equal(sc.gyro[i].can_id, 0x250 + i);
        assert_int_equal(sc.gyro[i].range_code, FRAME_RANGE_320);
        assert_int_equal(sc.gyro[i].sat_counts, 4368);
        assert_int_equal(sc.gyro[i].filter_m, 0);
        assert_rel(sc.gyro[i].temp_c, 25.0, TOL);
        assert_false(sc.gyro[i].has_bias);
        assert_string_equal(sc.gyro[i].profile, ""); /* zero rate */
        assert_int_equal(sc.gyro[i].profile_line, 0);
        assert_int_equal(sc.gyro[i].b_generator, SCENE_B_GM);
        check_no_device_errors(&sc.gyro[i]);
    }
    assert_rel(sc.bitrate_bps, 500e3, TOL);
    assert_int_equal(sc.gyro[1].terms, 0); /* an empty section is a gyro without terms */
    assert_int_equal(sc.gyro[0].line, 4);
    assert_int_equal(sc.gyro[1].line, 6);
    assert_int_equal(sc.gyro[2].line, 7);
}

static void test_scene_all_keys_and_units(void **state)
{
    struct scene sc;
    const struct scene_gyro *g = &sc.gyro[0];

    (void)state;
    expect_ok(
        "[scene]\nname = bench_1\nrate = 0.5 kHz\nduration = 2 min\nseed = 18446744073709551615\n"
        "end_id = 0x100\n"
        "[gyro pitch]\ncan_id = 0x7FF\nrange = 80 deg/s\nsaturation = 0x1FFF LSB\nfilter = 7\n"
        "temperature = -40 degC\nbias = 0 deg/s\nN = 3 deg/sqrt(h)\nK = 1 deg/h/sqrt(h)\n"
        "B = 36 deg/h\nR = 1296 deg/h^2\nQ = 36 arcsec\n",
        &sc);
    assert_string_equal(sc.name, "bench_1");
    assert_rel(sc.rate_hz, 500.0, TOL);
    assert_int_equal(sc.samples, 60000);
    assert_true(sc.seed == UINT64_MAX);
    assert_int_equal(sc.end_id, 0x100);
    assert_string_equal(g->name, "pitch");
    assert_int_equal(g->can_id, 0x7FF);
    assert_int_equal(g->range_code, FRAME_RANGE_80);
    assert_rel(g->lsb_dps, 0.01832, 1e-3);
    assert_int_equal(g->sat_counts, 8191);
    assert_int_equal(g->filter_m, 7);
    assert_rel(g->temp_c, -40.0, TOL);
    assert_true(g->has_bias);
    assert_true(g->bias_dps == 0.0);
    assert_int_equal(g->terms, TERM_IEEE);
    assert_rel(g->coef[TERM_N], 0.05, TOL);
    assert_rel(g->coef[TERM_K], 1.0 / 216000.0, TOL);
    assert_rel(g->coef[TERM_B], 0.01, TOL);
    assert_rel(g->coef[TERM_R], 1e-4, TOL);
    assert_rel(g->coef[TERM_Q], 0.01, TOL);
}

static void test_scene_smpl_prd_timing(void **state)
{
    static const struct {
        const char *value;
        double tau0;
    } c[] = {
        {"0x01", 2 * 1.953e-3},  {"0", 1.953e-3},          {"0x81", 2 * 60.54e-3},
        {"127", 128 * 1.953e-3}, {"0xFF", 128 * 60.54e-3},
    };
    (void)state;
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        char text[256];
        struct scene sc;
        snprintf(text, sizeof text, "[scene]\nsmpl_prd = %s\nduration = 20 min\n[gyro X]\n",
                 c[i].value);
        expect_ok(text, &sc);
        assert_rel(sc.tau0_s, c[i].tau0, TOL);
        assert_rel(sc.rate_hz, 1.0 / c[i].tau0, TOL);
        assert_int_equal(sc.smpl_prd, strtoul(c[i].value, NULL, 0));
        assert_int_equal(sc.samples, (uint64_t)floor(1200.0 / c[i].tau0 + 0.5));
    }
}

#define HDR_FOR_BITRATE "[scene]\nrate = 256 Hz\nduration = 1 s\n" /* lines 1-3 */

/* bitrate with its units; profile stored verbatim and trimmed; b_generator per gyro. */
static void test_scene_bitrate_profile_b_generator(void **state)
{
    static const struct {
        const char *value;
        double bps;
    } rates[] = {
        {"500 kbit/s", 500e3},   {"1 Mbit/s", 1e6},      {"10 kbit/s", 10e3},
        {"125000 bit/s", 125e3}, {"0.25 Mbit/s", 250e3}, {"83.333 kbit/s", 83333.0},
    };
    char text[512];
    struct scene sc;

    (void)state;
    for (size_t i = 0; i < sizeof rates / sizeof rates[0]; i++) {
        snprintf(text, sizeof text, HDR_FOR_BITRATE "bitrate = %s\n[gyro X]\n", rates[i].value);
        expect_ok(text, &sc);
        assert_rel(sc.bitrate_bps, rates[i].bps, TOL);
    }
    expect_ok(HDR_FOR_BITRATE "[gyro X]\nprofile =   sine 5 deg/s 1 Hz phase 90 deg  \n"
                              "b_generator = kasdin\nB = 0.01 deg/s\n"
                              "[gyro Y]\nb_generator = gm\nprofile = file \"a b/tt.csv\"\n"
                              "[gyro Z]\nprofile =\n",
              &sc);
    assert_string_equal(sc.gyro[0].profile, "sine 5 deg/s 1 Hz phase 90 deg");
    assert_int_equal(sc.gyro[0].profile_line, 5);
    assert_int_equal(sc.gyro[0].b_generator, SCENE_B_KASDIN);
    assert_string_equal(sc.gyro[1].profile, "file \"a b/tt.csv\"");
    assert_int_equal(sc.gyro[1].b_generator, SCENE_B_GM);
    assert_string_equal(sc.gyro[2].profile, ""); /* explicitly empty: zero rate */
    assert_int_equal(sc.gyro[2].b_generator, SCENE_B_GM);
    /* an inline comment ends the profile as any value; 127 characters are fine */
    expect_ok(HDR_FOR_BITRATE "[gyro X]\nprofile = constant 10 deg/s ; turntable\n", &sc);
    assert_string_equal(sc.gyro[0].profile, "constant 10 deg/s");
    snprintf(text, sizeof text, HDR_FOR_BITRATE "[gyro X]\nprofile = %0127d\n", 0);
    expect_ok(text, &sc);
    assert_int_equal(strlen(sc.gyro[0].profile), SCENE_PROFILE_MAX - 1);
}

/* The device error keys with each accepted unit, and the temperature ramp's end check. */
static void test_scene_device_error_keys(void **state)
{
    static const struct {
        const char *key, *value;
        double want; /* canonical: degC/s, deg/s/degC, fraction */
    } q[] = {
        {"temperature_slope", "0.5 degC/min", 0.5 / 60.0},
        {"temperature_slope", "30 degC/h", 30.0 / 3600.0},
        {"temperature_slope", "-0.01 degC/s", -0.01},
        {"temperature_slope",
         "0.5 \xc2\xb0"
         "C / min",
         0.5 / 60.0},
        {"temperature_slope", "0 degC/s", 0.0},
        {"tempco", "0.01 deg/s/degC", 0.01},
        {"tempco", "-0.01 dps/degC", -0.01},
        {"tempco", "36 deg/h/degC", 0.01},
        {"tempco",
         "0.01 \xc2\xb0/s/\xc2\xb0"
         "C",
         0.01},
        {"tempco", "0.999 deg/s/degC", 0.999},
        {"scale_error", "0.5 %", 0.005},
        {"scale_error", "-1%", -0.01},
        {"scale_error", "5000 ppm", 0.005},
        {"scale_error", "49.9 %", 0.499},
        {"asymmetry", "0.2 %", 0.002},
        {"asymmetry", "-200 ppm", -2e-4},
        {"nonlinearity", "0.1 %FS", 0.001},
        {"nonlinearity", "10 % FS", 0.1},
        {"nonlinearity", "0 %FS", 0.0},
    };
    static const struct {
        const char *key, *value;
        int want;
    } n[] = {
        {"gyro_scale", "0x0800", 0x0800}, {"gyro_scale", "4095", 4095},
        {"gyro_scale", "0", 0},           {"gyro_scale", "0x0FFF", 0x0FFF},
        {"gyro_off", "12 LSB", 12},       {"gyro_off", "-2048 LSB", -2048},
        {"gyro_off", "2047 LSB", 2047},   {"gyro_off", "0 LSB", 0},
    };
    char text[512];
    struct scene sc;
    const struct scene_gyro *g = &sc.gyro[0];

    (void)state;
    for (size_t i = 0; i < sizeof q / sizeof q[0]; i++) {
        double got;

        snprintf(text, sizeof text, "%s[gyro X]\n%s = %s\n", HDR_FOR_BITRATE, q[i].key, q[i].value);
        expect_ok(text, &sc);
        got = strcmp(q[i].key, "temperature_slope") == 0 ? g->temp_slope_c_per_s
              : strcmp(q[i].key, "tempco") == 0          ? g->tempco_dps_per_c
              : strcmp(q[i].key, "scale_error") == 0     ? g->scale_error
              : strcmp(q[i].key, "asymmetry") == 0       ? g->asymmetry
                                                         : g->nonlinearity;
        assert_rel(got, q[i].want, TOL);
    }
    for (size_t i = 0; i < sizeof n / sizeof n[0]; i++) {
        snprintf(text, sizeof text, "%s[gyro X]\n%s = %s\n", HDR_FOR_BITRATE, n[i].key, n[i].value);
        expect_ok(text, &sc);
        if (strcmp(n[i].key, "gyro_scale") == 0) {
            assert_int_equal(g->gyro_scale, n[i].want);
            assert_int_equal(g->gyro_off, 0);
        } else {
            assert_int_equal(g->gyro_off, n[i].want);
            assert_int_equal(g->gyro_scale, 0x0800);
        }
    }
    /* all at once, [scene] last: the ramp check runs after the last line */
    expect_ok("[gyro A]\ntemperature = -40 degC\ntemperature_slope = 1 degC/min\n"
              "tempco = 0.01 deg/s/degC\nscale_error = 0.5 %\nasymmetry = 0.2 %\n"
              "nonlinearity = 0.1 %FS\ngyro_scale = 0x0801\ngyro_off = -12 LSB\n"
              "[gyro B]\n[scene]\nrate = 50 Hz\nduration = 2 h\n",
              &sc);
    assert_rel(g->temp_c, -40.0, TOL);
    assert_rel(g->temp_slope_c_per_s, 1.0 / 60.0, TOL);
    assert_rel(g->tempco_dps_per_c, 0.01, TOL);
    assert_rel(g->scale_error, 0.005, TOL);
    assert_rel(g->asymmetry, 0.002, TOL);
    assert_rel(g->nonlinearity, 0.001, TOL);
    assert_int_equal(g->gyro_scale, 0x0801);
    assert_int_equal(g->gyro_off, -12);
    check_no_device_errors(&sc.gyro[1]);
    /* the ramp may end exactly at the TEMP_OUT limit: 25 + 297.4 degC at the last sample,
       t = (samples - 1) tau0 = 99 s */
    expect_ok("[scene]\nrate = 1 Hz\nduration = 100 s\n[gyro X]\n"
              "temperature_slope = 3.004 degC/s\n",
              &sc);
    assert_rel(g->temp_slope_c_per_s, 3.004, TOL);
}

/* Comments, blank lines, indentation, CRLF, "key: value" and a UTF-8 BOM are plain INI. */
static void test_scene_ini_syntax_variants(void **state)
{
    struct scene sc;

    (void)state;
    expect_ok("\xef\xbb\xbf; comment\n# another\n\n[scene]   ; trailing comment\r\n"
              "    rate = 256 Hz\r\n\tduration: 60 s\n[ gyro   X ]\n  N = 0.05 deg/sqrt(s) ; ok\n"
              "  K = 0.01 \xc2\xb0/s/\xe2\x88\x9as\n",
              &sc);
    assert_rel(sc.rate_hz, 256.0, TOL);
    assert_rel(sc.duration_s, 60.0, TOL);
    assert_string_equal(sc.gyro[0].name, "X");
    assert_rel(sc.gyro[0].coef[TERM_N], 0.05, TOL);
    assert_rel(sc.gyro[0].coef[TERM_K], 0.01, TOL);
}

/* ---- the bad-scene catalogue ------------------------------------------------------- */

#define HDR "[scene]\nrate = 256 Hz\nduration = 120 s\n" /* lines 1-3 */
#define GX  "[gyro X]\nN = 0.05 deg/sqrt(s)\n"           /* lines 4-5 after HDR */

struct bad {
    const char *text;
    int line;         /* 0: the message has no line */
    const char *word; /* the key (or section) the message must name */
};

static const struct bad bad_scenes[] = {
    {HDR GX "foo = 1\n", 6, "foo"},                      /* unknown key */
    {HDR GX "n = 1 deg/sqrt(s)\n", 6, "'n'"},            /* keys are case-sensitive */
    {HDR GX "[imu Z]\nN = 1 deg/sqrt(s)\n", 6, "imu Z"}, /* unknown section */
    {HDR "[gyro X]\nN = -0.05 deg/sqrt(s)\n", 5, "N"},   /* negative N */
    {HDR "[gyro X]\nN = 0 deg/sqrt(s)\n", 5, "N"},       /* N = 0 */
    {HDR "[gyro X]\nN = nan deg/sqrt(s)\n", 5, "N"},     /* NaN */
    {HDR GX "K = inf deg/s/sqrt(s)\n", 6, "K"},          /* infinity */
    {HDR GX "K = 1e999 deg/s/sqrt(s)\n", 6, "K"},        /* overflow */
    {HDR "[gyro X]\nN = 0.05\n", 5, "N"},                /* unit missing */
    {HDR "[gyro X]\nN = 0.05 deg/s\n", 5, "N"},          /* wrong unit kind */
    {HDR GX "B = 0.01 deg/sqrt(s)\n", 6, "B"},           /* wrong unit kind */
    {HDR GX "Q = 0.006\n", 6, "Q"},                      /* unit missing */
    {HDR GX "R = -1e-4 deg/s^2\n", 6, "R"},              /* negative R */
    {HDR "[gyro X]\nN = 1e300 deg/sqrt(s)\n", 5, "sane limit 100 deg/sqrt(s)"}, /* absurd N */
    {HDR GX "K = 101 deg/s/sqrt(s)\n", 6, "sane limit 100"},                    /* K above 100 */
    {HDR GX "B = 321 deg/s\n", 6, "sane limit 320"}, /* B above the range */
    {HDR GX "R = 101 deg/s^2\n", 6, "sane limit 100"},
    {HDR GX "Q = 101 deg\n", 6, "sane limit 100"},
    {HDR GX "G = 400 deg/s 20 s\n", 6, "sane limits 320"},
    {HDR "[gyro X]\nN = 0.05 \xff\xfe\n", 5,
     "'0.05 \\xff\\xfe'"},     /* raw bytes escaped in the message */
    {HDR GX "N = \n", 6, "N"}, /* empty value */
    {"[scene]\nrate = 0 Hz\nduration = 120 s\n" GX, 2, "rate"},          /* rate 0 */
    {"[scene]\nrate = 10 kHz\nduration = 120 s\n" GX, 2, "rate"},        /* rate > 8192 Hz */
    {"[scene]\nrate = 256 s\nduration = 120 s\n" GX, 2, "rate"},         /* wrong unit kind */
    {HDR "smpl_prd = 0x01\n" GX, 4, "smpl_prd"},                         /* rate and smpl_prd */
    {"[scene]\nsmpl_prd = 0x100\nduration = 1 h\n" GX, 2, "smpl_prd"},   /* > 0xFF */
    {"[scene]\nsmpl_prd = -1\nduration = 1 h\n" GX, 2, "smpl_prd"},      /* negative */
    {"[scene]\nduration = 120 s\n" GX, 1, "rate or smpl_prd"},           /* neither */
    {"[scene]\nrate = 256 Hz\n" GX, 1, "duration"},                      /* no duration */
    {"[scene]\nrate = 256 Hz\nduration = 876600 h\n" GX, 3, "duration"}, /* 100 years */
    {"[scene]\nrate = 256 Hz\nduration = 50 ms\n" GX, 3, "duration"},    /* < 16 samples */
    {"[scene]\nrate = 256 Hz\nduration = -5 s\n" GX, 3, "duration"},     /* negative */
    {HDR "seed = -1\n" GX, 4, "seed"},                                   /* negative seed */
    {HDR "seed = 99999999999999999999\n" GX, 4, "seed"},                 /* > UINT64_MAX */
    {HDR "name = my scene\n" GX, 4, "name"},                             /* blank in a name */
    {HDR "end_id = 0x800\n" GX, 4, "end_id"},                            /* not 11-bit */
    {HDR GX "N = 0.04 deg/sqrt(s)\n", 6, "N"},                           /* duplicated key */
    {HDR "rate = 128 Hz\n" GX, 4, "rate"},                               /* duplicated key */
    {HDR GX "[gyro X]\nK = 1e-3 deg/s/sqrt(s)\n", 6, "gyro X"},          /* duplicated section */
    {HDR GX "[scene]\nseed = 2\n", 6, "scene"},                          /* duplicated [scene] */
    {HDR GX "[gyro Y]\ncan_id = 0x250\n", 7, "can_id"},                  /* duplicated can_id */
    {HDR "[gyro X]\ncan_id = 0x800\n", 5, "can_id"},                     /* not 11-bit */
    {HDR "[gyro X]\ncan_id = 0x25G\n", 5, "can_id"},                     /* not a number */
    {HDR "[gyro X]\ncan_id = 010x\n", 5, "can_id"},                      /* trailing garbage */
    {HDR GX "can_id = 0x24F\n", 6, "can_id"},                            /* == end_id */
    {HDR "end_id = 0x250\n" GX, 5, "can_id"},                            /* default id == end_id */
    {HDR, 0, "[gyro NAME]"},                                             /* no gyro */
    {HDR GX "range = 100 deg/s\n", 6, "range"},                          /* not 80/160/320 */
    {HDR GX "range = 320 deg\n", 6, "range"},                            /* wrong unit kind */
    {HDR GX "filter = 8\n", 6, "filter"},                                /* > 7 */
    {HDR GX "filter = 1.5\n", 6, "filter"},                              /* not an integer */
    {HDR GX "saturation = 9000 LSB\n", 6, "saturation"},                 /* > 8191 */
    {HDR GX "saturation = 0 LSB\n", 6, "saturation"},                    /* < 1 */
    {HDR GX "saturation = 100.5 LSB\n", 6, "saturation"},                /* not an integer */
    {HDR GX "saturation = 4000\n", 6, "saturation"},                     /* unit missing */
    {HDR GX "temperature = 1000 degC\n", 6, "temperature"},              /* beyond TEMP_OUT */
    {HDR GX "bias = nan deg/s\n", 6, "bias"},                            /* NaN bias */
    {HDR GX "bias = 0.01 deg\n", 6, "bias"},                             /* wrong unit kind */
    {"", 0, "[scene]"},                                                  /* empty file */
    {"; only a comment\n\n", 0, "[scene]"},                              /* nothing but comments */
    {"[scene]\nrate 256 Hz\nduration = 120 s\n" GX, 2, "rate 256 Hz"},   /* a line without '=' */
    {"rate = 256 Hz\n" HDR GX, 1, "rate"},                               /* key before a section */
    {HDR "[gyro X!]\n", 4, "gyro X!"},                                   /* bad gyro name */
    {HDR "[gyro]\n", 4, "gyro"},                                         /* no gyro name */
    {HDR "[gyro X\nN = 1 deg/sqrt(s)\n", 4, "gyro X"},                   /* no ']' */
    {HDR "[gyro X] junk\n", 4, "junk"},                                  /* text after ']' */
    {HDR "bitrate = 9 kbit/s\n" GX, 4, "bitrate"},                       /* < 10 kbit/s */
    {HDR "bitrate = 2 Mbit/s\n" GX, 4, "bitrate"},                       /* > 1 Mbit/s (FD) */
    {HDR "bitrate = 500\n" GX, 4, "bitrate"},                            /* unit missing */
    {HDR "bitrate = 500 kHz\n" GX, 4, "bitrate"},                        /* wrong unit kind */
    {HDR "bitrate = nan bit/s\n" GX, 4, "bitrate"},                      /* NaN */
    {HDR "bitrate = 250 kbit/s\nbitrate = 500 kbit/s\n" GX, 5, "bitrate"}, /* duplicated */
    {HDR "[gyro X]\nbitrate = 500 kbit/s\n", 5, "bitrate"},                /* not a gyro key */
    {HDR GX "b_generator = kasdin2\n", 6, "b_generator"},                  /* unknown generator */
    {HDR GX "b_generator = GM\n", 6, "b_generator"},                       /* case-sensitive */
    {HDR GX "b_generator =\n", 6, "b_generator"},                          /* empty */
    {HDR GX "b_generator = gm\nb_generator = gm\n", 7, "b_generator"},     /* duplicated */
    {HDR GX "profile = zero\nprofile = zero\n", 7, "profile"},             /* duplicated */
    {HDR "profile = zero\n" GX, 4, "profile"},                             /* not a scene key */
    /* device error keys */
    {HDR GX "temperature_slope = 0.5 degC\n", 6, "temperature_slope"},     /* wrong unit */
    {HDR GX "temperature_slope = 0.5\n", 6, "temperature_slope"},          /* unit missing */
    {HDR GX "temperature_slope = nan degC/s\n", 6, "temperature_slope"},   /* NaN */
    {HDR GX "temperature_slope = 1e999 degC/s\n", 6, "temperature_slope"}, /* overflow */
    {HDR GX "temperature_slope = 3 degC/s\n", 6, "temperature_slope"},     /* > TEMP_OUT at end */
    {HDR GX "temperature = 322 degC\ntemperature_slope = 1 degC/min\n", 7,
     "temperature_slope"},                                              /* 322 + 2 degC in 2 min */
    {HDR GX "temperature_slope = -3 degC/s\n", 6, "temperature_slope"}, /* < TEMP_OUT at end */
    {HDR GX "temperature_slope = 1 K/s\n", 6, "temperature_slope"},     /* unknown unit */
    {HDR GX "tempco = 1 deg/s/degC\n", 6, "tempco"},                    /* |c| >= 1 */
    {HDR GX "tempco = -3600 deg/h/degC\n", 6, "tempco"},                /* |c| >= 1 */
    {HDR GX "tempco = 0.01 deg/s\n", 6, "tempco"},                      /* wrong unit */
    {HDR GX "tempco = inf deg/s/degC\n", 6, "tempco"},                  /* infinity */
    {HDR GX "tempco = 0.01\n", 6, "tempco"},                            /* unit missing */
    {HDR GX "scale_error = 50 %\n", 6, "scale_error"},                  /* |e| >= 50 % */
    {HDR GX "scale_error = -50 %\n", 6, "scale_error"},                 /* |e| >= 50 % */
    {HDR GX "scale_error = 1e6 ppm\n", 6, "scale_error"},               /* 100 % */
    {HDR GX "scale_error = 0.5\n", 6, "scale_error"},                   /* unit missing */
    {HDR GX "scale_error = 0.5 %FS\n", 6, "scale_error"},               /* wrong unit */
    {HDR GX "scale_error = nan %\n", 6, "scale_error"},                 /* NaN */
    {HDR GX "asymmetry = 60 %\n", 6, "asymmetry"},                      /* |a| >= 50 % */
    {HDR GX "asymmetry = 0.2 %FS\n", 6, "asymmetry"},                   /* wrong unit */
    {HDR GX "nonlinearity = -0.1 %FS\n", 6, "nonlinearity"},            /* negative */
    {HDR GX "nonlinearity = 11 %FS\n", 6, "nonlinearity"},              /* > 10 %FS */
    {HDR GX "nonlinearity = 0.1 %\n", 6, "nonlinearity"},               /* %FS required */
    {HDR GX "nonlinearity = inf %FS\n", 6, "nonlinearity"},             /* infinity */
    {HDR GX "gyro_scale = 0x1000\n", 6, "gyro_scale"},                  /* 13 bits */
    {HDR GX "gyro_scale = 4096\n", 6, "gyro_scale"},                    /* > 4095 */
    {HDR GX "gyro_scale = -1\n", 6, "gyro_scale"},                      /* negative */
    {HDR GX "gyro_scale = 1.5\n", 6, "gyro_scale"},                     /* not an integer */
    {HDR GX "gyro_scale = 2048 LSB\n", 6, "gyro_scale"},                /* a register, no unit */
    {HDR GX "gyro_off = 2048 LSB\n", 6, "gyro_off"},                    /* > 2047 */
    {HDR GX "gyro_off = -2049 LSB\n", 6, "gyro_off"},                   /* < -2048 */
    {HDR GX "gyro_off = 1.5 LSB\n", 6, "gyro_off"},                     /* not an integer */
    {HDR GX "gyro_off = 12\n", 6, "gyro_off"},                          /* unit missing */
    {HDR GX "gyro_off = 12 deg/s\n", 6, "gyro_off"},                    /* wrong unit */
    {HDR GX "gyro_off = nan LSB\n", 6, "gyro_off"},                     /* NaN */
    {HDR GX "gyro_off = 1 LSB\ngyro_off = 2 LSB\n", 7, "gyro_off"},     /* duplicated */
    {HDR "scale_error = 1 %\n" GX, 4, "scale_error"},                   /* not a scene key */
    /* G and V: two quantities */
    {HDR GX "G = 0.005 deg/s\n", 6, "G"},                            /* no Tc */
    {HDR GX "G = 0.005 deg/s 20\n", 6, "G"},                         /* Tc without unit */
    {HDR GX "G = 0.005 deg/s 20 Hz\n", 6, "G"},                      /* Tc not a time */
    {HDR GX "G = 0.005 deg 20 s\n", 6, "G"},                         /* sigma not a rate */
    {HDR GX "G = 0 deg/s 20 s\n", 6, "G"},                           /* sigma 0 */
    {HDR GX "G = 0.005 deg/s -20 s\n", 6, "G"},                      /* Tc < 0 */
    {HDR GX "G = 0.005 deg/s 20 s\nG = 0.005 deg/s 20 s\n", 7, "G"}, /* duplicated */
    {HDR GX "V = 0.2 deg/s\n", 6, "V"},                              /* no frequency */
    {HDR GX "V = 0.2 deg/s 12.5 s\n", 6, "V"},                       /* not a frequency */
    {HDR GX "V = 0.2 deg/s nan Hz\n", 6, "V"},                       /* NaN */
    {HDR GX "V = 0.2 deg/s 0 Hz\n", 6, "V"},                         /* f = 0 */
    {HDR GX "V = 0.2 deg/s 128 Hz\n", 6, "Nyquist"},                 /* f = rate/2 */
    {HDR GX "V = 0.2 deg/s 300 Hz\n", 6, "V: 300 Hz"},               /* above: aliases */
    {HDR "[gyro X]\nV = 0.2 deg/s 1 kHz\n[gyro Y]\n", 5, "Nyquist"}, /* checked at the end */
    /* output format keys */
    {HDR GX "format = J1939\n", 6, "format"},                           /* case-sensitive */
    {HDR GX "format = fd\n", 6, "format"},                              /* unknown format */
    {HDR GX "format = j1939\n", 6, "j1939_axis"},                       /* axis required */
    {HDR GX "format = j1939\nj1939_axis = heading\n", 7, "j1939_axis"}, /* unknown axis */
    {HDR GX "format = j1939\nj1939_axis = yaw\nj1939_sa = 0xFE\n", 8, "j1939_sa"}, /* null */
    {HDR GX "format = j1939\nj1939_axis = yaw\nj1939_priority = 8\n", 8, "j1939_priority"},
    {HDR GX "j1939_axis = yaw\n", 6, "format = j1939"},              /* axis of a raw gyro */
    {HDR GX "format = raw\nj1939_sa = 0x81\n", 7, "format = j1939"}, /* SA of a raw gyro */
    {HDR GX "can_id = 0x260\nformat = j1939\nj1939_axis = yaw\n", 6, "can_id"}, /* no can_id */
    {HDR GX "format = j1939\nj1939_axis = yaw\n[gyro Y]\nformat = j1939\nj1939_axis = yaw\n", 10,
     "j1939_axis"}, /* two yaws from SA 0x80 */
    {HDR GX "format = j1939\nj1939_axis = yaw\n[gyro Y]\nformat = j1939\nj1939_axis = roll\n"
            "j1939_priority = 6\n",
     11, "j1939_priority"},                                 /* one ARI, two priorities */
    {HDR GX "can_id = 0x800\n", 6, "id_format = extended"}, /* 11-bit by default */
    {HDR GX "id_format = extended\ncan_id = 0x20000000\n", 7, "can_id"}, /* > 29 bits */
    {HDR GX "id_format = long\n", 6, "id_format"},                       /* unknown word */
    {HDR GX "[gyro Y]\nid_format = extended\ncan_id = 0x250\n"
            "[gyro Z]\nid_format = extended\ncan_id = 0x250\n",
     11, "can_id"}, /* two 29-bit 0x250 */
    {HDR GX "format = j1939\nj1939_axis = yaw\n[gyro Y]\nid_format = extended\n"
            "can_id = 0x0CF02A80\n",
     10, "ARI"}, /* a 29-bit raw id on the ARI's */
    {HDR GX "format = j1939\nj1939_axis = yaw\nid_format = extended\n", 8, "id_format"},
    {HDR GX "format = j1939\nj1939_axis = yaw\nhousekeeping = 1 Hz\n", 8, "housekeeping"},
    {HDR GX "housekeeping_id = 0x300\n", 6, "housekeeping"}, /* id without a rate */
    {HDR GX "housekeeping = 0 Hz\n", 6, "housekeeping"},     /* not > 0 */
    {HDR GX "housekeeping = 1 s\n", 6, "housekeeping"},      /* not a frequency */
    {HDR GX "housekeeping = 300 Hz\n", 6, "read rate"},      /* above read_rate */
    {HDR GX "housekeeping = 1 Hz\n[gyro Y]\ncan_id = 0x260\n", 8,
     "its housekeeping_id"}, /* on X's hk */
    {HDR GX "housekeeping = 1 Hz\nhousekeeping_id = 0x24F\n", 7, "end_id"},
    {HDR GX "housekeeping = 1 Hz\nhousekeeping_id = 0x800\n", 7, "housekeeping_id"},
    {HDR GX "supply = 7.6 V\n", 6, "supply"}, /* beyond 12 bits */
    {HDR GX "supply = -1 V\n", 6, "supply"},
    {HDR GX "supply = 5\n", 6, "supply"}, /* no unit */
    {HDR GX "aux_adc = 2.6 V\n", 6, "aux_adc"},
    {HDR GX "aux_adc = 1 A\n", 6, "aux_adc"},
    {HDR GX "alarm1 = 0 deg/s\n", 6, "alarm1"},                   /* 0: leave it out */
    {HDR GX "alarm2 = -5 deg/s\n", 6, "alarm2"},                  /* negative */
    {HDR GX "alarm1 = 100\n", 6, "alarm1"},                       /* no unit */
    {HDR GX "alarm1 = 100 degC\n", 6, "alarm1"},                  /* not a rate */
    {HDR GX "alarm1 = 1 deg/s\nalarm1 = 2 deg/s\n", 7, "alarm1"}, /* duplicated */
    {HDR GX "batch = 8\n", 6, "fd-batch"},                        /* batch of a raw gyro */
    {HDR GX "format = fd-batch\nbatch = 27\n", 7, "batch"},       /* > 26 samples */
    {HDR GX "format = fd-batch\nbatch = 0\n", 7, "batch"},
    {HDR GX "format = fd-batch\nhousekeeping = 1 Hz\n", 7, "housekeeping"},
    {HDR "read_rate = 64 Hz\n" GX "format = fd-batch\n", 4, "read_rate"},
    {HDR GX "format = fd-batch\n[gyro Y]\ncan_id = 0x250\n", 8, "can_id"}, /* same id */
    {HDR "fd_data_bitrate = 9 Mbit/s\n" GX, 4, "fd_data_bitrate"},
    {HDR "fd_data_bitrate = 2 MHz\n" GX, 4, "fd_data_bitrate"},
};

static void check_bad(size_t i, const struct bad *b)
{
    char err[SCENE_ERR_MAX] = "";
    char where[64];
    struct scene sc;
    int rc = scene_parse(b->text, "cfg/bad.ini", &sc, err, sizeof err);

    if (b->line > 0)
        snprintf(where, sizeof where, "cfg/bad.ini:%d: ", b->line);
    else
        snprintf(where, sizeof where, "cfg/bad.ini: ");
    if (rc != -EINVAL || !strstr(err, where) || !strstr(err, b->word)) {
        print_error("bad scene %zu: rc %d, message \"%s\"; want -EINVAL, \"%s\" and \"%s\"\n", i,
                    rc, err, where, b->word);
        fail();
    }
}

static void test_scene_bad_catalogue_is_einval_with_line_and_key(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof bad_scenes / sizeof bad_scenes[0]; i++)
        check_bad(i, &bad_scenes[i]);
}

/* G = sigma Tc and V = amplitude frequency, in any units of their kinds. */
static void test_scene_gm_and_vibration(void **state)
{
    struct scene sc;

    (void)state;
    expect_ok("[scene]\nrate = 256 Hz\nduration = 2 min\n[gyro X]\nN = 0.05 deg/sqrt(s)\n"
              "G = 0.005 deg/s 20 s\nV = 0.2 deg/s 12.5 Hz\n[gyro Y]\n"
              "G = 18 deg/h 1.5 min ; inline comment\nV = 1e-3 rad/s 0.1 kHz\n",
              &sc);
    const struct scene_gyro *x = &sc.gyro[0], *y = &sc.gyro[1];
    assert_int_equal(x->terms, TERM_BIT(TERM_N) | TERM_BIT(TERM_G) | TERM_BIT(TERM_V));
    assert_rel(x->coef[TERM_G], 0.005, TOL);
    assert_rel(x->shape.gm_tc_s, 20.0, TOL);
    assert_rel(x->coef[TERM_V], 0.2, TOL);
    assert_rel(x->shape.vib_hz, 12.5, TOL);
    assert_int_equal(y->terms, TERM_BIT(TERM_G) | TERM_BIT(TERM_V));
    assert_rel(y->coef[TERM_G], 0.005, TOL); /* 18 deg/h */
    assert_rel(y->shape.gm_tc_s, 90.0, TOL);
    assert_rel(y->coef[TERM_V], 1e-3 * 180.0 / M_PI, TOL);
    assert_rel(y->shape.vib_hz, 100.0, TOL);
    expect_ok("[scene]\nrate = 256 Hz\nduration = 2 min\n[gyro X]\nN = 0.05 deg/sqrt(s)\n", &sc);
    assert_true(sc.gyro[0].shape.gm_tc_s == 0.0 && sc.gyro[0].shape.vib_hz == 0.0);
}

/* format = j1939: defaults, ARI grouping by SA, and raw ids free of the j1939 gyros'. */
/* id_format, the housekeeping keys and their defaults, supply and aux_adc units. */
static void test_scene_id_format_and_housekeeping(void **state)
{
    struct scene sc;
    (void)state;

    expect_ok(HDR "[gyro X]\n"
                  "[gyro Y]\nid_format = extended\ncan_id = 0x250\nhousekeeping = 1 Hz\n"
                  "supply = 4700 mV\naux_adc = 1.25 V\n"
                  "[gyro Z]\nid_format = standard\nhousekeeping = 4 Hz\nhousekeeping_id = 0x300\n",
              &sc);
    assert_false(sc.gyro[0].extended);
    assert_false(sc.gyro[0].has_housekeeping);
    assert_abs(sc.gyro[0].supply_v, 5.0, 0);
    assert_abs(sc.gyro[0].aux_adc_v, 0.0, 0);
    assert_int_equal(scene_gyro_id(&sc.gyro[0]), 0x250);
    assert_true(sc.gyro[1].extended);
    assert_int_equal(scene_gyro_id(&sc.gyro[1]), FRAME_ID_EXT | 0x250);
    assert_int_equal(scene_gyro_housekeeping_id(&sc.gyro[1]), FRAME_ID_EXT | 0x260);
    assert_abs(sc.gyro[1].housekeeping_hz, 1.0, 0);
    assert_abs(sc.gyro[1].supply_v, 4.7, 1e-15);
    assert_abs(sc.gyro[1].aux_adc_v, 1.25, 0);
    assert_int_equal(scene_housekeeping_period(&sc, &sc.gyro[1]), 256);
    assert_int_equal(scene_gyro_housekeeping_id(&sc.gyro[2]), 0x300);
    assert_int_equal(scene_housekeeping_period(&sc, &sc.gyro[2]), 64);
    assert_ptr_equal(scene_find_gyro(&sc, FRAME_ID_EXT | 0x250), &sc.gyro[1]);
    assert_ptr_equal(scene_find_gyro(&sc, 0x250), &sc.gyro[0]);
    expect_ok(HDR "fd_data_bitrate = 5 Mbit/s\n[gyro X]\nformat = fd-batch\n"
                  "[gyro Y]\nformat = fd-batch\nbatch = 26\nid_format = extended\n",
              &sc);
    assert_abs(sc.fd_data_bitrate_bps, 5e6, 0);
    assert_int_equal(sc.gyro[0].format, SCENE_FMT_FD_BATCH);
    assert_int_equal(sc.gyro[0].batch, 8); /* the default */
    assert_int_equal(sc.gyro[1].batch, 26);
    assert_int_equal(scene_gyro_id(&sc.gyro[1]), FRAME_ID_EXT | 0x251);
    assert_ptr_equal(scene_find_gyro(&sc, 0x250), &sc.gyro[0]);
    expect_ok(HDR GX, &sc);
    assert_abs(sc.fd_data_bitrate_bps, 2e6, 0);
    expect_ok(HDR "[gyro X]\nid_format = extended\ncan_id = 0x1FFFFFFF\n", &sc);
    assert_int_equal(scene_gyro_id(&sc.gyro[0]), FRAME_ID_EXT | 0x1FFFFFFF);
}

static void test_scene_j1939_keys_and_ari_messages(void **state)
{
    struct scene sc;
    struct scene_ari m[SCENE_MAX_GYROS];
    (void)state;

    expect_ok(HDR "[gyro P]\nformat = j1939\nj1939_axis = pitch\n"
                  "[gyro R]\nformat = raw\ncan_id = 0x250\n"
                  "[gyro Y]\nformat = j1939\nj1939_axis = yaw\n"
                  "[gyro Z]\nformat = j1939\nj1939_axis = yaw\nj1939_sa = 0x2A\n"
                  "j1939_priority = 6\n"
                  "[gyro Q]\ncan_id = 0x251\n",
              &sc);
    assert_int_equal(sc.gyro[0].format, SCENE_FMT_J1939);
    assert_int_equal(sc.gyro[0].j1939_axis, J1939_PITCH);
    assert_int_equal(sc.gyro[0].j1939_sa, 0x80);
    assert_int_equal(sc.gyro[0].j1939_priority, J1939_ARI_PRIORITY);
    assert_int_equal(sc.gyro[1].format, SCENE_FMT_RAW);
    assert_int_equal(sc.gyro[4].format, SCENE_FMT_RAW); /* the default */
    assert_int_equal(sc.gyro[3].j1939_sa, 0x2A);
    assert_int_equal(sc.gyro[3].j1939_priority, 6);
    assert_int_equal(scene_ari_messages(&sc, m), 2);
    assert_int_equal(m[0].sa, 0x80);
    assert_int_equal(m[0].priority, 3);
    assert_int_equal(m[0].gyro[J1939_PITCH], 0);
    assert_int_equal(m[0].gyro[J1939_ROLL], -1);
    assert_int_equal(m[0].gyro[J1939_YAW], 2);
    assert_int_equal(m[1].sa, 0x2A);
    assert_int_equal(m[1].priority, 6);
    assert_int_equal(m[1].gyro[J1939_YAW], 3);
    /* raw lookups see raw gyros only: gyro P's default 0x250 belongs to gyro R */
    assert_ptr_equal(scene_find_gyro(&sc, 0x250), &sc.gyro[1]);
    assert_ptr_equal(scene_find_gyro(&sc, 0x251), &sc.gyro[4]);
    assert_null(scene_find_gyro(&sc, 0x252));
    assert_int_equal(scene_ari_messages(NULL, m), 0);
}

static void test_scene_seventeen_gyros_rejected(void **state)
{
    char text[2048];
    size_t len;

    (void)state;
    len = (size_t)snprintf(text, sizeof text, "%s", HDR); /* 3 lines */
    for (int i = 0; i < SCENE_MAX_GYROS + 1; i++)         /* gyro i's header at line 4 + 2i */
        len +=
            (size_t)snprintf(text + len, sizeof text - len, "[gyro G%d]\nN = 1 deg/sqrt(s)\n", i);
    {
        struct bad b = {text, 4 + 2 * SCENE_MAX_GYROS, "too many gyros"};
        check_bad(0, &b);
    }
    /* sixteen are fine */
    *strstr(text, "[gyro G16]") = '\0';
    {
        struct scene sc;
        expect_ok(text, &sc);
        assert_int_equal(sc.ngyros, SCENE_MAX_GYROS);
        assert_int_equal(sc.gyro[15].can_id, 0x250 + 15);
    }
}

static void test_scene_long_line_rejected(void **state)
{
    char text[1024];
    struct bad b = {text, 4, "too long"};

    (void)state;
    snprintf(text, sizeof text, "%s; %0300d\n" GX, HDR, 0);
    check_bad(0, &b);
}

static void test_scene_long_profile_rejected(void **state)
{
    char text[512];
    struct bad b = {text, 5, "profile"};

    (void)state;
    snprintf(text, sizeof text, "%s[gyro X]\nprofile = %0128d\n", HDR, 0); /* 128 > 127 */
    check_bad(0, &b);
}

static void test_scene_missing_file_is_enoent(void **state)
{
    char err[SCENE_ERR_MAX] = "";
    struct scene sc;

    (void)state;
    assert_int_equal(scene_load("config/does-not-exist.ini", &sc, err, sizeof err), -ENOENT);
    assert_non_null(strstr(err, "config/does-not-exist.ini"));
    /* err may be NULL */
    assert_int_equal(scene_load("config/does-not-exist.ini", &sc, NULL, 0), -ENOENT);
}

/* A file: errors name the path; name defaults to the base name; > 1 MiB is refused. */
static void test_scene_load_file_errors(void **state)
{
    char path[] = "/tmp/gb-scene-XXXXXX";
    char err[SCENE_ERR_MAX] = "";
    struct scene sc;
    FILE *f;
    int fd;

    (void)state;
    fd = mkstemp(path);
    assert_true(fd >= 0);
    f = fdopen(fd, "w");
    assert_non_null(f);
    fputs(HDR GX "N = 1 deg/sqrt(s)\n", f);
    fflush(f);
    assert_int_equal(scene_load(path, &sc, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, path));
    assert_non_null(strstr(err, ":6: N"));
    for (int i = 0; i < 1100; i++) /* now > 1 MiB */
        fprintf(f, "; %01020d\n", i);
    fclose(f);
    assert_int_equal(scene_load(path, &sc, err, sizeof err), -EFBIG);
    assert_non_null(strstr(err, path));
    unlink(path);
    assert_int_equal(scene_load("config", &sc, err, sizeof err), -EISDIR);
}

static void test_scene_parse_origin_default_name(void **state)
{
    struct scene sc;
    char err[SCENE_ERR_MAX];

    (void)state;
    assert_int_equal(scene_parse(HDR GX, NULL, &sc, err, sizeof err), 0);
    assert_string_equal(sc.name, "scene");
    assert_int_equal(scene_parse(HDR GX, "a/b/lab-7.ini", &sc, err, sizeof err), 0);
    assert_string_equal(sc.name, "lab-7");
    assert_int_equal(scene_parse(HDR GX, "plain", &sc, err, sizeof err), 0);
    assert_string_equal(sc.name, "plain");
    assert_int_equal(scene_parse(NULL, "x", &sc, err, sizeof err), -EINVAL);
}

/* read_rate: default the internal rate; the paper's 256 SPS read at 50 Hz; faster reads;
 * r > 128 refused with the line and the key. */
static void test_scene_read_rate(void **state)
{
    struct scene sc;

    (void)state;
    expect_ok(HDR GX, &sc);
    assert_true(sc.read_rate_hz == 256.0 && sc.reads == sc.samples && !scene_decimates(&sc));
    assert_true(scene_record_tau0(&sc) == sc.tau0_s && scene_record_len(&sc) == sc.samples);
    expect_ok("[scene]\nrate = 256 Hz\nread_rate = 50 Hz\nduration = 25 min\n" GX, &sc);
    assert_int_equal(sc.samples, 384000);
    assert_int_equal(sc.reads, 75000); /* 75000 * 5.12 = 384000: the last sample at read 74999 */
    assert_true(scene_decimates(&sc));
    assert_rel(scene_record_tau0(&sc), 0.02, 1e-15);
    assert_int_equal(scene_record_len(&sc), 75000);
    expect_ok("[scene]\nrate = 100 Hz\nread_rate = 200 Hz\nduration = 10 s\n" GX, &sc);
    assert_int_equal(sc.samples, 1000);
    assert_int_equal(sc.reads, 2000); /* every sample read twice: 0 0 1 1 ... 999 999 */
    assert_false(scene_decimates(&sc));
    assert_int_equal(scene_record_len(&sc), 1000);
    expect_ok("[scene]\nrate = 256 Hz\nread_rate = 2 Hz\nduration = 10 s\n" GX, &sc);
    assert_int_equal(sc.reads, 20); /* r = 128: allowed */

    struct bad b[] = {
        {"[scene]\nrate = 256 Hz\nread_rate = 1.99 Hz\nduration = 10 s\n" GX, 3, "read_rate"},
        {"[scene]\nrate = 256 Hz\nread_rate = 0 Hz\nduration = 10 s\n" GX, 3, "read_rate"},
        {"[scene]\nrate = 256 Hz\nread_rate = 50 deg\nduration = 10 s\n" GX, 3, "read_rate"},
    };
    for (size_t i = 0; i < sizeof b / sizeof b[0]; i++)
        check_bad(i, &b[i]);
}

static void test_scene_find_gyro_by_can_id(void **state)
{
    struct scene sc;

    (void)state;
    expect_ok(HDR GX "[gyro Y]\ncan_id = 0x300\n", &sc);
    assert_ptr_equal(scene_find_gyro(&sc, 0x250), &sc.gyro[0]);
    assert_ptr_equal(scene_find_gyro(&sc, 0x300), &sc.gyro[1]);
    assert_null(scene_find_gyro(&sc, 0x251));
    assert_null(scene_find_gyro(&sc, FRAME_DEFAULT_END_ID));
}

/* alarm1/alarm2: rate magnitudes in any rate unit, off by default. */
static void test_scene_alarms(void **state)
{
    struct scene sc;
    (void)state;
    expect_ok(HDR GX "alarm1 = 100 deg/s\nalarm2 = 1 rad/s\n[gyro Y]\n", &sc);
    assert_rel(sc.gyro[0].alarm_dps[0], 100.0, 1e-15);
    assert_rel(sc.gyro[0].alarm_dps[1], 180.0 / M_PI, 1e-15);
    assert_true(sc.gyro[1].alarm_dps[0] == 0.0 && sc.gyro[1].alarm_dps[1] == 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scene_alarms),
        cmocka_unit_test(test_scene_quick_ini_fields),
        cmocka_unit_test(test_scene_seed_imu_ini_fields),
        cmocka_unit_test(test_scene_defaults),
        cmocka_unit_test(test_scene_all_keys_and_units),
        cmocka_unit_test(test_scene_smpl_prd_timing),
        cmocka_unit_test(test_scene_bitrate_profile_b_generator),
        cmocka_unit_test(test_scene_device_error_keys),
        cmocka_unit_test(test_scene_ini_syntax_variants),
        cmocka_unit_test(test_scene_bad_catalogue_is_einval_with_line_and_key),
        cmocka_unit_test(test_scene_gm_and_vibration),
        cmocka_unit_test(test_scene_j1939_keys_and_ari_messages),
        cmocka_unit_test(test_scene_seventeen_gyros_rejected),
        cmocka_unit_test(test_scene_long_line_rejected),
        cmocka_unit_test(test_scene_long_profile_rejected),
        cmocka_unit_test(test_scene_missing_file_is_enoent),
        cmocka_unit_test(test_scene_load_file_errors),
        cmocka_unit_test(test_scene_parse_origin_default_name),
        cmocka_unit_test(test_scene_find_gyro_by_can_id),
        cmocka_unit_test(test_scene_id_format_and_housekeeping),
        cmocka_unit_test(test_scene_read_rate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

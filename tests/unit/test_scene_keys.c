/*
 * test_scene_keys.c - the key table of core/scene_keys.c, row by row: every bound of every
 * bounded key just inside, at and just outside it (with the exact message of a refusal),
 * every accepted value read back from the field it must land in (so a row's offset and
 * type are proven, not only its parser), and every word of the word keys.
 *
 * Each case is one key in a fixed scene: the key is on line 4 ([scene] keys) or 8 ([gyro
 * X] keys), so that every message names its line.
 */
#include "testutil.h"

#include "core/scene.h"
#include "core/frame.h"
#include "core/j1939.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define TOL 1e-12

/* A key and its value, in [scene] (gyro == 0) or [gyro X] after up to two other lines. */
struct key_case {
    int gyro;
    const char *key, *value;
    const char *pre1, *pre2; /* gyro: lines before the key; scene: replace rate, duration */
    const char *msg;         /* NULL: accepted; else the message after "dir/t.ini:LINE: " */
    double want;             /* accepted: the value read back by field_value() */
};

/*
 * The field each key sets, as a double, written out by hand (not through the table):
 * a row whose offset or type were wrong would put the value elsewhere.
 */
static double field_value(const struct scene *sc, const char *key)
{
    const struct scene_gyro *g = &sc->gyro[0];
    static const struct {
        const char *key;
        size_t off;
        char type; /* d double, i int, u unsigned, 3 uint32_t, 6 uint64_t */
        int scene;
    } f[] = {
        {"duration", offsetof(struct scene, duration_s), 'd', 1},
        {"seed", offsetof(struct scene, seed), '6', 1},
        {"end_id", offsetof(struct scene, end_id), '3', 1},
        {"bitrate", offsetof(struct scene, bitrate_bps), 'd', 1},
        {"read_rate", offsetof(struct scene, read_rate_hz), 'd', 1},
        {"fd_data_bitrate", offsetof(struct scene, fd_data_bitrate_bps), 'd', 1},
        {"smpl_prd", offsetof(struct scene, smpl_prd), 'u', 1},
        {"rate", offsetof(struct scene, rate_hz), 'd', 1},
    };
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        if (strcmp(f[i].key, key) != 0)
            continue;
        const char *p = (const char *)sc + f[i].off;
        switch (f[i].type) {
        case 'd':
            return *(const double *)p;
        case 'u':
            return *(const unsigned *)p;
        case '3':
            return *(const uint32_t *)p;
        default:
            return (double)*(const uint64_t *)p;
        }
    }
    if (strcmp(key, "can_id") == 0)
        return g->can_id;
    if (strcmp(key, "saturation") == 0)
        return g->sat_counts;
    if (strcmp(key, "filter") == 0)
        return g->filter_m;
    if (strcmp(key, "temperature") == 0)
        return g->temp_c;
    if (strcmp(key, "bias") == 0)
        return g->has_bias ? g->bias_dps : NAN;
    if (strcmp(key, "tempco") == 0)
        return g->tempco_dps_per_c;
    if (strcmp(key, "scale_error") == 0)
        return g->scale_error;
    if (strcmp(key, "asymmetry") == 0)
        return g->asymmetry;
    if (strcmp(key, "nonlinearity") == 0)
        return g->nonlinearity;
    if (strcmp(key, "gyro_scale") == 0)
        return g->gyro_scale;
    if (strcmp(key, "gyro_off") == 0)
        return g->gyro_off;
    if (strcmp(key, "j1939_sa") == 0)
        return g->j1939_sa;
    if (strcmp(key, "j1939_priority") == 0)
        return g->j1939_priority;
    if (strcmp(key, "housekeeping") == 0)
        return g->has_housekeeping ? g->housekeeping_hz : NAN;
    if (strcmp(key, "housekeeping_id") == 0)
        return g->housekeeping_id;
    if (strcmp(key, "supply") == 0)
        return g->supply_v;
    if (strcmp(key, "aux_adc") == 0)
        return g->aux_adc_v;
    if (strcmp(key, "batch") == 0)
        return g->batch;
    if (strcmp(key, "alarm1") == 0)
        return g->alarm_dps[0] + 1e3 * g->alarm_dps[1]; /* alarm2 must stay 0 */
    if (strcmp(key, "alarm2") == 0)
        return g->alarm_dps[1] + 1e3 * g->alarm_dps[0];
    if (strcmp(key, "temperature_slope") == 0)
        return g->temp_slope_c_per_s;
    return NAN;
}

static void scene_text(const struct key_case *c, char *buf, size_t size)
{
    const char *p1 = c->pre1 ? c->pre1 : "; -", *p2 = c->pre2 ? c->pre2 : "; -";

    if (c->gyro)
        snprintf(buf, size,
                 "[scene]\nrate = 8192 Hz\nduration = 2 min\n; -\n[gyro X]\n%s\n%s\n%s = %s\n", p1,
                 p2, c->key, c->value);
    else
        snprintf(buf, size, "[scene]\n%s\n%s\n%s = %s\n[gyro X]\n; -\n; -\n; -\n",
                 c->pre1 ? c->pre1 : "rate = 256 Hz", c->pre2 ? c->pre2 : "duration = 2 min",
                 c->key, c->value);
}

static void run_case(size_t i, const struct key_case *c)
{
    static struct scene sc;
    char text[512], err[SCENE_ERR_MAX], want[SCENE_ERR_MAX];
    int rc;

    scene_text(c, text, sizeof text);
    rc = scene_parse(text, "dir/t.ini", &sc, err, sizeof err);
    if (!c->msg) {
        if (rc != 0)
            print_error("case %zu (%s = %s): rc %d: %s\n", i, c->key, c->value, rc, err);
        assert_int_equal(rc, 0);
        double got = field_value(&sc, c->key);
        if (!(fabs(got - c->want) <= TOL * fabs(c->want)))
            print_error("case %zu (%s = %s): field %.17g, want %.17g\n", i, c->key, c->value, got,
                        c->want);
        assert_true(fabs(got - c->want) <= TOL * fabs(c->want));
        return;
    }
    snprintf(want, sizeof want, "dir/t.ini:%d: %s", c->gyro ? 8 : 4, c->msg);
    if (rc != -EINVAL || strcmp(err, want) != 0)
        print_error("case %zu: rc %d\n got: %s\nwant: %s\n", i, rc, err, want);
    assert_int_equal(rc, -EINVAL);
    assert_string_equal(err, want);
}

#define J1939 "format = j1939", "j1939_axis = yaw"
#define EXT   "id_format = extended", NULL

/* The [scene] rows: each bound just inside, at and just outside. */
static const struct key_case scene_cases[] = {
    {0, "rate", "8192 Hz", "; -", NULL, NULL, 8192.0},
    {0, "rate", "8192.01 Hz", "; -", NULL, "rate = '8192.01 Hz': want > 0 and <= 8192 Hz", 0},
    {0, "rate", "0 Hz", "; -", NULL, "rate = '0 Hz': want > 0 and <= 8192 Hz", 0},
    {0, "rate", "0.2 Hz", "; -", NULL, NULL, 0.2},
    {0, "smpl_prd", "0xFF", "; -", "duration = 1 h", NULL, 255.0},
    {0, "smpl_prd", "0x100", "; -", NULL,
     "smpl_prd = '0x100': want an integer 0..255 (0xFF), decimal or 0x hex", 0},
    {0, "duration", "0 s", NULL, "; -", "duration = '0 s': want a duration > 0", 0},
    {0, "duration", "-1 s", NULL, "; -", "duration = '-1 s': want a duration > 0", 0},
    {0, "duration", "0.0625 s", NULL, "; -", NULL, 0.0625},
    {0, "seed", "18446744073709551615", NULL, NULL, NULL, 18446744073709551615.0},
    {0, "seed", "18446744073709551616", NULL, NULL,
     "seed = '18446744073709551616': want an integer 0..18446744073709551615 "
     "(0xFFFFFFFFFFFFFFFF), decimal or 0x hex",
     0},
    {0, "end_id", "0x7FF", NULL, NULL, NULL, 2047.0},
    {0, "end_id", "0x800", NULL, NULL,
     "end_id = '0x800': want an integer 0..2047 (0x7FF), decimal or 0x hex", 0},
    {0, "bitrate", "10 kbit/s", NULL, NULL, NULL, 10e3},
    {0, "bitrate", "9.99 kbit/s", NULL, NULL,
     "bitrate = '9.99 kbit/s': want 10 kbit/s..1 Mbit/s (classical CAN)", 0},
    {0, "bitrate", "1 Mbit/s", NULL, NULL, NULL, 1e6},
    {0, "bitrate", "1.001 Mbit/s", NULL, NULL,
     "bitrate = '1.001 Mbit/s': want 10 kbit/s..1 Mbit/s (classical CAN)", 0},
    {0, "read_rate", "256 Hz", NULL, NULL, NULL, 256.0},
    {0, "read_rate", "8192.01 Hz", NULL, NULL, "read_rate = '8192.01 Hz': want > 0 and <= 8192 Hz",
     0},
    {0, "read_rate", "0 Hz", NULL, NULL, "read_rate = '0 Hz': want > 0 and <= 8192 Hz", 0},
    {0, "fd_data_bitrate", "10 kbit/s", NULL, NULL, NULL, 10e3},
    {0, "fd_data_bitrate", "9.99 kbit/s", NULL, NULL,
     "fd_data_bitrate = '9.99 kbit/s': want 10 kbit/s..8 Mbit/s", 0},
    {0, "fd_data_bitrate", "8 Mbit/s", NULL, NULL, NULL, 8e6},
    {0, "fd_data_bitrate", "8.01 Mbit/s", NULL, NULL,
     "fd_data_bitrate = '8.01 Mbit/s': want 10 kbit/s..8 Mbit/s", 0},
};

/* The [gyro] rows of integers and quantities. */
static const struct key_case gyro_cases[] = {
    {1, "can_id", "0x1FFFFFFF", EXT, NULL, 536870911.0},
    {1, "can_id", "0x20000000", EXT,
     "can_id = '0x20000000': want an integer 0..536870911 (0x1FFFFFFF), decimal or 0x hex", 0},
    {1, "saturation", "0 LSB", NULL, NULL, "saturation = '0 LSB': want an integer 1..8191 LSB", 0},
    {1, "saturation", "1 LSB", NULL, NULL, NULL, 1.0},
    {1, "saturation", "8191 LSB", NULL, NULL, NULL, 8191.0},
    {1, "saturation", "8192 LSB", NULL, NULL,
     "saturation = '8192 LSB': want an integer 1..8191 LSB", 0},
    {1, "saturation", "99.5 LSB", NULL, NULL,
     "saturation = '99.5 LSB': want an integer 1..8191 LSB", 0},
    {1, "filter", "7", NULL, NULL, NULL, 7.0},
    {1, "filter", "8", NULL, NULL, "filter = '8': want an integer 0..7 (0x7), decimal or 0x hex",
     0},
    {1, "temperature", "-272.57 degC", NULL, NULL, NULL, -272.57},
    {1, "temperature", "-272.58 degC", NULL, NULL,
     "temperature = '-272.58 degC': want -272.6..322.4 degC (the TEMP_OUT range)", 0},
    {1, "temperature", "322.42 degC", NULL, NULL, NULL, 322.42},
    {1, "temperature", "322.43 degC", NULL, NULL,
     "temperature = '322.43 degC': want -272.6..322.4 degC (the TEMP_OUT range)", 0},
    {1, "bias", "-1e6 deg/s", NULL, NULL, NULL, -1e6},
    {1, "tempco", "0.999 deg/s/degC", NULL, NULL, NULL, 0.999},
    {1, "tempco", "1 deg/s/degC", NULL, NULL,
     "tempco = '1 deg/s/degC': want |tempco| < 1 deg/s/degC", 0},
    {1, "tempco", "-0.999 dps/degC", NULL, NULL, NULL, -0.999},
    {1, "tempco", "-1 dps/degC", NULL, NULL, "tempco = '-1 dps/degC': want |tempco| < 1 deg/s/degC",
     0},
    {1, "scale_error", "49.99 %", NULL, NULL, NULL, 0.4999},
    {1, "scale_error", "50 %", NULL, NULL, "scale_error = '50 %': want |scale_error| < 50 %", 0},
    {1, "scale_error", "-500000 ppm", NULL, NULL,
     "scale_error = '-500000 ppm': want |scale_error| < 50 %", 0},
    {1, "asymmetry", "-49.99 %", NULL, NULL, NULL, -0.4999},
    {1, "asymmetry", "-50 %", NULL, NULL, "asymmetry = '-50 %': want |asymmetry| < 50 %", 0},
    {1, "nonlinearity", "0 %FS", NULL, NULL, NULL, 0.0},
    {1, "nonlinearity", "-0.01 %FS", NULL, NULL, "nonlinearity = '-0.01 %FS': want 0..10 %FS", 0},
    {1, "nonlinearity", "10 %FS", NULL, NULL, NULL, 0.1},
    {1, "nonlinearity", "10.01 %FS", NULL, NULL, "nonlinearity = '10.01 %FS': want 0..10 %FS", 0},
    {1, "gyro_scale", "0x0FFF", NULL, NULL, NULL, 4095.0},
    {1, "gyro_scale", "0x1000", NULL, NULL,
     "gyro_scale = '0x1000': want an integer 0..4095 (0xFFF), decimal or 0x hex", 0},
    {1, "gyro_off", "-2048 LSB", NULL, NULL, NULL, -2048.0},
    {1, "gyro_off", "-2049 LSB", NULL, NULL,
     "gyro_off = '-2049 LSB': want an integer -2048..2047 LSB", 0},
    {1, "gyro_off", "2047 LSB", NULL, NULL, NULL, 2047.0},
    {1, "gyro_off", "2048 LSB", NULL, NULL,
     "gyro_off = '2048 LSB': want an integer -2048..2047 LSB", 0},
    {1, "j1939_sa", "0xFD", J1939, NULL, 253.0},
    {1, "j1939_sa", "0xFE", J1939,
     "j1939_sa = '0xFE': want an integer 0..253 (0xFD), decimal or 0x hex", 0},
    {1, "j1939_priority", "7", J1939, NULL, 7.0},
    {1, "j1939_priority", "8", J1939,
     "j1939_priority = '8': want an integer 0..7 (0x7), decimal or 0x hex", 0},
    {1, "housekeeping", "8192 Hz", NULL, NULL, NULL, 8192.0},
    {1, "housekeeping", "8192.01 Hz", NULL, NULL,
     "housekeeping = '8192.01 Hz': want > 0 and <= 8192 Hz", 0},
    {1, "housekeeping", "0 Hz", NULL, NULL, "housekeeping = '0 Hz': want > 0 and <= 8192 Hz", 0},
    {1, "housekeeping_id", "0x1FFFFFFF", "id_format = extended", "housekeeping = 1 Hz", NULL,
     536870911.0},
    {1, "housekeeping_id", "0x20000000", EXT,
     "housekeeping_id = '0x20000000': want an integer 0..536870911 (0x1FFFFFFF), decimal or 0x "
     "hex",
     0},
    {1, "supply", "0 V", NULL, NULL, NULL, 0.0},
    {1, "supply", "-1 mV", NULL, NULL, "supply = '-1 mV': want 0..7.5000 V (SUPPLY_OUT, 12 bits)",
     0},
    {1, "supply", "7.4999 V", NULL, NULL, NULL, 7.4999},
    {1, "supply", "7.5 V", NULL, NULL, "supply = '7.5 V': want 0..7.5000 V (SUPPLY_OUT, 12 bits)",
     0},
    {1, "aux_adc", "2499.9 mV", NULL, NULL, NULL, 2.4999},
    {1, "aux_adc", "2.5 V", NULL, NULL, "aux_adc = '2.5 V': want 0..2.5000 V (AUX_ADC, 12 bits)",
     0},
    {1, "batch", "0", "format = fd-batch", NULL, "batch = '0': want 1..26 samples per frame", 0},
    {1, "batch", "1", "format = fd-batch", NULL, NULL, 1.0},
    {1, "batch", "26", "format = fd-batch", NULL, NULL, 26.0},
    {1, "batch", "27", "format = fd-batch", NULL,
     "batch = '27': want an integer 0..26 (0x1A), decimal or 0x hex", 0},
    {1, "alarm1", "1e-3 deg/s", NULL, NULL, NULL, 1e-3},
    {1, "alarm1", "0 deg/s", NULL, NULL,
     "alarm1 = '0 deg/s': the alarm magnitude must be > 0 deg/s (leave it out for no alarm)", 0},
    {1, "alarm2", "2 deg/s", NULL, NULL, NULL, 2.0},
    {1, "alarm2", "-2 deg/s", NULL, NULL,
     "alarm2 = '-2 deg/s': the alarm magnitude must be > 0 deg/s (leave it out for no alarm)", 0},
    {1, "temperature_slope", "-3 degC/h", NULL, NULL, NULL, -3.0 / 3600.0},
};

static void test_scene_keys_scene_scene_rows_below_at_above_bounds(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof scene_cases / sizeof scene_cases[0]; i++)
        run_case(i, &scene_cases[i]);
}

static void test_scene_keys_scene_gyro_rows_below_at_above_bounds(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof gyro_cases / sizeof gyro_cases[0]; i++)
        run_case(i, &gyro_cases[i]);
}

/* The coefficient rows N..Q and the pairs G, V at their sane limits. */
static const struct key_case term_cases[] = {
    {1, "N", "100 deg/sqrt(s)", NULL, NULL, NULL, 0},
    {1, "N", "100.01 deg/sqrt(s)", NULL, NULL,
     "N = '100.01 deg/sqrt(s)': above the sane limit 100 deg/sqrt(s)", 0},
    {1, "K", "100 deg/s/sqrt(s)", NULL, NULL, NULL, 0},
    {1, "K", "0 deg/s/sqrt(s)", NULL, NULL,
     "K = '0 deg/s/sqrt(s)': a coefficient must be > 0 (leave the term out instead)", 0},
    {1, "B", "320 deg/s", NULL, NULL, NULL, 0},
    {1, "B", "320.1 deg/s", NULL, NULL, "B = '320.1 deg/s': above the sane limit 320 deg/s", 0},
    {1, "R", "100 deg/s^2", NULL, NULL, NULL, 0},
    {1, "R", "100.1 deg/s^2", NULL, NULL, "R = '100.1 deg/s^2': above the sane limit 100 deg/s^2",
     0},
    {1, "Q", "100 deg", NULL, NULL, NULL, 0},
    {1, "Q", "100.1 deg", NULL, NULL, "Q = '100.1 deg': above the sane limit 100 deg", 0},
    {1, "G", "320 deg/s 1e9 s", NULL, NULL, NULL, 0},
    {1, "G", "320.1 deg/s 1 s", NULL, NULL,
     "G = '320.1 deg/s 1 s': above the sane limits 320 deg/s and 1e9 s", 0},
    {1, "G", "1 deg/s 1.01e9 s", NULL, NULL,
     "G = '1 deg/s 1.01e9 s': above the sane limits 320 deg/s and 1e9 s", 0},
    {1, "V", "320 deg/s 4095 Hz", NULL, NULL, NULL, 0},
    {1, "V", "1 deg/s 0 Hz", NULL, NULL,
     "V = '1 deg/s 0 Hz': both must be > 0 (leave the term out instead)", 0},
};

static void test_scene_keys_scene_term_rows_at_their_sane_limits(void **state)
{
    static struct scene sc;
    char text[512], err[SCENE_ERR_MAX];

    (void)state;
    for (size_t i = 0; i < sizeof term_cases / sizeof term_cases[0]; i++) {
        const struct key_case *c = &term_cases[i];
        if (c->msg) {
            run_case(i, c);
            continue;
        }
        scene_text(c, text, sizeof text);
        assert_int_equal(scene_parse(text, "dir/t.ini", &sc, err, sizeof err), 0);
        enum term t = c->key[0] == 'N'   ? TERM_N
                      : c->key[0] == 'K' ? TERM_K
                      : c->key[0] == 'B' ? TERM_B
                      : c->key[0] == 'R' ? TERM_R
                      : c->key[0] == 'Q' ? TERM_Q
                      : c->key[0] == 'G' ? TERM_G
                                         : TERM_V;
        assert_int_equal(sc.gyro[0].terms, TERM_BIT(t)); /* the bit of this row's term only */
        assert_rel(sc.gyro[0].coef[t],
                   t == TERM_N || t == TERM_K || t == TERM_R || t == TERM_Q ? 100.0 : 320.0, TOL);
    }
}

/* The word rows: each word stores its value, a wrong word names the words. */
static void test_scene_keys_scene_word_rows_store_each_word(void **state)
{
    static struct scene sc;
    char err[SCENE_ERR_MAX];
    const char *hdr = "[scene]\nrate = 256 Hz\nduration = 2 min\n[gyro X]\n";
    char text[256];
    static const char *const axes[] = {"pitch", "roll", "yaw"};

    (void)state;
    snprintf(text, sizeof text, "%sb_generator = kasdin\nid_format = extended\n", hdr);
    assert_int_equal(scene_parse(text, "t.ini", &sc, err, sizeof err), 0);
    assert_int_equal(sc.gyro[0].b_generator, SCENE_B_KASDIN);
    assert_true(sc.gyro[0].extended);
    snprintf(text, sizeof text, "%sb_generator = gm\nid_format = standard\n", hdr);
    assert_int_equal(scene_parse(text, "t.ini", &sc, err, sizeof err), 0);
    assert_int_equal(sc.gyro[0].b_generator, SCENE_B_GM);
    assert_false(sc.gyro[0].extended);
    snprintf(text, sizeof text, "%sformat = fd-batch\n", hdr);
    assert_int_equal(scene_parse(text, "t.ini", &sc, err, sizeof err), 0);
    assert_int_equal(sc.gyro[0].format, SCENE_FMT_FD_BATCH);
    snprintf(text, sizeof text, "%sformat = raw\n", hdr);
    assert_int_equal(scene_parse(text, "t.ini", &sc, err, sizeof err), 0);
    assert_int_equal(sc.gyro[0].format, SCENE_FMT_RAW);
    for (unsigned a = 0; a < 3; a++) {
        snprintf(text, sizeof text, "%sformat = j1939\nj1939_axis = %s\n", hdr, axes[a]);
        assert_int_equal(scene_parse(text, "t.ini", &sc, err, sizeof err), 0);
        assert_int_equal(sc.gyro[0].format, SCENE_FMT_J1939);
        assert_int_equal(sc.gyro[0].j1939_axis, a);
    }
    snprintf(text, sizeof text, "%sid_format = Extended\n", hdr);
    assert_int_equal(scene_parse(text, "t.ini", &sc, err, sizeof err), -EINVAL);
    assert_string_equal(err, "t.ini:5: id_format = 'Extended': want standard (11-bit) or extended "
                             "(29-bit)");
    snprintf(text, sizeof text, "%sformat = j1939\nj1939_axis = yaw \n", hdr);
    assert_int_equal(scene_parse(text, "t.ini", &sc, err, sizeof err), 0); /* inih trims */
    snprintf(text, sizeof text, "%sformat = j1939\nj1939_axis = z\n", hdr);
    assert_int_equal(scene_parse(text, "t.ini", &sc, err, sizeof err), -EINVAL);
    assert_string_equal(err, "t.ini:6: j1939_axis = 'z': want pitch, roll or yaw");
}

/* A key writes its own field and no other: every other field stays at its default. */
static void test_scene_keys_scene_row_writes_only_its_field(void **state)
{
    static struct scene base, sc;
    char err[SCENE_ERR_MAX];

    (void)state;
    assert_int_equal(scene_parse("[scene]\nrate = 256 Hz\nduration = 2 min\n[gyro X]\n", "t.ini",
                                 &base, err, sizeof err),
                     0);
    assert_int_equal(scene_parse("[scene]\nrate = 256 Hz\nduration = 2 min\n[gyro X]\n"
                                 "alarm2 = 5 deg/s\n",
                                 "t.ini", &sc, err, sizeof err),
                     0);
    assert_true(sc.gyro[0].alarm_dps[0] == 0.0 && sc.gyro[0].alarm_dps[1] == 5.0);
    sc.gyro[0].alarm_dps[1] = 0.0;
    assert_memory_equal(&sc.gyro[0], &base.gyro[0], sizeof sc.gyro[0]);
    assert_int_equal(scene_parse("[scene]\nrate = 256 Hz\nduration = 2 min\n[gyro X]\n"
                                 "housekeeping_id = 0x300\nhousekeeping = 2 Hz\n",
                                 "t.ini", &sc, err, sizeof err),
                     0);
    assert_true(sc.gyro[0].has_housekeeping && sc.gyro[0].housekeeping_hz == 2.0);
    assert_int_equal(sc.gyro[0].housekeeping_id, 0x300);
    sc.gyro[0].has_housekeeping = false;
    sc.gyro[0].housekeeping_hz = 0.0;
    sc.gyro[0].housekeeping_id = 0;
    assert_memory_equal(&sc.gyro[0], &base.gyro[0], sizeof sc.gyro[0]);
}

/* An unknown key's message lists every key of its section, the last one too (issue 13:
 * the list of a gyro section was cut at j1939_axis by a 256-byte message). */
static void test_scene_keys_scene_unknown_key_lists_every_key(void **state)
{
    static struct scene sc;
    char err[SCENE_ERR_MAX];

    (void)state;
    assert_int_equal(scene_parse("[scene]\nrate = 256 Hz\nduration = 2 min\n[gyro X]\nfoo = 1\n",
                                 "t.ini", &sc, err, sizeof err),
                     -EINVAL);
    assert_non_null(strstr(err, "t.ini:5: unknown key 'foo' in [gyro X] (known: can_id, range, "));
    assert_non_null(strstr(err, ", j1939_axis, j1939_sa, j1939_priority, id_format, "));
    assert_non_null(strstr(err, ", batch, alarm1, alarm2)"));
    assert_int_equal(err[strlen(err) - 1], ')');
    assert_int_equal(scene_parse("[scene]\nrat = 256 Hz\n", "t.ini", &sc, err, sizeof err),
                     -EINVAL);
    assert_non_null(strstr(err, "t.ini:2: unknown key 'rat' in [scene] (known: "));
    assert_int_equal(err[strlen(err) - 1], ')');
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scene_keys_scene_scene_rows_below_at_above_bounds),
        cmocka_unit_test(test_scene_keys_scene_gyro_rows_below_at_above_bounds),
        cmocka_unit_test(test_scene_keys_scene_term_rows_at_their_sane_limits),
        cmocka_unit_test(test_scene_keys_scene_word_rows_store_each_word),
        cmocka_unit_test(test_scene_keys_scene_row_writes_only_its_field),
        cmocka_unit_test(test_scene_keys_scene_unknown_key_lists_every_key),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

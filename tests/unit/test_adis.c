/*
 * test_adis.c - the ADIS16250 device model (adis.h): rounding and saturation of
 * adis_quantize() alone, the flags and words of adis_step(), TEMP_OUT, the sequence
 * counter and the SENS_AVG filter (two cascaded 2^M boxcars); the optional error model
 * (scale error, asymmetry, nonlinearity, tempco with a temperature ramp, GYRO_SCALE,
 * GYRO_OFF), its order of operations, and that its neutral settings change nothing. All
 * checks are exact (counts, words).
 */
#include "testutil.h"

#include "sim/adis.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#define SAT 4368

static const unsigned ranges[3] = {FRAME_RANGE_80, FRAME_RANGE_160, FRAME_RANGE_320};

static struct adis *make(unsigned range, unsigned m, double temp)
{
    struct adis_config c = {.range_code = range, .sat_counts = SAT, .filter_m = m, .temp_c = temp};
    struct adis *d = adis_create(&c);

    assert_non_null(d);
    return d;
}

/* Counts of one adis_quantize() call, checking the over-range flag. */
static void expect_q(double rate, double lsb, int counts, int over)
{
    int got_over = -1;

    assert_int_equal(adis_quantize(rate, lsb, SAT, &got_over), counts);
    assert_int_equal(got_over, over);
}

/* Counts of the GYRO_OUT word of one adis_step(). */
static int step_counts(struct adis *d, double rate, struct frame_raw *f)
{
    adis_step(d, rate, f);
    return frame_gyro_counts(f->gyro_out);
}

/* ---- adis_quantize ------------------------------------------------------------------- */

static void test_adis_quantize_ties_to_even(void **state)
{
    (void)state;
    expect_q(0.5, 1.0, 0, 0);
    expect_q(1.5, 1.0, 2, 0);
    expect_q(2.5, 1.0, 2, 0);
    expect_q(-0.5, 1.0, 0, 0);
    expect_q(-1.5, 1.0, -2, 0);
    expect_q(-2.5, 1.0, -2, 0);
    expect_q(nextafter(0.5, 0.0), 1.0, 0, 0);
    expect_q(nextafter(0.5, 1.0), 1.0, 1, 0);
    expect_q(0.0, 1.0, 0, 0);
    expect_q(-0.0, 1.0, 0, 0);
    /* half an LSB of each range: (0.5 lsb) / lsb is exactly 0.5 */
    for (int i = 0; i < 3; i++) {
        double lsb = frame_range_lsb(ranges[i]);

        expect_q(0.5 * lsb, lsb, 0, 0);
        expect_q(-0.5 * lsb, lsb, 0, 0);
        expect_q(100.0 * lsb, lsb, 100, 0);
        expect_q(-100.0 * lsb, lsb, -100, 0);
    }
}

static void test_adis_quantize_saturation(void **state)
{
    (void)state;
    expect_q(4368.0, 1.0, SAT, 0);
    expect_q(4368.5, 1.0, SAT, 0); /* tie to even: 4368, in range */
    expect_q(nextafter(4368.5, 5000.0), 1.0, SAT, 1);
    expect_q(nextafter(-4368.5, -5000.0), 1.0, -SAT, 1);
    expect_q(4369.0, 1.0, SAT, 1);
    expect_q(-4368.0, 1.0, -SAT, 0);
    expect_q(-4368.5, 1.0, -SAT, 0);
    expect_q(-4369.0, 1.0, -SAT, 1);
    expect_q(4367.5, 1.0, SAT, 0); /* tie to even: 4368 */
    expect_q(INFINITY, 1.0, SAT, 1);
    expect_q(-INFINITY, 1.0, -SAT, 1);
    expect_q(NAN, 1.0, SAT, 1); /* NaN counts as saturated high */
    expect_q(1e300, 1.0, SAT, 1);
    expect_q(-1e300, 1.0, -SAT, 1);
    expect_q(DBL_MAX, 0.07326, SAT, 1);
    expect_q(1.0, 1e-320, SAT, 1); /* quotient overflows to inf */
    expect_q(1.0, 0.0, SAT, 1);
    /* sat_counts out of 0..8191 is clamped: no overflow in the conversion */
    assert_int_equal(adis_quantize(1e300, 1.0, 2147483647, NULL), 8191);
    assert_int_equal(adis_quantize(5.0, 1.0, -3, NULL), 0);
}

/* ---- device words ---------------------------------------------------------------------- */

static void test_adis_every_range(void **state)
{
    (void)state;
    for (int i = 0; i < 3; i++) {
        struct adis *d = make(ranges[i], 0, 25.0);
        double lsb = adis_lsb(d);
        struct frame_raw f;
        uint8_t buf[FRAME_DLC];

        assert_true(lsb == frame_range_lsb(ranges[i]));
        assert_int_equal(step_counts(d, 1234.0 * lsb, &f), 1234);
        assert_int_equal(step_counts(d, -1234.0 * lsb, &f), -1234);
        assert_int_equal(step_counts(d, 0.49 * lsb, &f), 0);
        assert_int_equal(step_counts(d, (double)SAT * lsb, &f), SAT);
        assert_int_equal(f.status, 0);
        assert_int_equal(f.gyro_out & FRAME_WORD_EA, 0);
        assert_int_equal(f.range_code, ranges[i]);
        assert_int_equal(f.filter_m, 0);
        assert_int_equal(frame_raw_encode(0x250, &f, buf), 0); /* a valid frame */
        adis_destroy(d);
    }
    assert_rel(frame_range_lsb(FRAME_RANGE_80), 0.01832, 0.0);
    assert_rel(frame_range_lsb(FRAME_RANGE_160), 0.03663, 0.0);
    assert_rel(frame_range_lsb(FRAME_RANGE_320), 0.07326, 0.0);
}

static void test_adis_over_range_flags(void **state)
{
    (void)state;
    for (int i = 0; i < 3; i++) {
        struct adis *d = make(ranges[i], 0, 25.0);
        double lsb = adis_lsb(d);
        struct frame_raw f;
        const double over[4] = {4369.0 * lsb, -4369.0 * lsb, 1000.0, -INFINITY};

        for (int k = 0; k < 4; k++) {
            assert_int_equal(step_counts(d, over[k], &f), k % 2 ? -SAT : SAT);
            assert_int_equal(f.status, FRAME_ST_OVER_RANGE);
            assert_int_equal(f.gyro_out & FRAME_WORD_EA, FRAME_WORD_EA);
            assert_int_equal(f.temp_out & FRAME_WORD_EA, FRAME_WORD_EA);
            assert_int_equal(f.gyro_out & FRAME_WORD_ND, FRAME_WORD_ND);
        }
        assert_int_equal(step_counts(d, 10.0 * lsb, &f), 10); /* not sticky */
        assert_int_equal(f.status, 0);
        assert_int_equal(f.gyro_out & FRAME_WORD_EA, 0);
        assert_int_equal(f.temp_out & FRAME_WORD_EA, 0);
        adis_destroy(d);
    }
}

static void test_adis_nd_always_set(void **state)
{
    struct adis *d = make(FRAME_RANGE_320, 3, 25.0);
    struct frame_raw f;

    (void)state;
    for (int k = 0; k < 100; k++) {
        adis_step(d, k % 7 ? 1.0 * k : 1e9, &f);
        assert_int_equal(f.gyro_out & FRAME_WORD_ND, FRAME_WORD_ND);
        assert_int_equal(f.temp_out & FRAME_WORD_ND, FRAME_WORD_ND);
    }
    adis_destroy(d);
}

static void test_adis_temp_out(void **state)
{
    const double temp[] = {25.0, 30.0, -40.0, 85.0, 1000.0, -1000.0, 25.0 + 0.1453};
    const int want[] = {0, 34, -447, 413, 2047, -2048, 1};

    (void)state;
    for (size_t i = 0; i < sizeof temp / sizeof temp[0]; i++) {
        struct adis *d = make(FRAME_RANGE_80, 1, temp[i]);
        struct frame_raw f;

        adis_step(d, 0.0, &f);
        assert_int_equal(frame_temp_counts(f.temp_out), want[i]);
        assert_int_equal(f.temp_out & 0x3000u, 0); /* bits 13..12 zero */
        adis_step(d, 0.0, &f);                     /* constant */
        assert_int_equal(frame_temp_counts(f.temp_out), want[i]);
        adis_destroy(d);
    }
}

static void test_adis_seq_wraps(void **state)
{
    struct adis *d = make(FRAME_RANGE_160, 2, 25.0);
    struct frame_raw f;

    (void)state;
    for (unsigned k = 0; k < 600; k++) {
        adis_step(d, 0.0, &f);
        assert_int_equal(f.seq, k % 256u); /* first frame 0, ..., 255, 0 */
    }
    adis_destroy(d);
}

/* ---- SENS_AVG filter ------------------------------------------------------------------ */

/* M = 0: counts equal adis_quantize() of the input, whatever the input. */
static void test_adis_filter_m0_passthrough(void **state)
{
    struct adis *d = make(FRAME_RANGE_320, 0, 25.0);
    double lsb = adis_lsb(d), x = 0.3;
    struct frame_raw f;

    (void)state;
    for (int k = 0; k < 2000; k++) {
        double rate = k % 97 == 5 ? NAN : k % 89 == 7 ? INFINITY : 400.0 * (x - 0.5);
        int over;
        int want = adis_quantize(rate, lsb, SAT, &over);

        assert_int_equal(step_counts(d, rate, &f), want);
        assert_int_equal(f.status, over ? FRAME_ST_OVER_RANGE : 0);
        x = fmod(x * 3.9 * (1.0 - x) + 1e-3, 1.0); /* a deterministic wiggle */
    }
    adis_destroy(d);
}

/*
 * M = 2 (L = 4): two cascaded 4-tap boxcars = a triangular kernel of length 2*4-1,
 * h = [1 2 3 4 3 2 1]/16. Input amplitude A = 1024 lsb keeps every output an integer
 * number of counts: impulse -> 64 [1 2 3 4 3 2 1]; step -> 64 [1 3 6 10 13 15 16].
 */
static void test_adis_filter_m2_triangle(void **state)
{
    static const int impulse[] = {0, 64, 128, 192, 256, 192, 128, 64, 0, 0};
    static const int step[] = {0, 64, 192, 384, 640, 832, 960, 1024, 1024, 1024};
    struct adis *di = make(FRAME_RANGE_320, 2, 25.0), *ds = make(FRAME_RANGE_320, 2, 25.0);
    double a = 1024.0 * adis_lsb(di);
    struct frame_raw f;

    (void)state;
    for (int k = 0; k < 10; k++) {
        assert_int_equal(step_counts(di, k == 1 ? a : 0.0, &f), impulse[k]);
        assert_int_equal(step_counts(ds, k >= 1 ? a : 0.0, &f), step[k]);
    }
    adis_destroy(di);
    adis_destroy(ds);
}

/* A rate whose quotient by lsb is exactly a rounding tie k + 0.5 (k even when @even). */
static double tie_rate(double lsb, bool even)
{
    for (int k = even ? 100 : 101; k < 4000; k += 2)
        if (((k + 0.5) * lsb) / lsb == k + 0.5)
            return (k + 0.5) * lsb;
    fail();
    return 0.0;
}

/*
 * The filter of a constant is the constant exactly, from the first sample (the rings
 * start full of the first value) and again after a step (once the resync at the ring
 * wrap has run). A constant on a rounding tie detects any 1-ulp error: k + 0.5 with k
 * even rounds to k unless the filter output is high, with k odd to k + 1 unless low.
 */
static void test_adis_filter_constant_exact(void **state)
{
    (void)state;
    for (unsigned m = 0; m <= 7; m++) {
        for (int e = 0; e < 2; e++) {
            struct adis *d = make(FRAME_RANGE_320, m, 25.0);
            double c = tie_rate(adis_lsb(d), e == 0), q = c / adis_lsb(d);
            int want = (int)nearbyint(q), len = 1 << m;
            struct frame_raw f;

            for (int k = 0; k < 3 * len; k++)
                assert_int_equal(step_counts(d, c, &f), want);
            for (int k = 0; k < 5 * len; k++) /* a step away and back */
                step_counts(d, k < len ? 0.1 * (k + 1) : c, &f);
            for (int k = 0; k < 3 * len; k++)
                assert_int_equal(step_counts(d, c, &f), want);
            adis_destroy(d);
        }
    }
}

/* A non-finite input saturates while it is in a window; the filter then recovers. */
static void test_adis_filter_recovers_from_inf(void **state)
{
    const double bad[] = {INFINITY, -INFINITY, NAN};

    (void)state;
    for (int i = 0; i < 3; i++) {
        struct adis *d = make(FRAME_RANGE_80, 3, 25.0); /* L = 8 */
        double r = 5.0 * adis_lsb(d);
        struct frame_raw f;

        step_counts(d, r, &f);
        assert_int_equal(step_counts(d, bad[i], &f), i == 1 ? -SAT : SAT);
        assert_int_equal(f.status, FRAME_ST_OVER_RANGE);
        for (int k = 0; k < 4 * 8; k++) /* two windows plus one resync period */
            step_counts(d, r, &f);
        assert_int_equal(step_counts(d, r, &f), 5);
        assert_int_equal(f.status, 0);
        adis_destroy(d);
    }
    {
        struct adis *d = make(FRAME_RANGE_80, 3, 25.0); /* constant -inf from the start */
        struct frame_raw f;

        for (int k = 0; k < 20; k++)
            assert_int_equal(step_counts(d, -INFINITY, &f), -SAT);
        adis_destroy(d);
    }
}

/* ---- error model ------------------------------------------------------------------------ */

/* A plain device config (range 320 unless given) to add error settings to. */
static struct adis_config base_config(unsigned range, unsigned m, int sat)
{
    struct adis_config c = {.range_code = range, .sat_counts = sat, .filter_m = m, .temp_c = 25.0};

    return c;
}

static struct adis *make_cfg(const struct adis_config *c)
{
    struct adis *d = adis_create(c);

    assert_non_null(d);
    return d;
}

/* Every neutral setting written out gives the plain device's words, bit for bit. */
static void test_adis_neutral_settings_bit_identical(void **state)
{
    (void)state;
    for (unsigned m = 0; m <= 3; m += 3) {
        struct adis_config c = base_config(FRAME_RANGE_320, m, SAT);
        struct adis *plain, *neutral;
        double x = 0.3;

        c.temp_slope_c_per_s = 0.0;
        c.tau0_s = 1.0 / 256.0;
        c.tempco_dps_per_c = 0.0;
        c.scale_error = 0.0;
        c.asymmetry = 0.0;
        c.nonlinearity = 0.0;
        c.has_gyro_scale = true;
        c.gyro_scale = 0x0800;
        c.gyro_off = 0;
        plain = make(FRAME_RANGE_320, m, 25.0);
        neutral = make_cfg(&c);
        for (int k = 0; k < 3000; k++) {
            double rate = k % 97 == 5 ? NAN : k % 89 == 7 ? -INFINITY : 700.0 * (x - 0.5);
            struct frame_raw a, b;

            if (k % 101 == 3)
                rate = -0.0;
            adis_step(plain, rate, &a);
            adis_step(neutral, rate, &b);
            assert_int_equal(a.gyro_out, b.gyro_out);
            assert_int_equal(a.temp_out, b.temp_out);
            assert_int_equal(a.status, b.status);
            assert_int_equal(a.seq, b.seq);
            x = fmod(x * 3.9 * (1.0 - x) + 1e-3, 1.0);
        }
        adis_destroy(plain);
        adis_destroy(neutral);
    }
}

/* scale_error 10 %: 7.326 deg/s (100 LSB at +-320) reads 110 LSB, both signs. */
static void test_adis_scale_error(void **state)
{
    struct adis_config c = base_config(FRAME_RANGE_320, 0, SAT);
    struct adis *d;
    struct frame_raw f;

    (void)state;
    c.scale_error = 0.10;
    d = make_cfg(&c);
    assert_int_equal(step_counts(d, 7.326, &f), 110);
    assert_int_equal(step_counts(d, -7.326, &f), -110);
    assert_int_equal(step_counts(d, 0.0, &f), 0);
    assert_int_equal(step_counts(d, 1000.0 * 0.07326, &f), 1100);
    adis_destroy(d);
    c.scale_error = -0.10;
    d = make_cfg(&c);
    assert_int_equal(step_counts(d, 7.326, &f), 90);
    assert_int_equal(step_counts(d, -7.326, &f), -90);
    adis_destroy(d);
}

/* asymmetry a: scale (1 + a/2) for positive rates, (1 - a/2) for negative ones. */
static void test_adis_asymmetry_signs(void **state)
{
    struct adis_config c = base_config(FRAME_RANGE_320, 0, SAT);
    struct adis *d;
    struct frame_raw f;

    (void)state;
    c.asymmetry = 0.20;
    d = make_cfg(&c);
    assert_int_equal(step_counts(d, 7.326, &f), 110);
    assert_int_equal(step_counts(d, -7.326, &f), -90);
    assert_int_equal(step_counts(d, 0.0, &f), 0);
    adis_destroy(d);
    c.asymmetry = -0.20;
    d = make_cfg(&c);
    assert_int_equal(step_counts(d, 7.326, &f), 90);
    assert_int_equal(step_counts(d, -7.326, &f), -110);
    adis_destroy(d);
    /* with a scale error: the product (1 + e)(1 + a/2) = 1.1 * 1.1 = 1.21 */
    c.asymmetry = 0.20;
    c.scale_error = 0.10;
    d = make_cfg(&c);
    assert_int_equal(step_counts(d, 7.326, &f), 121);
    assert_int_equal(step_counts(d, -7.326, &f), -99);
    adis_destroy(d);
}

/*
 * Nonlinearity NL: + NL FS c(w/FS), c(x) = 4x^3 - 3x, held at +-1 beyond FS.
 * NL FS = 10 LSB at +-320 (FS = 320 deg/s = 4368.004 LSB, FS/2 = 2184.002 LSB): the
 * deviation is 0 at 0, -10 LSB at +FS/2, +10 at -FS/2, +10 at +FS, -10 at -FS, -6.875 at
 * FS/4 (c(1/4) = -11/16), -0.686 at 7.326 deg/s (100 LSB -> 99), and +-10 (held) beyond FS.
 * NL = 1 %FS: -3.2 deg/s at +FS/2 (156.8 deg/s = 2140.3 LSB), +3.2 at +FS (323.2 deg/s =
 * 4411.7 LSB).
 */
static void test_adis_nonlinearity_shape(void **state)
{
    static const struct {
        double rate;
        int want;
    } lsb10[] =
        {
            {0.0, 0},        {160.0, 2174}, {-160.0, -2174}, {320.0, 4378},
            {-320.0, -4378}, {80.0, 1085},  {-80.0, -1085},  {7.326, 99},
            {-7.326, -99},   {400.0, 5470}, {-400.0, -5470}, {INFINITY, 8191},
        },
      pct1[] = {
          {0.0, 0}, {160.0, 2140}, {-160.0, -2140}, {320.0, 4412}, {-320.0, -4412},
      };
    struct adis_config c = base_config(FRAME_RANGE_320, 0, 8191);
    double lsb = frame_range_lsb(FRAME_RANGE_320);
    struct adis *d;
    struct frame_raw f;

    (void)state;
    c.nonlinearity = 10.0 * lsb / 320.0;
    d = make_cfg(&c);
    for (size_t i = 0; i < sizeof lsb10 / sizeof lsb10[0]; i++)
        assert_int_equal(step_counts(d, lsb10[i].rate, &f), lsb10[i].want);
    adis_destroy(d);
    c.nonlinearity = 0.01;
    d = make_cfg(&c);
    for (size_t i = 0; i < sizeof pct1 / sizeof pct1[0]; i++)
        assert_int_equal(step_counts(d, pct1[i].rate, &f), pct1[i].want);
    adis_destroy(d);
}

/*
 * The multiplicative errors act on the physical rate, before SENS_AVG: an alternating
 * +-100 LSB input filtered by M = 1 ([1 2 1]/4 from the third sample) averages to 0 on
 * a plain device, but with asymmetry 20 % the filter sees 110, -90, ... and gives 10.
 */
static void test_adis_errors_before_filter(void **state)
{
    struct adis_config c = base_config(FRAME_RANGE_320, 1, SAT);
    struct adis *d, *plain;
    struct frame_raw f;

    (void)state;
    c.asymmetry = 0.20;
    d = make_cfg(&c);
    plain = make(FRAME_RANGE_320, 1, 25.0);
    for (int k = 0; k < 40; k++) {
        double rate = k % 2 ? -7.326 : 7.326;
        int got = step_counts(d, rate, &f), got_plain = step_counts(plain, rate, &f);

        if (k >= 2) {
            assert_int_equal(got, 10);
            assert_int_equal(got_plain, 0);
        }
    }
    adis_destroy(d);
    adis_destroy(plain);
}

/* GYRO_SCALE: x gyro_scale/2048 after the filter; 0x0FFF is the largest (x1.9995). */
static void test_adis_gyro_scale(void **state)
{
    struct adis_config c = base_config(FRAME_RANGE_320, 0, SAT);
    double lsb = frame_range_lsb(FRAME_RANGE_320);
    struct adis *d;
    struct frame_raw f;

    (void)state;
    c.has_gyro_scale = true;
    c.gyro_scale = 0x0400; /* x0.5 */
    d = make_cfg(&c);
    assert_int_equal(step_counts(d, 102.0 * lsb, &f), 51);
    assert_int_equal(step_counts(d, -102.0 * lsb, &f), -51);
    adis_destroy(d);
    c.gyro_scale = 0x0FFF; /* x4095/2048 */
    d = make_cfg(&c);
    assert_int_equal(step_counts(d, 2048.0 * lsb, &f), 4095);
    assert_int_equal(step_counts(d, -2048.0 * lsb, &f), -4095);
    assert_int_equal(step_counts(d, 1000.0 * lsb, &f), 2000); /* 1999.51 */
    assert_int_equal(step_counts(d, 3000.0 * lsb, &f), SAT);  /* 5998.5: saturates */
    assert_int_equal(f.status, FRAME_ST_OVER_RANGE);
    adis_destroy(d);
    c.gyro_scale = 0; /* x0: the output is stuck at 0 */
    d = make_cfg(&c);
    assert_int_equal(step_counts(d, 4000.0 * lsb, &f), 0);
    adis_destroy(d);
    c.gyro_scale = 0x0C00; /* x1.5, on top of a 10 % scale error: 100 -> 110 -> 165 */
    c.scale_error = 0.10;
    d = make_cfg(&c);
    assert_int_equal(step_counts(d, 7.326, &f), 165);
    adis_destroy(d);
}

/* GYRO_OFF: + gyro_off * 0.018315 deg/s after GYRO_SCALE, whatever the range. */
static void test_adis_gyro_off(void **state)
{
    static const struct {
        unsigned range;
        int off, want;
    } c0[] = {
        {FRAME_RANGE_80, 12, 12},     {FRAME_RANGE_80, -12, -12},   /* 0.21978 deg/s */
        {FRAME_RANGE_80, 1000, 1000}, {FRAME_RANGE_80, 2047, 2046}, /* 37.4908 deg/s */
        {FRAME_RANGE_160, 12, 6},     {FRAME_RANGE_320, 12, 3},     /* 0.219 / 0.07326 */
        {FRAME_RANGE_320, 400, 100},  {FRAME_RANGE_320, -2048, -512},
    };
    double lsb = frame_range_lsb(FRAME_RANGE_320);
    struct frame_raw f;

    (void)state;
    for (size_t i = 0; i < sizeof c0 / sizeof c0[0]; i++) {
        struct adis_config c = base_config(c0[i].range, 0, SAT);
        struct adis *d;

        c.gyro_off = c0[i].off;
        d = make_cfg(&c);
        assert_int_equal(step_counts(d, 0.0, &f), c0[i].want);
        adis_destroy(d);
    }
    {
        struct adis_config c = base_config(FRAME_RANGE_320, 2, SAT);
        struct adis *d;

        c.gyro_off = 400; /* +100 LSB at +-320 */
        c.has_gyro_scale = true;
        c.gyro_scale = 0x0400; /* the offset is not scaled: 100 -> 50 + 100 */
        d = make_cfg(&c);
        assert_int_equal(step_counts(d, 100.0 * lsb, &f), 150);
        assert_int_equal(step_counts(d, 100.0 * lsb, &f), 150);
        adis_destroy(d);
        c.gyro_scale = 0x0800; /* it can saturate: 4300 + 100 > 4368 */
        d = make_cfg(&c);
        assert_int_equal(step_counts(d, 4300.0 * lsb, &f), SAT);
        assert_int_equal(f.status, FRAME_ST_OVER_RANGE);
        assert_int_equal(step_counts(d, 4300.0 * lsb, &f), SAT);
        adis_destroy(d);
    }
}

/*
 * Temperature ramp and tempco, tau0 = 1 s: T_k = 25 + 0.2906 k degC (2 TEMP_OUT LSB per
 * sample) and tempco = 3 lsb / 0.2906 deg/s/degC, so that the bias is exactly 3k LSB at
 * sample k while TEMP_OUT reads 2k. Through M = 2 (two 4-tap boxcars, delay 3 samples) the
 * ramp reads 3(k - 3) from k = 6 on. A negative slope from 45 degC, and tempco without a
 * ramp (a constant bias), and a ramp without tempco (GYRO_OUT untouched).
 */
static void test_adis_tempco_ramp(void **state)
{
    double lsb = frame_range_lsb(FRAME_RANGE_320);
    struct adis_config c = base_config(FRAME_RANGE_320, 0, SAT);
    struct adis *d, *df;
    struct frame_raw f;

    (void)state;
    c.tau0_s = 1.0;
    c.temp_slope_c_per_s = 2.0 * FRAME_TEMP_LSB_C;
    c.tempco_dps_per_c = 3.0 * lsb / (2.0 * FRAME_TEMP_LSB_C);
    d = make_cfg(&c);
    c.filter_m = 2;
    df = make_cfg(&c);
    for (int k = 0; k < 300; k++) {
        int got_f;

        assert_int_equal(step_counts(d, 0.0, &f), 3 * k);
        assert_int_equal(frame_temp_counts(f.temp_out), 2 * k);
        got_f = step_counts(df, 0.0, &f);
        if (k >= 6)
            assert_int_equal(got_f, 3 * (k - 3));
        assert_int_equal(frame_temp_counts(f.temp_out), 2 * k);
    }
    adis_destroy(d);
    adis_destroy(df);

    /* falling from 39.53 degC (TEMP_OUT 100) by one TEMP_OUT LSB per 0.5 s sample */
    c = base_config(FRAME_RANGE_320, 0, SAT);
    c.temp_c = 25.0 + 100.0 * FRAME_TEMP_LSB_C; /* TEMP_OUT 100 */
    c.tau0_s = 0.5;
    c.temp_slope_c_per_s = -2.0 * FRAME_TEMP_LSB_C; /* -1 TEMP_OUT LSB per sample */
    c.tempco_dps_per_c = lsb / FRAME_TEMP_LSB_C;    /* 1 GYRO_OUT LSB per TEMP_OUT LSB */
    d = make_cfg(&c);
    for (int k = 0; k < 300; k++) {
        assert_int_equal(step_counts(d, 0.0, &f), 100 - k);
        assert_int_equal(frame_temp_counts(f.temp_out), 100 - k);
    }
    adis_destroy(d);

    /* tempco at a constant 15 degC: a constant bias of -10 degC * tempco */
    c = base_config(FRAME_RANGE_320, 0, SAT);
    c.temp_c = 15.0;
    c.tempco_dps_per_c = 0.07326; /* 1 LSB per degC */
    d = make_cfg(&c);
    for (int k = 0; k < 5; k++)
        assert_int_equal(step_counts(d, 7.326, &f), 90);
    adis_destroy(d);

    /* a ramp alone moves TEMP_OUT only */
    c = base_config(FRAME_RANGE_320, 0, SAT);
    c.tau0_s = 0.25;
    c.temp_slope_c_per_s = 4.0 * FRAME_TEMP_LSB_C; /* 1 TEMP_OUT LSB per sample */
    d = make_cfg(&c);
    for (int k = 0; k < 50; k++) {
        assert_int_equal(step_counts(d, 7.326, &f), 100);
        assert_int_equal(frame_temp_counts(f.temp_out), k);
    }
    adis_destroy(d);
}

/* ---- configuration --------------------------------------------------------------------- */

static void expect_einval(const struct adis_config *c)
{
    errno = 0;
    assert_null(adis_create(c));
    assert_int_equal(errno, EINVAL);
}

static void test_adis_create_rejects(void **state)
{
    const struct adis_config ok = {
        .range_code = FRAME_RANGE_320, .sat_counts = SAT, .filter_m = 2, .temp_c = 25.0};
    struct adis_config c;
    const unsigned bad_range[] = {0, 3, 5, 8};
    const int bad_sat[] = {0, -1, 8192};
    const double bad_temp[] = {NAN, INFINITY, -INFINITY};

    (void)state;
    expect_einval(NULL);
    for (int i = 0; i < 4; i++) {
        c = ok;
        c.range_code = bad_range[i];
        expect_einval(&c);
    }
    for (int i = 0; i < 3; i++) {
        c = ok;
        c.sat_counts = bad_sat[i];
        expect_einval(&c);
        c = ok;
        c.temp_c = bad_temp[i];
        expect_einval(&c);
    }
    c = ok;
    c.filter_m = 8;
    expect_einval(&c);
    c = ok;
    c.sat_counts = 8191;
    adis_destroy(adis_create(&c));
    adis_destroy(NULL);
    assert_true(adis_lsb(NULL) == 0.0);
}

/* The error model's limits: finite values, |e| < 50 %, |a| < 50 %, NL 0..10 %FS, ... */
static void test_adis_create_rejects_error_model(void **state)
{
    const struct adis_config ok = {
        .range_code = FRAME_RANGE_320, .sat_counts = SAT, .filter_m = 0, .temp_c = 25.0};
    const double bad_f[] = {NAN, INFINITY, -INFINITY};
    struct adis_config c;

    (void)state;
    for (int i = 0; i < 3; i++) {
        c = ok;
        c.tau0_s = 1.0;
        c.temp_slope_c_per_s = bad_f[i];
        expect_einval(&c);
        c = ok;
        c.tau0_s = bad_f[i];
        expect_einval(&c);
        c = ok;
        c.tempco_dps_per_c = bad_f[i];
        expect_einval(&c);
        c = ok;
        c.scale_error = bad_f[i];
        expect_einval(&c);
        c = ok;
        c.asymmetry = bad_f[i];
        expect_einval(&c);
        c = ok;
        c.nonlinearity = bad_f[i];
        expect_einval(&c);
    }
    c = ok;
    c.temp_slope_c_per_s = 0.01; /* a ramp needs the sample period */
    expect_einval(&c);
    c.tau0_s = -1.0;
    expect_einval(&c);
    c.tau0_s = 0.01;
    adis_destroy(make_cfg(&c));
    for (int s = -1; s <= 1; s += 2) {
        c = ok;
        c.scale_error = 0.5 * s;
        expect_einval(&c);
        c.scale_error = 0.499 * s;
        adis_destroy(make_cfg(&c));
        c = ok;
        c.asymmetry = 0.5 * s;
        expect_einval(&c);
        c.asymmetry = 0.499 * s;
        adis_destroy(make_cfg(&c));
        c = ok;
        c.tempco_dps_per_c = 1.0 * s;
        expect_einval(&c);
        c.tempco_dps_per_c = 0.999 * s;
        adis_destroy(make_cfg(&c));
    }
    c = ok;
    c.nonlinearity = -1e-6;
    expect_einval(&c);
    c.nonlinearity = nextafter(0.1, 1.0);
    expect_einval(&c);
    c.nonlinearity = 0.1;
    adis_destroy(make_cfg(&c));
    c = ok;
    c.has_gyro_scale = true;
    c.gyro_scale = 0x1000; /* 13 bits: x2.0 does not fit the register */
    expect_einval(&c);
    c.gyro_scale = 0x0FFF;
    adis_destroy(make_cfg(&c));
    c = ok;
    c.gyro_off = -2049;
    expect_einval(&c);
    c.gyro_off = 2048;
    expect_einval(&c);
    c.gyro_off = -2048;
    adis_destroy(make_cfg(&c));
    c.gyro_off = 2047;
    adis_destroy(make_cfg(&c));
}

/* adis_filter_rate(): the filter alone. M = 0 passes rates through exactly; M = 2 is the
 * cascade of two 4-tap means (a unit step reaches 1 after 2 * 4 - 1 = 7 samples, with the
 * triangular weights 1, 3, 6, 10, 13, 15, 16 / 16 on the way). */
static void test_adis_filter_rate(void **state)
{
    struct adis_config c0 = {.range_code = FRAME_RANGE_320, .sat_counts = 8191, .temp_c = 25.0};
    struct adis_config c2 = c0;
    (void)state;
    c2.filter_m = 2;
    struct adis *d0 = adis_create(&c0), *d2 = adis_create(&c2);
    assert_non_null(d0);
    assert_non_null(d2);
    assert_true(adis_filter_rate(d0, 1.2345) == 1.2345);
    assert_true(adis_filter_rate(d0, -7.5) == -7.5);
    static const double step[] = {1, 3, 6, 10, 13, 15, 16, 16, 16};
    assert_true(adis_filter_rate(d2, 0.0) == 0.0);
    for (size_t k = 0; k < sizeof step / sizeof step[0]; k++)
        assert_rel(adis_filter_rate(d2, 16.0), step[k], 1e-15);
    assert_true(isnan(adis_filter_rate(NULL, 1.0)));
    adis_destroy(d0);
    adis_destroy(d2);
}

/*
 * ANGL_OUT = floor(S lsb tau0 / 0.03663) mod 2^14, S the sum of the output counts: exact
 * integers at +-160 (rate LSB = angle LSB) and +-320 (2 angle LSB) with tau0 = 1/256 s, both
 * signs, through several wraps; within one angle LSB of S lsb tau0 at +-80.
 */
static void test_adis_housekeeping_angle(void **state)
{
    static const struct {
        unsigned range;
        double dps;
        int64_t per; /* angle LSB per count */
    } cases[] = {
        {FRAME_RANGE_160, 10.0, 1}, {FRAME_RANGE_320, 10.0, 2}, {FRAME_RANGE_320, -7.3, 2}};
    struct frame_raw f;
    struct frame_hk h;
    (void)state;

    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        struct adis_config cfg = base_config(cases[c].range, 0, SAT);
        cfg.tau0_s = 1.0 / 256.0;
        struct adis *d = make_cfg(&cfg);
        int64_t sum = 0;
        for (int64_t k = 0; k < 40000; k++) { /* 273 x 40000 / 256 = 42656 LSB: 2 wraps */
            adis_step(d, cases[c].dps, &f);
            sum += frame_gyro_counts(f.gyro_out);
            assert_int_equal(adis_housekeeping(d, true, &h), 0);
            int64_t want = sum * cases[c].per;
            want = (want >= 0 ? want / 256 : -((-want + 255) / 256)) & 0x3FFF; /* floor */
            assert_int_equal(h.angl_out, FRAME_WORD_ND | want);
            assert_int_equal(h.seq, f.seq);
        }
        adis_destroy(d);
    }
    struct adis_config cfg = base_config(FRAME_RANGE_80, 0, SAT);
    cfg.tau0_s = 0.01;
    struct adis *d = make_cfg(&cfg);
    int64_t sum = 0;
    for (int k = 0; k < 1000; k++) { /* 5 deg/s for 10 s: 50 deg, no wrap */
        adis_step(d, 5.0, &f);
        sum += frame_gyro_counts(f.gyro_out);
        adis_housekeeping(d, false, &h);
        double angle = (double)sum * 0.01832 * 0.01;
        assert_false(h.angl_out & FRAME_WORD_ND);
        assert_true(h.angl_out * FRAME_ANGLE_LSB_DEG <= angle + 1e-9);
        assert_true(angle - h.angl_out * FRAME_ANGLE_LSB_DEG < FRAME_ANGLE_LSB_DEG);
    }
    adis_destroy(d);
}

/* SUPPLY_OUT and AUX_ADC counts, the supply STATUS bits (and EA) in every sample. */
static void test_adis_housekeeping_supply(void **state)
{
    static const struct {
        bool has;
        double v;
        uint8_t status;
        unsigned counts;
    } cases[] = {{false, 0.0, 0, 2730},
                 {true, 5.0, 0, 2730},
                 {true, 4.75, 0, 2594},
                 {true, 4.7, FRAME_ST_SUPPLY_LOW, 2566},
                 {true, 5.3, FRAME_ST_SUPPLY_HIGH, 2894},
                 {true, 0.0, FRAME_ST_SUPPLY_LOW, 0}};
    struct frame_raw f;
    struct frame_hk h;
    (void)state;

    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        struct adis_config cfg = base_config(FRAME_RANGE_320, 0, SAT);
        cfg.has_supply = cases[c].has;
        cfg.supply_v = cases[c].v;
        cfg.aux_adc_v = 1.2;
        struct adis *d = make_cfg(&cfg);
        for (int k = 0; k < 3; k++) {
            adis_step(d, 0.0, &f);
            assert_int_equal(f.status, cases[c].status);
            assert_int_equal((f.gyro_out & FRAME_WORD_EA) != 0, cases[c].status != 0);
            adis_housekeeping(d, true, &h);
            assert_int_equal(h.supply_out & 0x0FFF, cases[c].counts);
            assert_int_equal(h.aux_adc & 0x0FFF, 1966); /* 1.2 V / 0.6105 mV = 1965.6 */
            assert_int_equal((h.supply_out & FRAME_WORD_EA) != 0, cases[c].status != 0);
        }
        adis_destroy(d);
    }
    struct adis_config cfg = base_config(FRAME_RANGE_320, 0, SAT);
    cfg.has_supply = true;
    cfg.supply_v = 7.6;
    assert_null(adis_create(&cfg));
    cfg.supply_v = 5.0;
    cfg.aux_adc_v = 2.6;
    assert_null(adis_create(&cfg));
    cfg.aux_adc_v = -0.1;
    assert_null(adis_create(&cfg));
    assert_int_equal(adis_housekeeping(NULL, true, &h), -EINVAL);
}

/* ALM_MAG1/2 on the rate: alarm 1 (STATUS bit 6 here) and EA exactly while |counts x LSB|
 * exceeds its magnitude, alarm 2 likewise; off (0) by default; independent of the
 * over-range bit. +-320 range: 100 deg/s = 1365.0 LSB, 200 deg/s = 2730.0 LSB. */
static void test_adis_magnitude_alarms(void **state)
{
    struct adis_config c = {.range_code = FRAME_RANGE_320, .sat_counts = 4368, .temp_c = 25.0};
    struct frame_raw f;
    static const struct {
        double rate;
        unsigned status;
    } cases[] = {
        {0.0, 0},
        {99.9, 0},
        {-100.5, FRAME_ST_ALARM1},
        {150.0, FRAME_ST_ALARM1},
        {-250.0, FRAME_ST_ALARM1 | FRAME_ST_ALARM2},
        {400.0, FRAME_ST_ALARM1 | FRAME_ST_ALARM2 | FRAME_ST_OVER_RANGE},
        {10.0, 0},
    };
    (void)state;
    c.alarm_dps[0] = 100.0;
    c.alarm_dps[1] = 200.0;
    struct adis *d = adis_create(&c);
    assert_non_null(d);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        adis_step(d, cases[i].rate, &f);
        assert_int_equal(f.status, cases[i].status);
        assert_int_equal((f.gyro_out & FRAME_WORD_EA) != 0, cases[i].status != 0);
    }
    adis_destroy(d);
    c.alarm_dps[0] = c.alarm_dps[1] = 0.0; /* off */
    d = adis_create(&c);
    assert_non_null(d);
    adis_step(d, 300.0, &f);
    assert_int_equal(f.status, 0);
    adis_destroy(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_adis_filter_rate),
        cmocka_unit_test(test_adis_magnitude_alarms),
        cmocka_unit_test(test_adis_quantize_ties_to_even),
        cmocka_unit_test(test_adis_quantize_saturation),
        cmocka_unit_test(test_adis_every_range),
        cmocka_unit_test(test_adis_over_range_flags),
        cmocka_unit_test(test_adis_nd_always_set),
        cmocka_unit_test(test_adis_temp_out),
        cmocka_unit_test(test_adis_seq_wraps),
        cmocka_unit_test(test_adis_filter_m0_passthrough),
        cmocka_unit_test(test_adis_filter_m2_triangle),
        cmocka_unit_test(test_adis_filter_constant_exact),
        cmocka_unit_test(test_adis_filter_recovers_from_inf),
        cmocka_unit_test(test_adis_create_rejects),
        cmocka_unit_test(test_adis_neutral_settings_bit_identical),
        cmocka_unit_test(test_adis_scale_error),
        cmocka_unit_test(test_adis_asymmetry_signs),
        cmocka_unit_test(test_adis_nonlinearity_shape),
        cmocka_unit_test(test_adis_errors_before_filter),
        cmocka_unit_test(test_adis_gyro_scale),
        cmocka_unit_test(test_adis_gyro_off),
        cmocka_unit_test(test_adis_tempco_ramp),
        cmocka_unit_test(test_adis_create_rejects_error_model),
        cmocka_unit_test(test_adis_housekeeping_angle),
        cmocka_unit_test(test_adis_housekeeping_supply),
    };

    gsl_set_error_handler_off();
    return cmocka_run_group_tests(tests, NULL, NULL);
}

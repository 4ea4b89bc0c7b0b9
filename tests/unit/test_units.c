/*
 * test_units.c - unit_parse() and unit_canonical(): every spelling of every kind
 * converted to the canonical unit, and the errors (no number, no unit, wrong kind,
 * NaN/infinity, overflow).
 */
#include "testutil.h"

#include "core/units.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define DEG_PER_RAD 57.29577951308232 /* 180/pi, correctly rounded */
#define TOL         1e-15             /* the conversions are one multiply and one divide */

struct conv {
    const char *text;
    enum unit_kind kind;
    double want;
};

static void check_conversions(const struct conv *c, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        const char *why = NULL;
        double v = -1.0;
        int rc = unit_parse(c[i].text, c[i].kind, &v, &why);
        if (rc != 0) {
            print_error("'%s': rc %d (%s)\n", c[i].text, rc, why ? why : "");
            fail();
        }
        if (!(fabs(v - c[i].want) <= TOL * fabs(c[i].want))) {
            print_error("'%s' = %.17g, want %.17g\n", c[i].text, v, c[i].want);
            fail();
        }
    }
}

#define CHECK(table) check_conversions(table, sizeof table / sizeof table[0])

static void test_units_arw_spellings(void **state)
{
    static const struct conv c[] = {
        {"0.05 deg/sqrt(s)", UNIT_ARW, 0.05},     {"3 deg/sqrt(h)", UNIT_ARW, 0.05},
        {"0.05 deg/s/sqrt(Hz)", UNIT_ARW, 0.05},  {"180 deg/h/sqrt(Hz)", UNIT_ARW, 0.05},
        {"1 rad/sqrt(s)", UNIT_ARW, DEG_PER_RAD}, {"1 rad/s/sqrt(Hz)", UNIT_ARW, DEG_PER_RAD},
    };
    (void)state;
    CHECK(c);
}

static void test_units_rrw_spellings(void **state)
{
    static const struct conv c[] = {
        {"0.01 deg/s/sqrt(s)", UNIT_RRW, 0.01},        {"0.01 deg/s*sqrt(Hz)", UNIT_RRW, 0.01},
        {"1 deg/h/sqrt(h)", UNIT_RRW, 1.0 / 216000.0}, {"216000 deg/h/sqrt(h)", UNIT_RRW, 1.0},
        {"36 deg/h*sqrt(Hz)", UNIT_RRW, 0.01},         {"0.6 deg/s/sqrt(h)", UNIT_RRW, 0.01},
        {"1 rad/s/sqrt(s)", UNIT_RRW, DEG_PER_RAD},    {"1 rad/s*sqrt(Hz)", UNIT_RRW, DEG_PER_RAD},
    };
    (void)state;
    CHECK(c);
}

static void test_units_rate_spellings(void **state)
{
    static const struct conv c[] = {
        {"320 deg/s", UNIT_RATE, 320.0}, {"-0.02 deg/s", UNIT_RATE, -0.02},
        {"36 deg/h", UNIT_RATE, 0.01},   {"1 rad/s", UNIT_RATE, DEG_PER_RAD},
        {"80 dps", UNIT_RATE, 80.0},     {"0 deg/s", UNIT_RATE, 0.0},
    };
    (void)state;
    CHECK(c);
}

static void test_units_ramp_spellings(void **state)
{
    static const struct conv c[] = {
        {"1e-4 deg/s^2", UNIT_RAMP, 1e-4},     {"1e-4 deg/s/s", UNIT_RAMP, 1e-4},
        {"1296 deg/h^2", UNIT_RAMP, 1e-4},     {"1296 deg/h/h", UNIT_RAMP, 1e-4},
        {"1 rad/s^2", UNIT_RAMP, DEG_PER_RAD},
    };
    (void)state;
    CHECK(c);
}

static void test_units_angle_spellings(void **state)
{
    static const struct conv c[] = {
        {"0.006 deg", UNIT_ANGLE, 0.006},
        {"1 rad", UNIT_ANGLE, DEG_PER_RAD},
        {"36 arcsec", UNIT_ANGLE, 0.01},
        {"3 arcmin", UNIT_ANGLE, 0.05},
    };
    (void)state;
    CHECK(c);
}

static void test_units_time_freq_spellings(void **state)
{
    static const struct conv c[] = {
        {"120 s", UNIT_TIME, 120.0},        {"250 ms", UNIT_TIME, 0.25},
        {"25 min", UNIT_TIME, 1500.0},      {"2 h", UNIT_TIME, 7200.0},
        {"1 d", UNIT_TIME, 86400.0},        {"256 Hz", UNIT_FREQ, 256.0},
        {"1.5 kHz", UNIT_FREQ, 1500.0},     {"50 SPS", UNIT_FREQ, 50.0},
        {"25 degC", UNIT_TEMP, 25.0},       {"-40 degC", UNIT_TEMP, -40.0},
        {"500 bit/s", UNIT_BITRATE, 500.0}, {"500 kbit/s", UNIT_BITRATE, 500000.0},
        {"1 Mbit/s", UNIT_BITRATE, 1e6},    {"4368 LSB", UNIT_COUNT_LSB, 4368.0},
    };
    (void)state;
    CHECK(c);
}

/* Blanks anywhere, "hz", UTF-8 degree/sqrt/superscript two, hex and exponent numbers. */
static void test_units_spelling_variants(void **state)
{
    static const struct conv c[] = {
        {"  0.05deg / sqrt( s )  ", UNIT_ARW, 0.05},
        {"256hz", UNIT_FREQ, 256.0},
        {"1.5 khz", UNIT_FREQ, 1500.0},
        {"0.05 rad/s/sqrt(hz)", UNIT_ARW, 0.05 * 180.0 / M_PI},
        {"3 \xc2\xb0/\xe2\x88\x9ah", UNIT_ARW, 0.05},             /* 3 °/√h */
        {"0.01 \xc2\xb0/s/\xe2\x88\x9a(s)", UNIT_RRW, 0.01},      /* 0.01 °/s/√(s) */
        {"1 \xc2\xb0/h/\xe2\x88\x9ah", UNIT_RRW, 1.0 / 216000.0}, /* 1 °/h/√h */
        {"1e-4 \xc2\xb0/s\xc2\xb2", UNIT_RAMP, 1e-4},             /* 1e-4 °/s² */
        {"25 \xc2\xb0"
         "C",
         UNIT_TEMP, 25.0}, /* 25 °C */
        {"0x10 LSB", UNIT_COUNT_LSB, 16.0},
        {"+2.5e1 s", UNIT_TIME, 25.0},
    };
    (void)state;
    CHECK(c);
}

static void expect_error(const char *text, enum unit_kind kind, int want_rc)
{
    const char *why = NULL;
    double v = 42.0;
    int rc = unit_parse(text, kind, &v, &why);

    if (rc != want_rc) {
        print_error("'%s': rc %d, want %d\n", text, rc, want_rc);
        fail();
    }
    assert_non_null(why);
    assert_true(strlen(why) > 0);
    assert_true(v == 42.0); /* untouched on error */
}

static void test_units_wrong_kind_is_edom(void **state)
{
    const char *why = NULL;
    double v;

    (void)state;
    expect_error("0.05 deg/s", UNIT_ARW, -EDOM);
    expect_error("0.05 deg/sqrt(s)", UNIT_RRW, -EDOM);
    expect_error("1 deg", UNIT_RATE, -EDOM);
    expect_error("1 s", UNIT_FREQ, -EDOM);
    expect_error("1 Hz", UNIT_TIME, -EDOM);
    expect_error("25 C", UNIT_TEMP, -EDOM);
    expect_error("1 HZ", UNIT_FREQ, -EDOM);    /* only "Hz" and "hz" */
    expect_error("1 Deg/s", UNIT_RATE, -EDOM); /* case-sensitive otherwise */
    expect_error("1 deg/s xyz", UNIT_RATE, -EDOM);
    /* the explanation shows the canonical unit */
    assert_int_equal(unit_parse("0.05 deg/s", UNIT_ARW, &v, &why), -EDOM);
    assert_non_null(strstr(why, "angle random walk"));
    assert_non_null(strstr(why, "deg/sqrt(s)"));
}

static void test_units_missing_unit_is_edom(void **state)
{
    const char *why = NULL;
    double v;

    (void)state;
    expect_error("1.5", UNIT_TIME, -EDOM);
    expect_error("1.5   ", UNIT_RATE, -EDOM);
    assert_int_equal(unit_parse("1.5", UNIT_ARW, &v, &why), -EDOM);
    assert_non_null(strstr(why, "missing unit"));
}

static void test_units_no_number_is_einval(void **state)
{
    (void)state;
    expect_error("abc", UNIT_RATE, -EINVAL);
    expect_error("", UNIT_RATE, -EINVAL);
    expect_error("   ", UNIT_TIME, -EINVAL);
    expect_error("deg/s", UNIT_RATE, -EINVAL);
    expect_error(". deg", UNIT_ANGLE, -EINVAL);
}

static void test_units_nonfinite_and_overflow_are_erange(void **state)
{
    (void)state;
    expect_error("1e999 deg", UNIT_ANGLE, -ERANGE);
    expect_error("-1e999 deg", UNIT_ANGLE, -ERANGE);
    expect_error("1e-999 deg", UNIT_ANGLE, -ERANGE);
    expect_error("nan deg", UNIT_ANGLE, -ERANGE);
    expect_error("NAN deg", UNIT_ANGLE, -ERANGE);
    expect_error("inf deg/s", UNIT_RATE, -ERANGE);
    expect_error("-infinity deg/s", UNIT_RATE, -ERANGE);
    expect_error("1e308 rad", UNIT_ANGLE, -ERANGE); /* overflows after conversion */
    expect_error("1e308 d", UNIT_TIME, -ERANGE);
}

static void test_units_bad_arguments(void **state)
{
    double v;

    (void)state;
    assert_int_equal(unit_parse(NULL, UNIT_RATE, &v, NULL), -EINVAL);
    assert_int_equal(unit_parse("1 deg/s", UNIT_RATE, NULL, NULL), -EINVAL);
    assert_int_equal(unit_parse("1 deg/s", UNIT_KIND_COUNT, &v, NULL), -EINVAL);
    assert_int_equal(unit_parse("1 deg", UNIT_RATE, &v, NULL), -EDOM); /* why may be NULL */
}

static void test_units_canonical_spellings(void **state)
{
    (void)state;
    assert_string_equal(unit_canonical(UNIT_ARW), "deg/sqrt(s)");
    assert_string_equal(unit_canonical(UNIT_RRW), "deg/s/sqrt(s)");
    assert_string_equal(unit_canonical(UNIT_RATE), "deg/s");
    assert_string_equal(unit_canonical(UNIT_RAMP), "deg/s^2");
    assert_string_equal(unit_canonical(UNIT_ANGLE), "deg");
    assert_string_equal(unit_canonical(UNIT_TIME), "s");
    assert_string_equal(unit_canonical(UNIT_FREQ), "Hz");
    assert_string_equal(unit_canonical(UNIT_TEMP), "degC");
    assert_string_equal(unit_canonical(UNIT_BITRATE), "bit/s");
    assert_string_equal(unit_canonical(UNIT_COUNT_LSB), "LSB");
    assert_null(unit_canonical(UNIT_KIND_COUNT));
}

/* The canonical spelling of every kind parses with factor 1. */
static void test_units_canonical_parses_to_itself(void **state)
{
    (void)state;
    for (int k = 0; k < UNIT_KIND_COUNT; k++) {
        char text[64];
        double v = 0.0;
        snprintf(text, sizeof text, "2.5 %s", unit_canonical((enum unit_kind)k));
        assert_int_equal(unit_parse(text, (enum unit_kind)k, &v, NULL), 0);
        assert_true(v == 2.5);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_units_arw_spellings),
        cmocka_unit_test(test_units_rrw_spellings),
        cmocka_unit_test(test_units_rate_spellings),
        cmocka_unit_test(test_units_ramp_spellings),
        cmocka_unit_test(test_units_angle_spellings),
        cmocka_unit_test(test_units_time_freq_spellings),
        cmocka_unit_test(test_units_spelling_variants),
        cmocka_unit_test(test_units_wrong_kind_is_edom),
        cmocka_unit_test(test_units_missing_unit_is_edom),
        cmocka_unit_test(test_units_no_number_is_einval),
        cmocka_unit_test(test_units_nonfinite_and_overflow_are_erange),
        cmocka_unit_test(test_units_bad_arguments),
        cmocka_unit_test(test_units_canonical_spellings),
        cmocka_unit_test(test_units_canonical_parses_to_itself),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

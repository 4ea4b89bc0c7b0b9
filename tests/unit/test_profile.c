/*
 * test_profile.c - profile_parse() / profile_rate(): every kind with exact values at
 * chosen times (sine at quarter periods), the steps' boundaries, the file profile's
 * interpolation, hold and path rules, describe round trips, and catalogues of bad texts
 * and bad CSV files that must each fail with a message quoting the offending part.
 */
#include "testutil.h"

#include "sim/profile.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define TOL 1e-12

static struct profile *expect_ok(const char *text, const char *base_dir, const char *kind)
{
    char err[PROFILE_ERR_MAX] = "x";
    struct profile *p = NULL;
    int rc = profile_parse(text, base_dir, &p, err, sizeof err);

    if (rc != 0) {
        print_error("profile_parse(\"%s\"): rc %d: %s\n", text ? text : "(null)", rc, err);
        fail();
    }
    assert_non_null(p);
    assert_string_equal(err, "");
    assert_string_equal(profile_kind(p), kind);
    return p;
}

/* Parse must fail with @want_rc and a message containing @want (and @want2 if not NULL). */
static void expect_bad(const char *text, const char *base_dir, int want_rc, const char *want,
                       const char *want2)
{
    char err[PROFILE_ERR_MAX] = "";
    struct profile *sentinel = (struct profile *)&err, *p = sentinel;
    int rc = profile_parse(text, base_dir, &p, err, sizeof err);

    if (rc != want_rc || !strstr(err, want) || (want2 && !strstr(err, want2))) {
        print_error("profile \"%s\": rc %d, message \"%s\"; want rc %d, \"%s\"%s%s%s\n", text, rc,
                    err, want_rc, want, want2 ? " and \"" : "", want2 ? want2 : "",
                    want2 ? "\"" : "");
        fail();
    }
    assert_ptr_equal(p, sentinel); /* untouched on error */
}

/* ---- the kinds ---------------------------------------------------------------------- */

static void test_profile_zero(void **state)
{
    static const char *const texts[] = {"", "zero", "  zero \t", " \t "};
    (void)state;
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        struct profile *p = expect_ok(texts[i], NULL, "zero");
        assert_true(profile_rate(p, 0.0) == 0.0);
        assert_true(profile_rate(p, 123.456) == 0.0);
        assert_true(profile_rate(p, -1.0) == 0.0);
        profile_destroy(p);
    }
    {
        struct profile *p = expect_ok(NULL, NULL, "zero");
        assert_true(profile_rate(p, 1.0) == 0.0);
        profile_destroy(p);
    }
    /* NULL profile: zero, and destroy does nothing */
    assert_string_equal(profile_kind(NULL), "zero");
    assert_true(profile_rate(NULL, 5.0) == 0.0);
    profile_destroy(NULL);
}

static void test_profile_constant_units(void **state)
{
    static const struct {
        const char *text;
        double want;
    } c[] = {
        {"constant 10 deg/s", 10.0},
        {"constant -2.5 deg/s", -2.5},
        {"constant 10deg/s", 10.0},
        {"  constant\t36 deg/h  ", 0.01},
        {"constant 1 rad/s", 180.0 / M_PI},
        {"constant 0 dps", 0.0},
        {"constant 3 °/s", 3.0},
    };
    (void)state;
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        struct profile *p = expect_ok(c[i].text, NULL, "constant");
        assert_rel(profile_rate(p, 0.0), c[i].want, TOL);
        assert_rel(profile_rate(p, 1e6), c[i].want, TOL);
        assert_rel(profile_rate(p, -3.0), c[i].want, TOL);
        profile_destroy(p);
    }
    { /* exact */
        struct profile *p = expect_ok("constant 10 deg/s", NULL, "constant");
        assert_true(profile_rate(p, 7.25) == 10.0);
        profile_destroy(p);
    }
}

static void test_profile_sine_quarter_periods(void **state)
{
    struct profile *p;

    (void)state;
    p = expect_ok("sine 5 deg/s 0.5 Hz", NULL, "sine"); /* period 2 s */
    assert_abs(profile_rate(p, 0.0), 0.0, TOL);
    assert_abs(profile_rate(p, 0.5), 5.0, TOL);
    assert_abs(profile_rate(p, 1.0), 0.0, TOL);
    assert_abs(profile_rate(p, 1.5), -5.0, TOL);
    assert_abs(profile_rate(p, 2.0), 0.0, TOL);
    assert_abs(profile_rate(p, 1000000.5), 5.0, TOL); /* argument reduced: still exact */
    assert_abs(profile_rate(p, -0.5), -5.0, TOL);
    assert_abs(profile_rate(p, 1.0 / 6.0), 5.0 * sin(M_PI / 6.0), TOL);
    profile_destroy(p);

    p = expect_ok("sine 5 deg/s 0.5 Hz phase 90 deg", NULL, "sine");
    assert_abs(profile_rate(p, 0.0), 5.0, TOL);
    assert_abs(profile_rate(p, 0.5), 0.0, TOL);
    assert_abs(profile_rate(p, 1.0), -5.0, TOL);
    assert_abs(profile_rate(p, 1.5), 0.0, TOL);
    profile_destroy(p);

    p = expect_ok("sine 1 rad/s 0.004 kHz phase -1.5707963267948966 rad", NULL, "sine");
    /* f = 4 Hz, quarter period 1/16 s, phase -pi/2: -A cos(2 pi f t) */
    assert_abs(profile_rate(p, 0.0), -180.0 / M_PI, TOL);
    assert_abs(profile_rate(p, 1.0 / 16.0), 0.0, TOL);
    assert_abs(profile_rate(p, 2.0 / 16.0), 180.0 / M_PI, TOL);
    assert_abs(profile_rate(p, 3.0 / 16.0), 0.0, TOL);
    profile_destroy(p);

    p = expect_ok("sine -2 deg/s 1 Hz", NULL, "sine"); /* negative amplitude flips */
    assert_abs(profile_rate(p, 0.25), -2.0, TOL);
    profile_destroy(p);
}

static void test_profile_steps_boundaries_and_hold(void **state)
{
    struct profile *p;

    (void)state;
    p = expect_ok("steps 0 deg/s 10 s, 30 deg/s 20 s, -30 deg/s 20 s", NULL, "steps");
    assert_true(profile_rate(p, -1.0) == 0.0); /* before t = 0: the first rate */
    assert_true(profile_rate(p, 0.0) == 0.0);
    assert_true(profile_rate(p, nextafter(10.0, 0.0)) == 0.0);
    assert_true(profile_rate(p, 10.0) == 30.0); /* the new step starts at its time */
    assert_true(profile_rate(p, 29.999) == 30.0);
    assert_true(profile_rate(p, 30.0) == -30.0);
    assert_true(profile_rate(p, nextafter(50.0, 0.0)) == -30.0);
    assert_true(profile_rate(p, 50.0) == -30.0); /* end of the list: the last value holds */
    assert_true(profile_rate(p, 1e9) == -30.0);
    /* sampled at t_k = k tau0 */
    assert_true(profile_sample(p, 39, 0.25) == 0.0);
    assert_true(profile_sample(p, 40, 0.25) == 30.0);
    assert_true(profile_sample(p, 120, 0.25) == -30.0);
    assert_true(isnan(profile_rate(p, NAN)));
    profile_destroy(p);

    p = expect_ok("steps 1 deg/s 1 min,2 deg/s 500 ms ,  -36 deg/h 2 h", NULL, "steps");
    assert_true(profile_rate(p, 59.0) == 1.0);
    assert_true(profile_rate(p, 60.0) == 2.0);
    assert_true(profile_rate(p, 60.25) == 2.0);
    assert_rel(profile_rate(p, 60.5), -0.01, TOL);
    assert_rel(profile_rate(p, 1e5), -0.01, TOL);
    profile_destroy(p);

    p = expect_ok("steps 7 deg/s 1 s", NULL, "steps"); /* a single step: a constant */
    assert_true(profile_rate(p, 0.0) == 7.0);
    assert_true(profile_rate(p, 5.0) == 7.0);
    profile_destroy(p);

    { /* many steps: binary search agrees with the definition */
        char text[8192] = "steps";
        size_t len = strlen(text);
        for (int i = 0; i < 200; i++)
            len += (size_t)snprintf(text + len, sizeof text - len, "%s %d deg/s 0.5 s",
                                    i ? "," : "", i);
        p = expect_ok(text, NULL, "steps");
        for (int i = 0; i < 200; i++) {
            assert_true(profile_rate(p, 0.5 * i) == (double)i);
            assert_true(profile_rate(p, 0.5 * i + 0.25) == (double)i);
        }
        assert_true(profile_rate(p, 1000.0) == 199.0);
        profile_destroy(p);
    }
}

static void test_profile_describe_round_trip(void **state)
{
    static const char *const texts[] = {
        "zero",
        "constant 0.1 deg/s",
        "constant 1 rad/s",
        "sine 5 deg/s 0.5 Hz",
        "sine 5 deg/s 0.5 Hz phase 90 deg",
        "sine 0.3 rad/s 0.1 kHz phase 1 rad",
        "steps 0 deg/s 10 s, 30 deg/s 20 s, -30 deg/s 20 s",
        "steps 0.1 deg/s 0.1 s, 1 deg/h 1 h",
    };
    static const double ts[] = {0.0, 0.05, 0.1, 0.25, 1.0, 9.99, 10.0, 30.0, 1e4};
    (void)state;
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        char buf[512];
        struct profile *a = expect_ok(texts[i], NULL,
                                      texts[i][0] == 'z'   ? "zero"
                                      : texts[i][1] == 'o' ? "constant"
                                      : texts[i][1] == 'i' ? "sine"
                                                           : "steps");
        struct profile *b;
        int n = profile_describe(a, buf, sizeof buf);
        assert_true(n > 0 && (size_t)n < sizeof buf);
        b = expect_ok(buf, NULL, profile_kind(a));
        for (size_t j = 0; j < sizeof ts / sizeof ts[0]; j++)
            assert_true(profile_rate(a, ts[j]) == profile_rate(b, ts[j]));
        profile_destroy(a);
        profile_destroy(b);
    }
    {
        char buf[128];
        struct profile *p = expect_ok("steps 0 deg/s 10 s, 30 deg/s 20 s", NULL, "steps");
        profile_describe(p, buf, sizeof buf);
        assert_string_equal(buf, "steps 0 deg/s 10 s, 30 deg/s 20 s");
        assert_int_equal(profile_describe(p, buf, 8),
                         (int)strlen("steps 0 deg/s 10 s, 30 deg/s 20 s"));
        assert_string_equal(buf, "steps 0");
        profile_destroy(p);
        p = expect_ok("sine 5 deg/s 0.5 Hz phase 90 deg", NULL, "sine");
        profile_describe(p, buf, sizeof buf);
        assert_string_equal(buf, "sine 5 deg/s 0.5 Hz phase 90 deg");
        profile_destroy(p);
        profile_describe(NULL, buf, sizeof buf);
        assert_string_equal(buf, "zero");
    }
}

/* ---- the file profile --------------------------------------------------------------- */

struct tmpdir {
    char path[64];
};

static void tmpdir_make(struct tmpdir *d)
{
    strcpy(d->path, "/tmp/gb_profile_XXXXXX");
    assert_non_null(mkdtemp(d->path));
}

static void write_file(const struct tmpdir *d, const char *name, const char *text, size_t len)
{
    char path[256];
    FILE *f;

    snprintf(path, sizeof path, "%s/%s", d->path, name);
    f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, len, f), len);
    assert_int_equal(fclose(f), 0);
}

static void remove_file(const struct tmpdir *d, const char *name)
{
    char path[256];
    snprintf(path, sizeof path, "%s/%s", d->path, name);
    assert_int_equal(remove(path), 0);
}

#define TT_CSV                                                                                     \
    "# turntable schedule\n"                                                                       \
    "time_s,rate_dps\n"                                                                            \
    "0,0\n"                                                                                        \
    " 1 , 10 \n"                                                                                   \
    "\n"                                                                                           \
    "3,-10 # reverse\r\n"                                                                          \
    "5,-10\n"

static void check_tt(const struct profile *p)
{
    assert_true(profile_rate(p, -1.0) == 0.0); /* before the first point: the first rate */
    assert_true(profile_rate(p, 0.0) == 0.0);
    assert_abs(profile_rate(p, 0.5), 5.0, TOL);
    assert_abs(profile_rate(p, 0.25), 2.5, TOL);
    assert_true(profile_rate(p, 1.0) == 10.0); /* exact at the points */
    assert_abs(profile_rate(p, 2.0), 0.0, TOL);
    assert_abs(profile_rate(p, 2.5), -5.0, TOL);
    assert_true(profile_rate(p, 3.0) == -10.0);
    assert_true(profile_rate(p, 4.0) == -10.0);
    assert_true(profile_rate(p, 5.0) == -10.0);
    assert_true(profile_rate(p, 1e6) == -10.0); /* after the last point: held */
    assert_abs(profile_sample(p, 3, 0.25), 7.5, TOL);
    assert_true(isnan(profile_rate(p, NAN)));
}

static void test_profile_file_interpolation_hold_and_paths(void **state)
{
    struct tmpdir d;
    char text[256], buf[256], base_slash[80];
    struct profile *p;

    (void)state;
    tmpdir_make(&d);
    write_file(&d, "tt.csv", TT_CSV, strlen(TT_CSV));
    write_file(&d, "my tt.csv", TT_CSV, strlen(TT_CSV));
    write_file(&d, "one.csv", "2,7\n", 4);
    write_file(&d, "nohdr.csv", "0,1\n10,2", 8); /* no header, no final newline */

    p = expect_ok("file tt.csv", d.path, "file"); /* relative to the base directory */
    check_tt(p);
    profile_describe(p, buf, sizeof buf);
    snprintf(text, sizeof text, "file %s/tt.csv (4 points, 0 s to 5 s)", d.path);
    assert_string_equal(buf, text);
    profile_destroy(p);

    snprintf(base_slash, sizeof base_slash, "%s/", d.path); /* a trailing '/' is fine */
    p = expect_ok("  file   tt.csv  ", base_slash, "file");
    check_tt(p);
    profile_describe(p, buf, sizeof buf);
    assert_null(strstr(buf, "//"));
    profile_destroy(p);

    snprintf(text, sizeof text, "file %s/tt.csv", d.path); /* absolute: base ignored */
    p = expect_ok(text, "/nonexistent", "file");
    check_tt(p);
    profile_destroy(p);

    p = expect_ok("file \"my tt.csv\"", d.path, "file"); /* quoted, with a blank */
    check_tt(p);
    profile_destroy(p);

    p = expect_ok("file one.csv", d.path, "file"); /* one point: a constant */
    assert_true(profile_rate(p, -5.0) == 7.0);
    assert_true(profile_rate(p, 2.0) == 7.0);
    assert_true(profile_rate(p, 50.0) == 7.0);
    profile_destroy(p);

    p = expect_ok("file nohdr.csv", d.path, "file");
    assert_abs(profile_rate(p, 5.0), 1.5, TOL);
    assert_true(profile_rate(p, 10.0) == 2.0);
    profile_destroy(p);

    assert_int_equal(chdir(d.path), 0); /* NULL / "" base: the current directory */
    p = expect_ok("file tt.csv", NULL, "file");
    check_tt(p);
    profile_destroy(p);
    p = expect_ok("file tt.csv", "", "file");
    check_tt(p);
    profile_destroy(p);
    assert_int_equal(chdir("/"), 0);

    remove_file(&d, "tt.csv");
    remove_file(&d, "my tt.csv");
    remove_file(&d, "one.csv");
    remove_file(&d, "nohdr.csv");
    assert_int_equal(rmdir(d.path), 0);
}

static void test_profile_file_errors_name_file_and_line(void **state)
{
    static const struct {
        const char *csv;
        size_t len; /* 0: strlen */
        int line;   /* 0: no line */
        const char *want;
    } c[] = {
        {"0,0\n1,1\n1,2\n", 0, 3, "time 1 s is not after the previous point's 1 s"},
        {"0,0\n2,1\n1,2\n", 0, 3, "is not after"},
        {"time,rate\n0,0\nabc,1\n", 0, 3, "expected time_s,rate_dps, found 'abc,1'"},
        {"0,0\n1,x\n", 0, 2, "expected time_s,rate_dps"},
        {"0,0\n1,1,2\n", 0, 2, "found '1,1,2'"},
        {"0,0\n1;2\n", 0, 2, "expected time_s,rate_dps"},
        {"0,0\n1\n", 0, 2, "expected time_s,rate_dps"},
        {"0,nan\n", 0, 1, "rate 'nan' is not a finite number"},
        {"# c\n0,1\ninf,2\n", 0, 3, "time 'inf' is not a finite number"},
        {"0,1e999\n", 0, 1, "not a finite number"},
        {"h1\nh2\n0,0\n", 0, 2, "found 'h2'"}, /* one header line only */
        {"0,0\nh\n", 0, 2, "found 'h'"},       /* a header only before the points */
        {"0,0\n1,1\0\n", 8, 2, "NUL byte"},
        {"", 0, 0, "no points"},
        {"# nothing\ntime_s,rate_dps\n\n", 0, 0, "no points"},
    };
    struct tmpdir d;

    (void)state;
    tmpdir_make(&d);
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
        char where[128];
        write_file(&d, "bad.csv", c[i].csv, c[i].len ? c[i].len : strlen(c[i].csv));
        if (c[i].line)
            snprintf(where, sizeof where, "%s/bad.csv:%d: ", d.path, c[i].line);
        else
            snprintf(where, sizeof where, "%s/bad.csv: ", d.path);
        expect_bad("file bad.csv", d.path, -EINVAL, where, c[i].want);
        remove_file(&d, "bad.csv");
    }
    {
        char want[128];
        snprintf(want, sizeof want, "cannot open '%s/missing.csv'", d.path);
        expect_bad("file missing.csv", d.path, -ENOENT, want, "No such file");
        expect_bad("file tt.csv", "/nonexistent/dir", -ENOENT, "'/nonexistent/dir/tt.csv'", NULL);
        expect_bad("file .", d.path, -EISDIR, "a directory, not a file",
                   NULL); /* refused at open */
    }
    assert_int_equal(rmdir(d.path), 0);
}

/* ---- the bad-text catalogue --------------------------------------------------------- */

static const struct {
    const char *text;
    const char *want;  /* in the message */
    const char *want2; /* also, or NULL */
} bad_texts[] = {
    /* unknown kind */
    {"ramp 1 deg/s^2", "unknown profile kind 'ramp'", "zero, constant, sine, steps or file"},
    {"Constant 10 deg/s", "unknown profile kind 'Constant'", NULL},
    {"constant10 deg/s", "unknown profile kind 'constant10'", NULL},
    {"zero 1 deg/s", "zero: unexpected '1 deg/s'", NULL},
    /* constant */
    {"constant", "constant: rate missing", "10 deg/s"},
    {"constant 10", "rate '10': missing unit for a rate", NULL},
    {"constant 10 Hz", "rate '10 Hz': unknown unit for a rate", NULL},
    {"constant 10 deg/s^2", "rate '10 deg/s^2'", NULL},
    {"constant ten deg/s", "expected a number and a unit, found 'ten'", NULL},
    {"constant nan deg/s", "rate 'nan deg/s'", "not finite"},
    {"constant NaN deg/s", "rate 'NaN deg/s'", "not finite"},
    {"constant inf deg/s", "rate 'inf deg/s'", "not finite"},
    {"constant 1e999 deg/s", "rate '1e999 deg/s'", "out of range"},
    {"constant 10 deg/s 5 s", "constant: unexpected '5 s'", NULL},
    {"constant 10 deg / s", "rate '10 deg'", NULL}, /* a unit is one word */
    /* sine */
    {"sine 5 deg/s 0 Hz", "sine: frequency '0 Hz' must be > 0", NULL},
    {"sine 5 deg/s -0.5 Hz", "sine: frequency '-0.5 Hz' must be > 0", NULL},
    {"sine 5 deg/s", "sine: frequency missing", NULL},
    {"sine 5 deg/s 1 s", "frequency '1 s': unknown unit for a frequency", NULL},
    {"sine 5 deg/s 0.5", "frequency '0.5': missing unit", NULL},
    {"sine 5 Hz 0.5 Hz", "amplitude '5 Hz': unknown unit for a rate", NULL},
    {"sine nan deg/s 1 Hz", "amplitude 'nan deg/s'", "not finite"},
    {"sine 5 deg/s nan Hz", "frequency 'nan Hz'", "not finite"},
    {"sine 5 deg/s 1 Hz phase", "sine: phase missing", NULL},
    {"sine 5 deg/s 1 Hz phase 90", "phase '90': missing unit for an angle", NULL},
    {"sine 5 deg/s 1 Hz phase 90 s", "phase '90 s': unknown unit for an angle", NULL},
    {"sine 5 deg/s 1 Hz phase inf deg", "phase 'inf deg'", "not finite"},
    {"sine 5 deg/s 1 Hz 90 deg", "sine: unexpected '90 deg'", NULL},
    {"sine 5 deg/s 1 Hz [phase 90 deg]", "sine: unexpected '[phase 90 deg]'", NULL},
    /* steps */
    {"steps", "steps: step 1 rate missing", NULL},
    {"steps 0 deg/s -10 s", "steps: step 1 duration '-10 s' must be > 0", NULL},
    {"steps 0 deg/s 10 s, 5 deg/s 0 s", "steps: step 2 duration '0 s' must be > 0", NULL},
    {"steps 0 deg/s 10 s, 30 deg/s", "steps: step 2 duration missing", NULL},
    {"steps 0 deg/s 10 s,", "nothing after the last ','", NULL},
    {"steps 0 deg/s 10 s,, 1 deg/s 1 s", "step 2 rate: expected a number and a unit", NULL},
    {"steps 0 deg/s 10", "step 1 duration '10': missing unit for a time", NULL},
    {"steps 0 deg/s 10 Hz", "step 1 duration '10 Hz': unknown unit for a time", NULL},
    {"steps 0 s 10 s", "step 1 rate '0 s': unknown unit for a rate", NULL},
    {"steps 0 deg/s 10 s 5 deg/s 1 s", "expected ',' or the end, found '5 deg/s 1 s'", NULL},
    {"steps nan deg/s 10 s", "step 1 rate 'nan deg/s'", "not finite"},
    {"steps 1 deg/s nan s", "step 1 duration 'nan s'", "not finite"},
    {"steps 1 deg/s 1e308 s, 2 deg/s 1e308 s", "total duration overflows", NULL},
    /* file (syntax only; file contents are tested above) */
    {"file", "file: missing path", NULL},
    {"file   ", "file: missing path", NULL},
    {"file \"x.csv", "file: no closing '\"'", NULL},
    {"file \"\"", "file: missing path", NULL},
    {"file a\"b.csv", "stray '\"'", NULL},
};

static void test_profile_bad_catalogue_is_einval_with_message(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof bad_texts / sizeof bad_texts[0]; i++)
        expect_bad(bad_texts[i].text, "/tmp", -EINVAL, bad_texts[i].want, bad_texts[i].want2);
}

static void test_profile_api_edges(void **state)
{
    char err[PROFILE_ERR_MAX];
    struct profile *p = NULL;

    (void)state;
    assert_int_equal(profile_parse("zero", NULL, NULL, err, sizeof err), -EINVAL);
    /* NULL or tiny err buffers are fine */
    assert_int_equal(profile_parse("ramp", NULL, &p, NULL, 0), -EINVAL);
    assert_null(p);
    assert_int_equal(profile_parse("ramp", NULL, &p, err, 1), -EINVAL);
    assert_string_equal(err, "");
    assert_int_equal(profile_parse("constant 1 deg/s", NULL, &p, NULL, 0), 0);
    assert_true(profile_rate(p, 0.0) == 1.0);
    profile_destroy(p);
    { /* a long offending word is quoted, shortened */
        char text[400];
        memset(text, 'x', sizeof text - 1);
        text[sizeof text - 1] = '\0';
        assert_int_equal(profile_parse(text, NULL, &p, err, sizeof err), -EINVAL);
        assert_non_null(strstr(err, "unknown profile kind 'xxxx"));
        assert_true(strlen(err) < 120);
        memcpy(text, "constant 1", 10);
        assert_int_equal(profile_parse(text, NULL, &p, err, sizeof err), -EINVAL);
        assert_non_null(strstr(err, "too long"));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_profile_zero),
        cmocka_unit_test(test_profile_constant_units),
        cmocka_unit_test(test_profile_sine_quarter_periods),
        cmocka_unit_test(test_profile_steps_boundaries_and_hold),
        cmocka_unit_test(test_profile_describe_round_trip),
        cmocka_unit_test(test_profile_file_interpolation_hold_and_paths),
        cmocka_unit_test(test_profile_file_errors_name_file_and_line),
        cmocka_unit_test(test_profile_bad_catalogue_is_einval_with_message),
        cmocka_unit_test(test_profile_api_edges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * test_input.c - input_read(): CSV and raw little-endian records in every format and unit,
 * the exact counts path (LSB values kept as identical int16 counts) and its fall-back to
 * rates beyond the 14-bit range, column selection for each separator, headers, comments,
 * CRLF and byte-order marks, the sample bound, columns by header name or asked for, missing
 * values and time-column gaps as lost samples, decimal commas, a --rate the time column
 * contradicts, absurd values and wrong raw formats, and a catalogue of hostile inputs that must
 * each fail with the right error and a message naming the file and the line (or the byte
 * offset or sample index).
 */
#include "testutil.h"

#include "analysis/input.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define LSB 0.07326

static struct input_options opts(enum input_format fmt, enum input_unit unit, double lsb,
                                 unsigned column)
{
    struct input_options o;

    input_options_default(&o);
    o.format = fmt;
    o.unit = unit;
    o.lsb_dps = lsb;
    o.column = column;
    return o;
}

/* Read @len bytes of @data (a copy in an fmemopen stream, a temporary file when empty). */
static int read_bytes(const void *data, size_t len, const char *name, const struct input_options *o,
                      struct input_record *rec, char *err, size_t errsz)
{
    void *copy = malloc(len ? len : 1);
    FILE *f;
    int r;

    assert_non_null(copy);
    memcpy(copy, data, len);
    f = len ? fmemopen(copy, len, "r") : tmpfile();
    assert_non_null(f);
    r = input_read(f, name, o, rec, err, errsz);
    fclose(f);
    free(copy);
    return r;
}

static int read_text(const char *text, const struct input_options *o, struct input_record *rec,
                     char *err)
{
    return read_bytes(text, strlen(text), "data.csv", o, rec, err, INPUT_ERR_MAX);
}

static void expect_ok(const char *text, const struct input_options *o, struct input_record *rec)
{
    char err[INPUT_ERR_MAX] = "x";
    int r = read_text(text, o, rec, err);

    if (r != 0) {
        print_error("input_read: rc %d: %s\n", r, err);
        fail();
    }
    assert_string_equal(err, "");
}

/* ---- names ---------------------------------------------------------------------------- */

static void test_input_parse_unit_and_format(void **state)
{
    static const struct {
        const char *s;
        enum input_unit u;
    } units[] = {{"deg/s", INPUT_DEG_S}, {"dps", INPUT_DEG_S}, {"rad/s", INPUT_RAD_S},
                 {"deg/h", INPUT_DEG_H}, {"LSB", INPUT_LSB},   {"lsb", INPUT_LSB},
                 {"1", INPUT_ONE}};
    static const char *const formats[] = {"csv", "s16", "s32", "f32", "f64"};
    static const char *const bad[] = {"", "deg", "Deg/s", "deg/s ", "rad", "LSBs", "CSV", "u16"};
    enum input_unit u = INPUT_DEG_H;
    enum input_format f = INPUT_F64;

    (void)state;
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++) {
        assert_int_equal(input_parse_unit(units[i].s, &u), 0);
        assert_int_equal(u, units[i].u);
    }
    for (size_t i = 0; i < sizeof formats / sizeof formats[0]; i++) {
        assert_int_equal(input_parse_format(formats[i], &f), 0);
        assert_int_equal(f, (enum input_format)i);
        assert_string_equal(input_format_name(f), formats[i]);
    }
    u = INPUT_RAD_S;
    f = INPUT_S32;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(input_parse_unit(bad[i], &u), -EINVAL);
        assert_int_equal(input_parse_format(bad[i], &f), -EINVAL);
    }
    assert_int_equal(u, INPUT_RAD_S); /* untouched on error */
    assert_int_equal(f, INPUT_S32);
    assert_int_equal(input_parse_unit(NULL, &u), -EINVAL);
    assert_int_equal(input_parse_format(NULL, &f), -EINVAL);
    assert_string_equal(input_unit_name(INPUT_DEG_H), "deg/h");
    assert_string_equal(input_unit_name(INPUT_LSB), "LSB");
    assert_string_equal(input_unit_name(INPUT_ONE), "1"); /* dimensionless (--unit 1) */
    assert_null(input_unit_name((enum input_unit)5));
    assert_null(input_format_name((enum input_format)5));
}

/* ---- CSV values and units ---------------------------------------------------------------- */

static void test_input_csv_deg_s_values_exact(void **state)
{
    static const char text[] = "0.5\n-1.25\n1e-3\n+2\n0.1\n-0\n";
    static const double want[] = {0.5, -1.25, 1e-3, 2.0, 0.1, -0.0};
    struct input_options o = opts(INPUT_CSV, INPUT_DEG_S, 0.0, 1);
    struct input_record rec;

    (void)state;
    expect_ok(text, &o, &rec);
    assert_null(rec.counts);
    assert_non_null(rec.rate);
    assert_int_equal(rec.n, 6);
    for (size_t i = 0; i < 6; i++)
        assert_true(rec.rate[i] == want[i]);
    assert_int_equal(rec.lines, 6);
    assert_int_equal(rec.skipped, 0);
    assert_int_equal(rec.header_line, 0);
    assert_int_equal(rec.bytes, sizeof text - 1);
    assert_true(rec.lsb_dps == 0.0); /* resolution unknown */
    input_record_free(&rec);
    assert_null(rec.rate);
    assert_int_equal(rec.n, 0);
    input_record_free(&rec); /* twice is fine */
    input_record_free(NULL);
}

static void test_input_csv_units_convert(void **state)
{
    struct input_options o = opts(INPUT_CSV, INPUT_DEG_H, 0.0, 1);
    struct input_record rec;

    (void)state;
    expect_ok("3600\n36\n-7200\n", &o, &rec);
    assert_true(rec.rate[0] == 1.0);
    assert_true(rec.rate[1] == 36.0 / 3600.0);
    assert_true(rec.rate[2] == -2.0);
    input_record_free(&rec);

    o = opts(INPUT_CSV, INPUT_RAD_S, 0.001, 1); /* a resolution is passed on */
    expect_ok("3.141592653589793\n1\n-0.5\n", &o, &rec);
    assert_rel(rec.rate[0], 180.0, 1e-15);
    assert_true(rec.rate[1] == 1.0 * 180.0 / M_PI);
    assert_true(rec.rate[2] == -0.5 * 180.0 / M_PI);
    assert_true(rec.lsb_dps == 0.001);
    input_record_free(&rec);

    o = opts(INPUT_CSV, INPUT_DEG_S, 0.0, 1);
    expect_ok("1.5\n", &o, &rec);
    assert_true(rec.rate[0] == 1.5);
    input_record_free(&rec);
}

/* LSB values inside -8191..8191: identical int16 counts, no rates. */
static void test_input_lsb_counts_identical(void **state)
{
    enum { N = 10000 };
    int16_t *want = malloc(N * sizeof *want);
    char *text = malloc(N * 8 + 1);
    struct input_options o = opts(INPUT_CSV, INPUT_LSB, LSB, 1);
    struct input_record rec;
    size_t len = 0;

    (void)state;
    assert_non_null(want);
    assert_non_null(text);
    srand(7);
    for (size_t i = 0; i < N; i++) {
        want[i] = (int16_t)(rand() % 16383 - 8191);
        if (i < 4)
            want[i] = (int16_t)(i % 2 ? -8191 : 8191);
        len += (size_t)sprintf(text + len, "%d\n", want[i]);
    }
    expect_ok(text, &o, &rec);
    assert_null(rec.rate);
    assert_non_null(rec.counts);
    assert_int_equal(rec.n, N);
    assert_memory_equal(rec.counts, want, N * sizeof *want);
    assert_true(rec.lsb_dps == LSB);
    input_record_free(&rec);
    /* integral spellings of integers are integers */
    expect_ok("12.0\n1e3\n-0\n+5\n-8.191e3\n", &o, &rec);
    assert_non_null(rec.counts);
    assert_int_equal(rec.counts[0], 12);
    assert_int_equal(rec.counts[1], 1000);
    assert_int_equal(rec.counts[2], 0);
    assert_int_equal(rec.counts[3], 5);
    assert_int_equal(rec.counts[4], -8191);
    input_record_free(&rec);
    free(text);
    free(want);
}

/*
 * 9000 LSB (beyond the 14-bit range, e.g. a 16-bit device): not an error; the whole record
 * becomes rates = value * lsb, the counts already read included.
 */
static void test_input_lsb_9000_takes_the_rate_path(void **state)
{
    static const double v[] = {1, -2, 8191, 9000, 3, -8192};
    struct input_options o = opts(INPUT_CSV, INPUT_LSB, LSB, 1);
    struct input_record rec;

    (void)state;
    expect_ok("1\n-2\n8191\n9000\n3\n-8192\n", &o, &rec);
    assert_null(rec.counts);
    assert_non_null(rec.rate);
    assert_int_equal(rec.n, 6);
    for (size_t i = 0; i < 6; i++)
        assert_true(rec.rate[i] == v[i] * LSB);
    assert_true(rec.lsb_dps == LSB);
    input_record_free(&rec);
    /* first value already outside: straight to rates */
    expect_ok("-8192\n0\n", &o, &rec);
    assert_null(rec.counts);
    assert_true(rec.rate[0] == -8192 * LSB && rec.rate[1] == 0.0);
    input_record_free(&rec);
}

/* ---- columns and separators --------------------------------------------------------- */

static void check_columns(const char *text, const double *want, unsigned ncol)
{
    for (unsigned c = 1; c <= ncol; c++) {
        struct input_options o = opts(INPUT_CSV, INPUT_DEG_S, 0.0, c);
        struct input_record rec;
        expect_ok(text, &o, &rec);
        assert_int_equal(rec.n, 2);
        assert_true(rec.rate[0] == want[c - 1]);
        assert_true(rec.rate[1] == want[c - 1 + ncol]);
        input_record_free(&rec);
    }
}

static void test_input_columns_every_separator(void **state)
{
    static const double w3[] = {0.0, 1.5, -2.0, 0.5, 2.5, -3.0};

    (void)state;
    check_columns("0,1.5,-2\n0.5,2.5,-3\n", w3, 3);
    check_columns("0;1.5;-2\n0.5;2.5;-3\n", w3, 3);
    check_columns("0\t1.5\t-2\n0.5\t2.5\t-3\n", w3, 3);
    check_columns("0   1.5  -2\n  0.5 2.5\t-3   \n", w3, 3);     /* runs of blanks */
    check_columns("0 \t 1.5\t-2 \n0.5\t 2.5 \t-3\n", w3, 3);     /* tab fields trimmed */
    check_columns("time rate x\n0;1.5;-2\n0.5;2.5;-3\n", w3, 3); /* data line's sep */
    check_columns("0 , 1.5,\t-2 \n0.5 ,2.5 , -3\n", w3, 3);      /* fields trimmed */
    check_columns("t;x;y\n0;1.5;-2\n0.5;2.5;-3\n", w3, 3);       /* with a header */
    {
        /* empty fields count as columns with a separator; ',' wins over blanks */
        static const double w[] = {7.0, 8.0};
        struct input_options o = opts(INPUT_CSV, INPUT_DEG_S, 0.0, 3);
        struct input_record rec;
        expect_ok("1,,7\n2,  ,8\n", &o, &rec);
        assert_true(rec.rate[0] == w[0] && rec.rate[1] == w[1]);
        input_record_free(&rec);
    }
    {
        /* column 0: the only numeric column (a time column by name is not a candidate) */
        struct input_options o = opts(INPUT_CSV, INPUT_DEG_S, 0.0, 0);
        struct input_record rec;
        expect_ok("4\n", &o, &rec);
        assert_true(rec.rate[0] == 4.0 && rec.column == 1);
        input_record_free(&rec);
        expect_ok("t;rate\n0;4\n1;5\n", &o, &rec);
        assert_true(rec.rate[0] == 4.0 && rec.column == 2 && rec.time_column == 1);
        assert_string_equal(rec.column_name, "rate");
        assert_string_equal(rec.time_name, "t");
        input_record_free(&rec);
        expect_ok("2024-05-01T10:00:00 4\n", &o, &rec); /* one numeric field of two */
        assert_true(rec.rate[0] == 4.0 && rec.column == 2);
        input_record_free(&rec);
    }
}

static void test_input_header_comments_crlf_bom(void **state)
{
    struct input_options o = opts(INPUT_CSV, INPUT_DEG_S, 0.0, 2);
    struct input_record rec;

    (void)state;
    expect_ok("\xef\xbb\xbf# logger v1\r\n\r\ntime [s],rate [deg/s]\r\n  # note\r\n0.0,1.5\r\n"
              " \t \r\n0.1,2.5",
              &o, &rec);
    assert_int_equal(rec.n, 2);
    assert_true(rec.rate[0] == 1.5 && rec.rate[1] == 2.5);
    assert_int_equal(rec.lines, 7); /* the last line has no '\n' */
    assert_int_equal(rec.skipped, 5);
    assert_int_equal(rec.header_line, 3);
    input_record_free(&rec);
    /* a header with fewer fields than the data lines (',' files: a decimal comma, refused) */
    expect_ok("rate\n1;2\n3;4\n", &o, &rec);
    assert_int_equal(rec.header_line, 1);
    assert_true(rec.rate[0] == 2.0 && rec.rate[1] == 4.0);
    input_record_free(&rec);
    /* a numeric first line is data */
    o.column = 1;
    expect_ok("1\n2\n", &o, &rec);
    assert_int_equal(rec.header_line, 0);
    assert_int_equal(rec.n, 2);
    input_record_free(&rec);
    /* BOM before a number; a last line of exactly INPUT_LINE_MAX bytes plus CRLF */
    expect_ok("\xef\xbb\xbf"
              "5\n",
              &o, &rec);
    assert_true(rec.rate[0] == 5.0);
    input_record_free(&rec);
    {
        char *t = malloc(INPUT_LINE_MAX + 8);
        assert_non_null(t);
        memset(t, '1', INPUT_LINE_MAX);
        t[0] = '#';
        strcpy(t + INPUT_LINE_MAX, "\r\n3\n");
        expect_ok(t, &o, &rec);
        assert_int_equal(rec.n, 1);
        assert_int_equal(rec.skipped, 1);
        input_record_free(&rec);
        free(t);
    }
}

/* ---- raw ---------------------------------------------------------------------------- */

static void test_input_raw_every_format_little_endian(void **state)
{
    static const unsigned char s16[] = {0x01, 0x00, 0xff, 0xff, 0x00, 0x80, 0xff, 0x1f};
    static const unsigned char s32[] = {0xff, 0xff, 0xff, 0x7f, 0x00, 0x00,
                                        0x00, 0x80, 0x10, 0x00, 0x00, 0x00};
    static const unsigned char f32[] = {0x00, 0x00, 0xc0, 0x3f, 0x00, 0x00, 0x80, 0xbe};
    static const unsigned char f64[] = {0, 0, 0, 0, 0, 0,    0x00, 0xc0,  /* -2 */
                                        0, 0, 0, 0, 0, 0x20, 0xac, 0x40}; /* 3600 */
    struct input_options o = opts(INPUT_S16, INPUT_DEG_S, 0.0, 1);
    struct input_record rec;
    char err[INPUT_ERR_MAX];

    (void)state;
    assert_int_equal(read_bytes(s16, sizeof s16, "d.bin", &o, &rec, err, sizeof err), 0);
    assert_int_equal(rec.n, 4);
    assert_null(rec.counts); /* a physical unit: rates */
    assert_true(rec.rate[0] == 1 && rec.rate[1] == -1 && rec.rate[2] == -32768 &&
                rec.rate[3] == 8191);
    assert_int_equal(rec.bytes, 8);
    assert_int_equal(rec.lines, 0);
    input_record_free(&rec);

    /* 2^31 deg/s would be absurd for a rate: LSB 2^-15 deg/s, exact products */
    o = opts(INPUT_S32, INPUT_LSB, 0x1p-15, 1);
    assert_int_equal(read_bytes(s32, sizeof s32, "d.bin", &o, &rec, err, sizeof err), 0);
    assert_true(rec.rate[0] == 2147483647.0 * 0x1p-15 && rec.rate[1] == -65536.0 &&
                rec.rate[2] == 16.0 * 0x1p-15);
    input_record_free(&rec);

    o = opts(INPUT_F32, INPUT_RAD_S, 0.0, 1);
    assert_int_equal(read_bytes(f32, sizeof f32, "d.bin", &o, &rec, err, sizeof err), 0);
    assert_true(rec.rate[0] == 1.5 * 180.0 / M_PI && rec.rate[1] == -0.25 * 180.0 / M_PI);
    input_record_free(&rec);

    o = opts(INPUT_F64, INPUT_DEG_H, 0.0, 1);
    assert_int_equal(read_bytes(f64, sizeof f64, "d.bin", &o, &rec, err, sizeof err), 0);
    assert_true(rec.rate[0] == -2.0 / 3600.0 && rec.rate[1] == 1.0);
    input_record_free(&rec);
}

static void test_input_raw_lsb_counts_and_rates(void **state)
{
    static const unsigned char s16[] = {0x01, 0x00, 0xff, 0xff, 0xff, 0x1f, 0x01, 0xe0};
    static const unsigned char s16_wide[] = {0x01, 0x00, 0x00, 0x80};              /* 1, -32768 */
    static const unsigned char s32[] = {0xf6, 0xff, 0xff, 0xff, 0x28, 0x23, 0, 0}; /* -10, 9000 */
    static const unsigned char f64[] = {0, 0, 0, 0, 0, 0, 0x14, 0x40};             /* 5.0 */
    struct input_options o = opts(INPUT_S16, INPUT_LSB, LSB, 1);
    struct input_record rec;
    char err[INPUT_ERR_MAX];

    (void)state;
    assert_int_equal(read_bytes(s16, sizeof s16, "d.bin", &o, &rec, err, sizeof err), 0);
    assert_null(rec.rate);
    assert_int_equal(rec.n, 4);
    assert_true(rec.counts[0] == 1 && rec.counts[1] == -1 && rec.counts[2] == 8191 &&
                rec.counts[3] == -8191);
    assert_true(rec.lsb_dps == LSB);
    input_record_free(&rec);
    /* -32768 is not a 14-bit count (nor AVAR_MISSING): rates */
    assert_int_equal(read_bytes(s16_wide, sizeof s16_wide, "d.bin", &o, &rec, err, sizeof err), 0);
    assert_null(rec.counts);
    assert_true(rec.rate[0] == LSB && rec.rate[1] == -32768 * LSB);
    input_record_free(&rec);
    o.format = INPUT_S32;
    assert_int_equal(read_bytes(s32, 4, "d.bin", &o, &rec, err, sizeof err), 0);
    assert_non_null(rec.counts);
    assert_int_equal(rec.counts[0], -10);
    input_record_free(&rec);
    assert_int_equal(read_bytes(s32, sizeof s32, "d.bin", &o, &rec, err, sizeof err), 0);
    assert_null(rec.counts);
    assert_true(rec.rate[0] == -10 * LSB && rec.rate[1] == 9000 * LSB);
    input_record_free(&rec);
    o.format = INPUT_F64; /* integral floats with unit LSB are counts too */
    assert_int_equal(read_bytes(f64, sizeof f64, "d.bin", &o, &rec, err, sizeof err), 0);
    assert_non_null(rec.counts);
    assert_int_equal(rec.counts[0], 5);
    input_record_free(&rec);
}

/* ---- bounds and options ------------------------------------------------------------- */

static void test_input_max_samples_efbig(void **state)
{
    static const unsigned char s16[6] = {1, 0, 2, 0, 3, 0};
    struct input_options o = opts(INPUT_CSV, INPUT_DEG_S, 0.0, 1);
    struct input_record rec;
    char err[INPUT_ERR_MAX];

    (void)state;
    o.max_samples = 5;
    expect_ok("1\n2\n3\n4\n5\n", &o, &rec);
    assert_int_equal(rec.n, 5);
    input_record_free(&rec);
    o.max_samples = 4;
    assert_int_equal(read_text("# c\n1\n2\n3\n4\n5\n", &o, &rec, err), -EFBIG);
    assert_non_null(strstr(err, "data.csv:6: "));
    assert_non_null(strstr(err, "more than 4 samples"));
    assert_null(rec.rate); /* nothing is kept on error */
    assert_int_equal(rec.n, 0);
    o = opts(INPUT_S16, INPUT_LSB, LSB, 1);
    o.max_samples = 2;
    assert_int_equal(read_bytes(s16, sizeof s16, "d.bin", &o, &rec, err, sizeof err), -EFBIG);
    assert_non_null(strstr(err, "d.bin: sample 2 (byte 4)"));
    assert_null(rec.counts);
}

/* Geometric growth through several reallocations, counts and rates. */
static void test_input_many_samples(void **state)
{
    enum { N = 100000 };
    char *text = malloc(N * 8 + 1);
    struct input_options o = opts(INPUT_CSV, INPUT_LSB, LSB, 1);
    struct input_record rec;
    size_t len = 0;

    (void)state;
    assert_non_null(text);
    for (int i = 0; i < N; i++)
        len += (size_t)sprintf(text + len, "%d\n", i % 16383 - 8191);
    expect_ok(text, &o, &rec);
    assert_int_equal(rec.n, N);
    for (int i = 0; i < N; i++)
        assert_int_equal(rec.counts[i], i % 16383 - 8191);
    input_record_free(&rec);
    o.unit = INPUT_DEG_S;
    expect_ok(text, &o, &rec);
    assert_int_equal(rec.n, N);
    for (int i = 0; i < N; i++)
        assert_true(rec.rate[i] == (double)(i % 16383 - 8191));
    input_record_free(&rec);
    free(text);
}

static void test_input_bad_options(void **state)
{
    static const struct {
        struct input_options o;
        const char *word;
    } bad[] = {
        {{INPUT_CSV, INPUT_LSB, 0.0, 1, 0, NULL, NULL, NULL, 0.0, 0.0, false}, "unit LSB"},
        {{INPUT_CSV, INPUT_LSB, -0.1, 1, 0, NULL, NULL, NULL, 0.0, 0.0, false}, "unit LSB"},
        {{INPUT_S16, INPUT_LSB, NAN, 1, 0, NULL, NULL, NULL, 0.0, 0.0, false}, "unit LSB"},
        {{INPUT_CSV, INPUT_LSB, 1e101, 1, 0, NULL, NULL, NULL, 0.0, 0.0, false}, "unit LSB"},
        {{INPUT_CSV, INPUT_DEG_S, -1.0, 1, 0, NULL, NULL, NULL, 0.0, 0.0, false}, "lsb_dps"},
        {{INPUT_CSV, INPUT_DEG_S, INFINITY, 1, 0, NULL, NULL, NULL, 0.0, 0.0, false}, "lsb_dps"},
        {{INPUT_CSV, INPUT_DEG_S, 0.0, INPUT_COLUMN_MAX + 1, 0, NULL, NULL, NULL, 0.0, 0.0, false},
         "column"},
        {{INPUT_F64, INPUT_DEG_S, 0.0, 2, 0, NULL, NULL, NULL, 0.0, 0.0, false}, "CSV"},
        {{(enum input_format)9, INPUT_DEG_S, 0.0, 1, 0, NULL, NULL, NULL, 0.0, 0.0, false},
         "format"},
        {{INPUT_CSV, (enum input_unit)9, 0.0, 1, 0, NULL, NULL, NULL, 0.0, 0.0, false}, "unit"},
        {{INPUT_S16, INPUT_DEG_S, 0.0, 0, 0, NULL, "rate", NULL, 0.0, 0.0, false}, "CSV"},
        {{INPUT_F32, INPUT_DEG_S, 0.0, 0, 0, NULL, NULL, "t", 0.0, 0.0, false}, "CSV"},
        {{INPUT_CSV, INPUT_DEG_S, 0.0, 1, 0, NULL, NULL, NULL, -1.0, 0.0, false}, "rate_hz"},
        {{INPUT_CSV, INPUT_DEG_S, 0.0, 1, 0, NULL, NULL, NULL, NAN, 0.0, false}, "rate_hz"},
        {{INPUT_CSV, INPUT_DEG_S, 0.0, 1, 0, NULL, NULL, NULL, 0.0, -1.0, false}, "max_dps"},
    };
    struct input_record rec;
    char err[INPUT_ERR_MAX];

    (void)state;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        memset(&rec, 0xff, sizeof rec);
        int r = read_bytes("1\n", 2, "opt.csv", &bad[i].o, &rec, err, sizeof err);
        if (r != -EINVAL || !strstr(err, "opt.csv: ") || !strstr(err, bad[i].word)) {
            print_error("bad options %zu: rc %d \"%s\", want -EINVAL and \"%s\"\n", i, r, err,
                        bad[i].word);
            fail();
        }
        assert_null(rec.counts); /* zeroed */
        assert_null(rec.rate);
    }
    {
        struct input_options o = opts(INPUT_CSV, INPUT_DEG_S, 0.0, 1);
        assert_int_equal(input_read(NULL, "x", &o, &rec, err, sizeof err), -EINVAL);
        assert_int_equal(input_read(stdin, "x", NULL, &rec, err, sizeof err), -EINVAL);
        assert_int_equal(input_read(stdin, "x", &o, NULL, NULL, 0), -EINVAL);
        /* a zero-initialized options struct is deg/s CSV, column 1; NULL name, NULL err */
        struct input_options z;
        memset(&z, 0, sizeof z);
        assert_int_equal(read_bytes("1\n2\n", 4, NULL, &z, &rec, NULL, 0), 0);
        assert_int_equal(rec.n, 2);
        input_record_free(&rec);
        assert_int_equal(read_bytes("x\n", 2, NULL, &z, &rec, err, sizeof err), -ENODATA);
        assert_non_null(strstr(err, "<input>: "));
    }
}

/* ---- the hostile-input catalogue ---------------------------------------------------- */

struct hostile {
    const char *text;
    size_t len; /* 0: strlen(text) */
    enum input_unit unit;
    unsigned column;
    int rc;
    const char *where; /* after "data.csv" */
    const char *word;
};

#define NUL_LINE    "1\n2\0 3\n4\n"
#define NUL_COMMENT "# a\0b\n1\n"

static const struct hostile hostile_csv[] = {
    {"1.0\n2.0\n1.5e", 0, INPUT_DEG_S, 1, -EINVAL, ":3: ", "'1.5e' is not a number"}, /* cut */
    {"0.1;0.2\n0.3;0.4\n0.5", 0, INPUT_DEG_S, 2, -EINVAL, ":3: ", "column 2 missing"},
    {"1\nabc\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "'abc' is not a number"},
    {"1\n1.2.3\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "'1.2.3' is not a number"},
    {"1\n--1\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "not a number"},
    {"1\n2deg\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "'2deg' is not a number"},
    {"1\n\"2\"\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "not a number"}, /* no CSV quoting */
    {"nan(1)\n1\n", 0, INPUT_DEG_S, 1, -EINVAL, ":1: ", "'nan(1)' is not a finite number"},
    {"1\nNAN(123)\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "not a finite number"},
    {"1\ninf\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "'inf' is not a finite number"},
    {"1\n-inf\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "'-inf' is not a finite number"},
    {"1\nInfinity\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "not a finite number"},
    {"1\n1e999\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "'1e999' is out of range"},
    {"1\n-1e999\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "out of range"},
    {"1\n0x10\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "not a decimal number"},
    {NUL_LINE, sizeof NUL_LINE - 1, INPUT_DEG_S, 1, -EINVAL, ":2: ", "NUL byte"},
    {NUL_COMMENT, sizeof NUL_COMMENT - 1, INPUT_DEG_S, 1, -EINVAL, ":1: ", "NUL byte"},
    {"1\n\xff\xfe\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "'\\xff\\xfe' is not a number"},
    {"1\n\xc3\xa9\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "'\\xc3\\xa9'"},       /* UTF-8 too */
    {"1\r2\n", 0, INPUT_DEG_S, 1, -EINVAL, ":1: ", "'1\\x0d2' is not a number"}, /* lone CR */
    {"1,2\n3\n", 0, INPUT_DEG_S, 2, -EINVAL, ":2: ", "column 2 missing (the line has 1 field)"},
    {"0\t1\n2  3\t4\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "'2  3' is not a number"}, /* mix */
    {"1\n2\n", 0, INPUT_DEG_S, 2, -EINVAL, ":1: ", "column 2 missing"}, /* numeric: no hdr */
    {"1 2\n3 4\n5\n", 0, INPUT_DEG_S, 2, -EINVAL, ":3: ", "column 2 missing"},
    {"1\n2\n1.5\n", 0, INPUT_LSB, 1, -EINVAL, ":3: ", "'1.5' is not an integer (unit LSB)"},
    {"1\n1e-999\n", 0, INPUT_LSB, 1, -EINVAL, ":2: ", "is not an integer"},
    {"1\n1e20\n", 0, INPUT_LSB, 1, -EINVAL, ":2: ", "beyond 2^53"},
    {"1\n1e308\n", 0, INPUT_RAD_S, 1, -EINVAL, ":2: ", "overflows on conversion to deg/s"},
    {"time\n1\nrate\n", 0, INPUT_DEG_S, 1, -EINVAL, ":3: ", "'rate' is not a number"},
    {"a;b\n1;2,5,1\n", 0, INPUT_DEG_S, 2, -EINVAL, ":2: ", "'2,5,1' is not a number"},
    /* several numeric columns and none given: asked, never the first */
    {"time_s,rate_dps,temp\n3600,0.1,25\n", 0, INPUT_DEG_S, 0, -EINVAL, ":2: ",
     "2 numeric columns and no --column: give --column K or a header name (1 'time_s', 2 "
     "'rate_dps', 3 'temp')"},
    {"3600.0,0.1\n", 0, INPUT_DEG_S, 0, -EINVAL, ":1: ", "(no header: columns 1 to 2)"},
    {"0,05\n0,12\n", 0, INPUT_DEG_S, 0, -EINVAL, ":1: ", "if ',' is a decimal comma"},
    /* decimal commas in a ','-separated file */
    {"0,05\n0,12\n", 0, INPUT_DEG_S, 1, -EINVAL,
     ":1: ", "'0,05' looks like a number with a decimal comma (columns 1 and 2)"},
    {"rate\n0,5\n", 0, INPUT_DEG_S, 1, -EINVAL,
     ":2: ", "2 fields but the header has 1: a decimal comma?"},
    {"1,2\n3,4\n5,6,7\n", 0, INPUT_DEG_S, 1, -EINVAL, ":3: ", "3 fields but line 1 has 2"},
    {"1,25\n-2,50\n3,75\n", 0, INPUT_DEG_S, 1, -EINVAL, ": ",
     "every line's columns 1 and 2 read like one number with a decimal comma (an integer, then "
     "always 2 digits)"},
    /* only missing values; absurd values */
    {"nan\nNA\n\"\"x\n", 0, INPUT_DEG_S, 1, -EINVAL, ":3: ", "not a number"},
    {"r\nnan\nNA\n", 0, INPUT_DEG_S, 1, -ENODATA, ": ", "no samples, only 2 missing values"},
    {"1\n2e5\n3\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "1 of 3 values are absurd for a rate"},
    {"1\n1e-300\n", 0, INPUT_DEG_S, 1, -EINVAL, ":2: ", "wrong --unit or --column?"},
    {"1\n1e9\n", 0, INPUT_DEG_H, 1, -EINVAL, ":2: ", "absurd"},
    {"1\n12345678901234567890123456789012345678901234567890x\n", 0, INPUT_DEG_S, 1, -EINVAL,
     ":2: ", "'12345678901234567890123456789012...'"}, /* quote cut */
    {"", 0, INPUT_DEG_S, 1, -ENODATA, ": ", "no samples (0 lines, 0 skipped)"},
    {"\n\n  \r\n", 0, INPUT_DEG_S, 1, -ENODATA, ": ", "no samples (3 lines, 3 skipped)"},
    {"time,rate\n# nothing\n", 0, INPUT_DEG_S, 2, -ENODATA, ": ", "no samples"},
};

static void check_hostile(size_t i, const struct hostile *h, const char *fmt_name)
{
    struct input_options o = opts(INPUT_CSV, h->unit, h->unit == INPUT_LSB ? LSB : 0.0, h->column);
    struct input_record rec;
    char err[INPUT_ERR_MAX] = "";
    char where[64];
    size_t len = h->len ? h->len : strlen(h->text);
    int r = read_bytes(h->text, len, "data.csv", &o, &rec, err, sizeof err);

    snprintf(where, sizeof where, "data.csv%s", h->where);
    if (r != h->rc || strncmp(err, where, strlen(where)) || !strstr(err, h->word)) {
        print_error("%s case %zu: rc %d, message \"%s\"; want %d, \"%s\" and \"%s\"\n", fmt_name, i,
                    r, err, h->rc, where, h->word);
        fail();
    }
    assert_null(rec.counts);
    assert_null(rec.rate);
    assert_int_equal(rec.n, 0);
}

static void test_input_hostile_csv_catalogue(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof hostile_csv / sizeof hostile_csv[0]; i++)
        check_hostile(i, &hostile_csv[i], "csv");
}

/* Lines beyond INPUT_LINE_MAX: a 10 MB line in a real file, and the exact boundary. */
static void test_input_long_lines(void **state)
{
    char path[] = "/tmp/gb-input-XXXXXX";
    struct input_options o = opts(INPUT_CSV, INPUT_DEG_S, 0.0, 1);
    struct input_record rec;
    char err[INPUT_ERR_MAX] = "";
    char *line = malloc(10u << 20);
    FILE *f;
    int fd;

    (void)state;
    assert_non_null(line);
    fd = mkstemp(path);
    assert_true(fd >= 0);
    f = fdopen(fd, "w+");
    assert_non_null(f);
    memset(line, '7', 10u << 20);
    fputs("1\n", f);
    fwrite(line, 1, 10u << 20, f);
    fputs("\n2\n", f);
    rewind(f);
    assert_int_equal(input_read(f, path, &o, &rec, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, path));
    assert_non_null(strstr(err, ":2: line longer than 65536 bytes"));
    assert_null(rec.rate);
    fclose(f);
    unlink(path);
    /* INPUT_LINE_MAX + 1 bytes: too long, even as a comment */
    memset(line, ' ', INPUT_LINE_MAX + 1);
    line[0] = '#';
    memcpy(line + INPUT_LINE_MAX + 1, "\n1\n", 3);
    assert_int_equal(read_bytes(line, INPUT_LINE_MAX + 4, "data.csv", &o, &rec, err, sizeof err),
                     -EINVAL);
    assert_non_null(strstr(err, "data.csv:1: line longer"));
    /* INPUT_LINE_MAX bytes then CR LF: the line end does not count */
    line[INPUT_LINE_MAX] = '\r';
    assert_int_equal(read_bytes(line, INPUT_LINE_MAX + 4, "data.csv", &o, &rec, err, sizeof err),
                     0);
    assert_int_equal(rec.n, 1);
    input_record_free(&rec);
    free(line);
}

/* Raw inputs: partial trailing samples name the byte offset, bad values the sample index. */
struct hostile_raw {
    enum input_format fmt;
    enum input_unit unit;
    unsigned char bytes[32];
    size_t len;
    int rc;
    const char *word; /* after "data.bin: " */
};

static const struct hostile_raw hostile_raw[] = {
    {INPUT_F64, INPUT_DEG_S, {0}, 29, -EINVAL, "byte 24: trailing partial sample (5 of 8 bytes)"},
    {INPUT_S16, INPUT_LSB, {1, 0, 2, 0, 3, 0, 4}, 7, -EINVAL, "byte 6: trailing partial sample"},
    {INPUT_S32, INPUT_DEG_S, {1, 2, 3}, 3, -EINVAL, "byte 0: trailing partial sample (3 of 4"},
    {INPUT_F32, INPUT_DEG_S, {0, 0, 0x80, 0x3f, 0, 0}, 6, -EINVAL, "byte 4: trailing partial"},
    {INPUT_F64,
     INPUT_DEG_S,
     {0, 0, 0, 0, 0, 0, 0xf0, 0x3f, 0, 0, 0, 0, 0, 0, 0xf0, 0x3f, 1, 0, 0, 0, 0, 0, 0xf8, 0x7f},
     24,
     -EINVAL,
     "sample 2 (byte 16): nan is not a finite number"},
    {INPUT_F64,
     INPUT_DEG_S,
     {0, 0, 0, 0, 0, 0, 0xf0, 0xff},
     8,
     -EINVAL,
     "sample 0 (byte 0): -inf is not a finite number"},
    {INPUT_F32, INPUT_DEG_S, {0, 0, 0, 0, 0, 0, 0x80, 0x7f}, 8, -EINVAL, "sample 1 (byte 4): inf"},
    {INPUT_F32, INPUT_LSB, {0, 0, 0xc0, 0x3f}, 4, -EINVAL, "sample 0 (byte 0): 1.5 is not an int"},
    {INPUT_F64,
     INPUT_RAD_S,
     {0, 0, 0, 0, 0, 0, 0xf0, 0x3f, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xef, 0x7f},
     16,
     -EINVAL,
     "sample 1 (byte 8): 1.797"}, /* DBL_MAX rad/s overflows */
    {INPUT_S16, INPUT_LSB, {0}, 0, -ENODATA, "no samples (empty file)"},
};

static void test_input_hostile_raw_catalogue(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof hostile_raw / sizeof hostile_raw[0]; i++) {
        const struct hostile_raw *h = &hostile_raw[i];
        struct input_options o = opts(h->fmt, h->unit, h->unit == INPUT_LSB ? LSB : 0.0, 1);
        struct input_record rec;
        char err[INPUT_ERR_MAX] = "";
        int r = read_bytes(h->bytes, h->len, "data.bin", &o, &rec, err, sizeof err);
        if (r != h->rc || strncmp(err, "data.bin: ", 10) || !strstr(err, h->word)) {
            print_error("raw case %zu: rc %d, message \"%s\"; want %d, \"%s\"\n", i, r, err, h->rc,
                        h->word);
            fail();
        }
        assert_null(rec.counts);
        assert_null(rec.rate);
    }
}

/* A real file named by its path; the stream is read to its end and left open. */
static void test_input_named_file(void **state)
{
    char path[] = "/tmp/gb-input-XXXXXX";
    struct input_options o = opts(INPUT_CSV, INPUT_LSB, LSB, 2);
    struct input_record rec;
    char err[INPUT_ERR_MAX] = "";
    char want[64];
    FILE *f;
    int fd = mkstemp(path);

    (void)state;
    assert_true(fd >= 0);
    f = fdopen(fd, "w+");
    assert_non_null(f);
    fputs("seq;gyro_x\n0;12\n1;-40\n2;1.25\n", f);
    rewind(f);
    assert_int_equal(input_read(f, path, &o, &rec, err, sizeof err), -EINVAL);
    snprintf(want, sizeof want, "%s:4: column 2: '1.25' is not an integer", path);
    assert_non_null(strstr(err, want));
    rewind(f);
    o.column = 1;
    assert_int_equal(input_read(f, path, &o, &rec, err, sizeof err), 0);
    assert_int_equal(rec.n, 3);
    assert_int_equal(rec.counts[2], 2);
    assert_true(feof(f));
    input_record_free(&rec);
    fclose(f);
    unlink(path);
}

/* A stop flag set (a signal): -EINTR with a message naming the file, nothing kept. */
static void test_input_stop_flag(void **state)
{
    volatile sig_atomic_t stop = SIGTERM;
    struct input_options opt;
    struct input_record rec;
    char err[256];
    FILE *f = tmpfile();

    (void)state;
    assert_non_null(f);
    fputs("0.1\n0.2\n0.3\n", f);
    rewind(f);
    input_options_default(&opt);
    opt.stop = &stop;
    assert_int_equal(input_read(f, "rec.csv", &opt, &rec, err, sizeof err), -EINTR);
    assert_non_null(strstr(err, "rec.csv"));
    assert_non_null(strstr(err, "stopped by a signal"));
    assert_null(rec.rate);
    assert_null(rec.counts);
    stop = 0;
    rewind(f);
    assert_int_equal(input_read(f, "rec.csv", &opt, &rec, err, sizeof err), 0);
    assert_int_equal(rec.n, 3);
    input_record_free(&rec);
    fclose(f);
}

/* ---- columns by name, lost samples, the time column, wrong raw formats ---------------- */

/* An error with @rc whose message contains @word. */
static void expect_err(const char *text, const struct input_options *o, int rc, const char *word)
{
    struct input_record rec;
    char err[INPUT_ERR_MAX] = "";
    int r = read_text(text, o, &rec, err);

    if (r != rc || !strstr(err, word)) {
        print_error("rc %d \"%s\"; want %d and \"%s\"\n", r, err, rc, word);
        fail();
    }
    assert_null(rec.rate);
    assert_null(rec.counts);
}

static void test_input_column_by_header_name(void **state)
{
    static const char text[] = "time_s,rate_dps,temp\n0,1.5,20\n0.01,2.5,20\n";
    struct input_options o = opts(INPUT_CSV, INPUT_DEG_S, 0.0, 0);
    struct input_record rec;

    (void)state;
    o.column_name = "rate_dps";
    expect_ok(text, &o, &rec);
    assert_int_equal(rec.n, 2);
    assert_true(rec.rate[0] == 1.5 && rec.rate[1] == 2.5);
    assert_int_equal(rec.column, 2);
    assert_string_equal(rec.column_name, "rate_dps");
    assert_int_equal(rec.time_column, 1);
    assert_string_equal(rec.time_name, "time_s");
    input_record_free(&rec);
    o.column_name = "temp";
    expect_ok(text, &o, &rec);
    assert_true(rec.rate[0] == 20.0);
    input_record_free(&rec);
    o.column_name = "rate";
    expect_err(text, &o, -EINVAL,
               "data.csv:1: --column 'rate' is not in the header (1 'time_s', 2 'rate_dps', 3 "
               "'temp')");
    o.column_name = "rate_dps";
    expect_err("0,1.5\n", &o, -EINVAL,
               "--column 'rate_dps' names a header field, and the file "
               "has no header");
    o.column_name = NULL;
    o.time_column = "clock";
    expect_err(text, &o, -EINVAL, "--time-column 'clock' is not in the header");
}

static void test_input_missing_values_are_lost_samples(void **state)
{
    struct input_options o = opts(INPUT_CSV, INPUT_DEG_S, 0.0, 1);
    struct input_record rec;

    (void)state;
    expect_ok("1\nnan\nNA\nN/A\nnull\nNaN\n-nan\n2\n", &o, &rec);
    assert_int_equal(rec.n, 8);
    assert_int_equal(rec.missing, 6);
    assert_int_equal(rec.missing_values, 6);
    assert_true(rec.rate[0] == 1.0 && isnan(rec.rate[1]) && isnan(rec.rate[5]) &&
                rec.rate[7] == 2.0);
    input_record_free(&rec);
    o.column = 2; /* an empty field */
    expect_ok("0;1\n1;\n2;3\n", &o, &rec);
    assert_int_equal(rec.missing, 1);
    assert_true(isnan(rec.rate[1]) && rec.rate[2] == 3.0);
    input_record_free(&rec);
    o = opts(INPUT_CSV, INPUT_LSB, LSB, 1); /* counts: AVAR_MISSING */
    expect_ok("5\nnan\n-7\n", &o, &rec);
    assert_non_null(rec.counts);
    assert_true(rec.counts[0] == 5 && rec.counts[1] == INT16_MIN && rec.counts[2] == -7);
    input_record_free(&rec);
    expect_ok("5\nnan\n9000\n", &o, &rec); /* promoted to rates: NaN */
    assert_non_null(rec.rate);
    assert_true(rec.rate[0] == 5 * LSB && isnan(rec.rate[1]) && rec.rate[2] == 9000 * LSB);
    input_record_free(&rec);
}

static void test_input_time_column_gaps_and_rate(void **state)
{
    static const char gap[] = "time,rate\n0,1\n0.01,2\n0.04,3\n0.05,4\n";
    struct input_options o = opts(INPUT_CSV, INPUT_DEG_S, 0.0, 0);
    struct input_record rec;

    (void)state;
    o.rate_hz = 100.0;
    expect_ok(gap, &o, &rec); /* a deleted pair of lines: two lost samples */
    assert_int_equal(rec.n, 6);
    assert_int_equal(rec.missing, 2);
    assert_int_equal(rec.missing_values, 0);
    assert_int_equal(rec.time_gaps, 1);
    assert_true(rec.rate[1] == 2.0 && isnan(rec.rate[2]) && isnan(rec.rate[3]) &&
                rec.rate[4] == 3.0);
    input_record_free(&rec);
    expect_ok("t_ms;r\n0;1\n10;2\n30;3\n", &o, &rec); /* milliseconds by the name */
    assert_int_equal(rec.n, 4);
    assert_int_equal(rec.missing, 1);
    input_record_free(&rec);
    expect_ok("t;r\n0,00;0,5\n0,01;-1,25\n", &o, &rec); /* decimal commas with ';' */
    assert_true(rec.n == 2 && rec.rate[0] == 0.5 && rec.rate[1] == -1.25);
    input_record_free(&rec);
    o.time_column = "none"; /* no time column: the lines as they are */
    o.column = 2;
    expect_ok(gap, &o, &rec);
    assert_true(rec.n == 4 && rec.missing == 0 && rec.time_column == 0);
    input_record_free(&rec);
    o.time_column = NULL;
    o.column = 0;
    o.rate_hz = 0.0; /* no rate: nothing to check against */
    expect_ok(gap, &o, &rec);
    assert_true(rec.n == 4 && rec.time_column == 1);
    input_record_free(&rec);
    o.rate_hz = 50.0;
    expect_err(gap, &o, -EINVAL,
               "data.csv:3: time column 1 'time': a step of 0.01 s is 0.5 periods of --rate 50 Hz");
    o.rate_hz = 200.0;
    expect_err("t,r\n0,1\n0.01,2\n0.02,3\n0.03,4\n", &o, -EINVAL,
               "data.csv: --rate 200 Hz contradicts time column 1 't': 0 of 3 time steps are one "
               "period (0.005 s), most are 2 periods (about 100 Hz)");
    o.rate_hz = 100.0;
    expect_err("t,r\n0,1\n0.01,2\n0.005,3\n", &o, -EINVAL,
               ":4: time column 1 't': 0.005 s after "
               "0.01 s: time does not increase");
    expect_err("t,r\n0,1\n0,2\n", &o, -EINVAL, "time does not increase");
    expect_err("t,r\n0,1\n3e7,2\n", &o, -EINVAL, ":3: time column 1 't': time jumps by 3e+07 s");
    expect_err("t,r\n0,1\n0.01,2\n0.025,3\n", &o, -EINVAL, "1.5 periods");
    expect_err("t,r\n0,1\n,2\n", &o, -EINVAL, ":3: time column 1 't' is empty");
    o.rate_hz = 110.0; /* within 0.35 of a period each step, 10 % off on average */
    expect_err("t,r\n0,1\n0.01,2\n0.02,3\n", &o, -EINVAL,
               "data.csv: --rate 110 Hz contradicts time column 1 't': its 2 steps average 0.01 s "
               "(100 Hz), more than 1 % from 1 / rate");
    o.rate_hz = 100.5; /* within 1 %: a clock's error, accepted */
    expect_ok("t,r\n0,1\n0.01,2\n0.02,3\n", &o, &rec);
    input_record_free(&rec);
}

/* Little-endian bytes of binary32 @v. */
static void put_f32(unsigned char *p, float v)
{
    uint32_t w;

    memcpy(&w, &v, sizeof w);
    for (int i = 0; i < 4; i++)
        p[i] = (unsigned char)(w >> (8 * i));
}

/* f32 samples read as f64 (and the reverse): said, with the likely cause. */
static void test_input_raw_wrong_format(void **state)
{
    static const float v[] = {0.1f, 0.001f, -0.2f, 0.3f, 0.02f, -0.004f, 0.5f, 0.0f};
    unsigned char b[sizeof v / sizeof v[0] * 4];
    struct input_options o = opts(INPUT_F64, INPUT_DEG_S, 0.0, 1);
    struct input_record rec;
    char err[INPUT_ERR_MAX] = "";

    (void)state;
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        put_f32(b + 4 * i, v[i]);
    assert_int_equal(read_bytes(b, sizeof b, "d.bin", &o, &rec, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, "of 4 samples are absurd for a rate"));
    assert_non_null(strstr(err, "wrong --format or --unit?"));
    assert_int_equal(read_bytes(b, sizeof b - 4, "d.bin", &o, &rec, err, sizeof err), -EINVAL);
    assert_non_null(
        strstr(err, "the size, 28 bytes, is not a multiple of f64's 8: wrong --format?"));
    {
        /* a scene gyro's range instead of 1e5 deg/s */
        struct input_options c = opts(INPUT_CSV, INPUT_DEG_S, 0.0, 1);
        c.max_dps = 600.0;
        assert_int_equal(read_bytes("1\n700\n", 6, "g.csv", &c, &rec, err, sizeof err), -EINVAL);
        assert_non_null(strstr(err,
                               "g.csv:2: 1 of 2 values are absurd for a rate: this one, 700 "
                               "deg/s, is beyond the scene gyro's range (|rate| <= 600 deg/s)"));
    }
    o.format = INPUT_F32; /* the right format reads */
    assert_int_equal(read_bytes(b, sizeof b, "d.bin", &o, &rec, err, sizeof err), 0);
    assert_int_equal(rec.n, 8);
    input_record_free(&rec);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_input_parse_unit_and_format),
        cmocka_unit_test(test_input_csv_deg_s_values_exact),
        cmocka_unit_test(test_input_csv_units_convert),
        cmocka_unit_test(test_input_lsb_counts_identical),
        cmocka_unit_test(test_input_lsb_9000_takes_the_rate_path),
        cmocka_unit_test(test_input_columns_every_separator),
        cmocka_unit_test(test_input_header_comments_crlf_bom),
        cmocka_unit_test(test_input_raw_every_format_little_endian),
        cmocka_unit_test(test_input_raw_lsb_counts_and_rates),
        cmocka_unit_test(test_input_max_samples_efbig),
        cmocka_unit_test(test_input_many_samples),
        cmocka_unit_test(test_input_bad_options),
        cmocka_unit_test(test_input_hostile_csv_catalogue),
        cmocka_unit_test(test_input_long_lines),
        cmocka_unit_test(test_input_hostile_raw_catalogue),
        cmocka_unit_test(test_input_named_file),
        cmocka_unit_test(test_input_stop_flag),
        cmocka_unit_test(test_input_column_by_header_name),
        cmocka_unit_test(test_input_missing_values_are_lost_samples),
        cmocka_unit_test(test_input_time_column_gaps_and_rate),
        cmocka_unit_test(test_input_raw_wrong_format),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

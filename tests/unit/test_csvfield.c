/*
 * test_csvfield.c - the fast readers against the slow ones: csvfield_number() against
 * strtod() on random decimal texts (the same double, bit for bit, or a fallback), and the
 * block readers of input.c (raw) and inputcsv.c (CSV) on records whose unusual samples
 * (a count beyond the 14-bit range, a NaN, an absurd value, a long line) sit deep inside a
 * block, where the fast loops must hand over to the per-sample checks.
 */
#include "testutil.h"

#include "analysis/csvfield.h"
#include "analysis/input.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RANDOM_TEXTS 200000

static uint64_t next_u64(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* A random decimal text: sign, 0..21 digits, maybe a point and digits, maybe an exponent. */
static size_t random_text(uint64_t *s, char *out, size_t size)
{
    size_t o = 0;
    uint64_t r = next_u64(s);
    int ni = (int)(r % 22), nf = (int)((r >> 8) % 12);

    if (r >> 16 & 1)
        out[o++] = (r >> 17 & 1) ? '-' : '+';
    for (int i = 0; i < ni; i++)
        out[o++] = (char)('0' + next_u64(s) % 10);
    if (r >> 18 & 1) {
        out[o++] = '.';
        for (int i = 0; i < nf; i++)
            out[o++] = (char)('0' + next_u64(s) % 10);
    }
    if ((r >> 19 & 3) == 0)
        o += (size_t)snprintf(out + o, size - o, "e%d", (int)((r >> 24) % 61) - 30);
    out[o] = '\0';
    return o;
}

static void test_csvfield_number_is_strtod(void **state)
{
    (void)state;
    uint64_t seed = 42;
    char t[96];
    unsigned fast = 0;

    for (int k = 0; k < RANDOM_TEXTS; k++) {
        size_t len = random_text(&seed, t, sizeof t);
        double v, w;
        char *end;
        if (!csvfield_number(t, len, false, &v))
            continue;
        fast++;
        w = strtod(t, &end);
        if (*end != '\0' || memcmp(&v, &w, sizeof v) != 0)
            fail_msg("'%s': csvfield_number %.17g, strtod %.17g", t, v, w);
    }
    /* the fast path must take most texts of the usual sizes (fewer than 20 digits) */
    assert_true(fast > RANDOM_TEXTS / 3);
}

static void test_csvfield_number_edges(void **state)
{
    (void)state;
    static const char *const same[] = {
        "0",        "-0",      "+7",       ".5",   "5.", "1e22", "1e-22", "9007199254740992",
        "0.000001", "-12.5e3", "00012.50", "3E+2", "0e0"};
    static const char *const refused[] = {"",
                                          ".",
                                          "-",
                                          "1e",
                                          "1e+",
                                          "0x10",
                                          "inf",
                                          "nan",
                                          "1,5",
                                          "1.5.",
                                          "1 ",
                                          "1e23",
                                          "1e-23",
                                          "9007199254740993",
                                          "12345678901234567890"};
    double v;

    for (size_t i = 0; i < sizeof same / sizeof same[0]; i++) {
        double w = strtod(same[i], NULL);
        assert_true(csvfield_number(same[i], strlen(same[i]), false, &v));
        assert_memory_equal(&v, &w, sizeof v);
    }
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++)
        assert_false(csvfield_number(refused[i], strlen(refused[i]), false, &v));
    /* the decimal comma only where the caller allows it, digits on both sides */
    assert_true(csvfield_number("-12,5", 5, true, &v));
    assert_true(v == -12.5);
    assert_false(csvfield_number(",5", 2, true, &v));
    assert_false(csvfield_number("5,", 2, true, &v));
    assert_false(csvfield_number("1,5e3", 5, true, &v));
}

/* @n bytes of @data as a file read by input_read() with @opt. */
static int read_mem(const void *data, size_t n, const struct input_options *opt,
                    struct input_record *rec, char *err, size_t errsz)
{
    FILE *f = tmpfile();
    int r;

    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    rewind(f);
    r = input_read(f, "mem", opt, rec, err, errsz);
    fclose(f);
    return r;
}

#define DEEP 300001 /* past the first fread() block (1 MiB = 524288 s16 samples) or not */

static void test_csvfield_raw_blocks_hand_over(void **state)
{
    (void)state;
    size_t n = 700000;
    int16_t *c = malloc(n * sizeof *c);
    double *d = malloc(n * sizeof *d);
    struct input_options o;
    struct input_record rec;
    char err[INPUT_ERR_MAX];

    assert_non_null(c);
    assert_non_null(d);
    for (size_t i = 0; i < n; i++)
        c[i] = (int16_t)((int)(i * 7919u % 16001u) - 8000);
    /* a count beyond the 14-bit range deep inside: the whole record becomes rates */
    c[600000] = 9000;
    input_options_default(&o);
    o.format = INPUT_S16;
    o.unit = INPUT_LSB;
    o.lsb_dps = 0.07326;
    assert_int_equal(read_mem(c, n * sizeof *c, &o, &rec, err, sizeof err), 0);
    assert_null(rec.counts);
    assert_int_equal(rec.n, n);
    for (size_t i = 0; i < n; i++)
        if (rec.rate[i] != (double)c[i] * 0.07326)
            fail_msg("sample %zu: %.17g, want %.17g", i, rec.rate[i], (double)c[i] * 0.07326);
    input_record_free(&rec);
    /* a NaN deep inside an f64 record: refused at its index and byte */
    for (size_t i = 0; i < n; i++)
        d[i] = 0.001 * (double)c[i];
    d[DEEP] = NAN;
    o.format = INPUT_F64;
    o.unit = INPUT_DEG_S;
    o.lsb_dps = 0.0;
    assert_int_equal(read_mem(d, n * sizeof *d, &o, &rec, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, "sample 300001 (byte 2400008): nan is not a finite number"));
    /* an absurd value deep inside: counted, the first named */
    d[DEEP] = 2e5;
    assert_int_equal(read_mem(d, n * sizeof *d, &o, &rec, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, "1 of 700000 samples are absurd"));
    assert_non_null(strstr(err, "sample 300001"));
    free(c);
    free(d);
}

static void test_csvfield_csv_blocks_keep_line_numbers(void **state)
{
    (void)state;
    size_t lines = 200000, cap = lines * 16 + 70000, o = 0;
    char *text = malloc(cap);
    struct input_options opt;
    struct input_record rec;
    char err[INPUT_ERR_MAX];

    assert_non_null(text);
    for (size_t i = 1; i <= lines; i++)
        o += (size_t)snprintf(text + o, cap - o, "%s\n", i == 150000 ? "1.5x" : "-0.125");
    input_options_default(&opt);
    /* a bad value far past the first block: its own line number */
    assert_int_equal(read_mem(text, o, &opt, &rec, err, sizeof err), -EINVAL);
    assert_string_equal(err, "mem:150000: column 1: '1.5x' is not a number");
    /* the same record clean reads every value, the bytes all counted */
    memcpy(strstr(text, "1.5x"), "-0.5", 4);
    assert_int_equal(read_mem(text, o, &opt, &rec, err, sizeof err), 0);
    assert_int_equal(rec.n, lines);
    assert_true(rec.bytes == o);
    assert_true(rec.rate[149999] == -0.5 && rec.rate[0] == -0.125);
    input_record_free(&rec);
    /* a line of 65537 bytes past a block boundary is refused at its number */
    o = 0;
    for (size_t i = 1; i <= 400000; i++) /* 1.09 MB: the long line starts in block 2 */
        o += (size_t)snprintf(text + o, cap - o, "%zu\n", i % 100);
    memset(text + o, '7', INPUT_LINE_MAX + 1);
    o += INPUT_LINE_MAX + 1;
    text[o++] = '\n';
    assert_int_equal(read_mem(text, o, &opt, &rec, err, sizeof err), -EINVAL);
    assert_string_equal(err, "mem:400001: line longer than 65536 bytes");
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_csvfield_number_is_strtod),
        cmocka_unit_test(test_csvfield_number_edges),
        cmocka_unit_test(test_csvfield_raw_blocks_hand_over),
        cmocka_unit_test(test_csvfield_csv_blocks_keep_line_numbers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * test_rawguess.c - binary32 records read as f64 or s16 (analysis/rawguess.c): flagged
 * where certain (near a constant, zero-mean as s16), a warning for zero-mean f32 as f64,
 * never a true f64 or s16 record (noise, quantized counts, a constant, 16-bit counts in
 * the float band at both halves), nothing below RAWGUESS_MIN.
 */
#include "testutil.h"

#include "analysis/rawguess.h"

#include <math.h>
#include <string.h>

#define N 4000

/* A seeded normal deviate (xorshift64 and Box-Muller). */
static double gauss(uint64_t *s)
{
    double u[2];
    for (int k = 0; k < 2; k++) {
        *s ^= *s << 13;
        *s ^= *s >> 7;
        *s ^= *s << 17;
        u[k] = ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
    }
    return sqrt(-2.0 * log(u[0])) * cos(2.0 * M_PI * u[1]);
}

/* @n binary32 samples mean + sd x N(0, 1), judged as read in @as ("f64" or "s16"). */
static int judge_f32(double mean, double sd, size_t n, const char *as, char *buf, size_t bn)
{
    struct rawguess g;
    unsigned char b[8];
    uint64_t s = 7;
    memset(&g, 0, sizeof g);
    for (size_t i = 0; i + 1 < n; i += 2) {
        for (int k = 0; k < 2; k++) {
            float f = (float)(mean + sd * gauss(&s));
            memcpy(b + 4 * k, &f, 4); /* little-endian hosts only (x86, arm64) */
        }
        if (as[0] == 'f') {
            rawguess_feed_f64(&g, b);
        } else
            for (int k = 0; k < 4; k++)
                rawguess_feed_s16(&g, b + 2 * k);
    }
    return rawguess_judge(&g, as, buf, bn);
}

static void test_rawguess_f32_flagged(void **state)
{
    char buf[320];
    (void)state;

    assert_int_equal(judge_f32(0.5, 0.01, 2 * N, "f64", buf, sizeof buf), 2);
    assert_non_null(strstr(buf, "looks like f32, not f64 (--format f32?)"));
    assert_int_equal(judge_f32(-12.0, 0.8, 2 * N, "f64", buf, sizeof buf), 2);
    assert_int_equal(judge_f32(0.0, 0.5, 2 * N, "f64", buf, sizeof buf), 1);
    assert_int_equal(judge_f32(0.5, 0.01, N, "s16", buf, sizeof buf), 2);
    assert_non_null(strstr(buf, "looks like f32, not s16 (--format f32?)"));
    assert_int_equal(judge_f32(0.0, 0.5, N, "s16", buf, sizeof buf), 2);
    assert_int_equal(judge_f32(200.0, 0.05, N, "s16", buf, sizeof buf), 2);
    /* too few to say */
    assert_int_equal(judge_f32(0.5, 0.01, 2 * RAWGUESS_MIN - 2, "f64", buf, sizeof buf), 0);
    assert_int_equal(judge_f32(0.5, 0.01, RAWGUESS_MIN - 2, "s16", buf, sizeof buf), 0);
}

static void test_rawguess_true_f64_passes(void **state)
{
    const double means[] = {0.0, 0.5, -12.0, 0.07326 * 7};
    char buf[320];
    uint64_t s = 11;
    (void)state;

    for (int c = 0; c < 5; c++) {
        struct rawguess g;
        memset(&g, 0, sizeof g);
        for (int i = 0; i < N; i++) {
            double v = c < 3    ? means[c] + 0.8 * gauss(&s)
                       : c == 3 ? 0.07326 * round(7.0 + gauss(&s)) /* quantized counts */
                                : 0.1;                             /* a constant */
            unsigned char b[8];
            memcpy(b, &v, 8);
            rawguess_feed_f64(&g, b);
        }
        assert_int_equal(rawguess_judge(&g, "f64", buf, sizeof buf), 0);
        assert_string_equal(buf, "");
    }
}

static void test_rawguess_true_s16_passes(void **state)
{
    const double means[] = {0.0, -2000.0, 8000.0, 15000.0, -15000.0};
    const double sds[] = {11.0, 3.0, 100.0, 11.0, 0.4};
    char buf[320];
    uint64_t s = 13;
    (void)state;

    for (int c = 0; c < 5; c++) {
        struct rawguess g;
        memset(&g, 0, sizeof g);
        for (int i = 0; i < N; i++) {
            long v = lround(means[c] + sds[c] * gauss(&s));
            unsigned u = (unsigned)(v & 0xFFFF);
            unsigned char b[2] = {(unsigned char)(u & 0xFFu), (unsigned char)(u >> 8)};
            rawguess_feed_s16(&g, b);
        }
        assert_int_equal(rawguess_judge(&g, "s16", buf, sizeof buf), 0);
    }
    /* other formats are not judged */
    struct rawguess g = {0};
    assert_int_equal(rawguess_judge(&g, "f32", buf, sizeof buf), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rawguess_f32_flagged),
        cmocka_unit_test(test_rawguess_true_f64_passes),
        cmocka_unit_test(test_rawguess_true_s16_passes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * test_staircase.c - the sub-LSB staircase criterion (analysis/staircase.c): the dither
 * beyond the rounding from the fitted N and Q, a term's movement per tau (B flat, K at the
 * longest tau), and which terms it flags: B of 0.02 deg/s beside K in an undithered record
 * yes, the same with white noise of 4 LSB per sample no, B alone no, B of 0.1 (0.9 LSB) no,
 * the device floor's N never.
 */
#include "testutil.h"

#include <math.h>

#include "analysis/avar.h"
#include "analysis/model.h"
#include "analysis/staircase.h"
#include "core/terms.h"

#define BIT(t) TERM_BIT(TERM_##t)
#define TAU0   (1.0 / 256.0)
#define LSB    0.07326

/* Octave grid m = 1..2^11 (8 s at 256 Hz). */
static size_t grid(struct avar_point *pts)
{
    size_t k = 0;
    for (unsigned e = 0; e <= 11; e++, k++) {
        uint64_t m = UINT64_C(1) << e;
        pts[k] = (struct avar_point){m, (double)m * TAU0, 7680 - 2 * m + 1, 0.0};
    }
    return k;
}

static void test_staircase_dither_from_n_and_q(void **state)
{
    (void)state;
    double c[TERM_COUNT] = {[TERM_N] = 0.02};
    /* 0.02 deg/sqrt(s) at 256 Hz: 0.32 deg/s per sample, minus the rounding's lsb^2/12 */
    double want = sqrt(0.02 * 0.02 / TAU0 - LSB * LSB / 12.0) / LSB;
    assert_abs(staircase_dither_lsb(c, BIT(N), LSB, TAU0), want, 1e-12);
    /* the rounding's own white noise only (a device floor N_q of lsb sqrt(tau0 / 12)) */
    c[TERM_N] = LSB * sqrt(TAU0 / 12.0);
    assert_true(staircase_dither_lsb(c, BIT(N), LSB, TAU0) < 1e-6);
    assert_true(isnan(staircase_dither_lsb(c, BIT(N), 0.0, TAU0)));
}

static void test_staircase_move_per_tau(void **state)
{
    (void)state;
    struct avar_point pts[16];
    size_t n = grid(pts);
    double c[TERM_COUNT] = {[TERM_K] = 0.1, [TERM_B] = 0.02};
    double b = 0.02 * sqrt(model_basis(TERM_B, 1, TAU0)) / LSB; /* flat */
    assert_abs(staircase_move_lsb(TERM_B, c, pts, n, LSB, TAU0), b, 1e-12);
    assert_true(b > 0.15 && b < 0.25);
    double k = 0.1 * sqrt(model_basis(TERM_K, 2048, TAU0)) / LSB; /* the longest tau */
    assert_abs(staircase_move_lsb(TERM_K, c, pts, n, LSB, TAU0), k, 1e-12);
    assert_true(isnan(staircase_move_lsb(TERM_K, c, pts, 0, LSB, TAU0)));
}

static void test_staircase_flags_sub_lsb_term_beside_another(void **state)
{
    (void)state;
    struct avar_point pts[16];
    size_t n = grid(pts);
    /* K 0.1 + B 0.02 + the floor's N_q at the rounding's white level: B flagged, K not */
    double c[TERM_COUNT] = {[TERM_N] = 0.0012, [TERM_K] = 0.1, [TERM_B] = 0.02};
    unsigned mask = BIT(N) | BIT(K) | BIT(B);
    assert_true(staircase_term(TERM_B, c, mask, BIT(N), pts, n, LSB, TAU0));
    assert_false(staircase_term(TERM_K, c, mask, BIT(N), pts, n, LSB, TAU0));
    assert_false(staircase_term(TERM_N, c, mask, BIT(N), pts, n, LSB, TAU0));
    /* K fitted as 0 beside B still carries the staircase (the scene names it) */
    c[TERM_K] = 0.0;
    assert_true(staircase_term(TERM_B, c, mask, BIT(N), pts, n, LSB, TAU0));
    /* dithered: N 0.02 deg/sqrt(s), 4 LSB per sample */
    c[TERM_K] = 0.1;
    c[TERM_N] = 0.02;
    assert_false(staircase_term(TERM_B, c, mask, 0, pts, n, LSB, TAU0));
    /* B alone: its own staircase, the replicas' too */
    c[TERM_N] = 0.0012;
    assert_false(staircase_term(TERM_B, c, BIT(N) | BIT(B), BIT(N), pts, n, LSB, TAU0));
    /* B 0.1: 0.9 LSB per tau */
    c[TERM_B] = 0.1;
    assert_false(staircase_term(TERM_B, c, mask, BIT(N), pts, n, LSB, TAU0));
    assert_false(staircase_term(TERM_B, c, mask, BIT(N), pts, n, 0.0, TAU0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_staircase_dither_from_n_and_q),
        cmocka_unit_test(test_staircase_move_per_tau),
        cmocka_unit_test(test_staircase_flags_sub_lsb_term_beside_another),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * test_devtable.c - deviation tables (analysis/devtable.c): the --deviation list, a tau's
 * row independent of the other tau of the grid, a 2-sample record's one row, a list with
 * more than 128 values kept whole, the decade grid 1-2-4, Theo1's even m, and a list
 * value beyond the estimator's limit counted; taugrid_build() thinning a long list.
 */
#include "testutil.h"

#include "analysis/devtable.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A seeded white-noise record of @n rates (xorshift, Box-Muller). */
static double *white(size_t n, uint64_t seed)
{
    double *y = malloc(n * sizeof *y);
    for (size_t i = 0; y && i < n; i++) {
        double u[2];
        for (int k = 0; k < 2; k++) {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            u[k] = ((double)(seed >> 11) + 0.5) / 9007199254740992.0;
        }
        y[i] = sqrt(-2.0 * log(u[0])) * cos(6.283185307179586 * u[1]);
    }
    return y;
}

static void test_devtable_parse_kinds(void **state)
{
    unsigned k;
    char why[200];
    (void)state;
    assert_int_equal(devtable_parse_kinds("adev,MDEV,theo1", &k, why, sizeof why), 0);
    assert_int_equal(k, (1u << DEV_ADEV) | (1u << DEV_MDEV) | (1u << DEV_THEO1));
    assert_int_equal(devtable_parse_kinds("all", &k, why, sizeof why), 0);
    assert_int_equal(k, (1u << DEV_KINDS) - 1u);
    assert_int_equal(devtable_parse_kinds("adev,pdev", &k, why, sizeof why), -EINVAL);
    assert_non_null(strstr(why, "'pdev' is not a deviation"));
    assert_int_equal(devtable_parse_kinds(",", &k, why, sizeof why), -EINVAL);
}

/* The row of m = 512 is the same whatever else the grid holds (issue 14's GPS case). */
static void test_devtable_row_independent_of_the_other_tau(void **state)
{
    size_t n = 8192;
    double *y = white(n, 14);
    struct devtable_input in = {.rate = y, .n = n, .tau0 = 1.0};
    const double from64[] = {64, 128, 256, 512};
    struct devtable_grid oct = {.kind = AVAR_GRID_OCTAVE}, list = {.taus_s = from64, .ntaus = 4};
    struct devtable a, b;
    unsigned k = (1u << DEV_OADEV) | (1u << DEV_MDEV);
    (void)state;
    assert_non_null(y);
    assert_int_equal(devtable_build(&in, k, &oct, 0.683, &a), 0);
    assert_int_equal(devtable_build(&in, k, &list, 0.683, &b), 0);
    size_t found = 0;
    for (size_t i = 0; i < a.nrows; i++)
        for (size_t j = 0; j < b.nrows; j++)
            if (a.rows[i].kind == b.rows[j].kind && a.rows[i].m == b.rows[j].m) {
                assert_int_equal(a.rows[i].alpha, b.rows[j].alpha);
                assert_true(a.rows[i].edf == b.rows[j].edf || isnan(a.rows[i].edf));
                assert_true(a.rows[i].lo == b.rows[j].lo || isnan(a.rows[i].lo));
                found++;
            }
    assert_int_equal(found, 8);
    devtable_free(&a);
    devtable_free(&b);
    free(y);
}

/* Two rates: ADEV at m = 1, one term, |y1 - y0| / sqrt(2). */
static void test_devtable_two_samples_one_row(void **state)
{
    const double y[] = {1.5, -0.5};
    struct devtable_input in = {.rate = y, .n = 2, .tau0 = 1.0};
    struct devtable_grid oct = {.kind = AVAR_GRID_OCTAVE};
    struct devtable t;
    (void)state;
    assert_int_equal(devtable_build(&in, 1u << DEV_ADEV, &oct, 0.683, &t), 0);
    assert_int_equal(t.nrows, 1);
    assert_int_equal(t.rows[0].m, 1);
    assert_int_equal(t.rows[0].terms, 1);
    assert_true(fabs(t.rows[0].dev - sqrt(2.0)) < 1e-15);
    assert_int_equal(t.rows[0].alpha, DEVTABLE_NO_ALPHA); /* nothing to identify from */
    /* the widest interval of any noise type (devtable.h), around the estimate */
    assert_true(t.rows[0].edf > 0.0 && t.rows[0].lo > 0.0);
    assert_true(t.rows[0].lo <= t.rows[0].dev && t.rows[0].dev <= t.rows[0].hi);
    devtable_free(&t);
}

/* 200 tau values all tabulated; decade 1-2-4; Theo1 even m only; beyond the limit said. */
static void test_devtable_grids(void **state)
{
    size_t n = 4000;
    double *y = white(n, 3), taus[201];
    struct devtable_input in = {.rate = y, .n = n, .tau0 = 0.01};
    struct devtable t;
    char note[400];
    (void)state;
    for (int i = 0; i < 200; i++)
        taus[i] = 0.01 * (i + 1);
    taus[200] = 30.0; /* m = 3000: beyond HDEV's n/3 */
    struct devtable_grid list = {.taus_s = taus, .ntaus = 201};
    assert_int_equal(devtable_build(&in, 1u << DEV_HDEV, &list, 0.683, &t), 0);
    assert_int_equal(t.nrows, 200);
    assert_int_equal(t.note[DEV_HDEV].beyond, 1);
    assert_non_null(strstr(devtable_note_text(&t, note, sizeof note), "hdev: 1 beyond"));
    devtable_free(&t);
    struct devtable_grid dec = {.kind = AVAR_GRID_DECADE};
    assert_int_equal(devtable_build(&in, 1u << DEV_ADEV, &dec, 0.683, &t), 0);
    const uint64_t want[] = {1, 2, 4, 10, 20, 40, 100, 200, 400, 1000};
    assert_int_equal(t.nrows, 10);
    for (size_t i = 0; i < 10; i++)
        assert_int_equal(t.rows[i].m, want[i]);
    devtable_free(&t);
    struct devtable_grid oct = {.kind = AVAR_GRID_OCTAVE};
    assert_int_equal(devtable_build(&in, 1u << DEV_THEO1, &oct, 0.683, &t), 0);
    for (size_t i = 0; i < t.nrows; i++)
        assert_int_equal(t.rows[i].m % 2, 0);
    assert_int_equal(t.odd[DEV_THEO1], 1);
    devtable_free(&t);
    free(y);
}

/* A list of 200 m for the fit: thinned to 128, first and last kept, said. */
static void test_devtable_fit_list_thinned(void **state)
{
    double taus[200];
    uint64_t m[128];
    struct taugrid_note note;
    char text[400];
    (void)state;
    for (int i = 0; i < 200; i++)
        taus[i] = i + 1.0;
    size_t k = taugrid_build(AVAR_GRID_OCTAVE, 0, taus, 200, 1.0, 1000, m, 128, &note);
    assert_int_equal(k, 128);
    assert_int_equal(m[0], 1);
    assert_int_equal(m[127], 200);
    assert_int_equal(note.thinned, 72);
    assert_non_null(strstr(taugrid_note_text(&note, 1.0, text, sizeof text),
                           "200 tau points asked, 128 analyzed"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_devtable_parse_kinds),
        cmocka_unit_test(test_devtable_row_independent_of_the_other_tau),
        cmocka_unit_test(test_devtable_two_samples_one_row),
        cmocka_unit_test(test_devtable_grids),
        cmocka_unit_test(test_devtable_fit_list_thinned),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

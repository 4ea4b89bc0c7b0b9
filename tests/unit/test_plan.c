/*
 * test_plan.c - the record-length planner (bench/plan.c), checked against tradeoff runs:
 * the predicted relative 95 % half-width against the median (hi - lo) / 2 / effective of
 * the bootstrap intervals of 20 seeded runs (tradeoff_job(), base setting, 50 replicas),
 * for N and K of quick.ini's gyro X and for N and B of config/calib-b.ini.
 *
 * Tolerance: predicted / measured within [0.7, 1.43] (a factor 1.43 either way). This is
 * the model's stated accuracy, not a statistical bound: plan.h's one-point EDF model
 * ignores what neighbouring tau points add and how they correlate. Measured with 200
 * runs and 200 replicas (an earlier measurement; docs/analysis.md has the latest): quick
 * N 1.09, K 1.12; calib-b N 0.83, B 1.24. The sampling error of a 20-run median is a
 * few % (the K and B half-widths scale with their estimates, relative sd 10-15 %: ~3-4 % for the
 * median), small beside the tolerance. Also: plan_length() returns the shortest record within its 1
 * % bisection; N's needed length scales as 1 / target^2 (its half-width as 1 / sqrt(n)); bad
 * arguments.
 */
#include "testutil.h"

#include "bench/plan.h"
#include "core/scene.h"
#include "bench/tradeoff.h"

#include <errno.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RUNS 20
#define REPS 50

static void load(const char *path, struct scene *sc)
{
    char err[SCENE_ERR_MAX] = "";
    if (scene_load(path, sc, err, sizeof err) != 0) {
        print_error("%s\n", err);
        fail();
    }
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median measured relative half-width of each of gyro 0's terms (terms.h order). */
static void measured(const struct scene *sc, double hw[TERM_COUNT])
{
    static double v[TERM_COUNT][RUNS];
    struct tradeoff_setting set[TRADEOFF_MAX_SETTINGS];
    struct tradeoff_row rows[SCENE_MAX_GYROS * TERM_COUNT];
    size_t n;
    tradeoff_settings(sc, NULL, set);
    for (unsigned r = 0; r < RUNS; r++) {
        assert_int_equal(tradeoff_job(sc, &set[0], 0, r, REPS, rows, &n), 0);
        for (size_t i = 0; i < n; i++)
            if (strcmp(rows[i].gyro, sc->gyro[0].name) == 0)
                v[rows[i].term][r] = (rows[i].hi - rows[i].lo) / 2.0 / rows[i].effective;
    }
    for (int t = 0; t < TERM_COUNT; t++) {
        qsort(v[t], RUNS, sizeof v[t][0], cmp);
        hw[t] = (v[t][RUNS / 2 - 1] + v[t][RUNS / 2]) / 2.0;
    }
}

static void check_scene(const char *path, enum term a, enum term b)
{
    static struct scene sc;
    double hw[TERM_COUNT];
    enum term ts[2] = {a, b};
    load(path, &sc);
    measured(&sc, hw);
    for (int i = 0; i < 2; i++) {
        struct plan_term p;
        assert_int_equal(
            plan_term(&sc.gyro[0], scene_record_tau0(&sc), scene_record_len(&sc), ts[i], 0.95, &p),
            0);
        double ratio = p.halfwidth / hw[ts[i]];
        print_message("%s %s: predicted +-%.3g %%, measured +-%.3g %% (ratio %.3f)\n", path,
                      term_name(ts[i]), 100 * p.halfwidth, 100 * hw[ts[i]], ratio);
        assert_true(ratio >= 0.7 && ratio <= 1.43);
    }
}

static void test_plan_vs_tradeoff_quick(void **state)
{
    (void)state;
    check_scene("config/quick.ini", TERM_N, TERM_K);
}

static void test_plan_vs_tradeoff_b(void **state)
{
    (void)state;
    check_scene("config/calib-b.ini", TERM_N, TERM_B);
}

static double hw_at(const struct scene *sc, enum term t, uint64_t n)
{
    struct plan_term p;
    assert_int_equal(plan_term(&sc->gyro[0], sc->tau0_s, n, t, 0.95, &p), 0);
    return p.halfwidth;
}

static void test_plan_length_shortest(void **state)
{
    (void)state;
    static struct scene sc;
    uint64_t n, n1, n2;
    load("config/quick.ini", &sc);
    assert_int_equal(plan_length(&sc.gyro[0], sc.tau0_s, TERM_K, 0.95, 0.10, &n), 0);
    assert_true(hw_at(&sc, TERM_K, n) <= 0.10);
    assert_true(hw_at(&sc, TERM_K, n - n / 50) > 0.10); /* 2 % shorter misses it */
    assert_int_equal(plan_length(&sc.gyro[0], sc.tau0_s, TERM_N, 0.95, 0.01, &n1), 0);
    assert_int_equal(plan_length(&sc.gyro[0], sc.tau0_s, TERM_N, 0.95, 0.005, &n2), 0);
    assert_rel((double)n2 / (double)n1, 4.0, 0.05);
}

static void test_plan_bad_args(void **state)
{
    (void)state;
    static struct scene sc;
    struct plan_term p;
    uint64_t n;
    load("config/quick.ini", &sc);
    assert_int_equal(plan_term(&sc.gyro[0], sc.tau0_s, 30720, TERM_B, 0.95, &p), -EINVAL);
    assert_int_equal(plan_term(&sc.gyro[0], sc.tau0_s, 8, TERM_N, 0.95, &p), -EINVAL);
    assert_int_equal(plan_term(&sc.gyro[0], 0.0, 30720, TERM_N, 0.95, &p), -EINVAL);
    assert_int_equal(plan_term(&sc.gyro[0], sc.tau0_s, 30720, TERM_N, 1.0, &p), -EINVAL);
    assert_int_equal(plan_length(&sc.gyro[0], sc.tau0_s, TERM_N, 0.95, 0.0, &n), -EINVAL);
    assert_int_equal(plan_length(&sc.gyro[0], sc.tau0_s, TERM_N, 0.95, 1e-9, &n), -ERANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_plan_vs_tradeoff_quick),
        cmocka_unit_test(test_plan_vs_tradeoff_b),
        cmocka_unit_test(test_plan_length_shortest),
        cmocka_unit_test(test_plan_bad_args),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests_name("plan", tests, NULL, NULL);
}

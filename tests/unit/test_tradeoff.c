/*
 * test_tradeoff.c - the speed-accuracy sweep (bench/tradeoff.c): per-job seeds are
 * deterministic and distinct; the settings of a scene without and with B, the caps;
 * scaled scenes; a job gives the same rows every time and other numbers for another run;
 * its rows against a direct analysis (effective N, interval); job files round-trip; the
 * summary's median, coverage, bias and SE on hand-made rows; and local runs with one and
 * with two workers merge to the same rows (the results do not depend on where jobs ran).
 */
#include "testutil.h"

#include "analysis/analyze.h"
#include "core/scene.h"
#include "bench/tradeoff.h"

#include <errno.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* 1 gyro, 20 s at 128 Hz: 2560 samples, N-K crossover 0.87 s */
#define SMALL                                                                                      \
    "[scene]\nrate = 128 Hz\nduration = 20 s\nseed = 5\n[gyro X]\nN = 0.05 deg/sqrt(s)\n"          \
    "K = 0.1 deg/s/sqrt(s)\n"

static void parse(const char *text, struct scene *sc)
{
    char err[SCENE_ERR_MAX] = "";
    if (scene_parse(text, "tradeoff.ini", sc, err, sizeof err) != 0) {
        print_error("scene_parse: %s\n", err);
        fail();
    }
}

static void test_tradeoff_seed_distinct(void **state)
{
    (void)state;
    enum { S = 10, R = 100 };
    static uint64_t seen[S * R];
    size_t n = 0;
    for (unsigned s = 0; s < S; s++)
        for (unsigned r = 0; r < R; r++) {
            uint64_t v = tradeoff_seed(1, s, r);
            assert_true(v == tradeoff_seed(1, s, r));
            for (size_t i = 0; i < n; i++)
                assert_true(seen[i] != v);
            seen[n++] = v;
        }
    assert_true(tradeoff_seed(1, 0, 0) != tradeoff_seed(2, 0, 0));
}

static void test_tradeoff_settings_scenes(void **state)
{
    (void)state;
    static struct scene sc;
    struct tradeoff_setting set[TRADEOFF_MAX_SETTINGS];
    parse(SMALL, &sc);
    size_t n = tradeoff_settings(&sc, NULL, set);
    assert_int_equal(n, 9); /* no B: no generator setting */
    assert_string_equal(set[0].name, "base");
    assert_string_equal(set[6].name, "grid=all");
    assert_true(set[6].skipped); /* m_max 640 > 128 points */
    for (size_t i = 0; i < n; i++)
        if (i != 6)
            assert_false(set[i].skipped);
    parse("[scene]\nrate = 16 Hz\nduration = 2 s\n[gyro X]\nN = 0.05 deg/sqrt(s)\n"
          "B = 0.01 deg/s\n",
          &sc);
    n = tradeoff_settings(&sc, NULL, set);
    assert_int_equal(n, 10);
    assert_string_equal(set[9].name, "bgen=kasdin");
    assert_false(set[6].skipped); /* 256 samples: m_max 64, every m fits */
    assert_true(set[1].skipped);  /* 0.25 x 256 = 64 samples: fine ... */
    struct tradeoff_limits lim = {.max_samples = 1000};
    parse(SMALL, &sc);
    n = tradeoff_settings(&sc, &lim, set);
    assert_true(set[2].skipped && set[3].skipped); /* 4x, 16x of 2560 > 1000 */
    assert_non_null(strstr(set[3].why, "cap"));
}

static void test_tradeoff_scene_scaled(void **state)
{
    (void)state;
    static struct scene sc, out;
    struct tradeoff_setting set[TRADEOFF_MAX_SETTINGS];
    parse(SMALL, &sc);
    tradeoff_settings(&sc, NULL, set);
    assert_int_equal(tradeoff_scene(&sc, &set[3], &out), 0);
    assert_int_equal(out.samples, 16 * 2560);
    assert_int_equal(out.reads, 16 * 2560);
    assert_int_equal(tradeoff_scene(&sc, &set[1], &out), 0);
    assert_int_equal(out.samples, 640);
    struct tradeoff_setting tiny = set[0];
    tiny.length_x = 0.001;
    assert_int_equal(tradeoff_scene(&sc, &tiny, &out), -EDOM);
}

static void test_tradeoff_job_deterministic(void **state)
{
    (void)state;
    static struct scene sc;
    struct tradeoff_setting set[TRADEOFF_MAX_SETTINGS];
    struct tradeoff_row a[SCENE_MAX_GYROS * TERM_COUNT], b[SCENE_MAX_GYROS * TERM_COUNT];
    size_t na, nb;
    parse(SMALL, &sc);
    tradeoff_settings(&sc, NULL, set);
    assert_int_equal(tradeoff_job(&sc, &set[0], 0, 3, 20, a, &na), 0);
    assert_int_equal(tradeoff_job(&sc, &set[0], 0, 3, 20, b, &nb), 0);
    assert_int_equal(na, 2);
    assert_int_equal(nb, 2);
    for (size_t i = 0; i < na; i++) {
        assert_true(a[i].estimate == b[i].estimate && a[i].lo == b[i].lo && a[i].hi == b[i].hi);
        assert_true(a[i].seed == tradeoff_seed(5, 0, 3));
        assert_true(a[i].lo < a[i].estimate && a[i].estimate < a[i].hi);
        assert_int_equal(a[i].samples, 2560);
    }
    assert_int_equal(a[0].term, TERM_N);
    assert_rel(a[0].effective, analyze_effective_n(0.05, sc.gyro[0].lsb_dps, sc.tau0_s), 1e-12);
    assert_int_equal(tradeoff_job(&sc, &set[0], 0, 4, 20, b, &nb), 0);
    assert_true(a[0].estimate != b[0].estimate);
}

static void test_tradeoff_rows_round_trip(void **state)
{
    (void)state;
    struct tradeoff_row r[2] = {
        {.setting = 3,
         .run = 7,
         .name = "len=16x",
         .seed = 123456789012345ull,
         .gyro = "X",
         .term = TERM_K,
         .injected = 0.1,
         .effective = 0.1,
         .estimate = 0.0987654321,
         .lo = 0.08,
         .hi = 0.12,
         .verdict = VERDICT_PASS,
         .samples = 491520,
         .sim_s = 0.5,
         .analysis_s = 7.25},
        {.setting = 8,
         .name = "fit=slope",
         .gyro = "gyro-2.b",
         .term = TERM_N,
         .injected = 0.05,
         .effective = 0.0500174,
         .estimate = NAN,
         .lo = NAN,
         .hi = NAN,
         .failed = true},
    };
    char path[] = "/tmp/test_tradeoff_XXXXXX", err[256];
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    assert_int_equal(tradeoff_write_rows(f, r, 2), 0);
    fclose(f);
    struct tradeoff_row *got = NULL;
    size_t n = 0, cap = 0;
    assert_int_equal(tradeoff_read_rows(path, &got, &n, &cap, err, sizeof err), 0);
    unlink(path);
    assert_int_equal(n, 2);
    assert_int_equal(got[0].setting, 3);
    assert_int_equal(got[0].run, 7);
    assert_string_equal(got[0].name, "len=16x");
    assert_true(got[0].seed == 123456789012345ull);
    assert_int_equal(got[0].term, TERM_K);
    assert_rel(got[0].estimate, 0.0987654321, 1e-10);
    assert_int_equal(got[0].verdict, VERDICT_PASS);
    assert_rel(got[0].analysis_s, 7.25, 1e-6);
    assert_string_equal(got[1].gyro, "gyro-2.b");
    assert_true(got[1].failed && isnan(got[1].estimate));
    free(got);
}

static void test_tradeoff_summary_hand_made(void **state)
{
    (void)state;
    /* 4 runs of one term, effective 1: estimates 0.9 1.0 1.1 1.4, intervals covering 3 */
    static const double est[] = {0.9, 1.0, 1.1, 1.4}, lo[] = {0.8, 0.9, 1.05, 0.95},
                        hi[] = {1.2, 1.1, 1.3, 1.6};
    struct tradeoff_row r[5];
    for (int i = 0; i < 4; i++)
        r[i] = (struct tradeoff_row){.setting = 1,
                                     .run = (unsigned)i,
                                     .name = "s",
                                     .gyro = "X",
                                     .term = TERM_N,
                                     .effective = 1.0,
                                     .estimate = est[i],
                                     .lo = lo[i],
                                     .hi = hi[i],
                                     .sim_s = 0.1 * i,
                                     .analysis_s = 1};
    r[4] = (struct tradeoff_row){.setting = 0,
                                 .name = "base",
                                 .gyro = "X",
                                 .term = TERM_N,
                                 .effective = 1.0,
                                 .estimate = NAN,
                                 .failed = true};
    struct tradeoff_stat *st;
    long n = tradeoff_summarize(r, 5, &st);
    assert_int_equal(n, 2);
    assert_int_equal(st[0].setting, 0); /* sorted by setting */
    assert_int_equal(st[0].runs, 1);
    assert_int_equal(st[0].covered, 0); /* a failed analysis is not covered */
    assert_int_equal(st[1].runs, 4);
    assert_int_equal(st[1].covered, 3);
    assert_rel(st[1].coverage, 0.75, 1e-15);
    assert_rel(st[1].median_rel_err, 0.1, 1e-12);                        /* of 0.1 0 0.1 0.4 */
    assert_rel(st[1].median_width, (1.3 / 1.05 + 1.2 / 0.8) / 2, 1e-12); /* middle two */
    assert_rel(st[1].bias_rel, 0.1, 1e-12);
    double sd = sqrt(((0.2 * 0.2) + (0.1 * 0.1) + 0 + (0.3 * 0.3)) / 3.0);
    assert_rel(st[1].se_rel, sd / 2.0, 1e-12);
    assert_rel(st[1].median_wall_s, 1.15, 1e-12);
    free(st);
}

/* Rows of @dir, sorted as merged. */
static size_t merged(const char *dir, struct tradeoff_row **rows)
{
    struct tradeoff_stat *st = NULL;
    size_t n = 0;
    char err[256];
    long ns = tradeoff_merge(dir, &st, rows, &n, err, sizeof err);
    if (ns < 0)
        print_error("merge %s: %s\n", dir, err);
    assert_true(ns > 0);
    free(st);
    return n;
}

static void test_tradeoff_workers_same_rows(void **state)
{
    (void)state;
    static struct scene sc;
    struct tradeoff_setting set[TRADEOFF_MAX_SETTINGS];
    char d1[] = "/tmp/test_tradeoff_w1_XXXXXX", d2[] = "/tmp/test_tradeoff_w2_XXXXXX";
    parse(SMALL, &sc);
    tradeoff_settings(&sc, NULL, set);
    assert_non_null(mkdtemp(d1));
    assert_non_null(mkdtemp(d2));
    /* settings 0 and 7 (non-overlapping) only, 3 runs each: 6 jobs */
    assert_int_equal(tradeoff_run_jobs(&sc, set, 1, 3, 20, -1, -1, 1, d1), 0);
    assert_int_equal(tradeoff_run_jobs(&sc, set, 8, 3, 20, 7, -1, 1, d1), 0);
    assert_int_equal(tradeoff_run_jobs(&sc, set, 1, 3, 20, -1, -1, 2, d2), 0);
    for (unsigned r = 0; r < 3; r++) /* as --only S:R jobs would, one at a time */
        assert_int_equal(tradeoff_run_jobs(&sc, set, 8, 3, 20, 7, (int)r, 2, d2), 0);
    struct tradeoff_row *a, *b;
    size_t na = merged(d1, &a), nb = merged(d2, &b);
    assert_int_equal(na, 12);
    assert_int_equal(nb, 12);
    for (size_t i = 0; i < na; i++) {
        assert_int_equal(a[i].setting, b[i].setting);
        assert_int_equal(a[i].run, b[i].run);
        assert_true(a[i].estimate == b[i].estimate && a[i].lo == b[i].lo && a[i].hi == b[i].hi);
    }
    free(a);
    free(b);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s %s", d1, d2);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tradeoff_seed_distinct),
        cmocka_unit_test(test_tradeoff_settings_scenes),
        cmocka_unit_test(test_tradeoff_scene_scaled),
        cmocka_unit_test(test_tradeoff_job_deterministic),
        cmocka_unit_test(test_tradeoff_rows_round_trip),
        cmocka_unit_test(test_tradeoff_summary_hand_made),
        cmocka_unit_test(test_tradeoff_workers_same_rows),
    };
    gsl_set_error_handler_off();
    return cmocka_run_group_tests_name("tradeoff", tests, NULL, NULL);
}

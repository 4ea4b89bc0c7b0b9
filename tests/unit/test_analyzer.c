/*
 * test_analyzer.c - a scene's gyros from stream to report (analysis/analyzer.c), on a small
 * simulated stream: the scene's run made by simrun (the frames gyro-sim would send) and fed
 * frame by frame into the stream analyzer_stream_open() sets up, with its end-of-run frame,
 * then analyzer_run(). Checked: every sample arrives; each gyro's N (white rate noise, the
 * only term) is recovered near its effective truth N_eff (analyze.h) inside its interval
 * and passes; the same stream judged against a scene claiming half the N fails that gyro
 * and the run; a gyro that sent nothing is an error (exit 3); the per-record entry point's
 * error messages and characterization (no scene: no verdict); the exit-code mapping.
 */
#include "testutil.h"

#include "analysis/analyze.h"
#include "analysis/analyzer.h"
#include "analysis/report.h"
#include "analysis/stream.h"
#include "core/scene.h"
#include "core/terms.h"
#include "sim/simrun.h"

#include <errno.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <linux/can.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define N_X 0.05
#define N_Y 0.03
#define SCENE_HEAD                                                                                 \
    "[scene]\nname = unit\nrate = 256 Hz\nduration = 60 s\nseed = 5\n"                             \
    "[gyro X]\ncan_id = 0x250\nN = 0.05 deg/sqrt(s)\n"
#define SCENE_TEXT   SCENE_HEAD "[gyro Y]\ncan_id = 0x251\nN = 0.03 deg/sqrt(s)\n"
#define SCENE_HALF_Y SCENE_HEAD "[gyro Y]\ncan_id = 0x251\nN = 0.015 deg/sqrt(s)\n"

/* Large: static. */
static struct scene sc, sc_half;
static struct stream st;
static struct analyzer_results res;
static struct report rep;

static const struct analyzer_options opts = {
    .fit = ANALYZE_FIT_SCENE,
    .grid = AVAR_GRID_OCTAVE,
    .est = AVAR_OVERLAPPING,
    .confidence = 0.95,
    .bootstrap = 20,
    .seed = 1,
    .source = "test",
};

/* The scene's run into st, every frame fed but gyro @skip's (none: -1), then (@end) the
   end-of-run frame. */
static void simulate(const struct scene *s, int skip, bool end_frame)
{
    struct simrun_frame fr[SIMRUN_FRAMES_MAX];
    uint8_t end[FRAME_DLC];
    size_t n;
    char err[256] = "";

    assert_int_equal(analyzer_stream_open(s, &st, 0.0), 0);
    struct simrun *r = simrun_create(s, s->seed, false, err, sizeof err);
    assert_non_null(r);
    while (simrun_step_frames(r, fr, &n, NULL) == 0) {
        for (size_t i = 0; i < n; i++) {
            uint32_t id = fr[i].id | (fr[i].extended ? CAN_EFF_FLAG : 0u);
            if (skip >= 0 && id == scene_gyro_id(&s->gyro[skip]))
                continue;
            assert_int_equal(stream_feed(&st, id, fr[i].data, fr[i].len, NULL), 0);
        }
    }
    simrun_end_frame(r, end);
    if (end_frame)
        assert_int_equal(stream_feed(&st, s->end_id, end, FRAME_DLC, NULL), 0);
    simrun_destroy(r);
    assert_int_equal(stream_finish(&st), 0);
    assert_int_equal(st.ended, end_frame);
}

static int setup(void **state)
{
    char err[256] = "";
    (void)state;
    if (scene_parse(SCENE_TEXT, "unit.ini", &sc, err, sizeof err) != 0 ||
        scene_parse(SCENE_HALF_Y, "unit.ini", &sc_half, err, sizeof err) != 0)
        return -1;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    stream_free(&st);
    return 0;
}

/* Gyro @i's N: present, injected @n_inj, effective N_eff, estimate near it, inside [lo, hi]. */
static void check_n_recovered(size_t i, double n_inj)
{
    const struct analyze_result *ar = rep.g[i].ar;
    assert_non_null(ar);
    const struct analyze_term *t = &ar->term[TERM_N];
    double n_eff = analyze_effective_n(n_inj, sc.gyro[i].lsb_dps, sc.tau0_s);
    print_message("gyro %s: N %.6g [%.6g, %.6g], N_eff %.6g\n", rep.g[i].name, t->estimate, t->lo,
                  t->hi, n_eff);
    assert_true(t->present);
    assert_true(t->has_injected);
    assert_rel(t->injected, n_inj, 1e-15);
    assert_rel(t->effective, n_eff, 1e-15);
    assert_rel(t->estimate, n_eff, 0.03);
    assert_true(t->lo < n_eff && n_eff < t->hi);
    for (int k = 0; k < TERM_COUNT; k++)
        if (k != TERM_N)
            assert_false(ar->term[k].present); /* only the scene's terms are fitted */
    assert_int_equal(ar->samples, sc.samples);
    assert_int_equal(ar->missing, 0);
}

static void test_analyzer_run_recovers_scene_n(void **state)
{
    (void)state;
    simulate(&sc, -1, true);
    assert_int_equal(st.ngyros, 2);
    for (size_t i = 0; i < 2; i++) {
        assert_int_equal(st.g[i].n, sc.samples);
        assert_int_equal(st.g[i].lost + st.g[i].duplicates + st.g[i].crc_errors, 0);
    }
    assert_int_equal(sc.samples, 15360);
    assert_int_equal(analyzer_run(&sc, &st, &opts, &res, &rep), 0);
    assert_string_equal(rep.scene, "unit");
    assert_string_equal(rep.source, "test");
    assert_string_equal(rep.fit, "scene");
    assert_int_equal(rep.ngyros, 2);
    assert_int_equal(rep.failed, 0);
    assert_ptr_equal(rep.st, &st);
    assert_string_equal(rep.g[0].name, "X");
    assert_string_equal(rep.g[1].name, "Y");
    assert_ptr_equal(rep.g[1].sg, &st.g[1]);
    assert_rel(rep.g[0].tau0, 1.0 / 256.0, 1e-15);
    assert_rel(rep.g[0].lsb, sc.gyro[0].lsb_dps, 0.0);
    check_n_recovered(0, N_X);
    check_n_recovered(1, N_Y);
    assert_int_equal(rep.g[0].ar->verdict, VERDICT_PASS);
    assert_int_equal(rep.g[1].ar->verdict, VERDICT_PASS);
    assert_int_equal(rep.verdict, VERDICT_PASS);
    assert_int_equal(analyzer_exit_code(&rep), 0);
}

/* The same stream against a scene claiming Y's N is half what it is: Y fails, so the run. */
static void test_analyzer_run_wrong_scene_fails(void **state)
{
    (void)state;
    simulate(&sc, -1, true);
    assert_int_equal(analyzer_run(&sc_half, &st, &opts, &res, &rep), 0);
    assert_int_equal(rep.failed, 0);
    assert_non_null(rep.g[0].ar);
    assert_non_null(rep.g[1].ar);
    assert_int_equal(rep.g[0].ar->verdict, VERDICT_PASS);
    const struct analyze_term *t = &rep.g[1].ar->term[TERM_N];
    assert_rel(t->injected, N_Y / 2, 1e-15);
    assert_true(t->lo > t->effective); /* the estimate's interval lies above the claim */
    assert_int_equal(t->verdict, VERDICT_FAIL);
    assert_int_equal(rep.g[1].ar->verdict, VERDICT_FAIL);
    assert_int_equal(rep.verdict, VERDICT_FAIL);
    assert_int_equal(analyzer_exit_code(&rep), 1);
}

/* Gyro Y's frames never arrive: with the end frame its 15360 positions are all lost,
   without it there is no timeline at all; either way no frames received. */
static void test_analyzer_run_gyro_without_frames(void **state)
{
    (void)state;
    for (int end = 1; end >= 0; end--) {
        stream_free(&st);
        simulate(&sc, 1, end);
        assert_int_equal(st.g[1].frames, 0);
        assert_int_equal(st.g[1].n, end ? sc.samples : 0);
        assert_int_equal(st.g[1].lost, end ? sc.samples : 0);
        assert_int_equal(analyzer_run(&sc, &st, &opts, &res, &rep), 0);
        assert_non_null(rep.g[0].ar);
        assert_int_equal(rep.g[0].ar->verdict, VERDICT_PASS);
        assert_null(rep.g[1].ar);
        assert_string_equal(rep.g[1].error, "no frames received");
        assert_int_equal(rep.failed, 1);
        assert_int_equal(rep.verdict, VERDICT_FAIL); /* a gyro without a result counts as fail */
        assert_int_equal(analyzer_exit_code(&rep), 3);
    }
}

static void test_analyzer_record_errors_and_characterization(void **state)
{
    static int16_t c[4096];
    const struct analyze_record rec = {.counts = c, .n = 4096, .lsb = 0.07326, .tau0 = 0.01};
    const struct analyze_record tiny = {.counts = c, .n = 3, .lsb = 0.07326, .tau0 = 0.01};
    (void)state;
    for (size_t i = 0; i < 4096; i++)
        c[i] = 17; /* constant: no noise above one LSB */
    assert_int_equal(analyzer_run_record("rec.csv", &rec, NULL, NULL, &opts, &res, &rep), 0);
    assert_string_equal(rep.scene, "(none)");
    assert_string_equal(rep.fit, "auto"); /* no scene gyro: "scene" becomes "auto" */
    assert_int_equal(rep.ngyros, 1);
    assert_string_equal(rep.g[0].name, "rec.csv");
    /* characterized (analyze.c constant_bound): N 0 in [0, bound], the white N at which
     * 4096 samples stay in one count with probability 5 %: 0.5 LSB sqrt(tau0) / z_p,
     * p = (1 + 0.05^(1/4096)) / 2 */
    assert_non_null(rep.g[0].ar);
    assert_int_equal(rep.failed, 0);
    assert_int_equal(rep.g[0].ar->mask, TERM_BIT(TERM_N));
    assert_true(rep.g[0].ar->term[TERM_N].estimate == 0.0);
    double z = gsl_cdf_ugaussian_Pinv((1.0 + pow(0.05, 1.0 / 4096.0)) / 2.0);
    assert_rel(rep.g[0].ar->term[TERM_N].hi, 0.5 * 0.07326 * sqrt(0.01) / z, 1e-9);
    assert_int_equal(rep.verdict, VERDICT_NONE);
    assert_int_equal(analyzer_exit_code(&rep), 0);

    assert_int_equal(analyzer_run_record("tiny.csv", &tiny, NULL, NULL, &opts, &res, &rep), 0);
    assert_string_equal(rep.g[0].error, "too few samples or tau points for the scene's terms");
    assert_int_equal(analyzer_exit_code(&rep), 3);

    /* the simulated gyro X as a record without a scene: characterized, no verdict */
    simulate(&sc, -1, true);
    const struct analyze_record rx = {
        .counts = st.g[0].counts, .n = st.g[0].n, .lsb = sc.gyro[0].lsb_dps, .tau0 = sc.tau0_s};
    struct analyzer_options o = opts;
    o.terms = TERM_BIT(TERM_N);
    assert_int_equal(analyzer_run_record("x.log", &rx, NULL, NULL, &o, &res, &rep), 0);
    assert_int_equal(rep.failed, 0);
    assert_non_null(rep.g[0].ar);
    assert_false(rep.g[0].ar->term[TERM_N].has_injected);
    assert_int_equal(rep.verdict, VERDICT_NONE);
    assert_int_equal(analyzer_exit_code(&rep), 0);
    double n_eff = analyze_effective_n(N_X, sc.gyro[0].lsb_dps, sc.tau0_s);
    assert_rel(rep.g[0].ar->term[TERM_N].estimate, n_eff, 0.03);
    /* and against its scene gyro: the same verdict as analyzer_run's */
    assert_int_equal(analyzer_run_record("x.log", &rx, &sc, &sc.gyro[0], &opts, &res, &rep), 0);
    assert_string_equal(rep.scene, "unit");
    assert_string_equal(rep.g[0].name, "X");
    assert_int_equal(rep.verdict, VERDICT_PASS);
}

static void test_analyzer_exit_code_mapping(void **state)
{
    static struct report r;
    const struct {
        enum verdict v;
        int failed, want;
    } cases[] = {
        {VERDICT_PASS, 0, 0},           {VERDICT_NONE, 0, 0}, {VERDICT_FAIL, 0, 1},
        {VERDICT_UNIDENTIFIABLE, 0, 1}, {VERDICT_PASS, 1, 3}, {VERDICT_NONE, 1, 3},
    };
    (void)state;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        memset(&r, 0, sizeof r);
        r.verdict = cases[i].v;
        r.failed = cases[i].failed;
        assert_int_equal(analyzer_exit_code(&r), cases[i].want);
    }
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_analyzer_run_recovers_scene_n, setup, teardown),
        cmocka_unit_test_setup_teardown(test_analyzer_run_wrong_scene_fails, setup, teardown),
        cmocka_unit_test_setup_teardown(test_analyzer_run_gyro_without_frames, setup, teardown),
        cmocka_unit_test_setup_teardown(test_analyzer_record_errors_and_characterization, setup,
                                        teardown),
        cmocka_unit_test(test_analyzer_exit_code_mapping),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

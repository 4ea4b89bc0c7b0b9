/*
 * test_report.c - the text table and the JSON report (analysis/report.c), and the exit
 * status mapping (analyzer_exit_code): a hand-built report written to a temporary file,
 * read back with jansson and checked field by field against the schema of report.h;
 * null bounds and drops, present terms only, a failed gyro, an unwritable path, no
 * PATH.tmp left behind, the text table's term lines and verdict, the family-wise rule
 * (JSON "family", "verdict_interval", "tradeoff"; the text header and notes).
 */
#include "testutil.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "analysis/analyze.h"
#include "analysis/analyzer.h"
#include "analysis/report.h"
#include "analysis/stream.h"
#include "core/terms.h"

#define TAU0 (1.0 / 256.0)
#define LSB  0.07326

/* Large structs: static, rebuilt by each test. */
static struct stream st;
static struct analyze_result ar;
static struct report rep;
static char dir[64], path[128], tmp_path[160];

static void fill(void)
{
    static const uint32_t ids[] = {0x250};
    assert_int_equal(stream_init(&st, ids, 1, 0x24F, 1u << 20), 0);
    st.g[0].frames = 30718;
    st.g[0].lost = 2;
    st.g[0].duplicates = 3;
    st.g[0].crc_errors = 4;
    st.g[0].bad_frames = 5;
    st.g[0].saturated = 6;
    st.foreign = 7;
    st.error_frames = 8;
    st.remote_frames = 9;
    st.ended = true;
    st.end.ngyros = 1;
    st.end.samples = 30720;

    memset(&ar, 0, sizeof ar);
    ar.npts = 3;
    for (size_t i = 0; i < ar.npts; i++) {
        uint64_t m = UINT64_C(1) << i;
        ar.pts[i] = (struct avar_point){m, (double)m * TAU0, 30720 - 2 * m + 1,
                                        0.64 / (double)m + 1e-3 * (double)i};
        ar.edf[i] = 20000.0 / (double)m;
        ar.dev_lo[i] = 0.99 * sqrt(ar.pts[i].avar);
        ar.dev_hi[i] = 1.01 * sqrt(ar.pts[i].avar);
        ar.curve_lo[i] = 0.98 * sqrt(ar.pts[i].avar); /* at curve_confidence (JSON "ci") */
        ar.curve_hi[i] = 1.02 * sqrt(ar.pts[i].avar);
    }
    ar.dev_hi[2] = NAN; /* a bound that could not be determined */
    ar.curve_hi[2] = NAN;
    ar.samples = 30720;
    ar.missing = 2;
    ar.mean_dps = 1.11343;
    ar.term[TERM_N] = (struct analyze_term){.present = true,
                                            .has_injected = true,
                                            .injected = 0.05,
                                            .effective = 0.0500175,
                                            .estimate = 0.04984,
                                            .lo = 0.04946,
                                            .hi = 0.05017,
                                            .verdict = VERDICT_PASS};
    ar.term[TERM_K] = (struct analyze_term){.present = true,
                                            .has_injected = true,
                                            .injected = 0.1,
                                            .effective = 0.1,
                                            .estimate = 0.09579,
                                            .lo = 0.08223,
                                            .hi = 0.1183,
                                            .verdict = VERDICT_PASS};
    ar.verdict = VERDICT_PASS;

    memset(&rep, 0, sizeof rep);
    rep.scene = "quick";
    rep.source = "vcan0";
    rep.seed = 1;
    rep.confidence = 0.95;
    rep.bootstrap = 200;
    rep.st = &st;
    rep.fit = "scene";
    rep.drops = 0;
    rep.ngyros = 1;
    rep.g[0] = (struct report_gyro){
        .name = "X", .sg = &st.g[0], .ar = &ar, .error = NULL, .tau0 = TAU0, .lsb = LSB};
    rep.verdict = VERDICT_PASS;
    rep.failed = 0;
}

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/test_report.XXXXXX");
    if (!mkdtemp(dir))
        return -1;
    snprintf(path, sizeof path, "%s/report.json", dir);
    snprintf(tmp_path, sizeof tmp_path, "%s.tmp", path);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    unlink(tmp_path);
    unlink(path);
    rmdir(dir);
    stream_free(&st);
    return 0;
}

/* Write rep, check that no PATH.tmp remains, load it back. */
static json_t *write_and_load(void)
{
    json_error_t jerr;
    unlink(path);
    assert_int_equal(report_json_write(path, &rep), 0);
    assert_int_equal(access(path, F_OK), 0);
    assert_int_not_equal(access(tmp_path, F_OK), 0);
    json_t *root = json_load_file(path, 0, &jerr);
    if (!root)
        fail_msg("%s:%d: %s", path, jerr.line, jerr.text);
    assert_true(json_is_object(root));
    return root;
}

static json_t *get(const json_t *o, const char *key)
{
    json_t *v = json_object_get(o, key);
    if (!v)
        fail_msg("missing key '%s'", key);
    return v;
}

static void check_int(const json_t *o, const char *key, json_int_t want)
{
    json_t *v = get(o, key);
    if (!json_is_integer(v))
        fail_msg("'%s' is not an integer", key);
    assert_int_equal(json_integer_value(v), want);
}

static void check_real(const json_t *o, const char *key, double want)
{
    json_t *v = get(o, key);
    if (!json_is_number(v))
        fail_msg("'%s' is not a number", key);
    /* JSON_REAL_PRECISION(10): ten significant digits */
    assert_rel(json_number_value(v), want, 1e-9);
}

static void check_str(const json_t *o, const char *key, const char *want)
{
    json_t *v = get(o, key);
    if (!json_is_string(v))
        fail_msg("'%s' is not a string", key);
    assert_string_equal(json_string_value(v), want);
}

static void check_null(const json_t *o, const char *key)
{
    if (!json_is_null(get(o, key)))
        fail_msg("'%s' is not null", key);
}

static void check_term(const json_t *terms, enum term t, const char *unit)
{
    const struct analyze_term *at = &ar.term[t];
    json_t *o = get(terms, term_name(t));
    assert_true(json_is_object(o));
    check_str(o, "unit", unit);
    check_real(o, "injected", at->injected);
    check_real(o, "effective", at->effective);
    check_real(o, "estimate", at->estimate);
    check_str(o, "verdict", verdict_name(at->verdict));
    json_t *ci = get(o, "ci");
    assert_true(json_is_array(ci));
    assert_int_equal(json_array_size(ci), 2);
    assert_rel(json_number_value(json_array_get(ci, 0)), at->lo, 1e-9);
    if (isfinite(at->hi))
        assert_rel(json_number_value(json_array_get(ci, 1)), at->hi, 1e-9);
    else
        assert_true(json_is_null(json_array_get(ci, 1)));
}

static void test_report_json_schema(void **state)
{
    (void)state;
    fill();
    json_t *root = write_and_load();

    check_str(root, "schema", "gyrobench-report");
    check_int(root, "schema_version", 1);
    assert_int_equal(REPORT_SCHEMA_VERSION, 1);
    check_str(root, "scene", "quick");
    check_int(root, "seed", 1);
    check_str(root, "source", "vcan0");
    check_str(root, "verdict", "pass");
    check_real(root, "confidence", 0.95);
    check_int(root, "bootstrap_replicas", 200);
    check_str(root, "fit", "scene");

    json_t *bus = get(root, "bus");
    assert_true(json_is_object(bus));
    check_int(bus, "foreign_frames", 7);
    check_int(bus, "error_frames", 8);
    check_int(bus, "remote_frames", 9);
    check_int(bus, "socket_drops", 0);
    assert_true(json_is_true(get(bus, "end_of_run")));
    check_int(bus, "end_samples", 30720);

    json_t *gyros = get(root, "gyros");
    assert_true(json_is_array(gyros));
    assert_int_equal(json_array_size(gyros), 1);
    json_t *g = json_array_get(gyros, 0);
    check_str(g, "name", "X");
    check_int(g, "can_id", 0x250);
    check_int(g, "frames", 30718);
    check_int(g, "lost_samples", 2);
    check_int(g, "duplicates", 3);
    check_int(g, "crc_errors", 4);
    check_int(g, "bad_frames", 5);
    check_int(g, "saturated", 6);
    check_int(g, "samples", 30720);
    check_int(g, "missing_samples", 2);
    check_real(g, "tau0_s", TAU0);
    check_real(g, "lsb_dps", LSB);
    check_real(g, "mean_dps", 1.11343);
    check_str(g, "verdict", "pass");
    check_null(g, "error");

    json_t *terms = get(g, "terms");
    assert_true(json_is_object(terms));
    assert_int_equal(json_object_size(terms), 2);
    check_term(terms, TERM_N, "deg/sqrt(s)");
    check_term(terms, TERM_K, "deg/s/sqrt(s)");

    json_t *avar = get(g, "avar");
    assert_true(json_is_array(avar));
    assert_int_equal(json_array_size(avar), ar.npts);
    for (size_t i = 0; i < ar.npts; i++) {
        json_t *p = json_array_get(avar, i);
        check_real(p, "tau_s", ar.pts[i].tau_s);
        check_int(p, "m", (json_int_t)ar.pts[i].m);
        check_int(p, "clusters", (json_int_t)ar.pts[i].clusters);
        check_real(p, "avar", ar.pts[i].avar);
        check_real(p, "adev", sqrt(ar.pts[i].avar));
        check_real(p, "adev", sqrt(json_number_value(get(p, "avar"))));
        check_real(p, "edf", ar.edf[i]);
        json_t *ci = get(p, "ci");
        assert_true(json_is_array(ci));
        assert_int_equal(json_array_size(ci), 2);
        assert_rel(json_number_value(json_array_get(ci, 0)), ar.curve_lo[i], 1e-9);
        if (isfinite(ar.curve_hi[i]))
            assert_rel(json_number_value(json_array_get(ci, 1)), ar.curve_hi[i], 1e-9);
        else
            assert_true(json_is_null(json_array_get(ci, 1)));
    }
    json_decref(root);
}

/* Socket drops < 0 (a log), an interval open above, and present terms only. */
static void test_report_json_nulls_and_present_terms(void **state)
{
    (void)state;
    fill();
    rep.drops = -1;
    rep.source = "log:run.log";
    ar.term[TERM_K] = (struct analyze_term){0};
    ar.term[TERM_B] = (struct analyze_term){.present = true,
                                            .has_injected = true,
                                            .injected = 0.014,
                                            .effective = 0.014,
                                            .estimate = 0.01,
                                            .lo = 0.001,
                                            .hi = INFINITY,
                                            .verdict = VERDICT_UNIDENTIFIABLE};
    ar.verdict = VERDICT_UNIDENTIFIABLE;
    rep.verdict = VERDICT_UNIDENTIFIABLE;
    json_t *root = write_and_load();
    check_str(root, "source", "log:run.log");
    check_str(root, "verdict", "unidentifiable");
    check_null(get(root, "bus"), "socket_drops");
    json_t *g = json_array_get(get(root, "gyros"), 0);
    check_str(g, "verdict", "unidentifiable");
    json_t *terms = get(g, "terms");
    assert_int_equal(json_object_size(terms), 2);
    assert_non_null(json_object_get(terms, "N"));
    assert_null(json_object_get(terms, "K"));
    assert_null(json_object_get(terms, "R"));
    assert_null(json_object_get(terms, "Q"));
    check_term(terms, TERM_B, "deg/s");
    assert_true(json_is_null(json_array_get(get(get(terms, "B"), "ci"), 1)));
    json_decref(root);
}

/* A record from a file (CSV, raw): no stream, "bus" null, no frame counters. */
static void test_report_json_file_record(void **state)
{
    (void)state;
    fill();
    rep.st = NULL;
    rep.source = "csv:rec.csv";
    rep.fit = "auto";
    rep.drops = -1;
    rep.g[0].sg = NULL;
    json_t *root = write_and_load();
    check_null(root, "bus");
    check_str(root, "fit", "auto");
    json_t *g = json_array_get(get(root, "gyros"), 0);
    check_str(g, "name", "X");
    assert_null(json_object_get(g, "frames"));
    assert_null(json_object_get(g, "can_id"));
    check_int(g, "samples", 30720);
    check_str(g, "verdict", "pass");
    json_decref(root);
}

static void test_report_json_failed_gyro(void **state)
{
    (void)state;
    fill();
    rep.g[0].ar = NULL;
    rep.g[0].error = "no frames received";
    rep.failed = 1;
    rep.verdict = VERDICT_FAIL;
    json_t *root = write_and_load();
    check_str(root, "verdict", "error");
    json_t *g = json_array_get(get(root, "gyros"), 0);
    check_str(g, "name", "X");
    check_str(g, "verdict", "error");
    check_str(g, "error", "no frames received");
    check_int(g, "frames", 30718);
    json_decref(root);
    assert_string_equal(report_overall(&rep), "error");
}

static void test_report_json_unwritable(void **state)
{
    (void)state;
    fill();
    const char *bad = "/nonexistent/dir/x.json";
    int err = report_json_write(bad, &rep);
    assert_true(err < 0);
    assert_int_equal(err, -ENOENT);
    assert_int_not_equal(access(bad, F_OK), 0);
    assert_int_not_equal(access("/nonexistent/dir/x.json.tmp", F_OK), 0);
    /* a directory where the file should be: rename fails */
    char sub[160];
    snprintf(sub, sizeof sub, "%s/adir", dir);
    assert_int_equal(mkdir(sub, 0700), 0);
    char subtmp[176];
    snprintf(subtmp, sizeof subtmp, "%s.tmp", sub);
    err = report_json_write(sub, &rep);
    assert_true(err < 0);
    unlink(subtmp);
    rmdir(sub);
}

static bool has_line(const char *text, const char *prefix, const char *a, const char *b)
{
    const char *p = text;
    while (p && *p) {
        const char *end = strchr(p, '\n');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        char line[512];
        if (len >= sizeof line)
            len = sizeof line - 1;
        memcpy(line, p, len);
        line[len] = '\0';
        if (strncmp(line, prefix, strlen(prefix)) == 0 && (!a || strstr(line, a)) &&
            (!b || strstr(line, b)))
            return true;
        p = end ? end + 1 : NULL;
    }
    return false;
}

/* The text report of rep, malloc'ed. */
static char *text_of(void)
{
    char *buf = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&buf, &size);
    assert_non_null(f);
    assert_int_equal(report_text(f, &rep), 0);
    assert_int_equal(fclose(f), 0);
    return buf;
}

static void test_report_text(void **state)
{
    (void)state;
    fill();
    char *buf = text_of();
    print_message("%s", buf);
    assert_true(has_line(buf, "gyrobench: scene quick", "vcan0", "200 replicas"));
    assert_true(has_line(buf, "bus: foreign frames 7", "socket drops 0", "end of run seen"));
    assert_true(has_line(buf, "gyro X", "0x250", "frames 30718"));
    assert_true(has_line(buf, "    N ", "deg/sqrt(s)", "pass"));
    assert_true(has_line(buf, "    N ", "0.04984", "[0.04946, 0.05017]"));
    assert_true(has_line(buf, "    K ", "deg/s/sqrt(s)", "pass"));
    assert_true(has_line(buf, "    K ", "0.09579", "[0.08223, 0.1183]"));
    assert_false(has_line(buf, "    B ", NULL, NULL));
    assert_true(has_line(buf, "    verdict: pass", NULL, NULL));
    assert_true(has_line(buf, "verdict: pass", NULL, NULL));
    free(buf);

    /* a failed gyro: its reason, and the run's verdict "error" */
    rep.g[0].ar = NULL;
    rep.g[0].error = "no frames received";
    rep.failed = 1;
    rep.drops = -1;
    buf = text_of();
    assert_true(has_line(buf, "bus:", "socket drops n/a", NULL));
    assert_true(has_line(buf, "    analysis failed: no frames received", NULL, NULL));
    assert_true(has_line(buf, "verdict: error", NULL, NULL));
    free(buf);
}

/* The verdict's family (Sidak, m, level), a verdict interval and a K/B/R trade-off. */
static void test_report_family_and_tradeoff(void **state)
{
    (void)state;
    fill();
    json_t *root = write_and_load();
    check_null(root, "family"); /* family_m 0: none */
    json_decref(root);
    rep.family_m = 2;
    rep.family_level = 0.974679434;
    ar.term[TERM_N].vlo = 0.04931;
    ar.term[TERM_N].vhi = 0.05031;
    ar.term[TERM_K].tradeoff = true;
    ar.term[TERM_K].corr = -0.61;
    ar.term[TERM_K].corr_with = TERM_B;
    ar.term[TERM_K].vlo = 0.07;
    ar.term[TERM_K].vhi = 0.13;
    ar.term[TERM_K].verdict = VERDICT_UNIDENTIFIABLE;
    root = write_and_load();
    json_t *fam = get(root, "family");
    check_str(fam, "rule", "sidak");
    check_int(fam, "m", 2);
    check_real(fam, "level", 0.974679434);
    json_t *terms = get(json_array_get(get(root, "gyros"), 0), "terms");
    json_t *vi = get(get(terms, "N"), "verdict_interval");
    assert_int_equal(json_array_size(vi), 2);
    assert_rel(json_number_value(json_array_get(vi, 0)), 0.04931, 1e-9);
    assert_rel(json_number_value(json_array_get(vi, 1)), 0.05031, 1e-9);
    check_null(get(terms, "N"), "tradeoff");
    json_t *tr = get(get(terms, "K"), "tradeoff");
    check_str(tr, "with", "B");
    check_real(tr, "corr", -0.61);
    json_decref(root);
    char *buf = text_of();
    print_message("%s", buf);
    assert_true(has_line(buf, "verdicts: family-wise (Sidak), m = 2 terms", "97.47 %", "5 %"));
    assert_true(has_line(buf, "    N ", "[0.04946, 0.05017]", "[0.04931, 0.05031]"));
    assert_true(has_line(buf, "       K: trades off with B (replica correlation -0.61",
                         "bound [0.07, 0.13]", NULL));
    free(buf);
}

/* A capture cut short and the resources: JSON "partial", "partial_reason",
   "resources" {peak_rss_kib, bytes_per_sample = KiB * 1024 / timeline samples}; the
   text says partial and prints them; a complete run without resources has false/null. */
static void test_report_partial_and_resources(void **state)
{
    (void)state;
    fill();
    json_t *root = write_and_load();
    assert_true(json_is_false(get(root, "partial")));
    check_null(root, "partial_reason");
    check_null(root, "resources");
    json_decref(root);

    st.g[0].n = 30720;
    rep.partial = "SIGTERM";
    rep.peak_rss_kib = 9000;
    root = write_and_load();
    assert_true(json_is_true(get(root, "partial")));
    check_str(root, "partial_reason", "SIGTERM");
    json_t *res = get(root, "resources");
    check_int(res, "peak_rss_kib", 9000);
    check_real(res, "bytes_per_sample", 9000.0 * 1024.0 / 30720.0);
    json_decref(root);

    char *buf = text_of();
    assert_true(has_line(buf, "partial: the capture was cut short (SIGTERM)", NULL, NULL));
    assert_true(
        has_line(buf, "resources: peak RSS 9000 KiB", "300.0 bytes per sample", "(30720 samples)"));
    free(buf);
}

static void test_report_exit_code(void **state)
{
    (void)state;
    fill();
    rep.verdict = VERDICT_PASS;
    assert_int_equal(analyzer_exit_code(&rep), 0);
    rep.verdict = VERDICT_FAIL;
    assert_int_equal(analyzer_exit_code(&rep), 1);
    rep.verdict = VERDICT_UNIDENTIFIABLE;
    assert_int_equal(analyzer_exit_code(&rep), 1);
    rep.failed = 1;
    assert_int_equal(analyzer_exit_code(&rep), 3);
    rep.verdict = VERDICT_PASS;
    assert_int_equal(analyzer_exit_code(&rep), 3);
    assert_string_equal(report_overall(&rep), "error");
    rep.failed = 0;
    assert_string_equal(report_overall(&rep), "pass");
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_report_json_schema),
        cmocka_unit_test(test_report_json_nulls_and_present_terms),
        cmocka_unit_test(test_report_json_file_record),
        cmocka_unit_test(test_report_json_failed_gyro),
        cmocka_unit_test(test_report_json_unwritable),
        cmocka_unit_test(test_report_text),
        cmocka_unit_test(test_report_family_and_tradeoff),
        cmocka_unit_test(test_report_partial_and_resources),
        cmocka_unit_test(test_report_exit_code),
    };
    return cmocka_run_group_tests_name("report", tests, setup, teardown);
}

/*
 * test_junit.c - the JUnit XML writer (analysis/junit.c) on a hand-built report: the
 * counts, one testcase per present term, pass / fail / unidentifiable / skipped /
 * error outcomes with their numbers and units (a fail's family-wise verdict interval, a
 * trade-off's partner), the family's properties, escaping of the source, parsing back
 * with libxml2, PATH.tmp never left, an unwritable path.
 */
#include "testutil.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <libxml/parser.h>

#include "analysis/junit.h"

static struct analyze_result ar;
static struct report rep;

static struct analyze_term term(double est, double lo, double hi, enum verdict v)
{
    return (struct analyze_term){.present = true,
                                 .has_injected = v != VERDICT_NONE,
                                 .injected = 0.05,
                                 .effective = 0.0501,
                                 .estimate = est,
                                 .lo = lo,
                                 .hi = hi,
                                 .verdict = v,
                                 .record_needed_s = 3600};
}

static void fill(void)
{
    memset(&ar, 0, sizeof ar);
    memset(&rep, 0, sizeof rep);
    ar.term[TERM_N] = term(0.0499, 0.0494, 0.0503, VERDICT_PASS);
    ar.term[TERM_K] = term(0.1, 0.001, 0.5, VERDICT_UNIDENTIFIABLE);
    ar.term[TERM_B] = term(0.02, 0.015, 0.025, VERDICT_FAIL);
    ar.term[TERM_B].vlo = 0.014;
    ar.term[TERM_B].vhi = 0.027;
    ar.term[TERM_R] = term(3e-4, 2e-4, 5e-4, VERDICT_UNIDENTIFIABLE);
    ar.term[TERM_R].vlo = 1.5e-4;
    ar.term[TERM_R].vhi = 6e-4;
    ar.term[TERM_R].tradeoff = true;
    ar.term[TERM_R].corr = -0.41;
    ar.term[TERM_R].corr_with = TERM_K;
    ar.term[TERM_Q] = term(0.006, 0.005, 0.007, VERDICT_NONE);
    rep.scene = "bench";
    rep.source = "log:a&b<c>\"d\".log";
    rep.seed = 42;
    rep.confidence = 0.95;
    rep.family_m = 3;
    rep.family_level = 0.983048;
    rep.bootstrap = 200;
    rep.fit = "scene";
    rep.drops = -1;
    rep.ngyros = 2;
    rep.g[0] = (struct report_gyro){.name = "X", .ar = &ar};
    rep.g[1] = (struct report_gyro){.name = "Y", .ar = NULL, .error = "no samples <none>"};
    rep.verdict = VERDICT_FAIL;
    rep.failed = 1;
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "r");
    static char buf[1 << 16];
    size_t n;
    assert_non_null(f);
    n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

static void test_junit_outcomes(void **state)
{
    char dir[] = "/tmp/gb-junit.XXXXXX", path[64], tmp[80];
    (void)state;
    fill();
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/j.xml", dir);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    assert_int_equal(junit_write(path, &rep), 0);
    assert_int_equal(access(tmp, F_OK), -1);
    const char *x = slurp(path);
    assert_non_null(strstr(x,
                           "<testsuites name=\"gyrobench\" tests=\"6\" failures=\"3\" errors=\"1\" "
                           "skipped=\"1\">"));
    assert_non_null(strstr(x, "value=\"log:a&amp;b&lt;c&gt;&quot;d&quot;.log\""));
    assert_non_null(strstr(x, "<testcase classname=\"bench.X\" name=\"N\" time=\"0\">"));
    assert_non_null(strstr(x, "<failure type=\"unidentifiable\" message=\"K unidentifiable: 95 % "
                              "interval [0.001, 0.5] deg/s/sqrt(s) is wider than a factor 10"));
    assert_non_null(strstr(x, "record needed about 3.6e+03 s"));
    assert_non_null(strstr(x, "<failure type=\"fail\" message=\"B = 0.02 deg/s, 95 % interval "
                              "[0.015, 0.025] deg/s, verdict interval (98.3 %, Sidak m = 3) "
                              "[0.014, 0.027]: effective truth 0.0501 deg/s"));
    assert_non_null(strstr(x, "message=\"R unidentifiable: trades off with K (replica "
                              "correlation -0.41, K not pinned down); bound [0.00015, 0.0006] "
                              "deg/s^2 (98.3 %"));
    assert_non_null(strstr(x, "<property name=\"verdict_rule\" value=\"sidak\"/>"));
    assert_non_null(strstr(x, "<property name=\"verdict_family_m\" value=\"3\"/>"));
    assert_non_null(strstr(x, "<property name=\"verdict_level\" value=\"0.983048\"/>"));
    assert_non_null(strstr(x, "<skipped message=\"Q = 0.006 deg, 95 % interval [0.005, 0.007] "
                              "(no injected value)\"/>"));
    assert_non_null(strstr(x, "<testcase classname=\"bench.Y\" name=\"analysis\" time=\"0\">"));
    assert_non_null(strstr(x, "<error type=\"error\" message=\"no samples &lt;none&gt;\"/>"));
    assert_null(strstr(x, "name=\"V\"")); /* absent terms have no testcase */
    xmlDocPtr doc = xmlReadFile(path, NULL, XML_PARSE_NONET);
    assert_non_null(doc); /* well-formed */
    xmlFreeDoc(doc);
    xmlCleanupParser();
    unlink(path);
    rmdir(dir);
}

static void test_junit_unwritable(void **state)
{
    (void)state;
    fill();
    assert_int_equal(junit_write("/nonexistent-dir/j.xml", &rep), -ENOENT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_junit_outcomes),
        cmocka_unit_test(test_junit_unwritable),
    };
    return cmocka_run_group_tests_name("junit", tests, NULL, NULL);
}

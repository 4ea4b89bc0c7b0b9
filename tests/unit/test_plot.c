/*
 * test_plot.c - the figures' data files and gnuplot script (analysis/plot.c), from a
 * hand-made analysis result whose numbers are known in closed form: N only, tau0 = 0.25 s,
 * fitted N = 0.5 (model ADEV N / sqrt(tau)), effective truth N = 0.6. The files are read
 * back and checked against those values; the drawing program is /bin/true where only the
 * files matter, gnuplot itself (gnuplot-nox) once for the PNG and SVG it makes, and
 * false / a missing program for the two failure codes.
 */
#include "testutil.h"

#include "analysis/analyze.h"
#include "analysis/plot.h"
#include "analysis/report.h"
#include "core/terms.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define TAU0    0.25
#define N_FIT   0.5
#define N_TRUTH 0.6

static struct analyze_result ar; /* large: off the stack */
static struct report rep;
static char tmpdir[64], figdir[128];

/* A result of 3 points m = 1, 2, 4 with AVAR = (0.4)^2 / tau, N fitted, N injected. */
static void make_result(bool stationarity)
{
    memset(&ar, 0, sizeof ar);
    ar.npts = 3;
    for (size_t i = 0; i < 3; i++) {
        uint64_t m = (uint64_t)1 << i;
        double tau = (double)m * TAU0;
        ar.pts[i] = (struct avar_point){m, tau, 100, 0.16 / tau};
        ar.dev_lo[i] = 0.9 * sqrt(0.16 / tau);
        ar.dev_hi[i] = 1.1 * sqrt(0.16 / tau);
    }
    ar.mask = TERM_BIT(TERM_N);
    ar.fit.coef[TERM_N] = N_FIT;
    ar.term[TERM_N] = (struct analyze_term){.present = true,
                                            .has_injected = true,
                                            .injected = N_TRUTH,
                                            .effective = N_TRUTH,
                                            .estimate = N_FIT};
    ar.has_stationarity = stationarity;
    if (stationarity) {
        ar.stationarity.window = 8;
        ar.stationarity.curve_len = 3;
        for (size_t i = 0; i < 3; i++) {
            ar.stationarity.curve_t_s[i] = 1.0 + (double)i;
            ar.stationarity.curve_dps[i] = i == 1 ? NAN : 0.125 * (double)(i + 1);
        }
    }
    memset(&rep, 0, sizeof rep);
    rep.ngyros = 1;
    rep.g[0] = (struct report_gyro){.name = "X", .ar = &ar, .tau0 = TAU0, .lsb = 0.07326};
}

static int setup(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/test_plot_XXXXXX");
    if (!mkdtemp(tmpdir))
        return -1;
    snprintf(figdir, sizeof figdir, "%s/figs", tmpdir); /* plot_write creates it */
    return 0;
}

static void remove_dir(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    char path[512];
    if (!d)
        return;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        unlink(path);
    }
    closedir(d);
    rmdir(dir);
}

static int teardown(void **state)
{
    (void)state;
    remove_dir(figdir);
    remove_dir(tmpdir);
    return 0;
}

/* The whole of @dir/@name, NUL-terminated (malloc'ed), or NULL when missing. */
static char *slurp(const char *name, size_t *len)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", figdir, name);
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = malloc(1 << 20);
    assert_non_null(buf);
    size_t n = fread(buf, 1, (1 << 20) - 1, f);
    fclose(f);
    buf[n] = '\0';
    if (len)
        *len = n;
    return buf;
}

static bool exists(const char *name)
{
    char path[512];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s", figdir, name);
    return stat(path, &st) == 0;
}

static void test_plot_adev_data(void **state)
{
    (void)state;
    make_result(false);
    assert_int_equal(plot_write(figdir, &rep, "true"), 0);
    char *s = slurp("X-adev.dat", NULL);
    assert_non_null(s);
    char *line = strtok(s, "\n");
    assert_non_null(line);
    assert_int_equal(line[0], '#');
    for (size_t i = 0; i < 3; i++) {
        double tau, adev, lo, hi;
        line = strtok(NULL, "\n");
        assert_non_null(line);
        assert_int_equal(sscanf(line, "%lf %lf %lf %lf", &tau, &adev, &lo, &hi), 4);
        double want_tau = (double)(1u << i) * TAU0;
        assert_rel(tau, want_tau, 1e-15);
        assert_rel(adev, 0.4 / sqrt(want_tau), 1e-9);
        assert_rel(lo, 0.9 * 0.4 / sqrt(want_tau), 1e-9);
        assert_rel(hi, 1.1 * 0.4 / sqrt(want_tau), 1e-9);
    }
    assert_null(strtok(NULL, "\n"));
    free(s);
    assert_false(exists("X-ma.dat"));   /* no stationarity analysis */
    assert_false(exists("X-adev.png")); /* "true" drew nothing */
}

/* 200 rows from tau 0.25 to 1 s on whole m: the fit N / sqrt(tau), N alone the same, the
   other terms NaN, the truth 0.6 / sqrt(tau). */
static void test_plot_model_data(void **state)
{
    (void)state;
    make_result(false);
    assert_int_equal(plot_write(figdir, &rep, "true"), 0);
    char *s = slurp("X-model.dat", NULL);
    assert_non_null(s);
    char *save = NULL, *line = strtok_r(s, "\n", &save);
    assert_non_null(line);
    assert_string_equal(line, "# tau_s fit_total_dps N_dps K_dps B_dps R_dps Q_dps G_dps V_dps "
                              "truth_total_dps (rate convention; NaN: no such curve)");
    int rows = 0;
    double first_tau = 0, last_tau = 0;
    while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
        double v[3 + TERM_COUNT];
        char *p = line, *end;
        for (int c = 0; c < 2 + TERM_COUNT + 1; c++, p = end) {
            v[c] = strtod(p, &end);
            assert_true(end != p);
        }
        assert_int_equal(*p, '\0');
        double tau = v[0], m = tau / TAU0;
        assert_true(m >= 1 && m <= 4 && m == floor(m)); /* tau on whole m */
        assert_rel(v[1], N_FIT / sqrt(tau), 1e-9);
        assert_rel(v[2 + TERM_N], N_FIT / sqrt(tau), 1e-9);
        for (int t = 0; t < TERM_COUNT; t++)
            if (t != TERM_N)
                assert_true(isnan(v[2 + t]));
        assert_rel(v[2 + TERM_COUNT], N_TRUTH / sqrt(tau), 1e-9);
        first_tau = rows == 0 ? tau : first_tau;
        last_tau = tau;
        rows++;
    }
    assert_int_equal(rows, 200);
    assert_rel(first_tau, 0.25, 0.0);
    assert_rel(last_tau, 1.0, 0.0);
    free(s);
}

static void test_plot_script_names_files_and_terms(void **state)
{
    (void)state;
    make_result(false);
    assert_int_equal(plot_write(figdir, &rep, "true"), 0);
    char *s = slurp("X.gp", NULL);
    assert_non_null(s);
    assert_non_null(strstr(s, "run `gnuplot X.gp` in this directory"));
    assert_non_null(strstr(s, "set output 'X-adev.png'"));
    assert_non_null(strstr(s, "set output 'X-adev.svg'"));
    assert_non_null(strstr(s, "plot 'X-adev.dat' using 1:3:4 with filledcurves"));
    assert_non_null(strstr(s, "'X-model.dat' using 1:2 with lines"));
    assert_non_null(strstr(s, "using 1:3 with lines dt 2 lc rgb '#31a354' lw 1.5 title 'N (angle "
                              "random walk)'"));
    assert_null(strstr(s, "using 1:4 with lines"));           /* K is not fitted */
    assert_non_null(strstr(s, "using 1:10 with lines dt 3")); /* the truth column */
    assert_null(strstr(s, "X-ma"));                           /* no stationarity curve */
    free(s);
}

static void test_plot_moving_average_data(void **state)
{
    (void)state;
    make_result(true);
    assert_int_equal(plot_write(figdir, &rep, "true"), 0);
    char *s = slurp("X-ma.dat", NULL);
    assert_non_null(s);
    assert_string_equal(s, "# t_s mean_dps (moving average, window 8 samples)\n"
                           "1 0.125\n2 nan\n3 0.375\n");
    free(s);
    s = slurp("X.gp", NULL);
    assert_non_null(s);
    assert_non_null(strstr(s, "set output 'X-ma.png'\nplot 'X-ma.dat' using 1:2 with lines"));
    assert_non_null(strstr(s, "set output 'X-ma.svg'"));
    free(s);
}

/* gnuplot itself draws the four figures from those files. */
static void test_plot_gnuplot_draws_png_and_svg(void **state)
{
    size_t len = 0;
    (void)state;
    make_result(true);
    assert_int_equal(plot_write(figdir, &rep, NULL), 0); /* NULL: "gnuplot" on PATH */
    const char *png[] = {"X-adev.png", "X-ma.png"}, *svg[] = {"X-adev.svg", "X-ma.svg"};
    for (int i = 0; i < 2; i++) {
        char *s = slurp(png[i], &len);
        assert_non_null(s);
        assert_true(len > 1000);
        assert_memory_equal(s, "\x89PNG\r\n\x1a\n", 8);
        free(s);
        s = slurp(svg[i], &len);
        assert_non_null(s);
        assert_non_null(strstr(s, "<svg"));
        assert_non_null(strstr(s, "</svg>"));
        free(s);
    }
}

static void test_plot_errors(void **state)
{
    char longname[5000];
    (void)state;
    make_result(false);
    assert_int_equal(plot_write(NULL, &rep, "true"), -EINVAL);
    assert_int_equal(plot_write(figdir, NULL, "true"), -EINVAL);
    assert_int_equal(plot_write("/dev/null/figs", &rep, "true"), -ENOTDIR);
    assert_int_equal(plot_write(figdir, &rep, "false"), -EPROTO);
    assert_int_equal(plot_write(figdir, &rep, "/nonexistent/gnuplot"), -ENOENT);
    assert_int_equal(plot_run_gnuplot("true", "/nonexistent-dir", "X.gp"), -EPROTO); /* chdir */
    memset(longname, 'a', sizeof longname - 1);
    longname[sizeof longname - 1] = '\0';
    rep.g[0].name = longname;
    assert_int_equal(plot_write(figdir, &rep, "true"), -ENAMETOOLONG);
}

/* A gyro whose analysis failed (no result) gets no files; the others still do. */
static void test_plot_skips_failed_gyro(void **state)
{
    (void)state;
    make_result(false);
    rep.ngyros = 2;
    rep.g[1] = rep.g[0];
    rep.g[0] = (struct report_gyro){.name = "Dead", .ar = NULL, .error = "no frames received"};
    assert_int_equal(plot_write(figdir, &rep, "true"), 0);
    assert_false(exists("Dead-adev.dat"));
    assert_false(exists("Dead.gp"));
    assert_true(exists("X-adev.dat"));
    assert_true(exists("X-model.dat"));
    assert_true(exists("X.gp"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_plot_adev_data, setup, teardown),
        cmocka_unit_test_setup_teardown(test_plot_model_data, setup, teardown),
        cmocka_unit_test_setup_teardown(test_plot_script_names_files_and_terms, setup, teardown),
        cmocka_unit_test_setup_teardown(test_plot_moving_average_data, setup, teardown),
        cmocka_unit_test_setup_teardown(test_plot_gnuplot_draws_png_and_svg, setup, teardown),
        cmocka_unit_test_setup_teardown(test_plot_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_plot_skips_failed_gyro, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

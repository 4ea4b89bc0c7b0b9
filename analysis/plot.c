/*
 * plot.c - data files and gnuplot scripts of the report's figures (plot.h).
 */
#include "analysis/plot.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "analysis/model.h"
#include "core/outfile.h"
#include "core/terms.h"

#define PLOT_MODEL_POINTS 200 /* model curve points across the estimated tau range */

/* @dir/@name@suffix into @path; -ENAMETOOLONG when it does not fit. */
static int join(char *path, size_t size, const char *dir, const char *name, const char *suffix)
{
    int n = snprintf(path, size, "%s/%s%s", dir, name, suffix);
    return n < 0 || (size_t)n >= size ? -ENAMETOOLONG : 0;
}

static int write_adev(const char *path, const struct analyze_result *ar)
{
    struct outfile of;
    int err = outfile_open(&of, path);
    if (err)
        return err;
    FILE *f = of.f;
    fprintf(f, "# tau_s adev_dps ci_lo_dps ci_hi_dps (68.3 %% bounds of the deviation)\n");
    for (size_t i = 0; i < ar->npts; i++)
        fprintf(f, "%.10g %.10g %.10g %.10g\n", ar->pts[i].tau_s, sqrt(ar->pts[i].avar),
                ar->dev_lo[i], ar->dev_hi[i]);
    return outfile_commit(&of);
}

/* tau, the fitted total, each term (columns in terms.h order), the truth total. */
static int write_model(const char *path, const struct analyze_result *ar, double tau0)
{
    double truth[TERM_COUNT] = {0};
    unsigned tmask = 0;
    const struct term_shape fit_sh = {.gm_tc_s = ar->fit.gm_tc_s, .vib_hz = ar->vib_hz};
    const struct term_shape truth_sh = {.gm_tc_s = ar->gm_tc.has_injected ? ar->gm_tc.effective
                                                                          : ar->fit.gm_tc_s,
                                        .vib_hz = ar->vib_hz};
    struct outfile of;
    int err = outfile_open(&of, path);

    if (err)
        return err;
    FILE *f = of.f;
    for (int t = 0; t < TERM_COUNT; t++)
        if (ar->term[t].present && ar->term[t].has_injected) {
            truth[t] = ar->term[t].effective;
            tmask |= TERM_BIT(t);
        }
    fprintf(f, "# tau_s fit_total_dps");
    for (int t = 0; t < TERM_COUNT; t++)
        fprintf(f, " %s_dps", term_name((enum term)t));
    fprintf(f, " truth_total_dps (rate convention; NaN: no such curve)\n");
    double lo = log(ar->pts[0].tau_s), hi = log(ar->pts[ar->npts - 1].tau_s);
    for (int k = 0; k < PLOT_MODEL_POINTS; k++) {
        double tau = exp(lo + (hi - lo) * k / (PLOT_MODEL_POINTS - 1));
        uint64_t m = (uint64_t)llround(tau / tau0);
        if (m < 1)
            m = 1;
        fprintf(f, "%.10g %.10g", (double)m * tau0,
                sqrt(model_avar_sh(ar->fit.coef, ar->mask, m, tau0, &fit_sh)));
        for (int t = 0; t < TERM_COUNT; t++) {
            unsigned b = TERM_BIT(t);
            double v = (ar->mask & b) && ar->fit.coef[t] > 0
                           ? sqrt(model_avar_sh(ar->fit.coef, b, m, tau0, &fit_sh))
                           : NAN;
            fprintf(f, " %.10g", v);
        }
        fprintf(f, " %.10g\n", tmask ? sqrt(model_avar_sh(truth, tmask, m, tau0, &truth_sh)) : NAN);
    }
    return outfile_commit(&of);
}

static int write_ma(const char *path, const struct stationarity_result *s)
{
    struct outfile of;
    int err = outfile_open(&of, path);
    if (err)
        return err;
    FILE *f = of.f;
    fprintf(f, "# t_s mean_dps (moving average, window %zu samples)\n", s->window);
    for (size_t i = 0; i < s->curve_len; i++)
        fprintf(f, "%.10g %.10g\n", s->curve_t_s[i], s->curve_dps[i]);
    return outfile_commit(&of);
}

/* The gnuplot script: both terminals, paths relative to the directory. */
static int write_script(const char *path, const char *name, const struct analyze_result *ar)
{
    static const char *const term_style[] = {"dt 2 lc rgb '#31a354'", "dt 4 lc rgb '#756bb1'",
                                             "dt 5 lc rgb '#d6616b'", "dt 6 lc rgb '#8c6d31'",
                                             "dt 2 lc rgb '#636363'", "dt 4 lc rgb '#e7298a'",
                                             "dt 5 lc rgb '#1b9e77'"};
    _Static_assert(sizeof term_style / sizeof term_style[0] == TERM_COUNT, "a style per term");
    struct outfile of;
    int err = outfile_open(&of, path);
    if (err)
        return err;
    FILE *f = of.f;
    fprintf(f, "# gyrobench: figures of gyro %s; run `gnuplot %s.gp` in this directory\n", name,
            name);
    fprintf(f,
            "set logscale xy\nset format x '10^{%%L}'\nset format y '10^{%%L}'\n"
            "set grid xtics ytics mxtics mytics\nset key bottom left box opaque\n"
            "set xlabel 'averaging time tau (s)'\n"
            "set ylabel 'Allan deviation (deg/s, rate)'\n"
            "set title 'gyro %s: Allan deviation, 68.3 %% interval band, fit and terms'\n",
            name);
    fprintf(f, "set datafile missing 'nan'\n");
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 0)
            fprintf(f,
                    "set terminal pngcairo size 1000,700 enhanced\n"
                    "set output '%s-adev.png'\n",
                    name);
        else
            fprintf(f,
                    "set terminal svg size 1000,700 dynamic enhanced\n"
                    "set output '%s-adev.svg'\n",
                    name);
        fprintf(f,
                "plot '%s-adev.dat' using 1:3:4 with filledcurves fc rgb '#c6dbef' "
                "title '68.3 %% interval', \\\n"
                "  '' using 1:2 with points pt 7 ps 0.6 lc rgb '#08519c' title 'estimate', \\\n"
                "  '%s-model.dat' using 1:2 with lines lw 2 lc rgb '#000000' title 'fit', \\\n",
                name, name);
        for (int t = 0; t < TERM_COUNT; t++)
            if (ar->mask & TERM_BIT(t))
                fprintf(f, "  '' using 1:%d with lines %s lw 1.5 title '%s (%s)', \\\n", 3 + t,
                        term_style[t], term_name((enum term)t), term_describe((enum term)t));
        fprintf(f,
                "  '' using 1:%d with lines dt 3 lw 2 lc rgb '#e6550d' title 'effective "
                "truth'\n",
                3 + TERM_COUNT);
    }
    if (ar->has_stationarity && ar->stationarity.curve_len > 0) {
        fprintf(f,
                "unset logscale\nset format x '%%g'\nset format y '%%g'\n"
                "set xlabel 'time (s)'\nset ylabel 'moving average of the rate (deg/s)'\n"
                "set title 'gyro %s: moving average (stationarity)'\nunset key\n",
                name);
        fprintf(f,
                "set terminal pngcairo size 1000,500 enhanced\nset output '%s-ma.png'\n"
                "plot '%s-ma.dat' using 1:2 with lines lw 1.5\n"
                "set terminal svg size 1000,500 dynamic\nset output '%s-ma.svg'\nreplot\n",
                name, name, name);
    }
    return outfile_commit(&of);
}

int plot_run_gnuplot(const char *gnuplot, const char *dir, const char *script)
{
    int st;
    pid_t pid = fork();

    if (pid < 0)
        return -errno;
    if (pid == 0) {
        if (chdir(dir) != 0)
            _exit(126);
        execlp(gnuplot, gnuplot, script, (char *)NULL);
        _exit(127);
    }
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR)
            return -errno;
    if (WIFEXITED(st) && WEXITSTATUS(st) == 127)
        return -ENOENT;
    return WIFEXITED(st) && WEXITSTATUS(st) == 0 ? 0 : -EPROTO;
}

static int plot_gyro(const char *dir, const struct report_gyro *g, const char *gnuplot)
{
    char path[4096], script[512];
    const struct analyze_result *ar = g->ar;
    int err;

    if (!ar || ar->npts == 0)
        return 0;
    if ((err = join(path, sizeof path, dir, g->name, "-adev.dat")) || (err = write_adev(path, ar)))
        return err;
    if ((err = join(path, sizeof path, dir, g->name, "-model.dat")) ||
        (err = write_model(path, ar, g->tau0)))
        return err;
    if (ar->has_stationarity && ((err = join(path, sizeof path, dir, g->name, "-ma.dat")) ||
                                 (err = write_ma(path, &ar->stationarity))))
        return err;
    if ((err = join(path, sizeof path, dir, g->name, ".gp")) ||
        (err = write_script(path, g->name, ar)))
        return err;
    snprintf(script, sizeof script, "%s.gp", g->name);
    return plot_run_gnuplot(gnuplot, dir, script);
}

int plot_write(const char *dir, const struct report *r, const char *gnuplot)
{
    int err;

    if (!dir || !r)
        return -EINVAL;
    if (mkdir(dir, 0755) != 0 && errno != EEXIST)
        return -errno;
    for (size_t i = 0; i < r->ngyros; i++)
        if ((err = plot_gyro(dir, &r->g[i], gnuplot ? gnuplot : "gnuplot")) != 0)
            return err;
    return 0;
}

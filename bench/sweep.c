/*
 * sweep.c - gyro-bench's commands without a bus (sweep.h).
 */
#include "bench/sweep.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/busload.h"
#include "bench/benchopts.h"
#include "bench/calib.h"
#include "bench/grid.h"
#include "bench/gridstat.h"
#include "core/cli.h"
#include "bench/plan.h"
#include "core/outfile.h"
#include "core/scene.h"
#include "bench/tradeoff.h"

static int load_scene(const char *path, struct scene *sc)
{
    char err[SCENE_ERR_MAX];
    if (scene_load(path, sc, err, sizeof err)) {
        fprintf(stderr, "gyro-bench: %s\n", err);
        return 2;
    }
    return 0;
}

static const char *default_out(const struct benchopts_sweep *cf, const char *what,
                               const struct scene *sc, char *buf, size_t size)
{
    if (cf->out)
        return cf->out;
    snprintf(buf, size, "%s-%s", what, sc->name);
    return buf;
}

/* summary.csv, summary.md (also to stdout) and the plot of the jobs in @dir. */
static int write_summary(const char *dir, const char *gnuplot)
{
    struct tradeoff_setting set[TRADEOFF_MAX_SETTINGS];
    struct tradeoff_stat *st = NULL;
    char scene[SCENE_NAME_MAX] = "?", err[512], path[PATH_MAX];
    unsigned runs = 0, reps = 0;
    size_t nset = 0;

    long n = tradeoff_merge(dir, &st, NULL, NULL, err, sizeof err);
    if (n < 0) {
        fprintf(stderr, "gyro-bench: merge: %s\n", err);
        return 3;
    }
    char label[SCENE_NAME_MAX + 64];
    if (tradeoff_read_settings(dir, scene, &runs, &reps, set, &nset))
        nset = 0; /* job files without settings.csv: no skipped list */
    snprintf(label, sizeof label, "%s (%u runs per setting, %u bootstrap replicas)", scene, runs,
             reps);
    if (!nset)
        snprintf(label, sizeof label, "? (no settings.csv)");
    int rc = 0;
    struct outfile of;
    snprintf(path, sizeof path, "%s/summary.csv", dir);
    if (outfile_open(&of, path))
        rc = 3;
    else if (tradeoff_write_csv(of.f, st, (size_t)n) ? (outfile_abort(&of), 1)
                                                     : outfile_commit(&of))
        rc = 3;
    snprintf(path, sizeof path, "%s/summary.md", dir);
    if (outfile_open(&of, path))
        rc = 3;
    else if (tradeoff_write_markdown(of.f, label, st, (size_t)n, set, nset)
                 ? (outfile_abort(&of), 1)
                 : outfile_commit(&of))
        rc = 3;
    tradeoff_write_markdown(stdout, label, st, (size_t)n, set, nset);
    int perr = tradeoff_plot(dir, st, (size_t)n, gnuplot);
    if (perr)
        fprintf(stderr, "gyro-bench: plot: %s (data and script are in %s)\n",
                perr == -ENOENT ? "gnuplot not found" : strerror(-perr), dir);
    free(st);
    if (rc)
        fprintf(stderr, "gyro-bench: %s: cannot write the summary\n", dir);
    return rc;
}

static void print_jobs(const char *self, const struct benchopts_sweep *cf, const char *dir,
                       const struct tradeoff_setting *set, size_t nset)
{
    for (size_t s = 0; s < nset; s++)
        for (unsigned r = 0; r < cf->runs && !set[s].skipped; r++)
            printf("%s tradeoff %s --runs %u --bootstrap %u --only %zu:%u --out %s\n", self,
                   cf->scene, cf->runs, cf->bootstrap, s, r, dir);
}

static unsigned cores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (unsigned)n : 1;
}

int sweep_tradeoff(int argc, char **argv, const char *self)
{
    static struct scene sc;
    struct benchopts_sweep cf = {.runs = 20, .bootstrap = 200, .only_set = -1, .only_run = -1};
    struct tradeoff_setting set[TRADEOFF_MAX_SETTINGS];
    char dirbuf[PATH_MAX];
    int st;

    if ((st = benchopts_parse_sweep(argc, argv, &cf)) != 0)
        return cli_exit_status(st);
    if ((st = load_scene(cf.scene, &sc)) != 0)
        return st;
    struct tradeoff_limits lim = {.max_samples = cf.max_samples, .bootstrap = cf.bootstrap};
    size_t nset = tradeoff_settings(&sc, &lim, set);
    const char *dir = default_out(&cf, "tradeoff", &sc, dirbuf, sizeof dirbuf);
    if (cf.only_set >= (int)nset || (cf.only_set >= 0 && set[cf.only_set].skipped)) {
        fprintf(stderr, "gyro-bench: --only %d: no such setting to run\n", cf.only_set);
        return 2;
    }
    if (cf.only_set < 0 &&
        tradeoff_write_settings(dir, sc.name, cf.runs, cf.bootstrap, set, nset)) {
        fprintf(stderr, "gyro-bench: %s: cannot write settings.csv\n", dir);
        return 3;
    }
    if (cf.jobs) {
        print_jobs(self, &cf, dir, set, nset);
        return 0;
    }
    for (size_t s = 0; s < nset && cf.only_set < 0; s++)
        if (set[s].skipped)
            fprintf(stderr, "gyro-bench: setting %s skipped: %s\n", set[s].name, set[s].why);
    if (tradeoff_run_jobs(&sc, set, nset, cf.runs, cf.bootstrap, cf.only_set, cf.only_run,
                          cf.workers ? cf.workers : cores(), dir))
        return 3;
    return cf.only_set >= 0 ? 0 : write_summary(dir, cf.gnuplot);
}

int sweep_merge(int argc, char **argv)
{
    struct benchopts_sweep cf = {.runs = 1};
    int rc;
    if ((rc = benchopts_parse_sweep(argc, argv, &cf)) != 0)
        return cli_exit_status(rc);
    return write_summary(cf.scene, cf.gnuplot);
}

int sweep_calibrate(int argc, char **argv)
{
    static struct scene sc;
    struct benchopts_sweep cf = {.runs = 200, .bootstrap = 200};
    struct tradeoff_setting set[TRADEOFF_MAX_SETTINGS];
    struct tradeoff_stat *st = NULL;
    char dirbuf[PATH_MAX], err[512];
    int rc;

    if ((rc = benchopts_parse_sweep(argc, argv, &cf)) != 0)
        return cli_exit_status(rc);
    if ((rc = load_scene(cf.scene, &sc)) != 0)
        return rc;
    struct tradeoff_limits lim = {.bootstrap = cf.bootstrap};
    size_t nset = tradeoff_settings(&sc, &lim, set);
    const char *dir = default_out(&cf, "calibrate", &sc, dirbuf, sizeof dirbuf);
    if (tradeoff_write_settings(dir, sc.name, cf.runs, cf.bootstrap, set, 1) ||
        tradeoff_run_jobs(&sc, set, nset, cf.runs, cf.bootstrap, 0, -1,
                          cf.workers ? cf.workers : cores(), dir))
        return 3;
    long n = tradeoff_merge(dir, &st, NULL, NULL, err, sizeof err);
    if (n < 0) {
        fprintf(stderr, "gyro-bench: calibrate: %s\n", err);
        return 3;
    }
    printf("Calibration of scene %s: %u seeded runs, %u bootstrap replicas, 95 %% intervals; "
           "coverage check: covered >= k_min with P(X < k_min) < %g at p = %.2f; bias check: "
           "|bias| <= %.2f SE.\n\n",
           sc.name, cf.runs, cf.bootstrap, CALIB_ALPHA, CALIB_P, CALIB_Z);
    size_t bad = calib_table(stdout, st, (size_t)n);
    free(st);
    return cf.check && bad ? 1 : 0;
}

/* The analysis time of @n samples per gyro, s: one timed job of the scene (<= 2^16 samples)
 * scaled by n (R + 1), the bootstrap's work. NaN when the timing job fails. */
static double analysis_time(const struct scene *sc, unsigned reps, uint64_t n)
{
    struct tradeoff_setting s = {.name = "timing", .length_x = 1.0, .b_generator = -1};
    static struct tradeoff_row rows[SCENE_MAX_GYROS * TERM_COUNT];
    size_t nr;
    uint64_t len = scene_record_len(sc);
    if (len > 65536)
        s.length_x = 65536.0 / (double)len;
    if (tradeoff_job(sc, &s, 0, 0, reps, rows, &nr) || nr == 0)
        return NAN;
    return rows[0].analysis_s * (double)n / (double)rows[0].samples;
}

static void plan_gyro(const struct scene *sc, const struct scene_gyro *g,
                      const struct benchopts_sweep *cf, uint64_t *n_max)
{
    double tau0 = scene_record_tau0(sc);
    uint64_t len = scene_record_len(sc);
    for (size_t k = 0; k < cf->ntargets; k++) {
        enum term t = (enum term)cf->target[k].term;
        struct plan_term now;
        uint64_t n;
        if (!(g->terms & TERM_BIT(t)))
            continue;
        int e1 = plan_term(g, tau0, len, t, 0.95, &now);
        int e2 = plan_length(g, tau0, t, 0.95, cf->target[k].frac, &n);
        printf("gyro %s %s: at the scene's %.4g s: +-%.3g %% (EDF %.3g at tau %.4g s); "
               "target +-%.3g %%: ",
               g->name, term_name(t), (double)len * tau0, e1 ? NAN : 100.0 * now.halfwidth,
               e1 ? NAN : now.edf_eff, e1 ? NAN : (double)now.m_best * tau0,
               100.0 * cf->target[k].frac);
        if (e2) {
            printf("%s\n", e2 == -ERANGE ? "not reached within 1e9 samples" : "not computable");
            continue;
        }
        printf("record %.4g s (%.4g min, %llu samples)\n", (double)n * tau0, (double)n * tau0 / 60,
               (unsigned long long)n);
        if (n > *n_max)
            *n_max = n;
    }
}

int sweep_plan(int argc, char **argv)
{
    static struct scene sc;
    struct benchopts_sweep cf = {.bootstrap = 200};
    struct busload_result bl;
    char line[BUSLOAD_MSG_MAX];
    uint64_t n_max = 0;
    int rc;

    if ((rc = benchopts_parse_sweep(argc, argv, &cf)) != 0)
        return cli_exit_status(rc);
    if (cf.ntargets == 0) {
        fprintf(stderr, "gyro-bench plan: at least one --target TERM=PCT%% needed\n");
        return 2;
    }
    if ((rc = load_scene(cf.scene, &sc)) != 0)
        return rc;
    printf("plan for scene %s: relative half-width of the 95 %% interval of each coefficient, "
           "EDF model (plan.h: within ~25 %% of the bootstrap on the tested scenes)\n",
           sc.name);
    for (size_t i = 0; i < sc.ngyros; i++)
        plan_gyro(&sc, &sc.gyro[i], &cf, &n_max);
    if (n_max) {
        double t = analysis_time(&sc, cf.bootstrap, n_max);
        printf("analysis of the longest record (%llu samples per gyro, %zu gyros, %u bootstrap "
               "replicas): about %.3g s on this machine (one timed run, scaled by length)\n",
               (unsigned long long)n_max, sc.ngyros, cf.bootstrap, t);
    }
    if (busload_scene(&sc, sc.bitrate_bps, &bl) == 0 && busload_format(&bl, line, sizeof line) >= 0)
        printf("bus: %s\n", line);
    return 0;
}

/* map.tsv and map.txt (the table as printed) into @dir, the heat map drawn. */
static int map_outputs(const char *dir, const struct grid *g, const struct gridstat *st,
                       const struct benchopts_sweep *cf, double level)
{
    char path[PATH_MAX];
    int rc = 0;
    FILE *f;
    snprintf(path, sizeof path, "%s/map.tsv", dir);
    if (!(f = fopen(path, "w")) || gridstat_write_tsv(f, g, st) || fclose(f))
        rc = 3;
    snprintf(path, sizeof path, "%s/map.txt", dir);
    if (!(f = fopen(path, "w")) || gridstat_table(f, g, st, level, cf->markdown) || fclose(f))
        rc = 3;
    if (rc)
        fprintf(stderr, "gyro-bench map: %s: cannot write the table\n", dir);
    int perr = gridstat_plot(dir, g, st, cf->gnuplot);
    if (perr)
        fprintf(stderr, "gyro-bench map: heat map not drawn: %s (map.dat and map.gp are in %s)\n",
                perr == -ENOENT ? "gnuplot not found" : strerror(-perr), dir);
    return rc;
}

static int map_grid(const struct benchopts_sweep *cf, struct grid *g)
{
    char err[512];
    if (!cf->scene) {
        grid_default(g);
        return 0;
    }
    if (grid_load(cf->scene, g, err, sizeof err)) {
        fprintf(stderr, "gyro-bench map: %s\n", err);
        return 2;
    }
    return 0;
}

int sweep_map(int argc, char **argv)
{
    static struct grid g;
    static struct gridstat st[GRID_MAX_CELLS];
    struct benchopts_sweep cf = {.level = 0.05};
    struct grid_run *runs = NULL;
    char path[PATH_MAX];
    size_t nruns = 0;
    int rc;
    FILE *f;

    if ((rc = benchopts_parse_sweep(argc, argv, &cf)) != 0)
        return cli_exit_status(rc);
    if ((rc = map_grid(&cf, &g)) != 0)
        return rc;
    unsigned n = cf.runs ? cf.runs : g.runs ? g.runs : 100;
    unsigned reps = cf.bootstrap ? cf.bootstrap : g.bootstrap ? g.bootstrap : 100;
    const char *dir = cf.out ? cf.out : "map";
    if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "gyro-bench map: %s: %s\n", dir, strerror(errno));
        return 3;
    }
    snprintf(path, sizeof path, "%s/grid.txt", dir);
    if (!(f = fopen(path, "w")) || grid_write(f, &g, n, reps) || fclose(f)) {
        fprintf(stderr, "gyro-bench map: %s: cannot write\n", path);
        return 3;
    }
    if ((rc = grid_run_all(&g, n, reps, cf.workers ? cf.workers : cores(), dir, &runs, &nruns))) {
        fprintf(stderr, "gyro-bench map: %s\n", strerror(-rc));
        return 3;
    }
    size_t bad = gridstat_summarize(&g, runs, nruns, cf.level, st);
    free(runs);
    printf("Calibration map: %zu cells, %u seeded runs each, %u bootstrap replicas, 95 %% "
           "intervals; targets at level %g (gridstat.h).\n\n",
           g.n, n, reps, cf.level);
    gridstat_table(stdout, &g, st, cf.level, cf.markdown);
    rc = map_outputs(dir, &g, st, &cf, cf.level);
    return rc ? rc : cf.check && bad ? 1 : 0;
}

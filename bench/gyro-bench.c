/*
 * gyro-bench - runs a whole bench: the analyzer node (gyro-analyze) listening first, then
 * the simulator node (gyro-sim) on the same interface; waits for both and passes on the
 * analyzer's verdict.
 *
 *   gyro-bench run SCENE [--iface IFACE] [--report FILE.json] [--seed N] [--fast|--speed X]
 *                        [--bitrate BPS] [--restart-ms MS]
 *   gyro-bench tradeoff SCENE [--runs M] [--bootstrap R] [--out DIR] [--workers N]
 *                        [--jobs | --only S:R] [--max-samples N]
 *   gyro-bench merge DIR
 *   gyro-bench calibrate SCENE [--runs M] [--bootstrap R] [--out DIR] [--workers N]
 *   gyro-bench plan SCENE --target TERM=PCT% [--target ...] [--bootstrap R]
 *
 * tradeoff, merge, calibrate and plan need no bus (tradeoff.h, calib.h, plan.h).
 *
 * On a real controller (canif.h) --bitrate and --restart-ms configure it and bring it up
 * before the nodes start (CAP_NET_ADMIN); on a virtual interface it says they do not
 * apply, and --bitrate only sets the simulator's load check.
 *
 * Exit status: the analyzer's (0 pass, 1 a verdict fails, 2 usage/scene, 3 I/O or bus);
 * when the simulator failed: 2 if it refused the scene (usage, scene, bus budget), else 3.
 */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "core/busload.h"
#include "bench/benchopts.h"
#include "bench/calib.h"
#include "core/cli.h"
#include "core/canif.h"
#include "bench/plan.h"
#include "core/scene.h"
#include "bench/tradeoff.h"

#define MAX_ARGS 32

static volatile sig_atomic_t got_signal;

static void on_signal(int sig)
{
    got_signal = sig;
}

/* The directory this executable lives in: the two nodes are its siblings. */
static int self_dir(char *buf, size_t size)
{
    ssize_t n = readlink("/proc/self/exe", buf, size - 1);
    if (n <= 0)
        return -errno;
    buf[n] = '\0';
    char *slash = strrchr(buf, '/');
    if (!slash)
        return -ENOENT;
    *slash = '\0';
    return 0;
}

/* Append option @a with value @b ("" = a flag without value); nothing when either is NULL. */
static void push(const char **argv, int *n, const char *a, const char *b)
{
    if (!a || !b)
        return;
    argv[(*n)++] = a;
    if (*b)
        argv[(*n)++] = b;
}

/* fork and exec; the child closes @close_fd (the parent's end of a pipe) first. */
static pid_t spawn(const char *path, const char *const *argv, int close_fd)
{
    pid_t pid = fork();
    if (pid == 0) {
        if (close_fd >= 0)
            close(close_fd);
        execv(path, (char *const *)argv);
        fprintf(stderr, "gyro-bench: cannot run %s: %s\n", path, strerror(errno));
        _exit(127);
    }
    return pid;
}

static int wait_status(pid_t pid)
{
    int st;
    while (waitpid(pid, &st, 0) < 0) {
        if (errno != EINTR)
            return 3;
        if (got_signal)
            kill(pid, SIGINT);
    }
    if (WIFEXITED(st))
        return WEXITSTATUS(st);
    return 3;
}

/* @dir/@name into @path (PATH_MAX); -ENAMETOOLONG when it does not fit. */
static int sibling(char *path, const char *dir, const char *name)
{
    int n = snprintf(path, PATH_MAX, "%s/%s", dir, name);
    return n < 0 || n >= PATH_MAX ? -ENAMETOOLONG : 0;
}

static pid_t start_analyzer(const struct benchopts *cf, const char *dir)
{
    char path[PATH_MAX], fdarg[16];
    const char *argv[MAX_ARGS];
    int n = 0, p[2];
    char byte;

    if (sibling(path, dir, "gyro-analyze") || pipe(p) < 0)
        return -1;
    snprintf(fdarg, sizeof fdarg, "%d", p[1]);
    argv[n++] = path;
    push(argv, &n, "--scene", cf->scene);
    push(argv, &n, "--iface", cf->iface);
    push(argv, &n, "--report", cf->report);
    push(argv, &n, "--seed", cf->seed);
    push(argv, &n, "--bootstrap", cf->bootstrap);
    push(argv, &n, "--ready-fd", fdarg);
    push(argv, &n, "--speed", cf->speed);
    push(argv, &n, cf->fast ? "--fast" : NULL, "");
    push(argv, &n, cf->quiet ? "--quiet" : NULL, "");
    argv[n] = NULL;
    pid_t pid = spawn(path, argv, p[0]);
    close(p[1]);
    struct pollfd pf = {.fd = p[0], .events = POLLIN};
    int ready = pid > 0 && poll(&pf, 1, 20000) == 1 && read(p[0], &byte, 1) == 1;
    close(p[0]);
    if (pid > 0 && !ready) {
        int st = wait_status(pid);
        fprintf(stderr, "gyro-bench: the analyzer did not get ready (exit %d)\n", st);
        return -st - 1;
    }
    return pid;
}

static pid_t start_sim(const struct benchopts *cf, const char *dir)
{
    char path[PATH_MAX];
    const char *argv[MAX_ARGS];
    int n = 0;

    if (sibling(path, dir, "gyro-sim"))
        return -1;
    argv[n++] = path;
    argv[n++] = cf->scene;
    push(argv, &n, "--iface", cf->iface);
    push(argv, &n, "--seed", cf->seed);
    push(argv, &n, "--speed", cf->speed);
    push(argv, &n, "--bitrate", cf->controller ? NULL : cf->bitrate);
    push(argv, &n, cf->fast ? "--fast" : NULL, "");
    push(argv, &n, cf->quiet ? "--quiet" : NULL, "");
    argv[n] = NULL;
    return spawn(path, argv, -1);
}

/*
 * A real controller gets --bitrate and --restart-ms and is brought up; a virtual one is
 * left alone (said so when they were given). Return: 0, or an exit status.
 */
static int setup_interface(struct benchopts *cf)
{
    double bps = 0;
    int err;

    if (!cf->bitrate && cf->restart_ms < 0)
        return 0;
    if (cf->bitrate && busload_parse_bitrate(cf->bitrate, &bps)) {
        fprintf(stderr, "gyro-bench: invalid --bitrate '%s' (10 kbit/s .. 1 Mbit/s)\n",
                cf->bitrate);
        return 2;
    }
    const char *step;
    err = canif_configure(cf->iface, (uint32_t)bps, cf->restart_ms, &step);
    if (err == -EOPNOTSUPP) {
        fprintf(stderr, "gyro-bench: %s: virtual interface: bit rate and state not applicable%s\n",
                cf->iface, cf->bitrate ? " (--bitrate is the simulator's load check only)" : "");
        return 0;
    }
    if (err == -EPERM) {
        fprintf(stderr,
                "gyro-bench: %s: configuring the controller needs CAP_NET_ADMIN (run as root, or "
                "set it up with ip link and leave out --bitrate/--restart-ms)\n",
                cf->iface);
        return 3;
    }
    if (err) {
        fprintf(stderr, "gyro-bench: %s: the driver refused the %s step%s\n", cf->iface, step,
                err == -EINVAL ? " (a setting it does not support)" : "");
        return 3;
    }
    cf->controller = 1; /* the simulator reads the bit rate from it */
    if (!cf->quiet)
        fprintf(stderr, "gyro-bench: %s: controller up%s%s%s\n", cf->iface,
                cf->bitrate ? " at " : "", cf->bitrate ? cf->bitrate : "",
                cf->restart_ms >= 0 ? ", restart after bus-off set" : "");
    return 0;
}

/* ---- tradeoff, merge, calibrate, plan: no bus ---- */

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
    FILE *f;
    snprintf(path, sizeof path, "%s/summary.csv", dir);
    if (!(f = fopen(path, "w")) || tradeoff_write_csv(f, st, (size_t)n) || fclose(f))
        rc = 3;
    snprintf(path, sizeof path, "%s/summary.md", dir);
    if (!(f = fopen(path, "w")) || tradeoff_write_markdown(f, label, st, (size_t)n, set, nset) ||
        fclose(f))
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

static int cmd_tradeoff(int argc, char **argv, const char *self)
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

static int cmd_merge(int argc, char **argv)
{
    struct benchopts_sweep cf = {.runs = 1};
    int rc;
    if ((rc = benchopts_parse_sweep(argc, argv, &cf)) != 0)
        return cli_exit_status(rc);
    return write_summary(cf.scene, cf.gnuplot);
}

static int cmd_calibrate(int argc, char **argv)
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

static int cmd_plan(int argc, char **argv)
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

int main(int argc, char **argv)
{
    struct benchopts cf = {.iface = "vcan0", .restart_ms = -1};
    struct sigaction sa = {.sa_handler = on_signal};
    char dir[PATH_MAX];

    gsl_set_error_handler_off();
    if (argc >= 2 && strcmp(argv[1], "tradeoff") == 0)
        return cmd_tradeoff(argc - 1, argv + 1, argv[0]);
    if (argc >= 2 && strcmp(argv[1], "merge") == 0)
        return cmd_merge(argc - 1, argv + 1);
    if (argc >= 2 && strcmp(argv[1], "calibrate") == 0)
        return cmd_calibrate(argc - 1, argv + 1);
    if (argc >= 2 && strcmp(argv[1], "plan") == 0)
        return cmd_plan(argc - 1, argv + 1);
    int rc = benchopts_parse_run(argc, argv, &cf);
    if (rc)
        return cli_exit_status(rc);
    if (self_dir(dir, sizeof dir)) {
        fprintf(stderr, "gyro-bench: cannot find my own directory\n");
        return 3;
    }
    int st = setup_interface(&cf);
    if (st)
        return st;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    pid_t an = start_analyzer(&cf, dir);
    if (an < 0)
        return an == -1 ? 3 : (int)(-an - 1);
    pid_t sim = start_sim(&cf, dir);
    int sim_st = sim > 0 ? wait_status(sim) : 3;
    if (sim_st != 0)
        kill(an, SIGINT);
    int an_st = wait_status(an);
    if (sim_st != 0) {
        fprintf(stderr, "gyro-bench: the simulator failed (exit %d)\n", sim_st);
        return an_st == 2 || sim_st == 2 ? 2 : 3;
    }
    return an_st;
}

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
 *   gyro-bench map [GRID] [--runs M] [--bootstrap R] [--out DIR] [--workers N] [--check]
 *                        [--level A] [--markdown]
 *
 * tradeoff, merge, calibrate, plan and map need no bus (tradeoff.h, calib.h, plan.h,
 * grid.h).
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
#include "core/cli.h"
#include "core/canif.h"
#include "bench/sweep.h"
#include "core/scene.h"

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

int main(int argc, char **argv)
{
    struct benchopts cf = {.iface = "vcan0", .restart_ms = -1};
    struct sigaction sa = {.sa_handler = on_signal};
    char dir[PATH_MAX];

    gsl_set_error_handler_off();
    if (argc >= 2 && strcmp(argv[1], "tradeoff") == 0)
        return sweep_tradeoff(argc - 1, argv + 1, argv[0]);
    if (argc >= 2 && strcmp(argv[1], "merge") == 0)
        return sweep_merge(argc - 1, argv + 1);
    if (argc >= 2 && strcmp(argv[1], "calibrate") == 0)
        return sweep_calibrate(argc - 1, argv + 1);
    if (argc >= 2 && strcmp(argv[1], "plan") == 0)
        return sweep_plan(argc - 1, argv + 1);
    if (argc >= 2 && strcmp(argv[1], "map") == 0)
        return sweep_map(argc - 1, argv + 1);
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

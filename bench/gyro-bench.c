/*
 * gyro-bench - runs a whole bench: the analyzer node (gyro-analyze) listening first, then
 * the simulator node (gyro-sim) on the same interface; waits for both and passes on the
 * analyzer's verdict.
 *
 *   gyro-bench run SCENE [--iface IFACE] [--report FILE.json] [--seed N] [--fast|--speed X]
 *                        [--bitrate BPS] [--restart-ms MS]
 *
 * On a real controller (canif.h) --bitrate and --restart-ms configure it and bring it up
 * before the nodes start (CAP_NET_ADMIN); on a virtual interface it says they do not
 * apply, and --bitrate only sets the simulator's load check.
 *
 * Exit status: the analyzer's (0 pass, 1 a verdict fails, 2 usage/scene, 3 I/O or bus);
 * when the simulator failed: 2 if it refused the scene (usage, scene, bus budget), else 3.
 */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "busload.h"
#include "canif.h"

#define MAX_ARGS 32

struct config {
    const char *scene, *iface, *report, *seed, *speed, *bootstrap, *bitrate;
    int fast, quiet;
    int restart_ms; /* --restart-ms, -1 when not given */
    int controller; /* a real controller was configured */
};

static volatile sig_atomic_t got_signal;

static void on_signal(int sig)
{
    got_signal = sig;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: gyro-bench run SCENE.ini [options]\n"
            "  -i, --iface IFACE    interface (default vcan0)\n"
            "  -r, --report FILE    the analyzer's JSON report\n"
            "      --seed N         the run's seed (default: the scene's)\n"
            "      --fast           simulator unpaced (as fast as the bus takes frames)\n"
            "      --speed X        simulator paced at X times real time (default 1)\n"
            "      --bootstrap R    replicas for the coefficient intervals (default 200)\n"
            "      --bitrate BPS    bus bit rate (500000, 250k, '500 kbit/s'): set on a real\n"
            "                       controller, and the simulator's load check\n"
            "      --restart-ms MS  a real controller restarts MS ms after bus-off (0: never)\n"
            "  -q, --quiet          no summaries from the two nodes\n"
            "  -h, --help, --version\n"
            "exit: the analyzer's: 0 all verdicts pass, 1 a verdict fails, 2 usage/scene,\n"
            "      3 I/O or bus error (the simulator failing: 2 if it refused the scene, else 3)\n"
            "example: gyro-bench run config/quick.ini --iface vcan0 --speed 8\n");
}

static int parse_args(int argc, char **argv, struct config *cf)
{
    static const struct option opts[] = {
        {"iface", required_argument, 0, 'i'},   {"report", required_argument, 0, 'r'},
        {"seed", required_argument, 0, 'S'},    {"fast", no_argument, 0, 'F'},
        {"speed", required_argument, 0, 'X'},   {"bootstrap", required_argument, 0, 'B'},
        {"bitrate", required_argument, 0, 'R'}, {"restart-ms", required_argument, 0, 'M'},
        {"quiet", no_argument, 0, 'q'},         {"help", no_argument, 0, 'h'},
        {"version", no_argument, 0, 'V'},       {0, 0, 0, 0}};
    int c;

    while ((c = getopt_long(argc, argv, "i:r:qh", opts, NULL)) != -1) {
        switch (c) {
        case 'i':
            cf->iface = optarg;
            break;
        case 'r':
            cf->report = optarg;
            break;
        case 'S':
            cf->seed = optarg;
            break;
        case 'F':
            cf->fast = 1;
            break;
        case 'X':
            cf->speed = optarg;
            break;
        case 'B':
            cf->bootstrap = optarg;
            break;
        case 'R':
            cf->bitrate = optarg;
            break;
        case 'M': {
            char *end;
            long v = strtol(optarg, &end, 10);
            if (end == optarg || *end || v < 0 || v > 600000)
                return -EINVAL;
            cf->restart_ms = (int)v;
            break;
        }
        case 'q':
            cf->quiet = 1;
            break;
        case 'h':
            usage(stdout);
            exit(0);
        case 'V':
            printf("gyro-bench (gyrobench) %s\n", GB_VERSION);
            exit(0);
        default:
            return -EINVAL;
        }
    }
    if (optind + 2 != argc || strcmp(argv[optind], "run") != 0) {
        fprintf(stderr, "gyro-bench: usage: gyro-bench run SCENE [options]\n");
        return -EINVAL;
    }
    cf->scene = argv[optind + 1];
    return 0;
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

static pid_t start_analyzer(const struct config *cf, const char *dir)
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

static pid_t start_sim(const struct config *cf, const char *dir)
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
static int setup_interface(struct config *cf)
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
    struct config cf = {.iface = "vcan0", .restart_ms = -1};
    struct sigaction sa = {.sa_handler = on_signal};
    char dir[PATH_MAX];

    if (parse_args(argc, argv, &cf)) {
        usage(stderr);
        return 2;
    }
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

/*
 * benchopts.c - gyro-bench's command lines (benchopts.h).
 */
#include "bench/benchopts.h"

#include <errno.h>
#include <getopt.h>
#include <stdlib.h>
#include <string.h>

#include "bench/tradeoff.h"
#include "core/busload.h"
#include "core/cli.h"

void benchopts_usage(FILE *f)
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
            "      3 I/O or bus error, 4 stopped by a signal (partial report); the simulator\n"
            "      failing: 2 if it refused the scene, else 3\n"
            "example: gyro-bench run config/quick.ini --iface vcan0 --speed 8\n"
            "without a bus: gyro-bench tradeoff|merge|calibrate|plan (gyro-bench tradeoff -h)\n");
}

static int run_option(void *arg_cf, int c, const char *arg, struct cli_why *why)
{
    struct benchopts *cf = arg_cf;
    unsigned long u;
    uint64_t seed;
    double x;
    long v;
    switch (c) {
    case 'i':
        cf->iface = arg;
        return 0;
    case 'r':
        cf->report = arg;
        return 0;
    case 'S': /* passed on as written, checked here as the nodes will */
        cf->seed = arg;
        return cli_u64(arg, &seed, why);
    case 'F':
        cf->fast = 1;
        return 0;
    case 'X':
        cf->speed = arg;
        return cli_double(arg, 1e-3, 1e6, &x, why);
    case 'B':
        cf->bootstrap = arg;
        return cli_ulong(arg, 20, 100000, &u, why);
    case 'R':
        cf->bitrate = arg;
        return busload_parse_bitrate(arg, &x)
                   ? cli_why_set(why,
                                 "'%s' is not a bit rate from 10 kbit/s to 1 Mbit/s "
                                 "(500000, 250k, '500 kbit/s')",
                                 arg)
                   : 0;
    case 'M':
        if (cli_long(arg, 0, 600000, &v, why))
            return -EINVAL;
        cf->restart_ms = (int)v;
        return 0;
    case 'q':
        cf->quiet = 1;
        return 0;
    default:
        return -EINVAL;
    }
}

/* "run" and one SCENE. */
static int run_operands(void *arg_cf, int argc, char **argv, int first)
{
    struct benchopts *cf = arg_cf;
    if (first + 2 != argc || strcmp(argv[first], "run") != 0) {
        fprintf(stderr, "gyro-bench: usage: gyro-bench run SCENE [options]\n");
        return -EINVAL;
    }
    if (cf->fast && cf->speed) {
        fprintf(stderr, "gyro-bench: --fast and --speed: the simulator unpaced (--fast) or "
                        "paced at X times real time (--speed X), give one\n");
        return -EINVAL;
    }
    cf->scene = argv[first + 1];
    return 0;
}

static const struct option run_longopts[] = {
    {"iface", required_argument, 0, 'i'},   {"report", required_argument, 0, 'r'},
    {"seed", required_argument, 0, 'S'},    {"fast", no_argument, 0, 'F'},
    {"speed", required_argument, 0, 'X'},   {"bootstrap", required_argument, 0, 'B'},
    {"bitrate", required_argument, 0, 'R'}, {"restart-ms", required_argument, 0, 'M'},
    {"quiet", no_argument, 0, 'q'},         {"help", no_argument, 0, 'h'},
    {"version", no_argument, 0, 'V'},       {0, 0, 0, 0}};

int benchopts_parse_run(int argc, char **argv, struct benchopts *cf)
{
    static const struct cli cl = {.prog = "gyro-bench",
                                  .shortopts = "i:r:qh",
                                  .longopts = run_longopts,
                                  .version = 'V',
                                  .usage = benchopts_usage,
                                  .option = run_option,
                                  .operands = run_operands,
                                  .hint = "see --help",
                                  .usage_on_error = 1};
    return cli_parse(&cl, argc, argv, cf);
}

/* --target K=10% (or K=0.1): the relative half-width wanted for term K. */
static int parse_target(const char *s, struct benchopts_sweep *cf, struct cli_why *why)
{
    char name[8], *end;
    const char *eq = strchr(s, '=');
    if (cf->ntargets >= TERM_COUNT)
        return cli_why_set(why, "more than %d targets", TERM_COUNT);
    if (!eq || eq == s || (size_t)(eq - s) >= sizeof name)
        return cli_why_set(why,
                           "'%s' is not T=P%% (a term and its relative half-width: "
                           "K=10%%)",
                           s);
    memcpy(name, s, (size_t)(eq - s));
    name[eq - s] = '\0';
    double v = strtod(eq + 1, &end);
    if (end == eq + 1 || !(v > 0.0))
        return cli_why_set(why,
                           "'%s': the half-width is a fraction above 0 and below 1 "
                           "(0.1 or 10%%)",
                           s);
    if (*end == '%') {
        v /= 100.0;
        end++;
    }
    int t = term_from_name(name);
    if (t < 0)
        return cli_why_set(why, "'%s' is not a term (N, K, B, R, Q, G, V)", name);
    if (*end || !(v < 1.0))
        return cli_why_set(why,
                           "'%s': the half-width is a fraction above 0 and below 1 "
                           "(0.1 or 10%%)",
                           s);
    cf->target[cf->ntargets].term = t;
    cf->target[cf->ntargets++].frac = v;
    return 0;
}

static int parse_only(const char *s, struct benchopts_sweep *cf, struct cli_why *why)
{
    unsigned a, b;
    char tail;
    if (sscanf(s, "%u:%u%c", &a, &b, &tail) != 2 || strchr(s, '-'))
        return cli_why_set(why, "'%s' is not S:R (setting and run indices: 3:17)", s);
    if (a >= TRADEOFF_MAX_SETTINGS)
        return cli_why_set(why, "setting %u is above the maximum of %d", a,
                           TRADEOFF_MAX_SETTINGS - 1);
    cf->only_set = (int)a;
    cf->only_run = (int)b;
    return 0;
}

/* --level A: the map's false-alarm level, in (0, 0.5). */
static int parse_level(const char *s, struct benchopts_sweep *cf, struct cli_why *why)
{
    double v;
    int err = cli_double(s, 0.0, 0.5, &v, why);
    if (err)
        return err;
    if (!(v > 0.0 && v < 0.5))
        return cli_why_set(why, "%s is not a level above 0 and below 0.5", s);
    cf->level = v;
    return 0;
}

static int sweep_opt(void *arg_cf, int c, const char *arg, struct cli_why *why)
{
    struct benchopts_sweep *cf = arg_cf;
    unsigned long v;
    switch (c) {
    case 'n':
        return cli_ulong(arg, 1, 100000, &v, why) ? -EINVAL : (cf->runs = (unsigned)v, 0);
    case 'B':
        return cli_ulong(arg, 20, 100000, &v, why) ? -EINVAL : (cf->bootstrap = (unsigned)v, 0);
    case 'w':
        return cli_ulong(arg, 1, 256, &v, why) ? -EINVAL : (cf->workers = (unsigned)v, 0);
    case 'm':
        return cli_ulong(arg, 16, 1000000000, &v, why) ? -EINVAL : (cf->max_samples = v, 0);
    case 'o':
        cf->out = arg;
        return 0;
    case 'g':
        cf->gnuplot = arg;
        return 0;
    case 'j':
        cf->jobs = 1;
        return 0;
    case 'c':
        cf->check = 1;
        return 0;
    case 'O':
        return parse_only(arg, cf, why);
    case 'L':
        return parse_level(arg, cf, why);
    case 'M':
        cf->markdown = 1;
        return 0;
    case 't':
        return parse_target(arg, cf, why);
    default:
        return -EINVAL;
    }
}

void benchopts_sweep_usage(FILE *f)
{
    fprintf(f,
            "usage: gyro-bench tradeoff SCENE.ini [options]   speed-accuracy trade, no bus\n"
            "       gyro-bench merge DIR                      job files -> summary\n"
            "       gyro-bench calibrate SCENE.ini [options]  interval coverage and bias\n"
            "       gyro-bench plan SCENE.ini --target T=P%% [--target ...]\n"
            "       gyro-bench map [GRID]                     calibration map over a grid of\n"
            "                       one-gyro scenes (default: the built-in grid, bench/grid.h;\n"
            "                       docs/calibration-map.md); --runs 100 --bootstrap 100\n"
            "  -n, --runs M         seeded realizations per setting (tradeoff 20, calibrate 200)\n"
            "      --bootstrap R    replicas per analysis (default 200)\n"
            "  -o, --out DIR        job files, summary.csv, summary.md, tradeoff.png\n"
            "                       (default tradeoff-SCENE or calibrate-SCENE; map: map, with\n"
            "                       grid.txt, runs-W.tsv, map.tsv, map.txt, map.png)\n"
            "      --workers N      local processes (default: all cores)\n"
            "      --jobs           print one command per job (GNU parallel, Slurm array) and\n"
            "                       write DIR/settings.csv; run them, then gyro-bench merge DIR\n"
            "      --only S:R       run job S:R (setting index, run index) into DIR only\n"
            "      --max-samples N  skip settings whose record exceeds N samples per gyro\n"
            "                       (default %llu; also a cap of %.3g sample-replicas per run)\n"
            "      --check          calibrate: exit 1 when a term fails the binomial/bias check;\n"
            "                       map: exit 1 when a cell misses a target\n"
            "      --level A        map: false-alarm level of the targets (default 0.05)\n"
            "      --markdown       map: the table in Markdown (for docs/calibration-map.md)\n"
            "  -t, --target T=P%%    plan: the relative 95 %% half-width wanted for term T\n"
            "      --gnuplot PROG   the plotting program (default gnuplot)\n"
            "seeds: job S:R simulates with tradeoff_seed(scene seed, S, R); results do not depend\n"
            "on where or in which order jobs run.\n",
            (unsigned long long)TRADEOFF_MAX_SAMPLES, (double)TRADEOFF_MAX_WORK);
}

/* One SCENE (merge: one DIR). */
static int sweep_operands(void *arg_cf, int argc, char **argv, int first)
{
    struct benchopts_sweep *cf = arg_cf;
    if (strcmp(argv[0], "map") == 0 && first + 1 >= argc) {
        cf->scene = first < argc ? argv[first] : NULL; /* the grid file, or the default */
        return 0;
    }
    if (first + 1 != argc) {
        fprintf(stderr, "gyro-bench %s: one %s expected (gyro-bench %s -h)\n", argv[0],
                strcmp(argv[0], "merge") ? "SCENE" : "DIR", argv[0]);
        return -EINVAL;
    }
    cf->scene = argv[first];
    return 0;
}

static const struct option sweep_longopts[] = {{"runs", required_argument, 0, 'n'},
                                               {"bootstrap", required_argument, 0, 'B'},
                                               {"out", required_argument, 0, 'o'},
                                               {"workers", required_argument, 0, 'w'},
                                               {"jobs", no_argument, 0, 'j'},
                                               {"only", required_argument, 0, 'O'},
                                               {"max-samples", required_argument, 0, 'm'},
                                               {"check", no_argument, 0, 'c'},
                                               {"target", required_argument, 0, 't'},
                                               {"gnuplot", required_argument, 0, 'g'},
                                               {"level", required_argument, 0, 'L'},
                                               {"markdown", no_argument, 0, 'M'},
                                               {"help", no_argument, 0, 'h'},
                                               {0, 0, 0, 0}};

int benchopts_parse_sweep(int argc, char **argv, struct benchopts_sweep *cf)
{
    static const int repeatable[] = {'t', 0};
    char prog[64], hint[64];
    snprintf(prog, sizeof prog, "gyro-bench %s", argv[0]);
    snprintf(hint, sizeof hint, "gyro-bench %s -h", argv[0]);
    const struct cli cl = {.prog = prog,
                           .shortopts = "n:o:t:h",
                           .longopts = sweep_longopts,
                           .usage = benchopts_sweep_usage,
                           .option = sweep_opt,
                           .operands = sweep_operands,
                           .hint = hint,
                           .repeatable = repeatable};
    return cli_parse(&cl, argc, argv, cf);
}

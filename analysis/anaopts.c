/*
 * anaopts.c - gyro-analyze's command line (anaopts.h).
 */
#include "analysis/anaopts.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/cli.h"
#include "analysis/devtable.h"
#include "core/terms.h"

/* An option group's answer for an option that is not one of its own. */
#define NOT_MINE 1

void anaopts_usage(FILE *f)
{
    fprintf(
        f, "usage: gyro-analyze --scene SCENE.ini (--iface IFACE | --log FILE) [options]\n"
           "       gyro-analyze (--csv FILE | --raw FILE --format F) --rate HZ --unit U\n"
           "                    [--lsb DPS] [--column K|NAME] [--scene SCENE.ini --gyro NAME]\n"
           "  -s, --scene FILE       the scene: gyros, CAN ids, injected terms\n"
           "  -i, --iface IFACE      capture live on a SocketCAN interface (e.g. vcan0)\n"
           "  -l, --log FILE         read a can-utils log (candump -L format) instead\n"
           "      --csv FILE         one rate sample per line, any logger; empty, nan, NA: lost\n"
           "      --column K|NAME    the rate column by number or header name (needed when\n"
           "                         the file has several numeric columns)\n"
           "      --time-column K|NAME|none  the time column, s (default: a header field named\n"
           "                         t, time or timestamp): its gaps become lost samples, a\n"
           "                         --rate it contradicts is an error\n"
           "      --raw FILE         little-endian binary samples, --format s16|s32|f32|f64\n"
           "      --rate HZ          sample rate of a --csv/--raw record\n"
           "      --unit U           deg/s, rad/s, deg/h, LSB (with --lsb DPS: deg/s per LSB) or\n"
           "                         1 (dimensionless: labels without deg, no typical values)\n"
           "      --input KIND       rate (default), angle (in the rate unit times s, e.g. deg)\n"
           "                         or phase (time error in s: dimensionless frequency)\n"
           "      --gyro NAME        compare a --csv/--raw record with this scene gyro\n"
           "      --fit METHOD       scene (the scene's terms, NNLS; default), auto (terms kept\n"
           "                         by a significance test; default without a scene), slope\n"
           "                         (IEEE/MATLAB slope lines, for comparison)\n"
           "      --terms LIST       candidate terms without a scene, e.g. N,K,B (default the\n"
           "                         five N,K,B,R,Q); also G (Gauss-Markov: sigma deg/s, its\n"
           "                         Tc in s fitted) and V (vibration: peak amplitude deg/s)\n"
           "      --vib-hz HZ        V's known frequency for --terms with V\n"
           "  -r, --report FILE      write the JSON report there\n"
           "      --avar-out FILE    write the Allan-variance curves as CSV\n"
           "      --deviation LIST   deviation tables: adev, oadev, mdev, tdev, hdev, ohdev,\n"
           "                         totdev, theo1 or all (comma separated); alone (without\n"
           "                         --fit, --terms, --scene ...) no coefficient fit is made\n"
           "      --dev-out FILE     write the deviation tables as CSV (docs/reports.md)\n"
           "      --decode-out FILE  with --log: each frame of the scene as DBC-named signals,\n"
           "                         one line per frame (analysis/decode.h), for DBC checks\n"
           "      --junit FILE       write JUnit XML (one testcase per gyro and term) for CI\n"
           "      --json             the JSON report on stdout instead of the table\n"
           "      --filter M         characterization: the part ran SENS_AVG M (2^M taps);\n"
           "                         without it M (and a Gauss-Markov term) is chosen\n"
           "      --typical S.ini[:G] characterization: typical values beside the estimates\n"
           "                         from scene S (gyro G); 'none'; default: the ADIS16250's\n"
           "      --plot DIR         figures through gnuplot (PNG, SVG): Allan deviation with\n"
           "                         its band, fit, terms and truth; the moving average\n"
           "      --seed N           the run's seed, for the report (default: the scene's)\n"
           "      --taus GRID        tau grid: octave (default), decade (1-2-4), K/decade,\n"
           "                         all, or a list of tau in seconds (0.1,1,10; any number);\n"
           "                         the stop is m <= n/4 (overlapping) or n/2 (non-overlapping),\n"
           "                         a table's that of its deviation\n"
           "      --estimator E      overlapping (default) or non-overlapping\n"
           "      --confidence C     of the coefficient intervals (default 0.95); given, also\n"
           "                         of the curve's and tables' bounds (default 0.683)\n"
           "      --bootstrap R      bootstrap replicas for the intervals (default 200);\n"
           "                         0: none, as --intervals none\n"
           "      --intervals I      bootstrap (default) or none: the estimates alone, no\n"
           "                         intervals, no stationarity, not judged (exit 5)\n"
           "      --idle SEC         stop when the bus is quiet this long (default 5)\n"
           "      --start-timeout SEC  give up when no frame comes (default 30)\n"
           "      --rcvbuf BYTES     socket receive buffer (default 8388608)\n"
           "      --ready-fd FD      write one byte to FD once the socket is bound\n"
           "      --save FILE        live: save every frame received as a candump -L log\n"
           "                         (kernel receive times, 6 digits), written per batch;\n"
           "                         a write error stops the capture (exit 3)\n"
           "      --progress         live: a progress line on stderr even when it is not a\n"
           "                         terminal (default: only on a terminal, not with -q)\n"
           "      --speed X          the sender paced at X times real time (gyro-sim --speed;\n"
           "                         default 1): J1939 ARI losses are receive-time gaps of\n"
           "                         more than 1.5 periods of tau0 / X\n"
           "      --fast             the sender was unpaced (gyro-sim --fast): ARI losses only\n"
           "                         from the end-of-run frame's count\n"
           "  -q, --quiet            no table on stdout, no progress line\n"
           "  -h, --help, --version\n"
           "exit: 0 all verdicts pass, 1 a verdict fails (or a fit failed: curve and tables\n"
           "      written), 2 usage/scene error, 3 I/O or bus\n"
           "      (or --save failed), 4 stopped by SIGINT/SIGTERM (partial report written)\n"
           "examples: gyro-analyze --scene config/quick.ini --iface vcan0 --report out.json\n"
           "          gyro-analyze --csv bench.csv --rate 50 --unit deg/s --avar-out avar.csv\n");
}

/* An explicit grid: tau values in seconds, comma separated, any number of them (into a new
 * array *@taus, freed by anaopts_free()). */
static int parse_tau_list(const char *s, struct analyzer_options *ao, double **taus,
                          struct cli_why *why)
{
    const char *p = s;
    char *end;
    size_t n = 0, cap = 1;

    for (const char *q = s; *q; q++)
        cap += *q == ',';
    free(*taus);
    *taus = malloc(cap * sizeof **taus);
    if (!*taus)
        return cli_why_set(why, "out of memory for %zu tau values", cap);
    while (*p) {
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || errno || !(v > 0.0) || !isfinite(v) || (*end && *end != ','))
            return cli_why_set(why, "'%.*s' is not a tau in seconds above 0 (a list: 0.1,1,10)",
                               (int)strcspn(p, ","), p);
        (*taus)[n++] = v;
        p = *end ? end + 1 : end;
    }
    ao->taus_s = *taus;
    ao->ntaus = n;
    return n ? 0 : cli_why_set(why, "no tau value");
}

/* --taus: a named grid, K/decade, or a list of tau values. */
static int parse_grid(const char *s, struct analyzer_options *ao, double **taus,
                      struct cli_why *why)
{
    char *end;
    if (strchr(s, ',') || (((s[0] >= '0' && s[0] <= '9') || s[0] == '.') && !strchr(s, '/')))
        return parse_tau_list(s, ao, taus, why);
    if (strcmp(s, "octave") == 0)
        ao->grid = AVAR_GRID_OCTAVE;
    else if (strcmp(s, "decade") == 0)
        ao->grid = AVAR_GRID_DECADE;
    else if (strcmp(s, "all") == 0)
        ao->grid = AVAR_GRID_ALL;
    else {
        unsigned long k = strtoul(s, &end, 10);
        if (end == s || strcmp(end, "/decade") != 0)
            return cli_why_set(why,
                               "'%s' is not octave, decade, K/decade, all or a list of "
                               "tau in seconds",
                               s);
        if (k < 1 || k > 1000)
            return cli_why_set(why, "%lu/decade: K is from 1 to 1000", k);
        ao->grid = AVAR_GRID_PER_DECADE;
        ao->per_decade = (unsigned)k;
    }
    return 0;
}

/* --confidence: a fraction in [0.5, 0.999]; a percentage (95) is refused with the
 * fraction it means. */
static int parse_confidence(const char *s, double *c, struct cli_why *why)
{
    double v;

    if (cli_double(s, 0.5, 0.999, &v, why) == 0) {
        *c = v;
        return 0;
    }
    if (cli_double(s, 50, 99.9, &v, NULL) == 0)
        return cli_why_set(why,
                           "%s is above the maximum of 0.999: a fraction, not a "
                           "percentage (%g for %s %%)",
                           s, v / 100.0, s);
    return -EINVAL;
}

enum {
    OPT_SEED = 256,
    OPT_GRID,
    OPT_EST,
    OPT_CONF,
    OPT_BOOT,
    OPT_INTERVALS,
    OPT_IDLE,
    OPT_START,
    OPT_RCVBUF,
    OPT_READY,
    OPT_VERSION,
    OPT_CSV,
    OPT_RAW,
    OPT_FORMAT,
    OPT_RATE,
    OPT_UNIT,
    OPT_LSB,
    OPT_COLUMN,
    OPT_GYRO,
    OPT_FIT,
    OPT_TERMS,
    OPT_AVAR_OUT,
    OPT_JUNIT,
    OPT_PLOT,
    OPT_TYPICAL,
    OPT_FILTER,
    OPT_JSON,
    OPT_VIB_HZ,
    OPT_SPEED,
    OPT_FAST,
    OPT_SAVE,
    OPT_PROGRESS,
    OPT_DECODE_OUT,
    OPT_TIME_COLUMN,
    OPT_DEVIATION,
    OPT_DEV_OUT,
    OPT_INPUT
};

/* --deviation: a list of deviations (devtable.h). */
static int parse_deviation(const char *s, unsigned *kinds, struct cli_why *why)
{
    char msg[200];
    return devtable_parse_kinds(s, kinds, msg, sizeof msg) ? cli_why_set(why, "%s", msg) : 0;
}

static int parse_terms(const char *s, unsigned *mask, struct cli_why *why)
{
    static const char names[] = "N, K, B, R, Q, G, V";
    char buf[64], *save = NULL;
    if (strlen(s) >= sizeof buf)
        return cli_why_set(why, "too long (a list of %s)", names);
    strcpy(buf, s);
    *mask = 0;
    for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        int k = term_from_name(t);
        if (k < 0)
            return cli_why_set(why, "'%s' is not a term (%s)", t, names);
        *mask |= TERM_BIT(k);
    }
    return *mask ? 0 : cli_why_set(why, "no term (a list of %s)", names);
}

static int parse_fit(const char *s, enum analyze_fit *f)
{
    if (strcmp(s, "scene") == 0)
        *f = ANALYZE_FIT_SCENE;
    else if (strcmp(s, "auto") == 0)
        *f = ANALYZE_FIT_AUTO;
    else if (strcmp(s, "slope") == 0)
        *f = ANALYZE_FIT_SLOPE;
    else
        return -EINVAL;
    return 0;
}

/* Options of file records (--csv, --raw). */
static int input_opt(int c, const char *arg, struct anaopts *cf, struct cli_why *why)
{
    unsigned long u;
    switch (c) {
    case OPT_CSV:
        cf->file = arg;
        cf->in.format = INPUT_CSV;
        cf->nfiles++;
        return 0;
    case OPT_RAW:
        cf->file = arg;
        cf->raw = 1;
        cf->nfiles++;
        return 0;
    case OPT_FORMAT:
        return input_parse_format(arg, &cf->in.format)
                   ? cli_why_set(why, "'%s' is not one of s16, s32, f32, f64", arg)
                   : 0;
    case OPT_RATE:
        if (cli_quantity(arg, UNIT_FREQ, 1e-6, 1e7, &cf->rate_hz, why))
            return -EINVAL;
        cf->in.rate_hz = cf->rate_hz; /* checked against a time column */
        return 0;
    case OPT_UNIT:
        return input_parse_unit(arg, &cf->in.unit)
                   ? cli_why_set(why, "'%s' is not one of deg/s, rad/s, deg/h, LSB, 1", arg)
                   : 0;
    case OPT_INPUT:
        if (strcmp(arg, "rate") == 0)
            cf->input_kind = ANAOPTS_INPUT_RATE;
        else if (strcmp(arg, "angle") == 0)
            cf->input_kind = ANAOPTS_INPUT_ANGLE;
        else if (strcmp(arg, "phase") == 0)
            cf->input_kind = ANAOPTS_INPUT_PHASE;
        else
            return cli_why_set(why, "'%s' is not one of rate, angle, phase", arg);
        return 0;
    case OPT_LSB:
        return cli_double(arg, 1e-12, 1e6, &cf->in.lsb_dps, why);
    case OPT_COLUMN: /* a number, or a header name */
        if (arg[0] && !strchr("0123456789+-.", arg[0])) {
            cf->in.column_name = arg;
            return 0;
        }
        if (cli_ulong(arg, 1, 1000, &u, why))
            return -EINVAL;
        cf->in.column = (unsigned)u;
        return 0;
    case OPT_TIME_COLUMN: /* a number, a header name, or none */
        if (arg[0] && strchr("0123456789+-.", arg[0]) && cli_ulong(arg, 1, 1000, &u, why))
            return -EINVAL;
        cf->in.time_column = arg;
        return 0;
    case OPT_GYRO:
        cf->gyro = arg;
        return 0;
    default:
        return NOT_MINE;
    }
}

/* The source and the live capture: --scene, --iface, --log, --idle ... */
static int source_opt(int c, const char *arg, struct anaopts *cf, struct cli_why *why)
{
    unsigned long u;
    double v;
    switch (c) {
    case 's':
        cf->scene_path = arg;
        return 0;
    case 'i':
        cf->iface = arg;
        return 0;
    case 'l':
        cf->log = arg;
        return 0;
    case OPT_IDLE:
        if (cli_quantity(arg, UNIT_TIME, 0.1, 86400, &v, why))
            return -EINVAL;
        cf->idle_ms = (int)(v * 1000);
        return 0;
    case OPT_START:
        if (cli_quantity(arg, UNIT_TIME, 0.1, 86400, &v, why))
            return -EINVAL;
        cf->start_ms = (int)(v * 1000);
        return 0;
    case OPT_RCVBUF:
        if (cli_ulong(arg, 0, 1ul << 30, &u, why))
            return -EINVAL;
        cf->rcvbuf = (int)u;
        return 0;
    case OPT_READY:
        if (cli_ulong(arg, 0, 1ul << 20, &u, why))
            return -EINVAL;
        cf->ready_fd = (int)u;
        return 0;
    case OPT_SPEED:
        cf->has_speed = 1;
        return cli_double(arg, 1e-3, 1e6, &cf->speed, why);
    case OPT_FAST:
        cf->fast = 1;
        return 0;
    case OPT_SAVE:
        cf->save = arg;
        return 0;
    case OPT_PROGRESS:
        cf->progress = 1;
        return 0;
    default:
        return NOT_MINE;
    }
}

/* --bootstrap R: 0 (estimates only, as --intervals none) or from 20 replicas. */
static int parse_bootstrap(const char *arg, struct anaopts *cf, struct cli_why *why)
{
    unsigned long u;
    cf->has_bootstrap = 1;
    if (cli_ulong(arg, 0, 100000, &u, why))
        return -EINVAL;
    if (u > 0 && u < 20)
        return cli_why_set(why,
                           "%lu is below the minimum of 20 (or 0: no intervals, as --intervals "
                           "none)",
                           u);
    cf->ao.bootstrap = (unsigned)u;
    return 0;
}

/* --intervals bootstrap|none (an enum: the closed-form intervals will join it). */
static int parse_intervals(const char *arg, struct anaopts *cf, struct cli_why *why)
{
    cf->has_intervals = 1;
    if (strcmp(arg, "bootstrap") == 0)
        cf->ao.intervals = ANALYZE_INTERVALS_BOOTSTRAP;
    else if (strcmp(arg, "none") == 0)
        cf->ao.intervals = ANALYZE_INTERVALS_NONE;
    else
        return cli_why_set(why, "'%s' is not one of bootstrap, none", arg);
    return 0;
}

/* --intervals against --bootstrap: a usage error naming both when they contradict. */
static int check_intervals(const struct anaopts *cf)
{
    const char *what = NULL;
    if (!cf->has_intervals || !cf->has_bootstrap)
        return 0;
    if (cf->ao.intervals == ANALYZE_INTERVALS_NONE && cf->ao.bootstrap > 0)
        what = "--bootstrap R and --intervals none: replicas make intervals, none asks for "
               "estimates only; give one (--bootstrap 0 is --intervals none)";
    else if (cf->ao.intervals == ANALYZE_INTERVALS_BOOTSTRAP && cf->ao.bootstrap == 0)
        what = "--bootstrap 0 and --intervals bootstrap: 0 replicas make no intervals; give "
               "one";
    if (what)
        fprintf(stderr, "gyro-analyze: %s\n", what);
    return what ? -EINVAL : 0;
}

/* The estimate and the fit: --seed, --taus, --estimator, --fit, --terms ... */
static int analysis_opt(int c, const char *arg, struct anaopts *cf, struct cli_why *why)
{
    unsigned long u;
    switch (c) {
    case OPT_SEED:
        cf->has_seed = 1;
        return cli_u64(arg, &cf->seed, why);
    case OPT_GRID:
        return parse_grid(arg, &cf->ao, &cf->taus, why);
    case OPT_EST:
        if (strcmp(arg, "overlapping") == 0)
            cf->ao.est = AVAR_OVERLAPPING;
        else if (strcmp(arg, "non-overlapping") == 0)
            cf->ao.est = AVAR_NON_OVERLAPPING;
        else
            return cli_why_set(why, "'%s' is not one of overlapping, non-overlapping", arg);
        return 0;
    case OPT_CONF:
        cf->has_confidence = 1;
        return parse_confidence(arg, &cf->ao.confidence, why);
    case OPT_DEVIATION:
        return parse_deviation(arg, &cf->ao.dev_kinds, why);
    case OPT_BOOT:
        return parse_bootstrap(arg, cf, why);
    case OPT_INTERVALS:
        return parse_intervals(arg, cf, why);
    case OPT_FIT:
        cf->has_fit = 1;
        return parse_fit(arg, &cf->ao.fit)
                   ? cli_why_set(why, "'%s' is not one of scene, auto, slope", arg)
                   : 0;
    case OPT_TERMS:
        cf->has_terms = 1;
        return parse_terms(arg, &cf->ao.terms, why);
    case OPT_FILTER:
        cf->has_filter = 1;
        if (cli_ulong(arg, 0, 7, &u, why))
            return -EINVAL;
        cf->ao.filter_m = (unsigned)u;
        cf->ao.filter_given = true;
        return 0;
    case OPT_VIB_HZ:
        return cli_quantity(arg, UNIT_FREQ, 1e-300, 1e300, &cf->ao.vib_hz, why);
    default:
        return NOT_MINE;
    }
}

/* Where the results go: --report, --json, --avar-out, --junit, --plot ... */
static int output_opt(int c, const char *arg, struct anaopts *cf)
{
    switch (c) {
    case 'r':
        cf->report = arg;
        return 0;
    case 'q':
        cf->quiet = 1;
        return 0;
    case OPT_AVAR_OUT:
        cf->avar_out = arg;
        return 0;
    case OPT_DECODE_OUT:
        cf->decode_out = arg;
        return 0;
    case OPT_DEV_OUT:
        cf->dev_out = arg;
        return 0;
    case OPT_JUNIT:
        cf->junit = arg;
        return 0;
    case OPT_TYPICAL:
        cf->typical = arg;
        return 0;
    case OPT_PLOT:
        cf->plot = arg;
        return 0;
    case OPT_JSON:
        cf->json_stdout = 1;
        return 0;
    default:
        return NOT_MINE;
    }
}

static int anaopts_option(void *arg, int c, const char *optarg, struct cli_why *why)
{
    struct anaopts *cf = arg;
    int rc = source_opt(c, optarg, cf, why);
    if (rc == NOT_MINE)
        rc = analysis_opt(c, optarg, cf, why);
    if (rc == NOT_MINE)
        rc = output_opt(c, optarg, cf);
    if (rc == NOT_MINE)
        rc = input_opt(c, optarg, cf, why);
    return rc == NOT_MINE ? -EINVAL : rc;
}

/* Options that contradict each other: a usage error naming both. */
static int check_conflicts(const struct anaopts *cf)
{
    const char *what = NULL;
    if (cf->fast && cf->has_speed)
        what = "--fast and --speed: the sender was either unpaced (--fast) or paced at X "
               "times real time (--speed X), give one";
    else if (cf->nfiles > 1)
        what = "--csv and --raw: one record per run, give one";
    else if (cf->has_filter && cf->scene_path)
        what = "--filter and --scene: the scene's 'filter' key sets the part's SENS_AVG; "
               "--filter is for a record without a scene";
    else if (cf->has_fit && cf->ao.fit == ANALYZE_FIT_SCENE && !cf->scene_path)
        what = "--fit scene needs --scene (the terms to fit); without one the terms are "
               "chosen by --fit auto (the default) or --fit slope";
    if (what)
        fprintf(stderr, "gyro-analyze: %s\n", what);
    return what ? -EINVAL : 0;
}

static int check_args(const struct anaopts *cf, int extra)
{
    int sources = !!cf->iface + !!cf->log + !!cf->file;
    if (check_conflicts(cf) || check_intervals(cf))
        return -EINVAL;
    if (extra || sources != 1) {
        fprintf(stderr, "gyro-analyze: need exactly one of --iface, --log, --csv, --raw\n");
        return -EINVAL;
    }
    if (!cf->file && !cf->scene_path) {
        fprintf(stderr, "gyro-analyze: --iface and --log need --scene\n");
        return -EINVAL;
    }
    if ((cf->save || cf->progress) && !cf->iface) {
        fprintf(stderr, "gyro-analyze: --save and --progress are for a live capture (--iface)\n");
        return -EINVAL;
    }
    if (cf->raw && cf->in.format == INPUT_CSV) {
        fprintf(stderr, "gyro-analyze: --raw needs --format s16|s32|f32|f64\n");
        return -EINVAL;
    }
    if (cf->file && !(cf->rate_hz > 0.0)) {
        fprintf(stderr, "gyro-analyze: --csv/--raw need --rate HZ\n");
        return -EINVAL;
    }
    if ((cf->ao.terms & TERM_BIT(TERM_V)) && !(cf->ao.vib_hz > 0.0)) {
        fprintf(stderr, "gyro-analyze: --terms with V needs --vib-hz HZ (its known frequency)\n");
        return -EINVAL;
    }
    if (cf->decode_out && !cf->log) {
        fprintf(stderr, "gyro-analyze: --decode-out needs --log\n");
        return -EINVAL;
    }
    if (cf->input_kind != ANAOPTS_INPUT_RATE && !cf->file) {
        fprintf(stderr, "gyro-analyze: --input angle|phase is for a --csv/--raw record\n");
        return -EINVAL;
    }
    if (cf->dev_out && !cf->ao.dev_kinds) {
        fprintf(stderr, "gyro-analyze: --dev-out needs --deviation LIST (the tables to write)\n");
        return -EINVAL;
    }
    if (cf->file && cf->scene_path && !cf->gyro) {
        fprintf(stderr, "gyro-analyze: with --scene, a --csv/--raw record needs --gyro NAME\n");
        return -EINVAL;
    }
    return 0;
}

int anaopts_check_scene(const struct anaopts *cf, const struct scene *sc)
{
    const struct scene_gyro *with = NULL;
    for (size_t i = 0; i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];
        if (g->terms && !with && (!cf->gyro || strcmp(cf->gyro, g->name) == 0))
            with = g;
    }
    if (cf->has_terms && with) {
        fprintf(stderr,
                "gyro-analyze: --terms and --scene: [gyro %s] of %s has its own terms (they are "
                "fitted, not --terms); --terms is for a record without scene terms\n",
                with->name, cf->scene_path);
        return -EINVAL;
    }
    if (cf->has_fit && cf->ao.fit == ANALYZE_FIT_SCENE && !with) {
        fprintf(stderr,
                "gyro-analyze: --fit scene: %s gives %s no terms to fit; use --fit auto (the "
                "default then) or --fit slope\n",
                cf->scene_path, cf->gyro ? "this gyro" : "its gyros");
        return -EINVAL;
    }
    return 0;
}

static int anaopts_operands(void *cf, int argc, char **argv, int first)
{
    (void)argv;
    return check_args(cf, argc - first);
}

static const struct option anaopts_longopts[] = {
    {"scene", required_argument, 0, 's'},
    {"iface", required_argument, 0, 'i'},
    {"log", required_argument, 0, 'l'},
    {"report", required_argument, 0, 'r'},
    {"quiet", no_argument, 0, 'q'},
    {"help", no_argument, 0, 'h'},
    {"seed", required_argument, 0, OPT_SEED},
    {"grid", required_argument, 0, OPT_GRID},
    {"taus", required_argument, 0, OPT_GRID},
    {"estimator", required_argument, 0, OPT_EST},
    {"confidence", required_argument, 0, OPT_CONF},
    {"bootstrap", required_argument, 0, OPT_BOOT},
    {"intervals", required_argument, 0, OPT_INTERVALS},
    {"idle", required_argument, 0, OPT_IDLE},
    {"start-timeout", required_argument, 0, OPT_START},
    {"rcvbuf", required_argument, 0, OPT_RCVBUF},
    {"ready-fd", required_argument, 0, OPT_READY},
    {"csv", required_argument, 0, OPT_CSV},
    {"raw", required_argument, 0, OPT_RAW},
    {"format", required_argument, 0, OPT_FORMAT},
    {"rate", required_argument, 0, OPT_RATE},
    {"unit", required_argument, 0, OPT_UNIT},
    {"lsb", required_argument, 0, OPT_LSB},
    {"column", required_argument, 0, OPT_COLUMN},
    {"time-column", required_argument, 0, OPT_TIME_COLUMN},
    {"gyro", required_argument, 0, OPT_GYRO},
    {"fit", required_argument, 0, OPT_FIT},
    {"terms", required_argument, 0, OPT_TERMS},
    {"avar-out", required_argument, 0, OPT_AVAR_OUT},
    {"junit", required_argument, 0, OPT_JUNIT},
    {"json", no_argument, 0, OPT_JSON},
    {"plot", required_argument, 0, OPT_PLOT},
    {"typical", required_argument, 0, OPT_TYPICAL},
    {"filter", required_argument, 0, OPT_FILTER},
    {"vib-hz", required_argument, 0, OPT_VIB_HZ},
    {"speed", required_argument, 0, OPT_SPEED},
    {"fast", no_argument, 0, OPT_FAST},
    {"save", required_argument, 0, OPT_SAVE},
    {"progress", no_argument, 0, OPT_PROGRESS},
    {"decode-out", required_argument, 0, OPT_DECODE_OUT},
    {"deviation", required_argument, 0, OPT_DEVIATION},
    {"dev-out", required_argument, 0, OPT_DEV_OUT},
    {"input", required_argument, 0, OPT_INPUT},
    {"version", no_argument, 0, OPT_VERSION},
    {0, 0, 0, 0}};

void anaopts_init(struct anaopts *cf)
{
    *cf = (struct anaopts){.ready_fd = -1,
                           .idle_ms = 5000,
                           .start_ms = 30000,
                           .rcvbuf = 8 << 20,
                           .speed = 1.0,
                           .ao = {.confidence = 0.95, .bootstrap = 200}};
    input_options_default(&cf->in);
}

int anaopts_wants_fit(const struct anaopts *cf)
{
    return !cf->ao.dev_kinds || cf->has_fit || cf->has_terms || cf->scene_path || cf->has_filter ||
           cf->has_bootstrap || cf->plot || cf->junit;
}

void anaopts_free(struct anaopts *cf)
{
    free(cf->taus);
    cf->taus = NULL;
    cf->ao.taus_s = NULL;
    cf->ao.ntaus = 0;
}

int anaopts_parse(int argc, char **argv, struct anaopts *cf)
{
    static const struct cli cl = {.prog = "gyro-analyze",
                                  .shortopts = "s:i:l:r:qh",
                                  .longopts = anaopts_longopts,
                                  .version = OPT_VERSION,
                                  .usage = anaopts_usage,
                                  .option = anaopts_option,
                                  .operands = anaopts_operands,
                                  .hint = "see --help",
                                  .usage_on_error = 1};
    int rc = cli_parse(&cl, argc, argv, cf);
    if (rc == 0) {
        cf->ao.curve_confidence = cf->has_confidence ? cf->ao.confidence : 0.0;
        cf->ao.curve_only = !anaopts_wants_fit(cf);
        if (cf->has_bootstrap && cf->ao.bootstrap == 0) /* the synonym of --intervals none */
            cf->ao.intervals = ANALYZE_INTERVALS_NONE;
    }
    return rc;
}

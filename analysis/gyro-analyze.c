/*
 * gyro-analyze - the analyzer node: capture a scene's gyro frames on a CAN interface (or
 * read a candump -L log), estimate the Allan variance exactly from the integer counts,
 * fit the scene's noise terms, and check them against what the scene injected.
 *
 * Exit status: 0 every verdict passes; 1 a verdict fails or a term is unidentifiable;
 * 2 usage or scene error; 3 I/O or bus error (including a gyro with no data, and a --save
 * file that could not be written); 4 the capture was stopped by SIGINT or SIGTERM (the
 * report, marked partial, was written from what was received).
 */
#include <errno.h>
#include <math.h>
#include <getopt.h>
#include <linux/can.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "analysis/analyzer.h"
#include "core/cansock.h"
#include "core/canif.h"
#include "analysis/capture.h"
#include "analysis/decode.h"
#include "analysis/input.h"
#include "analysis/junit.h"
#include "analysis/plot.h"
#include "analysis/progress.h"
#include "analysis/savelog.h"
#include "core/j1939.h"
#include "analysis/logread.h"
#include "core/scene.h"
#include "analysis/stream.h"
#include "core/terms.h"

/* A source (socket, log) that could not be opened: exit 3, and no analysis of nothing. */
#define SOURCE_UNREADABLE 5
/* A capture stopped by SIGINT/SIGTERM: the report is partial. */
#define EXIT_STOPPED 4

static volatile sig_atomic_t stop_flag; /* the signal that stopped the capture, or 0 */

static void on_signal(int sig)
{
    stop_flag = sig;
}

struct config {
    const char *scene_path, *iface, *log, *report, *avar_out, *junit, *plot;
    const char *decode_out; /* --decode-out: the log's frames as DBC signals (decode.h) */
    const char *typical;    /* --typical FILE.ini[:GYRO] | none; NULL: the ADIS16250's */
    int json_stdout;        /* --json */
    const char *file;       /* --csv or --raw */
    const char *gyro;       /* --gyro: the scene gyro a file record is compared with */
    struct input_options in;
    double rate_hz;
    int raw; /* --raw given: --format is required */
    uint64_t seed;
    int has_seed;
    int ready_fd;
    int idle_ms, start_ms, rcvbuf;
    int quiet;
    int progress;        /* --progress: 1 forced; else on when stderr is a terminal */
    const char *save;    /* --save FILE: the live capture as a candump -L log */
    const char *partial; /* why the capture was cut short (report "partial"), or NULL */
    double speed;        /* the sender's pace (gyro-sim --speed): ARI period tau0 / speed */
    int fast;            /* the sender was unpaced: no ARI loss detection by time */
    struct analyzer_options ao;
};

static void usage(FILE *f)
{
    fprintf(f,
            "usage: gyro-analyze --scene SCENE.ini (--iface IFACE | --log FILE) [options]\n"
            "       gyro-analyze (--csv FILE | --raw FILE --format F) --rate HZ --unit U\n"
            "                    [--lsb DPS] [--column K] [--scene SCENE.ini --gyro NAME]\n"
            "  -s, --scene FILE       the scene: gyros, CAN ids, injected terms\n"
            "  -i, --iface IFACE      capture live on a SocketCAN interface (e.g. vcan0)\n"
            "  -l, --log FILE         read a can-utils log (candump -L format) instead\n"
            "      --csv FILE         one rate sample per line (or --column K), any logger\n"
            "      --raw FILE         little-endian binary samples, --format s16|s32|f32|f64\n"
            "      --rate HZ          sample rate of a --csv/--raw record\n"
            "      --unit U           deg/s, rad/s, deg/h or LSB (with --lsb DPS: deg/s per LSB)\n"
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
            "      --decode-out FILE  with --log: each frame of the scene as DBC-named signals,\n"
            "                         one line per frame (analysis/decode.h), for DBC checks\n"
            "      --junit FILE       write JUnit XML (one testcase per gyro and term) for CI\n"
            "      --json             the JSON report on stdout instead of the table\n"
            "      --filter M         characterization: the part ran SENS_AVG M (2^M taps)\n"
            "      --typical S.ini[:G] characterization: typical values beside the estimates\n"
            "                         from scene S (gyro G); 'none'; default: the ADIS16250's\n"
            "      --plot DIR         figures through gnuplot (PNG, SVG): Allan deviation with\n"
            "                         its band, fit, terms and truth; the moving average\n"
            "      --seed N           the run's seed, for the report (default: the scene's)\n"
            "      --taus GRID        tau grid: octave (default), decade (1-2-5), K/decade,\n"
            "                         all, or a list of tau in seconds (0.1,1,10); the stop is\n"
            "                         m <= n/4 (overlapping) or n/2 (non-overlapping)\n"
            "      --estimator E      overlapping (default) or non-overlapping\n"
            "      --confidence C     of the coefficient intervals (default 0.95)\n"
            "      --bootstrap R      bootstrap replicas for the intervals (default 200)\n"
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
            "exit: 0 all verdicts pass, 1 a verdict fails, 2 usage/scene error, 3 I/O or bus\n"
            "      (or --save failed), 4 stopped by SIGINT/SIGTERM (partial report written)\n"
            "examples: gyro-analyze --scene config/quick.ini --iface vcan0 --report out.json\n"
            "          gyro-analyze --csv bench.csv --rate 50 --unit deg/s --avar-out avar.csv\n");
}

#define MAX_TAUS 128

/* An explicit grid: tau values in seconds, comma separated. */
static int parse_tau_list(const char *s, struct analyzer_options *ao, double *taus)
{
    const char *p = s;
    char *end;
    size_t n = 0;

    while (*p) {
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || errno || !(v > 0.0) || !isfinite(v) || n == MAX_TAUS ||
            (*end && *end != ','))
            return -EINVAL;
        taus[n++] = v;
        p = *end ? end + 1 : end;
    }
    ao->taus_s = taus;
    ao->ntaus = n;
    return n ? 0 : -EINVAL;
}

static int parse_grid(const char *s, struct analyzer_options *ao)
{
    static double taus[MAX_TAUS];
    char *end;
    if (strchr(s, ',') || (s[0] >= '0' && s[0] <= '9' && !strchr(s, '/')))
        return parse_tau_list(s, ao, taus);
    if (strcmp(s, "octave") == 0)
        ao->grid = AVAR_GRID_OCTAVE;
    else if (strcmp(s, "decade") == 0)
        ao->grid = AVAR_GRID_DECADE;
    else if (strcmp(s, "all") == 0)
        ao->grid = AVAR_GRID_ALL;
    else {
        unsigned long k = strtoul(s, &end, 10);
        if (end == s || strcmp(end, "/decade") != 0 || k < 1 || k > 1000)
            return -EINVAL;
        ao->grid = AVAR_GRID_PER_DECADE;
        ao->per_decade = (unsigned)k;
    }
    return 0;
}

static int parse_num(const char *s, double lo, double hi, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return (end == s || *end || errno || !(*v >= lo && *v <= hi)) ? -EINVAL : 0;
}

enum {
    OPT_SEED = 256,
    OPT_GRID,
    OPT_EST,
    OPT_CONF,
    OPT_BOOT,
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
    OPT_DECODE_OUT
};

static int parse_terms(const char *s, unsigned *mask)
{
    char buf[64], *save = NULL;
    if (strlen(s) >= sizeof buf)
        return -EINVAL;
    strcpy(buf, s);
    *mask = 0;
    for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        int k = term_from_name(t);
        if (k < 0)
            return -EINVAL;
        *mask |= TERM_BIT(k);
    }
    return *mask ? 0 : -EINVAL;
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
static int parse_input_opt(int c, const char *arg, struct config *cf)
{
    double v;
    switch (c) {
    case OPT_CSV:
        cf->file = arg;
        cf->in.format = INPUT_CSV;
        return 0;
    case OPT_RAW:
        cf->file = arg;
        cf->raw = 1;
        return 0;
    case OPT_FORMAT:
        return input_parse_format(arg, &cf->in.format);
    case OPT_RATE:
        return parse_num(arg, 1e-6, 1e7, &cf->rate_hz);
    case OPT_UNIT:
        return input_parse_unit(arg, &cf->in.unit);
    case OPT_LSB:
        return parse_num(arg, 1e-12, 1e6, &cf->in.lsb_dps);
    case OPT_COLUMN:
        if (parse_num(arg, 1, 1000, &v))
            return -EINVAL;
        cf->in.column = (unsigned)v;
        return 0;
    case OPT_GYRO:
        cf->gyro = arg;
        return 0;
    default:
        return -EINVAL;
    }
}

static int parse_opt(int c, const char *arg, struct config *cf)
{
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
    case 'r':
        cf->report = arg;
        return 0;
    case 'q':
        cf->quiet = 1;
        return 0;
    case OPT_SEED:
        if (parse_num(arg, 0, 1.8e19, &v))
            return -EINVAL;
        cf->seed = strtoull(arg, NULL, 0);
        cf->has_seed = 1;
        return 0;
    case OPT_GRID:
        return parse_grid(arg, &cf->ao);
    case OPT_EST:
        if (strcmp(arg, "overlapping") == 0)
            cf->ao.est = AVAR_OVERLAPPING;
        else if (strcmp(arg, "non-overlapping") == 0)
            cf->ao.est = AVAR_NON_OVERLAPPING;
        else
            return -EINVAL;
        return 0;
    case OPT_CONF:
        return parse_num(arg, 0.5, 0.999, &cf->ao.confidence);
    case OPT_BOOT:
        if (parse_num(arg, 20, 100000, &v))
            return -EINVAL;
        cf->ao.bootstrap = (unsigned)v;
        return 0;
    case OPT_IDLE:
        if (parse_num(arg, 0.1, 86400, &v))
            return -EINVAL;
        cf->idle_ms = (int)(v * 1000);
        return 0;
    case OPT_START:
        if (parse_num(arg, 0.1, 86400, &v))
            return -EINVAL;
        cf->start_ms = (int)(v * 1000);
        return 0;
    case OPT_RCVBUF:
        if (parse_num(arg, 0, 1 << 30, &v))
            return -EINVAL;
        cf->rcvbuf = (int)v;
        return 0;
    case OPT_READY:
        if (parse_num(arg, 0, 1 << 20, &v))
            return -EINVAL;
        cf->ready_fd = (int)v;
        return 0;
    case OPT_FIT:
        return parse_fit(arg, &cf->ao.fit);
    case OPT_TERMS:
        return parse_terms(arg, &cf->ao.terms);
    case OPT_AVAR_OUT:
        cf->avar_out = arg;
        return 0;
    case OPT_DECODE_OUT:
        cf->decode_out = arg;
        return 0;
    case OPT_JUNIT:
        cf->junit = arg;
        return 0;
    case OPT_FILTER: {
        char *end;
        unsigned long fm = strtoul(arg, &end, 10);
        if (end == arg || *end || fm > 7)
            return -EINVAL;
        cf->ao.filter_m = (unsigned)fm;
        return 0;
    }
    case OPT_TYPICAL:
        cf->typical = arg;
        return 0;
    case OPT_PLOT:
        cf->plot = arg;
        return 0;
    case OPT_JSON:
        cf->json_stdout = 1;
        return 0;
    case OPT_VIB_HZ:
        return parse_num(arg, 1e-300, 1e300, &cf->ao.vib_hz);
    case OPT_SPEED:
        return parse_num(arg, 1e-3, 1e6, &cf->speed);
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
        return parse_input_opt(c, arg, cf);
    }
}

static int check_args(const struct config *cf, int extra)
{
    int sources = !!cf->iface + !!cf->log + !!cf->file;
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
    if (cf->file && cf->scene_path && !cf->gyro) {
        fprintf(stderr, "gyro-analyze: with --scene, a --csv/--raw record needs --gyro NAME\n");
        return -EINVAL;
    }
    return 0;
}

static int parse_args(int argc, char **argv, struct config *cf)
{
    static const struct option opts[] = {{"scene", required_argument, 0, 's'},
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
                                         {"version", no_argument, 0, OPT_VERSION},
                                         {0, 0, 0, 0}};
    int c;

    while ((c = getopt_long(argc, argv, "s:i:l:r:qh", opts, NULL)) != -1) {
        if (c == 'h') {
            usage(stdout);
            exit(0);
        }
        if (c == OPT_VERSION) {
            printf("gyro-analyze (gyrobench) %s\n", GB_VERSION);
            exit(0);
        }
        if (c == '?' || parse_opt(c, optarg, cf)) {
            if (c != '?')
                fprintf(stderr, "gyro-analyze: invalid value '%s' (see --help)\n", optarg);
            return -EINVAL;
        }
    }
    return check_args(cf, argc - optind);
}

static void signal_ready(int fd)
{
    if (fd < 0)
        return;
    ssize_t w = write(fd, "R", 1);
    (void)w;
    close(fd);
}

/* A warning when a real controller is not error-active (frames may be missing). */
static void check_controller(const char *iface, const struct canif_status *cs, const char *when)
{
    if (cs->state == CANIF_STATE_NA || cs->state == CANIF_ERROR_ACTIVE)
        return;
    fprintf(stderr,
            "gyro-analyze: %s: warning: controller %s %s, tx errors %u, rx errors %u (frames "
            "may be missing)\n",
            iface, canif_state_name(cs->state), when, cs->txerr, cs->rxerr);
}

/* The live capture's hooks: the --save log and the progress line. */
struct live {
    struct savelog *save; /* NULL: no --save */
    int save_err;         /* its first write error */
    struct progress *pr;  /* NULL: no progress line */
};

static int live_batch(void *arg, const struct cansock_frame *fr, int n)
{
    struct live *lv = arg;
    if (!lv->save)
        return 0;
    lv->save_err = savelog_write(lv->save, fr, n);
    return lv->save_err;
}

static int64_t mono_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (int64_t)t.tv_sec * 1000 + t.tv_nsec / 1000000;
}

static void live_tick(void *arg, const struct stream *st, const struct capture_stats *cs)
{
    struct live *lv = arg;
    if (lv->pr)
        progress_update(lv->pr, st, cs, mono_ms(), 0);
}

/* --save FILE opened before the capture. Return: 0, or SOURCE_UNREADABLE after a message. */
static int open_save(const struct config *cf, struct savelog *sl)
{
    int err = savelog_open(sl, cf->save, cf->iface);
    if (err) {
        fprintf(stderr, "gyro-analyze: %s: cannot save the capture: %s\n", cf->save,
                strerror(-err));
        return SOURCE_UNREADABLE;
    }
    return 0;
}

/* The end of the --save log: a message on a write or close error. Return: 0 or 3. */
static int close_save(struct config *cf, struct live *lv)
{
    if (!lv->save)
        return 0;
    int err = savelog_close(lv->save);
    if (lv->save_err || err) {
        fprintf(stderr,
                "gyro-analyze: %s: cannot write the saved capture: %s (capture stopped after "
                "%llu frames saved; the frames received are analyzed)\n",
                cf->save, strerror(-(lv->save_err ? lv->save_err : err)),
                (unsigned long long)lv->save->frames);
        if (lv->save_err)
            cf->partial = "save failed";
        return 3;
    }
    if (!cf->quiet)
        fprintf(stderr, "gyro-analyze: %s: %llu frames saved\n", cf->save,
                (unsigned long long)lv->save->frames);
    return 0;
}

static int capture_live(struct config *cf, const struct scene *sc, struct stream *st,
                        int64_t *drops, struct canif_status *ctrl)
{
    static struct savelog sl;
    static struct progress pr;
    const char *names[SCENE_MAX_GYROS];
    struct live lv = {0};
    struct capture_options co = {.samples = scene_record_len(sc),
                                 .idle_ms = cf->idle_ms,
                                 .start_ms = cf->start_ms,
                                 .on_batch = live_batch,
                                 .on_tick = live_tick,
                                 .arg = &lv};
    struct capture_stats cs;
    int fd, err, st_save;

    if (cf->save && open_save(cf, &sl))
        return SOURCE_UNREADABLE;
    lv.save = cf->save ? &sl : NULL;
    fd = cansock_open(cf->iface, cf->rcvbuf, true);
    if (fd < 0) {
        fprintf(stderr, "gyro-analyze: %s: cannot open CAN socket: %s%s\n", cf->iface,
                strerror(-fd), cansock_hint(fd));
        close_save(cf, &lv);
        return SOURCE_UNREADABLE;
    }
    if (canif_status(cf->iface, ctrl) == 0)
        check_controller(cf->iface, ctrl, "before the capture");
    for (size_t i = 0; i < sc->ngyros; i++)
        names[i] = sc->gyro[i].name;
    if (cf->progress || (!cf->quiet && isatty(STDERR_FILENO))) {
        progress_init(&pr, stderr, names, co.samples, mono_ms());
        lv.pr = &pr;
    }
    signal_ready(cf->ready_fd);
    err = capture_run(fd, st, &co, &stop_flag, &cs);
    *drops = cansock_drops(fd);
    cansock_close(fd);
    if (lv.pr) {
        progress_update(lv.pr, st, &cs, mono_ms(), 1);
        progress_end(lv.pr);
    }
    st_save = close_save(cf, &lv);
    if (canif_status(cf->iface, ctrl) == 0)
        check_controller(cf->iface, ctrl, "at the end of the capture");
    if (!cf->quiet)
        fprintf(stderr, "gyro-analyze: %s: %llu frames in %llu batches, ended by %s\n", cf->iface,
                (unsigned long long)cs.frames, (unsigned long long)cs.batches,
                capture_end_name(cs.end));
    if (cs.end == CAPTURE_STOPPED) {
        cf->partial = stop_flag == SIGTERM ? "SIGTERM" : "SIGINT";
        fprintf(stderr, "gyro-analyze: %s: capture stopped by %s: the report is partial\n",
                cf->iface, cf->partial);
    }
    if (err && cs.end != CAPTURE_HOOK_FAILED) {
        fprintf(stderr,
                "gyro-analyze: %s: capture failed: %s (the frames received so far "
                "are analyzed)\n",
                cf->iface, strerror(-err));
        return 3;
    }
    if (st_save)
        return st_save;
    if (cs.end == CAPTURE_STOPPED)
        return EXIT_STOPPED;
    return cs.end == CAPTURE_NO_START ? 3 : 0;
}

static int read_log(struct config *cf, struct stream *st)
{
    char err[512] = "";
    struct logread_stats ls;
    FILE *f = fopen(cf->log, "r");
    int r;

    signal_ready(cf->ready_fd);
    if (!f) {
        fprintf(stderr, "gyro-analyze: %s: %s\n", cf->log, strerror(errno));
        return SOURCE_UNREADABLE;
    }
    r = logread_stream(f, cf->log, st, &ls, err, sizeof err);
    fclose(f);
    if (!r && ls.truncated)
        fprintf(stderr,
                "gyro-analyze: %s:%llu: warning: the last line is cut (a write interrupted): "
                "left out\n",
                cf->log, (unsigned long long)ls.lines);
    if (r) {
        fprintf(stderr, "gyro-analyze: %s\n", err[0] ? err : strerror(-r));
        return r == -EINVAL ? 2 : 3;
    }
    return 0;
}

/* Raw gyros by their 11- or 29-bit id, J1939 gyros by their ARI id and axis. */
static int open_stream(const struct config *cf, const struct scene *sc, struct stream *st)
{
    /* ARI frames go out once per host read: the sender's period is the read period */
    return analyzer_stream_open(sc, st, cf->fast ? 0.0 : sc->read_tau_s / cf->speed);
}

/* The report and the curves, to the files asked for. Return: 0, or -1 after a message. */
static int write_outputs(const struct config *cf, const struct report *rep)
{
    int err;
    if (!cf->quiet && !cf->json_stdout)
        report_text(stdout, rep);
    if (cf->json_stdout && (err = report_json_write("-", rep)) != 0) {
        fprintf(stderr, "gyro-analyze: stdout: cannot write the report: %s\n", strerror(-err));
        return -1;
    }
    if (cf->plot && (err = plot_write(cf->plot, rep, getenv("GB_GNUPLOT"))) != 0) {
        fprintf(stderr, "gyro-analyze: %s: cannot draw the figures: %s%s\n", cf->plot,
                strerror(-err),
                err == -ENOENT ? " (gnuplot not found: apt-get install gnuplot-nox)" : "");
        return -1;
    }
    if (cf->junit && (err = junit_write(cf->junit, rep)) != 0) {
        fprintf(stderr, "gyro-analyze: %s: cannot write the JUnit report: %s\n", cf->junit,
                strerror(-err));
        return -1;
    }
    if (cf->report && (err = report_json_write(cf->report, rep)) != 0) {
        fprintf(stderr, "gyro-analyze: %s: cannot write the report: %s\n", cf->report,
                strerror(-err));
        return -1;
    }
    if (cf->avar_out && (err = report_avar_csv(cf->avar_out, rep)) != 0) {
        fprintf(stderr, "gyro-analyze: %s: cannot write the curves: %s\n", cf->avar_out,
                strerror(-err));
        return -1;
    }
    return 0;
}

/*
 * The typical values a characterization is set beside: --typical FILE.ini[:GYRO], none,
 * or the built-in ADIS16250 values. Return: 0, or 2 (a message was printed).
 */
static int load_typical(const struct config *cf, struct typical *t, int *use)
{
    char path[512], err[SCENE_ERR_MAX] = "";
    const char *gyro = NULL;

    *use = !cf->typical || strcmp(cf->typical, "none") != 0;
    if (!cf->typical) {
        typical_adis16250(t);
        return 0;
    }
    if (!*use)
        return 0;
    snprintf(path, sizeof path, "%s", cf->typical);
    char *colon = strrchr(path, ':');
    if (colon && strstr(colon, ".ini") == NULL) {
        *colon = '\0';
        gyro = colon + 1;
    }
    if (typical_from_scene(path, gyro, t, err, sizeof err) != 0) {
        fprintf(stderr, "gyro-analyze: --typical: %s\n", err);
        return 2;
    }
    return 0;
}

/* A gyro that could not be analyzed (no frames, too few samples) is said on stderr too. */
static void report_errors(const char *source, const struct report *rep)
{
    for (size_t i = 0; i < rep->ngyros; i++)
        if (rep->g[i].error)
            fprintf(stderr, "gyro-analyze: %s: gyro %s: %s\n", source, rep->g[i].name,
                    rep->g[i].error);
}

static int finish(struct config *cf, const struct scene *sc, struct stream *st, int64_t drops,
                  const struct canif_status *ctrl, int src_status)
{
    static struct analyzer_results res;
    struct report rep;
    char source[512];

    snprintf(source, sizeof source, "%s%s",
             cf->iface ? "" : "log:", cf->iface ? cf->iface : cf->log);
    cf->ao.source = source;
    cf->ao.seed = cf->has_seed ? cf->seed : sc->seed;
    if (stream_finish(st))
        fprintf(stderr, "gyro-analyze: out of memory while closing the stream\n");
    analyzer_run(sc, st, &cf->ao, &res, &rep);
    static struct typical typ; /* gyros without terms are characterized: typical beside */
    int use_typ = 0;
    for (size_t i = 0; i < sc->ngyros; i++)
        if (!sc->gyro[i].terms && !use_typ && load_typical(cf, &typ, &use_typ))
            return 2;
    for (size_t i = 0; use_typ && i < sc->ngyros; i++)
        if (!sc->gyro[i].terms)
            rep.g[i].typical = &typ;
    rep.drops = drops;
    rep.controller = ctrl;
    rep.partial = cf->partial;
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) == 0)
        rep.peak_rss_kib = ru.ru_maxrss; /* Linux: KiB */
    if (write_outputs(cf, &rep))
        return 3;
    report_errors(source, &rep);
    int code = analyzer_exit_code(&rep);
    return src_status && code < src_status ? src_status : code;
}

/* A record from a CSV or raw file: read, analyze, report. */
static int analyze_file(struct config *cf, const struct scene *sc)
{
    static struct analyzer_results res;
    const struct scene_gyro *g = NULL;
    struct input_record in = {0};
    struct report rep;
    char err[512] = "", source[512];
    int r;

    if (sc && !(g = scene_find_gyro_name(sc, cf->gyro))) {
        fprintf(stderr, "gyro-analyze: %s: no gyro '%s' in the scene\n", cf->scene_path, cf->gyro);
        return 2;
    }
    FILE *f = fopen(cf->file, "rb");
    if (!f) {
        fprintf(stderr, "gyro-analyze: %s: %s\n", cf->file, strerror(errno));
        return 3;
    }
    r = input_read(f, cf->file, &cf->in, &in, err, sizeof err);
    fclose(f);
    if (r) {
        fprintf(stderr, "gyro-analyze: %s\n", err[0] ? err : strerror(-r));
        return r == -EIO ? 3 : 2;
    }
    struct analyze_record rec = {.counts = in.counts,
                                 .rate = in.rate,
                                 .n = in.n,
                                 .lsb = in.lsb_dps,
                                 .tau0 = 1.0 / cf->rate_hz};
    snprintf(source, sizeof source, "%s:%s", input_format_name(cf->in.format), cf->file);
    cf->ao.source = source;
    cf->ao.seed = cf->has_seed ? cf->seed : sc ? sc->seed : 1;
    static struct typical typ;
    int use_typ = 0;
    if (!sc && load_typical(cf, &typ, &use_typ)) {
        input_record_free(&in);
        return 2;
    }
    analyzer_run_record(cf->file, &rec, sc, g, &cf->ao, &res, &rep);
    if (use_typ)
        rep.g[0].typical = &typ;
    r = write_outputs(cf, &rep) ? 3 : analyzer_exit_code(&rep);
    report_errors(source, &rep);
    input_record_free(&in);
    return r;
}

/* --decode-out: the log's frames as DBC signals. Return: 0, or -1 after a message. */
static int write_decode(const struct config *cf, const struct scene *sc)
{
    char err[512] = "";
    FILE *in = fopen(cf->log, "r"), *out = in ? fopen(cf->decode_out, "w") : NULL;
    int rc = in && out ? decode_log(sc, in, cf->log, out, err, sizeof err) : -errno;

    if (out && fclose(out) && !rc)
        rc = -EIO;
    if (in)
        fclose(in);
    if (rc)
        fprintf(stderr, "gyro-analyze: %s\n", err[0] ? err : strerror(-rc));
    return rc ? -1 : 0;
}

/* A stream of CAN frames, live or from a log. */
static int analyze_bus(struct config *cf, const struct scene *sc)
{
    static struct stream st;
    struct canif_status ctrl = {.state = CANIF_STATE_NA};
    int64_t drops = -1;
    int status;

    if (open_stream(cf, sc, &st)) {
        fprintf(stderr, "gyro-analyze: %s: cannot set up the stream\n", cf->scene_path);
        return 2;
    }
    if (cf->decode_out && write_decode(cf, sc))
        return 3;
    status = cf->iface ? capture_live(cf, sc, &st, &drops, &ctrl) : read_log(cf, &st);
    if (status == SOURCE_UNREADABLE)
        status = 3; /* nothing was read: nothing to analyze */
    else if (status != 2)
        status = finish(cf, sc, &st, drops, cf->iface ? &ctrl : NULL, status);
    stream_free(&st);
    return status;
}

int main(int argc, char **argv)
{
    static struct scene sc;
    struct config cf = {.ready_fd = -1,
                        .idle_ms = 5000,
                        .start_ms = 30000,
                        .rcvbuf = 8 << 20,
                        .speed = 1.0,
                        .ao = {.confidence = 0.95, .bootstrap = 200}};
    char err[SCENE_ERR_MAX];

    gsl_set_error_handler_off();
    input_options_default(&cf.in);
    if (parse_args(argc, argv, &cf)) {
        usage(stderr);
        return 2;
    }
    if (cf.scene_path && scene_load(cf.scene_path, &sc, err, sizeof err)) {
        fprintf(stderr, "gyro-analyze: %s\n", err);
        return 2;
    }
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    if (cf.file)
        return analyze_file(&cf, cf.scene_path ? &sc : NULL);
    return analyze_bus(&cf, &sc);
}

/*
 * gyro-analyze - the analyzer node: capture a scene's gyro frames on a CAN interface (or
 * read a candump -L log), estimate the Allan variance exactly from the integer counts,
 * fit the scene's noise terms, and check them against what the scene injected.
 *
 * Exit status: 0 every verdict passes; 1 a verdict fails or a term is unidentifiable, or a
 * coefficient fit failed (its curve and tables written);
 * 2 usage or scene error; 3 I/O or bus error (including a gyro with no data, and a --save
 * file that could not be written, an output path refused: a link, a missing directory,
 * checked before the work); 4 stopped by SIGINT or SIGTERM: the capture or the reading of a
 * --log (what was read is analyzed, the report marked partial), the analysis (the
 * bootstrap stops between replicas; the report is partial, its cut gyros without a
 * verdict), or the reading of a --csv/--raw record (nothing analyzed, no report); 5 not
 * judged: estimates only (--intervals none) of a record with injected values, neither
 * pass nor fail.
 *
 * Environment: GB_GNUPLOT (plot.h); GB_PHASE_MARKS=1 prints "gyro-analyze: phase: reading"
 * and "gyro-analyze: phase: analysis" on stderr as those phases begin, the signal handlers
 * in place: a test waits for the mark before it signals, so that the signal cannot come
 * before (or after) the phase it means (tests/integration/test_hostile_files.sh).
 */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "analysis/anaopts.h"
#include "analysis/analyzer.h"
#include "core/cli.h"
#include "core/canif.h"
#include "analysis/capture.h"
#include "analysis/decode.h"
#include "analysis/input.h"
#include "analysis/junit.h"
#include "analysis/plot.h"
#include "analysis/taugrid.h"
#include "analysis/logread.h"
#include "core/scene.h"
#include "analysis/stream.h"
#include "core/infile.h"
#include "core/outfile.h"
#include "core/terms.h"

static volatile sig_atomic_t stop_flag;     /* the signal that stopped the capture or the
                                                reading, or 0 */
static volatile sig_atomic_t analysis_stop; /* a signal during the analysis, or 0 */
static volatile sig_atomic_t analyzing;     /* 1 while analyzer_run*() runs */

/* A signal stops the phase it arrives in: the capture or reading (what was read is then
 * analyzed, the report partial), or the analysis (the bootstrap stops between replicas). */
static void on_signal(int sig)
{
    if (analyzing)
        analysis_stop = sig;
    else
        stop_flag = sig;
}

/* A phase begins: its mark on stderr when GB_PHASE_MARKS is 1 (above). */
static void phase_mark(const char *phase)
{
    const char *e = getenv("GB_PHASE_MARKS");

    if (e && strcmp(e, "1") == 0) {
        fprintf(stderr, "gyro-analyze: phase: %s\n", phase);
        fflush(stderr);
    }
}

static const char *signal_name(int sig)
{
    return sig == SIGTERM ? "SIGTERM" : "SIGINT";
}

/* The --log into @st; *@partial set when a signal stopped the reading. Return: 0, 2, 3,
 * CAPTURE_UNREADABLE, or CAPTURE_PARTIAL (stopped: what was read is analyzed). */
static int read_log(struct anaopts *cf, struct stream *st, const char **partial, char *note,
                    size_t notesz)
{
    char err[512] = "";
    struct logread_stats ls;
    FILE *f;
    int r = infile_open(cf->log, &f); /* a regular file: a FIFO or /dev/zero is refused */

    capture_ready(cf->ready_fd);
    if (r) {
        fprintf(stderr, "gyro-analyze: %s: %s\n", cf->log, infile_strerror(cf->log, r));
        return CAPTURE_UNREADABLE;
    }
    phase_mark("reading");
    r = logread_stream_until(f, cf->log, st, &ls, &stop_flag, err, sizeof err);
    fclose(f);
    if (r == -EINTR) {
        *partial =
            stop_flag == SIGTERM ? "SIGTERM while reading the log" : "SIGINT while reading the log";
        fprintf(stderr,
                "gyro-analyze: %s:%llu: reading stopped by %s: the report is partial (the "
                "lines before are analyzed)\n",
                cf->log, (unsigned long long)ls.lines + 1, signal_name(stop_flag));
        return CAPTURE_PARTIAL;
    }
    if (!r && ls.truncated)
        fprintf(stderr,
                "gyro-analyze: %s:%llu: warning: the last line is cut (a write interrupted): "
                "left out\n",
                cf->log, (unsigned long long)ls.lines);
    if (logread_ts_note(cf->log, &ls, note, notesz))
        fprintf(stderr, "gyro-analyze: warning: %s\n", note);
    if (r) {
        fprintf(stderr, "gyro-analyze: %s\n", err[0] ? err : strerror(-r));
        return r == -EINVAL ? 2 : 3;
    }
    return 0;
}

/* Raw gyros by their 11- or 29-bit id, J1939 gyros by their ARI id and axis. */
static int open_stream(const struct anaopts *cf, const struct scene *sc, struct stream *st)
{
    /* ARI frames go out once per host read: the sender's period is the read period */
    return analyzer_stream_open(sc, st, cf->fast ? 0.0 : sc->read_tau_s / cf->speed);
}

/* --dev-out: every gyro's deviation tables as CSV. Return: 0 or -errno. */
static int write_tables(const char *path, const struct report *rep)
{
    const char *names[STREAM_MAX_GYROS];
    const struct devtable *tables[STREAM_MAX_GYROS];
    for (size_t i = 0; i < rep->ngyros; i++) {
        names[i] = rep->g[i].name;
        tables[i] = rep->g[i].table;
    }
    return devtable_csv_write(path, names, tables, rep->ngyros, rep->unit ? rep->unit : "deg/s");
}

/* The report and the curves, to the files asked for. Return: 0, or -1 after a message. */
static int write_outputs(const struct anaopts *cf, const struct report *rep)
{
    int err;
    if (!cf->quiet && !cf->json_stdout)
        report_text(stdout, rep);
    if (cf->json_stdout && (err = report_json_write("-", rep)) != 0) {
        fprintf(stderr, "gyro-analyze: stdout: cannot write the report: %s\n", strerror(-err));
        return -1;
    }
    if (cf->plot && (err = plot_write(cf->plot, rep, getenv("GB_GNUPLOT"))) != 0) {
        int gp = err == -ENOENT && access(cf->plot, F_OK) == 0; /* else: the directory */
        fprintf(stderr, "gyro-analyze: %s: cannot draw the figures: %s\n", cf->plot,
                gp ? "gnuplot not found: apt-get install gnuplot-nox" : outfile_strerror(err));
        return -1;
    }
    if (cf->junit && (err = junit_write(cf->junit, rep)) != 0) {
        fprintf(stderr, "gyro-analyze: %s: cannot write the JUnit report: %s\n", cf->junit,
                outfile_strerror(err));
        return -1;
    }
    if (cf->report && (err = report_json_write(cf->report, rep)) != 0) {
        fprintf(stderr, "gyro-analyze: %s: cannot write the report: %s\n", cf->report,
                outfile_strerror(err));
        return -1;
    }
    if (cf->dev_out && (err = write_tables(cf->dev_out, rep)) != 0) {
        fprintf(stderr, "gyro-analyze: %s: cannot write the deviation tables: %s\n", cf->dev_out,
                outfile_strerror(err));
        return -1;
    }
    if (cf->avar_out && (err = report_avar_csv(cf->avar_out, rep)) != 0) {
        fprintf(stderr, "gyro-analyze: %s: cannot write the curves: %s\n", cf->avar_out,
                outfile_strerror(err));
        return -1;
    }
    return 0;
}

/* One output option's path, checked before the work. Return: 0, or -1 after a message. */
static int check_output(const char *opt, const char *path, int is_dir)
{
    int err = !path ? 0 : is_dir ? outfile_check_dir(path) : outfile_check(path);
    if (err)
        fprintf(stderr, "gyro-analyze: %s %s: cannot write there: %s%s\n", opt, path,
                err == -ENOENT ? "the directory does not exist" : outfile_strerror(err),
                " (checked before the analysis: nothing was done)");
    return err ? -1 : 0;
}

/* Every output path, before reading or capturing anything. Return: 0, or 3 (a message). */
static int check_outputs(const struct anaopts *cf)
{
    return check_output("--report", cf->report, 0) || check_output("--junit", cf->junit, 0) ||
                   check_output("--avar-out", cf->avar_out, 0) ||
                   check_output("--dev-out", cf->dev_out, 0) ||
                   check_output("--decode-out", cf->decode_out, 0) ||
                   check_output("--save", cf->save, 0) || check_output("--plot", cf->plot, 1)
               ? 3
               : 0;
}

/* A dimensionless record: --unit 1, or phase (time error: fractional frequency). */
static int dimensionless(const struct anaopts *cf)
{
    return cf->file && (cf->in.unit == INPUT_ONE || cf->input_kind == ANAOPTS_INPUT_PHASE);
}

/*
 * The typical values a characterization is set beside: --typical FILE.ini[:GYRO], none,
 * or the built-in ADIS16250 values. Return: 0, or 2 (a message was printed).
 */
static int load_typical(const struct anaopts *cf, struct typical *t, int *use)
{
    char path[512], err[SCENE_ERR_MAX] = "";
    const char *gyro = NULL;

    *use = !cf->typical || strcmp(cf->typical, "none") != 0;
    if (!cf->typical && dimensionless(cf)) {
        *use = 0; /* no gyro's typical values beside a dimensionless record */
        return 0;
    }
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
    char note[512];
    for (size_t i = 0; i < rep->ngyros; i++) {
        const struct report_gyro *g = &rep->g[i];
        if (g->error)
            fprintf(stderr, "gyro-analyze: %s: gyro %s: %s\n", source, g->name, g->error);
        if (g->warning)
            fprintf(stderr, "gyro-analyze: %s: gyro %s: warning: %s\n", source, g->name,
                    g->warning);
        if (g->table && devtable_note_text(g->table, note, sizeof note)[0])
            fprintf(stderr, "gyro-analyze: %s: gyro %s: warning: tables: %s\n", source, g->name,
                    note);
        if (g->ar && taugrid_note_text(&g->ar->grid, g->tau0, note, sizeof note)[0])
            fprintf(stderr, "gyro-analyze: %s: gyro %s: warning: --taus: %s\n", source, g->name,
                    note);
    }
}

/* The analysis phase begins: a signal now stops the bootstrap (between replicas). */
static void analysis_begin(struct anaopts *cf)
{
    cf->ao.stop = &analysis_stop;
    analyzing = 1;
    phase_mark("analysis");
}

/* The analysis phase ends. Return: the partial reason when a signal cut it, else NULL. */
static const char *analysis_end(void)
{
    analyzing = 0;
    if (!analysis_stop)
        return NULL;
    fprintf(stderr,
            "gyro-analyze: analysis stopped by %s: the bootstrap was cut short, the report is "
            "partial (no verdict for the gyros it stopped)\n",
            signal_name(analysis_stop));
    return analysis_stop == SIGTERM ? "SIGTERM during the analysis" : "SIGINT during the analysis";
}

/*
 * The analysis of the frames in @st, live (@cr: what the capture left) or from a log (@cr
 * NULL; @partial: why the reading was cut short, or NULL), and its outputs.
 * Return: the exit status, at least @src_status's.
 */
static int finish(struct anaopts *cf, const struct scene *sc, struct stream *st,
                  const struct capture_result *cr, const char *partial, const char *note,
                  int src_status)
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
    analysis_begin(cf);
    analyzer_run(sc, st, &cf->ao, &res, &rep);
    const char *cut = analysis_end();
    static struct typical typ; /* gyros without terms are characterized: typical beside */
    int use_typ = 0;
    for (size_t i = 0; i < sc->ngyros; i++)
        if (!sc->gyro[i].terms && !use_typ && load_typical(cf, &typ, &use_typ))
            return 2;
    for (size_t i = 0; use_typ && i < sc->ngyros; i++)
        if (!sc->gyro[i].terms)
            rep.g[i].typical = &typ;
    rep.drops = cr ? cr->drops : -1;
    rep.controller = cr ? &cr->ctrl : NULL;
    rep.partial = cr ? cr->partial : partial;
    rep.log_note = note;
    if (!rep.partial && st->ended && st->end.stopped) /* the end-of-run frame says so */
        rep.partial = "the simulator was stopped";
    if (cut) { /* the latest cut is named */
        rep.partial = cut;
        src_status = CAPTURE_PARTIAL;
    }
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru) == 0)
        rep.peak_rss_kib = ru.ru_maxrss; /* Linux: KiB */
    if (write_outputs(cf, &rep))
        return 3;
    report_errors(source, &rep);
    analyzer_results_free(&res);
    int code = analyzer_exit_code(&rep);
    /* 3 and 4 win over 0, 1 and 5 (not judged: no verdict to keep) */
    return src_status && (code < src_status || code == ANALYZER_EXIT_NOT_JUDGED) ? src_status
                                                                                 : code;
}

/* What the reader chose and found, when there is something to say: lost samples, a
 * time column, a column chosen by the reader (input.h). */
static void file_note(const struct anaopts *cf, const struct input_record *in)
{
    int chosen = !cf->in.column && !cf->in.column_name && in->column > 1;

    if (cf->in.format != INPUT_CSV || !(in->missing || in->time_column || chosen))
        return;
    fprintf(stderr, "gyro-analyze: %s: rate column %u%s%s%s", cf->file, in->column,
            in->column_name[0] ? " '" : "", in->column_name, in->column_name[0] ? "'" : "");
    if (in->time_column)
        fprintf(stderr, ", time column %u '%s'%s", in->time_column, in->time_name,
                cf->rate_hz > 0.0 ? "" : " (not checked: no --rate)");
    fprintf(stderr, "; %zu samples, %llu lost: %llu missing values, %llu in %llu time gaps\n",
            in->n, (unsigned long long)in->missing, (unsigned long long)in->missing_values,
            (unsigned long long)(in->missing - in->missing_values),
            (unsigned long long)in->time_gaps);
}

/* A record from a CSV or raw file: read, analyze, report. */
static int analyze_file(struct anaopts *cf, const struct scene *sc)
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
    FILE *f;
    if ((r = infile_open(cf->file, &f)) != 0) {
        fprintf(stderr, "gyro-analyze: %s: %s\n", cf->file, infile_strerror(cf->file, r));
        return 3;
    }
    cf->in.stop = &stop_flag;
    cf->in.any_magnitude = cf->input_kind != ANAOPTS_INPUT_RATE || cf->in.unit == INPUT_ONE;
    if (g) /* a rate beyond the scene gyro's saturation is absurd for it */
        cf->in.max_dps = (g->sat_counts + 0.5) * g->lsb_dps;
    phase_mark("reading");
    r = input_read(f, cf->file, &cf->in, &in, err, sizeof err);
    fclose(f);
    if (r == -EINTR) { /* nothing is kept of a record cut short: no report */
        fprintf(stderr, "gyro-analyze: %s (%s): nothing analyzed, no report written\n", err,
                signal_name(stop_flag));
        return CAPTURE_PARTIAL;
    }
    if (r) {
        fprintf(stderr, "gyro-analyze: %s\n", err[0] ? err : strerror(-r));
        return r == -EIO ? 3 : 2;
    }
    file_note(cf, &in);
    double *phase = NULL;
    size_t n_phase = 0;
    if (cf->input_kind != ANAOPTS_INPUT_RATE &&
        (r = input_phase_to_rate(&in, 1.0 / cf->rate_hz, &phase, &n_phase)) != 0) {
        fprintf(stderr, "gyro-analyze: %s: %s\n", cf->file,
                r == -EDOM ? "an angle or phase record needs 2 points at least" : strerror(-r));
        input_record_free(&in);
        return r == -EDOM ? 2 : 3;
    }
    cf->ao.phase = phase;
    cf->ao.n_phase = n_phase;
    if (in.warning[0])
        fprintf(stderr, "gyro-analyze: %s: warning: %s\n", cf->file, in.warning);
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
        free(phase);
        return 2;
    }
    analysis_begin(cf);
    analyzer_run_record(cf->file, &rec, sc, g, &cf->ao, &res, &rep);
    const char *cut = analysis_end();
    if (use_typ)
        rep.g[0].typical = &typ;
    rep.partial = cut;
    rep.unit = dimensionless(cf) ? "1" : "deg/s";
    r = write_outputs(cf, &rep) ? 3 : cut ? CAPTURE_PARTIAL : analyzer_exit_code(&rep);
    report_errors(source, &rep);
    analyzer_results_free(&res);
    input_record_free(&in);
    free(phase);
    return r;
}

/* --decode-out: the log's frames as DBC signals. Return: 0, or -1 after a message. */
static int write_decode(const struct anaopts *cf, const struct scene *sc)
{
    char err[512] = "";
    struct outfile of;
    FILE *in;
    int rc = infile_open(cf->log, &in);

    if (rc) {
        fprintf(stderr, "gyro-analyze: %s: %s\n", cf->log, infile_strerror(cf->log, rc));
        return -1;
    }
    if ((rc = outfile_open(&of, cf->decode_out)) == 0) {
        rc = decode_log(sc, in, cf->log, of.f, err, sizeof err);
        if (rc)
            rc = outfile_fail(&of, rc);
        else
            rc = outfile_commit(&of);
    }
    fclose(in);
    if (rc && err[0])
        fprintf(stderr, "gyro-analyze: %s\n", err);
    else if (rc)
        fprintf(stderr, "gyro-analyze: %s: %s\n", cf->decode_out, outfile_strerror(rc));
    return rc ? -1 : 0;
}

/* A live capture's settings from the options. */
static struct capture_live_options live_options(const struct anaopts *cf)
{
    return (struct capture_live_options){.iface = cf->iface,
                                         .rcvbuf = cf->rcvbuf,
                                         .ready_fd = cf->ready_fd,
                                         .idle_ms = cf->idle_ms,
                                         .start_ms = cf->start_ms,
                                         .save = cf->save,
                                         .progress = cf->progress,
                                         .quiet = cf->quiet};
}

/* A stream of CAN frames, live or from a log. */
static int analyze_bus(struct anaopts *cf, const struct scene *sc)
{
    static struct stream st;
    struct capture_result cr = {.drops = -1, .ctrl = {.state = CANIF_STATE_NA}};
    const char *partial = NULL;
    static char note[512];
    int status;

    if (open_stream(cf, sc, &st)) {
        fprintf(stderr, "gyro-analyze: %s: cannot set up the stream\n", cf->scene_path);
        return 2;
    }
    if (cf->decode_out && write_decode(cf, sc)) {
        status = 3;
        goto out_free_stream;
    }
    if (cf->iface) {
        struct capture_live_options lo = live_options(cf);
        status = capture_live(&lo, sc, &st, &stop_flag, &cr);
    } else {
        status = read_log(cf, &st, &partial, note, sizeof note);
    }
    if (status == CAPTURE_UNREADABLE)
        status = 3; /* nothing was read: nothing to analyze */
    else if (status != 2)
        status = finish(cf, sc, &st, cf->iface ? &cr : NULL, partial, note, status);
out_free_stream:
    stream_free(&st);
    return status;
}

/* The run after the options: the scene, the output paths, the record or the bus. */
static int run(struct anaopts *cf, struct scene *sc)
{
    char err[SCENE_ERR_MAX];
    int rc;

    if (cf->scene_path && scene_load(cf->scene_path, sc, err, sizeof err)) {
        fprintf(stderr, "gyro-analyze: %s\n", err);
        return 2;
    }
    if (cf->scene_path && anaopts_check_scene(cf, sc)) {
        anaopts_usage(stderr);
        return 2;
    }
    if ((rc = check_outputs(cf)) != 0)
        return rc;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    if (cf->file)
        return analyze_file(cf, cf->scene_path ? sc : NULL);
    return analyze_bus(cf, sc);
}

int main(int argc, char **argv)
{
    static struct scene sc;
    static struct anaopts cf;

    gsl_set_error_handler_off();
    anaopts_init(&cf);
    int rc = anaopts_parse(argc, argv, &cf);
    if (!rc)
        rc = run(&cf, &sc);
    else
        rc = cli_exit_status(rc);
    anaopts_free(&cf);
    return rc;
}

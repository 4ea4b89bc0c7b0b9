/*
 * gyro-sim - the simulator node: a scene's ADIS16250 gyros as raw-mirror CAN frames (or
 * SAE J1939 ARI messages for format = j1939 gyros, simrun.h), paced in real time on a SocketCAN
 * interface, sent as fast as the bus takes them, or written as a candump -L log.
 *
 * Before sending on a bus it checks the scene's worst-case bus load (busload.h) at
 * --bitrate (default: the scene's bitrate) and refuses a scene that does not fit (exit
 * 2, naming the scene, the load and what would fit); a log (--out) is never refused.
 *
 * Frames go out at the scene's read_rate (one per read and gyro, readout.h); the log's
 * timestamps and the pacing deadlines are the read instants k / read_rate; the end-of-run
 * frame carries the number of reads.
 *
 * Exit status: 0 done; 2 usage or scene error (a scene too heavy for the bus too);
 * 3 I/O or bus error.
 *
 * --fault SPEC (fault.h) injects seeded faults into the frames of each read before they
 * are sent; what was injected is counted in the summary ("faults injected: ...").
 */
#include <errno.h>
#include <linux/can.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_errno.h>

#include "core/busload.h"
#include "core/cli.h"
#include "core/canif.h"
#include "core/canlog.h"
#include "core/cansock.h"
#include "sim/fault.h"
#include "core/j1939.h"
#include "core/scene.h"
#include "sim/pacing.h"
#include "sim/simrun.h"
#include "sim/simopts.h"
#include "core/outfile.h"
#include "sim/sink.h"
#include "core/units.h"

#define TRUTH_HEADER SIMOPTS_TRUTH_COLUMNS "\n"

static volatile sig_atomic_t stop_flag;

static void on_signal(int sig)
{
    (void)sig;
    stop_flag = 1;
}

/* One line per gyro of read k into the --truth file: the internal sample it returned. */
static int truth_put(FILE *f, const struct scene *sc, const struct simrun *r, uint64_t k,
                     const struct frame_raw *raw)
{
    for (size_t i = 0; f && i < sc->ngyros; i++) {
        struct simrun_truth t;
        simrun_truth(r, i, &t);
        fprintf(f, "%" PRIu64 ",%.9f,%s,%.10g,%.10g", k, (double)k * sc->read_tau_s,
                sc->gyro[i].name, t.true_dps, t.bias_dps);
        for (int j = 0; j < TERM_COUNT; j++)
            fprintf(f, ",%.10g", t.part[j]);
        fprintf(f, ",%.10g,%d,%" PRIu64 ",%d\n", t.input_dps, t.counts, simrun_index(r) - 1,
                (raw[i].gyro_out & FRAME_WORD_ND) != 0);
    }
    return f && ferror(f) ? -EIO : 0;
}

/* The --truth file with its header into @of. Return: 0, or -1 after a message. */
static int open_truth(const char *path, struct outfile *of)
{
    int err = outfile_open(of, path);
    if (err) {
        fprintf(stderr, "gyro-sim: %s: %s\n", path, outfile_strerror(err));
        return -1;
    }
    fputs(TRUTH_HEADER, of->f);
    return 0;
}

/*
 * Send the @n frames of read @k, through the fault injector @fi when there is one (@last:
 * after the last read, the frames it still holds back; @fr and @n unused).
 */
static int send_read(struct sink *s, struct fault *fi, uint64_t k, const struct simrun_frame *fr,
                     size_t n, bool last)
{
    static struct simrun_frame out[FAULT_OUT_MAX(SCENE_MAX_GYROS)];
    int err = 0;

    if (fi && last)
        fault_flush(fi, out, &n);
    else if (fi)
        err = fault_apply(fi, k, fr, n, out, &n);
    if (fi)
        fr = out;
    for (size_t i = 0; i < n && !err; i++)
        err = sink_put(s, &fr[i], k);
    return err;
}

static int run(const struct simopts *cf, const struct scene *sc, struct simrun *r, struct sink *s,
               struct pacing *pc, FILE *truth, struct fault *fi)
{
    struct simrun_frame fr[SIMRUN_FRAMES_MAX];
    struct frame_raw raw[SCENE_MAX_GYROS];
    size_t nfr = 0;
    int err = 0;

    pacing_init(pc, sc->read_tau_s / (cf->speed > 0 ? cf->speed : 1.0)); /* one deadline per read */
    for (uint64_t k = 0; !stop_flag && simrun_step_frames(r, fr, &nfr, raw) == 0; k++) {
        if (!s->log && !cf->fast)
            while (pacing_wait(pc, k) == -EINTR && !stop_flag)
                ;
        err = send_read(s, fi, k, fr, nfr, false);
        if (!err && !cf->fast)
            err = sink_flush(s); /* paced: the frames due now; --fast: full batches only */
        if (!err)
            err = truth_put(truth, sc, r, k, raw);
        if (err)
            return err;
    }
    err = fi ? send_read(s, fi, simrun_reads(r), fr, 0, true) : 0; /* frames held back */
    if (err)
        return err;
    if (!cf->no_end) {
        fr[0] = (struct simrun_frame){.id = sc->end_id, .len = FRAME_DLC};
        simrun_end_frame(r, fr[0].data);
        err = sink_put(s, &fr[0], simrun_reads(r));
    }
    return err ? err : sink_flush(s);
}

/*
 * The bit rate of the load check, and where it came from (written to @why): --bitrate,
 * else the interface's configured bit rate (libsocketcan, a real controller), else the
 * scene's (a virtual bus, or a log).
 */
static double bus_bitrate(const struct simopts *cf, const struct scene *sc, char *why, size_t size)
{
    uint32_t bps;

    if (cf->bitrate > 0) {
        snprintf(why, size, "--bitrate");
        return cf->bitrate;
    }
    if (cf->iface && canif_bitrate(cf->iface, &bps) == 0) {
        snprintf(why, size, "%s's controller", cf->iface);
        return (double)bps;
    }
    snprintf(why, size, "the scene%s", cf->iface ? ", the interface has no bit timing" : "");
    return sc->bitrate_bps;
}

/*
 * The bus budget: the scene's worst-case load at the bus bit rate. Refuses (2) a scene
 * that does not fit when sending on a bus; with a log only says so. The one-line budget
 * goes to @line for the summary.
 */
static int check_bus(const struct simopts *cf, const struct scene *sc, char *line, size_t size)
{
    char msg[BUSLOAD_MSG_MAX], why[64];
    struct busload_result bl;
    double bitrate = bus_bitrate(cf, sc, why, sizeof why);

    if (busload_scene(sc, bitrate, &bl)) {
        fprintf(stderr, "gyro-sim: %s: no bus budget at %g bit/s\n", cf->scene_path, bitrate);
        return 2;
    }
    busload_format(&bl, line, size);
    size_t len = strlen(line);
    snprintf(line + len, size - len, " (bit rate from %s)", why);
    if (busload_fits(&bl, msg, sizeof msg))
        return 0;
    if (cf->out) {
        size_t n = strlen(line);
        snprintf(line + n, size - n, "; over the %g %% limit (not refused for a log)",
                 100.0 * BUSLOAD_LIMIT);
        return 0;
    }
    if (!cf->quiet)
        fprintf(stderr, "gyro-sim: %s\n", line);
    fprintf(stderr, "gyro-sim: %s: refused: %s\n", cf->scene_path, msg);
    return 2;
}

/*
 * The fault injector of --fault, or NULL (none asked, or an error: *@bad set, a message
 * printed). The stuck gyro must be a raw-format gyro of the scene.
 */
static struct fault *make_faults(struct simopts *cf, const struct scene *sc, uint64_t seed,
                                 int *bad)
{
    uint32_t ids[SCENE_MAX_GYROS + 1];
    size_t n = 0;
    struct fault *fi;

    *bad = 0;
    if (!fault_active(&cf->fault))
        return NULL;
    for (size_t i = 0; i < sc->ngyros; i++) {
        if (sc->gyro[i].format != SCENE_FMT_RAW)
            continue;
        ids[n++] = sc->gyro[i].can_id;
        if (!strcmp(sc->gyro[i].name, cf->fault.stuck_gyro))
            cf->fault.stuck_id = sc->gyro[i].can_id;
    }
    ids[n++] = sc->end_id;
    if (cf->fault.stuck_gyro[0] && !cf->fault.stuck_id) {
        fprintf(stderr, "gyro-sim: --fault stuck=%s: no raw-format gyro of that name in %s\n",
                cf->fault.stuck_gyro, cf->scene_path);
        *bad = 1;
        return NULL;
    }
    fi = fault_create(&cf->fault, seed, sc->reads, ids, n);
    if (!fi) {
        fprintf(stderr, "gyro-sim: --fault: %s\n", strerror(errno));
        *bad = 1;
    }
    return fi;
}

/* J1939 ARI goes out once per internal sample: say when that is not the PGN's 10 ms. */
static void note_ari_rate(const struct scene *sc)
{
    struct scene_ari ari[SCENE_MAX_GYROS];
    size_t n = scene_ari_messages(sc, ari);

    if (n && fabs(sc->tau0_s - J1939_ARI_PERIOD_MS * 1e-3) > 1e-9)
        fprintf(stderr,
                "gyro-sim: note: %zu J1939 ARI message%s every %.6g ms (one per sample); the "
                "PGN's nominal period is %u ms (100 Hz)\n",
                n, n == 1 ? "" : "s", 1e3 * sc->tau0_s, J1939_ARI_PERIOD_MS);
}

/* What the run is, on stderr (not with --quiet): scene, seed, reads, bus budget, ARI. */
static void announce(const struct simopts *cf, const struct scene *sc, uint64_t seed,
                     const char *busline)
{
    if (cf->quiet)
        return;
    fprintf(stderr,
            "gyro-sim: scene %s, seed %" PRIu64 ", %zu gyros, %" PRIu64
            " samples each at %.6g Hz -> %s (%s)\n",
            sc->name, seed, sc->ngyros, sc->samples, sc->rate_hz, cf->iface ? cf->iface : cf->out,
            cf->out    ? "log"
            : cf->fast ? "fast"
                       : "paced");
    if (sc->read_rate_hz != sc->rate_hz)
        fprintf(stderr, "gyro-sim: host reads at %.6g Hz: %" PRIu64 " reads (frames) per gyro\n",
                sc->read_rate_hz, sc->reads);
    fprintf(stderr, "gyro-sim: %s\n", busline);
    note_ari_rate(sc);
}

/* What was sent, on stderr: frames, pacing lateness, faults injected (not with --quiet). */
static void summarize(const struct simopts *cf, const struct simrun *r, const struct sink *s,
                      const struct pacing *pc, const struct fault *fi)
{
    if (!cf->quiet)
        fprintf(stderr,
                "gyro-sim: sent %" PRIu64 " frames (%" PRIu64 " reads of %" PRIu64
                " samples per gyro), %" PRIu64 " ENOBUFS retries%s\n",
                s->frames, simrun_reads(r), simrun_index(r), s->retries,
                stop_flag ? ", stopped by signal" : "");
    if (!cf->quiet && s->calls)
        fprintf(stderr, "gyro-sim: %" PRIu64 " send system calls, %.1f frames per call\n", s->calls,
                (double)s->frames / (double)s->calls);
    if (!cf->quiet && pc->count)
        fprintf(stderr,
                "gyro-sim: pacing lateness over %" PRIu64 " deadlines (histogram bins of 9 %%): "
                "p50 %.2g ms, p99 %.2g ms, p99.9 %.2g ms, max %.3g ms; %" PRIu64
                " later than 1 ms\n",
                pc->count, 1e3 * pacing_percentile(pc, 0.5), 1e3 * pacing_percentile(pc, 0.99),
                1e3 * pacing_percentile(pc, 0.999), 1e3 * pc->max_s, pc->late_1ms);
    if (fi) {
        char line[FAULT_ERR_MSG];
        fault_format_counts(fault_counts(fi), line, sizeof line);
        if (!cf->quiet)
            fprintf(stderr, "gyro-sim: faults injected: %s\n", line);
    }
}

/*
 * Every gyro whose device clipped samples, on stderr (also with --quiet: the analyzer
 * drops them as missing, and a record mostly clipped says nothing about the noise).
 */
static void warn_saturation(const struct scene *sc, const struct simrun *r)
{
    uint64_t n = simrun_index(r);

    for (size_t i = 0; i < sc->ngyros && n > 0; i++) {
        uint64_t s = simrun_saturated(r, i);
        if (s)
            fprintf(stderr,
                    "gyro-sim: warning: gyro %s: %" PRIu64 " of %" PRIu64
                    " samples (%.3g %%) saturated (over range, |rate| beyond %.6g deg/s): "
                    "the analyzer leaves them out\n",
                    sc->gyro[i].name, s, n, 100.0 * (double)s / (double)n,
                    sc->gyro[i].sat_counts * sc->gyro[i].lsb_dps);
    }
}

/*
 * Before a paced run (it lasts the scene's duration): every gyro whose rate without noise
 * (bias, rate ramp, profile) will go beyond its range, when and how much of the run, on
 * stderr (also with --quiet). An unpaced run says what saturated when it ends, at once.
 */
static void forecast_saturation(const struct simopts *cf, const struct scene *sc,
                                const struct simrun *r)
{
    struct simrun_forecast fc;

    for (size_t i = 0; cf->iface && !cf->fast && i < sc->ngyros; i++)
        if (simrun_forecast(r, i, &fc))
            fprintf(stderr,
                    "gyro-sim: warning: gyro %s will saturate from t = %.6g s of the %.6g s run "
                    "(bias, rate ramp and profile give %.6g deg/s there, beyond its range of "
                    "%.6g deg/s; %.3g %% of the run): the analyzer leaves those samples out\n",
                    sc->gyro[i].name, fc.first_s, sc->duration_s, fc.rate_dps, fc.range_dps,
                    100.0 * fc.share);
}

/*
 * Send the run of @r to the sink (a socket or a log, and the --truth file), then say what
 * was sent. Return: the exit status: 0, or 3 (I/O or bus error, or stopped by a signal).
 */
static int simulate(const struct simopts *cf, const struct scene *sc, struct simrun *r,
                    struct fault *fi)
{
    struct pacing pc;
    struct sink s;
    struct outfile tf;
    int err, cerr, terr = 0;

    if (sink_open(&s, cf, sc->read_tau_s))
        return 3;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    if (cf->truth && open_truth(cf->truth, &tf))
        goto out_close_sink;
    err = run(cf, sc, r, &s, &pc, cf->truth ? tf.f : NULL, fi);
    cerr = sink_close(&s);
    if (cf->truth && (terr = outfile_commit(&tf)) != 0)
        fprintf(stderr, "gyro-sim: %s: %s\n", cf->truth, outfile_strerror(terr));
    summarize(cf, r, &s, &pc, fi);
    warn_saturation(sc, r);
    if (err || cerr) {
        fprintf(stderr, "gyro-sim: %s: %s\n", cf->iface ? cf->iface : cf->out,
                outfile_strerror(err ? err : cerr));
        return 3;
    }
    if (terr)
        return 3;
    return stop_flag ? 3 : 0;

out_close_sink:
    sink_close(&s);
    return 3;
}

int main(int argc, char **argv)
{
    static struct scene sc;
    struct simopts cf;
    char msg[SCENE_ERR_MAX], busline[BUSLOAD_MSG_MAX];
    struct fault *fi;
    int rc, bad_fault;

    gsl_set_error_handler_off();
    simopts_init(&cf);
    if ((rc = simopts_parse(argc, argv, &cf)) != 0)
        return cli_exit_status(rc);
    if (scene_load(cf.scene_path, &sc, msg, sizeof msg)) {
        fprintf(stderr, "gyro-sim: %s\n", msg);
        return 2;
    }
    if (check_bus(&cf, &sc, busline, sizeof busline))
        return 2;
    uint64_t seed = cf.has_seed ? cf.seed : sc.seed;
    struct simrun *r = simrun_create(&sc, seed, cf.truth != NULL, msg, sizeof msg);
    if (!r) {
        fprintf(stderr, "gyro-sim: %s\n", msg[0] ? msg : strerror(errno));
        return 2;
    }
    rc = 2;
    fi = make_faults(&cf, &sc, seed, &bad_fault);
    if (bad_fault)
        goto out_destroy_run;
    announce(&cf, &sc, seed, busline);
    forecast_saturation(&cf, &sc, r);
    rc = simulate(&cf, &sc, r, fi);
    fault_destroy(fi);
out_destroy_run:
    simrun_destroy(r);
    return rc;
}

/*
 * analyzer.c - a scene's gyros from stream to report (analyzer.h).
 */
#include "analysis/analyzer.h"

#include <errno.h>
#include <linux/can.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/busnote.h"
#include "analysis/noiseid.h"
#include "core/adis_limits.h"
#include "core/frame.h"
#include "core/j1939.h"
#include "sim/noise.h"
#include "sim/profile.h"
#include "core/readout.h"

static const char *analyze_error(int err)
{
    switch (err) {
    case -EDOM:
        return "too few samples or tau points for the scene's terms";
    case -ERANGE:
        return "the record is constant: no noise above one LSB (below resolution)";
    case -ENODATA:
        return "the Allan variance (or V's) is 0 at every fitted tau although the record varies: "
               "a periodic part (V) whose period divides every cluster size; try --taus all";
    case -ENOMEM:
        return "out of memory";
    case -EINTR:
        return "stopped by a signal during the bootstrap: no intervals, no verdict";
    default:
        return "analysis failed";
    }
}

/*
 * The device's constant offset at the rounding (sim/adis.h steps 1-5): the bias, the
 * tempco at the constant temperature and GYRO_OFF; known only for a raw-format gyro whose
 * chain has no gain (no scale error, asymmetry, nonlinearity or GYRO_SCALE), no
 * temperature ramp and no rate profile. analyze.h decides where it is used.
 */
static bool device_offset(const struct scene_gyro *g, double *off)
{
    if (!g || g->format == SCENE_FMT_J1939 || g->profile[0] || g->scale_error != 0.0 ||
        g->asymmetry != 0.0 || g->nonlinearity != 0.0 || g->temp_slope_c_per_s != 0.0 ||
        g->gyro_scale != ADIS_GYRO_SCALE_ONE)
        return false;
    *off = (g->has_bias ? g->bias_dps : 0.0) +
           g->tempco_dps_per_c * (g->temp_c - FRAME_TEMP_ZERO_C) +
           (double)g->gyro_off * ADIS_GYRO_OFF_LSB_DPS;
    return isfinite(*off);
}

/* The per-record options: the shared ones, the terms and device of scene gyro @g (index
 * @i), or for a record without a scene gyro, or a scene gyro without terms (a real sensor
 * behind a bridge: characterized, its device settings kept), opt->terms with --fit auto
 * by default. */
static struct analyze_options options_for(const struct analyzer_options *opt,
                                          const struct scene *sc, const struct scene_gyro *g,
                                          unsigned i)
{
    bool reads = g && sc && scene_decimates(sc); /* a record of host reads (readout.h) */
    double off = 0.0;
    bool off_known = device_offset(g, &off);
    return (struct analyze_options){
        .offset_known = off_known,
        .offset_dps = off,
        .int_rate_hz = reads ? sc->rate_hz : 0.0,
        .read_rate_hz = reads ? sc->read_rate_hz : 0.0,
        .mask = g && g->terms ? g->terms
                : opt->terms  ? opt->terms
                              : TERM_IEEE,
        .fit = (g && g->terms) || opt->fit != ANALYZE_FIT_SCENE ? opt->fit : ANALYZE_FIT_AUTO,
        .grid = opt->grid,
        .per_decade = opt->per_decade,
        .taus_s = opt->taus_s,
        .ntaus = opt->ntaus,
        .est = opt->est,
        .confidence = opt->confidence,
        .intervals = opt->intervals,
        .bootstrap = opt->bootstrap,
        .seed = noise_seed(opt->seed ^ 0xB007u, i, TERM_N),
        .filter_m = g ? g->filter_m : opt->filter_m,
        .family = !g && !opt->filter_given, /* a characterization of an unknown part */
        .sat_counts = g ? g->sat_counts : ADIS_SAT_MAX,
        .shape = g ? g->shape : (struct term_shape){.vib_hz = opt->vib_hz},
        .stop = opt->stop,
        .curve_only = opt->curve_only,
        .curve_confidence = opt->curve_confidence,
    };
}

/* The terms a scene gyro's verdict judges: its terms (injected values; under --fit auto
 * the candidates, of which the selection may judge fewer) and G's Tc when given. */
static unsigned gyro_family(const struct scene_gyro *g)
{
    unsigned m = 0;
    for (int t = 0; g && t < TERM_COUNT; t++)
        m += (g->terms & TERM_BIT(t)) != 0;
    return m + (g && (g->terms & TERM_BIT(TERM_G)) && g->shape.gm_tc_s > 0.0);
}

/* The run's family (analyze.h): every scene gyro's judged terms (an upper bound under
 * --fit auto: the rule is then conservative), and the level each is judged at. */
static void family_of(const struct scene *sc, const struct scene_gyro *only, double confidence,
                      struct report *rep)
{
    unsigned m = only ? gyro_family(only) : 0;
    for (size_t i = 0; !only && sc && i < sc->ngyros; i++)
        m += gyro_family(&sc->gyro[i]);
    rep->family_m = m;
    rep->family_level = m > 1 ? pow(confidence, 1.0 / (double)m) : confidence;
}

/* The internal sample of record entry @k: K(k) for a record of host reads, else k. */
static uint64_t record_sample(const struct scene *sc, uint64_t k)
{
    return scene_decimates(sc) ? readout_sample(sc->rate_hz, sc->read_rate_hz, k) : k;
}

/* The record's LSB: the device's, or for J1939 ARI 1/128 deg/s re-quantized from it. */
static void record_lsb(const struct scene_gyro *g, double *lsb, double *device_lsb)
{
    bool ari = g->format == SCENE_FMT_J1939;

    *lsb = ari ? J1939_RATE_LSB_DPS : g->lsb_dps;
    *device_lsb = ari ? g->lsb_dps : 0.0;
}

/*
 * One scene gyro's record. Without a true-rate profile: the exact counts. With one, the
 * profile is taken out first: rates c_k lsb - profile(k tau0) (deg/s, lost samples NaN),
 * analyzed as a rate record whose resolution lsb still enters N_eff.
 * Return: analyze_record()'s, or -EBADMSG with @msg set when the profile is unreadable.
 */
static int analyze_scene_gyro(const struct scene *sc, const struct scene_gyro *g,
                              const struct stream_gyro *sg, const struct analyze_options *ao,
                              struct analyze_result *out, char *msg, size_t msgsz)
{
    struct analyze_record rec = {.counts = sg->counts, .n = sg->n, .tau0 = scene_record_tau0(sc)};
    struct profile *p = NULL;
    char why[PROFILE_ERR_MAX];
    int err;

    const double *injected = g->terms ? g->coef : NULL; /* no terms: characterized */
    record_lsb(g, &rec.lsb, &rec.device_lsb);
    if (!g->profile[0])
        return analyze_record(&rec, ao, injected, out);
    if (profile_parse(g->profile, sc->base_dir, &p, why, sizeof why) != 0) {
        snprintf(msg, msgsz, "profile '%s': %s", g->profile, why);
        return -EBADMSG;
    }
    double *rate = malloc(sg->n * sizeof *rate);
    if (!rate) {
        profile_destroy(p);
        return -ENOMEM;
    }
    for (size_t k = 0; k < sg->n; k++) /* entry k: read k (internal sample K(k)) or sample k */
        rate[k] =
            sg->counts[k] == AVAR_MISSING
                ? NAN
                : sg->counts[k] * rec.lsb - profile_sample(p, record_sample(sc, k), sc->tau0_s);
    rec.counts = NULL;
    rec.rate = rate;
    err = analyze_record(&rec, ao, injected, out);
    free(rate);
    profile_destroy(p);
    return err;
}

/*
 * Saturation (the stream's over-range samples, stored as missing): with @err (-EDOM or
 * -ERANGE) the reason the gyro could not be analyzed, "saturated: X of Y samples ...";
 * without, the warning that the estimates describe only the in-range samples. Return:
 * whether @buf was set (some samples were saturated).
 */
static bool saturation_text(const struct scene_gyro *g, const struct stream_gyro *sg, int err,
                            char *buf, size_t sz)
{
    if (!sg->saturated || sg->n == 0)
        return false;
    double share = 100.0 * (double)sg->saturated / (double)sg->n;
    double fs = g->sat_counts * g->lsb_dps;
    if (err)
        snprintf(buf, sz,
                 "saturated: %llu of %zu samples (%.3g %%) over range (|rate| beyond %.6g deg/s): "
                 "%s",
                 (unsigned long long)sg->saturated, sg->n, share, fs, analyze_error(err));
    else
        snprintf(buf, sz,
                 "%llu of %zu samples (%.3g %%) saturated (|rate| beyond %.6g deg/s) and left "
                 "out: the estimates describe only the in-range samples",
                 (unsigned long long)sg->saturated, sg->n, share, fs);
    return true;
}

/*
 * What an analysis that returned @err left for gyro @i: with the curve formed (the fit
 * failed, analyze.h) the curve is reported and the fit said failed (rep->fit_failed), else
 * the gyro could not be analyzed. A curve-only analysis (opt->curve_only) has no error.
 * Return: whether the curve is kept.
 */
static bool keep_curve(struct analyzer_results *res, size_t i, int err, bool curve_only,
                       struct report *rep)
{
    struct report_gyro *rg = &rep->g[i];
    if (curve_only && (!err || err == -EDOM)) { /* -EDOM: no tau for the curve, a table may */
        rg->curve = res->r[i].npts ? &res->r[i] : NULL;
        return true;
    }
    if (!err)
        return false;
    if (res->r[i].npts == 0)
        return false;
    snprintf(res->error[i], sizeof res->error[i],
             "coefficient fit failed: %s (the curve and "
             "the deviation tables are kept)",
             analyze_error(err));
    rg->error = res->error[i];
    rg->curve = &res->r[i];
    rep->fit_failed = 1;
    return true;
}

/* Gyro @i's deviation tables (analyzer_options.dev_kinds) of @in; a failure is its error. */
static void gyro_table(const struct analyzer_options *opt, const struct devtable_input *in,
                       struct analyzer_results *res, size_t i, struct report *rep)
{
    struct devtable_grid grid = {opt->grid, opt->per_decade, opt->taus_s, opt->ntaus};
    double conf = opt->curve_confidence > 0.0 ? opt->curve_confidence : ANALYZE_CURVE_CONFIDENCE;
    if (!opt->dev_kinds)
        return;
    int err = devtable_build(in, opt->dev_kinds, &grid, conf, &res->table[i]);
    if (err) {
        snprintf(res->error[i], sizeof res->error[i], "deviation table: %s",
                 err == -EDOM ? "TOTDEV and Theo1 need a record without lost samples"
                              : strerror(-err));
        rep->g[i].error = res->error[i];
        rep->failed = 1;
        return;
    }
    rep->g[i].table = &res->table[i];
}

void analyzer_results_free(struct analyzer_results *res)
{
    for (size_t i = 0; i < STREAM_MAX_GYROS; i++)
        devtable_free(&res->table[i]);
}

/* A gyro with a rate profile gets no table (its counts hold the commanded rate, which the
 * tables would measure as noise): said in its warning, @buf. */
static void table_skipped(const struct analyzer_options *opt, const struct scene_gyro *g, char *buf,
                          size_t size, struct report_gyro *rg)
{
    if (!opt->dev_kinds || !g->profile[0])
        return;
    snprintf(buf, size,
             "no deviation table: gyro %s has a rate profile (%s), which the tables would "
             "measure as noise (they are of the record as recorded)",
             g->name, g->profile);
    rg->warning = buf;
}

static void run_gyro(const struct scene *sc, size_t i, const struct stream *st,
                     const struct analyzer_options *opt, struct analyzer_results *res,
                     struct report *rep, struct noiseid_memo *memo)
{
    const struct scene_gyro *g = &sc->gyro[i];
    const struct stream_gyro *sg = &st->g[i];
    struct report_gyro *rg = &rep->g[i];
    struct analyze_options ao = options_for(opt, sc, g, (unsigned)i);

    ao.noise_memo = memo;

    ao.family_m = rep->family_m;

    rg->name = g->name;
    rg->sg = sg;
    rg->tau0 = scene_record_tau0(sc);
    double dev_lsb;
    record_lsb(g, &rg->lsb, &dev_lsb);
    if (sg->n == 0 || sg->frames == 0) { /* n > 0: the end-of-run count's missing ones */
        char why[BUSNOTE_LEN];
        bool hint = busnote_gyro_hint(st, i, why, sizeof why);
        snprintf(res->error[i], sizeof res->error[i], "no frames received%s%s", hint ? ": " : "",
                 hint ? why : "");
        rg->error = res->error[i];
        return;
    }
    int err = analyze_scene_gyro(sc, g, sg, &ao, &res->r[i], res->error[i], sizeof res->error[i]);
    struct devtable_input in = {
        .counts = sg->counts, .n = sg->n, .lsb = rg->lsb, .tau0 = rg->tau0, .memo = memo};
    if (err != -EBADMSG && !g->profile[0])
        gyro_table(opt, &in, res, i, rep);
    else if (err != -EBADMSG)
        table_skipped(opt, g, res->warning[i], sizeof res->warning[i], rg);
    if (err != -EBADMSG && keep_curve(res, i, err, ao.curve_only, rep))
        return;
    if (err == -EBADMSG) {
        rg->error = res->error[i]; /* the profile could not be read: message already set */
        return;
    }
    if (err) {
        if ((err != -EDOM && err != -ERANGE) ||
            !saturation_text(g, sg, err, res->error[i], sizeof res->error[i]))
            snprintf(res->error[i], sizeof res->error[i], "%s", analyze_error(err));
        rg->error = res->error[i];
        return;
    }
    rg->ar = &res->r[i];
    if (!rg->warning && saturation_text(g, sg, 0, res->warning[i], sizeof res->warning[i]))
        rg->warning = res->warning[i];
}

static enum verdict combine(const struct report *rep)
{
    bool any_fail = false, all_pass = true, all_none = true, any_inc = false;
    for (size_t i = 0; i < rep->ngyros; i++) {
        enum verdict v = rep->g[i].ar      ? rep->g[i].ar->verdict
                         : rep->g[i].curve ? VERDICT_NONE
                                           : VERDICT_FAIL;
        any_fail = any_fail || v == VERDICT_FAIL;
        any_inc = any_inc || v == VERDICT_INCONCLUSIVE;
        all_pass = all_pass && v == VERDICT_PASS;
        all_none = all_none && v == VERDICT_NONE;
    }
    return all_none   ? VERDICT_NONE
           : any_fail ? VERDICT_FAIL
           : all_pass ? VERDICT_PASS
           : any_inc  ? VERDICT_INCONCLUSIVE
                      : VERDICT_UNIDENTIFIABLE;
}

static const char *fit_name(enum analyze_fit f)
{
    return f == ANALYZE_FIT_AUTO ? "auto" : f == ANALYZE_FIT_SLOPE ? "slope" : "scene";
}

static void report_head(struct report *rep, const char *scene, const struct analyzer_options *opt)
{
    memset(rep, 0, sizeof *rep);
    rep->scene = scene;
    rep->source = opt->source;
    rep->seed = opt->seed;
    rep->confidence = opt->confidence;
    rep->bootstrap = opt->intervals == ANALYZE_INTERVALS_NONE ? 0 : opt->bootstrap;
    rep->intervals = opt->intervals;
    rep->fit = opt->curve_only ? "none" : fit_name(opt->fit);
    rep->drops = -1;
}

int analyzer_run_record(const char *name, const struct analyze_record *rec, const struct scene *sc,
                        const struct scene_gyro *g, const struct analyzer_options *opt,
                        struct analyzer_results *res, struct report *rep)
{
    struct analyze_options ao = options_for(opt, sc, g, 0);
    struct report_gyro *rg = &rep->g[0];
    struct noiseid_memo memo = {0};

    report_head(rep, sc && g ? sc->name : "(none)", opt);
    family_of(sc, g, opt->confidence, rep);
    ao.family_m = rep->family_m;
    rep->fit = opt->curve_only ? "none" : fit_name(ao.fit);
    rep->ngyros = 1;
    rg->name = g ? g->name : name;
    rg->tau0 = rec->tau0;
    rg->lsb = rec->counts ? rec->lsb : 0.0;
    ao.noise_memo = &memo;
    int err = analyze_record(rec, &ao, g && g->terms ? g->coef : NULL, &res->r[0]);
    struct devtable_input in = {.counts = rec->counts,
                                .rate = rec->rate,
                                .n = rec->n,
                                .lsb = rec->lsb,
                                .tau0 = rec->tau0,
                                .memo = &memo};
    if (opt->phase) {
        in = (struct devtable_input){
            .phase = opt->phase, .n = opt->n_phase, .tau0 = rec->tau0, .memo = &memo};
    }
    gyro_table(opt, &in, res, 0, rep);
    noiseid_memo_free(&memo);
    if (keep_curve(res, 0, err, ao.curve_only, rep)) {
        rep->verdict = VERDICT_NONE;
        return 0;
    }
    if (err) {
        snprintf(res->error[0], sizeof res->error[0], "%s", analyze_error(err));
        rg->error = res->error[0];
        rep->failed = 1;
    } else {
        rg->ar = &res->r[0];
    }
    rep->verdict = rg->ar ? rg->ar->verdict : VERDICT_FAIL;
    return 0;
}

int analyzer_run(const struct scene *sc, const struct stream *st,
                 const struct analyzer_options *opt, struct analyzer_results *res,
                 struct report *rep)
{
    report_head(rep, sc->name, opt);
    rep->st = st;
    rep->scene_reads = sc->reads;
    rep->scene_len = scene_record_len(sc);
    rep->ngyros = sc->ngyros;
    family_of(sc, NULL, opt->confidence, rep);
    for (size_t i = 0; i < sc->ngyros; i++) {
        struct noiseid_memo memo = {0};
        run_gyro(sc, i, st, opt, res, rep, &memo);
        noiseid_memo_free(&memo);
        if (!rep->g[i].ar && !rep->g[i].curve)
            rep->failed = 1;
    }
    rep->verdict = combine(rep);
    return 0;
}

int analyzer_stream_open(const struct scene *sc, struct stream *st, double ari_period_s)
{
    uint32_t ids[SCENE_MAX_GYROS];
    for (size_t i = 0; i < sc->ngyros; i++)
        ids[i] = scene_gyro_id(&sc->gyro[i]); /* FRAME_ID_EXT is CAN_EFF_FLAG */
    int err = stream_init(st, ids, sc->ngyros, sc->end_id, scene_record_len(sc) + 256);
    for (size_t i = 0; i < sc->ngyros && !err; i++)
        if (sc->gyro[i].format == SCENE_FMT_J1939)
            err = stream_set_ari(st, i, sc->gyro[i].j1939_axis);
        else if (sc->gyro[i].format == SCENE_FMT_FD_BATCH)
            err = stream_set_batch(st, i);
        else if (sc->gyro[i].has_housekeeping)
            err = stream_set_housekeeping(st, i, scene_gyro_housekeeping_id(&sc->gyro[i]));
    st->seq_starts_at_zero = true;
    st->ari_period_s = ari_period_s;
    return err ? err : stream_set_readout(st, sc->rate_hz, sc->read_rate_hz);
}

int analyzer_exit_code(const struct report *rep)
{
    if (rep->failed)
        return 3;
    if (rep->fit_failed)
        return 1;
    if (rep->intervals == ANALYZE_INTERVALS_NONE && rep->verdict == VERDICT_INCONCLUSIVE)
        return ANALYZER_EXIT_NOT_JUDGED; /* every judged term not judged: no interval */
    return rep->verdict == VERDICT_PASS || rep->verdict == VERDICT_NONE ? 0 : 1;
}

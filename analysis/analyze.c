/*
 * analyze.c - one gyro: AVAR, fit, bootstrap intervals, verdicts (analyze.h).
 */
#include "analysis/analyze.h"
#include "analysis/taugrid.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>

#include "analysis/avarall.h"
#include "analysis/autofit.h"
#include "analysis/bootstrap.h"
#include "analysis/devtable.h"
#include "analysis/edf.h"
#include "analysis/gof.h"
#include "analysis/model.h"
#include "analysis/staircase.h"
#include "analysis/select.h"
#include "analysis/slope.h"

const char *verdict_name(enum verdict v)
{
    switch (v) {
    case VERDICT_PASS:
        return "pass";
    case VERDICT_FAIL:
        return "fail";
    case VERDICT_UNIDENTIFIABLE:
        return "unidentifiable";
    case VERDICT_INCONCLUSIVE:
        return "inconclusive";
    case VERDICT_NOT_JUDGED:
        return "not judged";
    default:
        return "none";
    }
}

double analyze_effective_n(double n_injected, double lsb, double tau0)
{
    return analyze_effective_n_reads(n_injected, 1.0, lsb, tau0);
}

double analyze_effective_n_rounded(double n_injected, double lsb, double tau0, double offset_dps)
{
    double mean, var;

    if (!(lsb > 0.0) || !(tau0 > 0.0) || !(n_injected >= 0.0) ||
        model_rounded_moments(offset_dps / lsb, n_injected / sqrt(tau0) / lsb, &mean, &var) != 0)
        return NAN;
    return sqrt(var * tau0) * lsb;
}

double analyze_effective_n_reads(double n_injected, double n_gain, double lsb, double tau0)
{
    return sqrt(n_injected * n_injected * n_gain + lsb * lsb * tau0 / 12.0);
}

/* Mean rate (deg/s) of the samples present, and how many there are. */
static double record_mean(const struct analyze_record *r, uint64_t *used)
{
    int64_t sum = 0;
    long double fsum = 0.0L;

    *used = 0;
    for (size_t i = 0; i < r->n; i++) {
        if (r->counts && r->counts[i] != AVAR_MISSING) {
            sum += r->counts[i];
            (*used)++;
        } else if (!r->counts && !isnan(r->rate[i])) {
            fsum += r->rate[i];
            (*used)++;
        }
    }
    if (!*used)
        return NAN;
    return r->counts ? (double)sum / (double)*used * r->lsb : (double)(fsum / (long double)*used);
}

/* Every sample present has the same value (a constant record, analyze.h). */
static bool record_constant(const struct analyze_record *r)
{
    bool seen = false;
    double first = 0.0;
    for (size_t i = 0; i < r->n; i++) {
        bool lost = r->counts ? r->counts[i] == AVAR_MISSING : isnan(r->rate[i]);
        double v = r->counts ? (double)r->counts[i] : r->rate[i];
        if (lost)
            continue;
        if (seen && v != first)
            return false;
        first = v;
        seen = true;
    }
    return true;
}

/* Pinned down by its own interval: lo > 0 and hi / lo within the ratio. */
static bool narrow(const struct analyze_term *t)
{
    return t->lo > 0.0 && t->hi / t->lo <= ANALYZE_UNIDENTIFIABLE_RATIO;
}

static enum verdict term_verdict(const struct analyze_term *t)
{
    if (!t->has_injected)
        return VERDICT_NONE;
    if (!narrow(t) || t->tradeoff)
        return VERDICT_UNIDENTIFIABLE;
    return t->effective >= t->vlo && t->effective <= t->vhi ? VERDICT_PASS : VERDICT_FAIL;
}

/* The record length (s) at which ln(hi/lo) would shrink to ln(ratio), as 1/sqrt(T). */
static double record_needed(const struct analyze_term *t, const struct analyze_record *r)
{
    if (t->verdict != VERDICT_UNIDENTIFIABLE || t->tradeoff || !(t->lo > 0.0) || !isfinite(t->hi))
        return NAN;
    double w = log(t->hi / t->lo) / log(ANALYZE_UNIDENTIFIABLE_RATIO);
    return (double)r->n * r->tau0 * w * w;
}

/*
 * The input at the rounding is white Gaussian N plus a known constant offset: a counts
 * record (no profile taken out) of N alone, at the device's own rate and LSB, no filter.
 * Only then is the rounded output iid and its variance exact (analyze.h); with other
 * terms (K, B, R, G, V move the offset over the record; Q is white in angle, not in
 * rate), the SENS_AVG filter (correlated input), host reads or a second rounding the
 * Sheppard floor is what is known.
 */
static bool rounding_exact(const struct analyze_record *r, const struct analyze_options *opt,
                           unsigned mask)
{
    return opt->offset_known && isfinite(opt->offset_dps) && r->counts && r->device_lsb == 0.0 &&
           mask == TERM_BIT(TERM_N) && opt->filter_m == 0 && !(opt->int_rate_hz > 1.0 / r->tau0);
}

/* N's effective truth: exact rounding where it applies, else Sheppard (analyze.h). */
static double effective_n(const struct analyze_result *res, const struct analyze_record *r,
                          const struct analyze_options *opt, double n)
{
    /* counts, or a rate record with a known resolution; both roundings when re-quantized */
    double lsb = hypot(r->lsb, r->device_lsb);

    if (rounding_exact(r, opt, res->mask))
        return analyze_effective_n_rounded(n, r->lsb, r->tau0, opt->offset_dps);
    return analyze_effective_n_reads(n, res->n_gain, lsb, r->tau0);
}

/* A verdicted estimate outside its own interval (a little slack for rounding): the
 * model does not describe the record, whatever the truth. */
static bool outside_interval(const struct analyze_term *t)
{
    double slack = 1e-9 * fabs(t->estimate);
    return t->has_injected && !(t->estimate >= t->lo - slack && t->estimate <= t->hi + slack);
}

/* A pass or fail of a term that the sub-LSB staircase decides (staircase.h): inconclusive. */
static void judge_staircase(const struct analyze_result *res, const struct analyze_record *r, int t,
                            struct analyze_term *at)
{
    double lsb = r->device_lsb > r->lsb ? r->device_lsb : r->lsb;
    if ((at->verdict == VERDICT_PASS || at->verdict == VERDICT_FAIL) &&
        staircase_term((enum term)t, res->fit.coef, res->mask, res->floor_mask, res->pts, res->npts,
                       lsb, r->tau0)) {
        at->verdict = VERDICT_INCONCLUSIVE;
        at->staircase = true;
    }
}

static void judge(struct analyze_result *res, const double *injected,
                  const struct analyze_record *r, const struct analyze_options *opt)
{
    bool any_fail = false, all_pass = true, any = false, any_inc = false;
    unsigned mask = res->mask & ~res->floor_mask;

    for (int t = 0; t < TERM_COUNT; t++) {
        struct analyze_term *at = &res->term[t];
        if (!(mask & TERM_BIT(t)))
            continue;
        at->has_injected = injected != NULL;
        if (injected) {
            at->injected = injected[t];
            at->effective = t == TERM_N ? effective_n(res, r, opt, injected[t]) : injected[t];
        }
        at->verdict = outside_interval(at) ? VERDICT_INCONCLUSIVE : term_verdict(at);
        judge_staircase(res, r, t, at);
        at->record_needed_s = record_needed(at, r);
        any = any || at->has_injected;
        any_fail = any_fail || at->verdict == VERDICT_FAIL;
        all_pass = all_pass && at->verdict == VERDICT_PASS;
        any_inc = any_inc || at->verdict == VERDICT_INCONCLUSIVE;
    }
    res->verdict = !any       ? VERDICT_NONE
                   : any_fail ? VERDICT_FAIL
                   : all_pass ? VERDICT_PASS
                   : any_inc  ? VERDICT_INCONCLUSIVE
                              : VERDICT_UNIDENTIFIABLE;
}

/* G: Tc's verdict, and both G verdicts unidentifiable when Tc is outside the tau range;
 * then the gyro's verdict again with Tc's. */
static void judge_tc(struct analyze_result *res, const struct analyze_options *opt,
                     const double *injected, const struct analyze_record *r)
{
    struct analyze_term *tc = &res->gm_tc, *g = &res->term[TERM_G];
    if (!tc->present)
        return;
    tc->has_injected = injected != NULL && opt->shape.gm_tc_s > 0.0;
    tc->injected = tc->effective = tc->has_injected ? opt->shape.gm_tc_s : 0.0;
    tc->verdict = outside_interval(tc) ? VERDICT_INCONCLUSIVE : term_verdict(tc);
    if (!res->fit.gm_tc_inside) {
        tc->verdict = tc->has_injected ? VERDICT_UNIDENTIFIABLE : VERDICT_NONE;
        g->verdict = g->has_injected ? VERDICT_UNIDENTIFIABLE : VERDICT_NONE;
    }
    tc->record_needed_s = record_needed(tc, r);
    g->record_needed_s = record_needed(g, r);
    if (res->verdict == VERDICT_NONE || res->verdict == VERDICT_FAIL)
        return;
    if (tc->verdict == VERDICT_FAIL || g->verdict == VERDICT_FAIL)
        res->verdict = VERDICT_FAIL;
    else if (tc->verdict == VERDICT_INCONCLUSIVE || g->verdict == VERDICT_INCONCLUSIVE)
        res->verdict = VERDICT_INCONCLUSIVE;
    else if ((tc->verdict == VERDICT_UNIDENTIFIABLE || g->verdict == VERDICT_UNIDENTIFIABLE) &&
             res->verdict != VERDICT_INCONCLUSIVE)
        res->verdict = VERDICT_UNIDENTIFIABLE;
}

/* Any fitted estimate (a judged term, a device-floor term, Tc) outside its own interval. */
static bool any_outside(const struct analyze_result *res)
{
    for (int t = 0; t <= TERM_COUNT; t++) {
        const struct analyze_term *a[2] = {t < TERM_COUNT ? &res->term[t] : &res->gm_tc,
                                           t < TERM_COUNT ? &res->floor[t] : NULL};
        for (int k = 0; k < 2; k++) {
            double slack = a[k] ? 1e-9 * fabs(a[k]->estimate) : 0.0;
            if (a[k] && a[k]->present &&
                !(a[k]->estimate >= a[k]->lo - slack && a[k]->estimate <= a[k]->hi + slack))
                return true;
        }
    }
    return false;
}

/*
 * The misfit flag (analyze.h): the goodness-of-fit p-value at or below GOF_MISFIT_LEVEL,
 * or an estimate outside its own interval (gof.outside). A flagged gyro has no pass: each
 * passing term (and Tc) becomes inconclusive (analyze_term.misfit), and the gyro's
 * verdict, unless fail or none, inconclusive.
 */
static void judge_misfit(struct analyze_result *res)
{
    if (any_outside(res))
        res->gof.misfit = res->gof.outside = true;
    if (!res->gof.misfit)
        return;
    for (int t = 0; t <= TERM_COUNT; t++) {
        struct analyze_term *at = t < TERM_COUNT ? &res->term[t] : &res->gm_tc;
        if (at->present && at->verdict == VERDICT_PASS) {
            at->verdict = VERDICT_INCONCLUSIVE;
            at->misfit = true;
        }
    }
    if (res->verdict == VERDICT_PASS || res->verdict == VERDICT_UNIDENTIFIABLE)
        res->verdict = VERDICT_INCONCLUSIVE;
}

static int record_avar(const struct analyze_record *r, enum avar_estimator est, const uint64_t *m,
                       size_t nm, struct avar_point *pts)
{
    /* a dense overlapping grid (--taus all once the cap allows): every m at once (avarall.h),
     * the same values bit for bit, where the cost model says it is faster */
    if (r->counts && est == AVAR_OVERLAPPING && avarall_faster(r->n, m, nm))
        return avarall_counts(r->counts, r->n, r->lsb, r->tau0, m, nm, pts);
    if (r->counts)
        return avar_counts(r->counts, r->n, r->lsb, r->tau0, est, m, nm, pts);
    return avar_rate(r->rate, r->n, r->tau0, est, m, nm, pts);
}

static void boot_setup(const struct analyze_record *r, const struct analyze_options *opt,
                       const struct fit_options *fo, const uint64_t *m,
                       const struct analyze_result *res, struct bootstrap_setup *bs);

/* --fit auto (autofit.h): the calibrated selection with the device floor forced in (N for a
 * record with a resolution, as the floor's N_q when N is no candidate) and the bounds of
 * the dropped candidates. */
static int auto_fit(const struct analyze_options *opt, const struct analyze_record *r,
                    const uint64_t *m, struct analyze_result *res, struct fit_options *fo)
{
    struct autofit_setup as = {.pts = res->pts,
                               .n = res->npts,
                               .tau0 = r->tau0,
                               .base = *fo,
                               .pre_alpha = ANALYZE_AUTO_ALPHA};
    struct autofit_out ao;
    bool resolved = r->counts || r->lsb > 0.0;

    as.forced = resolved ? TERM_BIT(TERM_N) | res->floor_mask : 0;
    boot_setup(r, opt, fo, m, res, &as.boot);
    int err = autofit_select(&as, &ao);
    if (err)
        return err;
    fo->mask = ao.mask;
    res->fit = ao.fit;
    res->floor_mask |= ao.floor; /* the staircase's B_q (autofit.h) */
    res->dropped_mask = ao.dropped & ~res->floor_mask;
    memcpy(res->drop_bound, ao.bound, sizeof res->drop_bound);
    return fo->mask ? 0 : -EDOM;
}

/* --fit auto of an estimates-only run (analyze.h): select_terms() alone, no replicas; N
 * forced in for a record with a resolution (refitted when the selection left it out). */
static int auto_fit_plain(const struct analyze_record *r, struct analyze_result *res,
                          struct fit_options *fo)
{
    unsigned mask;
    int err = select_terms(res->pts, res->npts, r->tau0, fo, ANALYZE_AUTO_ALPHA, &mask, &res->fit);
    unsigned forced = r->counts || r->lsb > 0.0 ? TERM_BIT(TERM_N) | res->floor_mask : 0u;

    if (err)
        return err;
    res->dropped_mask = fo->mask & ~(mask | forced);
    for (int t = 0; t < TERM_COUNT; t++)
        res->drop_bound[t] = res->dropped_mask & TERM_BIT(t) ? NAN : 0.0; /* no replicas */
    fo->mask = mask | forced;
    return mask == fo->mask ? 0 : fit_nnls(res->pts, res->npts, r->tau0, fo, &res->fit);
}

/* The coefficients by the chosen method; fo->mask ends as the terms fitted. */
static int fit_curve(const struct analyze_options *opt, const struct analyze_record *r,
                     const uint64_t *m, struct analyze_result *res, struct fit_options *fo)
{
    unsigned found;

    if (opt->fit == ANALYZE_FIT_AUTO && opt->intervals == ANALYZE_INTERVALS_NONE)
        return auto_fit_plain(r, res, fo);
    if (opt->fit == ANALYZE_FIT_AUTO)
        return auto_fit(opt, r, m, res, fo);
    if (opt->fit == ANALYZE_FIT_SLOPE) {
        memset(&res->fit, 0, sizeof res->fit);
        return slope_estimate(res->pts, res->npts, fo->mask, res->fit.coef, &found);
    }
    return fit_nnls(res->pts, res->npts, r->tau0, fo, &res->fit);
}

/* Points left out below the filter's span: 4 * 2^M samples, in reads for a read record. */
static uint64_t filter_m_min(const struct analyze_options *opt, const struct model_decim *dm)
{
    if (!opt->filter_m)
        return 0;
    if (!dm)
        return 4u << opt->filter_m;
    return (uint64_t)ceil((double)(4u << opt->filter_m) * dm->read_hz / dm->int_hz);
}

/* The device floor's nuisance terms (analyze.h): N, and B when absent, for a fit (scene,
 * auto or slope) without N of a record with a resolution. */
static unsigned floor_terms(const struct analyze_record *r, const struct analyze_options *opt)
{
    bool resolved = r->counts || r->lsb > 0.0;
    if (!resolved || (opt->mask & TERM_BIT(TERM_N)))
        return 0;
    return TERM_BIT(TERM_N) | (opt->mask & TERM_BIT(TERM_B) ? 0u : TERM_BIT(TERM_B));
}

/*
 * The staircase (analyze.h, fit.h): a scene fit of K alone on the device's own counts at
 * its own rate (no filter, no second rounding) whose N_q + B_q fit moves at least
 * ANALYZE_STAIR_STEP LSB per sample and ANALYZE_STAIR_SPAN LSB over the record (the
 * rounding's phase then uniform) is refitted with the rounding's exact AVAR in the model
 * (fit_options.round_lsb) instead of the floor terms.
 */
static int exact_staircase(const struct analyze_options *opt, const struct analyze_record *r,
                           struct analyze_result *res, struct fit_options *fo)
{
    double k = res->fit.coef[TERM_K];
    if (opt->fit != ANALYZE_FIT_SCENE || opt->mask != TERM_BIT(TERM_K) || !r->counts ||
        r->device_lsb != 0.0 || opt->filter_m || fo->decim || !(r->lsb > 0.0) ||
        k * sqrt(r->tau0) < ANALYZE_STAIR_STEP * r->lsb ||
        k * sqrt((double)r->n * r->tau0) < ANALYZE_STAIR_SPAN * r->lsb)
        return 0;
    struct fit_options ex = *fo;
    struct fit_result fr;
    ex.mask = opt->mask;
    ex.free_mask = 0;
    ex.round_lsb = r->lsb;
    int err = fit_nnls(res->pts, res->npts, r->tau0, &ex, &fr);
    if (err || !(fr.coef[TERM_K] > 0.0))
        return 0; /* keep the floor-term fit */
    *fo = ex;
    res->fit = fr;
    res->floor_mask = 0;
    memset(res->floor, 0, sizeof res->floor);
    res->floor_round_lsb = r->lsb;
    return 0;
}

/* analyze_options.family: choose the family on the whole curve (family.h), then select
 * the terms within it as --filter M would (the chosen M's points, G a candidate when the
 * family has it). */
static int choose_family(const struct analyze_record *r, struct analyze_result *res,
                         struct fit_options *fo)
{
    struct family_options fam = {.base = *fo,
                                 .max_filter_m = FAMILY_MAX_FILTER,
                                 .gm = true,
                                 .alpha = ANALYZE_AUTO_ALPHA,
                                 .penalty = FAMILY_PENALTY_DEFAULT};
    fam.base.mask &= ~TERM_BIT(TERM_G);
    if (fam.base.mask == 0)
        return -EINVAL;
    int err = family_choose(res->pts, res->npts, r->tau0, &fam, &res->family);
    if (err)
        return err;
    res->has_family = true;
    fo->filter_m = res->family.filter_m;
    fo->m_min = res->family.filter_m ? 4u << res->family.filter_m : 0;
    fo->mask = fam.base.mask | (res->family.gm ? TERM_BIT(TERM_G) : 0u);
    return 0;
}

/* The curve: the grid (taugrid.h) and the Allan variance at each of its points. */
static int curve_points(const struct analyze_record *r, const struct analyze_options *opt,
                        struct analyze_result *res, uint64_t *m)
{
    uint64_t m_max = avar_default_m_max(r->n, opt->est);
    size_t nm = taugrid_build(opt->grid, opt->per_decade, opt->taus_s, opt->ntaus, r->tau0, m_max,
                              m, ANALYZE_MAX_POINTS, &res->grid);
    if (nm == 0)
        return -EDOM;
    int err = record_avar(r, opt->est, m, nm, res->pts);
    if (!err)
        res->npts = nm;
    return err;
}

/* The coefficient fit of the curve in @res (its points from curve_points()). */
static int estimate(const struct analyze_record *r, const struct analyze_options *opt,
                    const struct model_decim *dm, struct analyze_result *res,
                    struct fit_options *fo, const uint64_t *m)
{
    int err;

    res->floor_mask = floor_terms(r, opt);
    *fo = (struct fit_options){
        .mask = opt->mask | res->floor_mask,
        .n_samples = r->n,
        .est = opt->est,
        .m_min = filter_m_min(opt, dm),
        .filter_m = opt->filter_m,
        .free_mask = res->floor_mask, /* a nuisance's bound would bias the scene's terms */
        .shape = {.gm_tc_s = 0.0, .vib_hz = opt->shape.vib_hz}, /* Tc profiled */
        .decim = dm,
    };
    if (opt->family && opt->fit == ANALYZE_FIT_AUTO && !dm) {
        err = choose_family(r, res, fo);
        if (err)
            return err;
    }
    err = fit_curve(opt, r, m, res, fo);
    if (!err)
        err = exact_staircase(opt, r, res, fo);
    res->mask = fo->mask;
    return err;
}

/*
 * EDF and bounds of every curve point: the noise type identified at that m from the data
 * (devtable.h: the same as the OADEV/ADEV table's), never from the fitted model, so that a
 * tau's interval depends only on the record and its m, not on the other tau asked for. The
 * bounds at the curve's confidence (analyze_options.curve_confidence; dev_lo, dev_hi at 1
 * sigma for the fit's goodness of fit, res->curve_lo, curve_hi at the asked one).
 */
static void curve_bars(const struct analyze_record *r, const struct analyze_options *opt,
                       struct analyze_result *res)
{
    struct devtable_input in = {.counts = r->counts,
                                .rate = r->rate,
                                .n = r->n,
                                .lsb = r->lsb,
                                .tau0 = r->tau0,
                                .memo = opt->noise_memo};
    enum dev_kind kind = opt->est == AVAR_NON_OVERLAPPING ? DEV_ADEV : DEV_OADEV;
    double conf = opt->curve_confidence > 0.0 ? opt->curve_confidence : ANALYZE_CURVE_CONFIDENCE;

    res->curve_confidence = conf;
    for (size_t i = 0; i < res->npts; i++) {
        const struct avar_point *p = &res->pts[i];
        struct devtable_row row = {
            .kind = kind, .m = p->m, .terms = p->clusters, .dev = sqrt(p->avar)};
        devtable_noise(&in, &row);
        res->alpha[i] = row.alpha;
        devtable_bounds(&in, ANALYZE_CURVE_CONFIDENCE, &row);
        res->edf[i] = row.edf;
        res->dev_lo[i] = row.lo;
        res->dev_hi[i] = row.hi;
        devtable_bounds(&in, conf, &row);
        res->curve_lo[i] = row.lo;
        res->curve_hi[i] = row.hi;
    }
}

/* The verdict's level: confidence^(1/m) (Sidak), m the terms the run judges. */
static double verdict_level(const struct analyze_options *opt)
{
    return opt->family_m > 1 ? pow(opt->confidence, 1.0 / (double)opt->family_m) : opt->confidence;
}

/* The bootstrap's description of the record and of the fit @fo. */
static void boot_setup(const struct analyze_record *r, const struct analyze_options *opt,
                       const struct fit_options *fo, const uint64_t *m,
                       const struct analyze_result *res, struct bootstrap_setup *bs)
{
    *bs = (struct bootstrap_setup){
        .pattern = r->counts,
        .rate_pattern = r->counts ? NULL : r->rate,
        .n = r->n,
        .lsb = r->lsb,
        .sat_counts = opt->sat_counts,
        .tau0 = r->tau0,
        .mean_dps = res->mean_dps,
        .m = m,
        .nm = res->npts,
        .fit = *fo,
        .device_lsb = r->device_lsb,
        .method = opt->fit == ANALYZE_FIT_SLOPE ? BOOTSTRAP_SLOPE : BOOTSTRAP_NNLS,
        .reps = opt->bootstrap,
        .confidence = opt->confidence,
        .verdict_confidence = res->verdict_level,
        .seed = opt->seed,
        .gm_tc_s = res->fit.gm_tc_s,
        .floor_mask = res->floor_mask,
        .stop = opt->stop,
    };
}

/* The intervals of @res's fit by the parametric bootstrap; each replica's goodness of fit
 * into @rep_chi2 (opt->bootstrap entries, or NULL). */
static int intervals(const struct analyze_record *r, const struct analyze_options *opt,
                     const struct fit_options *fo, const uint64_t *m, struct analyze_result *res,
                     struct bootstrap_out *bo, double *rep_chi2)
{
    struct bootstrap_setup bs;
    boot_setup(r, opt, fo, m, res, &bs);
    bs.rep_chi2 = rep_chi2;
    return bootstrap_run(&bs, res->fit.coef, bo);
}

/* The intervals, and the fit's goodness of fit against the replicas' own (gof.h). */
static int intervals_gof(const struct analyze_record *r, const struct analyze_options *opt,
                         const struct fit_options *fo, const uint64_t *m,
                         struct analyze_result *res, struct bootstrap_out *bo)
{
    double *rep = malloc((opt->bootstrap ? opt->bootstrap : 1) * sizeof *rep);
    if (!rep)
        return -ENOMEM;
    int err = intervals(r, opt, fo, m, res, bo, rep);
    if (!err) /* -EDOM (no point where the model is > 0): res->gof.has stays false */
        gof_evaluate(res->pts, res->dev_lo, res->dev_hi, res->npts, r->tau0, fo, res->fit.coef,
                     res->fit.gm_tc_s, rep, bo->replicas, GOF_MISFIT_LEVEL, &res->gof);
    free(rep);
    return err;
}

/* The terms' estimates and intervals from the bootstrap. */
static void fill_terms(struct analyze_result *res, const struct bootstrap_out *bo)
{
    for (int t = 0; t < TERM_COUNT; t++) {
        if (!(res->mask & TERM_BIT(t)))
            continue;
        struct analyze_term at = {.present = true,
                                  .estimate = res->fit.coef[t],
                                  .lo = bo->lo[t],
                                  .hi = bo->hi[t],
                                  .vlo = bo->vlo[t],
                                  .vhi = bo->vhi[t],
                                  .corr_with = -1,
                                  .record_needed_s = NAN};
        if (res->floor_mask & TERM_BIT(t))
            res->floor[t] = at; /* the device floor's nuisance term: never verdicted */
        else
            res->term[t] = at;
    }
    if (res->mask & TERM_BIT(TERM_G))
        res->gm_tc = (struct analyze_term){.present = true,
                                           .estimate = res->fit.gm_tc_s,
                                           .lo = bo->tc_lo,
                                           .hi = bo->tc_hi,
                                           .vlo = bo->tc_vlo,
                                           .vhi = bo->tc_vhi,
                                           .corr_with = -1};
}

/* Not pinned down: its own interval is not narrow(), or it trades off itself. */
static bool unpinned(const struct analyze_term *t)
{
    return !narrow(t) || t->tradeoff;
}

/*
 * The K/B/R trade-off (analyze.h). K, B and R share the long-tau end of the curve, its
 * fewest and noisiest points. A partner the record cannot pin down (unpinned()) was
 * simulated by the bootstrap at its point estimate only, a value the record does not
 * fix; a term whose replicas move with that partner has an interval conditional on
 * it. "Move with": |r| >= ANALYZE_TRADEOFF_CORR = 0.3 (Cohen's medium effect: about a
 * tenth of the term's replica variance goes with the partner), and r significant at
 * ANALYZE_AUTO_ALPHA among the replicas (Fisher z: |r| >= tanh(z_{1-a/2} / sqrt(B - 3)),
 * 0.18 for 200 replicas, the binding limit below ~77). A term found trading off no
 * longer pins its own partners down: repeated until nothing changes (at most 3 terms).
 * Measured on seed-imu: docs/analysis.md.
 */
static void find_tradeoffs(struct analyze_result *res, const struct bootstrap_out *bo)
{
    /* the scene's K, B, R (a device-floor nuisance B_q is not judged: not a partner) */
    const unsigned trading =
        res->mask & ~res->floor_mask & (TERM_BIT(TERM_K) | TERM_BIT(TERM_B) | TERM_BIT(TERM_R));
    double n3 = bo->replicas > 4 ? (double)bo->replicas - 3.0 : 1.0;
    double limit = tanh(gsl_cdf_ugaussian_Pinv(1.0 - ANALYZE_AUTO_ALPHA / 2.0) / sqrt(n3));
    bool changed = true;

    limit = limit > ANALYZE_TRADEOFF_CORR ? limit : ANALYZE_TRADEOFF_CORR;
    while (changed) {
        changed = false;
        for (int t = 0; t < TERM_COUNT; t++) {
            struct analyze_term *at = &res->term[t];
            if (!(trading & TERM_BIT(t)) || unpinned(at))
                continue; /* not pinned down itself: unidentifiable already */
            for (int u = 0; u < TERM_COUNT; u++) {
                double r = bo->corr[t][u];
                if (u == t || !(trading & TERM_BIT(u)) || !unpinned(&res->term[u]))
                    continue;
                if (fabs(r) >= limit && fabs(r) > fabs(at->corr)) {
                    at->corr = r;
                    at->corr_with = u;
                    at->tradeoff = changed = true;
                }
            }
        }
    }
}

/* The stationarity findings of a counts record (the KS test thinned past the filter). */
static void stationarity_of(const struct analyze_record *r, const struct analyze_options *opt,
                            struct analyze_result *res)
{
    struct stationarity_options so = {.ks_stride = (size_t)2 << opt->filter_m};
    if (!r->counts)
        return;
    if (opt->filter_m == 0)
        so.ks_stride = 1;
    res->has_stationarity =
        stationarity_analyze(r->counts, r->n, r->lsb, r->tau0, &so, &res->stationarity) == 0;
}

/*
 * A counts record that is constant (every sample the same count: no noise above one LSB)
 * under --fit auto (characterization): not an error but N below the resolution. Its
 * bound is the largest white N for which a record of n iid rounded Gaussian samples is
 * constant with probability >= 5 % (offset at a count's centre, the most likely case):
 * (2 Phi(0.5 / s) - 1)^n = 0.05, N = s lsb sqrt(tau0). N is reported with estimate 0 and
 * interval [0, bound], unidentifiable when it has a truth. True when it took over.
 */
static bool constant_bound(const struct analyze_record *r, const struct analyze_options *opt,
                           const double *injected, struct analyze_result *res)
{
    if (opt->fit != ANALYZE_FIT_AUTO || !r->counts || r->device_lsb != 0.0 || r->n < 2)
        return false;
    double p = (1.0 + pow(0.05, 1.0 / (double)(r->n - res->missing))) / 2.0;
    double sd = 0.5 / gsl_cdf_ugaussian_Pinv(p) * r->lsb * sqrt(r->tau0);
    struct analyze_term *n = &res->term[TERM_N];
    memset(&res->fit, 0, sizeof res->fit);
    res->mask = TERM_BIT(TERM_N);
    res->floor_mask = 0;
    res->dropped_mask = 0;
    *n = (struct analyze_term){.present = true,
                               .estimate = 0.0,
                               .lo = 0.0,
                               .hi = sd,
                               .vlo = 0.0,
                               .vhi = sd,
                               .corr_with = -1,
                               .record_needed_s = NAN};
    n->has_injected = injected != NULL;
    if (injected) {
        n->injected = injected[TERM_N];
        n->effective = effective_n(res, r, opt, injected[TERM_N]);
    }
    n->verdict = injected ? VERDICT_UNIDENTIFIABLE : VERDICT_NONE;
    res->verdict = n->verdict;
    stationarity_of(r, opt, res);
    return true;
}

static bool record_valid(const struct analyze_record *r)
{
    return r && (r->counts ? r->lsb > 0.0 && isfinite(r->lsb) : r->rate != NULL) &&
           r->device_lsb >= 0.0 && isfinite(r->device_lsb) && r->tau0 > 0.0 && isfinite(r->tau0);
}

/* Estimates only (analyze.h): every fitted term with NaN intervals; a term with an
 * injected value not judged, and the gyro then inconclusive. */
static void estimates_only(struct analyze_result *res, const double *injected,
                           const struct analyze_record *r, const struct analyze_options *opt)
{
    struct bootstrap_out bo;

    for (int t = 0; t < TERM_COUNT; t++)
        bo.lo[t] = bo.hi[t] = bo.vlo[t] = bo.vhi[t] = NAN;
    bo.tc_lo = bo.tc_hi = bo.tc_vlo = bo.tc_vhi = NAN;
    fill_terms(res, &bo);
    res->intervals = ANALYZE_INTERVALS_NONE;
    res->vib_hz = (res->mask & TERM_BIT(TERM_V)) ? opt->shape.vib_hz : 0.0;
    res->verdict = VERDICT_NONE;
    for (int t = 0; t <= TERM_COUNT; t++) {
        struct analyze_term *at = t < TERM_COUNT ? &res->term[t] : &res->gm_tc;
        if (!at->present || (t < TERM_COUNT && (res->floor_mask & TERM_BIT(t))))
            continue;
        bool inj = injected && (t < TERM_COUNT || opt->shape.gm_tc_s > 0.0);
        at->has_injected = inj;
        if (inj) {
            at->injected = t < TERM_COUNT ? injected[t] : opt->shape.gm_tc_s;
            at->effective = t == TERM_N ? effective_n(res, r, opt, injected[t]) : at->injected;
            at->verdict = VERDICT_NOT_JUDGED;
            res->verdict = VERDICT_INCONCLUSIVE;
        }
    }
}

/* The fit, its intervals and verdicts of the curve in @res (analyze_record()). */
static int fit_and_judge(const struct analyze_record *r, const struct analyze_options *opt,
                         const struct model_decim *dm, const double *injected,
                         struct analyze_result *res, const uint64_t *m)
{
    struct bootstrap_out bo;
    struct fit_options fo;
    int err = estimate(r, opt, dm, res, &fo, m);

    if (err == -ERANGE && !record_constant(r))
        return -ENODATA; /* a periodic part cancelled at every tau, not a constant record */
    if (err == -ERANGE && constant_bound(r, opt, injected, res))
        return 0;
    if (err)
        return err;
    if (opt->intervals == ANALYZE_INTERVALS_NONE) {
        estimates_only(res, injected, r, opt);
        return 0;
    }
    err = intervals_gof(r, opt, &fo, m, res, &bo);
    if (err)
        return err;
    fill_terms(res, &bo);
    find_tradeoffs(res, &bo);
    res->vib_hz = (res->mask & TERM_BIT(TERM_V)) ? opt->shape.vib_hz : 0.0;
    judge(res, injected, r, opt);
    judge_tc(res, opt, injected, r);
    judge_misfit(res);
    stationarity_of(r, opt, res);
    return 0;
}

int analyze_record(const struct analyze_record *r, const struct analyze_options *opt,
                   const double *injected, struct analyze_result *res)
{
    uint64_t m[ANALYZE_MAX_POINTS];
    uint64_t used;

    if (!record_valid(r) || !opt || !res || opt->mask == 0 || (opt->mask & ~TERM_ALL))
        return -EINVAL;
    memset(res, 0, sizeof *res);
    res->samples = r->n;
    res->family_m = opt->family_m > 1 ? opt->family_m : 1;
    res->verdict_level = verdict_level(opt);
    res->mean_dps = record_mean(r, &used);
    res->missing = r->n - used;
    if (used < 2)
        return -EDOM;
    struct model_decim dm;
    double read_hz = opt->read_rate_hz > 0.0 ? opt->read_rate_hz : 1.0 / r->tau0;
    bool reads = opt->int_rate_hz > read_hz;
    if (reads && model_decim_init(&dm, opt->int_rate_hz, read_hz, opt->filter_m) != 0)
        return -EINVAL;
    res->n_gain = reads ? model_decim_n_gain(&dm) : 1.0;
    int err = curve_points(r, opt, res, m);
    if (err)
        return err;
    curve_bars(r, opt, res);
    if (opt->curve_only)
        return 0;
    err = fit_and_judge(r, opt, reads ? &dm : NULL, injected, res, m);
    res->fit_error = err;
    return err;
}

int analyze_gyro(const int16_t *c, size_t n, double lsb, double tau0,
                 const struct analyze_options *opt, const double *injected,
                 struct analyze_result *res)
{
    struct analyze_record r = {.counts = c, .n = n, .lsb = lsb, .tau0 = tau0};
    if (!c)
        return -EINVAL;
    return analyze_record(&r, opt, injected, res);
}

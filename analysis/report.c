/*
 * report.c - the text table and the JSON report (report.h). JSON through jansson, so
 * escaping and number formatting are a well-kept library's job.
 */
#include "analysis/report.h"

#include "analysis/busnote.h"

#include <errno.h>
#include <jansson.h>
#include <linux/can.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "core/outfile.h"

const char *report_overall(const struct report *r)
{
    return r->failed ? "error" : verdict_name(r->verdict);
}

/* ---- text ---- */

/* An estimates-only gyro's (--intervals none) verdict: why inconclusive (analyze.h). */
static const char *verdict_text(enum verdict v, enum analyze_intervals how, char *buf, size_t sz)
{
    if (how == ANALYZE_INTERVALS_NONE && v == VERDICT_INCONCLUSIVE)
        snprintf(buf, sz, "%s: %s", verdict_name(v), REPORT_NOT_JUDGED);
    else
        snprintf(buf, sz, "%s", verdict_name(v));
    return buf;
}

/* The run's head line with its intervals: the bootstrap's, or none (estimates only). */
static void text_head(FILE *f, const struct report *r)
{
    if (r->intervals != ANALYZE_INTERVALS_NONE) {
        fprintf(f,
                "gyrobench: scene %s, seed %llu, source %s, %zu gyro%s, fit %s, %.0f %% intervals "
                "(parametric bootstrap, %u replicas)\n",
                r->scene, (unsigned long long)r->seed, r->source, r->ngyros,
                r->ngyros == 1 ? "" : "s", r->fit ? r->fit : "scene", 100.0 * r->confidence,
                r->bootstrap);
        return;
    }
    fprintf(f,
            "gyrobench: scene %s, seed %llu, source %s, %zu gyro%s, fit %s, no intervals "
            "(--intervals none: estimates only, nothing judged)\n",
            r->scene, (unsigned long long)r->seed, r->source, r->ngyros, r->ngyros == 1 ? "" : "s",
            r->fit ? r->fit : "scene");
    if (r->fit && strcmp(r->fit, "auto") == 0)
        fprintf(f, "fit auto: terms selected by the chi-square difference test alone (1 %%, "
                   "select.h), without Monte Carlo replicas: no bounds for dropped terms\n");
}

/* A characterized term beside its typical value: the ratio says where the part stands. */
static void text_typical(FILE *f, enum term t, const struct analyze_term *at,
                         const struct typical *typ)
{
    if (!typ || at->has_injected || !isfinite(typ->coef[t]))
        return;
    if (isnan(at->lo)) { /* estimates only (--intervals none) */
        fprintf(f, "       %s: typical %.4g %s (%s): estimate / typical = %.3g\n", term_name(t),
                typ->coef[t], term_unit(t), typ->source, at->estimate / typ->coef[t]);
        return;
    }
    fprintf(f, "       %s: typical %.4g %s (%s): estimate / typical = %.3g [%.3g, %.3g]\n",
            term_name(t), typ->coef[t], term_unit(t), typ->source, at->estimate / typ->coef[t],
            at->lo / typ->coef[t], at->hi / typ->coef[t]);
}
static void text_term_row(FILE *f, const char *name, const char *unit,
                          const struct analyze_term *at, bool vcol);

/* Why an unidentifiable term is: a trade-off, a wide or an open interval. */
static void text_unidentifiable(FILE *f, const char *name, const struct analyze_term *at)
{
    if (at->tradeoff)
        fprintf(f,
                "       %s: trades off with %s (replica correlation %.2f, %s not pinned down); "
                "bound [%.4g, %.4g]\n",
                name, term_name((enum term)at->corr_with), at->corr,
                term_name((enum term)at->corr_with), at->vlo, at->vhi);
    else if (isfinite(at->record_needed_s))
        fprintf(f,
                "       %s: about %.3g s of record would identify it (interval within "
                "a factor %.0f)\n",
                name, at->record_needed_s, ANALYZE_UNIDENTIFIABLE_RATIO);
    else
        fprintf(f, "       %s: the interval is open; a (much) longer record is needed\n", name);
}

/* @vcol: the verdict-interval column (a gyro with verdicts). */
static void text_term_row(FILE *f, const char *name, const char *unit,
                          const struct analyze_term *at, bool vcol)
{
    char inj[32] = "-", eff[32] = "-", ci[64], vci[64] = "-";
    if (at->has_injected) {
        snprintf(inj, sizeof inj, "%.4g", at->injected);
        snprintf(eff, sizeof eff, "%.4g", at->effective);
        snprintf(vci, sizeof vci, "[%.4g, %.4g]", at->vlo, at->vhi);
    }
    snprintf(ci, sizeof ci, isnan(at->lo) ? "-" : "[%.4g, %.4g]", at->lo, at->hi);
    if (isnan(at->vlo)) /* estimates only (--intervals none) */
        snprintf(vci, sizeof vci, "-");
    if (vcol)
        fprintf(f, "    %-2s %-11s %-11s %-11.4g %-24s %-24s %-15s %s\n", name, inj, eff,
                at->estimate, ci, vci, verdict_name(at->verdict), unit);
    else
        fprintf(f, "    %-2s %-11s %-11s %-11.4g %-24s %-15s %s\n", name, inj, eff, at->estimate,
                ci, verdict_name(at->verdict), unit);
    if (at->verdict == VERDICT_UNIDENTIFIABLE)
        text_unidentifiable(f, name, at);
    if (at->verdict == VERDICT_INCONCLUSIVE && at->staircase)
        fprintf(f,
                "       %s: moves less than an LSB beside another input: the rounding's "
                "staircase decides it (inconclusive: sub-LSB staircase)\n",
                name);
    else if (at->verdict == VERDICT_INCONCLUSIVE && at->misfit)
        fprintf(f, "       %s: would pass, but the model misfits the record (inconclusive)\n",
                name);
    else if (at->verdict == VERDICT_INCONCLUSIVE)
        fprintf(f,
                "       %s: the estimate lies outside its own interval: the model does not "
                "describe the record (inconclusive)\n",
                name);
}

/* The fit's goodness of fit (analyze.h "Misfit", gof.h), and the misfit flag. */
static void text_gof(FILE *f, const struct gof_result *q)
{
    if (!q->has) {
        fprintf(f, "    fit: goodness of fit not known (no point where the model is > 0)\n");
        return;
    }
    fprintf(f,
            "    fit: chi2/dof %.3g (chi2 %.4g, %zu points - %u parameters), p = %.3g against "
            "%zu replicas' own fits; largest deviation %+.3g band half-widths at tau %.4g s\n",
            q->chi2_dof, q->chi2, q->points, q->params, q->p, q->replicas, q->worst,
            q->worst_tau_s);
    if (!q->testable)
        fprintf(f,
                "    fit: %zu replicas cannot reach p <= %g (at least %.0f needed): misfit "
                "by chi2 untested\n",
                q->replicas, GOF_MISFIT_LEVEL, ceil(1.0 / GOF_MISFIT_LEVEL - 1.0));
    if (q->misfit)
        fprintf(f,
                "    MODEL MISFIT: %s: the model does not describe the record; no term "
                "passes (inconclusive)\n",
                q->outside && q->by_chi2 ? "the fit's chi2 is beyond the replicas' and an "
                                           "estimate lies outside its own interval"
                : q->outside             ? "an estimate lies outside its own interval"
                                         : "the fit's chi2 is beyond the replicas'");
}

static void text_stationarity(FILE *f, const struct analyze_result *ar)
{
    const struct stationarity_result *s = &ar->stationarity;
    if (!ar->has_stationarity)
        return;
    fprintf(f,
            "    zero offset %.4g deg/s [%.4g, %.4g], trend %.4g deg/s^2 [%.4g, %.4g] "
            "(%.0f %%); %s\n",
            s->mean_dps, s->mean_lo_dps, s->mean_hi_dps, s->slope_dps2, s->slope_lo_dps2,
            s->slope_hi_dps2, 100.0 * s->confidence,
            s->stationary ? "stationary" : "NOT stationary");
    if (!s->stationary)
        fprintf(f, "      %s\n", s->reason);
}

static const char *const ari_axis_name[3] = {"pitch", "roll", "yaw"};

/* The ARI line of a J1939 gyro: axis, late frames, losses found by time, FOMs seen. */
static void text_ari(FILE *f, const struct stream_gyro *s)
{
    fprintf(f,
            "    J1939 ARI %s, id 0x%08X: lost by receive time %llu, late frames %llu, gap slots "
            "undone by the end-of-run count %llu, FOM seen",
            ari_axis_name[s->ari_axis % 3], (unsigned)(s->can_id & CAN_EFF_MASK),
            (unsigned long long)s->lost_by_time, (unsigned long long)s->late,
            (unsigned long long)s->gaps_undone);
    for (unsigned k = 0; k < 4; k++)
        if (s->fom_seen & (1u << k))
            fprintf(f, " %u", k);
    fputc('\n', f);
}

/*
 * The housekeeping line: supply min/max (V), AUX_ADC (V), the final ANGL_OUT (deg), and
 * ANGL_OUT's advance against the integral of the GYRO_OUT counts received (deg).
 */
static void text_hk(FILE *f, const struct report_gyro *g)
{
    const struct stream_gyro *s = g->sg;
    double adv, integ, d = stream_hk_angle_check(s, g->lsb, g->tau0, &adv, &integ);

    fprintf(f,
            "    housekeeping: frames %llu (crc errors %llu, bad %llu), supply %.4f..%.4f V, "
            "AUX_ADC %.4f V, final ANGL_OUT %.5g deg\n",
            (unsigned long long)s->hk_frames, (unsigned long long)s->hk_crc_errors,
            (unsigned long long)s->hk_bad_frames, s->hk_supply_min * FRAME_SUPPLY_LSB_V,
            s->hk_supply_max * FRAME_SUPPLY_LSB_V, s->hk_aux * FRAME_AUX_LSB_V,
            s->hk_angl_last * FRAME_ANGLE_LSB_DEG);
    if (isnan(d))
        fprintf(f, "    ANGL_OUT vs integral of GYRO_OUT: n/a (%s)\n",
                s->hk_frames < 2  ? "fewer than 2 housekeeping frames"
                : s->hk_unaligned ? "housekeeping not aligned with the samples"
                                  : "samples lost between the housekeeping frames");
    else
        fprintf(f,
                "    ANGL_OUT advance %.6g deg - integral of GYRO_OUT %.6g deg = %.3g deg "
                "(ANGL_OUT LSB 0.03663 deg)\n",
                adv, integ, d);
}

/* The term table's head; @vcol: with the verdict-interval column. */
static void text_table_head(FILE *f, bool vcol)
{
    if (vcol)
        fprintf(f, "    %-2s %-11s %-11s %-11s %-24s %-24s %-15s %s\n", "", "injected", "effective",
                "estimate", "interval", "verdict interval", "verdict", "unit");
    else
        fprintf(f, "    %-2s %-11s %-11s %-11s %-24s %-15s %s\n", "", "injected", "effective",
                "estimate", "interval", "verdict", "unit");
}

/* What became of the tau grid asked for (taugrid.h), when not used as asked. */
static void text_grid(FILE *f, const struct report_gyro *g)
{
    char note[512];
    if (taugrid_note_text(&g->ar->grid, g->tau0, note, sizeof note)[0])
        fprintf(f, "    tau grid: %s\n", note);
}

/* --fit auto's dropped candidates: "T < bound unit (dropped by --fit auto, ...)". */
static void text_dropped(FILE *f, const struct analyze_result *ar, const char *unit)
{
    for (int t = 0; t < TERM_COUNT; t++)
        if ((ar->dropped_mask & TERM_BIT(t)) && isnan(ar->drop_bound[t]))
            fprintf(f, "    %s not selected by --fit auto (no bound: no replicas)\n",
                    term_name((enum term)t));
        else if (ar->dropped_mask & TERM_BIT(t))
            fprintf(f, "    %s < %.4g %s (not selected by --fit auto; upper bound at ~95 %%)\n",
                    term_name((enum term)t), ar->drop_bound[t],
                    devtable_term_unit((enum term)t, unit));
}

/* A characterization's chosen model family (family.h), one line. */
static void text_family(FILE *f, const struct analyze_result *ar)
{
    char what[160];
    if (!ar->has_family)
        return;
    family_describe(&ar->family, what, sizeof what);
    fprintf(f,
            "    model family: %s (chosen over M 0..%u%s by chi2 + %.3g x parameters, "
            "margin %.3g)\n",
            what, ar->family.max_filter_m, ar->family.tried_gm ? " with and without G" : "",
            FAMILY_PENALTY_DEFAULT, ar->family.margin);
}

static void text_samples(FILE *f, const struct report_gyro *g, const struct analyze_result *ar,
                         const char *unit)
{
    bool one = strcmp(unit, "1") == 0;
    fprintf(f, "    samples %llu (%llu missing), mean %.6g%s%s, tau0 %.6g s",
            (unsigned long long)ar->samples, (unsigned long long)ar->missing, ar->mean_dps,
            one ? " (dimensionless)" : " ", one ? "" : unit, g->tau0);
    if (g->lsb > 0.0)
        fprintf(f, ", LSB %.5g %s", g->lsb, unit);
    fprintf(f, "\n");
}

/* A gyro without a fit: the error, or the curve and the tables alone (no fit asked for, or
 * the fit failed). */
static void text_no_fit(FILE *f, const struct report_gyro *g, const char *unit)
{
    if (!g->curve && !g->table) {
        fprintf(f, "    analysis failed: %s\n", g->error ? g->error : "unknown error");
        return;
    }
    if (g->error)
        fprintf(f, "    %s\n", g->error);
    if (g->curve)
        text_samples(f, g, g->curve, unit);
    if (g->table)
        devtable_text(f, unit, g->table);
}

static void text_gyro(FILE *f, const struct report_gyro *g, const char *unit)
{
    const struct stream_gyro *s = g->sg;
    if (s && s->ari)
        fprintf(f, "gyro %s  J1939 ARI  frames %llu  lost %llu  bad frames %llu  saturated %llu\n",
                g->name, (unsigned long long)s->frames, (unsigned long long)s->lost,
                (unsigned long long)s->bad_frames, (unsigned long long)s->saturated);
    else if (s)
        fprintf(f,
                "gyro %s  id 0x%0*X%s  frames %llu  lost %llu  crc errors %llu  duplicates %llu  "
                "saturated %llu\n",
                g->name, (s->can_id & CAN_EFF_FLAG) ? 8 : 3, (unsigned)(s->can_id & CAN_EFF_MASK),
                (s->can_id & CAN_EFF_FLAG) ? " (29-bit)" : "", (unsigned long long)s->frames,
                (unsigned long long)s->lost, (unsigned long long)s->crc_errors,
                (unsigned long long)s->duplicates, (unsigned long long)s->saturated);
    else
        fprintf(f, "gyro %s\n", g->name);
    if (s && s->ari)
        text_ari(f, s);
    if (s && s->has_hk)
        text_hk(f, g);
    if (!g->ar) {
        text_no_fit(f, g, unit);
        return;
    }
    if (g->warning)
        fprintf(f, "    warning: %s\n", g->warning);
    text_samples(f, g, g->ar, unit);
    if (g->ar->n_gain != 1.0 && g->ar->term[TERM_N].present)
        fprintf(f,
                "    host reads: N at the read rate, effective N^2 = N^2 x %.5g + LSB^2 tau0/12 "
                "(aliasing and filter overlap, analysis/model.h)\n",
                g->ar->n_gain);
    text_family(f, g->ar);
    bool vcol = g->ar->verdict != VERDICT_NONE;
    text_table_head(f, vcol);
    for (int t = 0; t < TERM_COUNT; t++)
        if (g->ar->term[t].present) {
            text_term_row(f, term_name((enum term)t), devtable_term_unit((enum term)t, unit),
                          &g->ar->term[t], vcol);
            text_typical(f, (enum term)t, &g->ar->term[t], g->typical);
        }
    for (int t = 0; t < TERM_COUNT; t++)
        if (g->ar->floor[t].present)
            fprintf(f,
                    "    %s_q device floor (rounding, fitted as a nuisance, not verdicted): %.4g "
                    "[%.4g, %.4g] %s\n",
                    term_name((enum term)t), g->ar->floor[t].estimate, g->ar->floor[t].lo,
                    g->ar->floor[t].hi, devtable_term_unit((enum term)t, unit));
    if (g->ar->floor_round_lsb > 0.0)
        fprintf(f,
                "    device floor: K's rounding staircase at LSB %.6g, exact (fit.h), in the model, "
                "not fitted\n",
                g->ar->floor_round_lsb);
    text_dropped(f, g->ar, unit);
    if (g->ar->gm_tc.present) {
        text_term_row(f, "Tc", "s (G's correlation time)", &g->ar->gm_tc, vcol);
        if (!g->ar->fit.gm_tc_inside)
            fprintf(f, "       Tc: outside the tau range of the curve: G and Tc unidentifiable\n");
    }
    if (g->ar->term[TERM_V].present)
        fprintf(f, "       V: peak amplitude (RMS = V/sqrt(2)) at the known %.6g Hz\n",
                g->ar->vib_hz);
    if (g->ar->intervals == ANALYZE_INTERVALS_NONE)
        fprintf(f, "    fit: goodness of fit not tested (--intervals none: no replicas)\n");
    else
        text_gof(f, &g->ar->gof);
    text_stationarity(f, g->ar);
    text_grid(f, g);
    if (g->table)
        devtable_text(f, unit, g->table);
    char vt[96];
    fprintf(f, "    verdict: %s\n", verdict_text(g->ar->verdict, g->ar->intervals, vt, sizeof vt));
}

/* Samples of all gyros (timeline positions), for bytes per sample. */
static uint64_t total_samples(const struct report *r)
{
    uint64_t n = 0;
    for (size_t i = 0; r->st && i < r->st->ngyros; i++)
        n += r->st->g[i].n;
    return n;
}

/* The stream's notes (busnote.h), collected for the text and the JSON report. */
static void report_notes(const struct report *r, struct busnote *bn)
{
    const char *names[STREAM_MAX_GYROS];
    for (size_t i = 0; i < r->st->ngyros; i++)
        names[i] = i < r->ngyros && r->g[i].name ? r->g[i].name : "?";
    busnote_collect(r->st, names, r->scene_reads, r->scene_len, r->log_note, bn);
}

static void text_notes(FILE *f, const struct report *r)
{
    static struct busnote bn;
    busnote_foreign_text(f, r->st);
    report_notes(r, &bn);
    for (size_t i = 0; i < bn.n; i++)
        fprintf(f, "note: %s\n", bn.text[i]);
}

static void text_bus(FILE *f, const struct report *r)
{
    fprintf(f, "bus: foreign frames %llu, error frames %llu, remote frames %llu, socket drops ",
            (unsigned long long)r->st->foreign, (unsigned long long)r->st->error_frames,
            (unsigned long long)r->st->remote_frames);
    if (r->drops >= 0)
        fprintf(f, "%lld", (long long)r->drops);
    else
        fprintf(f, "n/a");
    fprintf(f, ", end of run %s", r->st->ended ? "seen" : "not seen");
    if (r->controller && r->controller->state == CANIF_STATE_NA)
        fprintf(f, ", controller n/a (virtual interface)");
    else if (r->controller)
        fprintf(f, ", controller %s", canif_state_name(r->controller->state));
    if (r->controller && r->controller->has_berr)
        fprintf(f, " (tx errors %u, rx errors %u)", r->controller->txerr, r->controller->rxerr);
    fprintf(f, "\n");
    text_notes(f, r);
}

int report_text(FILE *f, const struct report *r)
{
    if (r->fit && strcmp(r->fit, "none") == 0) /* tables alone (--deviation): no fit */
        fprintf(f, "gyrobench: scene %s, source %s, %zu gyro%s, no coefficient fit\n", r->scene,
                r->source, r->ngyros, r->ngyros == 1 ? "" : "s");
    else
        text_head(f, r);
    fprintf(f, "units: rate convention; N is a density (per-sample sigma = N/sqrt(tau0))\n");
    if (r->family_m > 0 && r->intervals != ANALYZE_INTERVALS_NONE)
        fprintf(f,
                "verdicts: family-wise (Sidak), m = %u term%s, each judged on its %.4g %% "
                "interval (the verdict interval): a correct run fails at most %.0f %%\n",
                r->family_m, r->family_m == 1 ? "" : "s", 100.0 * r->family_level,
                100.0 * (1.0 - r->confidence));
    if (r->partial && strstr(r->partial, "during the analysis"))
        fprintf(f,
                "partial: the analysis was cut short (%s): gyros without intervals have "
                "no verdict\n",
                r->partial);
    else if (r->partial)
        fprintf(f, "partial: the capture was cut short (%s): the record ends early\n", r->partial);
    if (r->st)
        text_bus(f, r);
    if (r->peak_rss_kib > 0 && total_samples(r))
        fprintf(f, "resources: peak RSS %ld KiB, %.1f bytes per sample (%llu samples)\n",
                r->peak_rss_kib, (double)r->peak_rss_kib * 1024.0 / (double)total_samples(r),
                (unsigned long long)total_samples(r));
    for (size_t i = 0; i < r->ngyros; i++)
        text_gyro(f, &r->g[i], r->unit ? r->unit : "deg/s");
    char vt[96];
    fprintf(f, "verdict: %s\n",
            r->failed ? report_overall(r) : verdict_text(r->verdict, r->intervals, vt, sizeof vt));
    fflush(f);
    return ferror(f) ? -EIO : 0;
}

/* ---- JSON ---- */

static json_t *real_or_null(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

static json_t *json_term(enum term t, const struct analyze_term *at)
{
    json_t *o = json_object();
    json_object_set_new(o, "unit", json_string(term_unit(t)));
    json_object_set_new(o, "injected", at->has_injected ? real_or_null(at->injected) : json_null());
    json_object_set_new(o, "effective",
                        at->has_injected ? real_or_null(at->effective) : json_null());
    json_object_set_new(o, "estimate", real_or_null(at->estimate));
    json_object_set_new(o, "ci", json_pack("[o,o]", real_or_null(at->lo), real_or_null(at->hi)));
    json_object_set_new(o, "verdict", json_string(verdict_name(at->verdict)));
    json_object_set_new(o, "verdict_interval",
                        at->has_injected
                            ? json_pack("[o,o]", real_or_null(at->vlo), real_or_null(at->vhi))
                            : json_null());
    json_object_set_new(
        o, "tradeoff",
        at->tradeoff
            ? json_pack("{s:s,s:f}", "with", term_name((enum term)at->corr_with), "corr", at->corr)
            : json_null());
    json_object_set_new(o, "record_needed_s", real_or_null(at->record_needed_s));
    if (at->verdict == VERDICT_NOT_JUDGED)
        json_object_set_new(o, "reason", json_string(REPORT_NOT_JUDGED));
    if (at->verdict == VERDICT_INCONCLUSIVE)
        json_object_set_new(o, "reason",
                            json_string(at->staircase ? "sub-LSB staircase"
                                        : at->misfit  ? "model misfit"
                                                      : "estimate outside its own interval"));
    return o;
}

/* "misfit_reason": why the flag is set, or null. */
static json_t *json_misfit_reason(const struct gof_result *q)
{
    if (!q->misfit)
        return json_null();
    if (q->by_chi2 && q->outside)
        return json_string("chi2 beyond the replicas; estimate outside its own interval");
    return json_string(q->outside ? "estimate outside its own interval"
                                  : "chi2 beyond the replicas");
}

/* "fit_quality": the goodness of fit and the misfit flag (report.h, gof.h). */
static json_t *json_gof(const struct gof_result *q)
{
    if (!q->has)
        return json_null();
    json_t *o =
        json_pack("{s:o,s:I,s:i,s:o,s:o,s:I,s:f,s:b}", "chi2", real_or_null(q->chi2), "points",
                  (json_int_t)q->points, "params", (int)q->params, "chi2_dof",
                  real_or_null(q->chi2_dof), "p", real_or_null(q->p), "replicas",
                  (json_int_t)q->replicas, "level", GOF_MISFIT_LEVEL, "testable", q->testable);
    json_object_set_new(o, "dof", json_integer((json_int_t)q->points - (json_int_t)q->params));
    json_object_set_new(o, "worst_deviation",
                        json_pack("{s:o,s:o}", "bands", real_or_null(q->worst), "tau_s",
                                  real_or_null(q->worst_tau_s)));
    return o;
}

/* G's object gains "tc" (its correlation time, same fields, unit "s", and "inside": Tc
 * within the curve's tau range); V's gains "frequency_hz" and "amplitude": "peak". */
static json_t *json_term_full(enum term t, const struct analyze_result *ar)
{
    json_t *o = json_term(t, &ar->term[t]);
    if (t == TERM_G && ar->gm_tc.present) {
        json_t *tc = json_term(t, &ar->gm_tc);
        json_object_set_new(tc, "unit", json_string("s"));
        json_object_set_new(tc, "inside", json_boolean(ar->fit.gm_tc_inside));
        json_object_set_new(o, "tc", tc);
    }
    if (t == TERM_V) {
        json_object_set_new(o, "frequency_hz", real_or_null(ar->vib_hz));
        json_object_set_new(o, "amplitude", json_string("peak"));
    }
    return o;
}

static json_t *json_avar(const struct analyze_result *ar)
{
    json_t *a = json_array();
    for (size_t i = 0; i < ar->npts; i++) {
        const struct avar_point *p = &ar->pts[i];
        json_array_append_new(
            a, json_pack("{s:o,s:I,s:I,s:o,s:o,s:o,s:[o,o]}", "tau_s", json_real(p->tau_s), "m",
                         (json_int_t)p->m, "clusters", (json_int_t)p->clusters, "avar",
                         real_or_null(p->avar), "adev", real_or_null(sqrt(p->avar)), "edf",
                         real_or_null(ar->edf[i]), "ci", real_or_null(ar->curve_lo[i]),
                         real_or_null(ar->curve_hi[i])));
    }
    return a;
}

static json_t *json_stationarity(const struct analyze_result *ar)
{
    const struct stationarity_result *s = &ar->stationarity;
    if (!ar->has_stationarity)
        return json_null();
    json_t *o = json_pack(
        "{s:o,s:[o,o],s:o,s:[o,o],s:f,s:b,s:s,s:I}", "mean_dps", real_or_null(s->mean_dps),
        "mean_ci", real_or_null(s->mean_lo_dps), real_or_null(s->mean_hi_dps), "trend_dps2",
        real_or_null(s->slope_dps2), "trend_ci", real_or_null(s->slope_lo_dps2),
        real_or_null(s->slope_hi_dps2), "confidence", s->confidence, "stationary", s->stationary,
        "reason", s->reason, "window_samples", (json_int_t)s->window);
    json_t *seg = json_array(), *ma = json_array();
    for (unsigned i = 0; i < s->segments; i++)
        json_array_append_new(
            seg, json_pack("{s:I,s:I,s:o,s:o,s:o}", "start", (json_int_t)s->seg[i].start, "len",
                           (json_int_t)s->seg[i].len, "mean_dps", real_or_null(s->seg[i].mean_dps),
                           "ks_d", i ? real_or_null(s->pair[i - 1].d) : json_null(), "ks_p",
                           i ? real_or_null(s->pair[i - 1].p) : json_null()));
    for (size_t i = 0; i < s->curve_len; i++)
        json_array_append_new(
            ma, json_pack("[o,o]", real_or_null(s->curve_t_s[i]), real_or_null(s->curve_dps[i])));
    json_object_set_new(o, "segments", seg);
    json_object_set_new(o, "moving_average", ma);
    return o;
}

static json_t *json_counters(const struct report_gyro *g)
{
    const struct stream_gyro *s = g->sg;
    if (!s)
        return json_pack("{s:s}", "name", g->name);
    return json_pack("{s:s,s:I,s:s,s:I,s:I,s:I,s:I,s:I,s:I,s:I}", "name", g->name, "can_id",
                     (json_int_t)(s->can_id & CAN_EFF_MASK), "id_format",
                     (s->can_id & CAN_EFF_FLAG) ? "extended" : "standard", "frames",
                     (json_int_t)s->frames, "lost_samples", (json_int_t)s->lost, "duplicates",
                     (json_int_t)s->duplicates, "crc_errors", (json_int_t)s->crc_errors,
                     "bad_frames", (json_int_t)s->bad_frames, "saturated", (json_int_t)s->saturated,
                     "stale", (json_int_t)s->stale);
}

/* "typical": {"value", "source"} for a characterized term with a typical value, else null. */
static json_t *json_typical(enum term t, const struct analyze_term *at, const struct typical *typ)
{
    if (!typ || at->has_injected || !isfinite(typ->coef[t]))
        return json_null();
    return json_pack("{s:f,s:s}", "value", typ->coef[t], "source", typ->source);
}

/* "dropped": {"K": {"unit", "bound"}, ...}: --fit auto's dropped candidates, "< bound". */
static json_t *json_dropped(const struct analyze_result *ar)
{
    json_t *o = json_object();
    for (int t = 0; t < TERM_COUNT; t++)
        if (ar->dropped_mask & TERM_BIT(t))
            json_object_set_new(o, term_name((enum term)t),
                                json_pack("{s:s,s:o}", "unit", term_unit((enum term)t), "bound",
                                          real_or_null(ar->drop_bound[t])));
    return o;
}

/* "device_floor": {"N": {"unit", "estimate", "ci"}, "B": ...} of the nuisance terms. */
static json_t *json_floor(const struct analyze_result *ar)
{
    json_t *o = json_object();
    for (int t = 0; t < TERM_COUNT; t++) {
        const struct analyze_term *at = &ar->floor[t];
        if (at->present)
            json_object_set_new(o, term_name((enum term)t),
                                json_pack("{s:s,s:o,s:[o,o]}", "unit", term_unit((enum term)t),
                                          "estimate", real_or_null(at->estimate), "ci",
                                          real_or_null(at->lo), real_or_null(at->hi)));
    }
    return o;
}

/* The tau grid: points asked and analyzed, and what was left out (taugrid.h). */
static json_t *json_grid(const struct report_gyro *g)
{
    const struct taugrid_note *n = &g->ar->grid;
    char note[512];
    json_t *o = json_pack("{s:I,s:I,s:I,s:I,s:I,s:I,s:I,s:f}", "asked", (json_int_t)n->asked,
                          "used", (json_int_t)n->used, "thinned", (json_int_t)n->thinned, "below",
                          (json_int_t)n->below, "beyond", (json_int_t)n->beyond, "merged",
                          (json_int_t)n->merged, "rounded", (json_int_t)n->rounded, "stop_tau_s",
                          n->stop_tau_s);
    taugrid_note_text(n, g->tau0, note, sizeof note);
    json_object_set_new(o, "note", note[0] ? json_string(note) : json_null());
    return o;
}

/* "model_family" (family.h): the chosen family and every admissible candidate. */
static json_t *json_family(const struct analyze_result *ar)
{
    const struct family_result *fr = &ar->family;
    json_t *cands = json_array();
    for (unsigned m = 0; m <= fr->max_filter_m; m++)
        for (int g = 0; g < 2; g++) {
            const struct family_fit *c = &fr->fam[m][g];
            if (c->ok)
                json_array_append_new(cands,
                                      json_pack("{s:I,s:b,s:f,s:I,s:f}", "filter_m", (json_int_t)m,
                                                "gm", g, "chi2", c->chi2, "parameters",
                                                (json_int_t)c->k, "crit", c->crit));
        }
    json_t *o = json_pack("{s:I,s:b,s:f,s:I}", "filter_m", (json_int_t)fr->filter_m, "gm", fr->gm,
                          "penalty", FAMILY_PENALTY_DEFAULT, "points", (json_int_t)fr->points);
    json_object_set_new(o, "margin", real_or_null(fr->margin));
    json_object_set_new(o, "gm_tc_s", fr->gm ? json_real(fr->gm_tc_s) : json_null());
    json_object_set_new(o, "candidates", cands);
    return o;
}

/* A gyro without a fit (text_no_fit()): the curve and the tables, or only the error. */
static void json_no_fit(json_t *o, const struct report_gyro *g, const char *unit)
{
    bool kept = g->curve || g->table;
    json_object_set_new(o, "verdict", json_string(kept && !g->error ? "none" : "error"));
    json_object_set_new(o, "fit_failed", json_boolean(kept && g->error));
    if (g->curve) {
        json_object_set_new(o, "samples", json_integer((json_int_t)g->curve->samples));
        json_object_set_new(o, "missing_samples", json_integer((json_int_t)g->curve->missing));
        json_object_set_new(o, "mean_dps", real_or_null(g->curve->mean_dps));
        json_object_set_new(o, "avar", json_avar(g->curve));
    }
    if (g->table)
        json_object_set_new(o, "deviations", devtable_json(unit, g->table));
}

static json_t *json_gyro(const struct report_gyro *g, const char *unit)
{
    json_t *o = json_counters(g);
    if (g->sg && g->sg->ari) {
        json_object_set_new(o, "can_id", json_integer((json_int_t)(g->sg->can_id & CAN_EFF_MASK)));
        json_object_set_new(
            o, "j1939",
            json_pack("{s:s,s:I,s:I,s:I,s:I}", "axis", ari_axis_name[g->sg->ari_axis % 3],
                      "lost_by_time", (json_int_t)g->sg->lost_by_time, "late_frames",
                      (json_int_t)g->sg->late, "gaps_undone", (json_int_t)g->sg->gaps_undone,
                      "fom_seen", (json_int_t)g->sg->fom_seen));
    }
    if (g->sg && g->sg->has_hk) {
        const struct stream_gyro *s = g->sg;
        double adv, integ, d = stream_hk_angle_check(s, g->lsb, g->tau0, &adv, &integ);
        json_t *hk = json_pack(
            "{s:I,s:I,s:I,s:I,s:f,s:f,s:f,s:f,s:f,s:f}", "frames", (json_int_t)s->hk_frames,
            "crc_errors", (json_int_t)s->hk_crc_errors, "bad_frames", (json_int_t)s->hk_bad_frames,
            "unaligned", (json_int_t)s->hk_unaligned, "supply_min_v",
            s->hk_supply_min * FRAME_SUPPLY_LSB_V, "supply_max_v",
            s->hk_supply_max * FRAME_SUPPLY_LSB_V, "aux_adc_v", s->hk_aux * FRAME_AUX_LSB_V,
            "angle_final_deg", s->hk_angl_last * FRAME_ANGLE_LSB_DEG, "angle_advance_deg", adv,
            "angle_integral_deg", integ);
        json_object_set_new(hk, "angle_diff_deg", real_or_null(d));
        json_object_set_new(o, "housekeeping", hk);
    }
    json_object_set_new(o, "tau0_s", json_real(g->tau0));
    /* a rate record (CSV/raw in deg/s) has no resolution: null, not 0 */
    json_object_set_new(o, "lsb_dps", g->lsb > 0.0 ? json_real(g->lsb) : json_null());
    json_object_set_new(o, "error", g->error ? json_string(g->error) : json_null());
    json_object_set_new(o, "warning", g->warning ? json_string(g->warning) : json_null());
    if (!g->ar) {
        json_no_fit(o, g, unit);
        return o;
    }
    if (g->table)
        json_object_set_new(o, "deviations", devtable_json(unit, g->table));
    json_object_set_new(o, "samples", json_integer((json_int_t)g->ar->samples));
    json_object_set_new(o, "missing_samples", json_integer((json_int_t)g->ar->missing));
    json_object_set_new(o, "mean_dps", real_or_null(g->ar->mean_dps));
    json_object_set_new(o, "n_gain", json_real(g->ar->n_gain)); /* N_eff^2 / N^2 before rounding */
    json_object_set_new(o, "verdict", json_string(verdict_name(g->ar->verdict)));
    if (g->ar->intervals == ANALYZE_INTERVALS_NONE && g->ar->verdict == VERDICT_INCONCLUSIVE)
        json_object_set_new(o, "verdict_reason", json_string(REPORT_NOT_JUDGED));
    json_object_set_new(o, "misfit", json_boolean(g->ar->gof.misfit));
    json_object_set_new(o, "misfit_reason", json_misfit_reason(&g->ar->gof));
    json_object_set_new(o, "fit_quality", json_gof(&g->ar->gof));
    json_t *terms = json_object();
    for (int t = 0; t < TERM_COUNT; t++)
        if (g->ar->term[t].present) {
            json_t *jt = json_term_full((enum term)t, g->ar);
            json_object_set_new(jt, "typical",
                                json_typical((enum term)t, &g->ar->term[t], g->typical));
            json_object_set_new(terms, term_name((enum term)t), jt);
        }
    json_object_set_new(o, "terms", terms);
    if (g->ar->floor_mask) /* the device floor, nuisance terms: no verdict */
        json_object_set_new(o, "device_floor", json_floor(g->ar));
    else if (g->ar->floor_round_lsb > 0.0) /* the exact staircase, in the model */
        json_object_set_new(o, "device_floor",
                            json_pack("{s:{s:s,s:f}}", "staircase", "model",
                                      "exact rounding of a rate random walk (fit.h)", "lsb",
                                      g->ar->floor_round_lsb));
    json_object_set_new(o, "tau_grid", json_grid(g));
    if (g->ar->dropped_mask) /* --fit auto: upper bounds of the terms it dropped */
        json_object_set_new(o, "dropped", json_dropped(g->ar));
    if (g->ar->has_family) /* a characterization that chose its model family */
        json_object_set_new(o, "model_family", json_family(g->ar));
    json_object_set_new(o, "avar", json_avar(g->ar));
    json_object_set_new(o, "stationarity", json_stationarity(g->ar));
    return o;
}

static void json_notes(json_t *bus, const struct report *r)
{
    static struct busnote bn;
    json_t *a = json_array();
    report_notes(r, &bn);
    for (size_t i = 0; a && i < bn.n; i++)
        json_array_append_new(a, json_string(bn.text[i]));
    json_object_set_new(bus, "end_stopped", json_boolean(r->st->ended && r->st->end.stopped));
    json_object_set_new(bus, "foreign_ids", busnote_foreign_json(r->st));
    json_object_set_new(bus, "foreign_other", json_integer((json_int_t)r->st->foreign_other));
    json_object_set_new(bus, "notes", a);
}

static json_t *json_bus(const struct report *r)
{
    if (!r->st)
        return json_null();
    json_t *bus = json_pack("{s:I,s:I,s:I,s:b,s:I}", "foreign_frames", (json_int_t)r->st->foreign,
                            "error_frames", (json_int_t)r->st->error_frames, "remote_frames",
                            (json_int_t)r->st->remote_frames, "end_of_run", r->st->ended,
                            "end_samples", (json_int_t)r->st->end.samples);
    json_object_set_new(bus, "socket_drops",
                        r->drops >= 0 ? json_integer((json_int_t)r->drops) : json_null());
    json_object_set_new(bus, "controller_state",
                        r->controller ? json_string(canif_state_name(r->controller->state))
                                      : json_null());
    const struct canif_status *c = r->controller;
    json_object_set_new(bus, "tx_errors", c && c->has_berr ? json_integer(c->txerr) : json_null());
    json_object_set_new(bus, "rx_errors", c && c->has_berr ? json_integer(c->rxerr) : json_null());
    json_notes(bus, r);
    return bus;
}

static json_t *json_resources(const struct report *r)
{
    if (r->peak_rss_kib <= 0)
        return json_null();
    uint64_t n = total_samples(r);
    return json_pack("{s:I,s:o}", "peak_rss_kib", (json_int_t)r->peak_rss_kib, "bytes_per_sample",
                     n ? json_real((double)r->peak_rss_kib * 1024.0 / (double)n) : json_null());
}

static json_t *json_report(const struct report *r)
{
    json_t *root = json_pack("{s:s,s:i,s:s,s:I,s:s,s:s,s:s,s:f,s:i}", "schema", "gyrobench-report",
                             "schema_version", REPORT_SCHEMA_VERSION, "scene", r->scene, "seed",
                             (json_int_t)r->seed, "source", r->source, "verdict", report_overall(r),
                             "fit", r->fit ? r->fit : "scene", "confidence", r->confidence,
                             "bootstrap_replicas", (int)r->bootstrap);
    json_object_set_new(root, "intervals",
                        json_string(r->intervals == ANALYZE_INTERVALS_NONE ? "none" : "bootstrap"));
    if (r->unit && strcmp(r->unit, "deg/s") != 0) /* a record in another unit: say it */
        json_object_set_new(root, "rate_unit", json_string(r->unit));
    json_object_set_new(root, "family",
                        r->family_m > 0 ? json_pack("{s:s,s:i,s:f}", "rule", "sidak", "m",
                                                    (int)r->family_m, "level", r->family_level)
                                        : json_null());
    json_object_set_new(root, "partial", json_boolean(r->partial != NULL));
    json_object_set_new(root, "partial_reason", r->partial ? json_string(r->partial) : json_null());
    json_object_set_new(root, "resources", json_resources(r));
    json_object_set_new(root, "bus", json_bus(r));
    json_t *gyros = json_array();
    for (size_t i = 0; i < r->ngyros; i++)
        json_array_append_new(gyros, json_gyro(&r->g[i], r->unit ? r->unit : "deg/s"));
    json_object_set_new(root, "gyros", gyros);
    return root;
}

/* The document and a final newline to @f. Return: 0 or -EIO. */
static int json_put(json_t *root, FILE *f)
{
    return json_dumpf(root, f, JSON_INDENT(2) | JSON_REAL_PRECISION(10)) != 0 ||
                   fputc('\n', f) == EOF
               ? -EIO
               : 0;
}

int report_json_write(const char *path, const struct report *r)
{
    struct outfile of;
    json_t *root = json_report(r);
    int err;

    if (!root)
        return -ENOMEM;
    if ((err = outfile_open(&of, path)) != 0) { /* "-": stdout, for scripts */
        json_decref(root);
        return err;
    }
    err = json_put(root, of.f);
    if (err)
        err = outfile_fail(&of, err); /* never leave a half-written report behind */
    else
        err = outfile_commit(&of);
    json_decref(root);
    return err;
}

/* ---- CSV ---- */

static void csv_gyro(FILE *f, const struct report_gyro *g)
{
    const struct analyze_result *ar = g->ar ? g->ar : g->curve;
    for (size_t i = 0; ar && i < ar->npts; i++) {
        const struct avar_point *p = &ar->pts[i];
        fprintf(f, "%s,%.17g,%llu,%llu,%.17g,%.17g,%.10g,%.10g,%.10g\n", g->name, p->tau_s,
                (unsigned long long)p->m, (unsigned long long)p->clusters, p->avar, sqrt(p->avar),
                ar->edf[i], ar->curve_lo[i], ar->curve_hi[i]);
    }
}

int report_avar_csv(const char *path, const struct report *r)
{
    struct outfile of;
    int err = outfile_open(&of, path);

    if (err)
        return err;
    fprintf(of.f, "gyro,tau_s,m,clusters,avar,adev,edf,ci_lo,ci_hi\n");
    for (size_t i = 0; i < r->ngyros; i++)
        csv_gyro(of.f, &r->g[i]);
    return outfile_commit(&of);
}

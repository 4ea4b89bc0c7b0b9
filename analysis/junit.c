/*
 * junit.c - the report as JUnit XML through libxml2's text writer (junit.h).
 */
#include "analysis/junit.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <libxml/xmlwriter.h>

#include "core/outfile.h"

/* Outcome counts of the whole report. */
struct tally {
    unsigned tests, failures, errors, skipped;
};

static void count(const struct report *r, struct tally *t)
{
    memset(t, 0, sizeof *t);
    for (size_t i = 0; i < r->ngyros; i++) {
        const struct analyze_result *ar = r->g[i].ar;
        if (!ar) {
            t->tests++, t->errors++;
            continue;
        }
        for (int k = 0; k <= TERM_COUNT; k++) {
            const struct analyze_term *at = k < TERM_COUNT ? &ar->term[k] : &ar->gm_tc;
            if (!at->present)
                continue;
            t->tests++;
            t->failures += at->verdict == VERDICT_FAIL || at->verdict == VERDICT_UNIDENTIFIABLE ||
                           at->verdict == VERDICT_INCONCLUSIVE;
            t->skipped += at->verdict == VERDICT_NONE || at->verdict == VERDICT_NOT_JUDGED;
        }
    }
}

static int attr_u(xmlTextWriterPtr w, const char *name, unsigned v)
{
    return xmlTextWriterWriteFormatAttribute(w, BAD_CAST name, "%u", v);
}

static int tally_attrs(xmlTextWriterPtr w, const struct tally *t)
{
    return attr_u(w, "tests", t->tests) < 0 || attr_u(w, "failures", t->failures) < 0 ||
                   attr_u(w, "errors", t->errors) < 0 || attr_u(w, "skipped", t->skipped) < 0
               ? -1
               : 0;
}

static int property(xmlTextWriterPtr w, const char *name, const char *value)
{
    if (xmlTextWriterStartElement(w, BAD_CAST "property") < 0 ||
        xmlTextWriterWriteAttribute(w, BAD_CAST "name", BAD_CAST name) < 0 ||
        xmlTextWriterWriteAttribute(w, BAD_CAST "value", BAD_CAST value) < 0)
        return -1;
    return xmlTextWriterEndElement(w) < 0 ? -1 : 0;
}

/* Each analyzed gyro's goodness of fit (gof.h) as properties "fit.GYRO.*": chi2_dof,
 * p, replicas, worst_deviation (band half-widths), worst_tau_s, misfit (true/false). */
static int gof_properties(xmlTextWriterPtr w, const struct report *r)
{
    char name[128], buf[64];
    int e = 0;

    for (size_t i = 0; i < r->ngyros && !e; i++) {
        const struct gof_result *q = r->g[i].ar ? &r->g[i].ar->gof : NULL;
        if (!q || !q->has)
            continue;
        const char *key[] = {"chi2_dof", "p", "replicas", "worst_deviation", "worst_tau_s"};
        double val[] = {q->chi2_dof, q->p, (double)q->replicas, q->worst, q->worst_tau_s};
        for (size_t k = 0; k < sizeof key / sizeof *key && !e; k++) {
            snprintf(name, sizeof name, "fit.%s.%s", r->g[i].name, key[k]);
            snprintf(buf, sizeof buf, "%.4g", val[k]);
            e = property(w, name, buf) < 0;
        }
        snprintf(name, sizeof name, "fit.%s.misfit", r->g[i].name);
        e = e || property(w, name, q->misfit ? "true" : "false") < 0;
    }
    return e ? -1 : 0;
}

static int properties(xmlTextWriterPtr w, const struct report *r)
{
    char buf[64];
    int e = xmlTextWriterStartElement(w, BAD_CAST "properties") < 0;

    e = e || property(w, "source", r->source ? r->source : "") < 0;
    snprintf(buf, sizeof buf, "%llu", (unsigned long long)r->seed);
    e = e || property(w, "seed", buf) < 0;
    e = e || property(w, "fit", r->fit ? r->fit : "") < 0;
    snprintf(buf, sizeof buf, "%g", r->confidence);
    e = e || property(w, "confidence", buf) < 0;
    snprintf(buf, sizeof buf, "%u", r->bootstrap);
    e = e || property(w, "bootstrap_replicas", buf) < 0;
    e = e || property(w, "verdict", report_overall(r)) < 0;
    if (r->family_m > 0) {
        e = e || property(w, "verdict_rule", "sidak") < 0;
        snprintf(buf, sizeof buf, "%u", r->family_m);
        e = e || property(w, "verdict_family_m", buf) < 0;
        snprintf(buf, sizeof buf, "%g", r->family_level);
        e = e || property(w, "verdict_level", buf) < 0;
    }
    e = e || gof_properties(w, r) < 0;
    return e || xmlTextWriterEndElement(w) < 0 ? -1 : 0;
}

/* The failure (or skipped) element of one term, with its numbers in the message. */
/* What a testcase is about: a term, or G's correlation time. */
struct subject {
    const char *name, *describe, *unit;
};

/* A fail's or an unidentifiable term's message, the verdict interval's level @r's. */
static void failure_message(char *msg, size_t sz, const struct subject *sj,
                            const struct analyze_term *at, const struct report *r)
{
    const char *unit = sj->unit, *name = sj->name;
    double conf = 100 * r->confidence, level = 100 * r->family_level;

    if (at->verdict == VERDICT_FAIL)
        snprintf(msg, sz,
                 "%s = %.4g %s, %.0f %% interval [%.4g, %.4g] %s, verdict interval (%.4g %%, "
                 "Sidak m = %u) [%.4g, %.4g]: effective truth %.4g %s (injected %.4g) outside it",
                 name, at->estimate, unit, conf, at->lo, at->hi, unit, level, r->family_m, at->vlo,
                 at->vhi, at->effective, unit, at->injected);
    else if (at->verdict == VERDICT_INCONCLUSIVE && (at->staircase || at->misfit))
        snprintf(msg, sz,
                 "%s inconclusive: %s: estimate %.4g %s, %.0f %% interval [%.4g, %.4g] %s "
                 "(effective truth %.4g)",
                 name,
                 at->staircase ? "sub-LSB staircase (the term moves less than an LSB beside "
                                 "another input, staircase.h)"
                               : "model misfit (the gyro's fit does not describe the record, "
                                 "fit.*.p)",
                 at->estimate, unit, conf, at->lo, at->hi, unit, at->effective);
    else if (at->verdict == VERDICT_INCONCLUSIVE)
        snprintf(msg, sz,
                 "%s inconclusive: estimate %.4g %s outside its own %.0f %% interval [%.4g, %.4g] "
                 "%s: the model does not describe the record (effective truth %.4g)",
                 name, at->estimate, unit, conf, at->lo, at->hi, unit, at->effective);
    else if (at->tradeoff)
        snprintf(msg, sz,
                 "%s unidentifiable: trades off with %s (replica correlation %.2f, %s not "
                 "pinned down); bound [%.4g, %.4g] %s (%.4g %%, effective truth %.4g)",
                 name, term_name((enum term)at->corr_with), at->corr,
                 term_name((enum term)at->corr_with), at->vlo, at->vhi, unit, level, at->effective);
    else
        snprintf(msg, sz,
                 "%s unidentifiable: %.0f %% interval [%.4g, %.4g] %s is wider than a factor 10 "
                 "(effective truth %.4g); record needed about %.3g s",
                 name, conf, at->lo, at->hi, unit, at->effective, at->record_needed_s);
}

static int term_outcome(xmlTextWriterPtr w, const struct subject *sj, const struct analyze_term *at,
                        const struct report *r)
{
    double confidence = r->confidence;
    const char *unit = sj->unit, *name = sj->name;
    char msg[512];

    if (at->verdict == VERDICT_PASS)
        return 0;
    if (isnan(at->lo)) /* estimates only: skipped, judged or not (report.h's reason) */
        snprintf(msg, sizeof msg, "%s = %.4g %s, not judged: %s", name, at->estimate, unit,
                 REPORT_NOT_JUDGED);
    if (isnan(at->lo) || at->verdict == VERDICT_NONE) {
        if (!isnan(at->lo))
            snprintf(msg, sizeof msg,
                     "%s = %.4g %s, %.0f %% interval [%.4g, %.4g] (no injected value)", name,
                     at->estimate, unit, 100 * confidence, at->lo, at->hi);
        return xmlTextWriterStartElement(w, BAD_CAST "skipped") < 0 ||
                       xmlTextWriterWriteAttribute(w, BAD_CAST "message", BAD_CAST msg) < 0 ||
                       xmlTextWriterEndElement(w) < 0
                   ? -1
                   : 0;
    }
    failure_message(msg, sizeof msg, sj, at, r);
    const char *type = at->verdict == VERDICT_FAIL           ? "fail"
                       : at->misfit                          ? "misfit"
                       : at->verdict == VERDICT_INCONCLUSIVE ? "inconclusive"
                                                             : "unidentifiable";
    return xmlTextWriterStartElement(w, BAD_CAST "failure") < 0 ||
                   xmlTextWriterWriteAttribute(w, BAD_CAST "type", BAD_CAST type) < 0 ||
                   xmlTextWriterWriteAttribute(w, BAD_CAST "message", BAD_CAST msg) < 0 ||
                   xmlTextWriterWriteString(w, BAD_CAST msg) < 0 || xmlTextWriterEndElement(w) < 0
               ? -1
               : 0;
}

/* Every term's numbers as the testcase's system-out, pass or not. */
static int term_numbers(xmlTextWriterPtr w, const struct subject *sj, const struct analyze_term *at,
                        double confidence)
{
    char msg[512];
    int n = isnan(at->lo)
                ? snprintf(msg, sizeof msg, "%s (%s): estimate %.6g %s, %s", sj->name, sj->describe,
                           at->estimate, sj->unit, REPORT_NOT_JUDGED)
                : snprintf(msg, sizeof msg,
                           "%s (%s): estimate %.6g %s, %.0f %% interval [%.6g, %.6g]", sj->name,
                           sj->describe, at->estimate, sj->unit, 100 * confidence, at->lo, at->hi);
    if (at->has_injected)
        snprintf(msg + n, sizeof msg - (size_t)n, ", injected %.6g, effective truth %.6g; %s",
                 at->injected, at->effective, verdict_name(at->verdict));
    return xmlTextWriterWriteElement(w, BAD_CAST "system-out", BAD_CAST msg) < 0 ? -1 : 0;
}

static int testcase_start(xmlTextWriterPtr w, const char *classname, const char *name)
{
    return xmlTextWriterStartElement(w, BAD_CAST "testcase") < 0 ||
                   xmlTextWriterWriteAttribute(w, BAD_CAST "classname", BAD_CAST classname) < 0 ||
                   xmlTextWriterWriteAttribute(w, BAD_CAST "name", BAD_CAST name) < 0 ||
                   xmlTextWriterWriteAttribute(w, BAD_CAST "time", BAD_CAST "0") < 0
               ? -1
               : 0;
}

static int gyro_cases(xmlTextWriterPtr w, const struct report *r, const struct report_gyro *g)
{
    char cls[256];

    snprintf(cls, sizeof cls, "%s.%s", r->scene ? r->scene : "record", g->name);
    if (!g->ar) {
        const char *why = g->error ? g->error : "analysis failed";
        return testcase_start(w, cls, "analysis") < 0 ||
                       xmlTextWriterStartElement(w, BAD_CAST "error") < 0 ||
                       xmlTextWriterWriteAttribute(w, BAD_CAST "type", BAD_CAST "error") < 0 ||
                       xmlTextWriterWriteAttribute(w, BAD_CAST "message", BAD_CAST why) < 0 ||
                       xmlTextWriterEndElement(w) < 0 || xmlTextWriterEndElement(w) < 0
                   ? -1
                   : 0;
    }
    for (int k = 0; k <= TERM_COUNT; k++) {
        /* k == TERM_COUNT: G's correlation time, a testcase "Tc" of its own */
        const struct analyze_term *at = k < TERM_COUNT ? &g->ar->term[k] : &g->ar->gm_tc;
        const struct subject sj =
            k < TERM_COUNT ? (struct subject){term_name((enum term)k), term_describe((enum term)k),
                                              term_unit((enum term)k)}
                           : (struct subject){"Tc", "G's correlation time", "s"};
        if (!at->present)
            continue;
        if (testcase_start(w, cls, sj.name) < 0 || term_outcome(w, &sj, at, r) < 0 ||
            term_numbers(w, &sj, at, r->confidence) < 0 || xmlTextWriterEndElement(w) < 0)
            return -1;
    }
    return 0;
}

static int write_doc(xmlTextWriterPtr w, const struct report *r)
{
    struct tally t;

    count(r, &t);
    if (xmlTextWriterSetIndent(w, 1) < 0 ||
        xmlTextWriterStartDocument(w, NULL, "UTF-8", NULL) < 0 ||
        xmlTextWriterStartElement(w, BAD_CAST "testsuites") < 0 ||
        xmlTextWriterWriteAttribute(w, BAD_CAST "name", BAD_CAST "gyrobench") < 0 ||
        tally_attrs(w, &t) < 0 || xmlTextWriterStartElement(w, BAD_CAST "testsuite") < 0 ||
        xmlTextWriterWriteAttribute(w, BAD_CAST "name", BAD_CAST(r->scene ? r->scene : "record")) <
            0 ||
        tally_attrs(w, &t) < 0 || properties(w, r) < 0)
        return -1;
    for (size_t i = 0; i < r->ngyros; i++)
        if (gyro_cases(w, r, &r->g[i]) < 0)
            return -1;
    return xmlTextWriterEndDocument(w) < 0 ? -1 : 0; /* closes every open element */
}

int junit_write(const char *path, const struct report *r)
{
    struct outfile of;
    xmlBufferPtr buf = xmlBufferCreate();
    xmlTextWriterPtr w = buf ? xmlNewTextWriterMemory(buf, 0) : NULL;
    if (!w) {
        xmlBufferFree(buf);
        return -ENOMEM;
    }
    int bad = write_doc(w, r);
    xmlFreeTextWriter(w);                              /* flushes into buf */
    int err = bad ? -ENOMEM : outfile_open(&of, path); /* "-": stdout */
    if (!err) {
        size_t len = (size_t)xmlBufferLength(buf);
        if (fwrite(xmlBufferContent(buf), 1, len, of.f) != len)
            of.err = of.err ? of.err : -EIO;
        err = outfile_commit(&of); /* a short write above is of.err: the file is removed */
    }
    xmlBufferFree(buf);
    return err;
}

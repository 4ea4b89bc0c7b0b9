/*
 * gridstat.c - the calibration map's summary, targets and outputs (gridstat.h).
 */
#include "bench/gridstat.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>

#include "analysis/plot.h"
#include "bench/calib.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* One term's counts and bias over the runs of its cell. */
static void term_stats(const struct grid_run *const *rr, size_t n, int t, struct gridstat_term *s)
{
    double sum = 0.0, sum2 = 0.0;
    for (size_t i = 0; i < n; i++) {
        const struct grid_term_run *r = &rr[i]->t[t];
        enum verdict v = r->verdict;
        s->pass += v == VERDICT_PASS;
        s->fail += v == VERDICT_FAIL;
        s->unid += v == VERDICT_UNIDENTIFIABLE;
        s->inconc += v == VERDICT_INCONCLUSIVE || r->failed;
        if (r->failed || !isfinite(r->estimate) || !(r->effective > 0.0))
            continue;
        /* bias of the squared coefficient, the quantity the fit estimates without bias
         * (fit.h, "Bias"): the coefficient itself leans low by Jensen, (sd/c)^2 / 2, which
         * alone exceeds 2 SE in a 200-run cell once sd/c > 28 % */
        double ratio = r->estimate / r->effective;
        double rel = ratio * ratio - 1.0;
        sum += rel;
        sum2 += rel * rel;
        s->ok++;
        s->covered += r->effective >= r->lo && r->effective <= r->hi;
    }
    s->bias = s->ok ? sum / (double)s->ok : NAN;
    double var = s->ok > 1 ? (sum2 - sum * sum / (double)s->ok) / (double)(s->ok - 1) : NAN;
    s->se = s->ok > 1 ? sqrt(fmax(var, 0.0) / (double)s->ok) : NAN;
    calib_range((unsigned)n, CALIB_P, 0.95, &s->range_lo, &s->range_hi);
    calib_clopper_pearson((unsigned)s->covered, (unsigned)n, 0.95, &s->cp_lo, &s->cp_hi);
    s->resolved = (double)(s->unid + s->inconc) < GRID_RESOLVED_FRAC * (double)n;
}

/* The summary of cell @c from its runs @rr (@n of them), targets not yet checked. */
static void cell_stats(const struct grid_cell *c, const struct grid_run *const *rr, size_t n,
                       struct gridstat *s)
{
    double *wall = malloc((n ? n : 1) * sizeof *wall);
    memset(s, 0, sizeof *s);
    s->runs = n;
    for (size_t i = 0; i < n; i++) {
        const struct grid_run *r = rr[i];
        s->errors += r->error;
        s->pass += !r->error && r->verdict == VERDICT_PASS;
        s->fail += !r->error && r->verdict == VERDICT_FAIL;
        s->unid += !r->error && r->verdict == VERDICT_UNIDENTIFIABLE;
        s->inconc += !r->error && r->verdict == VERDICT_INCONCLUSIVE;
        s->auto_runs += !r->auto_error;
        for (int t = 0; t < TERM_COUNT && !r->auto_error; t++)
            s->auto_incl[t] += (r->auto_mask & TERM_BIT(t)) != 0;
        if (wall)
            wall[i] = r->wall_s;
    }
    for (int t = 0; t < TERM_COUNT; t++) {
        if (c->terms & TERM_BIT(t))
            term_stats(rr, n, t, &s->t[t]);
        calib_clopper_pearson((unsigned)s->auto_incl[t], (unsigned)s->auto_runs, 0.95,
                              &s->incl_cp_lo[t], &s->incl_cp_hi[t]);
    }
    calib_clopper_pearson((unsigned)s->fail, (unsigned)n, 0.95, &s->ff_cp_lo, &s->ff_cp_hi);
    if (wall && n) {
        qsort(wall, n, sizeof *wall, cmp_double);
        s->median_wall_s = n % 2 ? wall[n / 2] : 0.5 * (wall[n / 2 - 1] + wall[n / 2]);
    }
    free(wall);
}

/* Append to @s->why. */
static void miss(struct gridstat *s, const char *text)
{
    size_t k = strlen(s->why);
    snprintf(s->why + k, sizeof s->why - k, "%s%s", k ? "; " : "", text);
}

/* The absent terms --fit auto may falsely include: K, B, R, Q not in the cell (N never:
 * the device floor is white noise in every counts record). */
static unsigned absent_terms(const struct grid_cell *c)
{
    return TERM_IEEE & ~TERM_BIT(TERM_N) & ~c->terms;
}

void gridstat_check(const struct grid_cell *c, struct gridstat *s, double alpha)
{
    unsigned lo, hi, flo, fhi, n = (unsigned)s->runs;
    double z = fmax(2.0, gsl_cdf_ugaussian_Qinv(alpha / 2.0));
    calib_range(n, CALIB_P, 1.0 - alpha, &lo, &hi);
    calib_range(n, 1.0 - CALIB_P, 1.0 - alpha, &flo, &fhi);
    char what[96];
    s->why[0] = '\0';
    s->ff_ok = s->fail <= fhi;
    if (!s->ff_ok)
        snprintf(what, sizeof what, "false fail %zu runs > %u", s->fail, fhi), miss(s, what);
    s->expect_ok = !c->expect_unresolved || (s->pass == 0 && s->fail == 0);
    if (!s->expect_ok)
        snprintf(what, sizeof what, "expected unresolved: %zu pass, %zu fail", s->pass, s->fail),
            miss(s, what);
    for (int t = 0; t < TERM_COUNT; t++) {
        struct gridstat_term *ts = &s->t[t];
        if (!(c->terms & TERM_BIT(t)) || !ts->resolved)
            continue;
        ts->cov_ok = ts->covered >= lo && ts->covered <= hi;
        /* se 0: every run gave the same estimate (a deterministic scene, R alone: one
         * record seen n times); bias in SE means nothing, the record's interval decides */
        ts->bias_ok =
            ts->se == 0.0 ? ts->covered == ts->ok : fabs(ts->bias) <= z * ts->se || ts->bias == 0.0;
        snprintf(what, sizeof what, "%s coverage %zu/%zu outside %u..%u", term_name((enum term)t),
                 ts->covered, s->runs, lo, hi);
        if (!ts->cov_ok)
            miss(s, what);
        snprintf(what, sizeof what, "%s bias %+.2f SE (%+.3g %%)", term_name((enum term)t),
                 ts->bias / ts->se, 100.0 * ts->bias);
        if (!ts->bias_ok)
            miss(s, what);
    }
    unsigned alo, ahi;
    calib_range((unsigned)s->auto_runs, 1.0 - CALIB_P, 1.0 - alpha, &alo, &ahi);
    s->auto_ok = true;
    for (int t = 0; t < TERM_COUNT; t++) {
        if (!(absent_terms(c) & TERM_BIT(t)) || s->auto_incl[t] <= ahi)
            continue;
        s->auto_ok = false;
        snprintf(what, sizeof what, "--fit auto keeps absent %s in %zu/%zu > %u",
                 term_name((enum term)t), s->auto_incl[t], s->auto_runs, ahi);
        miss(s, what);
    }
    bool terms_ok = true;
    for (int t = 0; t < TERM_COUNT; t++)
        if ((c->terms & TERM_BIT(t)) && s->t[t].resolved)
            terms_ok = terms_ok && s->t[t].cov_ok && s->t[t].bias_ok;
    s->ok = s->ff_ok && s->expect_ok && s->auto_ok && terms_ok;
}

size_t gridstat_summarize(const struct grid *g, const struct grid_run *runs, size_t n, double alpha,
                          struct gridstat *st)
{
    const struct grid_run **rr = malloc((n ? n : 1) * sizeof *rr);
    size_t bad = 0;
    for (size_t ci = 0; ci < g->n; ci++) {
        size_t k = 0;
        for (size_t i = 0; rr && i < n; i++)
            if (runs[i].cell == ci)
                rr[k++] = &runs[i];
        cell_stats(&g->cell[ci], rr, k, &st[ci]);
        gridstat_check(&g->cell[ci], &st[ci], alpha);
        bad += !st[ci].ok;
    }
    free(rr);
    return bad;
}

/* --fit auto's inclusions of the absent terms, "K 2 % B 0 %" (N as "(N 100 %)"). */
static void auto_text(const struct grid_cell *c, const struct gridstat *s, char *buf, size_t size)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int t = 0; t < TERM_COUNT && s->auto_runs; t++) {
        bool absent = (absent_terms(c) & TERM_BIT(t)) != 0;
        bool dev = t == TERM_N && !(c->terms & TERM_BIT(t));
        if (!absent && !dev)
            continue;
        double p = 100.0 * (double)s->auto_incl[t] / (double)s->auto_runs;
        k += (size_t)snprintf(buf + k, k < size ? size - k : 0,
                              dev ? "%s(%s %.0f %%)" : "%s%s %.0f %%", k ? " " : "",
                              term_name((enum term)t), p);
    }
    if (!s->auto_runs)
        snprintf(buf, size, "error");
}

static void table_head(FILE *f, bool md)
{
    if (md)
        fputs("| cell | term | runs | pass/fail/unid/inc | false fail [CP 95 %] | covered "
              "(Bin 95 %) | coverage [CP 95 %] | bias of c² (SE) | --fit auto: absent kept | "
              "target |\n|---|---|---:|---|---|---|---|---|---|---|\n",
              f);
    else
        fprintf(f, "%-22s %-2s %4s %-15s %-18s %-12s %-21s %-18s %-28s %s\n", "cell", "t", "runs",
                "p/f/u/i", "false fail [CP]", "cov (range)", "coverage [CP]", "bias c^2 (SE)",
                "auto: absent kept", "target");
}

static void table_row(FILE *f, const struct grid_cell *c, const struct gridstat *s, int t,
                      bool first, bool md)
{
    const struct gridstat_term *ts = &s->t[t];
    char v[32], ff[40], cov[24], cp[40], bias[40], au[96];
    snprintf(v, sizeof v, "%zu/%zu/%zu/%zu", s->pass, s->fail, s->unid, s->inconc + s->errors);
    snprintf(ff, sizeof ff, "%.1f %% [%.1f, %.1f]", 100.0 * (double)s->fail / (double)s->runs,
             100.0 * s->ff_cp_lo, 100.0 * s->ff_cp_hi);
    snprintf(cov, sizeof cov, "%zu (%u..%u)", ts->covered, ts->range_lo, ts->range_hi);
    snprintf(cp, sizeof cp, "%.1f %% [%.1f, %.1f]", 100.0 * (double)ts->covered / (double)s->runs,
             100.0 * ts->cp_lo, 100.0 * ts->cp_hi);
    if (ts->se == 0.0)
        snprintf(bias, sizeof bias, "%+.3g %% (1 record)", 100.0 * ts->bias);
    else
        snprintf(bias, sizeof bias, "%+.3g %% (%+.1f SE)", 100.0 * ts->bias, ts->bias / ts->se);
    auto_text(c, s, au, sizeof au);
    const char *target = !ts->resolved ? (s->ok ? "unresolved" : "unresolved, MISS")
                         : s->ok       ? "met"
                                       : "MISS";
    if (!first)
        ff[0] = v[0] = au[0] = '\0';
    if (md)
        fprintf(f, "| %s | %s | %zu | %s | %s | %s | %s | %s | %s | %s |\n", first ? c->name : "",
                term_name((enum term)t), s->runs, v, ff, cov, cp, bias, au, target);
    else
        fprintf(f, "%-22s %-2s %4zu %-15s %-18s %-12s %-21s %-18s %-28s %s\n", first ? c->name : "",
                term_name((enum term)t), s->runs, v, ff, cov, cp, bias, au, target);
}

/* How many checks the table made (for the count chance alone would miss). */
static size_t checks_made(const struct grid *g, const struct gridstat *st)
{
    size_t k = 0;
    for (size_t i = 0; i < g->n; i++) {
        k += 1 + (size_t)__builtin_popcount(absent_terms(&g->cell[i]));
        for (int t = 0; t < TERM_COUNT; t++)
            k += 2u * ((g->cell[i].terms & TERM_BIT(t)) && st[i].t[t].resolved);
    }
    return k;
}

int gridstat_table(FILE *f, const struct grid *g, const struct gridstat *st, double alpha, bool md)
{
    size_t bad = 0;
    table_head(f, md);
    for (size_t i = 0; i < g->n; i++) {
        bool first = true;
        for (int t = 0; t < TERM_COUNT; t++)
            if (g->cell[i].terms & TERM_BIT(t)) {
                table_row(f, &g->cell[i], &st[i], t, first, md);
                first = false;
            }
        bad += !st[i].ok;
    }
    size_t nc = checks_made(g, st);
    fprintf(f,
            "\n%zu of %zu cells miss a target (%zu checks at level %g: chance alone misses "
            "about %.1f of them).%s\n",
            bad, g->n, nc, alpha, alpha * (double)nc, bad ? " Missed:" : "");
    for (size_t i = 0; i < g->n; i++)
        if (!st[i].ok)
            fprintf(f, "%s%s: %s\n", md ? "- " : "  ", g->cell[i].name, st[i].why);
    return ferror(f) ? -EIO : 0;
}

int gridstat_write_tsv(FILE *f, const struct grid *g, const struct gridstat *st)
{
    fputs("cell\tfamily\tcol\trate_hz\tduration_s\trange_dps\tterm\tinjected\truns\tpass\tfail"
          "\tunidentifiable\tinconclusive\terrors\tfalse_fail\tff_cp_lo\tff_cp_hi\tresolved"
          "\tcovered\trange_lo\trange_hi\tcoverage\tcp_lo\tcp_hi\tbias_rel\tse_rel\tauto_kept"
          "\tauto_runs\tincl_cp_lo\tincl_cp_hi\tok\twhy\tmedian_wall_s\n",
          f);
    for (size_t i = 0; i < g->n; i++) {
        const struct grid_cell *c = &g->cell[i];
        const struct gridstat *s = &st[i];
        for (int t = 0; t < TERM_COUNT; t++) {
            const struct gridstat_term *ts = &s->t[t];
            bool in = (c->terms & TERM_BIT(t)) != 0;
            if (!in && !(TERM_IEEE & TERM_BIT(t)))
                continue;
            double n = (double)s->runs;
            fprintf(f,
                    "%s\t%s\t%u\t%g\t%g\t%u\t%s\t%.6g\t%zu\t%zu\t%zu\t%zu\t%zu\t%zu\t%.4f\t%.4f"
                    "\t%.4f\t%d\t%zu\t%u\t%u\t%.4f\t%.4f\t%.4f\t%.4g\t%.4g\t%zu\t%zu\t%.4f\t%.4f"
                    "\t%d\t%s\t%.3f\n",
                    c->name, c->family, c->col, c->rate_hz, c->duration_s, c->range_dps,
                    term_name((enum term)t), c->coef[t], s->runs, s->pass, s->fail, s->unid,
                    s->inconc, s->errors, (double)s->fail / n, s->ff_cp_lo, s->ff_cp_hi,
                    in && ts->resolved, ts->covered, ts->range_lo, ts->range_hi,
                    in ? (double)ts->covered / n : NAN, ts->cp_lo, ts->cp_hi, ts->bias, ts->se,
                    s->auto_incl[t], s->auto_runs, s->incl_cp_lo[t], s->incl_cp_hi[t], s->ok,
                    s->why[0] ? s->why : "-", s->median_wall_s);
        }
    }
    return ferror(f) ? -EIO : 0;
}

/* The heat-map row of @family among the families of @g in order of first appearance. */
static size_t family_row(const struct grid *g, const char *family)
{
    size_t row = 0;
    for (size_t i = 0; i < g->n; i++) {
        if (strcmp(g->cell[i].family, family) == 0)
            return row;
        bool seen = false;
        for (size_t j = 0; j < i && !seen; j++)
            seen = strcmp(g->cell[j].family, g->cell[i].family) == 0;
        row += !seen;
    }
    return row;
}

/* The lowest coverage of a resolved term of cell @c; -1 when none is resolved. */
static double min_coverage(const struct grid_cell *c, const struct gridstat *s)
{
    double m = -1.0;
    for (int t = 0; t < TERM_COUNT; t++)
        if ((c->terms & TERM_BIT(t)) && s->t[t].resolved) {
            double cov = (double)s->t[t].covered / (double)s->runs;
            m = m < 0.0 || cov < m ? cov : m;
        }
    return m;
}

static int write_map_dat(const char *path, const struct grid *g, const struct gridstat *st)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -errno;
    fputs("# row col min_coverage(-1: none resolved) false_fail ok name\n", f);
    for (size_t i = 0; i < g->n; i++) {
        fprintf(f, "%zu %u %.4f %.4f %d %s\n", family_row(g, g->cell[i].family), g->cell[i].col,
                min_coverage(&g->cell[i], &st[i]), (double)st[i].fail / (double)st[i].runs,
                st[i].ok, g->cell[i].name);
    }
    int bad = ferror(f);
    return fclose(f) || bad ? -EIO : 0;
}

static void panel(FILE *f, const char *title, const char *cb, const char *col, const char *label)
{
    fprintf(f,
            "set title '%s'\nset cbrange [%s]\n"
            "plot 'map.dat' using 2:1:(0.48):(0.48) with boxxyerror fs solid 1.0 lc rgb "
            "'#d0d0d0' notitle, \\\n"
            "     '' using 2:1:(0.48):(0.48):(%s) with boxxyerror fs solid 1.0 lc palette "
            "notitle, \\\n"
            "     '' using 2:1:(%s) with labels font ',9' notitle, \\\n"
            "     '' using 2:1:($5 > 0 ? 1/0 : 0.48):(0.48) with boxxyerror fs transparent solid "
            "0.0 border lw 2 lc rgb "
            "'black' notitle\n",
            title, cb, col, label);
}

static int write_map_gp(const char *path, const struct grid *g)
{
    FILE *f = fopen(path, "w");
    size_t rows = 0;
    if (!f)
        return -errno;
    fputs("set terminal pngcairo size 1400,1400 enhanced\nset output 'map.png'\n"
          "set multiplot layout 2,1\nset xlabel 'cell of the family (default grid: magnitude "
          "x 3 + length: 30, 120, 480 s)'\nset ytics (",
          f);
    for (size_t i = 0; i < g->n; i++)
        if (family_row(g, g->cell[i].family) == rows)
            fprintf(f, "%s'%s' %zu", rows ? ", " : "", g->cell[i].family, rows), rows++;
    fprintf(f, ")\nset yrange [-0.6:%zu.4] reverse\nset xrange [-0.6:*]\nset key off\n", rows);
    fputs("set palette defined (0.80 'red', 0.90 'orange', 0.95 'green', 1.0 'blue')\n", f);
    panel(f,
          "lowest coverage of a resolved term (white: no term resolved; framed: a target missed)",
          "0.8:1", "$3 < 0 ? 1/0 : $3", "$3 < 0 ? '-' : sprintf('%.2f', $3)");
    fputs("set palette defined (0 'green', 0.05 'yellow', 0.2 'red')\n", f);
    panel(f, "false-fail rate of the run verdict", "0:0.2", "$4", "sprintf('%.2f', $4)");
    fputs("unset multiplot\n", f);
    int bad = ferror(f);
    return fclose(f) || bad ? -EIO : 0;
}

int gridstat_plot(const char *dir, const struct grid *g, const struct gridstat *st,
                  const char *gnuplot)
{
    char path[4096];
    int err;
    snprintf(path, sizeof path, "%s/map.dat", dir);
    if ((err = write_map_dat(path, g, st)) != 0)
        return err;
    snprintf(path, sizeof path, "%s/map.gp", dir);
    if ((err = write_map_gp(path, g)) != 0)
        return err;
    return plot_run_gnuplot(gnuplot ? gnuplot : "gnuplot", dir, "map.gp");
}

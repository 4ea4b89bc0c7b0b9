/*
 * devtable.c - deviation tables (devtable.h).
 */
#include "analysis/devtable.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "analysis/edf.h"
#include "analysis/noiseid.h"
#include "core/outfile.h"

int devtable_parse_kinds(const char *list, unsigned *kinds, char *why, size_t whysz)
{
    char buf[160], *save = NULL;

    *kinds = 0;
    if (strlen(list) >= sizeof buf) {
        snprintf(why, whysz, "too long");
        return -EINVAL;
    }
    strcpy(buf, list);
    for (char *w = strtok_r(buf, ",", &save); w; w = strtok_r(NULL, ",", &save)) {
        int k = dev_from_name(w);
        if (strcasecmp(w, "all") == 0) {
            *kinds |= (1u << DEV_KINDS) - 1u;
            continue;
        }
        if (k < 0) {
            snprintf(why, whysz,
                     "'%s' is not a deviation (adev, oadev, mdev, tdev, hdev, ohdev, "
                     "totdev, theo1 or all)",
                     w);
            return -EINVAL;
        }
        *kinds |= 1u << k;
    }
    if (!*kinds)
        snprintf(why, whysz, "no deviation named");
    return *kinds ? 0 : -EINVAL;
}

/* Rate samples of the record (n phase points: n - 1). */
static uint64_t rate_samples(const struct devtable_input *in)
{
    return in->phase ? (in->n ? in->n - 1 : 0) : in->n;
}

/* Noise identification's difference order: 3 for the Hadamard deviations, else 2. */
static int d_max(enum dev_kind k)
{
    return k == DEV_HDEV || k == DEV_OHDEV ? 3 : 2;
}

void devtable_noise(const struct devtable_input *in, struct devtable_row *row)
{
    struct noiseid id = {.method = NOISEID_NONE};
    int err = -ERANGE;

    if (in->memo)
        err = noiseid_memo_get(in->memo, in->counts, in->rate, in->phase, in->n, row->m,
                               d_max(row->kind), &id);
    else if (in->counts)
        err = noiseid_counts(in->counts, in->n, row->m, d_max(row->kind), &id);
    else if (in->rate)
        err = noiseid_rate(in->rate, in->n, row->m, d_max(row->kind), &id);
    else if (in->phase)
        err = noiseid_phase(in->phase, in->n, row->m, d_max(row->kind), &id);
    row->alpha = err || id.method == NOISEID_NONE ? DEVTABLE_NO_ALPHA : id.alpha;
    row->method = noiseid_method_name(err ? NOISEID_NONE : id.method);
}

/*
 * The EDF of @row (NaN where none is defined for its kind and noise). Where the noise type
 * cannot be told at this m (too few points, a constant record: DEVTABLE_NO_ALPHA), the
 * least EDF over every power-law alpha the deviation admits (+2 .. -2, -4 with a third
 * difference): the widest interval any noise type would give, still from the record and m
 * alone (never from a fit or another tau); the row's method says "none".
 */
static double row_edf(const struct devtable_input *in, const struct devtable_row *row)
{
    if (!row->terms)
        return NAN;
    if (row->alpha != DEVTABLE_NO_ALPHA)
        return edf_dev(row->kind, row->alpha, row->m, rate_samples(in) + 1);
    double least = NAN;
    for (int a = 2; a >= 2 - 2 * d_max(row->kind); a--) {
        double e = edf_dev(row->kind, a, row->m, rate_samples(in) + 1);
        if (isfinite(e) && e > 0.0 && !(e >= least))
            least = e;
    }
    return least;
}

void devtable_bounds(const struct devtable_input *in, double confidence, struct devtable_row *row)
{
    double lo, hi;

    row->edf = row_edf(in, row);
    row->lo = row->hi = NAN;
    if (isfinite(row->edf) && isfinite(row->dev) &&
        edf_interval(row->dev * row->dev, row->edf, confidence, &lo, &hi) == 0) {
        row->lo = sqrt(lo);
        row->hi = sqrt(hi);
    }
}

/* The m of kind @k on grid @g: named grids up to Stable32's stop, lists up to the
 * estimator's limit; Theo1 even only. */
static int kind_grid(const struct devtable_input *in, enum dev_kind k,
                     const struct devtable_grid *g, struct devtable *t, uint64_t **m, size_t *nm)
{
    uint64_t n = rate_samples(in);
    uint64_t m_max = g->ntaus ? dev_m_max(k, n) : dev_m_stop(k, n);
    if (!g->ntaus && m_max == 0 && dev_m_max(k, n) > 0)
        m_max = k == DEV_THEO1 ? 2 : 1;          /* a short record: the first m, never none */
    double tau_m = dev_tau_factor(k) * in->tau0; /* tau per unit of m */
    int err =
        taugrid_full(g->kind, g->per_decade, g->taus_s, g->ntaus, tau_m, m_max, m, nm, &t->note[k]);
    if (err || k != DEV_THEO1)
        return err;
    size_t u = 0;
    for (size_t i = 0; i < *nm; i++) {
        if ((*m)[i] % 2 == 0)
            (*m)[u++] = (*m)[i];
        else
            t->odd[k]++;
    }
    *nm = u;
    return 0;
}

/* The deviation of kind @k at @nm points @m of the record. */
static int kind_points(const struct devtable_input *in, enum dev_kind k, const uint64_t *m,
                       size_t nm, struct dev_point *pts)
{
    if (in->counts)
        return dev_counts(k, in->counts, in->n, in->lsb, in->tau0, m, nm, pts);
    if (in->rate)
        return dev_rate(k, in->rate, in->n, in->tau0, m, nm, pts);
    return dev_phase(k, in->phase, in->n, in->tau0, m, nm, pts);
}

/* @row's noise: that of an earlier row of the same m and difference order when there is
 * one (the identification depends on nothing else: one O(n) pass per m, not per kind). */
static void noise_cached(const struct devtable_input *in, const struct devtable *t,
                         struct devtable_row *row)
{
    for (size_t i = 0; row->terms && i + 1 < t->nrows; i++) {
        const struct devtable_row *o = &t->rows[i];
        if (o->m == row->m && o->terms && d_max(o->kind) == d_max(row->kind)) {
            row->alpha = o->alpha;
            row->method = o->method;
            return;
        }
    }
    devtable_noise(in, row);
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* Counts: every kind's points from one dev_counts_many() call over the union of the
 * kinds' m (MDEV, TDEV, OHDEV and TOTDEV's interior share one pass per m; bit for bit
 * dev_counts()). @pts[k] gets kind k's points on its own grid @m[k]. */
static int counts_shared(const struct devtable_input *in, const uint64_t *const *m,
                         const size_t *nm, struct dev_point **pts)
{
    enum dev_kind kinds[DEV_KINDS];
    size_t nk = 0, nu = 0, cap = 0;
    for (int k = 0; k < DEV_KINDS; k++)
        if (pts[k]) {
            kinds[nk++] = (enum dev_kind)k;
            cap += nm[k];
        }
    uint64_t *u = malloc((cap ? cap : 1) * sizeof *u);
    if (!u)
        return -ENOMEM;
    for (int k = 0; k < DEV_KINDS; k++)
        for (size_t i = 0; pts[k] && i < nm[k]; i++)
            u[nu++] = m[k][i];
    qsort(u, nu, sizeof *u, cmp_u64);
    size_t w = 0;
    for (size_t i = 0; i < nu; i++)
        if (w == 0 || u[w - 1] != u[i])
            u[w++] = u[i];
    nu = w;
    struct dev_point *all = malloc((nk * nu > 0 ? nk * nu : 1) * sizeof *all);
    int err = all ? dev_counts_many(kinds, nk, in->counts, in->n, in->lsb, in->tau0, u, nu, all)
                  : -ENOMEM;
    for (size_t q = 0; !err && q < nk; q++)
        for (size_t i = 0; i < nm[kinds[q]]; i++) {
            const uint64_t *at = bsearch(&m[kinds[q]][i], u, nu, sizeof *u, cmp_u64);
            pts[kinds[q]][i] = all[q * nu + (size_t)(at - u)];
        }
    free(all);
    free(u);
    return err;
}

/* Rows of kind @k from its points @pts at @nm factors, appended to @t. */
static int kind_rows(const struct devtable_input *in, enum dev_kind k, const struct dev_point *pts,
                     size_t nm, struct devtable *t)
{
    struct devtable_row *rows = realloc(t->rows, (t->nrows + nm) * sizeof *rows);
    if (!rows)
        return -ENOMEM;
    t->rows = rows;
    for (size_t i = 0; i < nm; i++) {
        struct devtable_row *r = &t->rows[t->nrows++];
        *r = (struct devtable_row){.kind = k,
                                   .m = pts[i].m,
                                   .tau_s = pts[i].tau_s,
                                   .terms = pts[i].terms,
                                   .dev = sqrt(pts[i].var)};
        noise_cached(in, t, r);
        devtable_bounds(in, t->confidence, r);
    }
    return 0;
}

/* Each asked kind's grid @m, @nm and points @pts (counts: shared passes). */
static int all_points(const struct devtable_input *in, unsigned kinds,
                      const struct devtable_grid *g, struct devtable *t, uint64_t **m, size_t *nm,
                      struct dev_point **pts)
{
    int err = 0;
    for (int k = 0; !err && k < DEV_KINDS; k++) {
        if (!(kinds & (1u << k)))
            continue;
        err = kind_grid(in, (enum dev_kind)k, g, t, &m[k], &nm[k]);
        if (!err && nm[k] > 0 && !(pts[k] = malloc(nm[k] * sizeof *pts[k])))
            err = -ENOMEM;
    }
    if (!err && in->counts)
        return counts_shared(in, (const uint64_t *const *)m, nm, pts);
    for (int k = 0; !err && k < DEV_KINDS; k++)
        if (pts[k])
            err = kind_points(in, (enum dev_kind)k, m[k], nm[k], pts[k]);
    return err;
}

int devtable_build(const struct devtable_input *in, unsigned kinds, const struct devtable_grid *g,
                   double confidence, struct devtable *t)
{
    if (!in || !g || !t || !(in->tau0 > 0.0) || !(confidence > 0.0 && confidence < 1.0) ||
        (!in->counts && !in->rate && !in->phase) || (in->counts && !(in->lsb > 0.0)))
        return -EINVAL;
    *t = (struct devtable){.confidence = confidence, .kinds = kinds, .tau0 = in->tau0};
    uint64_t *m[DEV_KINDS] = {0};
    size_t nm[DEV_KINDS] = {0};
    struct dev_point *pts[DEV_KINDS] = {0};
    int err = all_points(in, kinds, g, t, m, nm, pts);
    for (int k = 0; !err && k < DEV_KINDS; k++)
        if (pts[k])
            err = kind_rows(in, (enum dev_kind)k, pts[k], nm[k], t);
    for (int k = 0; k < DEV_KINDS; k++) {
        free(m[k]);
        free(pts[k]);
    }
    if (err)
        devtable_free(t);
    return err;
}

void devtable_free(struct devtable *t)
{
    if (!t)
        return;
    free(t->rows);
    memset(t, 0, sizeof *t);
}

const char *devtable_note_text(const struct devtable *t, char *buf, size_t size)
{
    size_t o = 0;
    char part[400];

    buf[0] = '\0';
    for (int k = 0; k < DEV_KINDS; k++) {
        if (!(t->kinds & (1u << k)))
            continue;
        taugrid_note_text(&t->note[k], t->tau0 * dev_tau_factor((enum dev_kind)k), part,
                          sizeof part);
        if (t->odd[k]) {
            size_t l = strlen(part);
            snprintf(part + l, sizeof part - l, "%s%zu odd m left out (Theo1 needs even m)",
                     l ? ", " : "", t->odd[k]);
        }
        if (part[0] && o < size) {
            int w = snprintf(buf + o, size - o, "%s%s: %s", o ? "; " : "",
                             dev_name((enum dev_kind)k), part);
            o += w > 0 ? (size_t)w : 0;
        }
    }
    return buf;
}

/* The alpha column: the integer, or empty. */
static const char *alpha_text(int alpha, char *buf, size_t size)
{
    if (alpha == DEVTABLE_NO_ALPHA)
        buf[0] = '\0';
    else
        snprintf(buf, size, "%d", alpha);
    return buf;
}

void devtable_csv_head(FILE *f)
{
    fprintf(f, "gyro,kind,tau_s,m,n,alpha,alpha_method,edf,dev,dev_lo,dev_hi,confidence,unit\n");
}

void devtable_csv_rows(FILE *f, const char *name, const char *unit, const struct devtable *t)
{
    char a[16];
    for (size_t i = 0; t && i < t->nrows; i++) {
        const struct devtable_row *r = &t->rows[i];
        fprintf(f, "%s,%s,%.17g,%llu,%llu,%s,%s,%.10g,%.17g,%.10g,%.10g,%.6g,%s\n", name,
                dev_name(r->kind), r->tau_s, (unsigned long long)r->m, (unsigned long long)r->terms,
                alpha_text(r->alpha, a, sizeof a), r->method, r->edf, r->dev, r->lo, r->hi,
                t->confidence, unit);
    }
}

void devtable_text(FILE *f, const char *unit, const struct devtable *t)
{
    char a[16];
    fprintf(f, "    deviations (%s; bounds at %.4g %%, noise type identified at each tau):\n", unit,
            100.0 * t->confidence);
    fprintf(f, "      %-7s %12s %10s %10s %5s %-9s %10s %12s %12s %12s\n", "kind", "tau_s", "m",
            "n", "alpha", "method", "edf", "dev", "lo", "hi");
    for (size_t i = 0; i < t->nrows; i++) {
        const struct devtable_row *r = &t->rows[i];
        fprintf(f, "      %-7s %12.6g %10llu %10llu %5s %-9s %10.4g %12.6g %12.6g %12.6g\n",
                dev_name(r->kind), r->tau_s, (unsigned long long)r->m, (unsigned long long)r->terms,
                alpha_text(r->alpha, a, sizeof a), r->method, r->edf, r->dev, r->lo, r->hi);
    }
}

/* A double, or null when not finite. */
static json_t *num(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

json_t *devtable_json(const char *unit, const struct devtable *t)
{
    json_t *rows = json_array();
    for (size_t i = 0; rows && i < t->nrows; i++) {
        const struct devtable_row *r = &t->rows[i];
        json_array_append_new(
            rows,
            json_pack("{s:s,s:o,s:I,s:I,s:o,s:s,s:o,s:o,s:[o,o]}", "kind", dev_name(r->kind),
                      "tau_s", num(r->tau_s), "m", (json_int_t)r->m, "n", (json_int_t)r->terms,
                      "alpha", r->alpha == DEVTABLE_NO_ALPHA ? json_null() : json_integer(r->alpha),
                      "alpha_method", r->method, "edf", num(r->edf), "dev", num(r->dev), "ci",
                      num(r->lo), num(r->hi)));
    }
    return json_pack("{s:o,s:s,s:o}", "confidence", json_real(t->confidence), "unit", unit, "rows",
                     rows ? rows : json_null());
}

const char *devtable_term_unit(enum term t, const char *unit)
{
    static const char *const one[TERM_COUNT] = {
        [TERM_N] = "sqrt(s)", [TERM_K] = "1/sqrt(s)", [TERM_B] = "1", [TERM_R] = "1/s",
        [TERM_Q] = "s",       [TERM_G] = "1",         [TERM_V] = "1"};
    return strcmp(unit, "1") == 0 && (unsigned)t < TERM_COUNT ? one[t] : term_unit(t);
}

int devtable_csv_write(const char *path, const char *const *names,
                       const struct devtable *const *tables, size_t n, const char *unit)
{
    struct outfile of;
    int err = outfile_open(&of, path);

    if (err)
        return err;
    devtable_csv_head(of.f);
    for (size_t i = 0; i < n; i++)
        devtable_csv_rows(of.f, names[i], unit, tables[i]);
    return outfile_commit(&of);
}

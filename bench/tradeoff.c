/*
 * tradeoff.c - seeded realizations under each analysis setting, summarized (tradeoff.h).
 */
#include "bench/tradeoff.h"

#include <dirent.h>
#include <errno.h>
#include <linux/can.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "analysis/analyzer.h"
#include "sim/noise.h"
#include "analysis/plot.h"
#include "core/readout.h"
#include "sim/simrun.h"
#include "analysis/stream.h"
#include "core/outfile.h"

#define MIN_RECORD 16 /* samples or reads, as scene.c asks */

static const struct tradeoff_setting base_setting = {
    .name = "base",
    .length_x = 1.0,
    .grid = AVAR_GRID_OCTAVE,
    .est = AVAR_OVERLAPPING,
    .fit = ANALYZE_FIT_SCENE,
    .b_generator = -1,
};

static bool scene_has_b(const struct scene *sc)
{
    for (size_t i = 0; i < sc->ngyros; i++)
        if (sc->gyro[i].terms & TERM_BIT(TERM_B))
            return true;
    return false;
}

/* The B generator the scene's first gyro with B uses. */
static enum scene_b_generator scene_b_gen(const struct scene *sc)
{
    for (size_t i = 0; i < sc->ngyros; i++)
        if (sc->gyro[i].terms & TERM_BIT(TERM_B))
            return sc->gyro[i].b_generator;
    return SCENE_B_GM;
}

static struct tradeoff_setting variant(const char *name)
{
    struct tradeoff_setting s = base_setting;
    snprintf(s.name, sizeof s.name, "%s", name);
    return s;
}

/* Mark @s skipped when its record exceeds a cap. */
static void apply_caps(const struct scene *sc, const struct tradeoff_limits *lim,
                       struct tradeoff_setting *s)
{
    uint64_t max_samples = lim && lim->max_samples ? lim->max_samples : TRADEOFF_MAX_SAMPLES;
    uint64_t max_work = lim && lim->max_work ? lim->max_work : TRADEOFF_MAX_WORK;
    unsigned reps = lim && lim->bootstrap ? lim->bootstrap : 200;
    double n = floor((double)scene_record_len(sc) * s->length_x + 0.5);
    double work = n * (reps + 1.0) * (double)sc->ngyros;

    if (n < MIN_RECORD) {
        s->skipped = true;
        snprintf(s->why, sizeof s->why, "%.0f samples: fewer than %d", n, MIN_RECORD);
    } else if (n > (double)max_samples) {
        s->skipped = true;
        snprintf(s->why, sizeof s->why, "%.4g samples per gyro > cap %.4g", n, (double)max_samples);
    } else if (work > (double)max_work) {
        s->skipped = true;
        snprintf(s->why, sizeof s->why, "%.4g sample-replicas per run > cap %.4g", work,
                 (double)max_work);
    }
}

size_t tradeoff_settings(const struct scene *sc, const struct tradeoff_limits *lim,
                         struct tradeoff_setting *out)
{
    static const double lens[] = {0.25, 4.0, 16.0};
    static const char *const len_names[] = {"len=0.25x", "len=4x", "len=16x"};
    size_t n = 0;

    out[n++] = base_setting;
    for (size_t i = 0; i < 3; i++) {
        out[n] = variant(len_names[i]);
        out[n++].length_x = lens[i];
    }
    out[n] = variant("grid=decade");
    out[n++].grid = AVAR_GRID_DECADE;
    out[n] = variant("grid=10/dec");
    out[n].grid = AVAR_GRID_PER_DECADE;
    out[n++].per_decade = 10;
    out[n] = variant("grid=all");
    out[n].grid = AVAR_GRID_ALL;
    uint64_t m_max = avar_default_m_max(scene_record_len(sc), AVAR_OVERLAPPING);
    if (m_max > ANALYZE_MAX_POINTS) {
        out[n].skipped = true;
        snprintf(out[n].why, sizeof out[n].why, "every m up to %llu > %d points",
                 (unsigned long long)m_max, ANALYZE_MAX_POINTS);
    }
    n++;
    out[n] = variant("est=non-overlapping");
    out[n++].est = AVAR_NON_OVERLAPPING;
    out[n] = variant("fit=slope");
    out[n++].fit = ANALYZE_FIT_SLOPE;
    if (scene_has_b(sc)) {
        bool gm = scene_b_gen(sc) == SCENE_B_GM;
        out[n] = variant(gm ? "bgen=kasdin" : "bgen=gm");
        out[n++].b_generator = gm ? SCENE_B_KASDIN : SCENE_B_GM;
    }
    for (size_t i = 0; i < n; i++)
        if (!out[i].skipped)
            apply_caps(sc, lim, &out[i]);
    return n;
}

uint64_t tradeoff_seed(uint64_t scene_seed, unsigned setting, unsigned run)
{
    return noise_seed(noise_seed(scene_seed ^ 0x7AD3u, setting, TERM_N), run, TERM_N);
}

int tradeoff_scene(const struct scene *base, const struct tradeoff_setting *s, struct scene *out)
{
    *out = *base;
    out->duration_s = base->duration_s * s->length_x;
    double n = floor(out->duration_s / out->tau0_s + 0.5);
    if (!(n >= MIN_RECORD))
        return -EDOM;
    out->samples = (uint64_t)n;
    out->reads = readout_reads(out->rate_hz, out->read_rate_hz, out->samples);
    if (out->reads < MIN_RECORD)
        return -EDOM;
    for (size_t i = 0; s->b_generator >= 0 && i < out->ngyros; i++)
        out->gyro[i].b_generator = (enum scene_b_generator)s->b_generator;
    return 0;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int tradeoff_simulate(const struct scene *sc, uint64_t seed, struct stream *st)
{
    struct simrun_frame fr[SCENE_MAX_GYROS];
    uint8_t end[FRAME_DLC];
    size_t nf;
    int err = 0;

    struct simrun *r = simrun_create(sc, seed, false, NULL, 0);
    if (!r)
        return -errno;
    while (!err && simrun_step_frames(r, fr, &nf, NULL) == 0)
        for (size_t k = 0; k < nf && !err; k++)
            err = stream_feed(st, fr[k].id | (fr[k].extended ? CAN_EFF_FLAG : 0u), fr[k].data,
                              fr[k].len, NULL);
    simrun_end_frame(r, end);
    simrun_destroy(r);
    if (!err)
        err = stream_feed(st, sc->end_id, end, FRAME_DLC, NULL);
    return err ? err : stream_finish(st);
}

static void fill_rows(const struct scene *sc, const struct report *rep,
                      const struct tradeoff_row *proto, struct tradeoff_row *rows, size_t *nrows)
{
    *nrows = 0;
    for (size_t i = 0; i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];
        const struct analyze_result *ar = rep->g[i].ar;
        for (int t = 0; t < TERM_COUNT; t++) {
            if (!(g->terms & TERM_BIT(t)))
                continue;
            struct tradeoff_row *w = &rows[(*nrows)++];
            *w = *proto;
            snprintf(w->gyro, sizeof w->gyro, "%s", g->name);
            w->term = t;
            w->injected = g->coef[t];
            w->failed = !ar || !ar->term[t].present;
            w->effective = ar && ar->term[t].has_injected ? ar->term[t].effective : g->coef[t];
            w->estimate = w->failed ? NAN : ar->term[t].estimate;
            w->lo = w->failed ? NAN : ar->term[t].lo;
            w->hi = w->failed ? NAN : ar->term[t].hi;
            w->verdict = w->failed ? VERDICT_NONE : ar->term[t].verdict;
            w->samples = ar ? ar->samples : 0;
        }
    }
}

int tradeoff_job(const struct scene *base, const struct tradeoff_setting *s, unsigned si,
                 unsigned run, unsigned bootstrap, struct tradeoff_row *rows, size_t *nrows)
{
    struct scene *sc = malloc(sizeof *sc);
    struct stream *st = calloc(1, sizeof *st);
    struct analyzer_results *res = malloc(sizeof *res);
    struct report *rep = malloc(sizeof *rep);
    struct tradeoff_row proto = {.setting = si, .run = run};
    int err = -ENOMEM;

    *nrows = 0;
    if (!sc || !st || !res || !rep)
        goto out;
    if ((err = tradeoff_scene(base, s, sc)) != 0)
        goto out;
    proto.seed = tradeoff_seed(base->seed, si, run);
    snprintf(proto.name, sizeof proto.name, "%s", s->name);
    double t0 = now_s();
    if ((err = analyzer_stream_open(sc, st, 0.0)) != 0 ||
        (err = tradeoff_simulate(sc, proto.seed, st)) != 0)
        goto out_stream;
    double t1 = now_s();
    struct analyzer_options ao = {
        .fit = s->fit,
        .grid = s->grid,
        .per_decade = s->per_decade,
        .est = s->est,
        .confidence = 0.95,
        .bootstrap = bootstrap,
        .seed = proto.seed,
        .source = "memory",
    };
    analyzer_run(sc, st, &ao, res, rep);
    proto.sim_s = t1 - t0;
    proto.analysis_s = now_s() - t1;
    fill_rows(sc, rep, &proto, rows, nrows);
out_stream:
    stream_free(st);
out:
    free(rep);
    free(res);
    free(st);
    free(sc);
    return err;
}

#define ROW_HEADER                                                                                 \
    "setting,name,run,seed,gyro,term,injected,effective,estimate,lo,hi,verdict,samples,sim_s,"     \
    "analysis_s\n"

int tradeoff_write_rows(FILE *f, const struct tradeoff_row *rows, size_t n)
{
    fputs(ROW_HEADER, f);
    for (size_t i = 0; i < n; i++) {
        const struct tradeoff_row *r = &rows[i];
        fprintf(f, "%u,%s,%u,%llu,%s,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%s,%llu,%.6f,%.6f\n",
                r->setting, r->name, r->run, (unsigned long long)r->seed, r->gyro,
                term_name((enum term)r->term), r->injected, r->effective, r->estimate, r->lo, r->hi,
                r->failed ? "error" : verdict_name(r->verdict), (unsigned long long)r->samples,
                r->sim_s, r->analysis_s);
    }
    return ferror(f) ? -EIO : 0;
}

static int verdict_from(const char *s, struct tradeoff_row *r)
{
    static const enum verdict all[] = {VERDICT_NONE, VERDICT_PASS, VERDICT_FAIL,
                                       VERDICT_UNIDENTIFIABLE, VERDICT_INCONCLUSIVE};
    r->failed = strcmp(s, "error") == 0;
    r->verdict = VERDICT_NONE;
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        if (strcmp(s, verdict_name(all[i])) == 0)
            r->verdict = all[i];
    return r->failed || r->verdict != VERDICT_NONE || strcmp(s, "none") == 0 ? 0 : -EBADMSG;
}

/* Split @line (modified) at commas into at most @max fields. */
static size_t split(char *line, char **f, size_t max)
{
    size_t n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    for (char *p = line; n < max; p++) {
        f[n++] = p;
        p = strchr(p, ',');
        if (!p)
            break;
        *p = '\0';
    }
    return n;
}

static int parse_row(char *line, struct tradeoff_row *r)
{
    char *f[16], *end;
    if (split(line, f, 16) != 15 || strlen(f[1]) >= sizeof r->name ||
        strlen(f[4]) >= sizeof r->gyro)
        return -EBADMSG;
    memset(r, 0, sizeof *r);
    r->setting = (unsigned)strtoul(f[0], NULL, 10);
    snprintf(r->name, sizeof r->name, "%s", f[1]);
    r->run = (unsigned)strtoul(f[2], NULL, 10);
    r->seed = strtoull(f[3], NULL, 10);
    snprintf(r->gyro, sizeof r->gyro, "%s", f[4]);
    r->term = term_from_name(f[5]);
    double *v[] = {&r->injected, &r->effective, &r->estimate, &r->lo, &r->hi};
    for (size_t i = 0; i < 5; i++) {
        *v[i] = strtod(f[6 + i], &end);
        if (end == f[6 + i] || *end)
            return -EBADMSG;
    }
    r->samples = strtoull(f[12], NULL, 10);
    r->sim_s = strtod(f[13], NULL);
    r->analysis_s = strtod(f[14], NULL);
    return r->term < 0 ? -EBADMSG : verdict_from(f[11], r);
}

static int push_row(struct tradeoff_row **rows, size_t *n, size_t *cap,
                    const struct tradeoff_row *r)
{
    if (*n == *cap) {
        size_t nc = *cap ? 2 * *cap : 256;
        struct tradeoff_row *p = realloc(*rows, nc * sizeof *p);
        if (!p)
            return -ENOMEM;
        *rows = p;
        *cap = nc;
    }
    (*rows)[(*n)++] = *r;
    return 0;
}

int tradeoff_read_rows(const char *path, struct tradeoff_row **rows, size_t *n, size_t *cap,
                       char *err, size_t errsz)
{
    char line[1024];
    int lineno = 0, rc = 0;
    FILE *f = fopen(path, "r");

    if (!f) {
        snprintf(err, errsz, "%s: %s", path, strerror(errno));
        return -errno;
    }
    while (!rc && fgets(line, sizeof line, f)) {
        struct tradeoff_row r;
        if (++lineno == 1 && strncmp(line, "setting,", 8) == 0)
            continue;
        if (parse_row(line, &r) != 0) {
            snprintf(err, errsz, "%s:%d: not a job line", path, lineno);
            rc = -EBADMSG;
        } else {
            rc = push_row(rows, n, cap, &r);
        }
    }
    fclose(f);
    return rc;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median of @v[0..n-1] (sorted in place); NaN for n = 0. */
static double median(double *v, size_t n)
{
    if (!n)
        return NAN;
    qsort(v, n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static bool same_group(const struct tradeoff_row *r, const struct tradeoff_stat *s)
{
    return r->setting == s->setting && r->term == s->term && strcmp(r->gyro, s->gyro) == 0;
}

/* The statistics of the rows of group @s (its keys set). */
static int group_stats(const struct tradeoff_row *rows, size_t n, struct tradeoff_stat *s)
{
    double *err = malloc(3 * n * sizeof *err), sum = 0.0, sum2 = 0.0;
    size_t k = 0, ok = 0;
    if (!err)
        return -ENOMEM;
    double *width = err + n, *wall = err + 2 * n;
    for (size_t i = 0; i < n; i++) {
        const struct tradeoff_row *r = &rows[i];
        if (!same_group(r, s))
            continue;
        s->injected = r->injected;
        s->effective = r->effective;
        s->samples = r->samples;
        wall[k++] = r->sim_s + r->analysis_s;
        if (r->failed || !isfinite(r->estimate))
            continue;
        double rel = (r->estimate - r->effective) / r->effective;
        err[ok] = fabs(rel);
        width[ok++] = r->hi / r->lo;
        sum += rel;
        sum2 += rel * rel;
        s->covered += r->effective >= r->lo && r->effective <= r->hi;
    }
    s->runs = k;
    s->coverage = k ? (double)s->covered / (double)k : NAN;
    s->bias_rel = ok ? sum / (double)ok : NAN;
    double var = ok > 1 ? (sum2 - sum * sum / (double)ok) / (double)(ok - 1) : NAN;
    s->se_rel = ok > 1 ? sqrt(fmax(var, 0.0) / (double)ok) : NAN;
    s->median_rel_err = median(err, ok);
    s->median_width = median(width, ok);
    s->median_wall_s = median(wall, k);
    free(err);
    return 0;
}

static int cmp_stat(const void *a, const void *b)
{
    const struct tradeoff_stat *x = a, *y = b;
    if (x->setting != y->setting)
        return x->setting < y->setting ? -1 : 1;
    return (x->samples > y->samples) - (x->samples < y->samples); /* order kept (stable key) */
}

long tradeoff_summarize(const struct tradeoff_row *rows, size_t n, struct tradeoff_stat **out)
{
    struct tradeoff_stat *st = calloc(n ? n : 1, sizeof *st);
    size_t ns = 0;

    if (!st)
        return -ENOMEM;
    for (size_t i = 0; i < n; i++) {
        size_t j = 0;
        while (j < ns && !same_group(&rows[i], &st[j]))
            j++;
        if (j < ns)
            continue;
        st[ns] = (struct tradeoff_stat){.setting = rows[i].setting, .term = rows[i].term};
        snprintf(st[ns].name, sizeof st[ns].name, "%s", rows[i].name);
        snprintf(st[ns].gyro, sizeof st[ns].gyro, "%s", rows[i].gyro);
        st[ns].samples = ns; /* first appearance, the sort's second key */
        ns++;
    }
    qsort(st, ns, sizeof *st, cmp_stat);
    for (size_t j = 0; j < ns; j++) {
        if (group_stats(rows, n, &st[j]) != 0) {
            free(st);
            return -ENOMEM;
        }
    }
    *out = st;
    return (long)ns;
}

int tradeoff_write_csv(FILE *f, const struct tradeoff_stat *st, size_t n)
{
    fputs("setting,name,gyro,term,unit,runs,samples,injected,effective,median_rel_err,"
          "median_width,covered,coverage,bias_rel,se_rel,median_wall_s\n",
          f);
    for (size_t i = 0; i < n; i++) {
        const struct tradeoff_stat *s = &st[i];
        fprintf(f, "%u,%s,%s,%s,%s,%zu,%llu,%.6g,%.6g,%.4g,%.4g,%zu,%.4f,%.4g,%.4g,%.4g\n",
                s->setting, s->name, s->gyro, term_name((enum term)s->term),
                term_unit((enum term)s->term), s->runs, (unsigned long long)s->samples, s->injected,
                s->effective, s->median_rel_err, s->median_width, s->covered, s->coverage,
                s->bias_rel, s->se_rel, s->median_wall_s);
    }
    return ferror(f) ? -EIO : 0;
}

int tradeoff_write_markdown(FILE *f, const char *scene, const struct tradeoff_stat *st, size_t n,
                            const struct tradeoff_setting *set, size_t nset)
{
    fprintf(f,
            "Speed-accuracy trade of scene %s: per setting, gyro and term, over the runs "
            "(seeded realizations); error and bias relative to the effective truth, width "
            "hi/lo of the 95 %% interval, wall time per run (simulation + analysis of every "
            "gyro).\n\n",
            scene);
    fputs("| setting | gyro | term | runs | samples | median rel. error | median hi/lo | "
          "coverage | bias (SE) | median wall s |\n"
          "|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n",
          f);
    for (size_t i = 0; i < n; i++) {
        const struct tradeoff_stat *s = &st[i];
        fprintf(f,
                "| %s | %s | %s | %zu | %llu | %.3g %% | %.3g | %zu/%zu = %.1f %% | %+.2g %% "
                "(%.2g %%) | %.3g |\n",
                s->name, s->gyro, term_name((enum term)s->term), s->runs,
                (unsigned long long)s->samples, 100.0 * s->median_rel_err, s->median_width,
                s->covered, s->runs, 100.0 * s->coverage, 100.0 * s->bias_rel, 100.0 * s->se_rel,
                s->median_wall_s);
    }
    for (size_t i = 0; set && i < nset; i++)
        if (set[i].skipped)
            fprintf(f, "\nSkipped: %s (%s).", set[i].name, set[i].why);
    fputs("\n", f);
    return ferror(f) ? -EIO : 0;
}

static int join_path(char *path, size_t size, const char *dir, const char *name)
{
    int n = snprintf(path, size, "%s/%s", dir, name);
    return n < 0 || (size_t)n >= size ? -ENAMETOOLONG : 0;
}

static int write_plot_files(const char *dir, const struct tradeoff_stat *st, size_t n)
{
    char path[4096];
    struct outfile of;
    FILE *f;
    int err;

    if ((err = join_path(path, sizeof path, dir, "tradeoff.dat")) != 0 ||
        (err = outfile_open(&of, path)) != 0)
        return err;
    f = of.f;
    fputs("# median_wall_s median_rel_err label (setting gyro:term)\n", f);
    for (size_t i = 0; i < n; i++)
        if (isfinite(st[i].median_rel_err) && st[i].median_rel_err > 0.0)
            fprintf(f, "%.6g %.6g \"%s %s:%s\"\n", st[i].median_wall_s, st[i].median_rel_err,
                    st[i].name, st[i].gyro, term_name((enum term)st[i].term));
    if ((err = outfile_commit(&of)) != 0 ||
        (err = join_path(path, sizeof path, dir, "tradeoff.gp")) != 0 ||
        (err = outfile_open(&of, path)) != 0)
        return err;
    f = of.f;
    fputs("set terminal pngcairo size 1200,800 enhanced\nset output 'tradeoff.png'\n"
          "set logscale xy\nset grid\nset key off\n"
          "set xlabel 'median wall time per run, s (simulation + analysis)'\n"
          "set ylabel 'median relative error |estimate - effective| / effective'\n"
          "plot 'tradeoff.dat' using 1:2 with points pt 7, '' using 1:2:3 with labels "
          "offset 0.5,0.5 left font ',8'\n",
          f);
    return outfile_commit(&of);
}

int tradeoff_plot(const char *dir, const struct tradeoff_stat *st, size_t n, const char *gnuplot)
{
    int err = write_plot_files(dir, st, n);
    return err ? err : plot_run_gnuplot(gnuplot ? gnuplot : "gnuplot", dir, "tradeoff.gp");
}

int tradeoff_write_settings(const char *dir, const char *scene, unsigned runs, unsigned bootstrap,
                            const struct tradeoff_setting *set, size_t nset)
{
    char path[4096];
    int err = join_path(path, sizeof path, dir, "settings.csv");
    struct outfile of;
    FILE *f;

    if (err)
        return err;
    if (mkdir(dir, 0755) != 0 && errno != EEXIST)
        return -errno;
    if ((err = outfile_open(&of, path)) != 0)
        return err;
    f = of.f;
    fprintf(f, "# scene %s runs %u bootstrap %u\nindex,name,skipped,why\n", scene, runs, bootstrap);
    for (size_t i = 0; i < nset; i++)
        fprintf(f, "%zu,%s,%d,%s\n", i, set[i].name, set[i].skipped, set[i].why);
    return outfile_commit(&of);
}

int tradeoff_read_settings(const char *dir, char *scene, unsigned *runs, unsigned *bootstrap,
                           struct tradeoff_setting *set, size_t *nset)
{
    char path[4096], line[512], *f[4];
    int err = join_path(path, sizeof path, dir, "settings.csv");
    FILE *fp;

    *nset = 0;
    if (err)
        return err;
    if (!(fp = fopen(path, "r")))
        return -errno;
    if (!fgets(line, sizeof line, fp) ||
        sscanf(line, "# scene %63s runs %u bootstrap %u", scene, runs, bootstrap) != 3 ||
        !fgets(line, sizeof line, fp)) {
        fclose(fp);
        return -EBADMSG;
    }
    while (*nset < TRADEOFF_MAX_SETTINGS && fgets(line, sizeof line, fp)) {
        if (split(line, f, 4) != 4)
            continue;
        struct tradeoff_setting *s = &set[(*nset)++];
        *s = base_setting;
        snprintf(s->name, sizeof s->name, "%s", f[1]);
        s->skipped = strcmp(f[2], "1") == 0;
        snprintf(s->why, sizeof s->why, "%s", f[3]);
    }
    fclose(fp);
    return 0;
}

/* One job into DIR/job-S-R.csv (outfile.h: via .tmp and rename). */
static int job_to_file(const struct scene *sc, const struct tradeoff_setting *s, unsigned si,
                       unsigned run, unsigned bootstrap, const char *dir)
{
    struct tradeoff_row rows[SCENE_MAX_GYROS * TERM_COUNT];
    char path[4096], name[64];
    struct outfile of;
    size_t n;

    int err = tradeoff_job(sc, s, si, run, bootstrap, rows, &n);
    snprintf(name, sizeof name, "job-%u-%u.csv", si, run);
    if (!err)
        err = join_path(path, sizeof path, dir, name);
    if (!err)
        err = outfile_open(&of, path);
    if (err)
        return err;
    if ((err = tradeoff_write_rows(of.f, rows, n)) != 0)
        return outfile_fail(&of, err);
    return outfile_commit(&of);
}

/* Worker @w of @workers: every job j = w, w + workers, ... of the list. */
static int worker(const struct scene *sc, const struct tradeoff_setting *set, const unsigned *js,
                  const unsigned *jr, size_t nj, unsigned bootstrap, unsigned w, unsigned workers,
                  const char *dir)
{
    for (size_t j = w; j < nj; j += workers) {
        int err = job_to_file(sc, &set[js[j]], js[j], jr[j], bootstrap, dir);
        if (err) {
            fprintf(stderr, "gyro-bench: job %s %u: %s\n", set[js[j]].name, jr[j], strerror(-err));
            return err;
        }
    }
    return 0;
}

static int wait_workers(const pid_t *pid, unsigned n)
{
    int bad = 0;
    for (unsigned w = 0; w < n; w++) {
        int st = 0;
        pid_t got;
        if (pid[w] <= 0) {
            bad = 1;
            continue;
        }
        while ((got = waitpid(pid[w], &st, 0)) < 0 && errno == EINTR)
            ;
        bad |= got < 0 || !(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    }
    return bad ? -EIO : 0;
}

int tradeoff_run_jobs(const struct scene *sc, const struct tradeoff_setting *set, size_t nset,
                      unsigned runs, unsigned bootstrap, int only_set, int only_run,
                      unsigned workers, const char *dir)
{
    size_t cap = nset * runs, nj = 0;
    unsigned *js = malloc((cap ? cap : 1) * 2 * sizeof *js), *jr = js ? js + (cap ? cap : 1) : NULL;
    pid_t pid[256];

    if (!js)
        return -ENOMEM;
    for (unsigned s = 0; s < nset; s++)
        for (unsigned r = 0; r < runs && !set[s].skipped; r++)
            if ((only_set < 0 || (unsigned)only_set == s) &&
                (only_run < 0 || (unsigned)only_run == r)) {
                js[nj] = s;
                jr[nj++] = r;
            }
    if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        free(js);
        return -errno;
    }
    if (workers < 1)
        workers = 1;
    if (workers > 256)
        workers = 256;
    if (workers > nj)
        workers = nj ? (unsigned)nj : 1;
    fflush(NULL);
    for (unsigned w = 0; w < workers; w++) {
        pid[w] = fork();
        if (pid[w] == 0)
            _exit(worker(sc, set, js, jr, nj, bootstrap, w, workers, dir) ? 1 : 0);
    }
    free(js);
    return wait_workers(pid, workers);
}

struct job_name {
    unsigned s, r;
    char name[256];
};

static int cmp_job(const void *a, const void *b)
{
    const struct job_name *x = a, *y = b;
    if (x->s != y->s)
        return x->s < y->s ? -1 : 1;
    return (x->r > y->r) - (x->r < y->r);
}

/* The job files of @dir, sorted by setting and run (malloc'ed into *@out). */
static long list_jobs(const char *dir, struct job_name **out)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    struct job_name *v = NULL;
    size_t n = 0, cap = 0;

    if (!d)
        return -errno;
    while ((e = readdir(d)) != NULL) {
        struct job_name j;
        char tail[8];
        if (sscanf(e->d_name, "job-%u-%u.%4s", &j.s, &j.r, tail) != 3 || strcmp(tail, "csv"))
            continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 64;
            struct job_name *p = realloc(v, cap * sizeof *p);
            if (!p) {
                free(v);
                closedir(d);
                return -ENOMEM;
            }
            v = p;
        }
        snprintf(j.name, sizeof j.name, "%s", e->d_name);
        v[n++] = j;
    }
    closedir(d);
    qsort(v, n, sizeof *v, cmp_job);
    *out = v;
    return (long)n;
}

long tradeoff_merge(const char *dir, struct tradeoff_stat **out, struct tradeoff_row **rows_out,
                    size_t *nrows, char *err, size_t errsz)
{
    struct job_name *jobs = NULL;
    struct tradeoff_row *rows = NULL;
    size_t n = 0, cap = 0;
    char path[4096];
    long nj = list_jobs(dir, &jobs), rc = 0;

    if (nj < 0) {
        snprintf(err, errsz, "%s: %s", dir, strerror((int)-nj));
        return nj;
    }
    for (long i = 0; i < nj && !rc; i++)
        if (!(rc = join_path(path, sizeof path, dir, jobs[i].name)))
            rc = tradeoff_read_rows(path, &rows, &n, &cap, err, errsz);
    free(jobs);
    if (!rc)
        rc = tradeoff_summarize(rows, n, out);
    if (rc >= 0 && rows_out) {
        *rows_out = rows;
        *nrows = n;
    } else {
        free(rows);
    }
    return rc;
}

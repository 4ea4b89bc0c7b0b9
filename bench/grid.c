/*
 * grid.c - the calibration map's cells, grid files and runs (grid.h).
 */
#include "bench/grid.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "analysis/analyzer.h"
#include "analysis/stream.h"
#include "bench/tradeoff.h"
#include "core/scene.h"
#include "sim/noise.h"

static const double default_lengths[] = {30.0, 120.0, 480.0};

/* Each term alone: five magnitudes (grid.h says what they are per sample). */
static const struct {
    enum term t;
    double v[5];
} alone[] = {
    {TERM_N, {0.001, 0.01, 0.1, 1.0, 5.0}},  {TERM_K, {0.001, 0.01, 0.1, 1.0, 5.0}},
    {TERM_B, {0.001, 0.01, 0.1, 1.0, 10.0}}, {TERM_R, {1e-4, 1e-3, 0.01, 0.1, 1.0}},
    {TERM_Q, {1e-5, 1e-4, 1e-3, 0.01, 0.1}},
};

/* Pairs: term a fixed at va, term b over three magnitudes. */
static const struct {
    enum term a, b;
    double va, vb[3];
} pairs[] = {
    {TERM_N, TERM_K, 0.05, {0.01, 0.1, 1.0}},   {TERM_N, TERM_B, 0.02, {0.005, 0.016, 0.1}},
    {TERM_N, TERM_R, 0.05, {1e-3, 0.01, 0.1}},  {TERM_B, TERM_K, 0.02, {0.01, 0.1, 1.0}},
    {TERM_B, TERM_R, 0.016, {1e-3, 0.01, 0.1}}, {TERM_N, TERM_Q, 0.05, {1e-4, 1e-3, 0.01}},
};

/* The family name of a mask: the term names in term order joined by '+'. */
static void family_of(unsigned terms, char *buf, size_t size)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int t = 0; t < TERM_COUNT; t++)
        if (terms & TERM_BIT(t))
            k += (size_t)snprintf(buf + k, k < size ? size - k : 0, "%s%s", k ? "+" : "",
                                  term_name((enum term)t));
}

/* The default name: each term and value in term order, '_' between, then the length. */
static void default_name(struct grid_cell *c)
{
    size_t k = 0, size = sizeof c->name;
    for (int t = 0; t < TERM_COUNT; t++)
        if (c->terms & TERM_BIT(t))
            k += (size_t)snprintf(c->name + k, k < size ? size - k : 0, "%s%s%g", k ? "_" : "",
                                  term_name((enum term)t), c->coef[t]);
    snprintf(c->name + k, k < size ? size - k : 0, "-%gs", c->duration_s);
}

static struct grid_cell *add_cell(struct grid *g, double duration_s)
{
    struct grid_cell *c = &g->cell[g->n++];
    *c = (struct grid_cell){.rate_hz = 256.0, .duration_s = duration_s, .range_dps = 320};
    return c;
}

static void finish_cell(struct grid_cell *c, unsigned col)
{
    default_name(c);
    family_of(c->terms, c->family, sizeof c->family);
    c->col = col;
}

void grid_default(struct grid *g)
{
    memset(g, 0, sizeof *g);
    g->seed = 1;
    for (size_t a = 0; a < sizeof alone / sizeof alone[0]; a++)
        for (unsigned i = 0; i < 5; i++)
            for (unsigned l = 0; l < 3; l++) {
                struct grid_cell *c = add_cell(g, default_lengths[l]);
                c->terms = TERM_BIT(alone[a].t);
                c->coef[alone[a].t] = alone[a].v[i];
                finish_cell(c, 3 * i + l);
            }
    for (size_t p = 0; p < sizeof pairs / sizeof pairs[0]; p++)
        for (unsigned i = 0; i < 3; i++)
            for (unsigned l = 0; l < 3; l++) {
                struct grid_cell *c = add_cell(g, default_lengths[l]);
                c->terms = TERM_BIT(pairs[p].a) | TERM_BIT(pairs[p].b);
                c->coef[pairs[p].a] = pairs[p].va;
                c->coef[pairs[p].b] = pairs[p].vb[i];
                finish_cell(c, 3 * i + l);
            }
}

/* One "key=value" of a cell line. */
static int cell_key(struct grid_cell *c, const char *key, const char *val, bool *has_col)
{
    char *end;
    int t = term_from_name(key);
    if (strcmp(key, "family") == 0)
        return strlen(val) < sizeof c->family
                   ? (snprintf(c->family, sizeof c->family, "%s", val), 0)
                   : -EBADMSG;
    if (strcmp(key, "expect") == 0)
        return strcmp(val, "unresolved") == 0 ? (c->expect_unresolved = true, 0) : -EBADMSG;
    double v = strtod(val, &end), w = 0.0;
    if (end == val || !isfinite(v))
        return -EBADMSG;
    if ((t == TERM_G || t == TERM_V) && *end == ':')
        w = strtod(end + 1, &end);
    if (*end)
        return -EBADMSG;
    if (strcmp(key, "rate") == 0)
        c->rate_hz = v;
    else if (strcmp(key, "duration") == 0)
        c->duration_s = v;
    else if (strcmp(key, "range") == 0)
        c->range_dps = (unsigned)v;
    else if (strcmp(key, "filter") == 0)
        c->filter_m = (unsigned)v;
    else if (strcmp(key, "col") == 0)
        *has_col = true, c->col = (unsigned)v;
    else if (t < 0 || !(v > 0.0) || ((t == TERM_G || t == TERM_V) && !(w > 0.0)))
        return -EBADMSG;
    else {
        c->terms |= TERM_BIT(t);
        c->coef[t] = v;
        if (t == TERM_G)
            c->gm_tc_s = w;
        if (t == TERM_V)
            c->vib_hz = w;
    }
    return 0;
}

/* The heat-map column of a cell without col=: its position in its family so far. */
static unsigned next_col(const struct grid *g, const char *family)
{
    unsigned k = 0;
    for (size_t i = 0; i + 1 < g->n; i++)
        k += strcmp(g->cell[i].family, family) == 0;
    return k;
}

static int parse_cell(struct grid *g, char *rest)
{
    if (g->n >= GRID_MAX_CELLS)
        return -E2BIG;
    struct grid_cell *c = add_cell(g, 0.0);
    bool has_col = false;
    char *save = NULL, *tok = strtok_r(rest, " \t", &save);
    if (!tok || strlen(tok) >= sizeof c->name)
        return -EBADMSG;
    snprintf(c->name, sizeof c->name, "%s", tok);
    while ((tok = strtok_r(NULL, " \t", &save)) != NULL) {
        char *eq = strchr(tok, '=');
        if (!eq)
            return -EBADMSG;
        *eq = '\0';
        if (cell_key(c, tok, eq + 1, &has_col))
            return -EBADMSG;
    }
    if (!c->terms || !(c->duration_s > 0.0) || !(c->rate_hz > 0.0))
        return -EBADMSG;
    if (!c->family[0])
        family_of(c->terms, c->family, sizeof c->family);
    if (!has_col)
        c->col = next_col(g, c->family);
    return 0;
}

static int parse_line(struct grid *g, char *line)
{
    char word[16];
    unsigned long long v;
    int used = 0;
    line[strcspn(line, "#;\r\n")] = '\0';
    if (sscanf(line, " %15s%n", word, &used) != 1)
        return 0; /* blank */
    if (strcmp(word, "cell") == 0)
        return parse_cell(g, line + used);
    if (sscanf(line + used, " %llu", &v) != 1)
        return -EBADMSG;
    if (strcmp(word, "runs") == 0 && v >= 1 && v <= 100000)
        g->runs = (unsigned)v;
    else if (strcmp(word, "bootstrap") == 0 && v >= 20 && v <= 100000)
        g->bootstrap = (unsigned)v;
    else if (strcmp(word, "seed") == 0)
        g->seed = v;
    else
        return -EBADMSG;
    return 0;
}

int grid_load(const char *path, struct grid *g, char *err, size_t errsz)
{
    char line[1024];
    int lineno = 0, rc = 0;
    FILE *f = fopen(path, "r");

    memset(g, 0, sizeof *g);
    g->seed = 1;
    if (!f) {
        rc = -errno;
        snprintf(err, errsz, "%s: %s", path, strerror(errno));
        return rc;
    }
    while (!rc && fgets(line, sizeof line, f)) {
        lineno++;
        if ((rc = parse_line(g, line)) != 0)
            snprintf(err, errsz, "%s:%d: %s", path, lineno,
                     rc == -E2BIG ? "too many cells" : "not a grid line (grid.h has the format)");
    }
    fclose(f);
    if (!rc && g->n == 0) {
        snprintf(err, errsz, "%s: no cell", path);
        rc = -EBADMSG;
    }
    return rc;
}

int grid_write(FILE *f, const struct grid *g, unsigned runs, unsigned bootstrap)
{
    fprintf(f,
            "# gyro-bench map grid (bench/grid.h has the format)\nruns %u\nbootstrap %u\n"
            "seed %llu\n",
            runs, bootstrap, (unsigned long long)g->seed);
    for (size_t i = 0; i < g->n; i++) {
        const struct grid_cell *c = &g->cell[i];
        fprintf(f, "cell %s rate=%g duration=%g range=%u filter=%u family=%s col=%u", c->name,
                c->rate_hz, c->duration_s, c->range_dps, c->filter_m, c->family, c->col);
        for (int t = 0; t < TERM_COUNT; t++)
            if (c->terms & TERM_BIT(t))
                fprintf(f, " %s=%.10g", term_name((enum term)t), c->coef[t]);
        if (c->terms & TERM_BIT(TERM_G))
            fprintf(f, ":%.10g", c->gm_tc_s);
        if (c->terms & TERM_BIT(TERM_V))
            fprintf(f, ":%.10g", c->vib_hz);
        fprintf(f, "%s\n", c->expect_unresolved ? " expect=unresolved" : "");
    }
    return ferror(f) ? -EIO : 0;
}

int grid_scene_text(const struct grid_cell *c, uint64_t seed, char *buf, size_t size)
{
    char name[GRID_NAME_MAX];
    snprintf(name, sizeof name, "%s", c->name);
    for (char *p = name; *p; p++)
        if (!strchr("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-", *p))
            *p = '_';
    size_t k = (size_t)snprintf(buf, size,
                                "[scene]\nname = %s\nrate = %.10g Hz\nduration = %.10g s\n"
                                "seed = %llu\n[gyro X]\nrange = %u deg/s\nfilter = %u\n",
                                name, c->rate_hz, c->duration_s, (unsigned long long)seed,
                                c->range_dps, c->filter_m);
    for (int t = 0; t < TERM_COUNT && k < size; t++) {
        if (!(c->terms & TERM_BIT(t)))
            continue;
        k += (size_t)snprintf(buf + k, size - k, "%s = %.10g %s", term_name((enum term)t),
                              c->coef[t], term_unit((enum term)t));
        if (t == TERM_G)
            k += (size_t)snprintf(buf + k, k < size ? size - k : 0, " %.10g s", c->gm_tc_s);
        if (t == TERM_V)
            k += (size_t)snprintf(buf + k, k < size ? size - k : 0, " %.10g Hz", c->vib_hz);
        k += (size_t)snprintf(buf + k, k < size ? size - k : 0, "\n");
    }
    return k < size ? (int)k : -ENOSPC;
}

uint64_t grid_seed(uint64_t map_seed, const char *name, unsigned run)
{
    uint64_t h = 1469598103934665603ull; /* FNV-1a */
    for (const unsigned char *p = (const unsigned char *)name; *p; p++)
        h = (h ^ *p) * 1099511628211ull;
    return noise_seed(noise_seed(map_seed ^ h, 0, TERM_N), run, TERM_N);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The scene fit's outcome of gyro 0 into @out. */
static void take_scene_fit(const struct scene *sc, const struct report *rep, struct grid_run *out)
{
    const struct analyze_result *ar = rep->g[0].ar;
    const struct scene_gyro *g = &sc->gyro[0];
    out->error = !ar;
    out->verdict = rep->verdict;
    for (int t = 0; t < TERM_COUNT; t++) {
        struct grid_term_run *w = &out->t[t];
        bool bad = !ar || !ar->term[t].present;
        if (!(g->terms & TERM_BIT(t)))
            continue;
        w->failed = bad;
        w->effective = ar && ar->term[t].has_injected ? ar->term[t].effective : g->coef[t];
        w->estimate = bad ? NAN : ar->term[t].estimate;
        w->lo = bad ? NAN : ar->term[t].lo;
        w->hi = bad ? NAN : ar->term[t].hi;
        w->verdict = bad ? VERDICT_NONE : ar->term[t].verdict;
    }
}

/* The second analysis: the same counts, the scene's terms unknown (--fit auto). */
static void auto_fit(const struct scene *sc, const struct stream_gyro *sg, uint64_t seed,
                     struct analyze_result *res, struct grid_run *out)
{
    const struct scene_gyro *g = &sc->gyro[0];
    struct analyze_record rec = {
        .counts = sg->counts, .n = sg->n, .lsb = g->lsb_dps, .tau0 = sc->tau0_s};
    struct analyze_options ao = {
        .mask = TERM_IEEE | (g->terms & (TERM_BIT(TERM_G) | TERM_BIT(TERM_V))),
        .fit = ANALYZE_FIT_AUTO,
        .grid = AVAR_GRID_OCTAVE,
        .est = AVAR_OVERLAPPING,
        .confidence = 0.95,
        .bootstrap = GRID_AUTO_BOOTSTRAP,
        .seed = noise_seed(seed ^ 0xA070u, 0, TERM_N),
        .filter_m = g->filter_m,
        .sat_counts = g->sat_counts,
        .shape = g->shape,
    };
    int err = analyze_record(&rec, &ao, NULL, res);
    out->auto_error = err != 0;
    /* the terms --fit auto selected: the device floor (N_q, B_q: the rounding's own
     * noise, autofit.h) is fitted but not selected */
    out->auto_mask = err ? 0 : res->mask & ~res->floor_mask;
}

struct job_mem {
    struct scene sc;
    struct stream st;
    struct analyzer_results res;
    struct report rep;
};

int grid_job(const struct grid *g, unsigned ci, unsigned run, unsigned bootstrap,
             struct grid_run *out, char *err, size_t errsz)
{
    char text[2048];
    const struct grid_cell *c = &g->cell[ci];
    struct job_mem *m = calloc(1, sizeof *m);
    int rc;

    memset(out, 0, sizeof *out);
    *out = (struct grid_run){.cell = ci, .run = run, .seed = grid_seed(g->seed, c->name, run)};
    if (!m)
        return -ENOMEM;
    double t0 = now_s();
    if (grid_scene_text(c, out->seed, text, sizeof text) < 0 ||
        scene_parse(text, c->name, &m->sc, err, errsz) != 0) {
        free(m);
        return -EINVAL;
    }
    if ((rc = analyzer_stream_open(&m->sc, &m->st, 0.0)) != 0 ||
        (rc = tradeoff_simulate(&m->sc, out->seed, &m->st)) != 0) {
        snprintf(err, errsz, "cell %s: simulation: %s", c->name, strerror(-rc));
        stream_free(&m->st);
        free(m);
        return -EINVAL;
    }
    struct analyzer_options ao = {.fit = ANALYZE_FIT_SCENE,
                                  .grid = AVAR_GRID_OCTAVE,
                                  .est = AVAR_OVERLAPPING,
                                  .confidence = 0.95,
                                  .bootstrap = bootstrap,
                                  .seed = out->seed,
                                  .source = "memory"};
    analyzer_run(&m->sc, &m->st, &ao, &m->res, &m->rep);
    take_scene_fit(&m->sc, &m->rep, out);
    auto_fit(&m->sc, &m->st.g[0], out->seed, &m->res.r[1], out);
    out->wall_s = now_s() - t0;
    stream_free(&m->st);
    free(m);
    return 0;
}

/* One run as one TSV line: the run's fields, then effective, estimate, lo, hi, verdict,
 * failed of every term (zeros for the terms the cell lacks). */
static void write_run(FILE *f, const struct grid_run *r)
{
    fprintf(f, "%u\t%u\t%llu\t%d\t%d\t%u\t%d\t%.4f", r->cell, r->run, (unsigned long long)r->seed,
            (int)r->verdict, r->error, r->auto_mask, r->auto_error, r->wall_s);
    for (int t = 0; t < TERM_COUNT; t++)
        fprintf(f, "\t%.10g\t%.10g\t%.10g\t%.10g\t%d\t%d", r->t[t].effective, r->t[t].estimate,
                r->t[t].lo, r->t[t].hi, (int)r->t[t].verdict, r->t[t].failed);
    fputc('\n', f);
}

static int parse_run(char *line, struct grid_run *r)
{
    char *save = NULL, *f[8 + 6 * TERM_COUNT];
    size_t n = 0;
    for (char *p = strtok_r(line, "\t\n", &save); p && n < sizeof f / sizeof f[0];
         p = strtok_r(NULL, "\t\n", &save))
        f[n++] = p;
    if (n != sizeof f / sizeof f[0])
        return -EBADMSG;
    memset(r, 0, sizeof *r);
    r->cell = (unsigned)strtoul(f[0], NULL, 10);
    r->run = (unsigned)strtoul(f[1], NULL, 10);
    r->seed = strtoull(f[2], NULL, 10);
    r->verdict = (enum verdict)atoi(f[3]);
    r->error = atoi(f[4]) != 0;
    r->auto_mask = (unsigned)strtoul(f[5], NULL, 10);
    r->auto_error = atoi(f[6]) != 0;
    r->wall_s = strtod(f[7], NULL);
    for (int t = 0; t < TERM_COUNT; t++) {
        char **v = f + 8 + 6 * t;
        r->t[t] =
            (struct grid_term_run){strtod(v[0], NULL), strtod(v[1], NULL),       strtod(v[2], NULL),
                                   strtod(v[3], NULL), (enum verdict)atoi(v[4]), atoi(v[5]) != 0};
    }
    return 0;
}

static void tsv_path(char *path, size_t size, const char *dir, unsigned w)
{
    snprintf(path, size, "%s/runs-%u.tsv", dir, w);
}

/* Worker @w of @workers: jobs j = w, w + workers, ... (j = cell * runs + run). */
static int worker(const struct grid *g, unsigned runs, unsigned bootstrap, unsigned w,
                  unsigned workers, const char *dir)
{
    char path[4096], err[512];
    struct grid_run r;
    tsv_path(path, sizeof path, dir, w);
    FILE *f = fopen(path, "w");
    if (!f)
        return -errno;
    for (size_t j = w; j < g->n * runs; j += workers) {
        int rc =
            grid_job(g, (unsigned)(j / runs), (unsigned)(j % runs), bootstrap, &r, err, sizeof err);
        if (rc) {
            fprintf(stderr, "gyro-bench map: %s\n", rc == -EINVAL ? err : strerror(-rc));
            fclose(f);
            return rc;
        }
        write_run(f, &r);
        fflush(f);
    }
    return fclose(f) ? -EIO : 0;
}

static int cmp_run(const void *a, const void *b)
{
    const struct grid_run *x = a, *y = b;
    if (x->cell != y->cell)
        return x->cell < y->cell ? -1 : 1;
    return (x->run > y->run) - (x->run < y->run);
}

/* Every DIR/runs-W.tsv of the @workers into *@out. */
static int read_runs(const char *dir, unsigned workers, size_t cap, struct grid_run **out,
                     size_t *n)
{
    char path[4096], line[4096];
    struct grid_run *v = malloc((cap ? cap : 1) * sizeof *v);
    int rc = 0;
    *n = 0;
    if (!v)
        return -ENOMEM;
    for (unsigned w = 0; w < workers && !rc; w++) {
        tsv_path(path, sizeof path, dir, w);
        FILE *f = fopen(path, "r");
        if (!f) {
            rc = -errno;
            break;
        }
        while (!rc && fgets(line, sizeof line, f))
            rc = *n < cap ? parse_run(line, &v[(*n)++]) : -EBADMSG;
        fclose(f);
    }
    if (rc) {
        free(v);
        return rc;
    }
    qsort(v, *n, sizeof *v, cmp_run);
    *out = v;
    return 0;
}

int grid_run_all(const struct grid *g, unsigned runs, unsigned bootstrap, unsigned workers,
                 const char *dir, struct grid_run **out, size_t *nruns)
{
    pid_t pid[256];
    int bad = 0;
    if (mkdir(dir, 0755) != 0 && errno != EEXIST)
        return -errno;
    workers = workers < 1 ? 1 : workers > 256 ? 256 : workers;
    if (workers > g->n * runs)
        workers = (unsigned)(g->n * runs);
    fflush(NULL);
    for (unsigned w = 0; w < workers; w++) {
        pid[w] = fork();
        if (pid[w] == 0)
            _exit(worker(g, runs, bootstrap, w, workers, dir) ? 1 : 0);
    }
    for (unsigned w = 0; w < workers; w++) {
        int st = 0;
        pid_t got = -1;
        while (pid[w] > 0 && (got = waitpid(pid[w], &st, 0)) < 0 && errno == EINTR)
            ;
        bad |= got < 0 || !(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    }
    return bad ? -EIO : read_runs(dir, workers, g->n * runs, out, nruns);
}

/*
 * bench_perf.c - speed of gyrobench's cores, each side by side with a reference and a bound
 * measured in the same run (`make bench`; plain text tables on stdout).
 *
 *   build/rel/bench_perf [--sizes 1e7,1e8] [--runs R] [--sim-samples N] [--all-n N]
 *                        [--only avar|sim|dev|all]
 *
 * 1. Allan variance, overlapping, octave grid m = 1, 2, 4, .. <= n/4, of n int16 counts
 *    (14-bit: triangular on [-8191, 8191], splitmix64, seed 1), three ways:
 *      gyrobench  avar_counts(): exact integer AVAR (SSE2 kernel, 192-bit sums);
 *      textbook   double precision as allantools does it: the rate y = c lsb, the phase
 *                 x_{k+1} = x_k + y_k tau0 by a running sum (8 (n + 1) bytes), then per tau
 *                 the direct loop sum (x_{k+2m} - 2 x_{k+m} + x_k)^2 / (2 tau^2 C): O(n) per
 *                 tau with prefix sums (the phase), the cumulative sum timed with it;
 *      bound      one pass over the samples per tau: an SSE2 loop that only sums the n
 *                 int16 once for each tau of the grid (what any estimator reading the data
 *                 once per tau must at least spend).
 *    Each size runs in a child process (fork) so that its peak RSS (getrusage ru_maxrss
 *    of the child, after generation, after gyrobench, after textbook) is its own.
 *    The relative difference of textbook from gyrobench (the exact value) is printed too.
 * 2. Simulator: noise_fill() samples per second per term (tau0 = 1/256 s, blocks of
 *    SIMRUN_BLOCK as simrun does), against the raw GSL loop gsl_ran_gaussian_ziggurat on
 *    mt19937 (the bound: every term but R draws at least one deviate per sample); sums of
 *    terms against the sum of their parts (an absent term costs nothing); whole scenes
 *    through simrun_step() (noise, device model, frame encoding; no bus), also with every
 *    term but N removed from the scene text.
 * 3. Deviations (analysis/dev.h) of the first size's counts: the seven O(n)-per-tau kinds
 *    together and alone, and Theo1's cost per inner step (CPU time, best of R runs).
 * 4. All tau: every m up to n/4 of --all-n counts (default 1e6: 250,000 taus), the exact
 *    all-tau avarall_counts() against the per-tau kernel (sampled, see all_section()).
 * Every figure is the median of R runs (default 5; sizes >= 1e9: one run) timed with
 * clock_gettime(CLOCK_MONOTONIC). Exit 0, 1 when a measurement failed, 2 bad argument.
 */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <emmintrin.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "analysis/avar.h"
#include "analysis/avarall.h"
#include "analysis/dev.h"
#include "measure.h"
#include "sim/noise.h"
#include "core/scene.h"
#include "sim/simrun.h"

#define MAX_SIZES 8
#define MAX_RUNS  15
#define MAX_TAUS  64
#define LSB_DPS   0.07326 /* ADIS16250 at +-320 deg/s, deg/s per count */
#define TAU0_S    (1.0 / 256.0)

struct config {
    uint64_t sizes[MAX_SIZES];
    size_t nsizes;
    int runs;
    uint64_t sim_samples;
    int do_avar, do_sim, do_dev, do_all;
    uint64_t all_n;
};

static double now_s(void)
{
    return measure_now_s();
}

static double maxrss_mib(void)
{
    return (double)measure_peak_rss_kib() / 1024.0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

/* n counts, triangular on [-8191, 8191] (the 14-bit range), two per 64-bit draw. */
static void fill_counts(int16_t *c, size_t n)
{
    uint64_t s = 1;
    for (size_t i = 0; i < n; i += 2) {
        uint64_t x = splitmix64(&s);
        c[i] = (int16_t)((int)(x & 0x1FFF) - (int)((x >> 13) & 0x1FFF));
        if (i + 1 < n)
            c[i + 1] = (int16_t)((int)((x >> 26) & 0x1FFF) - (int)((x >> 39) & 0x1FFF));
    }
}

/* ---- 1. Allan variance ---- */

/* Textbook: phase by running sum, then the direct second-difference loop per tau. */
static int textbook_avar(const int16_t *c, size_t n, const uint64_t *m, size_t nm, double *out)
{
    double *x = malloc((n + 1) * sizeof *x);
    if (!x)
        return -ENOMEM;
    x[0] = 0.0;
    for (size_t k = 0; k < n; k++)
        x[k + 1] = x[k] + (double)c[k] * LSB_DPS * TAU0_S;
    for (size_t i = 0; i < nm; i++) {
        size_t mm = (size_t)m[i], nc = n + 1 - 2 * mm;
        double s = 0.0;
        for (size_t k = 0; k < nc; k++) {
            double d = x[k + 2 * mm] - 2.0 * x[k + mm] + x[k];
            s += d * d;
        }
        double tau = (double)mm * TAU0_S;
        out[i] = s / (2.0 * tau * tau * (double)nc);
    }
    free(x);
    return 0;
}

/* The bound: one SSE2 summing pass over the n samples per tau. */
static int64_t one_pass(const int16_t *c, size_t n)
{
    const __m128i ones = _mm_set1_epi16(1);
    __m128i acc = _mm_setzero_si128();
    size_t i = 0;
    int64_t s = 0;
    for (; n - i >= 8; i += 8) {
        __m128i v = _mm_loadu_si128((const __m128i *)(const void *)(c + i));
        __m128i p = _mm_madd_epi16(v, ones); /* 4 x int32, |p| <= 2 * 8191 */
        acc = _mm_add_epi64(acc, _mm_unpacklo_epi32(p, _mm_srai_epi32(p, 31)));
        acc = _mm_add_epi64(acc, _mm_unpackhi_epi32(p, _mm_srai_epi32(p, 31)));
    }
    int64_t a2[2];
    _mm_storeu_si128((__m128i *)(void *)a2, acc);
    s = a2[0] + a2[1];
    for (; i < n; i++)
        s += c[i];
    return s;
}

struct avar_times {
    double gyro_s, text_s, bound_s;       /* medians */
    double gyro_cpu_s;                    /* median CPU time of gyrobench's runs */
    double gyro_text, gyro_bound;         /* medians of the per-run ratios */
    double rss_input, rss_gyro, rss_text; /* MiB, peak RSS after each stage */
    double max_rel;                       /* max |textbook / gyrobench - 1| */
    size_t nm;
};

static double time_gyro(const int16_t *c, size_t n, const uint64_t *m, size_t nm,
                        struct avar_point *pt)
{
    double t0 = now_s();
    if (avar_counts(c, n, LSB_DPS, TAU0_S, AVAR_OVERLAPPING, m, nm, pt))
        return NAN;
    return now_s() - t0;
}

static double time_text(const int16_t *c, size_t n, const uint64_t *m, size_t nm, double *av)
{
    double t0 = now_s();
    if (textbook_avar(c, n, m, nm, av))
        return NAN;
    return now_s() - t0;
}

static double time_bound(const int16_t *c, size_t n, size_t nm)
{
    static volatile int64_t sink;
    double t0 = now_s();
    for (size_t i = 0; i < nm; i++)
        sink += one_pass(c, n);
    return now_s() - t0;
}

/*
 * The three interleaved, run by run (bound, gyrobench, textbook), so that a load change
 * on the shared machine hits all of them; the ratios are the medians of the per-run ones.
 */
static int avar_runs(const int16_t *c, size_t n, const uint64_t *m, int runs, struct avar_point *pt,
                     double *av, struct avar_times *at)
{
    double tb[MAX_RUNS], tg[MAX_RUNS], tt[MAX_RUNS], rt[MAX_RUNS], rb[MAX_RUNS], cg[MAX_RUNS];
    at->rss_gyro = at->rss_input;
    for (int r = 0; r < runs; r++) {
        tb[r] = time_bound(c, n, at->nm);
        double c0 = measure_cpu_s();
        tg[r] = time_gyro(c, n, m, at->nm, pt);
        cg[r] = measure_cpu_s() - c0;
        if (r == 0)
            at->rss_gyro = maxrss_mib(); /* before the textbook's phase array */
        tt[r] = time_text(c, n, m, at->nm, av);
        if (isnan(tg[r]) || isnan(tt[r]))
            return -ENOMEM;
        rt[r] = tg[r] / tt[r];
        rb[r] = tg[r] / tb[r];
    }
    at->bound_s = median(tb, runs);
    at->gyro_s = median(tg, runs);
    at->gyro_cpu_s = median(cg, runs);
    at->text_s = median(tt, runs);
    at->gyro_text = median(rt, runs);
    at->gyro_bound = median(rb, runs);
    return 0;
}

/* All three on n counts; the figures into *at. */
static int avar_measure(size_t n, int runs, struct avar_times *at)
{
    uint64_t m[MAX_TAUS];
    struct avar_point pt[MAX_TAUS];
    double av[MAX_TAUS];
    size_t nm =
        avar_grid(AVAR_GRID_OCTAVE, 0, avar_default_m_max(n, AVAR_OVERLAPPING), m, MAX_TAUS);
    int16_t *c = malloc(n * sizeof *c);
    if (!c || nm == 0 || nm > MAX_TAUS) {
        free(c);
        return -ENOMEM;
    }
    fill_counts(c, n);
    at->nm = nm;
    at->rss_input = maxrss_mib();
    int err = avar_runs(c, n, m, runs, pt, av, at);
    at->rss_text = maxrss_mib();
    at->max_rel = 0.0;
    for (size_t i = 0; !err && i < nm; i++) {
        double rel = fabs(av[i] / pt[i].avar - 1.0);
        at->max_rel = rel > at->max_rel ? rel : at->max_rel;
    }
    free(c);
    return err;
}

/* One size in a child process: its peak RSS is its own; the figures come back by a pipe. */
static int avar_size(size_t n, int runs, struct avar_times *at)
{
    int p[2];
    if (pipe(p) < 0)
        return -errno;
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0)
        return -errno;
    if (pid == 0) {
        close(p[0]);
        int err = avar_measure(n, runs, at);
        ssize_t w = err ? 0 : write(p[1], at, sizeof *at);
        _exit(w == (ssize_t)sizeof *at ? 0 : 1);
    }
    close(p[1]);
    ssize_t got = read(p[0], at, sizeof *at);
    close(p[0]);
    int st = 0;
    waitpid(pid, &st, 0);
    return got == (ssize_t)sizeof *at && WIFEXITED(st) && WEXITSTATUS(st) == 0 ? 0 : -EIO;
}

static void avar_table_head(void)
{
    printf("\n== 1. Allan variance, overlapping, octave grid m = 1, 2, 4, .. <= n/4\n"
           "   n int16 counts, 14-bit (triangular on [-8191, 8191], splitmix64 seed 1),\n"
           "   lsb 0.07326 deg/s, tau0 1/256 s; textbook = double phase by running sum +\n"
           "   direct loop per tau (O(n) per tau); bound = one SSE2 read of the n samples\n"
           "   per tau; peak RSS (ru_maxrss) after generating the input, after gyrobench,\n"
           "   after textbook; median of R runs\n\n");
    printf("%-7s %4s %4s | %11s %11s %11s | %9s %9s | %9s %9s %9s | %9s\n", "n", "taus", "R",
           "gyrobench", "textbook", "bound", "gyro/text", "gyro/bnd", "RSS in", "RSS gyro",
           "RSS text", "text err");
}

static int avar_section(const struct config *cf)
{
    int fails = 0;
    avar_table_head();
    for (size_t i = 0; i < cf->nsizes; i++) {
        size_t n = (size_t)cf->sizes[i];
        int runs = n >= 1000000000u ? 1 : cf->runs;
        struct avar_times at;
        if (avar_size(n, runs, &at)) {
            printf("%-7.0e  measurement failed (memory?)\n", (double)n);
            fails++;
            continue;
        }
        printf("%-7.0e %4zu %4d | %9.4f s %9.4f s %9.4f s | %8.3fx %8.2fx | %5.0f MiB %5.0f MiB "
               "%5.0f MiB | %9.1e\n",
               (double)n, at.nm, runs, at.gyro_s, at.text_s, at.bound_s, at.gyro_text,
               at.gyro_bound, at.rss_input, at.rss_gyro, at.rss_text, at.max_rel);
        printf("%-7s gyrobench %.4f s of CPU; per sample per tau: gyrobench %.3f ns, textbook "
               "%.3f ns, bound %.3f ns\n",
               "", at.gyro_cpu_s, 1e9 * at.gyro_s / ((double)n * (double)at.nm),
               1e9 * at.text_s / ((double)n * (double)at.nm),
               1e9 * at.bound_s / ((double)n * (double)at.nm));
        fflush(stdout);
    }
    printf("   (ratios: gyro/text = gyrobench / textbook, gyro/bnd = gyrobench / bound, each the\n"
           "    median of the per-run ratios (the three interleaved run by run);\n"
           "    text err = max over taus of |textbook / gyrobench - 1|, gyrobench exact)\n");
    return fails;
}

/* Where gyrobench's time goes at one size: each tau alone (one avar_counts() call, which
 * includes its min/max scan of the input) against one bound pass, median of R runs. */
static int avar_split(size_t n, int runs)
{
    uint64_t m[MAX_TAUS];
    size_t nm =
        avar_grid(AVAR_GRID_OCTAVE, 0, avar_default_m_max(n, AVAR_OVERLAPPING), m, MAX_TAUS);
    int16_t *c = malloc(n * sizeof *c);
    if (!c || nm > MAX_TAUS) {
        free(c);
        return -ENOMEM;
    }
    fill_counts(c, n);
    printf("\n   timing split at n = %.0e: each tau alone (one avar_counts() call: its min/max\n"
           "   scan of the input + the kernel), against one bound pass\n\n"
           "   %9s %11s %11s %9s %14s\n",
           (double)n, "m", "gyrobench", "bound", "gyro/bnd", "ns/sample");
    double total = 0.0;
    for (size_t i = 0; i < nm; i++) {
        struct avar_point pt;
        double tg[MAX_RUNS], tb[MAX_RUNS];
        for (int r = 0; r < runs; r++) {
            tb[r] = time_bound(c, n, 1);
            tg[r] = time_gyro(c, n, &m[i], 1, &pt);
        }
        double g = median(tg, runs), b = median(tb, runs);
        total += g;
        printf("   %9" PRIu64 " %9.2f ms %9.2f ms %8.2fx %11.3f ns\n", m[i], 1e3 * g, 1e3 * b,
               g / b, 1e9 * g / (double)(n - 2 * m[i] + 1));
    }
    printf("   %9s %9.2f ms (sum of the taus alone)\n", "total", 1e3 * total);
    free(c);
    return 0;
}

/* ---- 2. Simulator ---- */

struct sim_case {
    const char *name;
    unsigned terms;
    uint64_t record; /* record_samples (B: the number of GM processes, Kasdin's filter) */
    enum noise_b_generator bgen;
};

static void sim_params(const struct sim_case *sc, struct noise_params *p)
{
    static const double coef[TERM_COUNT] = {
        [TERM_N] = 0.05, [TERM_K] = 0.1, [TERM_B] = 0.014, [TERM_R] = 1e-4, [TERM_Q] = 0.006};
    *p = (struct noise_params){.tau0_s = TAU0_S,
                               .record_samples = sc->record,
                               .terms = sc->terms,
                               .b_generator = sc->bgen};
    memcpy(p->coef, coef, sizeof coef);
}

/* Seconds per sample of one run of noise_fill() for one case: n samples in blocks. */
static double sim_once(const struct sim_case *sc, uint64_t n)
{
    static double buf[SIMRUN_BLOCK];
    struct noise_params p;
    sim_params(sc, &p);
    struct noise *g = noise_create(&p, 1, 0);
    if (!g)
        return NAN;
    double t0 = now_s();
    for (uint64_t k = 0; k < n; k += SIMRUN_BLOCK)
        noise_fill(g, buf, SIMRUN_BLOCK);
    double t = (now_s() - t0) / (double)((n + SIMRUN_BLOCK - 1) / SIMRUN_BLOCK * SIMRUN_BLOCK);
    noise_destroy(g);
    return t;
}

/* The bound, one run: the raw GSL loop, one ziggurat deviate per sample into a block. */
static double gauss_once(uint64_t n)
{
    static double buf[SIMRUN_BLOCK];
    static volatile double sink;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!rng)
        return NAN;
    gsl_rng_set(rng, 1);
    double t0 = now_s();
    for (uint64_t k = 0; k < n; k += SIMRUN_BLOCK)
        for (size_t j = 0; j < SIMRUN_BLOCK; j++)
            buf[j] = gsl_ran_gaussian_ziggurat(rng, 0.8);
    double t = (now_s() - t0) / (double)((n + SIMRUN_BLOCK - 1) / SIMRUN_BLOCK * SIMRUN_BLOCK);
    sink = buf[0];
    (void)sink;
    gsl_rng_free(rng);
    return t;
}

/* A median figure and the median of its per-run ratio to the bound (run back to back). */
struct paired {
    double s;     /* seconds per sample */
    double ratio; /* s / bound s */
};

static struct paired sim_paired(const struct sim_case *sc, uint64_t n, int runs)
{
    double t[MAX_RUNS], r[MAX_RUNS];
    for (int i = 0; i < runs; i++) {
        double b = gauss_once(n < 2000000 ? n : 2000000);
        t[i] = sc ? sim_once(sc, n) : gauss_once(n);
        r[i] = t[i] / b;
    }
    return (struct paired){median(t, runs), median(r, runs)};
}

static void sim_row(const char *name, struct paired p, const char *note)
{
    printf("   %-26s %8.2f Msamples/s %7.2f ns/sample  this/bound = %5.2fx  %s\n", name, 1e-6 / p.s,
           1e9 * p.s, p.ratio, note);
}

#define TB(t) TERM_BIT(TERM_##t)

/* Each term alone; part[] gets the cost of N, K, B (gm, k = 7), R, Q (TERM order) in units
 * of the bound (the per-run ratios, robust to a load change between the rows). */
static int sim_terms(const struct config *cf, double part[TERM_COUNT])
{
    const struct sim_case one[] = {
        {"N", TB(N), 1, NOISE_B_GM},
        {"K", TB(K), 1, NOISE_B_GM},
        {"B gm, k = 2 processes", TB(B), 10, NOISE_B_GM},
        {"B gm, k = 4 (record 1e3)", TB(B), 1000, NOISE_B_GM},
        {"B gm, k = 7 (record 1e6)", TB(B), 1000000, NOISE_B_GM},
        {"B gm, k = 9 (record 1e8)", TB(B), 100000000, NOISE_B_GM},
        {"B kasdin, record 2^17", TB(B), 1u << 17, NOISE_B_KASDIN},
        {"B kasdin, record 2^20", TB(B), 1u << 20, NOISE_B_KASDIN},
        {"R", TB(R), 1, NOISE_B_GM},
        {"Q", TB(Q), 1, NOISE_B_GM},
    };
    printf("\n   one term each (noise_fill, blocks of %d, tau0 1/256 s; B gm: k = J + 1\n"
           "   Gauss-Markov processes for the record length; Kasdin: FFT blocks of the record)\n\n",
           SIMRUN_BLOCK);
    for (size_t i = 0; i < sizeof one / sizeof one[0]; i++) {
        uint64_t n = one[i].bgen == NOISE_B_KASDIN ? 2 * one[i].record : cf->sim_samples;
        struct paired p = sim_paired(&one[i], n, cf->runs);
        if (isnan(p.s))
            return -ENOMEM;
        char note[64];
        snprintf(note, sizeof note, "(%.0e samples)", (double)n);
        sim_row(one[i].name, p, note);
        for (int t = 0; t < TERM_COUNT; t++)
            if (one[i].terms == TERM_BIT(t) && (t != TERM_B || one[i].record == 1000000))
                part[t] = p.ratio;
    }
    return 0;
}

/* Sums of terms against the sum of their parts: what a scene pays is what it lists. */
static int sim_sums(const struct config *cf, const double part[TERM_COUNT])
{
    static const char *names[] = {"no term (bias only)", "N",       "N+K",
                                  "N+K+B(gm,k=7)",       "N+K+B+R", "N+K+B+R+Q"};
    printf("\n   sums of terms (B gm for a 1e6-sample record, k = 7) against the sum of the\n"
           "   parts measured above, both in units of the bound: an absent term costs nothing\n\n");
    /* the five IEEE terms in terms.h order (G and V need a shape; they are not summed here) */
    for (int i = 0; i < (int)(sizeof names / sizeof names[0]); i++) {
        struct sim_case sc = {names[i], (1u << i) - 1u, 1000000, NOISE_B_GM};
        struct paired p = sim_paired(&sc, cf->sim_samples, cf->runs);
        double sum = 0.0;
        if (isnan(p.s))
            return -ENOMEM;
        for (int t = 0; t < i; t++)
            sum += part[t];
        char note[96] = "";
        if (i > 0)
            snprintf(note, sizeof note, "sum of the parts = %.2fx; measured / sum = %.2fx", sum,
                     p.ratio / sum);
        sim_row(names[i], p, note);
    }
    return 0;
}

/* A scene file's text with every noise-term line except N dropped (for the N-only scene). */
static char *scene_text_n_only(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[512];
    size_t cap = 1 << 16, len = 0;
    char *out = f ? calloc(1, cap) : NULL;
    while (out && fgets(line, sizeof line, f)) {
        const char *p = line + strspn(line, " \t");
        size_t key = strcspn(p, " \t=:");
        if (key == 1 && strchr("KBRQ", p[0]) && p[0])
            continue;
        size_t l = strlen(line);
        if (len + l + 1 > cap)
            break;
        memcpy(out + len, line, l + 1);
        len += l;
    }
    if (f)
        fclose(f);
    return out;
}

/* Seconds for whole records of @sc through simrun_step() until 0.2 s have passed, per sample. */
static double scene_once(const struct scene *sc)
{
    static uint8_t out[SCENE_MAX_GYROS][FRAME_DLC];
    uint64_t done = 0;
    double t0 = now_s(), el = 0.0;
    while (el < 0.2) {
        struct simrun *run = simrun_create(sc, sc->seed, false, NULL, 0);
        if (!run)
            return NAN;
        while (simrun_step(run, out, NULL) == 0)
            done++;
        simrun_destroy(run);
        el = now_s() - t0;
    }
    return el / (double)done;
}

/* Per sample of all gyros; ratio: per gyro-sample over the bound, run by run. */
static struct paired scene_paired(const struct scene *sc, int runs)
{
    double t[MAX_RUNS], r[MAX_RUNS];
    for (int i = 0; i < runs; i++) {
        double b = gauss_once(2000000);
        t[i] = scene_once(sc);
        r[i] = t[i] / (double)sc->ngyros / b;
    }
    return (struct paired){median(t, runs), median(r, runs)};
}

static int scene_row(const char *label, const char *path, const char *text, int runs)
{
    static struct scene sc;
    char err[SCENE_ERR_MAX];
    int rc = text ? scene_parse(text, path, &sc, err, sizeof err)
                  : scene_load(path, &sc, err, sizeof err);
    if (rc) {
        printf("   %s: %s\n", label, err);
        return rc;
    }
    struct paired p = scene_paired(&sc, runs);
    if (isnan(p.s))
        return -ENOMEM;
    printf("   %-20s %2zu gyros %6.2f Msamples/s per gyro, %6.1f ns per gyro-sample, "
           "this/bound = %4.2fx, %6.0fx real time (%.0f s record in %.4f s)\n",
           label, sc.ngyros, 1e-6 / p.s, 1e9 * p.s / (double)sc.ngyros, p.ratio, sc.tau0_s / p.s,
           sc.duration_s, p.s * (double)sc.samples);
    return 0;
}

static int sim_scenes(const struct config *cf)
{
    static const char *paths[] = {"config/quick.ini", "config/seed-imu.ini"};
    int err = 0;
    printf("\n   whole scenes through simrun_step() (noise + device model + frame encoding,\n"
           "   no bus); 'N only' = the same scene text with its K, B, R, Q lines removed\n\n");
    for (size_t i = 0; i < 2 && !err; i++) {
        char *t = scene_text_n_only(paths[i]);
        char label[64];
        err = scene_row(paths[i] + 7, paths[i], NULL, cf->runs);
        snprintf(label, sizeof label, "%s, N only", paths[i] + 7);
        if (!err)
            err = t ? scene_row(label, paths[i], t, cf->runs) : -ENOMEM;
        free(t);
    }
    return err;
}

static int sim_section(const struct config *cf)
{
    double part[TERM_COUNT] = {0};
    printf("\n== 2. Simulator, samples per second (median of %d runs)\n\n"
           "   bound: gsl_ran_gaussian_ziggurat on mt19937 into a block of %d doubles\n",
           cf->runs, SIMRUN_BLOCK);
    sim_row("raw GSL Gaussian loop", sim_paired(NULL, cf->sim_samples, cf->runs), "");
    if (sim_terms(cf, part) || sim_sums(cf, part) || sim_scenes(cf))
        return 1;
    printf("   (this/bound = ns per (gyro-)sample / ns per raw ziggurat deviate, the median\n"
           "    of the per-run ratios: each run measures the bound (2e6 deviates) just before)\n");
    return 0;
}

/* ---- 3. the deviations (analysis/dev.h) ---- */

/* CPU seconds of the best of @runs dev_counts_many() calls (one kind alone when nk == 1). */
static double dev_time(const enum dev_kind *k, size_t nk, const int16_t *c, size_t n,
                       const uint64_t *m, size_t nm, struct dev_point *out, int runs)
{
    double best = INFINITY;
    for (int r = 0; r < runs; r++) {
        double t = measure_cpu_s();
        if (dev_counts_many(k, nk, c, n, LSB_DPS, TAU0_S, m, nm, out))
            return NAN;
        t = measure_cpu_s() - t;
        best = t < best ? t : best;
    }
    return best;
}

/*
 * 1e7 counts (the size given first), octave m up to dev_m_stop(): the seven O(n)-per-tau
 * kinds together (dev_counts_many(): one shared pass per m) and each alone; Theo1 (exact,
 * O((N - m) m / 2) per m) at m = 2 .. 64 with its cost per inner step. CPU time, the best
 * of R runs (a shared machine inflates wall time, not the work).
 */
static int dev_section(const struct config *cf)
{
    size_t n = (size_t)cf->sizes[0], nm = 0;
    int16_t *c = malloc(n * sizeof *c);
    struct dev_point *out = malloc(7 * MAX_TAUS * sizeof *out);
    uint64_t m[MAX_TAUS];
    if (!c || !out)
        return free(c), free(out), 1;
    fill_counts(c, n);
    for (uint64_t v = 1; v <= n / 4 && nm < MAX_TAUS; v *= 2)
        m[nm++] = v;
    static const enum dev_kind k7[] = {DEV_ADEV, DEV_OADEV, DEV_MDEV,  DEV_TDEV,
                                       DEV_HDEV, DEV_OHDEV, DEV_TOTDEV};
    printf("\n3. deviations of %.0e counts, octave m = 1 .. %" PRIu64 " (%zu taus), CPU s, "
           "best of %d\n",
           (double)n, m[nm - 1], nm, cf->runs);
    double all = dev_time(k7, 7, c, n, m, nm, out, cf->runs);
    printf("   %-28s %8.3f\n", "adev..totdev together", all);
    for (size_t k = 0; k < 7; k++)
        printf("   %-28s %8.3f\n", dev_name(k7[k]),
               dev_time(&k7[k], 1, c, n, m, nm, out, cf->runs));
    for (uint64_t tm = 2; tm <= 64; tm *= 4) {
        enum dev_kind th = DEV_THEO1;
        double t = dev_time(&th, 1, c, n, &tm, 1, out, 1);
        double steps = (double)(n + 1 - tm) * (double)(tm / 2);
        printf("   theo1 m = %-17" PRIu64 " %8.3f  (%.2f ns per inner step)\n", tm, t,
               1e9 * t / steps);
    }
    free(c);
    free(out);
    return isnan(all);
}

/* ---- main ---- */

static void machine(void)
{
    char line[256], model[256] = "unknown";
    FILE *f = fopen("/proc/cpuinfo", "r");
    while (f && fgets(line, sizeof line, f)) {
        if (strncmp(line, "model name", 10) == 0) {
            const char *p = strchr(line, ':');
            snprintf(model, sizeof model, "%s", p ? p + 2 : line);
            model[strcspn(model, "\n")] = '\0';
            break;
        }
    }
    if (f)
        fclose(f);
    double load[3] = {0};
    if (getloadavg(load, 3) < 0)
        load[0] = NAN;
    printf("machine: nproc %ld, CPU %s, load average %.2f (1 min) at start; one thread\n",
           sysconf(_SC_NPROCESSORS_ONLN), model, load[0]);
}

/* 3. All tau (--only all): every m = 1..n/4 of n counts, avarall_counts() against the
 * per-tau kernel avar_counts(); the per-tau time is measured on every ALL_STRIDE-th m and
 * scaled by the clusters of all m over those measured (its cost is linear in clusters),
 * and those m are compared bit for bit. CPU and wall time (the machine may be shared). */
#define ALL_STRIDE 1000

static int all_section(size_t n)
{
    size_t nm = (size_t)avar_default_m_max(n, AVAR_OVERLAPPING), bad = 0;
    int16_t *c = malloc(n * sizeof *c);
    uint64_t *m = malloc(nm * sizeof *m);
    struct avar_point *a = malloc(nm * sizeof *a), b;
    if (!c || !m || !a || nm == 0) {
        free(c), free(m), free(a);
        return 1;
    }
    fill_counts(c, n);
    for (size_t i = 0; i < nm; i++)
        m[i] = i + 1;
    double w0 = now_s(), c0 = measure_cpu_s();
    int err = avarall_counts(c, n, LSB_DPS, TAU0_S, m, nm, a);
    double w1 = now_s(), c1 = measure_cpu_s(), part = 0.0, all = 0.0;
    for (size_t i = 0; !err && i < nm; i++) {
        all += (double)(n - 2 * m[i] + 1);
        if (i % ALL_STRIDE)
            continue;
        part += (double)(n - 2 * m[i] + 1);
        err = avar_counts(c, n, LSB_DPS, TAU0_S, AVAR_OVERLAPPING, &m[i], 1, &b);
        bad += memcmp(&b.avar, &a[i].avar, sizeof b.avar) != 0 || b.clusters != a[i].clusters;
    }
    double w2 = now_s(), c2 = measure_cpu_s(), k = all / part;
    printf("\n3. all tau: n = %.0e counts, %zu taus (m = 1..n/4), overlapping, exact\n", (double)n,
           nm);
    printf("   per-tau avar_counts()  %9.2f s CPU %9.2f s wall (every %dth m measured, x %.0f)\n",
           k * (c2 - c1), k * (w2 - w1), ALL_STRIDE, k);
    printf("   avarall_counts()       %9.2f s CPU %9.2f s wall  (%.0fx faster; %zu of %zu m "
           "compared: %zu differ)\n",
           c1 - c0, w1 - w0, (c2 - c1) * k / (c1 - c0), (nm + ALL_STRIDE - 1) / ALL_STRIDE, nm,
           bad);
    free(c), free(m), free(a);
    return err || bad;
}

static int parse_sizes(const char *s, struct config *cf)
{
    cf->nsizes = 0;
    while (*s && cf->nsizes < MAX_SIZES) {
        char *end;
        double v = strtod(s, &end);
        if (end == s || !(v >= 16 && v <= 1e12) || (*end && *end != ','))
            return -EINVAL;
        cf->sizes[cf->nsizes++] = (uint64_t)v;
        s = *end ? end + 1 : end;
    }
    return cf->nsizes ? 0 : -EINVAL;
}

static int parse_args(int argc, char **argv, struct config *cf)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!v)
            return -EINVAL;
        if (strcmp(a, "--sizes") == 0 && parse_sizes(v, cf) == 0)
            ;
        else if (strcmp(a, "--runs") == 0 && atoi(v) >= 1 && atoi(v) <= MAX_RUNS)
            cf->runs = atoi(v);
        else if (strcmp(a, "--all-n") == 0 && strtod(v, NULL) >= 8)
            cf->all_n = (uint64_t)strtod(v, NULL);
        else if (strcmp(a, "--sim-samples") == 0 && strtod(v, NULL) >= SIMRUN_BLOCK)
            cf->sim_samples = (uint64_t)strtod(v, NULL);
        else if (strcmp(a, "--only") == 0 &&
                 (!strcmp(v, "avar") || !strcmp(v, "sim") || !strcmp(v, "dev") ||
                  !strcmp(v, "all"))) {
            cf->do_avar = !strcmp(v, "avar");
            cf->do_sim = !strcmp(v, "sim");
            cf->do_dev = !strcmp(v, "dev");
            cf->do_all = !strcmp(v, "all");
        } else
            return -EINVAL;
        i++;
    }
    return 0;
}

int main(int argc, char **argv)
{
    struct config cf = {.sizes = {10000000, 100000000},
                        .nsizes = 2,
                        .runs = 5,
                        .sim_samples = 10000000,
                        .do_avar = 1,
                        .do_sim = 1,
                        .do_dev = 1,
                        .do_all = 1,
                        .all_n = 1000000};
    gsl_set_error_handler_off();
    if (parse_args(argc, argv, &cf)) {
        fprintf(stderr,
                "usage: bench_perf [--sizes 1e7,1e8] [--runs R (1..%d)] "
                "[--sim-samples N] [--all-n N] [--only avar|sim|dev|all]\n",
                MAX_RUNS);
        return 2;
    }
    machine();
    int fails = 0;
    if (cf.do_avar) {
        fails += avar_section(&cf);
        fails += avar_split((size_t)cf.sizes[0], cf.runs) != 0;
    }
    if (cf.do_sim)
        fails += sim_section(&cf);
    if (cf.do_dev)
        fails += dev_section(&cf);
    if (cf.do_all)
        fails += all_section((size_t)cf.all_n);
    return fails ? 1 : 0;
}

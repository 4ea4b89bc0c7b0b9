/*
 * check_select.c - the false-inclusion rate of `--fit auto` (analysis/select.h) per absent
 * candidate term, over many seeded records of several scenes: each record is simulated as
 * gyro-sim makes it (noise.h generators, rounded to counts by adis_quantize at +-320 deg/s,
 * one gyro, no filter) and characterized as gyro-analyze does without a scene
 * (analyze_gyro(), candidates N, K, B, R, Q, --fit auto, octave grid). A plain C program
 * (release flags): `make check-select`.
 *
 *   build/rel/check_select [RUNS [BOOTSTRAP]]   RUNS seeds per scene (default 200),
 *                                               BOOTSTRAP replicas (default 50)
 *
 * Prints per scene the terms present, and per tested candidate (K, B, R, Q; N is forced
 * into every counts record: "N forced", not counted) how often it was selected (absent
 * terms: the false-inclusion rate, with its Clopper-Pearson-free Wilson 95 % range), and
 * for each present term it dropped how often its upper bound held the injected value.
 * Exit 1 when an absent term's rate exceeds CHECK_MAX_FALSE (5 %) by more than chance
 * (its Wilson lower bound above 5 %), 0 otherwise.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <stdbool.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "analysis/analyze.h"
#include "sim/adis.h"
#include "sim/noise.h"

#define LSB             0.07326
#define CHECK_MAX_FALSE 0.05

struct scene_case {
    const char *name;
    double rate_hz, dur_s;
    double coef[TERM_COUNT]; /* 0: absent */
};

static const struct scene_case cases[] = {
    {"N+K 33 min (quick X)", 256, 1980, {[TERM_N] = 0.05, [TERM_K] = 0.1}},
    {"N+K 2 min (quick X)", 256, 120, {[TERM_N] = 0.05, [TERM_K] = 0.1}},
    {"N+K small K 33 min", 256, 1980, {[TERM_N] = 0.05, [TERM_K] = 0.003}},
    {"N 33 min", 256, 1980, {[TERM_N] = 0.05}},
    {"N 2 min", 256, 120, {[TERM_N] = 0.05}},
    {"N large 2 min", 256, 120, {[TERM_N] = 2.0}},
    {"N sub-LSB 2 min", 256, 120, {[TERM_N] = 0.001}},
    {"N+B 33 min", 256, 1980, {[TERM_N] = 0.05, [TERM_B] = 0.01}},
    {"K 2 min", 256, 120, {[TERM_K] = 0.1}},
    {"B+R 33 min", 50, 1980, {[TERM_B] = 0.05, [TERM_R] = 0.001}},
    {"seed-imu X 25 min",
     50,
     1500,
     {[TERM_N] = 0.0515946,
      [TERM_K] = 0.00342929,
      [TERM_B] = 0.0144014,
      [TERM_R] = 0.000115585,
      [TERM_Q] = 0.00604152}},
};

static int simulate(const struct scene_case *c, unsigned seed, int16_t *cnt, size_t n)
{
    struct noise_params np = {.tau0_s = 1.0 / c->rate_hz, .record_samples = n};
    double *r = malloc(n * sizeof *r);
    int over;
    for (int t = 0; t < TERM_COUNT; t++)
        if (c->coef[t] > 0.0) {
            np.terms |= TERM_BIT(t);
            np.coef[t] = c->coef[t];
        }
    struct noise *g = r ? noise_create(&np, seed, 0) : NULL;
    if (!g) {
        free(r);
        return -ENOMEM;
    }
    noise_fill(g, r, n);
    for (size_t i = 0; i < n; i++)
        cnt[i] = (int16_t)adis_quantize(r[i], LSB, ADIS_SAT_MAX, &over);
    noise_destroy(g);
    free(r);
    return 0;
}

static void wilson(unsigned x, unsigned n, double *lo, double *hi)
{
    double z = 1.959964, p = (double)x / n, d = 1 + z * z / n;
    double c = (p + z * z / (2 * n)) / d, h = z * sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / d;
    *lo = c - h;
    *hi = c + h;
}

/* The terms --fit auto SELECTED: not the device floor (N_q, B_q), nor the N it forces into
 * every counts record (autofit.h: the rounding's white noise, never tested). Counting the
 * forced N made "N- 100 %" a false inclusion of every scene without N (K 2 min, B+R). */
static unsigned selected_terms(const struct analyze_result *res)
{
    return res->mask & ~res->floor_mask & ~TERM_BIT(TERM_N);
}

/* A present term --fit auto dropped: does its upper bound (analyze_result.drop_bound) hold
 * the injected value? (An absent term's bound holds its 0 trivially.) */
static void bound_held(const struct scene_case *c, const struct analyze_result *res,
                       unsigned *dropped, unsigned *held)
{
    for (int t = 0; t < TERM_COUNT; t++) {
        if (!(c->coef[t] > 0.0) || !(res->dropped_mask & TERM_BIT(t)))
            continue;
        dropped[t]++;
        held[t] += res->drop_bound[t] >= c->coef[t];
    }
}

static int run_case(const struct scene_case *c, unsigned runs, unsigned reps, unsigned *bad)
{
    size_t n = (size_t)(c->rate_hz * c->dur_s);
    int16_t *cnt = malloc(n * sizeof *cnt);
    struct analyze_result *res = malloc(sizeof *res);
    unsigned kept[TERM_COUNT] = {0}, ok = 0, dropped[TERM_COUNT] = {0}, held[TERM_COUNT] = {0};
    if (!cnt || !res)
        return -ENOMEM;
    for (unsigned s = 1; s <= runs; s++) {
        struct analyze_options o = {.mask = TERM_IEEE,
                                    .fit = ANALYZE_FIT_AUTO,
                                    .grid = AVAR_GRID_OCTAVE,
                                    .confidence = 0.95,
                                    .bootstrap = reps,
                                    .seed = 1000u + s,
                                    .sat_counts = ADIS_SAT_MAX};
        if (simulate(c, s, cnt, n) || analyze_gyro(cnt, n, LSB, 1.0 / c->rate_hz, &o, NULL, res))
            continue;
        ok++;
        for (int t = 0; t < TERM_COUNT; t++)
            kept[t] += (selected_terms(res) & TERM_BIT(t)) != 0;
        bound_held(c, res, dropped, held);
    }
    printf("%-22s runs %3u |", c->name, ok);
    for (int t = 0; t < TERM_COUNT; t++) {
        if (!(TERM_IEEE & TERM_BIT(t)))
            continue;
        if (t == TERM_N) { /* forced, never selected */
            printf(" N%c forced", c->coef[t] > 0.0 ? '+' : '-');
            continue;
        }
        double lo, hi;
        wilson(kept[t], ok, &lo, &hi);
        bool absent = !(c->coef[t] > 0.0);
        printf(" %s%c %5.1f%%", term_name((enum term)t), absent ? '-' : '+', 100.0 * kept[t] / ok);
        if (absent && lo > CHECK_MAX_FALSE)
            (*bad)++;
    }
    for (int t = 0; t < TERM_COUNT; t++)
        if (dropped[t])
            printf(" | %s+ dropped %u, bound >= truth %u", term_name((enum term)t), dropped[t],
                   held[t]);
    printf("\n");
    fflush(stdout);
    free(res);
    free(cnt);
    return 0;
}

int main(int argc, char **argv)
{
    unsigned runs = argc > 1 ? (unsigned)atoi(argv[1]) : 200;
    unsigned reps = argc > 2 ? (unsigned)atoi(argv[2]) : 50;
    unsigned bad = 0;
    const char *only = getenv("CHECK_SELECT_ONLY");
    gsl_set_error_handler_off();
    printf(
        "--fit auto on simulated records: %% of %u seeds keeping each term (+ present, - absent)\n",
        runs);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        if (!only || strstr(cases[i].name, only))
            run_case(&cases[i], runs, reps, &bad);
    printf("check-select: %u absent terms above %.0f %% false inclusion\n", bad,
           100 * CHECK_MAX_FALSE);
    return bad ? 1 : 0;
}

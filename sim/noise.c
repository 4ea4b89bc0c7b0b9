/*
 * noise.c - per-gyro sensor-error rate generator (see noise.h for the exact definition of
 * every term).
 *
 * Each term in the mask owns one gsl_rng (mt19937) seeded by noise_seed(); absent terms
 * own nothing and cost nothing. noise_fill() first writes the constant bias (or 0) into
 * the caller's buffer, then adds the terms in the fixed order N, K, B, R, Q, G, V, each term
 * advancing only its own generator and state. The sum for one sample is therefore always
 * formed in the same order from the same draws, whatever the split of the run into calls:
 * the output is bit-identical for 1 x n or many odd-sized calls. B is either the GM sum
 * (add_gauss_markov) or Kasdin's flicker generator (flicker.c, add_kasdin), by b_generator.
 *
 * References: IEEE Std 952-1997 Annex C (noise terms); Zhang, "Allan variance of
 * Gauss-Markov processes" (2008) for the AR(1) Allan variance; Vigna, splitmix64.
 */
#include "sim/noise.h"

#include "sim/flicker.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

/* One first-order Gauss-Markov process of the B sum: x_k = phi x_{k-1} + drive g_k. */
struct gm_proc {
    double phi;   /* exp(-tau0 / T_j) */
    double drive; /* innovation sd, sigma sqrt(1 - phi^2) */
    double x;     /* last value (stationary from the start) */
};

struct noise {
    gsl_rng *rng[TERM_COUNT]; /* NULL for terms not in the mask */
    unsigned terms;
    double base;     /* bias, or 0 */
    uint64_t k;      /* global index of the next sample */
    double n_sigma;  /* N: per-sample sd N / sqrt(tau0) */
    double k_step;   /* K: random-walk step sd K sqrt(tau0) */
    double k_state;  /* K: b_{k-1}; 0 before the first sample */
    size_t gm_count; /* B (GM sum): J + 1 processes */
    struct gm_proc *gm;
    struct flicker *fl; /* B (Kasdin): the flicker generator, on rng[TERM_B] */
    double *fl_buf;     /* B (Kasdin): FL_CHUNK samples, added to the output */
    double r_step;      /* R: R tau0, rate increment per sample */
    double q_step;      /* Q: angle step q = sqrt(12) Q */
    double q_prev;      /* Q: e_{k-1} (e_{-1} drawn at creation) */
    double tau0;
    bool b_kasdin;       /* B from fl (NOISE_B_KASDIN), else from gm */
    struct gm_proc g_ar; /* G: the AR(1), stationary from the start */
    double v_amp;        /* V: peak amplitude A */
    double v_cycles;     /* V: f tau0, cycles per sample */
    double v_phase;      /* V: theta, rad */
};

#define FL_CHUNK 4096 /* B (Kasdin): samples per flicker_fill() into fl_buf */

/* splitmix64 output function of one state value (Vigna). */
static uint64_t splitmix64(uint64_t x)
{
    uint64_t z = x + 0x9E3779B97F4A7C15u;

    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

uint64_t noise_seed(uint64_t run_seed, unsigned gyro_index, enum term t)
{
    uint64_t h = splitmix64(run_seed);

    h = splitmix64(h ^ (uint64_t)gyro_index);
    return splitmix64(h ^ (uint64_t)(unsigned)t);
}

/* J: the smallest j >= 0 with 10^j >= n (so T_J = tau0 10^J covers the record). */
static size_t gm_decades(uint64_t n)
{
    size_t j = 0;
    uint64_t p = 1;

    while (p < n) {
        j++;
        if (p > UINT64_MAX / 10u)
            break; /* 10^j exceeds every uint64_t */
        p *= 10u;
    }
    return j;
}

static bool coef_ok(double c)
{
    return isfinite(c) && c > 0.0;
}

/* Parameter check of noise_create(); true when valid. */
static bool params_ok(const struct noise_params *p)
{
    if (!p || !isfinite(p->tau0_s) || !(p->tau0_s > 0.0) || (p->terms & ~TERM_ALL))
        return false;
    for (unsigned t = 0; t < TERM_COUNT; t++)
        if ((p->terms & TERM_BIT(t)) && !coef_ok(p->coef[t]))
            return false;
    if ((p->terms & TERM_BIT(TERM_B)) && p->record_samples == 0)
        return false;
    if ((p->terms & TERM_BIT(TERM_G)) && !coef_ok(p->shape.gm_tc_s))
        return false;
    if ((p->terms & TERM_BIT(TERM_V)) &&
        (!coef_ok(p->shape.vib_hz) || !isfinite(p->shape.vib_hz * p->tau0_s)))
        return false;
    if (p->b_generator != NOISE_B_GM && p->b_generator != NOISE_B_KASDIN)
        return false;
    return !p->has_bias || isfinite(p->bias_dps);
}

/* B (Kasdin): the flicker generator of driving sd B (flicker.c: AVAR asymptote (0.664 B)^2). */
static int kasdin_init(struct noise *g, const struct noise_params *p)
{
    g->fl = flicker_create(p->coef[TERM_B], p->record_samples, g->rng[TERM_B]);
    g->fl_buf = malloc(FL_CHUNK * sizeof *g->fl_buf);
    return g->fl && g->fl_buf ? 0 : -ENOMEM;
}

/* B: allocate the J + 1 processes and draw each start value from N(0, sigma^2). */
static int gm_init(struct noise *g, const struct noise_params *p)
{
    double sigma = p->coef[TERM_B] * sqrt(log(10.0) / M_PI);

    g->gm_count = gm_decades(p->record_samples) + 1;
    g->gm = calloc(g->gm_count, sizeof *g->gm);
    if (!g->gm)
        return -ENOMEM;
    for (size_t j = 0; j < g->gm_count; j++) {
        double h = pow(10.0, -(double)j); /* tau0 / T_j */

        g->gm[j].phi = exp(-h);
        g->gm[j].drive = sigma * sqrt(-expm1(-2.0 * h));
        g->gm[j].x = gsl_ran_gaussian_ziggurat(g->rng[TERM_B], sigma);
    }
    return 0;
}

/* G: phi, drive and the stationary start x_{-1} ~ N(0, G^2); V: the phase. */
static void shaped_init(struct noise *g, const struct noise_params *p)
{
    if (g->terms & TERM_BIT(TERM_G)) {
        double h = p->tau0_s / p->shape.gm_tc_s, sd = p->coef[TERM_G];

        g->g_ar.phi = exp(-h);
        g->g_ar.drive = sd * sqrt(-expm1(-2.0 * h));
        g->g_ar.x = gsl_ran_gaussian_ziggurat(g->rng[TERM_G], sd);
    }
    if (g->terms & TERM_BIT(TERM_V)) {
        g->v_amp = p->coef[TERM_V];
        g->v_cycles = p->shape.vib_hz * p->tau0_s;
        g->v_phase = 2.0 * M_PI * gsl_rng_uniform(g->rng[TERM_V]);
    }
}

/* The per-sample scale of term @t (0 for a term not in the mask; B: the coefficient). */
static double term_scale(const struct noise_params *p, enum term t)
{
    double c, t0 = p->tau0_s;

    if (!(p->terms & TERM_BIT(t)))
        return 0.0;
    c = p->coef[t];
    switch (t) {
    case TERM_N:
        return c / sqrt(t0);
    case TERM_K:
        return c * sqrt(t0);
    case TERM_R:
        return c * t0;
    case TERM_Q:
        return sqrt(12.0) * c;
    default:
        return c;
    }
}

/* Per-term scales; false when one overflows (a coefficient too large for tau0). */
static bool scales_init(struct noise *g, const struct noise_params *p)
{
    g->tau0 = p->tau0_s;
    g->base = p->has_bias ? p->bias_dps : 0.0;
    g->n_sigma = term_scale(p, TERM_N);
    g->k_step = term_scale(p, TERM_K);
    g->r_step = term_scale(p, TERM_R);
    g->q_step = term_scale(p, TERM_Q);
    return isfinite(g->n_sigma) && isfinite(g->k_step) && isfinite(g->r_step) &&
           isfinite(g->q_step / g->tau0);
}

/* One mt19937 per term in the mask, then the start values drawn at creation (e_{-1}, x_j). */
static int rngs_init(struct noise *g, const struct noise_params *p, uint64_t run_seed,
                     unsigned gyro_index)
{
    for (unsigned t = 0; t < TERM_COUNT; t++) {
        if (!(g->terms & TERM_BIT(t)))
            continue;
        g->rng[t] = gsl_rng_alloc(gsl_rng_mt19937);
        if (!g->rng[t])
            return -ENOMEM;
        gsl_rng_set(g->rng[t], (unsigned long)noise_seed(run_seed, gyro_index, (enum term)t));
    }
    if (g->terms & TERM_BIT(TERM_Q))
        g->q_prev = g->q_step * (gsl_rng_uniform(g->rng[TERM_Q]) - 0.5);
    shaped_init(g, p);
    if (g->terms & TERM_BIT(TERM_B))
        return p->b_generator == NOISE_B_KASDIN ? kasdin_init(g, p) : gm_init(g, p);
    return 0;
}

struct noise *noise_create(const struct noise_params *p, uint64_t run_seed, unsigned gyro_index)
{
    struct noise *g;

    if (!params_ok(p)) {
        errno = EINVAL;
        return NULL;
    }
    g = calloc(1, sizeof *g);
    if (!g) {
        errno = ENOMEM;
        return NULL;
    }
    g->terms = p->terms;
    g->b_kasdin = p->b_generator == NOISE_B_KASDIN;
    if (!scales_init(g, p)) {
        noise_destroy(g);
        errno = EINVAL;
        return NULL;
    }
    if (rngs_init(g, p, run_seed, gyro_index) != 0) {
        noise_destroy(g);
        errno = ENOMEM;
        return NULL;
    }
    return g;
}

void noise_destroy(struct noise *g)
{
    if (!g)
        return;
    for (unsigned t = 0; t < TERM_COUNT; t++)
        gsl_rng_free(g->rng[t]);
    free(g->gm);
    flicker_destroy(g->fl);
    free(g->fl_buf);
    free(g);
}

/* N: white rate noise, sd N / sqrt(tau0) per sample. */
static void add_white(struct noise *g, double *out, size_t n)
{
    gsl_rng *r = g->rng[TERM_N];

    for (size_t i = 0; i < n; i++)
        out[i] += gsl_ran_gaussian_ziggurat(r, g->n_sigma);
}

/* K: b_k = b_{k-1} + K sqrt(tau0) g_k with b_{-1} = 0. */
static void add_random_walk(struct noise *g, double *out, size_t n)
{
    gsl_rng *r = g->rng[TERM_K];

    for (size_t i = 0; i < n; i++) {
        g->k_state += gsl_ran_gaussian_ziggurat(r, g->k_step);
        out[i] += g->k_state;
    }
}

/* B: the sum of the J + 1 AR(1) processes, each advanced once per sample, j = 0..J. */
static void add_gauss_markov(struct noise *g, double *out, size_t n)
{
    gsl_rng *r = g->rng[TERM_B];

    for (size_t i = 0; i < n; i++) {
        double s = 0.0;

        for (size_t j = 0; j < g->gm_count; j++) {
            struct gm_proc *q = &g->gm[j];

            q->x = q->phi * q->x + gsl_ran_gaussian_ziggurat(r, q->drive);
            s += q->x;
        }
        out[i] += s;
    }
}

/* B (Kasdin): the flicker samples, in chunks of FL_CHUNK (flicker_fill is split invariant). */
static void add_kasdin(struct noise *g, double *out, size_t n)
{
    while (n > 0) {
        size_t k = n < FL_CHUNK ? n : FL_CHUNK;

        flicker_fill(g->fl, g->fl_buf, k);
        for (size_t i = 0; i < k; i++)
            out[i] += g->fl_buf[i];
        out += k;
        n -= k;
    }
}

/* R: R tau0 k, k the global sample index. */
static void add_ramp(const struct noise *g, double *out, size_t n)
{
    for (size_t i = 0; i < n; i++)
        out[i] += g->r_step * (double)(g->k + i);
}

/* Q: e_k uniform on [-q/2, q/2), rate (e_k - e_{k-1}) / tau0. */
static void add_quantization(struct noise *g, double *out, size_t n)
{
    gsl_rng *r = g->rng[TERM_Q];

    for (size_t i = 0; i < n; i++) {
        double e = g->q_step * (gsl_rng_uniform(r) - 0.5);

        out[i] += (e - g->q_prev) / g->tau0;
        g->q_prev = e;
    }
}

/* G: x_k = phi x_{k-1} + G sqrt(1 - phi^2) g_k. */
static void add_gauss_markov_bias(struct noise *g, double *out, size_t n)
{
    gsl_rng *r = g->rng[TERM_G];
    struct gm_proc *q = &g->g_ar;

    for (size_t i = 0; i < n; i++) {
        q->x = q->phi * q->x + gsl_ran_gaussian_ziggurat(r, q->drive);
        out[i] += q->x;
    }
}

/* V: A sin(2 pi frac(f tau0 k) + theta), k the global sample index. */
static void add_vibration(const struct noise *g, double *out, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        double cyc = g->v_cycles * (double)(g->k + i);

        out[i] += g->v_amp * sin(2.0 * M_PI * (cyc - floor(cyc)) + g->v_phase);
    }
}

/* Term @t's next @n samples added into @out. */
static void add_term(struct noise *g, enum term t, double *out, size_t n)
{
    switch (t) {
    case TERM_N:
        add_white(g, out, n);
        break;
    case TERM_K:
        add_random_walk(g, out, n);
        break;
    case TERM_B:
        if (g->b_kasdin)
            add_kasdin(g, out, n);
        else
            add_gauss_markov(g, out, n);
        break;
    case TERM_R:
        add_ramp(g, out, n);
        break;
    case TERM_Q:
        add_quantization(g, out, n);
        break;
    case TERM_G:
        add_gauss_markov_bias(g, out, n);
        break;
    case TERM_V:
        add_vibration(g, out, n);
        break;
    default:
        break;
    }
}

void noise_fill_parts(struct noise *g, double *out, double *const parts[TERM_COUNT], size_t n)
{
    if (!g || !out || n == 0)
        return;
    for (size_t i = 0; i < n; i++)
        out[i] = g->base;
    for (int t = 0; t < TERM_COUNT; t++) {
        double *part = parts ? parts[t] : NULL;
        if (!(g->terms & TERM_BIT(t))) {
            if (part)
                memset(part, 0, n * sizeof *part);
            continue;
        }
        if (!part) {
            add_term(g, (enum term)t, out, n);
            continue;
        }
        memset(part, 0, n * sizeof *part);
        add_term(g, (enum term)t, part, n);
        for (size_t i = 0; i < n; i++)
            out[i] += part[i];
    }
    g->k += n;
}

void noise_fill(struct noise *g, double *out, size_t n)
{
    noise_fill_parts(g, out, NULL, n);
}

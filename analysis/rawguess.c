/*
 * rawguess.c - binary32 samples read as f64 or s16, from their exponent bytes (rawguess.h).
 */
#include "analysis/rawguess.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#define BAND_LO 0x6Bu /* 2^-20: exponent bytes of 1e-6 <= |x| < 2^20 */
#define BAND_HI 0x92u

static bool in_band(unsigned e)
{
    return e >= BAND_LO && e <= BAND_HI;
}

static uint32_t le32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* @w into @set (of *@n, at most RAWGUESS_DISTINCT) unless it is there or the set is full. */
static void add_distinct(uint32_t *set, unsigned *n, uint32_t w)
{
    for (unsigned k = 0; k < *n; k++)
        if (set[k] == w)
            return;
    if (*n < RAWGUESS_DISTINCT)
        set[(*n)++] = w;
}

void rawguess_feed_f64(struct rawguess *g, const unsigned char *p)
{
    uint32_t lo = le32(p), hi = le32(p + 4);
    unsigned elo = (lo >> 23) & 0xFFu, ehi = (hi >> 23) & 0xFFu;
    bool close = (lo >> 31) == (hi >> 31) && (elo > ehi ? elo - ehi : ehi - elo) <= 1;

    if (in_band(elo)) {
        g->lo_band++;
        g->lo_close += close;
        if (close)
            add_distinct(g->seen_close, &g->nclose, lo);
    }
    add_distinct(g->seen, &g->nseen, lo);
    g->n++;
}

void rawguess_feed_s16(struct rawguess *g, const unsigned char *p)
{
    unsigned u = (unsigned)p[0] | (unsigned)p[1] << 8, h[2] = {g->even, u};

    if (!(g->n++ & 1u)) { /* an even half: judged with its odd one */
        g->even = (uint16_t)u;
        return;
    }
    if (h[0] == 0 && h[1] == 0) /* 0.0 as f32, or two zero counts: says nothing */
        return;
    g->pairs++;
    g->lo_band += in_band((h[0] >> 7) & 0xFFu);
    g->hi_band += in_band((h[1] >> 7) & 0xFFu);
    for (int k = 0; k < 2; k++) {
        double c = (double)h[k] - (h[k] >= 0x8000u ? 65536.0 : 0.0);
        g->sum[k] += c;
        g->sumsq[k] += c * c;
    }
}

static double pct(uint64_t k, uint64_t n)
{
    return 100.0 * (double)k / (double)n;
}

/* s16: whether the even and odd halves' means are further apart than their spread says. */
static bool halves_apart(const struct rawguess *g, uint64_t pairs)
{
    double m[2], v = 0.0;

    for (int k = 0; k < 2; k++) {
        m[k] = g->sum[k] / (double)pairs;
        v += fmax(g->sumsq[k] / (double)pairs - m[k] * m[k], 0.0) / 2.0;
    }
    return fabs(m[1] - m[0]) > 8.0 * sqrt(v) + 1.0;
}

static int judge_s16(const struct rawguess *g, char *buf, size_t n)
{
    uint64_t pairs = g->pairs;

    if (pairs < RAWGUESS_MIN || 10 * g->hi_band < 9 * pairs)
        return 0;
    if (2 * g->lo_band > pairs && !halves_apart(g, pairs))
        return 0;
    snprintf(buf, n,
             "looks like f32, not s16 (--format f32?): %.1f %% of the %llu non-zero sample pairs "
             "have an "
             "odd half that reads as the sign and exponent of a float between 1e-6 and 1e6, "
             "and their even halves do not (%.1f %%)",
             pct(g->hi_band, pairs), (unsigned long long)pairs, pct(g->lo_band, pairs));
    return 2;
}

static int judge_f64(const struct rawguess *g, char *buf, size_t n)
{
    bool sure = 10 * g->lo_close >= 9 * g->n && g->nclose >= RAWGUESS_CLOSE_DISTINCT;

    if (g->n < RAWGUESS_MIN || 10 * g->lo_band < 9 * g->n ||
        (!sure && g->nseen < RAWGUESS_DISTINCT))
        return 0;
    snprintf(buf, n,
             "looks like f32, not f64 (--format f32?): %.1f %% of the %llu samples have a low "
             "word that reads as a float between 1e-6 and 1e6%s",
             pct(g->lo_band, g->n), (unsigned long long)g->n,
             sure ? ", of the size of its high word (two consecutive f32 samples)" : "");
    return sure ? 2 : 1;
}

int rawguess_judge(const struct rawguess *g, const char *given, char *buf, size_t n)
{
    if (n)
        buf[0] = '\0';
    if (strcmp(given, "s16") == 0)
        return judge_s16(g, buf, n);
    if (strcmp(given, "f64") == 0)
        return judge_f64(g, buf, n);
    return 0;
}

/*
 * taugrid.c - the tau grid of an analysis and its note (taugrid.h).
 */
#include "analysis/taugrid.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* An explicit tau list as cluster sizes into @m (@nt entries): rounded, within [1, m_max],
 * sorted, unique. */
static size_t explicit_grid(const double *taus, size_t nt, double tau0, uint64_t m_max, uint64_t *m,
                            struct taugrid_note *note)
{
    size_t k = 0;
    for (size_t i = 0; i < nt; i++) {
        double v = nearbyint(taus[i] / tau0), move = fabs(v * tau0 - taus[i]) / taus[i];
        if (v < 1.0) {
            note->below++;
            continue;
        }
        if (v > (double)m_max) {
            note->beyond++;
            continue;
        }
        m[k++] = (uint64_t)v;
        if (move > 1e-9) {
            note->rounded++;
            note->max_move = fmax(note->max_move, move);
        }
    }
    qsort(m, k, sizeof *m, cmp_u64);
    size_t u = 0;
    for (size_t i = 0; i < k; i++)
        if (u == 0 || m[i] != m[u - 1])
            m[u++] = m[i];
    note->merged = k - u;
    return u;
}

/* Grid point @j of @g (NULL: every m, g[j] = j + 1). */
static uint64_t at(const uint64_t *g, size_t j)
{
    return g ? g[j] : (uint64_t)j + 1;
}

/* The first index from @from whose point is at least @want (n - 1 if none). */
static size_t first_at_least(const uint64_t *g, size_t n, size_t from, double want)
{
    if (!g) {
        double j = ceil(want) - 1.0;
        return j <= (double)from ? from : j >= (double)(n - 1) ? n - 1 : (size_t)j;
    }
    while (from + 1 < n && (double)g[from] < want)
        from++;
    return from;
}

/* @cap of the @n > @cap increasing points @g, spread evenly in log m with the first and
 * last kept: each next point is the one nearest an even log step over what is left. */
static size_t thin(const uint64_t *g, size_t n, uint64_t *m, size_t cap)
{
    double hi = log((double)at(g, n - 1));
    size_t k = 0, j = 0;
    m[k++] = at(g, 0);
    while (k < cap) {
        size_t left = cap - k; /* slots left, the last one included */
        double lo = log((double)m[k - 1]), want = exp(lo + (hi - lo) / (double)left);
        size_t c = first_at_least(g, n, j + 1, want);
        if (c > j + 1 && want / (double)at(g, c - 1) < (double)at(g, c) / want)
            c--;
        if (c > n - left)
            c = n - left; /* enough points left for the slots left */
        j = left == 1 ? n - 1 : c;
        m[k++] = at(g, j);
    }
    return k;
}

/* A named grid; more than @cap points are thinned. */
static size_t named_grid(enum avar_grid_kind kind, unsigned per_decade, uint64_t m_max, uint64_t *m,
                         size_t cap, struct taugrid_note *note)
{
    size_t n = avar_grid(kind, per_decade, m_max, m, cap);
    note->asked = n;
    if (n <= cap || cap < 2)
        return n < cap ? n : cap;
    uint64_t *g = NULL;
    if (kind != AVAR_GRID_ALL) {
        g = malloc(n * sizeof *g);
        if (!g)
            return 0;
        avar_grid(kind, per_decade, m_max, g, n);
    }
    size_t k = thin(g, n, m, cap);
    free(g);
    note->thinned = n - k;
    return k;
}

/* An explicit list: all of it, thinned to @cap when longer (the first and last kept). */
static size_t list_grid(const double *taus, size_t ntaus, double tau0, uint64_t m_max, uint64_t *m,
                        size_t cap, struct taugrid_note *note)
{
    uint64_t *g = malloc(ntaus * sizeof *g);
    if (!g)
        return 0;
    size_t n = explicit_grid(taus, ntaus, tau0, m_max, g, note);
    size_t k = n <= cap || cap < 2 ? (n < cap ? n : cap) : thin(g, n, m, cap);
    if (n <= cap || cap < 2)
        memcpy(m, g, k * sizeof *m);
    note->thinned = n - k;
    free(g);
    return k;
}

size_t taugrid_build(enum avar_grid_kind kind, unsigned per_decade, const double *taus,
                     size_t ntaus, double tau0, uint64_t m_max, uint64_t *m, size_t cap,
                     struct taugrid_note *note)
{
    struct taugrid_note scratch;
    if (!note)
        note = &scratch;
    *note = (struct taugrid_note){.asked = ntaus, .stop_tau_s = (double)m_max * tau0};
    size_t k = ntaus ? list_grid(taus, ntaus, tau0, m_max, m, cap, note)
                     : named_grid(kind, per_decade, m_max, m, cap, note);
    note->used = k;
    note->first_tau_s = k ? (double)m[0] * tau0 : 0.0;
    note->last_tau_s = k ? (double)m[k - 1] * tau0 : 0.0;
    return k;
}

int taugrid_full(enum avar_grid_kind kind, unsigned per_decade, const double *taus, size_t ntaus,
                 double tau0, uint64_t m_max, uint64_t **m, size_t *nm, struct taugrid_note *note)
{
    struct taugrid_note scratch;
    size_t n = ntaus ? ntaus : avar_grid(kind, per_decade, m_max, NULL, 0);

    if (!note)
        note = &scratch;
    *m = NULL;
    *nm = 0;
    *note = (struct taugrid_note){.asked = n, .stop_tau_s = (double)m_max * tau0};
    if (n == 0)
        return 0;
    uint64_t *g = malloc(n * sizeof *g);
    if (!g)
        return -ENOMEM;
    n = ntaus ? explicit_grid(taus, ntaus, tau0, m_max, g, note)
              : avar_grid(kind, per_decade, m_max, g, n);
    note->used = n;
    note->first_tau_s = n ? (double)g[0] * tau0 : 0.0;
    note->last_tau_s = n ? (double)g[n - 1] * tau0 : 0.0;
    *m = g;
    *nm = n;
    return 0;
}

/* ", " between the parts of the note. */
static size_t put(char *buf, size_t size, size_t o, const char *text)
{
    int w = snprintf(buf + o, o < size ? size - o : 0, "%s%s", o ? ", " : "", text);
    return w > 0 ? o + (size_t)w : o;
}

const char *taugrid_note_text(const struct taugrid_note *note, double tau0, char *buf, size_t size)
{
    char part[160];
    size_t o = 0;

    buf[0] = '\0';
    if (note->thinned) {
        snprintf(part, sizeof part,
                 "%zu tau points asked, %zu analyzed (the most an analysis holds), spread "
                 "evenly in log tau over %.4g .. %.4g s",
                 note->asked - note->below - note->beyond - note->merged, note->used,
                 note->first_tau_s, note->last_tau_s);
        o = put(buf, size, o, part);
    }
    if (note->below) {
        snprintf(part, sizeof part, "%zu below tau0/2 = %.4g s dropped", note->below, tau0 / 2);
        o = put(buf, size, o, part);
    }
    if (note->beyond) {
        snprintf(part, sizeof part, "%zu beyond the stop tau %.4g s dropped", note->beyond,
                 note->stop_tau_s);
        o = put(buf, size, o, part);
    }
    if (note->rounded) {
        snprintf(part, sizeof part, "%zu rounded to a multiple of tau0 (by up to %.3g %%)",
                 note->rounded, 100.0 * note->max_move);
        o = put(buf, size, o, part);
    }
    if (note->merged) {
        snprintf(part, sizeof part, "%zu merged with another on the same m", note->merged);
        o = put(buf, size, o, part);
    }
    (void)o;
    return buf;
}

/*
 * progress.c - the live capture's progress line (progress.h).
 */
#include "analysis/progress.h"

#include <errno.h>
#include <math.h>
#include <string.h>

/* m:ss or h:mm:ss; "?" for a negative or non-finite time. */
static void clock_text(double s, char *out, size_t size)
{
    if (!(s >= 0.0) || !isfinite(s) || s > 1e9) {
        snprintf(out, size, "?");
        return;
    }
    unsigned long t = (unsigned long)(s + 0.5);
    if (t >= 3600)
        snprintf(out, size, "%lu:%02lu:%02lu", t / 3600, t / 60 % 60, t % 60);
    else
        snprintf(out, size, "%lu:%02lu", t / 60, t % 60);
}

/* The slowest gyro's remaining time at its rate so far, s; -1 when unknown. */
static double remaining_s(const struct progress_view *v)
{
    double worst = 0.0;
    if (!v->expected || !v->ngyros || !(v->elapsed_s > 0.0))
        return -1.0;
    for (size_t i = 0; i < v->ngyros; i++) {
        if (!v->samples[i])
            return -1.0;
        if (v->samples[i] >= v->expected)
            continue;
        double rate = (double)v->samples[i] / v->elapsed_s;
        double r = (double)(v->expected - v->samples[i]) / rate;
        worst = r > worst ? r : worst;
    }
    return worst;
}

#define PUT(...)                                                                                   \
    do {                                                                                           \
        int k_ = snprintf(buf + used, size - used, __VA_ARGS__);                                   \
        if (k_ < 0 || (size_t)k_ >= size - used)                                                   \
            return -ENOSPC;                                                                        \
        used += (size_t)k_;                                                                        \
    } while (0)

int progress_format(const struct progress_view *v, char *buf, size_t size)
{
    char el[32], rem[32];
    size_t used = 0;

    if (!v || !buf || !size || (v->ngyros && (!v->names || !v->samples)))
        return -EINVAL;
    PUT("\rframes %llu | samples", (unsigned long long)v->frames);
    for (size_t i = 0; i < v->ngyros; i++)
        PUT(" %s %llu", v->names[i], (unsigned long long)v->samples[i]);
    if (v->expected)
        PUT(" of %llu", (unsigned long long)v->expected);
    clock_text(v->elapsed_s, el, sizeof el);
    clock_text(remaining_s(v), rem, sizeof rem);
    PUT(" | lost %llu | %.0f frames/s | elapsed %s | remaining %s", (unsigned long long)v->lost,
        v->frame_rate >= 0.0 && isfinite(v->frame_rate) ? v->frame_rate : 0.0, el, rem);
    return (int)used;
}

void progress_init(struct progress *p, FILE *f, const char *const *names, uint64_t expected,
                   int64_t now_ms)
{
    *p = (struct progress){
        .f = f, .names = names, .expected = expected, .start_ms = now_ms, .last_ms = -1};
}

int progress_update(struct progress *p, const struct stream *st, const struct capture_stats *cs,
                    int64_t now_ms, int force)
{
    uint64_t samples[STREAM_MAX_GYROS], lost = 0;
    char line[1024];
    int64_t since = p->last_ms < 0 ? p->start_ms : p->last_ms;

    if (!force && now_ms - since < PROGRESS_PERIOD_MS)
        return 0;
    for (size_t i = 0; i < st->ngyros; i++) {
        samples[i] = st->g[i].n;
        lost += st->g[i].lost;
    }
    struct progress_view v = {
        .frames = cs->frames,
        .ngyros = st->ngyros,
        .names = p->names,
        .samples = samples,
        .expected = p->expected,
        .lost = lost,
        .frame_rate = now_ms > since ? (double)(cs->frames - p->last_frames) * 1000.0 /
                                           (double)(now_ms - since)
                                     : 0.0,
        .elapsed_s = (double)(now_ms - p->start_ms) / 1000.0,
    };
    int len = progress_format(&v, line, sizeof line);
    if (len < 0)
        return 0;
    /* blank what a longer previous line left */
    fprintf(p->f, "%s%*s", line, p->last_len > (size_t)len ? (int)(p->last_len - (size_t)len) : 0,
            "");
    fflush(p->f);
    p->last_len = (size_t)len;
    p->last_ms = now_ms;
    p->last_frames = cs->frames;
    return 1;
}

void progress_end(struct progress *p)
{
    if (p->last_ms >= 0) {
        fputc('\n', p->f);
        fflush(p->f);
    }
}

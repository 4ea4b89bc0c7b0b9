/*
 * pacing.c - absolute-deadline pacing and its lateness histogram (pacing.h).
 */
#include "sim/pacing.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#define BINS_PER_OCTAVE 8
#define FIRST_EDGE_S    1e-6

void pacing_init(struct pacing *p, double period_s)
{
    memset(p, 0, sizeof *p);
    p->period_s = period_s;
    clock_gettime(CLOCK_MONOTONIC, &p->start);
}

/* Bin i holds lateness in (edge(i-1), edge(i)], edge(i) = 1 us * 2^(i/8). */
static double bin_edge(unsigned i)
{
    return FIRST_EDGE_S * exp2((double)i / BINS_PER_OCTAVE);
}

void pacing_record(struct pacing *p, double late_s)
{
    unsigned i = 0;

    if (!(late_s > 0.0))
        late_s = 0.0;
    if (late_s > FIRST_EDGE_S) {
        double b = ceil(log2(late_s / FIRST_EDGE_S) * BINS_PER_OCTAVE);
        i = b >= PACING_BINS - 1 ? PACING_BINS - 1 : (unsigned)b;
    }
    p->bin[i]++;
    p->count++;
    if (late_s > 1e-3)
        p->late_1ms++;
    if (late_s > p->max_s)
        p->max_s = late_s;
}

static struct timespec deadline(const struct pacing *p, uint64_t k)
{
    long double t = (long double)p->start.tv_sec + (long double)p->start.tv_nsec * 1e-9L +
                    (long double)k * (long double)p->period_s;
    struct timespec d = {.tv_sec = (time_t)floorl(t)};
    d.tv_nsec = (long)((t - floorl(t)) * 1e9L);
    if (d.tv_nsec >= 1000000000L) {
        d.tv_sec++;
        d.tv_nsec -= 1000000000L;
    }
    return d;
}

int pacing_wait(struct pacing *p, uint64_t k)
{
    struct timespec d = deadline(p, k), now;
    int r = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &d, NULL);

    if (r == EINTR)
        return -EINTR;
    clock_gettime(CLOCK_MONOTONIC, &now);
    pacing_record(p, (double)(now.tv_sec - d.tv_sec) + (double)(now.tv_nsec - d.tv_nsec) * 1e-9);
    return 0;
}

double pacing_percentile(const struct pacing *p, double q)
{
    uint64_t want, seen = 0;

    if (p->count == 0 || !(q >= 0.0 && q <= 1.0))
        return NAN;
    if (q == 1.0)
        return p->max_s;
    want = (uint64_t)ceil(q * (double)p->count);
    if (want == 0)
        want = 1;
    for (unsigned i = 0; i < PACING_BINS; i++) {
        seen += p->bin[i];
        if (seen >= want && i == PACING_BINS - 1)
            return p->max_s; /* the open-ended last bin */
        if (seen >= want)
            return fmin(bin_edge(i), p->max_s > 0.0 ? p->max_s : bin_edge(i));
    }
    return p->max_s;
}

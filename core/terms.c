/*
 * terms.c - names and units of the noise-model terms (see terms.h).
 */
#include "core/terms.h"

#include <string.h>

static const struct {
    const char *name;
    const char *unit;
    const char *what;
} term_table[TERM_COUNT] = {
    [TERM_N] = {"N", "deg/sqrt(s)", "angle random walk"},
    [TERM_K] = {"K", "deg/s/sqrt(s)", "rate random walk"},
    [TERM_B] = {"B", "deg/s", "bias instability"},
    [TERM_R] = {"R", "deg/s^2", "rate ramp"},
    [TERM_Q] = {"Q", "deg", "angle quantization"},
    [TERM_G] = {"G", "deg/s", "Gauss-Markov bias (sigma)"},
    [TERM_V] = {"V", "deg/s", "vibration (peak amplitude)"},
};

const char *term_name(enum term t)
{
    return (unsigned)t < TERM_COUNT ? term_table[t].name : NULL;
}

const char *term_unit(enum term t)
{
    return (unsigned)t < TERM_COUNT ? term_table[t].unit : NULL;
}

const char *term_describe(enum term t)
{
    return (unsigned)t < TERM_COUNT ? term_table[t].what : NULL;
}

int term_from_name(const char *name)
{
    for (int t = 0; name && t < TERM_COUNT; t++)
        if (strcmp(name, term_table[t].name) == 0)
            return t;
    return -1;
}

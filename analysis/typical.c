/*
 * typical.c - typical coefficients beside a characterization (typical.h).
 */
#include "analysis/typical.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/scene.h"

void typical_adis16250(struct typical *t)
{
    for (int i = 0; i < TERM_COUNT; i++)
        t->coef[i] = NAN;
    t->coef[TERM_N] = 0.056;
    t->coef[TERM_B] = 0.016;
    snprintf(t->source, sizeof t->source, "ADIS16250 datasheet, unconfirmed");
}

int typical_from_scene(const char *path, const char *gyro, struct typical *t, char *err,
                       size_t errsz)
{
    struct scene *sc = malloc(sizeof *sc); /* large: not on the stack */
    const struct scene_gyro *g;
    int r;

    if (!sc)
        return -ENOMEM;
    r = scene_load(path, sc, err, errsz);
    if (r == 0) {
        g = gyro ? scene_find_gyro_name(sc, gyro) : &sc->gyro[0];
        if (!g) {
            snprintf(err, errsz, "%s: no gyro '%s'", path, gyro);
            r = -ENOENT;
        } else {
            for (int i = 0; i < TERM_COUNT; i++)
                t->coef[i] = g->terms & TERM_BIT(i) ? g->coef[i] : NAN;
            snprintf(t->source, sizeof t->source, "%s, gyro %s", path, g->name);
        }
    }
    free(sc);
    return r;
}

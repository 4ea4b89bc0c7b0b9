/*
 * fuzz_scene.c - libFuzzer target: the scene parser (scene_parse) on any text. It must
 * accept (0) or refuse with -EINVAL and a message naming the origin; an accepted scene
 * must satisfy the invariants scene.h promises.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static struct scene sc;
    char err[SCENE_ERR_MAX];
    char *text = malloc(size + 1);

    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    int r = scene_parse(text, "fuzz.ini", &sc, err, sizeof err);
    if (r == -EINVAL && strncmp(err, "fuzz.ini", 8) != 0)
        abort(); /* refusals name the file */
    if (r == 0) {
        if (sc.ngyros < 1 || sc.ngyros > SCENE_MAX_GYROS || !(sc.tau0_s > 0) ||
            !isfinite(sc.tau0_s) || sc.samples < 16)
            abort();
        for (size_t i = 0; i < sc.ngyros; i++)
            for (int t = 0; t < TERM_COUNT; t++)
                if ((sc.gyro[i].terms & TERM_BIT(t)) && !(sc.gyro[i].coef[t] > 0))
                    abort();
    }
    free(text);
    return 0;
}

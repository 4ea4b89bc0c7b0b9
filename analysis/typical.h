/*
 * typical.h - typical noise coefficients to set beside a characterization (a record
 * analyzed without a scene): a part's datasheet values, built in for the ADIS16250 or
 * read from a scene gyro (another part's datasheet written as a scene).
 *
 * Built-in ADIS16250 values (reference/adis16250.md, "Performance": the datasheet table
 * was not available, so they are UNCONFIRMED; config/datasheet.ini uses the same):
 *   N = 0.056 deg/sqrt(s)   rate noise density 0.056 deg/s/sqrt(Hz) (ARW ~3.4 deg/sqrt(h))
 *   B = 0.016 deg/s         in-run bias stability, read as the bias-instability
 *                           coefficient (datasheets differ: some quote the Allan floor
 *                           0.664 B)
 * No other term has a typical value (NaN).
 */
#ifndef GB_TYPICAL_H
#define GB_TYPICAL_H

#include <stddef.h>

#include "core/terms.h"

/** Typical coefficients and where they come from. */
struct typical {
    double coef[TERM_COUNT]; /* terms.h units; NaN = no typical value */
    char source[160];        /* e.g. "ADIS16250 datasheet, unconfirmed" */
};

/** typical_adis16250() - the built-in ADIS16250 values above. */
void typical_adis16250(struct typical *t);

/**
 * typical_from_scene() - the terms of gyro @gyro (NULL: the first) of scene file @path.
 * Return: 0; -ENOENT (no such gyro) or scene_load()'s error, with @err (size @errsz)
 * saying why.
 */
int typical_from_scene(const char *path, const char *gyro, struct typical *t, char *err,
                       size_t errsz);

#endif

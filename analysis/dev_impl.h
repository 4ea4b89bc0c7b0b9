/*
 * dev_impl.h - internal to analysis/dev.c and analysis/dev_real.c (the counts and the
 * real-valued halves of the deviations): the helpers both use. Not part of the API.
 */
#ifndef GB_DEV_IMPL_H
#define GB_DEV_IMPL_H

#include "analysis/dev.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/** dev_kind_den() - var = sum / dev_kind_den() (x scale): K T m^p of the kind's formula. */
long double dev_kind_den(enum dev_kind kind, uint64_t m, uint64_t terms);

/** dev_m_ok() - whether @m has a term for @kind with @n rate samples (THEO1: m even). */
bool dev_m_ok(enum dev_kind kind, uint64_t m, size_t n);

/** dev_check_args() - the arguments every entry point shares: 0 or -EINVAL. */
int dev_check_args(enum dev_kind kind, size_t n, const void *data, double tau0, const uint64_t *m,
                   size_t nm, const struct dev_point *out);

/** dev_make_point() - a point; var NaN unless @terms > 0. */
struct dev_point dev_make_point(enum dev_kind kind, uint64_t m, double tau0, uint64_t terms,
                                double var);

#endif

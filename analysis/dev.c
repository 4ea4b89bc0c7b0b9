/*
 * dev.c - the SP 1065 deviations (dev.h): names, limits, and the kernels.
 */
#include "analysis/dev.h"
#include "analysis/avar.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <strings.h>

static const char *const dev_names[DEV_KINDS] = {
    "adev", "oadev", "mdev", "tdev", "hdev", "ohdev", "totdev", "theo1",
};

const char *dev_name(enum dev_kind kind)
{
    return (unsigned)kind < DEV_KINDS ? dev_names[kind] : NULL;
}

int dev_from_name(const char *name)
{
    for (int k = 0; name && k < DEV_KINDS; k++) {
        if (strcasecmp(name, dev_names[k]) == 0)
            return k;
    }
    return -1;
}

uint64_t dev_m_max(enum dev_kind kind, uint64_t n)
{
    switch (kind) {
    case DEV_ADEV:
    case DEV_OADEV:
    case DEV_TOTDEV:
        return n / 2;
    case DEV_MDEV:
    case DEV_TDEV:
        return (n + 1) / 3;
    case DEV_HDEV:
    case DEV_OHDEV:
        return n / 3;
    case DEV_THEO1:
        return n >= 2 ? n & ~(uint64_t)1 : 0;
    default:
        return 0;
    }
}

uint64_t dev_m_stop(enum dev_kind kind, uint64_t n)
{
    if ((unsigned)kind >= DEV_KINDS)
        return 0;
    if (kind == DEV_TOTDEV || kind == DEV_THEO1)
        return dev_m_max(kind, n);
    uint64_t s = n / 4, mx = dev_m_max(kind, n);
    return s < mx ? s : mx;
}

double dev_tau_factor(enum dev_kind kind)
{
    if ((unsigned)kind >= DEV_KINDS)
        return 0.0;
    return kind == DEV_THEO1 ? 0.75 : 1.0;
}

int dev_counts(enum dev_kind kind, const int16_t *c, size_t n, double lsb, double tau0,
               const uint64_t *m, size_t nm, struct dev_point *out)
{
    (void)kind, (void)c, (void)n, (void)lsb, (void)tau0, (void)m, (void)nm, (void)out;
    return -ENOSYS;
}

int dev_rate(enum dev_kind kind, const double *y, size_t n, double tau0, const uint64_t *m,
             size_t nm, struct dev_point *out)
{
    (void)kind, (void)y, (void)n, (void)tau0, (void)m, (void)nm, (void)out;
    return -ENOSYS;
}

int dev_phase(enum dev_kind kind, const double *x, size_t n_phase, double tau0, const uint64_t *m,
              size_t nm, struct dev_point *out)
{
    (void)kind, (void)x, (void)n_phase, (void)tau0, (void)m, (void)nm, (void)out;
    return -ENOSYS;
}

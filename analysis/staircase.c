/*
 * staircase.c - the sub-LSB staircase criterion (staircase.h).
 */
#include "analysis/staircase.h"

#include <math.h>

#include "analysis/model.h"

#define LONG_TAU_TERMS (TERM_BIT(TERM_K) | TERM_BIT(TERM_B) | TERM_BIT(TERM_R))

double staircase_dither_lsb(const double coef[TERM_COUNT], unsigned mask, double lsb, double tau0)
{
    if (!(lsb > 0.0) || !(tau0 > 0.0))
        return NAN;
    double n = (mask & TERM_BIT(TERM_N)) ? coef[TERM_N] : 0.0;
    double q = (mask & TERM_BIT(TERM_Q)) ? coef[TERM_Q] : 0.0;
    double v = n * n / tau0 + 3.0 * q * q / (tau0 * tau0) - lsb * lsb / 12.0;
    return v > 0.0 ? sqrt(v) / lsb : 0.0;
}

double staircase_move_lsb(enum term t, const double coef[TERM_COUNT], const struct avar_point *pts,
                          size_t npts, double lsb, double tau0)
{
    double best = NAN;
    if (!pts || npts == 0 || !(lsb > 0.0))
        return NAN;
    for (size_t i = 0; i < npts; i++) {
        double b = model_basis(t, pts[i].m, tau0);
        double d = sqrt(coef[t] * coef[t] * b) / lsb;
        if (isfinite(d) && !(d <= best))
            best = d;
    }
    return best;
}

bool staircase_term(enum term t, const double coef[TERM_COUNT], unsigned mask, unsigned floor_mask,
                    const struct avar_point *pts, size_t npts, double lsb, double tau0)
{
    unsigned judged = mask & ~floor_mask & LONG_TAU_TERMS;
    if (t < 0 || t >= TERM_COUNT || !(judged & TERM_BIT(t)))
        return false;
    double dither = staircase_dither_lsb(coef, mask, lsb, tau0);
    double move = staircase_move_lsb(t, coef, pts, npts, lsb, tau0);
    if (!(dither < STAIRCASE_DITHER_LSB) || !(move < STAIRCASE_MOVE_LSB))
        return false;
    for (int u = 0; u < TERM_COUNT; u++) /* another input: the record's staircase is not t's own */
        if (u != (int)t && (judged & TERM_BIT(u)))
            return true;
    return false;
}

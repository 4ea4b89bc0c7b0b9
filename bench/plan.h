/*
 * plan.h - before recording: how long a record pins each term down to a target relative
 * interval half-width, from the EDF model (edf.h), no simulation.
 *
 * Model. On the octave grid the analysis uses (m = 1, 2, 4, ... up to m_max =
 * avar_default_m_max(n), points below the SENS_AVG span 4 * 2^M left out as the fit does),
 * the AVAR estimate at m scatters as chi-square with the Greenhall-Riley EDF d(m) of the
 * noise type that dominates there (model_alpha_sh()). Term t's share of the model AVAR at
 * m is s(m) = c_t^2 basis_t(m) / AVAR(m); an estimate of c_t^2 from that point alone has
 * the relative variance 2 / (d(m) s(m)^2), i.e. the EDF of c_t^2 from it is d s^2. The
 * planner takes the most informative point, d_eff = max over m of d(m) s(m)^2, and the
 * chi-square interval of c_t^2 with d_eff degrees of freedom; the relative half-width of
 * c_t is (sqrt(d_eff / chi2_{(1-c)/2}) - sqrt(d_eff / chi2_{(1+c)/2})) / 2.
 * One point ignores what the neighbouring points add (the fit combines them) and what the
 * other fitted terms take away (their covariance with this one). How far it is from the
 * bootstrap intervals of real runs is measured in tests/unit/test_plan.c (README, "The
 * speed-accuracy trade"): within 25 % for quick.ini's N and K and calib-b.ini's B; for
 * calib-b.ini's N (SENS_AVG M = 2: no points below 16 samples, B fitted beside it) the
 * prediction is 17-25 % too narrow, i.e. the planned record is too short by up to ~1.6x.
 * Coefficients are the effective ones (N with the rounding noise, analyze.h); the record
 * is the analyzer's (scene_record_tau0(), scene_record_len()); a decimated record (host
 * reads) is planned with the plain basis, not model_basis_decim().
 */
#ifndef GB_PLAN_H
#define GB_PLAN_H

#include <stdint.h>

#include "analysis/avar.h"
#include "core/scene.h"
#include "core/terms.h"

#define PLAN_MAX_SAMPLES 1000000000ull /* longest record searched (scene.c's limit) */

/** One term's plan. */
struct plan_term {
    double halfwidth; /* predicted relative half-width of the interval, fraction */
    double edf_eff;   /* d_eff above */
    uint64_t m_best;  /* the point it comes from (cluster size) */
    int alpha;        /* its noise type */
};

/**
 * plan_term() - the prediction for term @t of gyro @g at @n samples of period @tau0 and
 * confidence @conf (e.g. 0.95), into @out. Return: 0, or -EINVAL (@t not a term of @g,
 * n < 16, bad tau0 or conf), -EDOM (no point of the grid shows the term).
 */
int plan_term(const struct scene_gyro *g, double tau0, uint64_t n, enum term t, double conf,
              struct plan_term *out);

/**
 * plan_length() - the fewest samples (a power-of-two multiple of 16, refined by
 * bisection to 1 %) at which plan_term()'s half-width is <= @target (fraction).
 * Return: 0 with *@n set; -ERANGE when not even PLAN_MAX_SAMPLES reach it; as plan_term().
 */
int plan_length(const struct scene_gyro *g, double tau0, enum term t, double conf, double target,
                uint64_t *n);

#endif

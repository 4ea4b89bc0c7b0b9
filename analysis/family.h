/*
 * family.h - which MODEL FAMILY describes a characterized record (a real part, no scene):
 * the device's SENS_AVG-like filter M (0..7, 0 = none) and whether a Gauss-Markov term G
 * (Tc profiled) is needed besides the IEEE 952 terms. The terms within each family are
 * chosen by select_terms() (select.h); the families are compared by a penalized chi2.
 *
 * Why. A part whose output went through its own low-pass filter has an AVAR that rolls
 * off below the white level at the shortest taus. Those points have the largest EDF
 * (~n, 1e6 for 3 h at 100 Hz), so an unfiltered model puts the misfit where it is
 * cheapest: B (or K) takes it and N is dropped. Measured on a simulated part (100 Hz, 1 h,
 * SENS_AVG M = 3, N 0.04 deg/sqrt(s), B 0.007 deg/s, docs/analysis.md "Characterizing a
 * real part"): the unfiltered characterization gives B 0.0616 and no N; with the filter
 * modelled, N 0.0398, B 0.0070.
 *
 * Common points. Families with different M are compared on the SAME points, all the
 * usable points of the curve (m >= 1): each family is fitted with the exact discrete AVAR
 * of white (N) and white-angle (Q) noise through the filter M at every m
 * (model_basis_decim() of a model_decim at read rate = internal rate, i.e. r = 1: the
 * position average is exact). K, B, R, G keep their unfiltered basis (their spectra lie
 * far below the filter's cut-off; the error is confined to m < 2^(M+1)).
 *
 * Criterion. For each family F = (M, G or not), S_F = the terms select_terms() keeps,
 * at level opt->alpha, with G among the candidates for a G family:
 *   crit(F) = chi2(F) + penalty * k(F),   k(F) = |S_F| + [M > 0] + [G in S_F]
 * (one parameter per term, one for the filter choice, one for G's Tc). A G family whose
 * selection drops G is the non-G family again (not counted twice); one whose Tc lies
 * outside the tau range of the points (fit_result.gm_tc_inside false) is refused: G is
 * then a K (Tc >> tau) or an N (Tc << tau) on the whole curve, a term the family without
 * G has already. So is one with Tc below the filter's span, 2^(M+1) tau0: there the
 * family's basis of B and K is not exact (above), and a G that short fits that error.
 * Measured on calib-b.ini (N + B through M = 2, 3 min, 30 seeds) before this rule: G
 * with Tc = 0.015-0.017 s (4 samples) in place of Q in 4 of 30; after it, 0 of 30. The family with
 * the smallest crit is chosen (ties: the smaller M, no G). Penalty: FAMILY_PENALTY_DEFAULT per
 * parameter; the chi2 of a fit is not a chi-square variate (correlated points, reweighting), so the
 * penalty is set from measured false-inclusion rates, not from BIC's ln(n): see the constant.
 *
 * Limits. One G only (core/terms.h has one G term): a sum of two Gauss-Markov terms a
 * decade or more apart is described by one G and the IEEE term its other part looks
 * like over the tau range (K for the slow one, B for a plateau, N for a fast one). A
 * vibration line V is a candidate only when its frequency is known (opt->base.shape.
 * vib_hz > 0 and V in the candidates); no frequency search is made.
 */
#ifndef GB_FAMILY_H
#define GB_FAMILY_H

#include <stdbool.h>
#include <stddef.h>

#include "analysis/avar.h"
#include "analysis/fit.h"
#include "core/terms.h"

#define FAMILY_MAX_FILTER 7u
/*
 * Penalty per parameter on the fit's chi2. Measured (docs/analysis.md "Characterizing a
 * real part"): see there for the false-inclusion rates of M > 0 and of G on unfiltered
 * textbook records at this value, and for the recovery of filtered parts.
 */
#define FAMILY_PENALTY_DEFAULT 25.0

/** Options of family_choose(). */
struct family_options {
    struct fit_options base; /* mask: the noise-term candidates (G is added for the G
                                families, not taken from here); n_samples, est, shape.vib_hz,
                                iterations are used; filter_m, m_min, decim are ignored */
    unsigned max_filter_m;   /* families M = 0..max_filter_m (<= FAMILY_MAX_FILTER) */
    bool gm;                 /* also the families with a Gauss-Markov term G */
    double alpha;            /* select_terms()' level within each family, in (0, 1) */
    double penalty;          /* per parameter (> 0; FAMILY_PENALTY_DEFAULT) */
};

/** One family's outcome. */
struct family_fit {
    bool ok;           /* fitted and admissible (a G family: G kept, Tc inside) */
    unsigned mask;     /* the terms select_terms() kept */
    unsigned k;        /* parameters counted */
    double chi2, crit; /* the fit's chi2 on the common points, chi2 + penalty k */
    double gm_tc_s;    /* G kept: its profiled Tc, s; else 0 */
};

/** The chosen family. */
struct family_result {
    unsigned filter_m; /* the chosen M */
    bool gm;           /* G belongs to the chosen family */
    double gm_tc_s;    /* then its Tc, s (on the common points) */
    unsigned mask;     /* the terms of the chosen family's selection */
    double crit;       /* its criterion */
    double margin;     /* crit of the best OTHER family minus crit (> 0; inf if none) */
    unsigned max_filter_m;
    bool tried_gm;
    size_t points;                                   /* the common points */
    struct family_fit fam[FAMILY_MAX_FILTER + 1][2]; /* [M][G] */
};

/**
 * family_choose() - the family of @pts (@n points of a curve at sample period @tau0, s)
 * by the criterion above.
 * Return: 0 with @res filled; -EINVAL (NULL pointers, max_filter_m > 7, alpha outside
 * (0, 1), penalty <= 0, tau0 not finite or <= 0, an empty mask or one with G); -EDOM no family
 * could be fitted (too few points); -ERANGE a constant record (select_terms()'); -ENOMEM.
 */
int family_choose(const struct avar_point *pts, size_t n, double tau0,
                  const struct family_options *opt, struct family_result *res);

/** family_describe() - "SENS_AVG M=3, no Gauss-Markov term"-like text into @buf (@len). */
void family_describe(const struct family_result *res, char *buf, size_t len);

#endif

/*
 * fit.c - noise coefficients from an Allan-variance curve: iteratively reweighted,
 * scaled, non-negative least squares on the exact discrete basis (see fit.h).
 *
 * Per call: the usable points become rows, the terms of the mask columns (p <= 5).
 * Each pass sets the row weights w_i = sqrt(edf_i / 2) / model_i (model_i: the previous
 * pass's AVAR at m_i, the measured AVAR on the first pass; edf_i from edf_avar() with the
 * alpha of the dominant term, 0 on the first pass), forms a_ij = w_i basis_j(m_i) / c_j
 * with c_j the 2-norm of the weighted column, b_i = w_i avar_i, and solves
 * min ||A y - b|| over y >= 0 by Lawson-Hanson; x_j = y_j / c_j. The passive-set
 * subproblem is a Householder QR (GSL) of the passive columns; a candidate column that
 * makes it rank deficient (|R_kk| < FIT_RANK_TOL, columns have unit norm) or comes out
 * <= 0 is refused for that step, as in Lawson & Hanson (1974), ch. 23.
 *
 * Two allocations per call (rows and one block of doubles); no GSL allocation.
 */
#include "analysis/fit.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_vector.h>

#include "analysis/edf.h"
#include "analysis/model.h"

#define FIT_DEFAULT_ITERATIONS 4u
#define FIT_RANK_TOL           1e-11 /* smallest |R_kk| of the unit-norm passive columns */
#define FIT_DUAL_TOL           1e-13 /* a column enters when its gradient exceeds this * ||b|| */
#define FIT_CONVERGED          1e-12 /* reweighting stops when no x_j moves by more (relative) */

struct fit_row {
    uint64_t m;
    double avar;
    int edf_alpha; /* alpha of the cached EDF (EDF_NONE: none yet) */
    double edf;
};

#define EDF_NONE 99

struct fit_work {
    size_t n, p;             /* rows (usable points), columns (terms) */
    int term[TERM_COUNT];    /* column -> term */
    unsigned mask;           /* opt->mask */
    unsigned free_cols;      /* columns of opt->free_mask: any sign, always passive */
    double tau0;             /* sample period */
    uint64_t n_phase;        /* phase points for the EDF */
    enum avar_estimator est; /* estimator, for the EDF */
    struct fit_row *row;     /* n rows */
    double *basis;           /* n x p raw basis, row-major */
    double *a;               /* n x p weighted, column-scaled design */
    double *qr;              /* n x p passive-set QR scratch */
    double *b;               /* n weighted targets */
    double *r;               /* n residuals */
    double c[TERM_COUNT];    /* column norms of the weighted basis */
    double round_lsb;        /* opt->round_lsb */
    double *floor;           /* n: the rounding's AVAR at the current K (round_lsb > 0), else 0 */
    struct term_shape shape; /* G's Tc and V's frequency of this fit */
};

/* The smallest m used: the caller's m_min, and where the filtered basis is exact. */
static uint64_t eff_m_min(const struct fit_options *opt)
{
    uint64_t f = opt->filter_m && !opt->decim ? model_filter_m_min(opt->filter_m) : 0;
    return opt->m_min > f ? opt->m_min : f;
}

static bool point_usable(const struct avar_point *pt, uint64_t m_min)
{
    return pt->m >= 1 && pt->m >= m_min && pt->clusters > 0 && isfinite(pt->avar) &&
           pt->avar >= 0.0;
}

/* Phase points implied by a point's cluster count (a lower bound on the record). */
static uint64_t implied_phase(const struct avar_point *pt, enum avar_estimator est)
{
    if (est == AVAR_OVERLAPPING)
        return pt->clusters + 2 * pt->m;   /* C = n - 2m + 1 rates, n + 1 phase points */
    return (pt->clusters + 1) * pt->m + 1; /* C = floor((n - 2m) / m) + 1 */
}

static int check_args(const struct avar_point *pts, size_t n, double tau0,
                      const struct fit_options *opt, const struct fit_result *res)
{
    if (!opt || !res || (!pts && n > 0))
        return -EINVAL;
    if (opt->mask == 0 || (opt->mask & ~TERM_ALL) != 0)
        return -EINVAL;
    if (!(tau0 > 0.0) || !isfinite(tau0))
        return -EINVAL;
    if (opt->est != AVAR_OVERLAPPING && opt->est != AVAR_NON_OVERLAPPING)
        return -EINVAL;
    if (opt->filter_m > 7)
        return -EINVAL;
    if ((opt->mask & TERM_BIT(TERM_V)) && !(opt->shape.vib_hz > 0.0 && isfinite(opt->shape.vib_hz)))
        return -EINVAL;
    if (!(opt->shape.gm_tc_s >= 0.0 && isfinite(opt->shape.gm_tc_s)))
        return -EINVAL;
    if (!(opt->round_lsb >= 0.0 && isfinite(opt->round_lsb)))
        return -EINVAL;
    return 0;
}

static void work_free(struct fit_work *wk)
{
    free(wk->row);
    free(wk->basis);
}

/* Columns from the mask, rows from the usable points; the basis evaluated once. */
static int work_init(struct fit_work *wk, const struct avar_point *pts, size_t n, double tau0,
                     const struct fit_options *opt, size_t nuse)
{
    memset(wk, 0, sizeof *wk);
    for (int t = 0; t < TERM_COUNT; t++)
        if (opt->mask & TERM_BIT(t)) {
            if (opt->free_mask & TERM_BIT(t))
                wk->free_cols |= 1u << wk->p;
            wk->term[wk->p++] = t;
        }
    if (nuse > SIZE_MAX / sizeof(double) / (3 * wk->p + 3))
        return -ENOMEM;
    wk->row = malloc(nuse * sizeof *wk->row);
    wk->basis = malloc(nuse * (3 * wk->p + 3) * sizeof(double));
    if (!wk->row || !wk->basis) {
        work_free(wk);
        return -ENOMEM;
    }
    wk->a = wk->basis + nuse * wk->p;
    wk->qr = wk->a + nuse * wk->p;
    wk->b = wk->qr + nuse * wk->p;
    wk->r = wk->b + nuse;
    wk->floor = wk->r + nuse;
    wk->round_lsb = opt->round_lsb;
    wk->mask = opt->mask;
    wk->tau0 = tau0;
    wk->est = opt->est;
    wk->n_phase = opt->n_samples + 1;
    wk->shape = opt->shape;
    for (size_t i = 0; i < n; i++) {
        if (!point_usable(&pts[i], eff_m_min(opt)))
            continue;
        uint64_t np = implied_phase(&pts[i], opt->est);
        wk->n_phase = np > wk->n_phase ? np : wk->n_phase;
        wk->row[wk->n] = (struct fit_row){pts[i].m, pts[i].avar, EDF_NONE, 0.0};
        wk->floor[wk->n] =
            opt->round_lsb > 0.0 ? fit_rounding_avar(opt->round_lsb, 0.0, pts[i].m, tau0) : 0.0;
        for (size_t j = 0; j < wk->p; j++)
            wk->basis[wk->n * wk->p + j] =
                opt->decim && wk->term[j] != TERM_G && wk->term[j] != TERM_V
                    ? model_basis_decim((enum term)wk->term[j], pts[i].m, tau0, opt->decim)
                    : model_basis_filtered_sh((enum term)wk->term[j], pts[i].m, tau0, opt->filter_m,
                                              &opt->shape);
        wk->n++;
    }
    return 0;
}

/* EDF of row i for noise type @alpha, cached across passes (the alpha rarely changes). */
static double row_edf(struct fit_work *wk, size_t i, int alpha)
{
    struct fit_row *rw = &wk->row[i];
    if (rw->edf_alpha != alpha) {
        double edf = edf_avar(alpha, rw->m, wk->n_phase, wk->est);
        /* cannot fail with consistent points (n_phase >= 2m + 1); keep the row, lightly */
        rw->edf = edf > 0.0 && isfinite(edf) ? edf : 1.0;
        rw->edf_alpha = alpha;
    }
    return rw->edf;
}

/* Weight of row i: sqrt(edf/2) over the model AVAR (@coef NULL: first pass, the data). */
static double row_weight(struct fit_work *wk, size_t i, const double *coef, const double *x)
{
    double model = wk->row[i].avar;
    int alpha = 0;
    if (coef) {
        double s = wk->floor[i];
        for (size_t j = 0; j < wk->p; j++)
            s += x[j] * wk->basis[i * wk->p + j];
        if (s > 0.0 && isfinite(s))
            model = s; /* else keep the data (a row the model cannot reach) */
        alpha = model_alpha_sh(coef, wk->mask, wk->row[i].m, wk->tau0, &wk->shape);
        if (wk->floor[i] > model - wk->floor[i])
            alpha = 0; /* the rounding dominates: white at the sample scale */
    }
    if (!(model > 0.0))
        return 0.0; /* AVAR exactly 0 and no model yet: left out of this pass */
    return sqrt(0.5 * row_edf(wk, i, alpha)) / model;
}

/* Weighted rows, unit-norm columns. -ERANGE when a column norm is 0 or not finite. */
static int set_weights(struct fit_work *wk, const double *coef, const double *x)
{
    const size_t n = wk->n, p = wk->p;
    for (size_t i = 0; i < n; i++) {
        double w = row_weight(wk, i, coef, x);
        wk->b[i] = w * (wk->row[i].avar - wk->floor[i]);
        for (size_t j = 0; j < p; j++)
            wk->a[i * p + j] = w * wk->basis[i * p + j];
    }
    for (size_t j = 0; j < p; j++) {
        gsl_vector_view col = gsl_vector_view_array_with_stride(wk->a + j, p, n);
        double c = gsl_blas_dnrm2(&col.vector);
        if (!(c > 0.0) || !isfinite(c))
            return -ERANGE;
        gsl_vector_scale(&col.vector, 1.0 / c);
        wk->c[j] = c;
    }
    return 0;
}

/* Residual r = b - A y; returns ||r||^2. */
static double residual(struct fit_work *wk, const double *y)
{
    double ss = 0.0;
    for (size_t i = 0; i < wk->n; i++) {
        double s = wk->b[i];
        for (size_t j = 0; j < wk->p; j++)
            s -= wk->a[i * wk->p + j] * y[j];
        wk->r[i] = s;
        ss += s * s;
    }
    return ss;
}

/* Unconstrained least squares on the columns of @pset; z is 0 outside. 0, or -1 when the
 * passive columns are numerically dependent or GSL fails. */
static int passive_solve(struct fit_work *wk, unsigned pset, double *z)
{
    size_t k = 0, col[TERM_COUNT];
    double tau_d[TERM_COUNT], sol_d[TERM_COUNT];
    for (size_t j = 0; j < wk->p; j++) {
        z[j] = 0.0;
        if (pset & (1u << j))
            col[k++] = j;
    }
    for (size_t i = 0; i < wk->n; i++)
        for (size_t q = 0; q < k; q++)
            wk->qr[i * k + q] = wk->a[i * wk->p + col[q]];
    gsl_matrix_view qr = gsl_matrix_view_array(wk->qr, wk->n, k);
    gsl_vector_view tau = gsl_vector_view_array(tau_d, k);
    gsl_vector_view sol = gsl_vector_view_array(sol_d, k);
    gsl_vector_view b = gsl_vector_view_array(wk->b, wk->n);
    gsl_vector_view r = gsl_vector_view_array(wk->r, wk->n);
    if (gsl_linalg_QR_decomp(&qr.matrix, &tau.vector) != GSL_SUCCESS)
        return -1;
    for (size_t q = 0; q < k; q++)
        if (!(fabs(gsl_matrix_get(&qr.matrix, q, q)) >= FIT_RANK_TOL))
            return -1;
    if (gsl_linalg_QR_lssolve(&qr.matrix, &tau.vector, &b.vector, &sol.vector, &r.vector) !=
        GSL_SUCCESS)
        return -1;
    for (size_t q = 0; q < k; q++)
        z[col[q]] = sol_d[q];
    return 0;
}

/* The column outside @skip with the largest gradient a_j . r above @tol; -1 if none. */
static int entering_column(const struct fit_work *wk, unsigned skip, double tol)
{
    int best = -1;
    double best_g = tol;
    for (size_t j = 0; j < wk->p; j++) {
        if (skip & (1u << j))
            continue;
        double g = 0.0;
        for (size_t i = 0; i < wk->n; i++)
            g += wk->a[i * wk->p + j] * wk->r[i];
        if (g > best_g) {
            best_g = g;
            best = (int)j;
        }
    }
    return best;
}

/* Lawson-Hanson inner loop: from feasible y and the passive solution z, step back to
 * the boundary and drop columns until z > 0 on the passive set. Returns the new set. */
static unsigned nnls_inner(struct fit_work *wk, unsigned pset, double *y, double *z)
{
    for (;;) {
        size_t jmin = 0;
        double step = 2.0;
        for (size_t j = 0; j < wk->p; j++) {
            if (!(pset & ~wk->free_cols & (1u << j)) || z[j] > 0.0)
                continue;
            double s = y[j] / (y[j] - z[j]);
            if (s < step) {
                step = s;
                jmin = j;
            }
        }
        if (step > 1.0) { /* all of z > 0 on the passive set: accept it */
            memcpy(y, z, wk->p * sizeof *y);
            return pset;
        }
        for (size_t j = 0; j < wk->p; j++) {
            y[j] += step * (z[j] - y[j]);
            if ((pset & ~wk->free_cols & (1u << j)) && (j == jmin || !(y[j] > 0.0))) {
                y[j] = 0.0;
                pset &= ~(1u << j);
            }
        }
        if (pset == 0 || passive_solve(wk, pset, z) != 0)
            return pset; /* y stays feasible: best effort */
    }
}

/* min ||A y - b|| s.t. y_j >= 0 outside the free columns, which start passive (their
 * unconstrained solution is feasible) and never leave. Returns 0 at a KKT point, 1 at the
 * iteration cap (y feasible, best effort). */
static int nnls(struct fit_work *wk, double *y)
{
    double z[TERM_COUNT];
    unsigned pset = 0, refused = 0;
    gsl_vector_const_view bv = gsl_vector_const_view_array(wk->b, wk->n);
    double tol = FIT_DUAL_TOL * gsl_blas_dnrm2(&bv.vector);
    unsigned cap = 3u * (unsigned)wk->p + 10u;

    for (size_t j = 0; j < wk->p; j++)
        y[j] = 0.0;
    if (wk->free_cols && passive_solve(wk, wk->free_cols, z) == 0) {
        pset = wk->free_cols;
        memcpy(y, z, wk->p * sizeof *y);
    }
    for (unsigned it = 0; it < cap; it++) {
        residual(wk, y);
        int t = entering_column(wk, pset | refused, tol);
        if (t < 0)
            return 0;
        unsigned bit = 1u << (unsigned)t;
        if (passive_solve(wk, pset | bit, z) != 0 || !(z[t] > 0.0)) {
            refused |= bit; /* dependent on the passive set, or would not grow */
            continue;
        }
        refused = 0;
        pset = nnls_inner(wk, pset | bit, y, z);
    }
    return 1;
}

/* The coefficients are the square roots of the fitted x_j: x_j is unbiased, sqrt(x_j)
 * low by about -(sd/coef)^2 / 2 (Jensen; fit.h "Bias" says why it is kept). */
static void fill_result(const struct fit_work *wk, const double *x, double chi2,
                        struct fit_result *res)
{
    for (size_t j = 0; j < wk->p; j++) {
        res->xsq[wk->term[j]] = x[j];
        res->coef[wk->term[j]] = sqrt(fmax(x[j], 0.0));
        if (x[j] > 0.0)
            res->active |= TERM_BIT(wk->term[j]);
    }
    res->points_used = wk->n;
    res->chi2 = chi2;
    res->gm_tc_s = (wk->mask & TERM_BIT(TERM_G)) ? wk->shape.gm_tc_s : 0.0;
}

/* The reweighting passes; x in squared coefficients, per column. */
static int reweight_loop(struct fit_work *wk, unsigned passes, double *x, double *chi2)
{
    double y[TERM_COUNT], coef[TERM_COUNT] = {0};
    for (unsigned pass = 0; pass < passes; pass++) {
        int rc = set_weights(wk, pass ? coef : NULL, x);
        if (rc)
            return rc;
        nnls(wk, y); /* at the cap y is still feasible: used as it is */
        *chi2 = residual(wk, y);
        bool moved = false;
        for (size_t j = 0; j < wk->p; j++) {
            double xn = y[j] / wk->c[j];
            moved = moved || pass == 0 || fabs(xn - x[j]) > FIT_CONVERGED * fabs(xn);
            x[j] = xn;
            coef[wk->term[j]] = sqrt(fmax(xn, 0.0)); /* a free term < 0 is not dominant */
        }
        if (wk->round_lsb > 0.0)
            for (size_t i = 0; i < wk->n; i++)
                wk->floor[i] =
                    fit_rounding_avar(wk->round_lsb, coef[TERM_K], wk->row[i].m, wk->tau0);
        if (!moved)
            break;
    }
    return 0;
}

/* The fit at a fixed shape (G's Tc given when G is in the mask). */
static int fit_fixed(const struct avar_point *pts, size_t n, double tau0,
                     const struct fit_options *opt, struct fit_result *res)
{
    int rc;
    memset(res, 0, sizeof *res);
    size_t nuse = 0, npos = 0, p = 0;
    for (size_t i = 0; i < n; i++) {
        bool ok = point_usable(&pts[i], eff_m_min(opt));
        nuse += ok;
        npos += ok && pts[i].avar > 0.0;
    }
    for (int t = 0; t < TERM_COUNT; t++)
        p += (opt->mask & TERM_BIT(t)) != 0;
    if (nuse < p)
        return -EDOM;
    if (npos == 0)
        return -ERANGE;
    if (npos < p)
        return -EDOM;

    struct fit_work wk;
    rc = work_init(&wk, pts, n, tau0, opt, nuse);
    if (rc)
        return rc;
    double x[TERM_COUNT] = {0}, chi2 = 0.0;
    unsigned iters = opt->iterations ? opt->iterations : FIT_DEFAULT_ITERATIONS;
    if (opt->round_lsb > 0.0 && iters < FIT_ROUND_PASSES)
        iters = FIT_ROUND_PASSES; /* the floor moves with K: converge (stops early) */
    rc = reweight_loop(&wk, 1u + iters, x, &chi2);
    if (rc == 0)
        fill_result(&wk, x, chi2, res);
    work_free(&wk);
    return rc;
}

double fit_rounding_avar(double lsb, double k, uint64_t m, double tau0)
{
    if (!(lsb > 0.0) || !isfinite(lsb) || !(k >= 0.0) || !isfinite(k) || m == 0 || !(tau0 > 0.0))
        return NAN;
    double white = lsb * lsb / 12.0, s = 0.0, pi2 = M_PI * M_PI;
    double a = 2.0 * pi2 * k * k * tau0 / (lsb * lsb); /* -ln phi_1 */
    for (unsigned j = 1; a > 0.0 && j <= FIT_ROUND_TERMS; j++) {
        double aj = a * (double)j * (double)j;
        if (exp(-aj) < FIT_ROUND_PHI_MIN)
            break; /* this and the rest: white at the sample scale */
        double var = lsb * lsb / (2.0 * pi2 * (double)j * (double)j);
        struct term_shape sh = {.gm_tc_s = tau0 / aj};
        s += var * model_basis_sh(TERM_G, m, tau0, &sh);
        white -= var;
    }
    return s + fmax(white, 0.0) / (double)m;
}

/* ---- G: the profile over Tc ---------------------------------------------------------- */

struct tc_profile {
    const struct avar_point *pts;
    size_t n;
    double tau0;
    struct fit_options opt; /* the caller's, gm_tc_s set per evaluation */
    struct fit_result best; /* the fit of the smallest chi2 so far */
    int first_err;          /* of the first failed evaluation, 0 if none */
};

/* chi2 of the fit at Tc = exp(u); INFINITY when it fails. Keeps the best fit. */
static double profile_at(struct tc_profile *pf, double u)
{
    struct fit_result r;
    pf->opt.shape.gm_tc_s = exp(u);
    int rc = fit_fixed(pf->pts, pf->n, pf->tau0, &pf->opt, &r);
    if (rc) {
        pf->first_err = pf->first_err ? pf->first_err : rc;
        return INFINITY;
    }
    if (!(pf->best.gm_tc_s > 0.0) || r.chi2 < pf->best.chi2)
        pf->best = r;
    return r.chi2;
}

/* Golden-section search of the chi2 over [a, b] (the bracket of a grid minimum). */
static void golden_refine(struct tc_profile *pf, double a, double b)
{
    const double g = 0.5 * (sqrt(5.0) - 1.0);
    double c = b - g * (b - a), d = a + g * (b - a);
    double fc = profile_at(pf, c), fd = profile_at(pf, d);
    while (b - a > 1e-6) {
        if (fc <= fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = profile_at(pf, c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = profile_at(pf, d);
        }
    }
}

/* Smallest and largest tau of the usable points (false when there are none). */
static bool tau_range(const struct avar_point *pts, size_t n, double tau0,
                      const struct fit_options *opt, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!point_usable(&pts[i], eff_m_min(opt)))
            continue;
        double tau = (double)pts[i].m * tau0;
        *lo = tau < *lo ? tau : *lo;
        *hi = tau > *hi ? tau : *hi;
    }
    return *hi > 0.0;
}

static int fit_profile(const struct avar_point *pts, size_t n, double tau0,
                       const struct fit_options *opt, struct fit_result *res)
{
    double lo, hi;
    if (!tau_range(pts, n, tau0, opt, &lo, &hi))
        return fit_fixed(pts, n, tau0, opt, res); /* no usable point: its error */
    struct tc_profile pf = {.pts = pts, .n = n, .tau0 = tau0, .opt = *opt};
    double u0 = log(lo / FIT_TC_MARGIN), u1 = log(hi * FIT_TC_MARGIN);
    double step = log(10.0) / FIT_TC_PER_DECADE, best = INFINITY;
    size_t k = (size_t)ceil((u1 - u0) / step), ibest = 0;
    for (size_t i = 0; i <= k; i++) {
        double c = profile_at(&pf, u0 + (double)i * step);
        if (c < best) {
            best = c;
            ibest = i;
        }
    }
    if (!isfinite(best))
        return pf.first_err;
    if (ibest > 0 && ibest < k)
        golden_refine(&pf, u0 + (double)(ibest - 1) * step, u0 + (double)(ibest + 1) * step);
    *res = pf.best;
    res->gm_tc_inside = res->gm_tc_s >= lo && res->gm_tc_s <= hi;
    return 0;
}

int fit_nnls(const struct avar_point *pts, size_t n, double tau0, const struct fit_options *opt,
             struct fit_result *res)
{
    if (res)
        memset(res, 0, sizeof *res);
    int rc = check_args(pts, n, tau0, opt, res);
    if (rc)
        return rc;
    if (!(opt->mask & TERM_BIT(TERM_G)))
        return fit_fixed(pts, n, tau0, opt, res);
    if (opt->shape.gm_tc_s == 0.0)
        return fit_profile(pts, n, tau0, opt, res);
    double lo, hi;
    rc = fit_fixed(pts, n, tau0, opt, res);
    if (rc == 0 && tau_range(pts, n, tau0, opt, &lo, &hi))
        res->gm_tc_inside = opt->shape.gm_tc_s >= lo && opt->shape.gm_tc_s <= hi;
    return rc;
}

/*
 * calib.c - binomial acceptance of interval coverage, bias against its SE (calib.h).
 */
#include "bench/calib.h"

#include <math.h>

#include <gsl/gsl_cdf.h>

/* P(X < k), X ~ Bin(n, p). */
static double below(unsigned k, unsigned n, double p)
{
    return k == 0 ? 0.0 : gsl_cdf_binomial_P(k - 1, p, n);
}

unsigned calib_k_min(unsigned n, double p, double alpha)
{
    unsigned k = 0;
    while (k < n && below(k + 1, n, p) < alpha)
        k++;
    return k;
}

unsigned calib_k_max(unsigned n, double p, double alpha)
{
    unsigned k = n;
    while (k > 0 && gsl_cdf_binomial_Q(k - 1, p, n) < alpha) /* P(X > k - 1) */
        k--;
    return k;
}

void calib_range(unsigned n, double p, double conf, unsigned *lo, unsigned *hi)
{
    double tail = (1.0 - conf) / 2.0;
    unsigned k = 0;
    while (k < n && below(k + 1, n, p) <= tail)
        k++;
    *lo = k;
    k = n;
    while (k > 0 && gsl_cdf_binomial_Q(k - 1, p, n) <= tail)
        k--;
    *hi = k;
}

void calib_clopper_pearson(unsigned x, unsigned n, double conf, double *lo, double *hi)
{
    double a = (1.0 - conf) / 2.0;
    *lo = x == 0 ? 0.0 : gsl_cdf_beta_Pinv(a, x, n - x + 1.0);
    *hi = x == n ? 1.0 : gsl_cdf_beta_Qinv(a, x + 1.0, n - x);
}

bool calib_check(const struct tradeoff_stat *s)
{
    unsigned n = (unsigned)s->runs, x = (unsigned)s->covered;
    bool cov =
        x >= calib_k_min(n, CALIB_P, CALIB_ALPHA) && x <= calib_k_max(n, CALIB_P, CALIB_ALPHA);
    return cov && fabs(s->bias_rel) <= CALIB_Z * s->se_rel;
}

size_t calib_table(FILE *f, const struct tradeoff_stat *st, size_t n)
{
    size_t bad = 0;
    fprintf(f, "| gyro | term | runs | covered | coverage | CP 95 %% | Bin(n,0.95) 95 %% range | "
               "check >= k_min | bias | SE | bias/SE | check | target 93-97 %%, 1 SE |\n"
               "|---|---|---:|---:|---:|---|---|---:|---:|---:|---:|---|---|\n");
    for (size_t i = 0; i < n; i++) {
        const struct tradeoff_stat *s = &st[i];
        unsigned runs = (unsigned)s->runs, lo, hi;
        double cl, ch;
        calib_range(runs, CALIB_P, 0.95, &lo, &hi);
        calib_clopper_pearson((unsigned)s->covered, runs, 0.95, &cl, &ch);
        bool ok = calib_check(s);
        bool target = s->coverage >= 0.93 && s->coverage <= 0.97 && fabs(s->bias_rel) <= s->se_rel;
        bad += !ok;
        fprintf(f,
                "| %s | %s | %u | %zu | %.1f %% | [%.1f, %.1f] %% | %u..%u | %u | %+.3g %% | "
                "%.3g %% | %+.2f | %s | %s |\n",
                s->gyro, term_name((enum term)s->term), runs, s->covered, 100.0 * s->coverage,
                100.0 * cl, 100.0 * ch, lo, hi, calib_k_min(runs, CALIB_P, CALIB_ALPHA),
                100.0 * s->bias_rel, 100.0 * s->se_rel, s->bias_rel / s->se_rel,
                ok ? "pass" : "FAIL", target ? "met" : "not met");
    }
    return bad;
}

/*
 * noiseid.h - power-law noise identification at one averaging factor, as Stable32 does it
 * before choosing an EDF: the lag-1 autocorrelation method, and the B1 ratio (with R(n)
 * for white against flicker PM) where too few points remain.
 *
 * Noise type alpha in the frequency-stability convention (S_y(f) ~ f^alpha), rate =
 * "frequency", angle = "phase": +2 white PM (angle white, Q), +1 flicker PM, 0 white FM
 * (N), -1 flicker FM (B), -2 random-walk FM (K); -3, -4 (flicker walk, random run FM)
 * only for the Hadamard variances (d_max 3).
 *
 * Lag-1 method (W. J. Riley and C. A. Greenhall, "Power law noise identification using
 * the lag 1 autocorrelation", Proc. 18th EFTF, 2004), used where at least
 * NOISEID_MIN_LAG1 points remain after averaging:
 *   rate (frequency) data: the means of non-overlapping blocks of m samples, a linear
 *   trend removed; phase (angle) data: every m-th point, a quadratic trend removed.
 *   Then with d = 0: r1 = the lag-1 autocorrelation (mean removed), delta = r1 / (1 + r1);
 *   while delta >= 0.25 and d < d_max, difference the series (d += 1) and repeat.
 *   alpha_est = -2 (delta + d) (+2 for phase data); alpha = -round(2 delta) - 2d (+2),
 *   clamped to [2 - 2 d_max, 2].
 * B1 fallback (fewer points; NIST SP 1065 sec. 5.6, Barnes' B1 bias function): the N
 * frequency averages over tau (block means, or phase differences at lag m) give
 * B1 = (standard variance) / (Allan variance, non-overlapping), compared with
 *   B1(N, mu) = N (1 - N^mu) / (2 (N - 1)(1 - 2^mu))   (mu = 0: N ln N / (2 (N-1) ln 2))
 * for mu = -2, -1, 0, 1 (alpha = PM, 0, -1, -2; alpha = -mu - 1), the boundaries the
 * geometric means of neighbouring values. For PM (mu = -2), R(n) = MVAR / AVAR
 * (overlapping, at m, from the full-rate data) against white PM's 1/m and flicker PM's
 * (3 ln(256/27) / (8 pi^2)) / ((1.038 + 3 ln(pi m)) / (4 pi^2)) (f_h = 1/(2 tau0)), the
 * boundary their geometric mean; R(n) above the geometric mean of flicker PM's and white
 * FM's (1/2) overrules B1 (from few averages, where R(n) uses every sample): white FM.
 * The B1 method never gives alpha < -2. R(n) needs m <= n/3 (else unidentifiable PM).
 *
 * The result depends only on the data and m: never on other taus, a fit, or a previous
 * identification (Stable32's carrying the last alpha forward is not done: where neither
 * method can run, the answer is "unidentifiable").
 *
 * Lost samples (NaN or +-Inf rate or phase, AVAR_MISSING counts): a block (rate) or a
 * decimated point (phase) touching one is dropped and the rest is treated as contiguous;
 * R(n) is not computed on data with a lost sample (PM then stays unidentifiable).
 */
#ifndef GB_NOISEID_H
#define GB_NOISEID_H

#include <stddef.h>
#include <stdint.h>

#include "analysis/dev.h"

/* Fewest points after averaging for the lag-1 method (Riley & Greenhall: about 30). */
#define NOISEID_MIN_LAG1 30
/* Fewest frequency averages for the B1 ratio (B1(2, mu) = 1 for every mu). */
#define NOISEID_MIN_B1 4

enum noiseid_method {
    NOISEID_NONE = 0, /* unidentifiable: too few points, or a constant series */
    NOISEID_LAG1,     /* lag-1 autocorrelation */
    NOISEID_B1,       /* B1 ratio alone (a frequency noise: alpha <= 0) */
    NOISEID_B1_RN,    /* B1 ratio (PM), R(n) split white from flicker PM */
};

/** The identification at one averaging factor. */
struct noiseid {
    int alpha;                  /* the integer noise type (meaningless for NOISEID_NONE) */
    double alpha_est;           /* the real-valued estimate (NaN for NOISEID_NONE) */
    enum noiseid_method method; /* how alpha was found */
    int d;                      /* lag-1: differences taken; else 0 */
    double stat;                /* lag-1: delta of the final series; B1: the measured ratio */
    double rn;                  /* R(n) = MVAR / AVAR where computed, else NaN */
    size_t points;              /* points after averaging (blocks or decimated points) */
};

/**
 * noiseid_rate() - identify the noise of rate (frequency) samples @y[0..n-1] at
 * averaging factor @m (>= 1) with at most @d_max (1..3) differences: 2 for ADEV, OADEV,
 * MDEV, TDEV, TOTDEV, Theo1; 3 for HDEV, OHDEV (Riley & Greenhall).
 * Return: 0 with @out filled; -ERANGE when the data cannot decide (@out->method
 * NOISEID_NONE: fewer than NOISEID_MIN_B1 averages, a constant series, or PM with R(n)
 * not computable); -EINVAL (NULL @y with n > 0, NULL @out, m == 0, d_max not 1..3);
 * -ENOMEM. The scratch memory (n/m doubles) is allocated and freed inside.
 */
int noiseid_rate(const double *y, size_t n, uint64_t m, int d_max, struct noiseid *out);

/**
 * noiseid_counts() - as noiseid_rate() for integer device counts (AVAR_MISSING marks a
 * lost sample); the block sums are exact (64-bit), the identification scale-free, so no
 * lsb is needed.
 */
int noiseid_counts(const int16_t *c, size_t n, uint64_t m, int d_max, struct noiseid *out);

/**
 * noiseid_phase() - as noiseid_rate() for phase (angle) samples @x[0..n-1] (n phase
 * points = n - 1 rates): every m-th point, a quadratic trend removed; alpha gets +2.
 */
int noiseid_phase(const double *x, size_t n, uint64_t m, int d_max, struct noiseid *out);

/** One averaging factor's identification for difference orders 2 and 3. */
struct noiseid_memo_entry {
    uint64_t m;
    int rc[2];            /* d_max 2, 3: the identification's return */
    struct noiseid id[2]; /* d_max 2, 3 */
};

/**
 * A memo of identifications of one record (caller-owned; zero-initialize it, free it with
 * noiseid_memo_free()): the curve's EDF and the deviation tables ask the same m, and the
 * difference orders 2 and 3 share the averaged series, so each m is averaged once.
 */
struct noiseid_memo {
    const void *data; /* the record the entries belong to (its array and n) */
    size_t n;
    int phase; /* the record is phase data */
    size_t len, cap;
    struct noiseid_memo_entry *e;
};

/**
 * noiseid_memo_get() - as noiseid_counts() (@c non-NULL), else noiseid_rate() (@y), else
 * noiseid_phase() (@x), for @d_max 2 or 3, from @memo when it holds @m of this record
 * (the same array and @n), else identified (both orders in one pass) and remembered.
 * Another record than the memo's makes it forget the old one. The result is bit for bit
 * what the direct call gives. Return: as those; -EINVAL also for a NULL @memo or all of
 * @c, @y, @x NULL, or d_max not 2..3.
 */
int noiseid_memo_get(struct noiseid_memo *memo, const int16_t *c, const double *y, const double *x,
                     size_t n, uint64_t m, int d_max, struct noiseid *out);

/** noiseid_memo_free() - free @memo's entries (@memo zeroed; NULL is a no-op). */
void noiseid_memo_free(struct noiseid_memo *memo);

/**
 * noiseid_b1_theory() - Barnes' B1(N, mu) for @n (>= 2) frequency averages, ratio of the
 * N-sample variance to the Allan variance for sigma^2(tau) ~ tau^mu (mu -2..3); NaN
 * otherwise.
 */
double noiseid_b1_theory(uint64_t n, int mu);

/**
 * noiseid_dmax() - Riley & Greenhall's d_max for deviation @k: 3 for HDEV and OHDEV
 * (whose range reaches alpha -4), 2 for the others; 0 for an unknown @k.
 */
int noiseid_dmax(enum dev_kind k);

/** noiseid_method_name() - "lag1", "b1", "b1+rn", "none" ("?" for an unknown value). */
const char *noiseid_method_name(enum noiseid_method method);

#endif

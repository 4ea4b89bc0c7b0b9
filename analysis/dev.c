/*
 * dev.c - the SP 1065 deviations (dev.h): names, limits, and the exact counts kernels.
 *
 * Counts: the phase of integer counts is an integer (P_k = sum_{i<k} c_i), so every term is
 * an integer, kept in 64 bits and updated in O(1) a step: OADEV's second difference D, the
 * third difference H (HDEV/OHDEV) with H_{k+1} = H_k + c[k+3m] - 3c[k+2m] + 3c[k+m] - c[k],
 * and MDEV's inner sum S (the sum of m consecutive D) with S_{j+1} = S_j + H_j: one pass
 * gives OADEV, MDEV, TDEV and OHDEV at one m with no workspace. TOTDEV's interior centres
 * are OADEV's terms; only its 2(m - 1) edge centres see the reflected record. Squares are
 * 64-bit products while |term| < 2^32, else 128-bit, summed in u128 blocks of 2^16 and then
 * in 192 bits; the exact sum is scaled and rounded once by avar_counts_value() (MDEV with
 * m^2 as its m, the Hadamard kinds with 3C as C). Theo1 uses the integer phase array
 * (8 bytes a sample) and sums each lag d exactly; O((N - m) m / 2) per m, see
 * docs/analysis.md. Lost samples: the window count of AVAR_MISSING, incrementally.
 */
#include "analysis/dev.h"
#include "analysis/avar.h"
#include "analysis/avarall.h"
#include "analysis/avar_simd.h"
#include "analysis/dev_impl.h"

#include <errno.h>
#include <float.h>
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

/* ---- common ---- */

/* var = sum * g / (K T m^p), by kind: K and the power p of m (tau^2 = m^2 tau0^2 folded). */
long double dev_kind_den(enum dev_kind kind, uint64_t m, uint64_t terms)
{
    long double lm = (long double)m, lt = (long double)terms;
    switch (kind) {
    case DEV_MDEV:
        return 2.0L * lm * lm * lm * lm * lt;
    case DEV_TDEV:
    case DEV_HDEV:
    case DEV_OHDEV:
        return 6.0L * lm * lm * lt;
    case DEV_THEO1:
        return 0.75L * lm * lm * lt;
    default:
        return 2.0L * lm * lm * lt;
    }
}

/* Whether @m has terms for @kind with n rate samples. */
bool dev_m_ok(enum dev_kind kind, uint64_t m, size_t n)
{
    if (kind == DEV_THEO1 && (m & 1))
        return false;
    return m <= dev_m_max(kind, n);
}

int dev_check_args(enum dev_kind kind, size_t n, const void *data, double tau0, const uint64_t *m,
                   size_t nm, const struct dev_point *out)
{
    if ((unsigned)kind >= DEV_KINDS || (n > 0 && !data) || (nm > 0 && (!m || !out)))
        return -EINVAL;
    if (!isfinite(tau0) || tau0 <= 0.0)
        return -EINVAL;
    for (size_t i = 0; i < nm; i++) {
        if (m[i] == 0)
            return -EINVAL;
    }
    return 0;
}

struct dev_point dev_make_point(enum dev_kind kind, uint64_t m, double tau0, uint64_t terms,
                                double var)
{
    struct dev_point p = {m, dev_tau_factor(kind) * (double)m * tau0, terms, NAN};
    if (terms > 0)
        p.var = var;
    return p;
}

/* ---- counts: exact integer sums ---- */

typedef avar_u128 u128;
__extension__ typedef __int128 s128;

static inline int64_t cv(int16_t v)
{
    return v == AVAR_MISSING ? 0 : (int64_t)v;
}

static inline size_t cl(int16_t v)
{
    return v == AVAR_MISSING;
}

static inline void acc_sq(struct avar_sum192 *a, int64_t v)
{
    avar_sum192_add(a, (u128)((s128)v * v));
}

/* Sum of c[a..b) (lost as 0); *lost counts the lost samples in it. */
static int64_t csum(const int16_t *c, size_t a, size_t b, size_t *lost)
{
    int64_t s = 0;
    for (size_t i = a; i < b; i++) {
        s += cv(c[i]);
        *lost += cl(c[i]);
    }
    return s;
}

/* Largest |c| (lost samples excluded) and whether any sample is lost. */
static int64_t cscan(const int16_t *c, size_t n, bool *lost)
{
    int64_t mx = 0;
    *lost = false;
    for (size_t i = 0; i < n; i++) {
        if (c[i] == AVAR_MISSING) {
            *lost = true;
            continue;
        }
        int64_t a = c[i] < 0 ? -(int64_t)c[i] : c[i];
        mx = a > mx ? a : mx;
    }
    return mx;
}

/* H_k's step: the third difference of the phase moves by this from k to k + 1. */
static inline int64_t h_step(const int16_t *c, size_t k, size_t m)
{
    return cv(c[k + 3 * m]) - 3 * cv(c[k + 2 * m]) + 3 * cv(c[k + m]) - cv(c[k]);
}

/*
 * The overlapping third differences H_k = P_{k+3m} - 3P_{k+2m} + 3P_{k+m} - P_k
 * (k = 0 .. n - 3m, window c[k, k+3m)) and, when @mdev, MDEV's inner sums
 * S_j = sum_{i=j}^{j+m-1} (P_{i+2m} - 2P_{i+m} + P_i) (j = 0 .. n + 1 - 3m, window
 * c[j, j+3m-1)), which move by S_{j+1} = S_j + H_j. Squares of the wanted kind into @acc;
 * returns the terms used.
 */
static uint64_t third_counts(const int16_t *c, size_t n, size_t m, bool mdev,
                             struct avar_sum192 *acc)
{
    size_t w = mdev ? 3 * m - 1 : 3 * m, terms = n + 1 - w, lost = 0, dummy = 0;
    int64_t d = csum(c, m, 2 * m, &dummy) - csum(c, 0, m, &dummy), h = 0;
    uint64_t s = 0; /* modular: exact when S is wanted (bounded), never UB when it is not */
    for (size_t i = 0; i < m; i++) { /* S_0 = sum of the first m second differences */
        s += (uint64_t)d;
        if (i + 1 < m)
            d += cv(c[i + 2 * m]) - 2 * cv(c[i + m]) + cv(c[i]);
    }
    if (3 * m <= n)
        h = csum(c, 2 * m, 3 * m, &dummy) - 2 * csum(c, m, 2 * m, &dummy) + csum(c, 0, m, &dummy);
    for (size_t i = 0; i < w; i++)
        lost += cl(c[i]);
    uint64_t used = 0;
    for (size_t k = 0; k < terms; k++) {
        if (lost == 0) {
            acc_sq(acc, mdev ? (int64_t)s : h);
            used++;
        }
        if (k + 1 == terms)
            break;
        s += (uint64_t)h;
        if (k + 3 * m < n)
            h += h_step(c, k, m);
        lost += cl(c[k + w]);
        lost -= cl(c[k]);
    }
    return used;
}

/*
 * Blocks of squares: each below 2^112 (|v| < 2^56), 2^16 of them stay below 2^128 in a
 * u128 block sum; below 2^64 (|v| < 2^32) the squares are 64-bit products.
 */
#define SQ_BLOCK  ((size_t)1 << 16)
#define SQ_NARROW ((uint64_t)1 << 32)
#define SQ_WIDE   ((uint64_t)1 << 56)

/* Adds v^2 to the block sum: a 64-bit product when @narrow (|v| < 2^32). */
static inline void blk_sq(u128 *b, int64_t v, bool narrow)
{
    if (narrow)
        *b += (uint64_t)v * (uint64_t)v;
    else
        *b += (u128)((s128)v * v);
}

#define THIRD_STEP(k)                                                                              \
    (vs += (uint64_t)vh,                                                                           \
     vh += (int64_t)c3[k] - 3 * (int64_t)c2[k] + 3 * (int64_t)c1[k] - (int64_t)c[k],               \
     vd += (int64_t)c2[k] - 2 * (int64_t)c1[k] + (int64_t)c[k])

/* The running values of the clean pass: S (MDEV), H (OHDEV), D (OADEV) and their squares. */
struct third {
    uint64_t s; /* modular: exact when S is wanted (bounded), never UB when it is not */
    int64_t h, d;
    struct avar_sum192 as, ah, ad;
};

/*
 * Steps k0 <= k < k1 of the clean pass: 64-bit squares when @narrow, else 128-bit ones
 * (two loops: no test inside either); the block sums go into the 192-bit totals.
 */
static void third_run(const int16_t *c, size_t m, size_t k0, size_t k1, bool narrow,
                      struct third *t)
{
    uint64_t vs = t->s;
    int64_t vh = t->h, vd = t->d;
    const int16_t *c1 = c + m, *c2 = c + 2 * m, *c3 = c + 3 * m;
    u128 as = 0, ah = 0, ad = 0;
    if (narrow) {
        for (size_t k = k0; k < k1; k++) {
            as += vs * vs;
            ah += (uint64_t)vh * (uint64_t)vh;
            ad += (uint64_t)vd * (uint64_t)vd;
            THIRD_STEP(k);
        }
    } else {
        for (size_t k = k0; k < k1; k++) {
            as += (u128)((s128)(int64_t)vs * (int64_t)vs);
            ah += (u128)((s128)vh * vh);
            ad += (u128)((s128)vd * vd);
            THIRD_STEP(k);
        }
    }
    t->s = vs, t->h = vh, t->d = vd;
    avar_sum192_add(&t->as, as);
    avar_sum192_add(&t->ah, ah);
    avar_sum192_add(&t->ad, ad);
}

/* The pass's starting values: S_0, H_0 (when 3m <= n) and D_0. */
static void third_start(const int16_t *c, size_t n, size_t m, struct third *t)
{
    size_t dummy = 0;
    int64_t d = csum(c, m, 2 * m, &dummy) - csum(c, 0, m, &dummy);
    *t = (struct third){0, 0, d, {0, 0}, {0, 0}, {0, 0}};
    for (size_t i = 0; i < m; i++) {
        t->s += (uint64_t)d;
        if (i + 1 < m)
            d += cv(c[i + 2 * m]) - 2 * cv(c[i + m]) + cv(c[i]);
    }
    if (3 * m <= n)
        t->h =
            csum(c, 2 * m, 3 * m, &dummy) - 2 * csum(c, m, 2 * m, &dummy) + csum(c, 0, m, &dummy);
}

/*
 * No lost sample, in one pass: MDEV's S_j^2 (n + 2 - 3m terms), OHDEV's H_k^2 (n + 1 - 3m)
 * and OADEV's D_k^2 (n + 1 - 2m); the steps k < n - 3m in blocks of SQ_BLOCK, the tails
 * one by one.
 */
static void third_clean(const int16_t *c, size_t n, size_t m, int64_t amax, bool want_s,
                        struct third *t)
{
    size_t steps = 3 * m <= n ? n - 3 * m : 0;
    third_start(c, n, m, t);
    u128 a = (u128)amax, bound = 4 * (u128)m * a + (want_s ? 2 * (u128)m * m * a : 0);
    bool narrow = bound < SQ_NARROW, wide = bound >= SQ_WIDE;
    for (size_t k = 0; k < steps;) {
        size_t end = wide ? k + 1 : (steps - k > SQ_BLOCK ? k + SQ_BLOCK : steps);
        third_run(c, m, k, end, narrow, t);
        k = end;
    }
    acc_sq(&t->as, (int64_t)t->s); /* the last S (j = n + 1 - 3m) and H (k = n - 3m) */
    if (3 * m <= n) {
        acc_sq(&t->ah, t->h);
        acc_sq(&t->as, (int64_t)(t->s + (uint64_t)t->h));
    }
    for (size_t k = steps; k + 2 * m <= n; k++) { /* D_k, k = steps .. n - 2m */
        acc_sq(&t->ad, t->d);
        if (k + 2 * m < n)
            t->d += (int64_t)c[k + 2 * m] - 2 * (int64_t)c[k + m] + (int64_t)c[k];
    }
}

/* Sum of c[a..b), no lost sample in it: 32-bit partial sums (2^16 int16 stay in 2^31). */
static int64_t csum_clean(const int16_t *c, size_t a, size_t b)
{
    int64_t s = 0;
    while (a < b) {
        size_t e = b - a > SQ_BLOCK ? a + SQ_BLOCK : b;
        int32_t t = 0;
        for (; a < e; a++)
            t += c[a];
        s += t;
    }
    return s;
}

/* Block j's sum and (with lost samples) the number lost in it. */
static int64_t hblock(const int16_t *c, size_t m, size_t j, bool lost, size_t *nl)
{
    *nl = 0;
    return lost ? csum(c, j * m, (j + 1) * m, nl) : csum_clean(c, j * m, (j + 1) * m);
}

/* Non-overlapping Hadamard: block sums b_j over [jm, (j+1)m), H = b_{j+2} - 2b_{j+1} + b_j. */
static uint64_t hdev_counts(const int16_t *c, size_t n, size_t m, bool lost,
                            struct avar_sum192 *acc)
{
    size_t nb = n / m, l0, l1;
    int64_t b0 = hblock(c, m, 0, lost, &l0), b1 = hblock(c, m, 1, lost, &l1);
    uint64_t used = 0;
    for (size_t j = 2; j < nb; j++) {
        size_t l2;
        int64_t b2 = hblock(c, m, j, lost, &l2);
        if (l0 + l1 + l2 == 0) {
            acc_sq(acc, b2 - 2 * b1 + b0);
            used++;
        }
        b0 = b1, b1 = b2, l0 = l1, l1 = l2;
    }
    return used;
}

/* The rate of the phase reflected at both ends (TOTDEV): c*_t, 1 - n <= t < 2n. */
static inline int64_t c_refl(const int16_t *c, size_t n, ptrdiff_t t)
{
    if (t < 0)
        return c[-t - 1];
    if ((size_t)t >= n)
        return c[2 * n - 1 - (size_t)t];
    return c[t];
}

/*
 * TOTDEV: D_i = x*_{i+m} - 2x*_i + x*_{i-m} at every centre i = 1 .. n - 1 of the reflected
 * phase, D_{i+1} = D_i + c*_{i+m} - 2c*_i + c*_{i-m}; no lost sample (checked before).
 */
/* acc += v, both 192-bit. */
static void sum192_merge(struct avar_sum192 *acc, const struct avar_sum192 *v)
{
    avar_sum192_add(acc, v->lo);
    acc->hi += v->hi;
}

/* TOTDEV's interior centres m .. n - m (OADEV's D_0 .. D_{n-2m}), from D = D_m. */
static void totdev_mid(const int16_t *c, size_t n, size_t m, int64_t amax, int64_t d,
                       struct avar_sum192 *acc)
{
    bool narrow = 2 * (uint64_t)m * (uint64_t)amax < SQ_NARROW;
    for (size_t i = m; i + m <= n;) {
        size_t end = n - m - i >= SQ_BLOCK ? i + SQ_BLOCK : n - m + 1;
        u128 b = 0;
        for (; i < end; i++) {
            blk_sq(&b, d, narrow);
            if (i + m < n)
                d += (int64_t)c[i + m] - 2 * (int64_t)c[i] + (int64_t)c[i - m];
        }
        avar_sum192_add(acc, b);
    }
}

/*
 * TOTDEV: D_i = x*_{i+m} - 2x*_i + x*_{i-m} at every centre i = 1 .. n - 1 of the reflected
 * phase, D_{i+1} = D_i + c*_{i+m} - 2c*_i + c*_{i-m}; no lost sample (checked before). The
 * centres m .. n - m are OADEV's terms: @interior when the caller has their exact sum.
 */
static uint64_t totdev_counts(const int16_t *c, size_t n, size_t m, int64_t amax,
                              const struct avar_sum192 *interior, struct avar_sum192 *acc)
{
    ptrdiff_t pm = (ptrdiff_t)m, pn = (ptrdiff_t)n;
    int64_t d = 0;
    size_t dummy = 0;
    for (ptrdiff_t t = 1; t <= pm; t++)
        d += c_refl(c, n, t) - c_refl(c, n, t - pm);
    for (ptrdiff_t i = 1; i < pm; i++) { /* the left edge: reflected samples */
        acc_sq(acc, d);
        d += c_refl(c, n, i + pm) - 2 * c_refl(c, n, i) + c_refl(c, n, i - pm);
    }
    if (interior)
        sum192_merge(acc, interior);
    else
        totdev_mid(c, n, m, amax, d, acc);
    d = csum(c, n - m, n, &dummy) - csum(c, n - 2 * m, n - m, &dummy); /* D_{n-m} */
    for (ptrdiff_t i = pn - pm; i + 1 < pn; i++) {                     /* the right edge */
        d += c_refl(c, n, i + pm) - 2 * c_refl(c, n, i) + c_refl(c, n, i - pm);
        acc_sq(acc, d);
    }
    return n - 1;
}

/* An exact 192-bit sum as a long double (relative error <= 2^-64). */
static long double sum192_ld(const struct avar_sum192 *a)
{
    return ldexpl((long double)a->hi, 128) + ldexpl((long double)(uint64_t)(a->lo >> 64), 64) +
           (long double)(uint64_t)a->lo;
}

/*
 * Theo1's inner sum for lag d: sum_{i < N-m} (P_i + P_{i+m} - P_{i+h-d} - P_{i+h+d})^2, with
 * h = m / 2 and P the integer phase (n + 1 points); |term| <= m max|c|, so 64-bit squares
 * in a 128-bit sum while that is below 2^31, else 128-bit squares into 192 bits.
 */
static void theo1_lag(const int64_t *p, size_t n, size_t m, size_t d, int64_t amax,
                      struct avar_sum192 *acc)
{
    size_t h = m / 2, terms = n + 1 - m;
    const int64_t *a = p + h - d, *b = p + h + d, *e = p + m;
    if ((u128)m * (u128)amax < ((u128)1 << 31)) {
        u128 s = 0;
        for (size_t i = 0; i < terms; i++) {
            int64_t v = p[i] + e[i] - a[i] - b[i];
            s += (uint64_t)(v * v);
        }
        avar_sum192_add(acc, s);
        return;
    }
    for (size_t i = 0; i < terms; i++)
        acc_sq(acc, p[i] + e[i] - a[i] - b[i]);
}

/* Theo1 of the integer phase: sum_d S_d / (h - d), in long double (compensated). */
static long double theo1_counts(const int64_t *p, size_t n, size_t m, int64_t amax)
{
    long double s = 0.0L, comp = 0.0L;
    for (size_t d = 0; d < m / 2; d++) {
        struct avar_sum192 acc = {0, 0};
        theo1_lag(p, n, m, d, amax, &acc);
        long double v = sum192_ld(&acc) / (long double)(m / 2 - d), t = s + v;
        comp += fabsl(s) >= fabsl(v) ? (s - t) + v : (v - t) + s;
        s = t;
    }
    return s + comp;
}

/* The exact sum of squares, scaled to the kind's variance and rounded once (TDEV: see h). */
static double counts_value(enum dev_kind kind, const struct avar_sum192 *acc, uint64_t m,
                           uint64_t terms, double lsb, double tau0)
{
    uint64_t s[3] = {(uint64_t)acc->lo, (uint64_t)(acc->lo >> 64), acc->hi};
    double p = lsb * tau0;
    switch (kind) {
    case DEV_MDEV:
        return avar_counts_value(s, m * m, terms, lsb);
    case DEV_HDEV:
    case DEV_OHDEV:
        return avar_counts_value(s, m, 3 * terms, lsb);
    case DEV_TDEV:
        if (isfinite(p) && p >= DBL_MIN && fma(lsb, tau0, -p) == 0.0)
            return avar_counts_value(s, m, 3 * terms, p);
        return (double)((long double)avar_counts_value(s, m, 3 * terms, lsb) * tau0 * tau0);
    default:
        return avar_counts_value(s, m, terms, lsb);
    }
}

/* A counts record and what one scan found. */
struct crec {
    const int16_t *c;
    size_t n;
    double lsb, tau0;
    int64_t amax;     /* largest |c| */
    bool lost;        /* a sample is AVAR_MISSING */
    const int64_t *p; /* THEO1: the integer phase, else NULL */
};

/* The exact sums of squares of @kind at @m: @acc, and the terms used. */
static uint64_t counts_sums(enum dev_kind kind, const struct crec *r, size_t m,
                            struct avar_sum192 *acc)
{
    if (kind == DEV_HDEV)
        return hdev_counts(r->c, r->n, m, r->lost, acc);
    if (kind == DEV_TOTDEV)
        return totdev_counts(r->c, r->n, m, r->amax, NULL, acc);
    bool mdev = kind != DEV_OHDEV;
    if (r->lost)
        return third_counts(r->c, r->n, m, mdev, acc);
    struct third t;
    third_clean(r->c, r->n, m, r->amax, mdev, &t);
    *acc = mdev ? t.as : t.ah;
    return r->n + (mdev ? 2 : 1) - 3 * m;
}

/* One point of a kind other than ADEV, OADEV (those go to avar_counts()). */
static int counts_point(enum dev_kind kind, const struct crec *r, uint64_t m, struct dev_point *out)
{
    struct avar_sum192 acc = {0, 0};
    *out = dev_make_point(kind, m, r->tau0, 0, NAN);
    if (!dev_m_ok(kind, m, r->n))
        return 0;
    if ((kind == DEV_MDEV || kind == DEV_TDEV) && (u128)2 * m * m * (u128)r->amax >= (u128)1 << 63)
        return -ERANGE;
    if (kind == DEV_THEO1) {
        long double v = theo1_counts(r->p, r->n, (size_t)m, r->amax) * (long double)r->lsb *
                        (long double)r->lsb;
        uint64_t t = r->n + 1 - m;
        *out = dev_make_point(kind, m, r->tau0, t, (double)(v / dev_kind_den(kind, m, t)));
        return 0;
    }
    uint64_t used = counts_sums(kind, r, (size_t)m, &acc);
    *out =
        dev_make_point(kind, m, r->tau0, used, counts_value(kind, &acc, m, used, r->lsb, r->tau0));
    return 0;
}

/* ADEV, OADEV: analysis/avar.c's exact kernels. */
static int counts_allan(enum dev_kind kind, const int16_t *c, size_t n, double lsb, double tau0,
                        const uint64_t *m, size_t nm, struct dev_point *out)
{
    struct avar_point *ap = malloc((nm ? nm : 1) * sizeof(*ap));
    if (!ap)
        return -ENOMEM;
    enum avar_estimator est = kind == DEV_ADEV ? AVAR_NON_OVERLAPPING : AVAR_OVERLAPPING;
    /* a dense OADEV grid (a table at --taus all): every m at once, bit for bit (avarall.h) */
    int err = est == AVAR_OVERLAPPING && avarall_faster(n, m, nm)
                  ? avarall_counts(c, n, lsb, tau0, m, nm, ap)
                  : avar_counts(c, n, lsb, tau0, est, m, nm, ap);
    for (size_t i = 0; !err && i < nm; i++)
        out[i] = dev_make_point(kind, m[i], tau0, ap[i].clusters, ap[i].avar);
    free(ap);
    return err;
}

/* The integer phase P_k = sum_{i<k} c_i, k = 0 .. n (THEO1's workspace). */
static int64_t *counts_phase(const int16_t *c, size_t n)
{
    int64_t *p = malloc((n + 1) * sizeof(*p));
    if (!p)
        return NULL;
    p[0] = 0;
    for (size_t i = 0; i < n; i++)
        p[i + 1] = p[i] + c[i];
    return p;
}

int dev_counts(enum dev_kind kind, const int16_t *c, size_t n, double lsb, double tau0,
               const uint64_t *m, size_t nm, struct dev_point *out)
{
    int err = dev_check_args(kind, n, c, tau0, m, nm, out);
    if (err || !isfinite(lsb) || lsb <= 0.0)
        return err ? err : -EINVAL;
    if (kind == DEV_ADEV || kind == DEV_OADEV)
        return counts_allan(kind, c, n, lsb, tau0, m, nm, out);
    struct crec r = {c, n, lsb, tau0, 0, false, NULL};
    r.amax = cscan(c, n, &r.lost);
    if (r.lost && (kind == DEV_TOTDEV || kind == DEV_THEO1))
        return -EDOM;
    int64_t *p = NULL;
    if (kind == DEV_THEO1 && nm > 0 && !(p = counts_phase(c, n)))
        return -ENOMEM;
    r.p = p;
    for (size_t i = 0; !err && i < nm; i++)
        err = counts_point(kind, &r, m[i], &out[i]);
    free(p);
    return err;
}

/* ---- several kinds at once ---- */

static int many_check(const enum dev_kind *kinds, size_t nk, const struct crec *r)
{
    if (nk > 0 && !kinds)
        return -EINVAL;
    for (size_t k = 0; k < nk; k++) {
        if ((unsigned)kinds[k] >= DEV_KINDS)
            return -EINVAL;
        if (r->lost && (kinds[k] == DEV_TOTDEV || kinds[k] == DEV_THEO1))
            return -EDOM;
    }
    return 0;
}

/*
 * Whether @k at @m takes the shared pass (clean record; S only when it is bounded): MDEV,
 * TDEV, OHDEV, and TOTDEV's interior when @third (one of those three is asked for). OADEV
 * stays with avar_counts() (its SIMD kernel is faster than the scalar pass).
 */
static bool shared_pass(enum dev_kind k, const struct crec *r, uint64_t m, bool want_s, bool third)
{
    if (r->lost || !dev_m_ok(k, m, r->n) || 3 * m > r->n + 1)
        return false;
    if (k == DEV_MDEV || k == DEV_TDEV)
        return want_s;
    return k == DEV_OHDEV || (k == DEV_TOTDEV && third);
}

/* A point from the shared pass @t at m[i]. */
static struct dev_point shared_point(enum dev_kind kind, const struct crec *r, uint64_t m,
                                     const struct third *t)
{
    struct avar_sum192 tot = {0, 0};
    const struct avar_sum192 *acc = &t->as;
    uint64_t terms = r->n + 2 - 3 * m;
    if (kind == DEV_OHDEV)
        acc = &t->ah, terms = r->n + 1 - 3 * m;
    if (kind == DEV_TOTDEV) {
        terms = totdev_counts(r->c, r->n, (size_t)m, r->amax, &t->ad, &tot);
        acc = &tot;
    }
    return dev_make_point(kind, m, r->tau0, terms,
                          counts_value(kind, acc, m, terms, r->lsb, r->tau0));
}

/* All the kinds at one m; MDEV, TDEV, OHDEV (and TOTDEV's interior) from one pass. */
static int many_at(const enum dev_kind *kinds, size_t nk, const struct crec *r, bool want_s,
                   const uint64_t *m, size_t nm, size_t i, struct dev_point *out)
{
    struct third t;
    bool have = false, third = false;
    int err = 0;
    for (size_t k = 0; k < nk; k++)
        third = third || kinds[k] == DEV_OHDEV ||
                ((kinds[k] == DEV_MDEV || kinds[k] == DEV_TDEV) && want_s);
    for (size_t k = 0; !err && k < nk; k++) {
        enum dev_kind kind = kinds[k];
        struct dev_point *o = &out[k * nm + i];
        if (shared_pass(kind, r, m[i], want_s, third)) {
            if (!have)
                third_clean(r->c, r->n, (size_t)m[i], r->amax, want_s, &t);
            have = true;
            *o = shared_point(kind, r, m[i], &t);
        } else if (kind == DEV_ADEV || kind == DEV_OADEV) {
            err = counts_allan(kind, r->c, r->n, r->lsb, r->tau0, &m[i], 1, o);
        } else {
            err = counts_point(kind, r, m[i], o);
        }
    }
    return err;
}

int dev_counts_many(const enum dev_kind *kinds, size_t nk, const int16_t *c, size_t n, double lsb,
                    double tau0, const uint64_t *m, size_t nm, struct dev_point *out)
{
    int err = dev_check_args(DEV_ADEV, n, c, tau0, m, nm, out);
    if (err || !isfinite(lsb) || lsb <= 0.0)
        return err ? err : -EINVAL;
    struct crec r = {c, n, lsb, tau0, 0, false, NULL};
    r.amax = cscan(c, n, &r.lost);
    if ((err = many_check(kinds, nk, &r)))
        return err;
    bool want_s = false, theo = false;
    for (size_t k = 0; k < nk; k++) {
        want_s = want_s || kinds[k] == DEV_MDEV || kinds[k] == DEV_TDEV;
        theo = theo || kinds[k] == DEV_THEO1;
    }
    int64_t *p = NULL;
    if (theo && nm > 0 && !(p = counts_phase(c, n)))
        return -ENOMEM;
    r.p = p;
    for (size_t i = 0; !err && i < nm; i++) {
        bool s_ok = (u128)2 * m[i] * m[i] * (u128)r.amax < (u128)1 << 63;
        err = many_at(kinds, nk, &r, want_s && s_ok, m, nm, i, out);
    }
    free(p);
    return err;
}

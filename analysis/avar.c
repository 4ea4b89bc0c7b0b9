/*
 * avar.c - Allan variance (overlapping and non-overlapping) of counts, rates and phases.
 *
 * Counts: the second difference D_k = sum c[k+m .. k+2m) - sum c[k .. k+m) is an integer,
 * updated in O(1) per step, D_{k+1} = D_k + c[k+2m] - 2 c[k+m] + c[k]; its square is added
 * exactly to a 192-bit sum (unsigned __int128 plus a 64-bit carry word). |c| <= 32767, so
 * |D| <= 65534 m < 2^56 and D^2 < 2^112 for any array that fits in memory (n < 2^47).
 * When |D| <= 2 max|c| m < 2^32 the squares are 64-bit and go into a 128-bit block sum (one
 * multiply, add and add-with-carry per cluster); larger m use 128-bit squares in blocks of
 * 2^16 (< 2^128); each block then goes into the 192-bit sum. When every |c| <= 8191 (the
 * ADIS16250's 14-bit words) an SSE2 kernel takes 256 clusters at a time, exactly; on a CPU
 * with AVX2 (checked at run time) two such blocks go at once, one per 128-bit half (the same
 * integers, about 1.6x faster): avar_simd.c, which also holds the SSE2 scans. The result
 * is the exact rational lsb^2 sum D^2 / (2 m^2 C) (lsb^2 the exact square of the double lsb)
 * rounded once to the nearest double: an integer division to 56 bits plus a sticky bit, once per
 * tau (avar_counts_value).
 *
 * Lost samples (AVAR_MISSING, or a non-finite rate/phase) count as 0 in the running sums,
 * and the clusters whose span holds one are skipped: the number of lost samples inside the
 * window is kept incrementally (the linear recurrence stays exact for the clean clusters).
 *
 * Rates: the same recurrence in long double, compensated (Kahan-Babuska-Neumaier: the exact
 * rounding error of every addition, obtained branch-free by Knuth's TwoSum, is carried in
 * a second word), and the squares summed the same way.
 *
 * References: D. W. Allan, "Statistics of atomic frequency standards", Proc. IEEE 54 (1966);
 * W. J. Riley, NIST SP 1065 "Handbook of Frequency Stability Analysis" (2008), sec. 5.2;
 * IEEE Std 952-1997 annex C (gyro Allan variance); A. Neumaier, ZAMM 54 (1974) 39-51;
 * D. E. Knuth, TAOCP vol. 2, 4.2.2 (TwoSum).
 */
#include "analysis/avar.h"
#include "analysis/avar_simd.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>

typedef avar_u128 u128;

/* Compensated long-double sum: the value is s + c. */
struct ksum {
    long double s;
    long double c;
};

#define U128_BLOCK ((size_t)1 << 16) /* 2^16 squares < 2^112 each stay below 2^128 */

static inline void ksum_add(struct ksum *k, long double x)
{
    long double t = k->s + x;
    long double bp = t - k->s;
    k->c += (k->s - (t - bp)) + (x - bp);
    k->s = t;
}

static inline long double ksum_value(const struct ksum *k)
{
    return k->s + k->c;
}

uint64_t avar_default_m_max(uint64_t n, enum avar_estimator est)
{
    return est == AVAR_NON_OVERLAPPING ? n / 2 : n / 4;
}

/* Append @v to @m (if room) and return the new count. */
static size_t grid_put(uint64_t *m, size_t cap, size_t count, uint64_t v)
{
    if (m && count < cap)
        m[count] = v;
    return count + 1;
}

static size_t grid_octave(uint64_t m_max, uint64_t *m, size_t cap)
{
    size_t count = 0;
    for (uint64_t v = 1; v <= m_max; v *= 2) {
        count = grid_put(m, cap, count, v);
        if (v > m_max / 2)
            break;
    }
    return count;
}

static size_t grid_decade(uint64_t m_max, uint64_t *m, size_t cap)
{
    static const uint64_t mant[3] = {1, 2, 4}; /* Stable32's and allantools' decade */
    size_t count = 0;
    for (uint64_t p = 1;; p *= 10) {
        for (int i = 0; i < 3; i++) {
            if (mant[i] > m_max / p)
                return count;
            count = grid_put(m, cap, count, mant[i] * p);
        }
        if (p > m_max / 10)
            return count;
    }
}

static size_t grid_per_decade(unsigned k, uint64_t m_max, uint64_t *m, size_t cap)
{
    size_t count = 0;
    uint64_t last = 0;
    for (unsigned i = 0;; i++) {
        double v = round(pow(10.0, (double)i / (double)k));
        if (v >= 18446744073709551616.0 || v > (double)m_max)
            return count;
        uint64_t u = (uint64_t)v;
        if (u > m_max)
            return count;
        if (u > last)
            count = grid_put(m, cap, count, u);
        last = u > last ? u : last;
    }
}

size_t avar_grid(enum avar_grid_kind kind, unsigned per_decade, uint64_t m_max, uint64_t *m,
                 size_t cap)
{
    if (m_max == 0)
        return 0;
    switch (kind) {
    case AVAR_GRID_OCTAVE:
        return grid_octave(m_max, m, cap);
    case AVAR_GRID_DECADE:
        return grid_decade(m_max, m, cap);
    case AVAR_GRID_PER_DECADE:
        if (per_decade < 1 || per_decade > 1000)
            return 0;
        return grid_per_decade(per_decade, m_max, m, cap);
    case AVAR_GRID_ALL:
        for (size_t i = 0; m && i < cap && i < m_max; i++)
            m[i] = i + 1;
        return (size_t)m_max;
    }
    return 0;
}

/* ---- common argument checks and the final point ---- */

static int check_common(size_t n, const void *x, double tau0, enum avar_estimator est,
                        const uint64_t *m, size_t nm, const struct avar_point *out)
{
    if ((n > 0 && !x) || (nm > 0 && (!m || !out)))
        return -EINVAL;
    if (!isfinite(tau0) || tau0 <= 0.0)
        return -EINVAL;
    if (est != AVAR_OVERLAPPING && est != AVAR_NON_OVERLAPPING)
        return -EINVAL;
    for (size_t i = 0; i < nm; i++) {
        if (m[i] == 0)
            return -EINVAL;
    }
    return 0;
}

/* The point for cluster size @m: AVAR = sum / (2 m^2 C) * scale (rates and phases). */
static struct avar_point make_point(uint64_t m, double tau0, uint64_t clusters, long double sum,
                                    long double scale)
{
    struct avar_point p = {m, (double)m * tau0, clusters, NAN};
    if (clusters > 0) {
        long double den = 2.0L * (long double)m * (long double)m * (long double)clusters;
        p.avar = (double)(sum / den * scale);
    }
    return p;
}

/* ---- counts: the exact quotient, rounded once ---- */

/*
 * Little-endian 64-bit limbs, BN_LIMBS of them. The largest number avar_counts_value()
 * forms is below 2^300: S M^2 < 2^298, and the shifted divisor times 2^56 has at most
 * max(193, 298 - 55) + 56 = 299 bits.
 */
#define BN_LIMBS 5

struct bn {
    uint64_t w[BN_LIMBS];
};

static int bn_bitlen(const struct bn *a)
{
    for (int i = BN_LIMBS - 1; i >= 0; i--) {
        if (a->w[i])
            return 64 * i + 64 - __builtin_clzll(a->w[i]);
    }
    return 0;
}

/* a * b, the product known to fit (schoolbook, 128-bit partial products). */
static struct bn bn_mul(const struct bn *a, const struct bn *b)
{
    struct bn r = {{0}};
    for (int i = 0; i < BN_LIMBS; i++) {
        u128 carry = 0;
        if (!a->w[i])
            continue;
        for (int j = 0; i + j < BN_LIMBS; j++) {
            u128 t = (u128)a->w[i] * b->w[j] + r.w[i + j] + carry;
            r.w[i + j] = (uint64_t)t;
            carry = t >> 64;
        }
    }
    return r;
}

/* a << k, 0 <= k, the result known to fit. */
static struct bn bn_shl(const struct bn *a, int k)
{
    struct bn r = {{0}};
    int q = k / 64, b = k % 64;
    for (int i = BN_LIMBS - 1; i >= q; i--) {
        uint64_t hi = a->w[i - q] << b;
        uint64_t lo = (b && i - q > 0) ? a->w[i - q - 1] >> (64 - b) : 0;
        r.w[i] = hi | lo;
    }
    return r;
}

static void bn_shr1(struct bn *a)
{
    for (int i = 0; i < BN_LIMBS; i++)
        a->w[i] = (a->w[i] >> 1) | (i + 1 < BN_LIMBS ? a->w[i + 1] << 63 : 0);
}

/* a -= b if a >= b; returns whether it did. */
static bool bn_sub_if_ge(struct bn *a, const struct bn *b)
{
    for (int i = BN_LIMBS - 1; i >= 0; i--) {
        if (a->w[i] != b->w[i]) {
            if (a->w[i] < b->w[i])
                return false;
            break;
        }
    }
    uint64_t borrow = 0;
    for (int i = 0; i < BN_LIMBS; i++) {
        uint64_t x = a->w[i], y = b->w[i];
        uint64_t d = x - y - borrow;
        borrow = (x < y) || (x - y < borrow);
        a->w[i] = d;
    }
    return true;
}

static bool bn_is_zero(const struct bn *a)
{
    uint64_t o = 0;
    for (int i = 0; i < BN_LIMBS; i++)
        o |= a->w[i];
    return o == 0;
}

/*
 * S lsb^2 / (2 m^2 C) rounded to nearest double (ties to even), lsb^2 the exact square:
 * lsb = M 2^(e - 53) (M < 2^53 an integer, frexp), so the value is
 *   N / D * 2^(2e - 106),  N = S M^2 (< 2^298),  D = 2 m^2 C (< 2^193).
 * With k = 55 - (bitlen N - bitlen D), the quotient q = floor(N 2^k / D) lies in
 * [2^54, 2^56) (N shifted left when k > 0, D when k < 0); 57 steps of restoring binary
 * division give it and the remainder (sticky: non-zero when the quotient is inexact).
 * The value is (q + frac) 2^E, E = 2e - 106 - k; the s >= 2 low bits of q that fall below
 * the result's ulp (2 or 3 for a normal result, more when it is subnormal) and the sticky
 * bit decide the rounding, and ldexp of the rounded integer (< 2^53, or 2^53 after a carry)
 * is then exact, or +Inf when the rounded value is 2^1024 or more (round-to-nearest
 * overflow: lsb near DBL_MAX; no physical lsb gets there).
 */
double avar_counts_value(const uint64_t s[3], uint64_t m, uint64_t clusters, double lsb)
{
    if (m == 0 || clusters == 0 || !isfinite(lsb) || lsb <= 0.0)
        return NAN;
    if ((s[0] | s[1] | s[2]) == 0)
        return 0.0;
    int e;
    double f = frexp(lsb, &e);
    uint64_t ml = (uint64_t)ldexp(f, 53); /* exact: f has at most 53 significant bits */
    u128 ml2 = (u128)ml * ml;
    struct bn sn = {{s[0], s[1], s[2]}}, l2 = {{(uint64_t)ml2, (uint64_t)(ml2 >> 64)}};
    u128 mm = (u128)m * m;
    struct bn bm = {{(uint64_t)mm, (uint64_t)(mm >> 64)}}, bc = {{clusters}};
    struct bn num = bn_mul(&sn, &l2), den = bn_mul(&bm, &bc);
    den = bn_shl(&den, 1);
    int k = 55 - (bn_bitlen(&num) - bn_bitlen(&den));
    if (k > 0)
        num = bn_shl(&num, k);
    else
        den = bn_shl(&den, -k);
    struct bn sub = bn_shl(&den, 56);
    uint64_t q = 0;
    for (int i = 56; i >= 0; i--) {
        if (bn_sub_if_ge(&num, &sub))
            q |= (uint64_t)1 << i;
        bn_shr1(&sub);
    }
    bool sticky = !bn_is_zero(&num);
    int exp2 = 2 * e - 106 - k;
    int len = 64 - __builtin_clzll(q); /* 55 or 56 */
    int lead = len - 1 + exp2;         /* the value is in [2^lead, 2^(lead+1)) */
    int ulp = lead >= -1022 ? lead - 52 : -1074;
    int sh = ulp - exp2; /* >= 2 */
    if (sh > len)        /* value < 2^(ulp-1): below half the smallest subnormal */
        return 0.0;
    uint64_t r = q >> sh, rem = q & (((uint64_t)1 << sh) - 1), half = (uint64_t)1 << (sh - 1);
    if (rem > half || (rem == half && (sticky || (r & 1))))
        r++;
    return ldexp((double)r, ulp);
}

/* ---- counts ---- */

static inline int64_t cval(int16_t v)
{
    return v == AVAR_MISSING ? 0 : (int64_t)v;
}

static inline size_t cmiss(int16_t v)
{
    return v == AVAR_MISSING;
}

/* Largest |c| of the samples; *missing tells whether any sample is lost (the minimum). */
static int64_t counts_scan(const int16_t *c, size_t n, bool *missing)
{
    int32_t lo = 0, hi = 0;
    size_t i = 0;
    avar_simd_minmax(c, n, &i, &lo, &hi);
    for (; i < n; i++) {
        lo = c[i] < lo ? c[i] : lo;
        hi = c[i] > hi ? c[i] : hi;
    }
    *missing = lo == AVAR_MISSING;
    return -lo > hi ? -lo : hi;
}

/* Sum of c[a..b) (lost samples as 0). */
static int64_t counts_sum(const int16_t *c, size_t a, size_t b)
{
    int64_t s = 0;
    for (size_t i = a; i < b; i++)
        s += cval(c[i]);
    return s;
}

/* Sum of c[a..b), no lost sample in it. */
static int64_t counts_sum_clean(const int16_t *c, size_t a, size_t b)
{
    int64_t s = avar_simd_sum(c, &a, b);
    for (size_t i = a; i < b; i++)
        s += c[i];
    return s;
}

static inline int64_t counts_step(const int16_t *c, size_t k, size_t m)
{
    return (int64_t)c[k + 2 * m] - 2 * (int64_t)c[k + m] + (int64_t)c[k];
}

static inline u128 square128(int64_t d)
{
    uint64_t u = d < 0 ? (uint64_t)0 - (uint64_t)d : (uint64_t)d;
    return (u128)u * u;
}

/*
 * Overlapping, no lost sample, steps k0 <= k < nc - 1 from D = *d (= D_{k0}): adds
 * D_{k0+1}^2 .. D_{nc-1}^2. With |D| <= @bound < 2^32 the squares are 64-bit and their
 * 128-bit sum cannot wrap (fewer than 2^64 of them); otherwise 128-bit squares in blocks of
 * 2^16 (each < 2^112, so a block stays below 2^128).
 */
static void ovl_scalar(const int16_t *c, size_t m, size_t k0, size_t nc, uint64_t bound, int64_t *d,
                       struct avar_sum192 *acc)
{
    int64_t v = *d;
    size_t k = k0;
    while (k + 1 < nc) {
        size_t end = nc - 1 - k > U128_BLOCK ? k + U128_BLOCK : nc - 1;
        u128 a = 0;
        if (bound < ((uint64_t)1 << 32)) {
            for (; k < end; k++) {
                v += counts_step(c, k, m);
                a += (uint64_t)v * (uint64_t)v;
            }
        } else {
            for (; k < end; k++) {
                v += counts_step(c, k, m);
                a += square128(v);
            }
        }
        avar_sum192_add(acc, a);
    }
    *d = v;
}

/* Overlapping, no lost sample: D_0^2, then the SSE2 blocks if they apply, then scalar. */
static void ovl_clean(const int16_t *c, size_t m, size_t nc, int64_t amax, struct avar_sum192 *acc)
{
    int64_t d = counts_sum_clean(c, m, 2 * m) - counts_sum_clean(c, 0, m);
    avar_sum192_add(acc, square128(d));
    size_t k = avar_simd_ovl(c, m, nc, amax, &d, acc);
    ovl_scalar(c, m, k, nc, 2 * (uint64_t)amax * m, &d, acc);
}

/* Overlapping with lost samples: the window [k, k+2m) must hold none. */
static uint64_t ovl_lost(const int16_t *c, size_t m, size_t nc, struct avar_sum192 *acc)
{
    int64_t d = counts_sum(c, m, 2 * m) - counts_sum(c, 0, m);
    size_t lost = 0;
    uint64_t used = 0;
    for (size_t i = 0; i < 2 * m; i++)
        lost += cmiss(c[i]);
    for (size_t k = 0;; k++) {
        if (lost == 0) {
            avar_sum192_add(acc, square128(d));
            used++;
        }
        if (k + 1 == nc)
            break;
        d += cval(c[k + 2 * m]) - 2 * cval(c[k + m]) + cval(c[k]);
        lost += cmiss(c[k + 2 * m]);
        lost -= cmiss(c[k]);
    }
    return used;
}

/* Sum of the block c[a..b) and (when the record has lost samples) how many it holds. */
static int64_t block_sum(const int16_t *c, size_t a, size_t b, bool missing, size_t *lost)
{
    *lost = 0;
    if (!missing)
        return counts_sum_clean(c, a, b);
    for (size_t i = a; i < b; i++)
        *lost += cmiss(c[i]);
    return counts_sum(c, a, b);
}

/* Non-overlapping: block sums B_j over [jm, (j+1)m), D = B_{j+1} - B_j. */
static uint64_t novl_counts(const int16_t *c, size_t n, size_t m, bool missing,
                            struct avar_sum192 *acc)
{
    size_t nb = n / m, prev_lost = 0;
    uint64_t used = 0;
    int64_t prev = block_sum(c, 0, m, missing, &prev_lost);
    for (size_t j = 1; j < nb; j++) {
        size_t cur_lost = 0;
        int64_t cur = block_sum(c, j * m, (j + 1) * m, missing, &cur_lost);
        if (prev_lost == 0 && cur_lost == 0) {
            avar_sum192_add(acc, square128(cur - prev));
            used++;
        }
        prev = cur;
        prev_lost = cur_lost;
    }
    return used;
}

/* Sum of D^2 over the usable clusters of cluster size @m (m <= n / 2). */
static uint64_t counts_one(const int16_t *c, size_t n, size_t m, enum avar_estimator est,
                           int64_t amax, bool missing, struct avar_sum192 *acc)
{
    size_t nc = n - 2 * m + 1;
    if (est == AVAR_NON_OVERLAPPING)
        return novl_counts(c, n, m, missing, acc);
    if (missing)
        return ovl_lost(c, m, nc, acc);
    ovl_clean(c, m, nc, amax, acc);
    return nc;
}

int avar_counts(const int16_t *c, size_t n, double lsb, double tau0, enum avar_estimator est,
                const uint64_t *m, size_t nm, struct avar_point *out)
{
    int err = check_common(n, c, tau0, est, m, nm, out);
    if (err)
        return err;
    if (!isfinite(lsb) || lsb <= 0.0)
        return -EINVAL;
    bool missing = false;
    int64_t amax = counts_scan(c, n, &missing);
    for (size_t i = 0; i < nm; i++) {
        struct avar_sum192 acc = {0, 0};
        uint64_t used = 0;
        if (m[i] <= n / 2)
            used = counts_one(c, n, (size_t)m[i], est, amax, missing, &acc);
        uint64_t w[3] = {(uint64_t)acc.lo, (uint64_t)(acc.lo >> 64), acc.hi};
        struct avar_point p = {m[i], (double)m[i] * tau0, used, NAN};
        if (used > 0)
            p.avar = avar_counts_value(w, m[i], used, lsb);
        out[i] = p;
    }
    return 0;
}

void avar_sum_squares(const int64_t *d, size_t n, uint64_t w[3])
{
    struct avar_sum192 acc = {0, 0};
    if (!w)
        return;
    for (size_t i = 0; d && i < n; i++)
        avar_sum192_add(&acc, square128(d[i]));
    w[0] = (uint64_t)acc.lo;
    w[1] = (uint64_t)(acc.lo >> 64);
    w[2] = acc.hi;
}

/* ---- real-valued rates ---- */

static inline long double rval(double v)
{
    return isfinite(v) ? (long double)v : 0.0L;
}

static inline size_t rmiss(double v)
{
    return isfinite(v) ? (size_t)0 : (size_t)1;
}

static long double rate_sum(const double *y, size_t a, size_t b, size_t *lost)
{
    struct ksum s = {0, 0};
    for (size_t i = a; i < b; i++) {
        ksum_add(&s, rval(y[i]));
        *lost += rmiss(y[i]);
    }
    return ksum_value(&s);
}

/* Overlapping rate clusters: compensated recurrence for D, lost-sample window count. */
static uint64_t ovl_rate(const double *y, size_t n, size_t m, struct ksum *sq)
{
    size_t nc = n - 2 * m + 1, lost = 0;
    uint64_t used = 0;
    struct ksum d = {0, 0};
    ksum_add(&d, rate_sum(y, m, 2 * m, &lost));
    ksum_add(&d, -rate_sum(y, 0, m, &lost));
    for (size_t k = 0;; k++) {
        if (lost == 0) {
            long double v = ksum_value(&d);
            ksum_add(sq, v * v);
            used++;
        }
        if (k + 1 == nc)
            break;
        ksum_add(&d, rval(y[k + 2 * m]));
        ksum_add(&d, -2.0L * rval(y[k + m]));
        ksum_add(&d, rval(y[k]));
        lost += rmiss(y[k + 2 * m]);
        lost -= rmiss(y[k]);
    }
    return used;
}

static uint64_t novl_rate(const double *y, size_t n, size_t m, struct ksum *sq)
{
    size_t nb = n / m, prev_lost = 0;
    uint64_t used = 0;
    long double prev = rate_sum(y, 0, m, &prev_lost);
    for (size_t j = 1; j < nb; j++) {
        size_t cur_lost = 0;
        long double cur = rate_sum(y, j * m, (j + 1) * m, &cur_lost);
        if (prev_lost == 0 && cur_lost == 0) {
            ksum_add(sq, (cur - prev) * (cur - prev));
            used++;
        }
        prev = cur;
        prev_lost = cur_lost;
    }
    return used;
}

int avar_rate(const double *y, size_t n, double tau0, enum avar_estimator est, const uint64_t *m,
              size_t nm, struct avar_point *out)
{
    int err = check_common(n, y, tau0, est, m, nm, out);
    if (err)
        return err;
    for (size_t i = 0; i < nm; i++) {
        struct ksum sq = {0, 0};
        uint64_t used = 0;
        if (m[i] <= n / 2 && est == AVAR_NON_OVERLAPPING)
            used = novl_rate(y, n, (size_t)m[i], &sq);
        else if (m[i] <= n / 2)
            used = ovl_rate(y, n, (size_t)m[i], &sq);
        out[i] = make_point(m[i], tau0, used, ksum_value(&sq), 1.0L);
    }
    return 0;
}

/* ---- phase ---- */

/* Sum of squared second differences of phase at lag @m, stride @stride (m or 1). */
static uint64_t phase_one(const double *x, size_t n, size_t m, size_t stride, struct ksum *sq)
{
    uint64_t used = 0;
    for (size_t k = 0; k + 2 * m < n; k += stride) {
        double a = x[k], b = x[k + m], e = x[k + 2 * m];
        if (!isfinite(a) || !isfinite(b) || !isfinite(e))
            continue;
        long double z = (long double)e - 2.0L * (long double)b + (long double)a;
        ksum_add(sq, z * z);
        used++;
    }
    return used;
}

int avar_phase(const double *x, size_t n, double tau0, enum avar_estimator est, const uint64_t *m,
               size_t nm, struct avar_point *out)
{
    int err = check_common(n, x, tau0, est, m, nm, out);
    if (err)
        return err;
    long double scale = 1.0L / ((long double)tau0 * (long double)tau0);
    for (size_t i = 0; i < nm; i++) {
        struct ksum sq = {0, 0};
        uint64_t used = 0;
        if (n > 0 && m[i] <= (n - 1) / 2) {
            size_t mi = (size_t)m[i];
            used = phase_one(x, n, mi, est == AVAR_NON_OVERLAPPING ? mi : 1, &sq);
        }
        out[i] = make_point(m[i], tau0, used, ksum_value(&sq), scale);
    }
    return 0;
}

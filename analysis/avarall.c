/*
 * avarall.c - overlapping AVAR numerators at every m at once (avarall.h): exact integer
 * phase S, its autocorrelation by NTT over two 62-bit primes (CRT to 124 bits), the head
 * and tail triangles by dyadic tiling, assembled per m in 128-bit integers.
 */
#include "analysis/avarall.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

__extension__ typedef unsigned __int128 u128;
__extension__ typedef __int128 i128;

/* ---- arithmetic modulo a prime p < 2^62 (Montgomery, R = 2^64) ---- */

struct mod {
    uint64_t p, pinv;   /* pinv = -p^-1 mod 2^64 */
    uint64_t r2;        /* R^2 mod p */
    uint64_t g;         /* a generator of the multiplicative group */
    uint64_t *rt, *irt; /* rt[len + j] = w_{2 len}^j (Montgomery form), len < lmax */
    size_t lmax;
};

/* p = k 2^32 + 1 with generator g (checked in test_avarall). */
static const uint64_t primes[AVARALL_NPRIMES][2] = {
    {4611685941117976577ULL, 3},
    {4611685692009873409ULL, 19},
};

const uint64_t *avarall_prime(int i)
{
    return i >= 0 && i < AVARALL_NPRIMES ? primes[i] : NULL;
}

static inline uint64_t redc(const struct mod *md, u128 t)
{
    uint64_t q = (uint64_t)t * md->pinv;
    uint64_t u = (uint64_t)((t + (u128)q * md->p) >> 64);
    return u >= md->p ? u - md->p : u;
}

static inline uint64_t mmul(const struct mod *md, uint64_t a, uint64_t b)
{
    return redc(md, (u128)a * b);
}

static inline uint64_t madd(uint64_t a, uint64_t b, uint64_t p)
{
    uint64_t s = a + b;
    return s >= p ? s - p : s;
}

static inline uint64_t msub(uint64_t a, uint64_t b, uint64_t p)
{
    return a >= b ? a - b : a + p - b;
}

static uint64_t to_mont(const struct mod *md, uint64_t a)
{
    return mmul(md, a, md->r2);
}

static uint64_t mpow(const struct mod *md, uint64_t am, uint64_t e)
{
    uint64_t r = to_mont(md, 1);
    for (; e; e >>= 1, am = mmul(md, am, am))
        if (e & 1)
            r = mmul(md, r, am);
    return r;
}

/* Twiddles up to transforms of @lmax points (a power of two). */
static int mod_init(struct mod *md, int which, size_t lmax)
{
    memset(md, 0, sizeof *md);
    md->p = primes[which][0];
    md->g = primes[which][1];
    uint64_t inv = 1;
    for (int i = 0; i < 6; i++)
        inv *= 2 - md->p * inv;
    md->pinv = (uint64_t)0 - inv;
    md->r2 = (uint64_t)(((u128)1 << 127) % md->p * 2 % md->p); /* 2^128 mod p */
    md->lmax = lmax;
    md->rt = malloc(lmax * sizeof *md->rt);
    md->irt = malloc(lmax * sizeof *md->irt);
    if (!md->rt || !md->irt)
        return -ENOMEM;
    uint64_t gm = to_mont(md, md->g);
    for (size_t len = 1; len < lmax; len <<= 1) {
        uint64_t w = mpow(md, gm, (md->p - 1) / (2 * len));
        uint64_t iw = mpow(md, w, 2 * len - 1);
        uint64_t x = to_mont(md, 1), ix = x;
        for (size_t j = 0; j < len; j++) {
            md->rt[len + j] = x;
            md->irt[len + j] = ix;
            x = mmul(md, x, w);
            ix = mmul(md, ix, iw);
        }
    }
    return 0;
}

static void mod_free(struct mod *md)
{
    free(md->rt);
    free(md->irt);
}

/* Forward transform, natural order in, bit-reversed out (decimation in frequency). */
static void ntt_fwd(const struct mod *md, uint64_t *a, size_t l)
{
    const uint64_t p = md->p;
    for (size_t len = l / 2; len >= 1; len >>= 1)
        for (size_t i = 0; i < l; i += 2 * len)
            for (size_t j = 0; j < len; j++) {
                uint64_t u = a[i + j], v = a[i + j + len];
                a[i + j] = madd(u, v, p);
                a[i + j + len] = mmul(md, msub(u, v, p), md->rt[len + j]);
            }
}

/* Inverse transform, bit-reversed in, natural out, NOT scaled (decimation in time). */
static void ntt_inv(const struct mod *md, uint64_t *a, size_t l)
{
    const uint64_t p = md->p;
    for (size_t len = 1; len < l; len <<= 1)
        for (size_t i = 0; i < l; i += 2 * len)
            for (size_t j = 0; j < len; j++) {
                uint64_t u = a[i + j], v = mmul(md, a[i + j + len], md->irt[len + j]);
                a[i + j] = madd(u, v, p);
                a[i + j + len] = msub(u, v, p);
            }
}

/* v mod p for |v| < p: |S'| < 2^60 always (phase() bounds it by the 2^120 check). */
static inline uint64_t mod_of(const struct mod *md, int64_t v)
{
    return v < 0 ? (uint64_t)v + md->p : (uint64_t)v;
}

/*
 * out[d] = sum_{t<h} x[t] y[t + d] mod p for d < nout, x of @h and y of @ny entries (zero
 * beyond): the convolution of x reversed with y, read at h - 1 + d, in a cyclic transform
 * of @l >= max(ny, h - 1 + nout) points (wrapped terms land below h - 1).
 * @fa, @fb: scratch of @l entries.
 */
static void corr_mod(const struct mod *md, const int64_t *x, size_t h, const int64_t *y, size_t ny,
                     size_t nout, size_t l, uint64_t *fa, uint64_t *fb, uint64_t *out)
{
    memset(fa, 0, l * sizeof *fa);
    memset(fb, 0, l * sizeof *fb);
    for (size_t t = 0; t < h; t++)
        fa[t] = mod_of(md, x[h - 1 - t]);
    for (size_t t = 0; t < ny; t++)
        fb[t] = mod_of(md, y[t]);
    ntt_fwd(md, fa, l);
    ntt_fwd(md, fb, l);
    /* mmul leaves a factor R^-1; the scale (R / l in Montgomery form, i.e. R^2 / l) undoes
     * it and the missing 1 / l of the inverse. */
    uint64_t linv = mpow(md, to_mont(md, (uint64_t)l), md->p - 2); /* Montgomery of 1/l */
    uint64_t scale = mmul(md, linv, md->r2);                       /* Montgomery of R/l */
    for (size_t k = 0; k < l; k++)
        fa[k] = mmul(md, mmul(md, fa[k], fb[k]), scale);
    ntt_inv(md, fa, l);
    for (size_t d = 0; d < nout; d++)
        out[d] = fa[h - 1 + d];
}

/* The signed integer v with |v| < p0 p1 / 2 from its residues (CRT). */
static i128 crt2(const struct mod md[2], uint64_t r0, uint64_t r1, uint64_t inv0m)
{
    uint64_t p0 = md[0].p, p1 = md[1].p;
    uint64_t r0b = r0 >= p1 ? r0 - p1 : r0;
    uint64_t t = mmul(&md[1], msub(r1, r0b, p1), inv0m); /* (r1 - r0) / p0 mod p1 */
    u128 v = (u128)t * p0 + r0;
    u128 big = (u128)p0 * p1;
    return v >= big / 2 ? -(i128)(big - v) : (i128)v;
}

struct ctx {
    struct mod md[AVARALL_NPRIMES];
    uint64_t inv0m; /* p0^-1 mod p1, Montgomery form */
    uint64_t *fa, *fb, *r[AVARALL_NPRIMES];
};

/* Exact out[d] = sum_{t<h} x[t] y[t + d], d < nout (every value below 2^120 in size). */
static void corr_exact(struct ctx *cx, const int64_t *x, size_t h, const int64_t *y, size_t ny,
                       size_t nout, i128 *out, int add)
{
    size_t need = h - 1 + nout > ny ? h - 1 + nout : ny, l = 1;
    while (l < need)
        l <<= 1;
    for (int i = 0; i < AVARALL_NPRIMES; i++)
        corr_mod(&cx->md[i], x, h, y, ny, nout, l, cx->fa, cx->fb, cx->r[i]);
    for (size_t d = 0; d < nout; d++) {
        i128 v = crt2(cx->md, cx->r[0][d], cx->r[1][d], cx->inv0m);
        out[d] = add ? out[d] + v : v;
    }
}

/* Below this block size the triangle is summed directly (measured: bench_perf --only all). */
#define TRI_DIRECT 64

/*
 * h[m] += sum_{o <= j < m} s[j] s[j + m] for m in [o, o + b) (b a power of two), s zero
 * padded to 2 (o + b) entries.
 */
static void tri(struct ctx *cx, const int64_t *s, size_t o, size_t b, i128 *h)
{
    if (b <= TRI_DIRECT) {
        for (size_t m = o + 1; m < o + b; m++) {
            i128 acc = 0;
            for (size_t j = o; j < m; j++)
                acc += (i128)s[j] * s[j + m];
            h[m] += acc;
        }
        return;
    }
    size_t q = b / 2;
    tri(cx, s, o, q, h);
    /* square: j in [o, o + q), m in [o + q, o + b): y index j + m - (2o + q) = t + d */
    corr_exact(cx, s + o, q, s + 2 * o + q, 2 * q - 1, q, h + o + q, 1);
    tri(cx, s, o + q, q, h);
}

static size_t pow2_at_least(size_t v)
{
    size_t l = 1;
    while (l < v)
        l <<= 1;
    return l;
}

static void ctx_free(struct ctx *cx)
{
    for (int i = 0; i < AVARALL_NPRIMES; i++) {
        mod_free(&cx->md[i]);
        free(cx->r[i]);
    }
    free(cx->fa);
    free(cx->fb);
}

static int ctx_init(struct ctx *cx, size_t lmax, size_t nout)
{
    memset(cx, 0, sizeof *cx);
    int err = 0;
    for (int i = 0; i < AVARALL_NPRIMES; i++) {
        err = err ? err : mod_init(&cx->md[i], i, lmax);
        cx->r[i] = malloc(nout * sizeof *cx->r[i]);
        err = err ? err : (cx->r[i] ? 0 : -ENOMEM);
    }
    cx->fa = malloc(lmax * sizeof *cx->fa);
    cx->fb = malloc(lmax * sizeof *cx->fb);
    if (err || !cx->fa || !cx->fb) {
        ctx_free(cx);
        return -ENOMEM;
    }
    uint64_t p0m = to_mont(&cx->md[1], cx->md[0].p % cx->md[1].p);
    cx->inv0m = mpow(&cx->md[1], p0m, cx->md[1].p - 2);
    return 0;
}

/* Phase of the counts less their rounded mean rate; 0, -ENOTSUP (lost), -ERANGE (bound). */
static int phase(const int16_t *c, size_t n, int64_t *s)
{
    int64_t tot = 0;
    for (size_t i = 0; i < n; i++) {
        if (c[i] == AVAR_MISSING)
            return -ENOTSUP;
        tot += c[i];
    }
    int64_t r = n ? (int64_t)llround((double)tot / (double)n) : 0;
    uint64_t big = 0;
    s[0] = 0;
    for (size_t i = 0; i < n; i++) {
        s[i + 1] = s[i] + (c[i] - r);
        uint64_t a = s[i + 1] < 0 ? (uint64_t)0 - (uint64_t)s[i + 1] : (uint64_t)s[i + 1];
        big = a > big ? a : big;
    }
    /* every piece is at most N max|S|^2: keep it below 2^120 (CRT range 2^123) */
    int bits = 0;
    for (uint64_t v = big; v; v >>= 1)
        bits++;
    int nbits = 0;
    for (uint64_t v = (uint64_t)n + 1; v; v >>= 1)
        nbits++;
    return 2 * bits + nbits <= 120 ? 0 : -ERANGE;
}

/* The three correlations: a[l] (l <= 2 mm), head[m] and tail[m] (m <= mm). */
static int pieces(struct ctx *cx, int64_t *s, size_t np, size_t mm, i128 *a, i128 *hd, i128 *tl,
                  size_t bt)
{
    corr_exact(cx, s, np, s, np, 2 * mm + 1, a, 0);
    memset(hd, 0, (bt + 1) * sizeof *hd);
    memset(tl, 0, (bt + 1) * sizeof *tl);
    tri(cx, s, 0, bt, hd);
    for (size_t i = 0; i < np / 2; i++) { /* reverse: the tail is the reversed head */
        int64_t t = s[i];
        s[i] = s[np - 1 - i];
        s[np - 1 - i] = t;
    }
    tri(cx, s, 0, bt, tl);
    return 0;
}

/* sum D^2 for one m from the pieces (z: prefix sums of S^2, z[L] = sum_{j<L}). */
static u128 assemble(const i128 *z, const i128 *a, const i128 *hd, const i128 *tl, size_t np,
                     size_t m)
{
    i128 v = (z[np] - z[2 * m]) + 4 * (z[np - m] - z[m]) + z[np - 2 * m];
    v -= 4 * (a[m] - tl[m]) + 4 * (a[m] - hd[m]);
    v += 2 * a[2 * m];
    return (u128)v;
}

int avarall_sums(const int16_t *c, size_t n, uint64_t m_max, uint64_t (*sum)[3])
{
    if ((!c && n > 0) || (!sum && m_max > 0))
        return -EINVAL;
    size_t mm = m_max < n / 2 ? (size_t)m_max : n / 2;
    size_t np = n + 1, bt = pow2_at_least(mm + 1);
    size_t ns = np > 2 * bt ? np : 2 * bt;
    int64_t *s = calloc(ns, sizeof *s);
    i128 *z = malloc((np + 1) * sizeof *z), *a = malloc((2 * mm + 1) * sizeof *a);
    i128 *hd = malloc((bt + 1) * sizeof *hd), *tl = malloc((bt + 1) * sizeof *tl);
    struct ctx cx;
    int err = (!s || !z || !a || !hd || !tl) ? -ENOMEM : phase(c, n, s);
    if (!err)
        err = ctx_init(&cx, pow2_at_least(np + 2 * mm), np > 2 * bt ? np : 2 * bt);
    if (!err) {
        z[0] = 0;
        for (size_t j = 0; j < np; j++)
            z[j + 1] = z[j] + (i128)s[j] * s[j];
        pieces(&cx, s, np, mm, a, hd, tl, bt);
        for (size_t m = 1; m <= mm; m++) {
            u128 v = assemble(z, a, hd, tl, np, m);
            sum[m - 1][0] = (uint64_t)v;
            sum[m - 1][1] = (uint64_t)(v >> 64);
            sum[m - 1][2] = 0;
        }
        for (size_t m = mm + 1; m <= m_max; m++)
            memset(sum[m - 1], 0, sizeof sum[m - 1]);
        ctx_free(&cx);
    }
    free(s);
    free(z);
    free(a);
    free(hd);
    free(tl);
    return err;
}

/* Cost model constants, ns of CPU, measured in one run of `bench_perf --only all` (1e6
 * counts, load ~20 on 2 cores): per-tau 96 s for 1.875e11 clusters; all-tau 1.94 s for the
 * 6.4e8 units of the model below. Only their ratio decides. */
#define COST_TAU_NS 0.51 /* per-tau kernel, per cluster */
#define COST_ALL_NS 3.0  /* all-tau, per model unit (about one butterfly) */

bool avarall_faster(size_t n, const uint64_t *m, size_t nm)
{
    double per_tau = 0.0;
    uint64_t mm = 0;
    for (size_t i = 0; i < nm; i++)
        if (m[i] <= n / 2) {
            per_tau += (double)(n - 2 * m[i] + 1);
            mm = m[i] > mm ? m[i] : mm;
        }
    if (mm == 0)
        return false;
    double l = (double)pow2_at_least(n + 1 + 2 * (size_t)mm);
    double bt = (double)pow2_at_least((size_t)mm + 1);
    /* the autocorrelation: 3 transforms of l per prime; each triangle: about 3 transforms of
     * 2 bt per level over log2(bt) levels, two triangles */
    double stages = log2(l), levels = log2(bt);
    double all = AVARALL_NPRIMES * (3.0 * l * stages + 2.0 * 3.0 * bt * levels * levels);
    return COST_ALL_NS * all * 0.5 < COST_TAU_NS * per_tau;
}

int avarall_counts(const int16_t *c, size_t n, double lsb, double tau0, const uint64_t *m,
                   size_t nm, struct avar_point *out)
{
    if ((!c && n > 0) || (!m && nm > 0) || (!out && nm > 0) || !isfinite(tau0) || tau0 <= 0.0 ||
        !isfinite(lsb) || lsb <= 0.0)
        return -EINVAL;
    uint64_t mm = 0;
    for (size_t i = 0; i < nm; i++) {
        if (m[i] == 0)
            return -EINVAL;
        if (m[i] <= n / 2 && m[i] > mm)
            mm = m[i];
    }
    uint64_t(*sum)[3] = mm ? malloc((size_t)mm * sizeof *sum) : NULL;
    int err = mm && !sum ? -ENOMEM : (mm ? avarall_sums(c, n, mm, sum) : 0);
    if (err) {
        free(sum);
        /* lost samples, a bound past 2^120 or no memory: the per-tau kernel */
        return avar_counts(c, n, lsb, tau0, AVAR_OVERLAPPING, m, nm, out);
    }
    for (size_t i = 0; i < nm; i++) {
        struct avar_point p = {m[i], (double)m[i] * tau0, 0, NAN};
        if (m[i] <= n / 2) {
            p.clusters = n - 2 * m[i] + 1;
            p.avar = avar_counts_value(sum[m[i] - 1], m[i], p.clusters, lsb);
        }
        out[i] = p;
    }
    free(sum);
    return 0;
}

/*
 * avar_simd.c - the SIMD kernels of avar.c's exact counts AVAR (see avar_simd.h): the
 * minimum/maximum scan and block sums by SSE2, and the overlapping 14-bit block kernel,
 * SSE2 (sse_block) or, on a CPU with AVX2 (checked at run time), two blocks at once
 * (avx2_pair: the same integers, about 1.6x faster). Without SSE2 every entry point does
 * nothing and avar.c's scalar loops do all the work.
 */
#include "analysis/avar_simd.h"

#include "core/adis_limits.h"

#include <stdint.h>

#if defined(__SSE2__)
#include <emmintrin.h>

__extension__ typedef __int128 i128;

/* SSE2 pminsw/pmaxsw. */
void avar_simd_minmax(const int16_t *c, size_t n, size_t *i, int32_t *lo, int32_t *hi)
{
    __m128i vlo = _mm_setzero_si128(), vhi = vlo;
    for (; n - *i >= 8; *i += 8) {
        __m128i x = _mm_loadu_si128((const __m128i *)(const void *)(c + *i));
        vlo = _mm_min_epi16(vlo, x);
        vhi = _mm_max_epi16(vhi, x);
    }
    int16_t l8[8], h8[8];
    _mm_storeu_si128((__m128i *)(void *)l8, vlo);
    _mm_storeu_si128((__m128i *)(void *)h8, vhi);
    for (int j = 0; j < 8; j++) {
        *lo = l8[j] < *lo ? l8[j] : *lo;
        *hi = h8[j] > *hi ? h8[j] : *hi;
    }
}

/* c[a..b) by 8 at a time: pairwise int32 sums (madd with 1), flushed before they can wrap. */
int64_t avar_simd_sum(const int16_t *c, size_t *a, size_t b)
{
    const __m128i ones = _mm_set1_epi16(1);
    int64_t s = 0;
    while (b - *a >= 8) {
        size_t chunk = (b - *a) / 8 > 16384 ? 16384 : (b - *a) / 8; /* 2^15 * 32767 < 2^31 */
        __m128i acc = _mm_setzero_si128();
        for (size_t j = 0; j < chunk; j++, *a += 8) {
            __m128i x = _mm_loadu_si128((const __m128i *)(const void *)(c + *a));
            acc = _mm_add_epi32(acc, _mm_madd_epi16(x, ones));
        }
        int32_t s4[4];
        _mm_storeu_si128((__m128i *)(void *)s4, acc);
        s += (int64_t)s4[0] + s4[1] + s4[2] + s4[3];
    }
    return s;
}

/*
 * SSE2 kernel for counts with |c| <= 8191 (14-bit words): the step
 * delta_k = c[k+2m] - 2 c[k+m] + c[k] then fits int16 (|delta| <= 32764), and over a block
 * of SSE_BLOCK steps its running sums I_j = delta_0 + .. + delta_j satisfy
 * |I_j| <= 32764 * 256 < 2^23. The block adds
 *   sum_j (D + I_j)^2 = B D^2 + 2 D sum I_j + sum I_j^2
 * exactly (128-bit, in the caller). The lanes hold v_j = I_j + 2^23 >= 0 (the offset rides
 * in the carry), squared by the unsigned 32x32->64 multiply; then
 *   sum I^2 = sum v^2 - 2^24 sum v + B 2^46, sum I = sum v - B 2^23,
 * exact modulo 2^64 and the true value is below 2^54.
 */
#define SSE_BLOCK 256
#define SSE_OFF   (1 << 23)
#define SSE_AMAX  ADIS_GYRO_COUNTS_MAX /* the 14-bit GYRO_OUT word */

struct sse_sums {
    uint64_t sq;  /* sum of I_j^2 */
    int64_t sum;  /* sum of I_j */
    int64_t last; /* I_{B-1} */
};

static inline __m128i sse_scan4(__m128i x)
{
    x = _mm_add_epi32(x, _mm_slli_si128(x, 4));
    return _mm_add_epi32(x, _mm_slli_si128(x, 8));
}

/* Squares of the four non-negative int32 lanes, summed pairwise into two uint64 lanes. */
static inline __m128i sse_sq(__m128i v)
{
    __m128i odd = _mm_srli_epi64(v, 32);
    return _mm_add_epi64(_mm_mul_epu32(v, v), _mm_mul_epu32(odd, odd));
}

/* The block's sums from the lanes' totals: sum v^2, sum v (> 0) and the last v. */
static inline struct sse_sums sse_sums_of(uint64_t sq, int64_t sv, int32_t last_v)
{
    uint64_t off = SSE_OFF, blk = SSE_BLOCK;
    struct sse_sums r = {sq - 2 * off * (uint64_t)sv + blk * off * off, sv - (int64_t)(blk * off),
                         (int64_t)last_v - SSE_OFF};
    return r;
}

static struct sse_sums sse_block(const int16_t *p0, const int16_t *p1, const int16_t *p2)
{
    __m128i carry = _mm_set1_epi32(SSE_OFF), vs = _mm_setzero_si128(), vq = vs;
    for (int j = 0; j < SSE_BLOCK; j += 8) {
        __m128i a = _mm_loadu_si128((const __m128i *)(const void *)(p0 + j));
        __m128i b = _mm_loadu_si128((const __m128i *)(const void *)(p1 + j));
        __m128i e = _mm_loadu_si128((const __m128i *)(const void *)(p2 + j));
        __m128i dl = _mm_add_epi16(_mm_sub_epi16(_mm_sub_epi16(e, b), b), a);
        __m128i lo = _mm_srai_epi32(_mm_unpacklo_epi16(dl, dl), 16);
        __m128i hi = _mm_srai_epi32(_mm_unpackhi_epi16(dl, dl), 16);
        lo = _mm_add_epi32(sse_scan4(lo), carry);
        carry = _mm_shuffle_epi32(lo, 0xFF);
        hi = _mm_add_epi32(sse_scan4(hi), carry);
        carry = _mm_shuffle_epi32(hi, 0xFF);
        vs = _mm_add_epi32(vs, _mm_add_epi32(lo, hi));
        vq = _mm_add_epi64(vq, _mm_add_epi64(sse_sq(lo), sse_sq(hi)));
    }
    int32_t s4[4];
    uint64_t q2[2];
    _mm_storeu_si128((__m128i *)(void *)s4, vs);
    _mm_storeu_si128((__m128i *)(void *)q2, vq);
    int64_t sv = (int64_t)s4[0] + s4[1] + s4[2] + s4[3]; /* > 0: every v_j >= 0 */
    return sse_sums_of(q2[0] + q2[1], sv, _mm_cvtsi128_si32(carry));
}

/* Adds one block's sum_j (D + I_j)^2 = B D^2 + 2 D sum I + sum I^2 exactly; D moves on. */
static inline void block_add(struct sse_sums s, int64_t *d, struct avar_sum192 *acc)
{
    int64_t v = *d;
    i128 t = (i128)v * v * SSE_BLOCK + 2 * (i128)v * s.sum + (i128)s.sq;
    avar_sum192_add(acc, (avar_u128)t);
    *d = v + s.last;
}

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

/*
 * AVX2, chosen at run time when the CPU has it: two consecutive blocks at once, one in each
 * 128-bit half of the registers. Each half does exactly sse_block's computation (in-lane
 * shifts and shuffles only, its own carry), so its sums are the same integers within the
 * same bounds; r[0] is the block at p, r[1] the one at p + SSE_BLOCK.
 */
__attribute__((target("avx2"))) static inline __m256i avx2_load2(const int16_t *p)
{
    __m128i lo = _mm_loadu_si128((const __m128i *)(const void *)p);
    __m128i hi = _mm_loadu_si128((const __m128i *)(const void *)(p + SSE_BLOCK));
    return _mm256_inserti128_si256(_mm256_castsi128_si256(lo), hi, 1);
}

__attribute__((target("avx2"))) static inline __m256i avx2_scan4(__m256i x)
{
    x = _mm256_add_epi32(x, _mm256_slli_si256(x, 4)); /* within each 128-bit half */
    return _mm256_add_epi32(x, _mm256_slli_si256(x, 8));
}

__attribute__((target("avx2"))) static inline __m256i avx2_sq(__m256i v)
{
    __m256i odd = _mm256_srli_epi64(v, 32);
    return _mm256_add_epi64(_mm256_mul_epu32(v, v), _mm256_mul_epu32(odd, odd));
}

__attribute__((target("avx2"))) static void avx2_pair(const int16_t *p0, const int16_t *p1,
                                                      const int16_t *p2, struct sse_sums r[2])
{
    __m256i carry = _mm256_set1_epi32(SSE_OFF), vs = _mm256_setzero_si256(), vq = vs;
    for (int j = 0; j < SSE_BLOCK; j += 8) {
        __m256i a = avx2_load2(p0 + j), b = avx2_load2(p1 + j), e = avx2_load2(p2 + j);
        __m256i dl = _mm256_add_epi16(_mm256_sub_epi16(_mm256_sub_epi16(e, b), b), a);
        __m256i lo = _mm256_srai_epi32(_mm256_unpacklo_epi16(dl, dl), 16);
        __m256i hi = _mm256_srai_epi32(_mm256_unpackhi_epi16(dl, dl), 16);
        lo = _mm256_add_epi32(avx2_scan4(lo), carry);
        carry = _mm256_shuffle_epi32(lo, 0xFF);
        hi = _mm256_add_epi32(avx2_scan4(hi), carry);
        carry = _mm256_shuffle_epi32(hi, 0xFF);
        vs = _mm256_add_epi32(vs, _mm256_add_epi32(lo, hi));
        vq = _mm256_add_epi64(vq, _mm256_add_epi64(avx2_sq(lo), avx2_sq(hi)));
    }
    int32_t s8[8], c8[8];
    uint64_t q4[4];
    _mm256_storeu_si256((__m256i *)(void *)s8, vs);
    _mm256_storeu_si256((__m256i *)(void *)c8, carry);
    _mm256_storeu_si256((__m256i *)(void *)q4, vq);
    r[0] = sse_sums_of(q4[0] + q4[1], (int64_t)s8[0] + s8[1] + s8[2] + s8[3], c8[0]);
    r[1] = sse_sums_of(q4[2] + q4[3], (int64_t)s8[4] + s8[5] + s8[6] + s8[7], c8[4]);
}

/* Pairs of blocks from step *k while a pair fits before nc (only on a CPU with AVX2). */
static void ovl_avx2(const int16_t *c, size_t m, size_t nc, size_t *k, int64_t *d,
                     struct avar_sum192 *acc)
{
    if (!__builtin_cpu_supports("avx2"))
        return;
    for (; *k + 2 * SSE_BLOCK < nc; *k += 2 * SSE_BLOCK) {
        struct sse_sums r[2];
        avx2_pair(c + *k, c + *k + m, c + *k + 2 * m, r);
        block_add(r[0], d, acc);
        block_add(r[1], d, acc);
    }
}
#else
static void ovl_avx2(const int16_t *c, size_t m, size_t nc, size_t *k, int64_t *d,
                     struct avar_sum192 *acc)
{
    (void)c, (void)m, (void)nc, (void)k, (void)d, (void)acc;
}
#endif

/* Whole blocks of steps from k = 0 (pairs by AVX2 when it can). */
size_t avar_simd_ovl(const int16_t *c, size_t m, size_t nc, int64_t amax, int64_t *d,
                     struct avar_sum192 *acc)
{
    size_t k = 0;
    if (amax > SSE_AMAX)
        return 0;
    ovl_avx2(c, m, nc, &k, d, acc);
    for (; k + SSE_BLOCK < nc; k += SSE_BLOCK)
        block_add(sse_block(c + k, c + k + m, c + k + 2 * m), d, acc);
    return k;
}

#else /* no SSE2: the scalar loops in avar.c do it all */

void avar_simd_minmax(const int16_t *c, size_t n, size_t *i, int32_t *lo, int32_t *hi)
{
    (void)c, (void)n, (void)i, (void)lo, (void)hi;
}

int64_t avar_simd_sum(const int16_t *c, size_t *a, size_t b)
{
    (void)c, (void)a, (void)b;
    return 0;
}

size_t avar_simd_ovl(const int16_t *c, size_t m, size_t nc, int64_t amax, int64_t *d,
                     struct avar_sum192 *acc)
{
    (void)c, (void)m, (void)nc, (void)amax, (void)d, (void)acc;
    return 0;
}
#endif

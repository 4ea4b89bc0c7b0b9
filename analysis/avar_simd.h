/*
 * avar_simd.h - internal to avar.c: the SIMD kernels of the exact counts AVAR (SSE2, and
 * AVX2 chosen at run time) and the 192-bit accumulator they share with the scalar code.
 * Not part of the analysis API: only avar.c and avar_simd.c include it (and dev.c, for the
 * 192-bit accumulator).
 *
 * Every function exists on every target: where the instruction set is missing (no SSE2 at
 * build time) it does nothing and leaves all the work to avar.c's scalar loops, so the
 * callers hold no #if. The kernels compute the same integers as the scalar code, bit for
 * bit (tests/unit/test_avar.c).
 */
#ifndef GB_AVAR_SIMD_H
#define GB_AVAR_SIMD_H

#include <stddef.h>
#include <stdint.h>

__extension__ typedef unsigned __int128 avar_u128;

/** 192-bit unsigned accumulator: lo + 2^128 hi. */
struct avar_sum192 {
    avar_u128 lo;
    uint64_t hi;
};

/** avar_sum192_add() - adds @v to @acc exactly (the carry past 2^128 goes to hi). */
static inline void avar_sum192_add(struct avar_sum192 *acc, avar_u128 v)
{
    acc->lo += v;
    acc->hi += (uint64_t)(acc->lo < v);
}

/**
 * avar_simd_minmax() - folds the minimum and maximum of c[*i..) into *lo and *hi, 8 counts
 * at a time while 8 remain before @n; *i moves past the counts it read (a multiple of 8;
 * unchanged without SSE2). The caller finishes c[*i..n).
 */
void avar_simd_minmax(const int16_t *c, size_t n, size_t *i, int32_t *lo, int32_t *hi);

/**
 * avar_simd_sum() - the sum of c[*a..) 8 counts at a time while 8 remain before @b (no lost
 * sample in the range); *a moves past the counts summed (unchanged without SSE2, and the
 * return is then 0). The caller adds c[*a..b).
 */
int64_t avar_simd_sum(const int16_t *c, size_t *a, size_t b);

/**
 * avar_simd_ovl() - overlapping AVAR, no lost sample: whole 256-step blocks of steps from
 * k = 0, when every |c| <= @amax <= 8191 (14-bit words; two blocks at a time by AVX2 on a
 * CPU that has it). From *d = D_0 it adds D_1^2 .. D_k^2 exactly to @acc, leaves D_k in
 * *d and returns k, the first step not done (< @nc); 0 when @amax is too large or without
 * SSE2. @m is the cluster size, @nc the number of clusters.
 */
size_t avar_simd_ovl(const int16_t *c, size_t m, size_t nc, int64_t amax, int64_t *d,
                     struct avar_sum192 *acc);

#endif

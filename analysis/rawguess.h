/*
 * rawguess.h - a raw record read in another format than it was written in, found from its
 * bytes: IEEE binary32 samples read as f64 or as s16. Pure: fed one sample's bytes at a
 * time by the raw reader (input.c), judged at the end.
 *
 * The tell is the float's exponent byte. A binary32 x with 1e-6 <= |x| < 2^20 (every
 * gyro rate in deg/s or rad/s, short of exact zero) has its 8 exponent bits in the band
 * 0x6B..0x92, 40 of the 256 values:
 *   - f32 read as f64: each f64's low word (bytes 0-3) is the first float of a pair, in
 *     the band; of a true f64 it is the low half of the mantissa, about uniform (15.6 % in
 *     the band), or 0 (a short mantissa: integers, converted binary32). The high word's
 *     exponent byte of a true f64 of that size is 0x7D..0x81 whatever its value. Certain
 *     (an error): the low words are in the band for >= 90 % of the samples, their
 *     exponent byte within 1 of the high word's with the same sign (consecutive samples of
 *     one signal) for >= 90 %, with RAWGUESS_CLOSE_DISTINCT (3) distinct such low words
 *     or more. Less certain (a warning): the band alone (a zero-mean f32 record: its pairs
 *     are not close; the reader's absurd check also refuses most of those), with
 *     RAWGUESS_DISTINCT (16) distinct low words or more. A true f64 record of one or a
 *     few values (a constant, counts quantized coarser than its noise) has as few low
 *     words, which may fall in the band by chance: 2 of 200 seeded quantized records did
 *     (a warning) before the distinct rules; one dominant value close by chance (about 3
 *     in 512) is not enough for an error, three are (about 1e-7). An f32 record of one
 *     or two values read as f64 is not found (it reads as a constant or two-level record).
 *   - f32 read as s16: each float is two s16, its low mantissa half then its sign,
 *     exponent and top mantissa bits (bits 14..7 the exponent byte). Certain (an error):
 *     the odd halves are in the band for >= 90 % of the pairs and the even ones unlike
 *     them: in the band for <= 50 %, or their means apart by more than 8 pooled standard
 *     deviations + 1 count. A one-channel s16 device record has one distribution at even
 *     and odd samples (ADIS16250 counts, |c| <= 8191, are never in the band: 0x3580..
 *     0x497F); two interleaved channels of s16 are another misread and also refused.
 * s16 pairs of two zero halves (0.0 as f32; zero counts) are left out of the fractions: a
 * quantized f32 record of mostly exact zeros is judged by its other pairs.
 * Below RAWGUESS_MIN samples (non-zero pairs for s16) nothing is said.
 * Measured (nice -n 10 python3 tests/stats/rawguess_rates.py 300: 300 seeded records of
 * each kind, half of them quantized; docs/programs.md "Raw formats"): true f64 and s16
 * records flagged 0 times; f32 as f64 flagged 237 times (the others, quantized where looked at,
 * refused as absurd, read as constant, or, two or three levels, not found), f32 as s16 280 (the
 * other 20 quantized below one LSB, mostly exact zeros, not found). gyro-sim's GYRO_OUT
 * counts of config/quick.ini and seven other scenes as s16 are read
 * (tests/unit/test_rawguess.c, tests/integration/test_hostile_cli.sh).
 */
#ifndef GB_RAWGUESS_H
#define GB_RAWGUESS_H

#include <stddef.h>
#include <stdint.h>

#define RAWGUESS_MIN            64
#define RAWGUESS_DISTINCT       16 /* f64: distinct low words needed for a warning */
#define RAWGUESS_CLOSE_DISTINCT 3  /* f64: distinct close low words needed for an error */

/** The counters, zero-initialised before the first sample. */
struct rawguess {
    uint64_t n;        /* samples fed */
    uint64_t lo_band;  /* f64: low word's exponent byte in the band; s16: even half's */
    uint64_t lo_close; /* f64: ... and within 1 of the high word's, same sign */
    uint64_t hi_band;  /* s16: odd half's exponent bits in the band */
    uint32_t seen[RAWGUESS_DISTINCT]; /* f64: the first distinct low words */
    unsigned nseen;
    uint32_t seen_close[RAWGUESS_DISTINCT]; /* f64: ... of those in the band and close */
    unsigned nclose;
    double sum[2], sumsq[2]; /* s16: even and odd halves of the pairs counted */
    uint64_t pairs;          /* s16: pairs counted: all but those of two zero halves */
    uint16_t even;           /* s16: the even half of the pair under way */
};

/** rawguess_feed_f64() - one 8-byte sample of a file read as f64. */
void rawguess_feed_f64(struct rawguess *g, const unsigned char *p);

/** rawguess_feed_s16() - one 2-byte sample of a file read as s16. */
void rawguess_feed_s16(struct rawguess *g, const unsigned char *p);

/**
 * rawguess_judge() - what the samples fed say of @given ("f64" or "s16", the format they
 * were read in): "looks like f32, not f64 (--format f32?): ..." into @buf.
 * Return: 2 certain (refuse the file), 1 a warning, 0 nothing (@buf "").
 */
int rawguess_judge(const struct rawguess *g, const char *given, char *buf, size_t n);

#endif

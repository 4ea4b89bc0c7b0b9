/*
 * readout.c - the internal sample a host read returns (readout.h).
 */
#include "core/readout.h"

#include <float.h>
#include <math.h>

/*
 * j int_hz / read_hz is rounded twice in long double, so an exact integer (j itself when
 * the rates are equal but not representable, e.g. SMPL_PRD's 256.016 Hz) can come out an
 * ulp below it and floor one sample short. A quotient within a few ulps of an integer is
 * that integer; a true fraction of the read pattern is never that close (it is a multiple
 * of 1 / read count per period).
 */
uint64_t readout_sample(double int_hz, double read_hz, uint64_t j)
{
    long double k = (long double)j * (long double)int_hz / (long double)read_hz;
    long double n = roundl(k);
    if (fabsl(k - n) <= 16.0L * LDBL_EPSILON * (n > 1.0L ? n : 1.0L))
        return (uint64_t)n;
    return (uint64_t)floorl(k);
}

uint64_t readout_reads(double int_hz, double read_hz, uint64_t samples)
{
    long double est = ceill((long double)samples * (long double)read_hz / (long double)int_hz);
    uint64_t j = (uint64_t)est;

    /* est is within one of the answer; step to the exact smallest j with K(j) >= samples */
    while (j > 0 && readout_sample(int_hz, read_hz, j - 1) >= samples)
        j--;
    while (readout_sample(int_hz, read_hz, j) < samples)
        j++;
    return j;
}

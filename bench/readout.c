/*
 * readout.c - the internal sample a host read returns (readout.h).
 */
#include "readout.h"

#include <math.h>

uint64_t readout_sample(double int_hz, double read_hz, uint64_t j)
{
    long double k = (long double)j * (long double)int_hz / (long double)read_hz;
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

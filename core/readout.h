/*
 * readout.h - a host that reads the device at its own rate: which internal sample each
 * read returns. Shared by the simulator (what it sends), the stream (where a read goes on
 * the timeline) and the model (the lag structure of the reads), so that all three use
 * the same floor.
 *
 * The device updates its output registers at the internal rate f_int (sample k at
 * k / f_int); the host reads at f_read, read j at t_j = j / f_read, and gets the newest
 * internal sample at or before t_j:
 *   K(j) = floor(j f_int / f_read) = floor(j r),  r = f_int / f_read.
 * K(j) is computed as (j * f_int) / f_read in long double, multiplied first: for integer
 * rates (256 Hz read at 50 Hz) the product is exact and the quotient is exact whenever
 * j r is an integer, so the floor never falls one short (25 * 256 / 50 = 128 exactly).
 * ND of read j is 1 iff K(j) != K(j - 1) (read 0: 1). r > 1: every read is a new sample,
 * the seq advance per read is floor(r) or ceil(r). r < 1: reads repeat samples (ND = 0).
 */
#ifndef GB_READOUT_H
#define GB_READOUT_H

#include <stdint.h>

#define READOUT_MAX_RATIO 128.0 /* r above this: two reads' seq advance can reach 256 */

/** readout_sample() - K(j), the internal sample read j returns (rates in Hz, > 0). */
uint64_t readout_sample(double int_hz, double read_hz, uint64_t j);

/**
 * readout_reads() - the reads of a record of @samples internal samples: those that return
 * one of them, K(j) <= samples - 1; their count is the smallest j with K(j) >= samples.
 * r = 1: @samples; r = 5.12: ceil(samples / 5.12) (the internal samples after the last
 * read are never seen). r = 0.5: 2 samples.
 */
uint64_t readout_reads(double int_hz, double read_hz, uint64_t samples);

#endif

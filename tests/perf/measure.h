/*
 * measure.h - the two measurements the standalone benchmark programs (tests/perf/bench_perf,
 * tests/extremes/check_extremes) make: wall time and peak memory.
 */
#ifndef GB_MEASURE_H
#define GB_MEASURE_H

/** measure_now_s() - CLOCK_MONOTONIC, seconds (only differences mean anything). */
double measure_now_s(void);

/** measure_cpu_s() - this process's CPU time (CLOCK_PROCESS_CPUTIME_ID), seconds: on a
 * shared machine, what a single-threaded run cost apart from waiting for a CPU. */
double measure_cpu_s(void);

/** measure_peak_rss_kib() - this process's peak resident set (getrusage ru_maxrss), KiB;
 * -1 when getrusage fails. */
long measure_peak_rss_kib(void);

#endif

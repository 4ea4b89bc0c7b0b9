/*
 * benchopts.h - gyro-bench's command lines: "run" (the two nodes on a bus) into a struct
 * benchopts, the bus-less tradeoff, merge, calibrate and plan into a struct
 * benchopts_sweep; their --help texts. Messages go to stderr (cli.h).
 */
#ifndef GB_BENCHOPTS_H
#define GB_BENCHOPTS_H

#include <stdint.h>
#include <stdio.h>

#include "core/terms.h"

/** gyro-bench run's options (the values are passed on to the two nodes as written). */
struct benchopts {
    const char *scene, *iface, *report, *seed, *speed, *bootstrap, *bitrate;
    int fast, quiet;
    int restart_ms; /* --restart-ms, -1 when not given */
    int controller; /* a real controller was configured */
};

/** The options of tradeoff, merge, calibrate, plan and map. */
struct benchopts_sweep {
    const char *scene, *out, *gnuplot;
    unsigned runs, bootstrap, workers;
    int jobs, check;
    int only_set, only_run;
    double level; /* map: false-alarm level of the targets (--level) */
    int markdown; /* map: the table in Markdown (--markdown) */
    uint64_t max_samples;
    struct {
        int term;
        double frac;
    } target[TERM_COUNT];
    size_t ntargets;
};

/**
 * benchopts_parse_run() - "gyro-bench run SCENE [options]", @argc words @argv, into @cf
 * (its defaults set by the caller). A bad value is said with its option (cli.h); the
 * usage text follows.
 * Return: 0, CLI_DONE (--help or --version printed), or -EINVAL (a usage error: said,
 * and the usage text printed on stderr).
 */
int benchopts_parse_run(int argc, char **argv, struct benchopts *cf);

/**
 * benchopts_parse_sweep() - "CMD SCENE|DIR [options]" (@argv[0] the subcommand: tradeoff,
 * merge, calibrate, plan, map; map's GRID is optional) into @cf (its defaults set by the caller). A
 * bad value's message names its option; no usage text follows an error. Return: 0, CLI_DONE (-h
 * printed the sweep usage), or -EINVAL (a usage error, said).
 */
int benchopts_parse_sweep(int argc, char **argv, struct benchopts_sweep *cf);

/** benchopts_usage() - gyro-bench run's --help text to @f. */
void benchopts_usage(FILE *f);

/** benchopts_sweep_usage() - the -h text of tradeoff, merge, calibrate, plan, map to @f. */
void benchopts_sweep_usage(FILE *f);

#endif

/*
 * simopts.h - gyro-sim's command line: its options into a struct simopts, the scene
 * operand, and its --help text. Messages and the usage text go to stderr (cli.h).
 */
#ifndef GB_SIMOPTS_H
#define GB_SIMOPTS_H

#include <stdint.h>
#include <stdio.h>

#include "sim/fault.h"

/* The columns of the --truth file (its header line). */
#define SIMOPTS_TRUTH_COLUMNS                                                                      \
    "k,t_s,gyro,true_dps,bias_dps,N_dps,K_dps,B_dps,R_dps,Q_dps,G_dps,V_dps,input_dps,counts,"     \
    "sample,nd"

/** gyro-sim's options. */
struct simopts {
    const char *scene_path, *iface, *out, *log_iface;
    uint64_t seed;
    int has_seed, fast, quiet, no_end;
    int has_speed; /* --speed given (it conflicts with --fast) */
    double speed, t0;
    int has_t0;
    double bitrate;          /* bit/s; 0: the scene's */
    const char *truth;       /* --truth FILE */
    struct fault_spec fault; /* --fault SPEC (repeatable) */
};

/** simopts_init() - the defaults: real-time pace (--speed 1), nothing else set. */
void simopts_init(struct simopts *cf);

/**
 * simopts_parse() - gyro-sim's @argc words @argv into @cf (simopts_init() first).
 * Return: 0, CLI_DONE (--help or --version printed), or -EINVAL (a usage error: said,
 * and the usage text printed on stderr).
 */
int simopts_parse(int argc, char **argv, struct simopts *cf);

/** simopts_usage() - the --help text to @f. */
void simopts_usage(FILE *f);

#endif

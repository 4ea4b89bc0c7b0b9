/*
 * anaopts.h - gyro-analyze's command line: its options into a struct anaopts, their
 * consistency (one source; a scene for a bus source; --save and --progress only live ...),
 * and its --help text. Messages and the usage text go to stderr (cli.h).
 */
#ifndef GB_ANAOPTS_H
#define GB_ANAOPTS_H

#include <stdint.h>
#include <stdio.h>

#include "analysis/analyzer.h"
#include "analysis/input.h"
#include "core/scene.h"

/* --input: what the file's values are. */
enum { ANAOPTS_INPUT_RATE = 0, ANAOPTS_INPUT_ANGLE, ANAOPTS_INPUT_PHASE };

/** gyro-analyze's options. */
struct anaopts {
    const char *scene_path, *iface, *log, *report, *avar_out, *junit, *plot;
    const char *decode_out; /* --decode-out: the log's frames as DBC signals (decode.h) */
    const char *typical;    /* --typical FILE.ini[:GYRO] | none; NULL: the ADIS16250's */
    int json_stdout;        /* --json */
    const char *file;       /* --csv or --raw */
    const char *gyro;       /* --gyro: the scene gyro a file record is compared with */
    struct input_options in;
    double rate_hz;
    int raw;    /* --raw given: --format is required */
    int nfiles; /* --csv and --raw given: one record per run */
    uint64_t seed;
    int has_seed;
    int ready_fd;
    int idle_ms, start_ms, rcvbuf;
    int quiet;
    int progress;     /* --progress: 1 forced; else on when stderr is a terminal */
    const char *save; /* --save FILE: the live capture as a candump -L log */
    double speed;     /* the sender's pace (gyro-sim --speed): ARI period tau0 / speed */
    int fast;         /* the sender was unpaced: no ARI loss detection by time */
    int has_speed;    /* --speed given (it conflicts with --fast) */
    int has_fit, has_terms, has_filter; /* --fit, --terms, --filter given */
    const char *dev_out; /* --dev-out FILE: the deviation tables as CSV (devtable.h) */
    int input_kind;      /* --input: ANAOPTS_INPUT_RATE, _ANGLE or _PHASE */
    int has_confidence;  /* --confidence given: it sets the curve's and tables' bounds too */
    int has_bootstrap;   /* --bootstrap given */
    int has_intervals;   /* --intervals given (ao.intervals; --bootstrap 0 sets none too) */
    struct analyzer_options ao;
    double *taus; /* an explicit --taus list, any length (ao.taus_s points here; malloc'ed,
                     anaopts_free()) */
};

/** anaopts_init() - the defaults: no source, 5 s idle, 30 s start, 8 MiB buffer, ... */
void anaopts_init(struct anaopts *cf);

/**
 * anaopts_parse() - gyro-analyze's @argc words @argv into @cf (anaopts_init() first).
 * Return: 0, CLI_DONE (--help or --version printed), or -EINVAL (a usage error: said,
 * and the usage text printed on stderr).
 */
int anaopts_parse(int argc, char **argv, struct anaopts *cf);

/**
 * anaopts_check_scene() - the options against the loaded scene @sc (after
 * anaopts_parse() of @cf with --scene): --terms is refused when a gyro to be analyzed
 * (all of them, or --gyro's) has terms of its own (they would be ignored), --fit scene
 * when none has (it would become auto). Return: 0, or -EINVAL after a message on stderr.
 */
int anaopts_check_scene(const struct anaopts *cf, const struct scene *sc);

/**
 * anaopts_wants_fit() - whether the coefficient fit runs: always without --deviation; with
 * it (a table alone) only when asked for by --fit, --terms, --scene, --filter, --bootstrap,
 * --plot or --junit.
 */
int anaopts_wants_fit(const struct anaopts *cf);

/** anaopts_free() - what anaopts_parse() allocated in @cf (the --taus list). */
void anaopts_free(struct anaopts *cf);

/** anaopts_usage() - the --help text to @f. */
void anaopts_usage(FILE *f);

#endif

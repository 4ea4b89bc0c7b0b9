/*
 * cli.h - the command line of every gyrobench program: one getopt_long loop with -h/--help
 * and --version, the message for an option's bad value, the check of the operands and the
 * usage text after a usage error; numeric option values with their range.
 *
 * A program describes its command line in a struct cli (its options, a callback for each
 * option, one for the operands) and calls cli_parse(). Messages go to stderr, prefixed
 * with the program's name, and always name the option as it was written (--NAME or -C):
 * a value refused with a reason (the number readers below give one: the option's range,
 * "not a whole number" ...) reads "PROG: --NAME: REASON", e.g. "gyro-analyze:
 * --bootstrap: 10 is below the minimum of 20"; without one "PROG: invalid value 'ARG' of
 * --NAME (HINT)". An unknown option or a missing argument is said by getopt_long itself
 * (argv[0] is its prefix).
 */
#ifndef GB_CLI_H
#define GB_CLI_H

#include <getopt.h>
#include <stdint.h>
#include <stdio.h>

#include "core/units.h"

/* cli_parse(): --help or --version was printed, the program exits 0. */
#define CLI_DONE 1

#define CLI_WHY_MAX 320

/** Why an option's value was refused, written by the option's callback (empty: no reason). */
struct cli_why {
    char text[CLI_WHY_MAX];
};

/** A program's command line. */
struct cli {
    const char *prog;              /* message prefix and --version name: "gyro-sim" */
    const char *shortopts;         /* getopt_long's; 'h' is --help */
    const struct option *longopts; /* {"help", no_argument, 0, 'h'} among them */
    int version;                   /* the value of --version in @longopts; 0: none */
    void (*usage)(FILE *f);        /* the --help text */
    /* one option @c with its argument @arg (NULL: none) into @cf: 0, or -EINVAL with the
     * reason in @why (cli_parse() clears it first; left empty: the generic message) */
    int (*option)(void *cf, int c, const char *arg, struct cli_why *why);
    /* the operands argv[@first..@argc-1] and the options together: 0, or -EINVAL after
     * a message (NULL: no check) */
    int (*operands)(void *cf, int argc, char **argv, int first);
    const char *hint;   /* of a bad value's generic message: "see --help"; NULL: none */
    int usage_on_error; /* 1: the usage text follows a usage error on stderr */
    /* the values of the options with an argument that may be given more than once
     * (gyro-sim --fault), 0-terminated; any other given twice is a usage error
     * ("PROG: --NAME given twice ('A', then 'B')"); NULL: none may */
    const int *repeatable;
};

/**
 * cli_parse() - parse @argv (@argc words, argv[0] the program) into @cf by @cl: every
 * option through cl->option, then the operands through cl->operands. An option with an
 * argument given twice is a usage error unless cl->repeatable lists it. -h/--help prints
 * cl->usage to stdout, --version "PROG (gyrobench) VERSION"; both stop the parse. A bad
 * option value gets the message of @cl; an unknown option getopt_long's. After any usage
 * error the usage text follows on stderr when cl->usage_on_error.
 * Return: 0, CLI_DONE (help or version printed), or -EINVAL (a usage error, said).
 */
int cli_parse(const struct cli *cl, int argc, char **argv, void *cf);

/**
 * cli_exit_status() - the exit status of a program whose parse returned @rc (not 0):
 * 0 after CLI_DONE, 2 after a usage error.
 */
int cli_exit_status(int rc);

/*
 * The number readers: a whole value or -EINVAL, with the reason in @why (may be NULL)
 * worded for "PROG: --NAME: REASON": "'1e3' is not a whole number", "'0.5s' is not a
 * number", "10 is below the minimum of 20", "1e9 is above the maximum of 100000".
 */

/**
 * cli_double() - @s, a whole floating-point number (strtod) in [@lo, @hi], into *@v.
 * Return: 0, or -EINVAL (no number, trailing text, overflow, NaN, out of range; *@v may
 * have been written).
 */
int cli_double(const char *s, double lo, double hi, double *v, struct cli_why *why);

/**
 * cli_quantity() - @s, a number in the canonical unit of @kind (units.h: Hz, s ...) or a
 * number with a unit of that kind ("100 Hz", "1 kHz", "2 min"), in [@lo, @hi] of the
 * canonical unit, into *@v. Return: 0, or -EINVAL (*@v may have been written).
 */
int cli_quantity(const char *s, enum unit_kind kind, double lo, double hi, double *v,
                 struct cli_why *why);

/**
 * cli_long() - @s, a whole decimal integer (strtol) in [@lo, @hi], into *@v.
 * Return: 0, or -EINVAL (*@v may have been written).
 */
int cli_long(const char *s, long lo, long hi, long *v, struct cli_why *why);

/**
 * cli_ulong() - @s, a whole decimal unsigned integer (strtoul) in [@min, @max], into *@v.
 * Return: 0, or -EINVAL (*@v may have been written).
 */
int cli_ulong(const char *s, unsigned long min, unsigned long max, unsigned long *v,
              struct cli_why *why);

/**
 * cli_u64() - @s, a whole unsigned integer in C notation (strtoull base 0: decimal, 0x
 * hex, 0 octal), no sign, into *@v. Return: 0, or -EINVAL (*@v may have been written).
 */
int cli_u64(const char *s, uint64_t *v, struct cli_why *why);

/**
 * cli_why_set() - a reason into @why (may be NULL), printf-style. Return: -EINVAL.
 */
int cli_why_set(struct cli_why *why, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

#endif

/*
 * cli.h - the command line of every gyrobench program: one getopt_long loop with -h/--help
 * and --version, the message for an option's bad value, the check of the operands and the
 * usage text after a usage error; numeric option values with their range.
 *
 * A program describes its command line in a struct cli (its options, a callback for each
 * option, one for the operands) and calls cli_parse(). Messages go to stderr, prefixed
 * with the program's name: a bad value reads "PROG: invalid value 'ARG' (HINT)", or with
 * the option named "PROG: invalid value 'ARG' of --NAME (HINT)"; an unknown option or a
 * missing argument is said by getopt_long itself (argv[0] is its prefix).
 */
#ifndef GB_CLI_H
#define GB_CLI_H

#include <getopt.h>
#include <stdint.h>
#include <stdio.h>

/* cli_parse(): --help or --version was printed, the program exits 0. */
#define CLI_DONE 1

/** A program's command line. */
struct cli {
    const char *prog;              /* message prefix and --version name: "gyro-sim" */
    const char *shortopts;         /* getopt_long's; 'h' is --help */
    const struct option *longopts; /* {"help", no_argument, 0, 'h'} among them */
    int version;                   /* the value of --version in @longopts; 0: none */
    void (*usage)(FILE *f);        /* the --help text */
    /* one option @c with its argument @arg (NULL: none) into @cf: 0, or -EINVAL */
    int (*option)(void *cf, int c, const char *arg);
    /* the operands argv[@first..@argc-1] and the options together: 0, or -EINVAL after
     * a message (NULL: no check) */
    int (*operands)(void *cf, int argc, char **argv, int first);
    const char *hint;   /* of a bad value's message: "see --help"; NULL: no message */
    int name_option;    /* 1: a bad value's message names its option */
    int usage_on_error; /* 1: the usage text follows a usage error on stderr */
};

/**
 * cli_parse() - parse @argv (@argc words, argv[0] the program) into @cf by @cl: every
 * option through cl->option, then the operands through cl->operands. -h/--help prints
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

/**
 * cli_double() - @s, a whole floating-point number (strtod) in [@lo, @hi], into *@v.
 * Return: 0, or -EINVAL (no number, trailing text, overflow, NaN, out of range; *@v may
 * have been written).
 */
int cli_double(const char *s, double lo, double hi, double *v);

/**
 * cli_long() - @s, a whole decimal integer (strtol) in [@lo, @hi], into *@v.
 * Return: 0, or -EINVAL (*@v may have been written).
 */
int cli_long(const char *s, long lo, long hi, long *v);

/**
 * cli_ulong() - @s, a whole decimal unsigned integer (strtoul) at most @max, into *@v.
 * Return: 0, or -EINVAL (*@v may have been written).
 */
int cli_ulong(const char *s, unsigned long max, unsigned long *v);

/**
 * cli_u64() - @s, a whole unsigned integer in C notation (strtoull base 0: decimal, 0x
 * hex, 0 octal), no sign, into *@v. Return: 0, or -EINVAL (*@v may have been written).
 */
int cli_u64(const char *s, uint64_t *v);

#endif

/*
 * cli.c - the command line's loop, messages and numbers (cli.h).
 */
#include "core/cli.h"

#include <errno.h>
#include <stdlib.h>

/* "PROG: invalid value 'ARG'[ of --NAME] (HINT)" for option @c (@li: its long index). */
static void bad_value(const struct cli *cl, int c, int li, const char *arg)
{
    char shortname[3] = {'-', (char)c, '\0'};
    int named = cl->name_option;

    if (!cl->hint)
        return;
    fprintf(stderr, "%s: invalid value '%s'%s%s%s (%s)\n", cl->prog, arg ? arg : "",
            named ? " of " : "",
            !named    ? ""
            : li >= 0 ? "--"
                      : shortname,
            !named    ? ""
            : li >= 0 ? cl->longopts[li].name
                      : "",
            cl->hint);
}

/* The options. Return: 0, CLI_DONE or -EINVAL. */
static int parse_options(const struct cli *cl, int argc, char **argv, void *cf)
{
    int c, li = -1;

    optind = 0; /* glibc: a fresh scan, also after an earlier one */
    while ((c = getopt_long(argc, argv, cl->shortopts, cl->longopts, &li)) != -1) {
        if (c == 'h') {
            cl->usage(stdout);
            return CLI_DONE;
        }
        if (cl->version && c == cl->version) {
            printf("%s (gyrobench) %s\n", cl->prog, GB_VERSION);
            return CLI_DONE;
        }
        if (c == '?')
            return -EINVAL;
        if (cl->option(cf, c, optarg)) {
            bad_value(cl, c, li, optarg);
            return -EINVAL;
        }
        li = -1;
    }
    return 0;
}

int cli_parse(const struct cli *cl, int argc, char **argv, void *cf)
{
    int rc = parse_options(cl, argc, argv, cf);

    if (rc == 0 && cl->operands)
        rc = cl->operands(cf, argc, argv, optind);
    if (rc < 0) {
        rc = -EINVAL;
        if (cl->usage_on_error)
            cl->usage(stderr);
    }
    return rc;
}

int cli_exit_status(int rc)
{
    return rc == CLI_DONE ? 0 : 2;
}

int cli_double(const char *s, double lo, double hi, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return (end == s || *end || errno || !(*v >= lo && *v <= hi)) ? -EINVAL : 0;
}

int cli_long(const char *s, long lo, long hi, long *v)
{
    char *end;
    errno = 0;
    *v = strtol(s, &end, 10);
    return (end == s || *end || errno || *v < lo || *v > hi) ? -EINVAL : 0;
}

int cli_ulong(const char *s, unsigned long max, unsigned long *v)
{
    char *end;
    errno = 0;
    *v = strtoul(s, &end, 10);
    return (end == s || *end || errno || *v > max) ? -EINVAL : 0;
}

int cli_u64(const char *s, uint64_t *v)
{
    char *end;
    errno = 0;
    if (*s == '-')
        return -EINVAL;
    *v = strtoull(s, &end, 0);
    return (end == s || *end || errno) ? -EINVAL : 0;
}

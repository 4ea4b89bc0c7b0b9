/*
 * cli.c - the command line's loop, messages and numbers (cli.h).
 */
#include "core/cli.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* The option @c (@li: its long index) as written: "--NAME" or "-C". */
static const char *option_name(const struct cli *cl, int c, int li, char *buf, size_t size)
{
    if (li >= 0)
        snprintf(buf, size, "--%s", cl->longopts[li].name);
    else
        snprintf(buf, size, "-%c", (char)c);
    return buf;
}

/* "PROG: --NAME: REASON", else "PROG: invalid value 'ARG' of --NAME (HINT)". */
static void bad_value(const struct cli *cl, int c, int li, const char *arg,
                      const struct cli_why *why)
{
    char name[64];

    option_name(cl, c, li, name, sizeof name);
    if (why->text[0])
        fprintf(stderr, "%s: %s: %s\n", cl->prog, name, why->text);
    else if (cl->hint)
        fprintf(stderr, "%s: invalid value '%s' of %s (%s)\n", cl->prog, arg ? arg : "", name,
                cl->hint);
    else
        fprintf(stderr, "%s: invalid value '%s' of %s\n", cl->prog, arg ? arg : "", name);
}

/* The options seen so far with their first argument, to refuse a second one. */
#define CLI_SEEN_MAX 64
struct seen {
    int val[CLI_SEEN_MAX];
    const char *arg[CLI_SEEN_MAX];
    size_t n;
};

/* Option @c with argument @arg (NULL: none) again? Return: 0, or -EINVAL (said). */
static int given_twice(const struct cli *cl, struct seen *s, int c, int li, const char *arg)
{
    char name[64];

    if (!arg)
        return 0;
    for (const int *r = cl->repeatable; r && *r; r++)
        if (*r == c)
            return 0;
    for (size_t i = 0; i < s->n; i++)
        if (s->val[i] == c) {
            fprintf(stderr, "%s: %s given twice ('%s', then '%s'): give it once\n", cl->prog,
                    option_name(cl, c, li, name, sizeof name), s->arg[i], arg);
            return -EINVAL;
        }
    if (s->n < CLI_SEEN_MAX) {
        s->val[s->n] = c;
        s->arg[s->n++] = arg;
    }
    return 0;
}

/* The options. Return: 0, CLI_DONE or -EINVAL. */
static int parse_options(const struct cli *cl, int argc, char **argv, void *cf)
{
    struct seen seen = {.n = 0};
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
        if (c == '?' || given_twice(cl, &seen, c, li, optarg))
            return -EINVAL;
        struct cli_why why = {""};
        if (cl->option(cf, c, optarg, &why)) {
            bad_value(cl, c, li, optarg, &why);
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

int cli_why_set(struct cli_why *why, const char *fmt, ...)
{
    va_list ap;

    if (why) {
        va_start(ap, fmt);
        vsnprintf(why->text, sizeof why->text, fmt, ap);
        va_end(ap);
    }
    return -EINVAL;
}

/* @v as %.6g with the exponent's leading zeros dropped: 1e-06 -> 1e-6. */
static const char *num_text(double v, char *buf, size_t size)
{
    char *e;

    snprintf(buf, size, "%.6g", v);
    e = strchr(buf, 'e');
    if (e) {
        char *d = e + 1 + (e[1] == '-' || e[1] == '+');
        char *z = d;
        while (*z == '0' && z[1])
            z++;
        memmove(e[1] == '+' ? e + 1 : d, z, strlen(z) + 1);
    }
    return buf;
}

/* The range's reason for @s, a number outside [lo, hi]. */
static int out_of_range(const char *s, double v, double lo, double hi, struct cli_why *why)
{
    char b[32];

    if (v < lo)
        return cli_why_set(why, "%s is below the minimum of %s", s, num_text(lo, b, sizeof b));
    return cli_why_set(why, "%s is above the maximum of %s", s, num_text(hi, b, sizeof b));
}

/* "0,5": a decimal comma, read as 0 by strtod; the message shows the number with a point. */
static int decimal_comma(const char *s, const char *comma, struct cli_why *why)
{
    return cli_why_set(why, "'%s' is not a number (a decimal comma? write %.*s.%s)", s,
                       (int)(comma - s), s, comma + 1);
}

int cli_double(const char *s, double lo, double hi, double *v, struct cli_why *why)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    if (end != s && *end == ',' && isdigit((unsigned char)end[1]))
        return decimal_comma(s, end, why);
    if (end == s || *end || isnan(*v))
        return cli_why_set(why, "'%s' is not a number", s);
    if (errno || isinf(*v))
        return cli_why_set(why, "'%s' is out of range", s);
    return *v >= lo && *v <= hi ? 0 : out_of_range(s, *v, lo, hi, why);
}

int cli_quantity(const char *s, enum unit_kind kind, double lo, double hi, double *v,
                 struct cli_why *why)
{
    const char *uwhy = NULL;
    char *end;

    errno = 0;
    strtod(s, &end);
    if (end == s || !*end || (*end == ',' && isdigit((unsigned char)end[1])))
        return cli_double(s, lo, hi, v, why);
    if (unit_parse(s, kind, v, &uwhy))
        return cli_why_set(why, "'%s': %s", s, uwhy ? uwhy : "not a number");
    return *v >= lo && *v <= hi ? 0 : out_of_range(s, *v, lo, hi, why);
}

/* A whole integer's reason: no digits or trailing text (1e3, 12a, 0.5). */
static int not_whole(const char *s, const char *what, struct cli_why *why)
{
    return cli_why_set(why, "'%s' is not a whole number (%s)", s, what);
}

int cli_long(const char *s, long lo, long hi, long *v, struct cli_why *why)
{
    char *end;
    errno = 0;
    *v = strtol(s, &end, 10);
    if (end == s || *end)
        return not_whole(s, "a decimal integer", why);
    if (errno || *v < lo || *v > hi)
        return cli_why_set(why, "%s is %s the %s of %ld", s, *v < lo ? "below" : "above",
                           *v < lo ? "minimum" : "maximum", *v < lo ? lo : hi);
    return 0;
}

int cli_ulong(const char *s, unsigned long min, unsigned long max, unsigned long *v,
              struct cli_why *why)
{
    char *end;
    errno = 0;
    *v = strtoul(s, &end, 10);
    if (end == s || *end || strchr(s, '-'))
        return not_whole(s, "a decimal integer, no sign", why);
    if (errno || *v > max)
        return cli_why_set(why, "%s is above the maximum of %lu", s, max);
    if (*v < min)
        return cli_why_set(why, "%s is below the minimum of %lu", s, min);
    return 0;
}

int cli_u64(const char *s, uint64_t *v, struct cli_why *why)
{
    char *end;
    errno = 0;
    if (*s == '-')
        return not_whole(s, "unsigned: decimal, 0x hex or 0 octal", why);
    *v = strtoull(s, &end, 0);
    if (end == s || *end)
        return not_whole(s, "unsigned: decimal, 0x hex or 0 octal", why);
    if (errno)
        return cli_why_set(why, "%s is above the maximum of 18446744073709551615", s);
    return 0;
}

/*
 * test_cli.c - the command-line helper (core/cli.c): a bad value's message naming its
 * option, with the reason the number readers give (the range, "not a whole number") or
 * the generic one, getopt_long's message for an unknown option followed by the usage
 * text, --help and --version stopping the parse (CLI_DONE, text on stdout), the
 * operands' check, an option given twice, a second parse starting afresh, the exit
 * statuses, and the numeric values with their ranges, units and reasons. stdout and stderr are
 * captured through temporary files.
 */
#include "testutil.h"

#include "core/cli.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#define USAGE_TEXT "usage: prog [--count N] [-q] ARG\n"

struct opts {
    double count;
    int quiet;
    int calls;    /* options seen */
    int operands; /* operands seen by the check, -1: not called */
    const char *first;
};

static void usage(FILE *f)
{
    fputs(USAGE_TEXT, f);
}

static int option(void *arg, int c, const char *optarg, struct cli_why *why)
{
    struct opts *o = arg;
    o->calls++;
    switch (c) {
    case 'n':
        return cli_double(optarg, 1, 100, &o->count, why);
    case 'w': /* a word option refused without a reason: the generic message */
        return strcmp(optarg, "yes") == 0 ? 0 : -EINVAL;
    case 't': /* repeatable */
        return 0;
    case 'q':
        o->quiet = 1;
        return 0;
    default:
        return -EINVAL;
    }
}

/* Exactly one operand. */
static int operands(void *arg, int argc, char **argv, int first)
{
    struct opts *o = arg;
    o->operands = argc - first;
    if (argc - first != 1) {
        fprintf(stderr, "prog: need one ARG\n");
        return -EINVAL;
    }
    o->first = argv[first];
    return 0;
}

static const struct option longopts[] = {{"count", required_argument, 0, 'n'},
                                         {"word", required_argument, 0, 'w'},
                                         {"tag", required_argument, 0, 't'},
                                         {"quiet", no_argument, 0, 'q'},
                                         {"help", no_argument, 0, 'h'},
                                         {"version", no_argument, 0, 'V'},
                                         {0, 0, 0, 0}};

static const int repeatable[] = {'t', 0};

static const struct cli named = {.prog = "prog sub",
                                 .shortopts = "n:w:t:qh",
                                 .longopts = longopts,
                                 .usage = usage,
                                 .option = option,
                                 .operands = operands,
                                 .hint = "prog sub -h",
                                 .repeatable = repeatable};

static const struct cli plain = {.prog = "prog",
                                 .shortopts = "n:w:t:qh",
                                 .longopts = longopts,
                                 .version = 'V',
                                 .usage = usage,
                                 .option = option,
                                 .operands = operands,
                                 .hint = "see --help",
                                 .usage_on_error = 1};

/* What a parse printed, and what it returned. */
struct run {
    int rc;
    char out[1024], err[1024];
};

static void slurp(FILE *f, char *buf, size_t size)
{
    rewind(f);
    size_t n = fread(buf, 1, size - 1, f);
    buf[n] = '\0';
    fclose(f);
}

/* cli_parse(@cl) of the NULL-terminated words @words into @o, stdout and stderr captured. */
static void parse(const struct cli *cl, const char *const *words, struct opts *o, struct run *r)
{
    char *argv[16];
    int argc = 0;
    while (words[argc]) {
        argv[argc] = (char *)words[argc];
        argc++;
    }
    argv[argc] = NULL;
    *o = (struct opts){.operands = -1};

    FILE *out = tmpfile(), *err = tmpfile();
    assert_non_null(out);
    assert_non_null(err);
    fflush(stdout);
    fflush(stderr);
    int saved_out = dup(STDOUT_FILENO), saved_err = dup(STDERR_FILENO);
    dup2(fileno(out), STDOUT_FILENO);
    dup2(fileno(err), STDERR_FILENO);
    r->rc = cli_parse(cl, argc, argv, o);
    fflush(stdout);
    fflush(stderr);
    dup2(saved_out, STDOUT_FILENO);
    dup2(saved_err, STDERR_FILENO);
    close(saved_out);
    close(saved_err);
    slurp(out, r->out, sizeof r->out);
    slurp(err, r->err, sizeof r->err);
}

static void test_cli_bad_value_names_option(void **state)
{
    struct opts o;
    struct run r;
    (void)state;

    parse(&named, (const char *[]){"sub", "--count", "abc", "x", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL);
    assert_string_equal(r.err, "prog sub: --count: 'abc' is not a number\n");
    assert_string_equal(r.out, "");
    assert_int_equal(o.operands, -1); /* the operands are not looked at after a bad value */

    /* the short spelling is named as given; out of range says the range */
    parse(&named, (const char *[]){"sub", "-q", "-n", "1000", "x", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL);
    assert_string_equal(r.err, "prog sub: -n: 1000 is above the maximum of 100\n");
    assert_int_equal(o.quiet, 1);

    /* no reason given: the generic message, still naming the option */
    parse(&named, (const char *[]){"sub", "--word", "no", "x", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL);
    assert_string_equal(r.err, "prog sub: invalid value 'no' of --word (prog sub -h)\n");
}

static void test_cli_bad_value_plain_then_usage(void **state)
{
    struct opts o;
    struct run r;
    (void)state;

    parse(&plain, (const char *[]){"prog", "--count=7x", "x", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL);
    assert_string_equal(r.err, "prog: --count: '7x' is not a number\n" USAGE_TEXT);
    parse(&plain, (const char *[]){"prog", "-w", "no", "x", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL);
    assert_string_equal(r.err, "prog: invalid value 'no' of -w (see --help)\n" USAGE_TEXT);

    /* no hint: the option and its reason still, then the usage text */
    struct cli silent = plain;
    silent.hint = NULL;
    parse(&silent, (const char *[]){"prog", "--count", "0", "x", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL);
    assert_string_equal(r.err, "prog: --count: 0 is below the minimum of 1\n" USAGE_TEXT);
    parse(&silent, (const char *[]){"prog", "--word", "no", "x", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL);
    assert_string_equal(r.err, "prog: invalid value 'no' of --word\n" USAGE_TEXT);
}

static void test_cli_unknown_option(void **state)
{
    struct opts o;
    struct run r;
    (void)state;

    parse(&plain, (const char *[]){"prog", "--bogus", "x", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL);
    assert_string_equal(r.err, "prog: unrecognized option '--bogus'\n" USAGE_TEXT);
    assert_int_equal(o.calls, 0);
    assert_int_equal(o.operands, -1);

    /* a missing argument is getopt_long's message too; no usage where not asked for */
    parse(&named, (const char *[]){"sub", "x", "--count", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL);
    assert_string_equal(r.err, "sub: option '--count' requires an argument\n");
}

static void test_cli_help(void **state)
{
    struct opts o;
    struct run r;
    (void)state;

    /* --help stops the parse: the bad value after it is never read */
    parse(&plain, (const char *[]){"prog", "-q", "--help", "--count", "abc", NULL}, &o, &r);
    assert_int_equal(r.rc, CLI_DONE);
    assert_string_equal(r.out, USAGE_TEXT);
    assert_string_equal(r.err, "");
    assert_int_equal(o.calls, 1);
    assert_int_equal(o.operands, -1);
    assert_int_equal(cli_exit_status(r.rc), 0);

    parse(&named, (const char *[]){"sub", "-h", NULL}, &o, &r);
    assert_int_equal(r.rc, CLI_DONE);
    assert_string_equal(r.out, USAGE_TEXT);
}

static void test_cli_version(void **state)
{
    struct opts o;
    struct run r;
    (void)state;

    parse(&plain, (const char *[]){"prog", "--version", NULL}, &o, &r);
    assert_int_equal(r.rc, CLI_DONE);
    assert_string_equal(r.out, "prog (gyrobench) " GB_VERSION "\n");
    assert_string_equal(r.err, "");

    /* without .version, --version is just another option: the program's to refuse */
    parse(&named, (const char *[]){"sub", "--version", "x", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL);
    assert_string_equal(r.out, "");
    assert_int_equal(o.calls, 1);
}

static void test_cli_operands_checked(void **state)
{
    struct opts o;
    struct run r;
    (void)state;

    /* options and operands in any order (getopt_long permutes) */
    parse(&plain, (const char *[]){"prog", "x", "--count", "2.5", "-q", NULL}, &o, &r);
    assert_int_equal(r.rc, 0);
    assert_string_equal(r.err, "");
    assert_true(o.count == 2.5);
    assert_int_equal(o.quiet, 1);
    assert_int_equal(o.operands, 1);
    assert_string_equal(o.first, "x");

    parse(&plain, (const char *[]){"prog", "x", "y", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL);
    assert_string_equal(r.err, "prog: need one ARG\n" USAGE_TEXT);
    assert_int_equal(o.operands, 2);
    assert_int_equal(cli_exit_status(r.rc), 2);
}

static void test_cli_option_given_twice(void **state)
{
    struct opts o;
    struct run r;
    (void)state;

    /* a second value would replace the first: refused, both named, in either spelling */
    parse(&plain, (const char *[]){"prog", "--count", "2", "x", "-n", "3", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL);
    assert_string_equal(r.err, "prog: -n given twice ('2', then '3'): give it once\n" USAGE_TEXT);
    assert_int_equal(o.operands, -1);
    parse(&plain, (const char *[]){"prog", "-w", "yes", "--word=yes", "x", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL);
    assert_string_equal(r.err,
                        "prog: --word given twice ('yes', then 'yes'): give it once\n" USAGE_TEXT);
    /* flags may repeat; so may the options the program lists as repeatable */
    parse(&named, (const char *[]){"sub", "-q", "-q", "--tag", "a", "-t", "b", "x", NULL}, &o, &r);
    assert_int_equal(r.rc, 0);
    assert_string_equal(r.err, "");
    parse(&plain, (const char *[]){"prog", "--tag", "a", "-t", "b", "x", NULL}, &o, &r);
    assert_int_equal(r.rc, -EINVAL); /* not repeatable there */
}

static void test_cli_second_parse_starts_afresh(void **state)
{
    struct opts o;
    struct run r;
    (void)state;

    /* the first stops in the middle of "-hq"; the second must not resume there */
    parse(&plain, (const char *[]){"prog", "-hq", "x", NULL}, &o, &r);
    assert_int_equal(r.rc, CLI_DONE);
    parse(&plain, (const char *[]){"prog", "-n", "3", "y", NULL}, &o, &r);
    assert_int_equal(r.rc, 0);
    assert_true(o.count == 3.0);
    assert_int_equal(o.quiet, 0);
    assert_string_equal(o.first, "y");
}

static void test_cli_numbers_in_range(void **state)
{
    double d;
    long l;
    unsigned long u;
    uint64_t q;
    (void)state;

    assert_int_equal(cli_double("0.5", 0.5, 1, &d, NULL), 0);
    assert_true(d == 0.5);
    assert_int_equal(cli_double("1e3", 0, 1000, &d, NULL), 0);
    assert_int_equal(cli_double("1.0001", 0, 1, &d, NULL), -EINVAL);
    assert_int_equal(cli_double("", 0, 1, &d, NULL), -EINVAL);
    assert_int_equal(cli_double("0.5s", 0, 1, &d, NULL), -EINVAL);
    assert_int_equal(cli_double("nan", 0, 1, &d, NULL), -EINVAL);
    assert_int_equal(cli_double("1e999", 0, 1e308, &d, NULL), -EINVAL);

    assert_int_equal(cli_long("600000", 0, 600000, &l, NULL), 0);
    assert_int_equal(l, 600000);
    assert_int_equal(cli_long("-1", 0, 10, &l, NULL), -EINVAL);
    assert_int_equal(cli_long("0x10", 0, 100, &l, NULL), -EINVAL); /* decimal only */

    assert_int_equal(cli_ulong("7", 0, 7, &u, NULL), 0);
    assert_int_equal(u, 7);
    assert_int_equal(cli_ulong("8", 0, 7, &u, NULL), -EINVAL);
    assert_int_equal(cli_ulong("19", 20, 100, &u, NULL), -EINVAL);
    assert_int_equal(cli_ulong("-1", 0, ~0ul, &u, NULL), -EINVAL); /* strtoul would wrap */
    assert_int_equal(cli_ulong("1e3", 0, ~0ul, &u, NULL), -EINVAL);
    assert_int_equal(cli_ulong("99999999999999999999999", 0, ~0ul, &u, NULL), -EINVAL);

    assert_int_equal(cli_u64("0x10", &q, NULL), 0);
    assert_int_equal(q, 16);
    assert_int_equal(cli_u64("18446744073709551615", &q, NULL), 0);
    assert_true(q == UINT64_MAX);
    assert_int_equal(cli_u64("-1", &q, NULL), -EINVAL);
    assert_int_equal(cli_u64("18446744073709551616", &q, NULL), -EINVAL);
    assert_int_equal(cli_u64("12a", &q, NULL), -EINVAL);
    assert_int_equal(cli_u64("1e3", &q, NULL), -EINVAL); /* not seed 1 */
}

/* The reasons, worded for "PROG: --NAME: REASON". */
static void test_cli_numbers_say_why(void **state)
{
    struct cli_why w = {""};
    double d;
    long l;
    unsigned long u;
    uint64_t q;
    (void)state;

    assert_int_equal(cli_ulong("10", 20, 100000, &u, &w), -EINVAL);
    assert_string_equal(w.text, "10 is below the minimum of 20");
    assert_int_equal(cli_ulong("100001", 20, 100000, &u, &w), -EINVAL);
    assert_string_equal(w.text, "100001 is above the maximum of 100000");
    assert_int_equal(cli_ulong("2.5", 0, 7, &u, &w), -EINVAL);
    assert_string_equal(w.text, "'2.5' is not a whole number (a decimal integer, no sign)");
    assert_int_equal(cli_u64("1e3", &q, &w), -EINVAL);
    assert_string_equal(w.text,
                        "'1e3' is not a whole number (unsigned: decimal, 0x hex or 0 octal)");
    assert_int_equal(cli_u64("99999999999999999999", &q, &w), -EINVAL);
    assert_string_equal(w.text,
                        "99999999999999999999 is above the maximum of 18446744073709551615");
    assert_int_equal(cli_long("-5", 0, 600000, &l, &w), -EINVAL);
    assert_string_equal(w.text, "-5 is below the minimum of 0");
    assert_int_equal(cli_double("95", 0.5, 0.999, &d, &w), -EINVAL);
    assert_string_equal(w.text, "95 is above the maximum of 0.999");
    assert_int_equal(cli_double("1e-9", 1e-6, 1e7, &d, &w), -EINVAL);
    assert_string_equal(w.text, "1e-9 is below the minimum of 1e-6");
    assert_int_equal(cli_double("2e8", 1e-6, 1e7, &d, &w), -EINVAL);
    assert_string_equal(w.text, "2e8 is above the maximum of 1e7");
    assert_int_equal(cli_double("0,05", 0, 1, &d, &w), -EINVAL);
    assert_string_equal(w.text, "'0,05' is not a number (a decimal comma? write 0.05)");
    assert_int_equal(cli_quantity("0,5 Hz", UNIT_FREQ, 1e-6, 1e7, &d, &w), -EINVAL);
    assert_string_equal(w.text, "'0,5 Hz' is not a number (a decimal comma? write 0.5 Hz)");
    assert_int_equal(cli_double("1e999", 0, 1e308, &d, &w), -EINVAL);
    assert_string_equal(w.text, "'1e999' is out of range");
}

/* A quantity: a plain number in the canonical unit, or with a unit of its kind. */
static void test_cli_quantity_with_unit(void **state)
{
    struct cli_why w = {""};
    double d;
    (void)state;

    assert_int_equal(cli_quantity("100", UNIT_FREQ, 1e-6, 1e7, &d, &w), 0);
    assert_true(d == 100.0);
    assert_int_equal(cli_quantity("100 Hz", UNIT_FREQ, 1e-6, 1e7, &d, &w), 0);
    assert_true(d == 100.0);
    assert_int_equal(cli_quantity("1 kHz", UNIT_FREQ, 1e-6, 1e7, &d, &w), 0);
    assert_true(d == 1000.0);
    assert_int_equal(cli_quantity("2 min", UNIT_TIME, 0.1, 86400, &d, &w), 0);
    assert_true(d == 120.0);
    assert_int_equal(cli_quantity("100 deg/s", UNIT_FREQ, 1e-6, 1e7, &d, &w), -EINVAL);
    assert_non_null(strstr(w.text, "'100 deg/s': "));
    assert_int_equal(cli_quantity("20 MHz", UNIT_FREQ, 1e-6, 1e7, &d, &w), -EINVAL);
    assert_int_equal(cli_quantity("1e8 Hz", UNIT_FREQ, 1e-6, 1e7, &d, &w), -EINVAL);
    assert_string_equal(w.text, "1e8 Hz is above the maximum of 1e7");
    assert_int_equal(cli_quantity("Hz", UNIT_FREQ, 1e-6, 1e7, &d, &w), -EINVAL);
    assert_string_equal(w.text, "'Hz' is not a number");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cli_bad_value_names_option),
        cmocka_unit_test(test_cli_bad_value_plain_then_usage),
        cmocka_unit_test(test_cli_unknown_option),
        cmocka_unit_test(test_cli_help),
        cmocka_unit_test(test_cli_version),
        cmocka_unit_test(test_cli_operands_checked),
        cmocka_unit_test(test_cli_second_parse_starts_afresh),
        cmocka_unit_test(test_cli_numbers_in_range),
        cmocka_unit_test(test_cli_numbers_say_why),
        cmocka_unit_test(test_cli_quantity_with_unit),
        cmocka_unit_test(test_cli_option_given_twice),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

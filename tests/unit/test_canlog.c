/*
 * test_canlog.c - candump -L log lines (core/canlog.c): the canlog.h example line,
 * format -> parse round trips of every frame kind, the variants real logs contain
 * (9-digit timestamps, " T"/" R", lower-case hex, '.', "_9".."_F", CRLF), skipped lines,
 * and a catalogue of malformed lines that must be refused with a reason.
 */
#include "testutil.h"

#include "core/canlog.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define EXAMPLE "(1700000000.123456) vcan0 250#55BF2280140007C3"

static const uint8_t example_data[8] = {0x55, 0xBF, 0x22, 0x80, 0x14, 0x00, 0x07, 0xC3};

static struct canlog_frame make_frame(enum canlog_kind kind, uint32_t id, bool ext, unsigned len)
{
    struct canlog_frame f;

    memset(&f, 0, sizeof f);
    f.sec = 1700000000u;
    f.nsec = 123456000u;
    strcpy(f.iface, "vcan0");
    f.kind = kind;
    f.can_id = id;
    f.extended = ext;
    f.len = (uint8_t)len;
    for (unsigned i = 0; i < len && kind != CANLOG_REMOTE; i++)
        f.data[i] = (uint8_t)(0xA0u + i * 7u);
    return f;
}

static void assert_same_frame(const struct canlog_frame *a, const struct canlog_frame *b)
{
    assert_int_equal(a->sec, b->sec);
    assert_int_equal(a->nsec, b->nsec);
    assert_string_equal(a->iface, b->iface);
    assert_int_equal(a->kind, b->kind);
    assert_int_equal(a->can_id, b->can_id);
    assert_int_equal(a->extended, b->extended);
    assert_int_equal(a->len, b->len);
    assert_int_equal(a->raw_dlc, b->raw_dlc);
    assert_int_equal(a->fd_flags, b->fd_flags);
    assert_memory_equal(a->data, b->data, a->len);
}

/* Format @in, compare with @want (if not NULL), parse it back, compare fields. */
static void round_trip(const struct canlog_frame *in, const char *want)
{
    char buf[CANLOG_LINE_MAX];
    struct canlog_frame out;
    const char *why = "unset";
    int n = canlog_format(in, buf, sizeof buf);

    assert_true(n > 0);
    assert_int_equal((size_t)n, strlen(buf));
    assert_int_equal(buf[n - 1], '\n');
    if (want)
        assert_string_equal(buf, want);
    assert_int_equal(canlog_parse(buf, &out, &why), 0);
    assert_null(why);
    assert_same_frame(in, &out);
}

static int parse(const char *line, struct canlog_frame *f)
{
    const char *why = NULL;
    int rc = canlog_parse(line, f, &why);

    if (rc < 0)
        print_message("  parse(\"%.60s\"): %s\n", line, why ? why : "(no reason)");
    return rc;
}

static void test_canlog_format_example(void **state)
{
    struct canlog_frame f = make_frame(CANLOG_DATA, 0x250, false, 8);
    char buf[CANLOG_LINE_MAX];

    (void)state;
    memcpy(f.data, example_data, 8);
    f.nsec = 123456789u; /* truncated, not rounded */
    assert_int_equal(canlog_format(&f, buf, sizeof buf), (int)strlen(EXAMPLE "\n"));
    assert_string_equal(buf, EXAMPLE "\n");
}

static void test_canlog_parse_example(void **state)
{
    struct canlog_frame f;

    (void)state;
    assert_int_equal(parse(EXAMPLE "\n", &f), 0);
    assert_int_equal(f.sec, 1700000000u);
    assert_int_equal(f.nsec, 123456000u);
    assert_string_equal(f.iface, "vcan0");
    assert_int_equal(f.kind, CANLOG_DATA);
    assert_int_equal(f.can_id, 0x250);
    assert_false(f.extended);
    assert_int_equal(f.len, 8);
    assert_int_equal(f.raw_dlc, 0);
    assert_memory_equal(f.data, example_data, 8);
}

static void test_canlog_format_small_timestamp_and_buffer(void **state)
{
    struct canlog_frame f = make_frame(CANLOG_DATA, 0x1, false, 0);
    char buf[CANLOG_LINE_MAX];
    const char *want = "(0000000042.000007) can1 001#\n";
    int n;

    (void)state;
    f.sec = 42;
    f.nsec = 7999;
    strcpy(f.iface, "can1");
    n = canlog_format(&f, buf, sizeof buf);
    assert_string_equal(buf, want);
    assert_int_equal(n, (int)strlen(want));
    assert_int_equal(canlog_format(&f, buf, (size_t)n + 1), n); /* exact fit */
    assert_int_equal(canlog_format(&f, buf, (size_t)n), -ENOSPC);
    assert_string_equal(buf, "");
    assert_int_equal(canlog_format(&f, buf, 0), -ENOSPC);
}

static void test_canlog_round_trip_classic(void **state)
{
    (void)state;
    for (unsigned len = 0; len <= 8; len++) {
        struct canlog_frame f = make_frame(CANLOG_DATA, 0x7FF, false, len);
        round_trip(&f, NULL);
    }
    struct canlog_frame f = make_frame(CANLOG_DATA, 0x000, false, 2);
    round_trip(&f, "(1700000000.123456) vcan0 000#A0A7\n");
}

static void test_canlog_round_trip_extended(void **state)
{
    struct canlog_frame f = make_frame(CANLOG_DATA, 0x1FFFFFFF, true, 3);

    (void)state;
    round_trip(&f, "(1700000000.123456) vcan0 1FFFFFFF#A0A7AE\n");
    f = make_frame(CANLOG_DATA, 0x250, true, 1); /* small id, still 8 digits */
    round_trip(&f, "(1700000000.123456) vcan0 00000250#A0\n");
}

static void test_canlog_round_trip_remote(void **state)
{
    struct canlog_frame f = make_frame(CANLOG_REMOTE, 0x123, false, 0);

    (void)state;
    round_trip(&f, "(1700000000.123456) vcan0 123#R\n");
    f.len = 4;
    round_trip(&f, "(1700000000.123456) vcan0 123#R4\n");
    f = make_frame(CANLOG_REMOTE, 0x12345678, true, 8);
    round_trip(&f, "(1700000000.123456) vcan0 12345678#R8\n");
    f.raw_dlc = 0xC;
    round_trip(&f, "(1700000000.123456) vcan0 12345678#R8_C\n");
}

static void test_canlog_round_trip_fd(void **state)
{
    static const unsigned lens[] = {0, 1, 8, 12, 16, 20, 24, 32, 48, 64};
    struct canlog_frame f = make_frame(CANLOG_FD, 0x123, false, 3);

    (void)state;
    f.fd_flags = 0x01;
    round_trip(&f, "(1700000000.123456) vcan0 123##1A0A7AE\n");
    for (size_t i = 0; i < sizeof lens / sizeof lens[0]; i++) {
        f = make_frame(CANLOG_FD, 0x1ABCDEF0, true, lens[i]);
        f.fd_flags = (uint8_t)(i & 3u);
        round_trip(&f, NULL);
    }
}

static void test_canlog_round_trip_error(void **state)
{
    struct canlog_frame f = make_frame(CANLOG_ERROR, 0x004, true, 8);

    (void)state;
    round_trip(&f, "(1700000000.123456) vcan0 20000004#A0A7AEB5BCC3CAD1\n");
    f = make_frame(CANLOG_ERROR, 0x1FFFFFFF, true, 0);
    round_trip(&f, "(1700000000.123456) vcan0 3FFFFFFF#\n");
}

static void test_canlog_round_trip_raw_dlc(void **state)
{
    char want[CANLOG_LINE_MAX];

    (void)state;
    for (unsigned dlc = 9; dlc <= 15; dlc++) {
        struct canlog_frame f = make_frame(CANLOG_DATA, 0x250, false, 8);
        memcpy(f.data, example_data, 8);
        f.raw_dlc = (uint8_t)dlc;
        assert_true(snprintf(want, sizeof want, EXAMPLE "_%X\n", dlc) > 0);
        round_trip(&f, want);
    }
}

static void test_canlog_format_rejects_unrepresentable(void **state)
{
    char buf[CANLOG_LINE_MAX];
    struct canlog_frame f;

    (void)state;
    f = make_frame(CANLOG_DATA, 0x800, false, 0);
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    f = make_frame(CANLOG_DATA, 0x20000000, true, 0);
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    f = make_frame(CANLOG_DATA, 0x123, false, 8);
    f.len = 9;
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    f.len = 7;
    f.raw_dlc = 9; /* raw DLC needs len 8 */
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    f.len = 8;
    f.raw_dlc = 8;
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    f = make_frame(CANLOG_REMOTE, 0x123, false, 9);
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    f = make_frame(CANLOG_FD, 0x123, false, 9);
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    f.len = 65;
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    f = make_frame(CANLOG_ERROR, 0x20000000, true, 8);
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    f = make_frame(CANLOG_DATA, 0x123, false, 1);
    f.iface[0] = '\0';
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    memset(f.iface, 'x', sizeof f.iface); /* no NUL within 16 */
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    strcpy(f.iface, "can 0");
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    f = make_frame(CANLOG_DATA, 0x123, false, 1);
    f.nsec = 1000000000u;
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    f = make_frame((enum canlog_kind)7, 0x123, false, 1);
    assert_int_equal(canlog_format(&f, buf, sizeof buf), -EINVAL);
    assert_int_equal(canlog_format(NULL, buf, sizeof buf), -EINVAL);
}

static void test_canlog_format_longest_line_fits(void **state)
{
    struct canlog_frame f = make_frame(CANLOG_FD, 0x1FFFFFFF, true, 64);
    char buf[CANLOG_LINE_MAX];

    (void)state;
    f.sec = UINT64_MAX;
    strcpy(f.iface, "abcdefghijklmno");
    f.fd_flags = 3;
    assert_true(canlog_format(&f, buf, sizeof buf) > 0);
    round_trip(&f, NULL);
}

static void test_canlog_parse_nine_digit_timestamp(void **state)
{
    struct canlog_frame f;

    (void)state;
    assert_int_equal(parse("(1700000000.123456789) vcan0 250#01", &f), 0);
    assert_int_equal(f.sec, 1700000000u);
    assert_int_equal(f.nsec, 123456789u);
    assert_int_equal(parse("(0.000000001) vcan0 250#01", &f), 0);
    assert_int_equal(f.sec, 0);
    assert_int_equal(f.nsec, 1);
    assert_int_equal(parse("(18446744073709551615.999999) vcan0 250#", &f), 0);
    assert_int_equal(f.sec, UINT64_MAX);
    assert_int_equal(f.nsec, 999999000u);
}

static void test_canlog_parse_direction_suffix(void **state)
{
    struct canlog_frame f;

    (void)state;
    assert_int_equal(parse(EXAMPLE " T", &f), 0);
    assert_memory_equal(f.data, example_data, 8);
    assert_int_equal(parse(EXAMPLE " R\n", &f), 0);
    assert_int_equal(f.len, 8);
    assert_int_equal(parse(EXAMPLE " T\r\n", &f), 0);
    assert_int_equal(parse("(1700000000.123456) vcan0 123#R T", &f), 0);
    assert_int_equal(f.kind, CANLOG_REMOTE);
    assert_int_equal(parse("(1700000000.123456) vcan0 123# R", &f), 0);
    assert_int_equal(f.len, 0);
}

static void test_canlog_parse_lower_case_and_dots(void **state)
{
    struct canlog_frame f;

    (void)state;
    assert_int_equal(parse("(1700000000.123456) vcan0 250#55bf2280140007c3", &f), 0);
    assert_memory_equal(f.data, example_data, 8);
    assert_int_equal(parse("(1700000000.123456) vcan0 250#55.BF.22.80.14.00.07.C3", &f), 0);
    assert_int_equal(f.len, 8);
    assert_memory_equal(f.data, example_data, 8);
    assert_int_equal(parse("(1700000000.123456) vcan0 250#55BF.2280.140007C3", &f), 0);
    assert_memory_equal(f.data, example_data, 8);
    assert_int_equal(parse("(1700000000.123456) vcan0 1abcdef0#.aa.bb", &f), 0);
    assert_int_equal(f.can_id, 0x1ABCDEF0);
    assert_true(f.extended);
    assert_int_equal(f.len, 2);
    assert_int_equal(parse("(1700000000.123456) vcan0 7ff##3.01.02", &f), 0);
    assert_int_equal(f.kind, CANLOG_FD);
    assert_int_equal(f.can_id, 0x7FF);
    assert_int_equal(f.fd_flags, 3);
    assert_int_equal(f.len, 2);
    assert_int_equal(parse("(1700000000.123456) vcan0 7ff#r", &f), 0);
    assert_int_equal(f.kind, CANLOG_REMOTE);
}

static void test_canlog_parse_raw_dlc_suffix(void **state)
{
    static const char hex[] = "9ABCDEFabcdef";
    char line[128];
    struct canlog_frame f;

    (void)state;
    for (size_t i = 0; hex[i]; i++) {
        int n = snprintf(line, sizeof line, EXAMPLE "_%c", hex[i]);
        assert_true(n > 0);
        assert_int_equal(parse(line, &f), 0);
        assert_int_equal(f.raw_dlc, i < 7 ? 9 + i : 10 + (i - 7));
        assert_int_equal(f.len, 8);
        assert_memory_equal(f.data, example_data, 8);
    }
    assert_int_equal(parse(EXAMPLE "_F T\n", &f), 0);
    assert_int_equal(f.raw_dlc, 15);
    assert_int_equal(parse("(1700000000.123456) vcan0 123#R8_9", &f), 0);
    assert_int_equal(f.kind, CANLOG_REMOTE);
    assert_int_equal(f.raw_dlc, 9);
}

static void test_canlog_parse_fd_flags_masked(void **state)
{
    struct canlog_frame f;

    (void)state;
    assert_int_equal(parse("(1700000000.123456) vcan0 123##5", &f), 0); /* FDF|BRS */
    assert_int_equal(f.fd_flags, 0x01);
    assert_int_equal(f.len, 0);
    assert_int_equal(parse("(1700000000.123456) vcan0 123##F00", &f), 0);
    assert_int_equal(f.fd_flags, 0x03);
    assert_int_equal(parse("(1700000000.123456) vcan0 123##c00", &f), 0);
    assert_int_equal(f.fd_flags, 0x00);
}

static void test_canlog_parse_error_frame(void **state)
{
    struct canlog_frame f;

    (void)state;
    assert_int_equal(parse("(1700000000.123456) vcan0 20000080#0000000000000000", &f), 0);
    assert_int_equal(f.kind, CANLOG_ERROR);
    assert_int_equal(f.can_id, 0x80);
    assert_int_equal(f.len, 8);
    assert_int_equal(parse("(1700000000.123456) vcan0 3fffffff#", &f), 0);
    assert_int_equal(f.kind, CANLOG_ERROR);
    assert_int_equal(f.can_id, 0x1FFFFFFF);
}

static void test_canlog_parse_skips_non_frames(void **state)
{
    static const char *const skip[] = {
        "",
        "\n",
        "\r\n",
        "   \t ",
        "  \n",
        "# a comment",
        "#",
        "   # indented comment\n",
        "DROPCOUNT: received 3 CAN frames",
        "DROPCOUNT",
        "\tDROPCOUNT 1\n",
    };
    struct canlog_frame f;
    const char *why = "unset";

    (void)state;
    for (size_t i = 0; i < sizeof skip / sizeof skip[0]; i++) {
        assert_int_equal(canlog_parse(skip[i], &f, &why), 1);
        assert_null(why);
    }
    assert_int_equal(canlog_parse("# x", &f, NULL), 1);
}

static void test_canlog_parse_accepts_crlf_and_blanks(void **state)
{
    struct canlog_frame f;

    (void)state;
    assert_int_equal(parse(EXAMPLE "\r\n", &f), 0);
    assert_int_equal(parse(EXAMPLE "\r", &f), 0);
    assert_int_equal(parse("  (1700000000.123456)  vcan0\t250#55BF2280140007C3", &f), 0);
    assert_memory_equal(f.data, example_data, 8);
    assert_int_equal(parse("(1700000000.123456) abcdefghijklmno 250#", &f), 0);
    assert_string_equal(f.iface, "abcdefghijklmno");
}

/* Lines that must be refused, each with the reason the test expects. */
static const char *const malformed[] = {
    "(1700000000.123456",                                 /* truncated in the timestamp */
    "(1700000000.123456) vcan0",                          /* truncated after iface */
    "(1700000000.123456) vcan0 ",                         /* truncated: no frame */
    "(1700000000.123456) vcan0 25",                       /* truncated in the id */
    "(123.45) vcan0 123#00",                              /* 2 fractional digits */
    "(1700000000.1234567) vcan0 123#00",                  /* 7 fractional digits */
    "(1700000000.123) vcan0 123#00",                      /* 3 fractional digits */
    "(1700000000) vcan0 123#00",                          /* no fraction */
    "(.123456) vcan0 123#00",                             /* no seconds */
    "(99999999999999999999.123456) vcan0 123#00",         /* seconds overflow */
    "1700000000.123456) vcan0 123#00",                    /* missing '(' */
    "(1700000000.123456 vcan0 123#00",                    /* missing ')' */
    "(1700000000.123456)vcan0 123#00",                    /* no blank after ')' */
    "(1700000000.123456) 123#00",                         /* missing iface */
    "(1700000000.123456) abcdefghijklmnop 123#00",        /* 16-char iface */
    "(1700000000.123456) vcan0 123#001",                  /* odd hex digits */
    "(1700000000.123456) vcan0 123#0",                    /* odd hex digits */
    "(1700000000.123456) vcan0 123#0G",                   /* invalid hex char */
    "(1700000000.123456) vcan0 123#G0",                   /* invalid hex char */
    "(1700000000.123456) vcan0 12G#00",                   /* invalid hex in id */
    "(1700000000.123456) vcan0 1234#00",                  /* 4-digit id */
    "(1700000000.123456) vcan0 12#00",                    /* 2-digit id */
    "(1700000000.123456) vcan0 #00",                      /* no id */
    "(1700000000.123456) vcan0 123456789#00",             /* 9-digit id */
    "(1700000000.123456) vcan0 800#00",                   /* 0x800 in 3 digits */
    "(1700000000.123456) vcan0 40000000#00",              /* 29-bit overflow */
    "(1700000000.123456) vcan0 A0000001#00",              /* error + EFF flag bits */
    "(1700000000.123456) vcan0 12300",                    /* missing '#' */
    "(1700000000.123456) vcan0 123 00",                   /* missing '#' */
    "(1700000000.123456) vcan0 123#000102030405060708",   /* 9 data bytes, classic */
    "(1700000000.123456) vcan0 123##0000102030405060708", /* FD len 9 */
    "(1700000000.123456) vcan0 123##0"                    /* FD len 65 */
    "00112233445566778899AABBCCDDEEFF00112233445566778899AABBCCDDEEFF"
    "00112233445566778899AABBCCDDEEFF00112233445566778899AABBCCDDEEFF00",
    "(1700000000.123456) vcan0 123##",                       /* FD without flags */
    "(1700000000.123456) vcan0 123##G00",                    /* FD bad flags */
    "(1700000000.123456) vcan0 123#R9",                      /* remote len 9 */
    "(1700000000.123456) vcan0 123#R12",                     /* remote trailing */
    "(1700000000.123456) vcan0 123#R4_9",                    /* raw dlc on R4 */
    "(1700000000.123456) vcan0 123#0011_9",                  /* raw dlc on 2-byte frame */
    "(1700000000.123456) vcan0 250#55BF2280140007C3_8",      /* raw dlc 8 */
    "(1700000000.123456) vcan0 250#55BF2280140007C3_",       /* raw dlc missing */
    "(1700000000.123456) vcan0 250#55BF2280140007C3_G",      /* raw dlc not hex */
    "(1700000000.123456) vcan0 123##100_9",                  /* raw dlc on FD */
    "(1700000000.123456) vcan0 20000004#R",                  /* remote error frame */
    "(1700000000.123456) vcan0 20000004##100",               /* FD error frame */
    "(1700000000.123456) vcan0 20000004#0001020304050607_9", /* raw dlc on error */
    "(1700000000.123456) vcan0 123#00 X",                    /* trailing junk */
    "(1700000000.123456) vcan0 123#00 T X",                  /* trailing after T */
    "(1700000000.123456) vcan0 123#00 ",                     /* trailing blank */
    "(1700000000.123456) vcan0 123#00  T",                   /* two blanks before T */
    "(1700000000.123456) vcan0 123#00\n\n",                  /* two newlines */
    "(1700000000.123456) vcan0 123#00\r\r\n",                /* two CRs */
    "(1700000000.123456) vcan0 123#00.",                     /* dangling '.' */
    "(1700000000.123456) vcan0 123#00..11",                  /* double '.' */
    "(1700000000.123456) vcan0 123#.",                       /* lone '.' */
    "vcan0 123#00",                                          /* no timestamp at all */
    "123#00",                                                /* bare frame */
};

static void test_canlog_parse_rejects_malformed(void **state)
{
    struct canlog_frame f;

    (void)state;
    assert_true(sizeof malformed / sizeof malformed[0] >= 15);
    for (size_t i = 0; i < sizeof malformed / sizeof malformed[0]; i++) {
        const char *why = NULL;
        int rc = canlog_parse(malformed[i], &f, &why);
        if (rc != -EINVAL || !why)
            print_error("line %zu accepted or no reason: \"%s\" (rc %d)\n", i, malformed[i], rc);
        assert_int_equal(rc, -EINVAL);
        assert_non_null(why);
        assert_true(strlen(why) > 0);
    }
    /* NULL why is allowed */
    assert_int_equal(canlog_parse(malformed[0], &f, NULL), -EINVAL);
}

static void test_canlog_parse_rejects_null_arguments(void **state)
{
    struct canlog_frame f;
    const char *why = NULL;

    (void)state;
    assert_int_equal(canlog_parse(NULL, &f, &why), -EINVAL);
    assert_non_null(why);
    assert_int_equal(canlog_parse(EXAMPLE, NULL, &why), -EINVAL);
}

/* A 10 000-character line, exactly sized on the heap so that ASan sees any over-read. */
static void check_huge(const char *prefix, char fill)
{
    size_t n = 10000, p = strlen(prefix);
    char *line = malloc(n + 1);
    struct canlog_frame f;
    const char *why = NULL;

    assert_non_null(line);
    memcpy(line, prefix, p);
    memset(line + p, fill, n - p);
    line[n] = '\0';
    assert_int_equal(canlog_parse(line, &f, &why), -EINVAL);
    assert_non_null(why);
    free(line);
}

static void test_canlog_parse_huge_line(void **state)
{
    (void)state;
    check_huge("(1700000000.123456) vcan0 123#", 'A');     /* data too long */
    check_huge("(1700000000.123456) vcan0 123##1", 'b');   /* FD data too long */
    check_huge("(1700000000.123456) ", 'x');               /* iface too long */
    check_huge("(1700000000.123456) vcan0 ", '1');         /* id too long */
    check_huge("(1", '7');                                 /* seconds overflow */
    check_huge("(1700000000.", '1');                       /* fraction too long */
    check_huge("(1700000000.123456) vcan0 123#00 T", ' '); /* trailing blanks */
    check_huge("", 'z');                                   /* no timestamp */
}

/* Every prefix of valid lines is either a valid line itself or refused; never over-read. */
static void test_canlog_parse_every_truncation(void **state)
{
    static const char *const lines[] = {
        EXAMPLE "_A T\r\n",
        "(1700000000.123456789) can-fd0 1ABCDEF0##3.00.11.22.33.44.55.66.77.88.99.AA.BB R\n",
        "(1700000000.123456) vcan0 12345678#R8_F\n",
        "(1700000000.123456) vcan0 20000004#0001020304050607\n",
    };
    struct canlog_frame f;

    (void)state;
    for (size_t i = 0; i < sizeof lines / sizeof lines[0]; i++) {
        size_t len = strlen(lines[i]);
        assert_int_equal(parse(lines[i], &f), 0);
        for (size_t cut = 0; cut < len; cut++) {
            char *line = malloc(cut + 1);
            const char *why = NULL;
            int rc;
            assert_non_null(line);
            memcpy(line, lines[i], cut);
            line[cut] = '\0';
            rc = canlog_parse(line, &f, &why);
            assert_true(rc == 0 || rc == 1 || (rc == -EINVAL && why));
            free(line);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_canlog_format_example),
        cmocka_unit_test(test_canlog_parse_example),
        cmocka_unit_test(test_canlog_format_small_timestamp_and_buffer),
        cmocka_unit_test(test_canlog_round_trip_classic),
        cmocka_unit_test(test_canlog_round_trip_extended),
        cmocka_unit_test(test_canlog_round_trip_remote),
        cmocka_unit_test(test_canlog_round_trip_fd),
        cmocka_unit_test(test_canlog_round_trip_error),
        cmocka_unit_test(test_canlog_round_trip_raw_dlc),
        cmocka_unit_test(test_canlog_format_rejects_unrepresentable),
        cmocka_unit_test(test_canlog_format_longest_line_fits),
        cmocka_unit_test(test_canlog_parse_nine_digit_timestamp),
        cmocka_unit_test(test_canlog_parse_direction_suffix),
        cmocka_unit_test(test_canlog_parse_lower_case_and_dots),
        cmocka_unit_test(test_canlog_parse_raw_dlc_suffix),
        cmocka_unit_test(test_canlog_parse_fd_flags_masked),
        cmocka_unit_test(test_canlog_parse_error_frame),
        cmocka_unit_test(test_canlog_parse_skips_non_frames),
        cmocka_unit_test(test_canlog_parse_accepts_crlf_and_blanks),
        cmocka_unit_test(test_canlog_parse_rejects_malformed),
        cmocka_unit_test(test_canlog_parse_rejects_null_arguments),
        cmocka_unit_test(test_canlog_parse_huge_line),
        cmocka_unit_test(test_canlog_parse_every_truncation),
    };
    return cmocka_run_group_tests_name("canlog", tests, NULL, NULL);
}

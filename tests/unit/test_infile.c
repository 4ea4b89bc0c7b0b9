/*
 * test_infile.c - input files (core/infile.c): a regular file opens; a FIFO (with no
 * writer: open() must not block), a character device (/dev/zero), a directory are
 * refused with words saying what they are; bounded lines: a line of exactly the maximum
 * is read, one byte more is -E2BIG without reading the rest, a last line without '\n',
 * NUL bytes counted in the length, the end of the file.
 */
#include "testutil.h"

#include "core/infile.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char dir[64];

static int setup(void **state)
{
    (void)state;
    return test_tmpdir("test_infile", dir, sizeof dir);
}

static int teardown(void **state)
{
    (void)state;
    return test_rmtree(dir);
}

static void test_infile_kinds(void **state)
{
    char p[128];
    FILE *f;
    (void)state;

    snprintf(p, sizeof p, "%s/plain.txt", dir);
    f = fopen(p, "w");
    fputs("x\n", f);
    fclose(f);
    assert_int_equal(infile_open(p, &f), 0);
    assert_int_equal(fgetc(f), 'x');
    fclose(f);
    snprintf(p, sizeof p, "%s/fifo", dir);
    assert_int_equal(mkfifo(p, 0600), 0);
    assert_int_equal(infile_open(p, &f), -ESPIPE); /* returns: no writer, no block */
    assert_null(f);
    assert_non_null(strstr(infile_strerror(p, -ESPIPE), "a FIFO, not a regular file"));
    assert_int_equal(infile_open("/dev/zero", &f), -ESPIPE);
    assert_non_null(strstr(infile_strerror("/dev/zero", -ESPIPE), "a character device"));
    assert_int_equal(infile_open(dir, &f), -EISDIR);
    snprintf(p, sizeof p, "%s/missing", dir);
    assert_int_equal(infile_open(p, &f), -ENOENT);
}

static void test_infile_line_bounds(void **state)
{
    char p[128], buf[6]; /* lines of at most 4 bytes */
    size_t len;
    FILE *f;
    (void)state;

    snprintf(p, sizeof p, "%s/lines.txt", dir);
    f = fopen(p, "w");
    fwrite("abcd\na\0c\nabcde\n", 1, 15, f);
    fclose(f);
    assert_int_equal(infile_open(p, &f), 0);
    assert_int_equal(infile_line(f, buf, sizeof buf, &len), 1);
    assert_int_equal(len, 5);
    assert_string_equal(buf, "abcd\n");
    assert_int_equal(infile_line(f, buf, sizeof buf, &len), 1);
    assert_int_equal(len, 4); /* the NUL counted: the caller sees strlen(buf) < len */
    assert_int_equal(strlen(buf), 1);
    assert_int_equal(infile_line(f, buf, sizeof buf, &len), -E2BIG);
    assert_int_equal(fgetc(f), '\n'); /* stopped at the fifth byte, the rest unread */
    assert_int_equal(infile_line(f, buf, sizeof buf, &len), 0);
    fclose(f);
    f = fopen(p, "w");
    fputs("end", f); /* a last line without '\n' */
    fclose(f);
    assert_int_equal(infile_open(p, &f), 0);
    assert_int_equal(infile_line(f, buf, sizeof buf, &len), 1);
    assert_string_equal(buf, "end");
    assert_int_equal(infile_line(f, buf, sizeof buf, &len), 0);
    fclose(f);
}

/* The block reader: the same bounds as infile_line(), across a block's end too. */
static void test_infile_lines_bounds_across_blocks(void **state)
{
    char p[128], *line;
    size_t len, lines = (INFILE_BLOCK + 4 + 1) / 4; /* the first fread(): BLOCK + max + 1 */
    struct infile_lines lr;
    bool nl;
    FILE *f;
    (void)state;

    snprintf(p, sizeof p, "%s/blocks.txt", dir);
    f = fopen(p, "w");
    for (size_t i = 0; i < lines; i++) /* then "abcd\n" straddles the first block's end */
        fputs("abc\n", f);
    fwrite("abcd\na\0c\r\nabcde\nok", 1, 18, f);
    fclose(f);
    assert_int_equal(infile_open(p, &f), 0);
    assert_int_equal(infile_lines_open(&lr, f, 4), 0); /* lines of at most 4 bytes */
    for (size_t i = 0; i < lines; i++) {
        assert_int_equal(infile_lines_next(&lr, &line, &len, &nl), 1);
        assert_string_equal(line, "abc");
    }
    assert_int_equal(infile_lines_next(&lr, &line, &len, &nl), 1);
    assert_true(nl);
    assert_int_equal(len, 4);
    assert_string_equal(line, "abcd");
    assert_int_equal(infile_lines_next(&lr, &line, &len, &nl), 1);
    assert_int_equal(len, 4); /* "a\0c\r": the NUL and the CR counted, the caller strips */
    assert_int_equal(strlen(line), 1);
    assert_int_equal(infile_lines_next(&lr, &line, &len, &nl), -E2BIG);
    infile_lines_close(&lr);
    fclose(f);
    f = fopen(p, "w");
    fputs("abcd\nend", f); /* a last line without '\n' */
    fclose(f);
    assert_int_equal(infile_open(p, &f), 0);
    assert_int_equal(infile_lines_open(&lr, f, 4), 0);
    assert_int_equal(infile_lines_next(&lr, &line, &len, &nl), 1);
    assert_int_equal(infile_lines_next(&lr, &line, &len, &nl), 1);
    assert_false(nl);
    assert_string_equal(line, "end");
    assert_int_equal(infile_lines_next(&lr, &line, &len, &nl), 0);
    infile_lines_close(&lr);
    assert_int_equal(infile_lines_open(&lr, f, 0), -EINVAL);
    fclose(f);
}

/* A NUL byte named: UTF-16 (a byte-order mark, or ASCII as UTF-16LE/BE), else a NUL. */
static void test_infile_nul_why(void **state)
{
    static const char bom[] = "\xff\xfer\0a\0t\0e\0\n";
    static const char le[] = "0\0.\0001\0\n\0";
    static const char be[] = "\0000\0.\0001\0\n";
    static const char mid[] = "0.1,0.2\0,0.3\n";
    (void)state;

    assert_non_null(strstr(infile_nul_why(bom, sizeof bom - 1), "UTF-16 text"));
    assert_non_null(strstr(infile_nul_why(le, sizeof le - 1), "iconv -f UTF-16 -t UTF-8"));
    assert_non_null(strstr(infile_nul_why(be, sizeof be - 1), "UTF-16 text"));
    assert_string_equal(infile_nul_why(mid, sizeof mid - 1), "NUL byte in line; not a text file");
    assert_string_equal(infile_nul_why("\0", 1), "NUL byte in line; not a text file");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_infile_kinds, setup, teardown),
        cmocka_unit_test_setup_teardown(test_infile_line_bounds, setup, teardown),
        cmocka_unit_test_setup_teardown(test_infile_lines_bounds_across_blocks, setup, teardown),
        cmocka_unit_test(test_infile_nul_why),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

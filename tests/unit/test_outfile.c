/*
 * test_outfile.c - output files written safely (core/outfile.c): a new or regular file is
 * written to PATH.tmp and renamed into place at commit only (an abort leaves the old file
 * as it was); a character device is written in place, never replaced (null: 0, full:
 * -ENOSPC at commit); a symbolic link is refused and left alone, as is a stale PATH.tmp
 * that is a link; a writer's bare -EIO is explained by the write's own errno; a FIFO without a
 * reader is -ENXIO without blocking, with one it gets the bytes; a directory is -EISDIR; the
 * up-front checks name a missing directory; stdout. Device nodes are made with mknod in a scratch
 * directory when the test runs as root (a bug then replaces a private node, not /dev/full);
 * otherwise /dev/null and /dev/full.
 */
#include "testutil.h"

#include "core/outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

static char dir[64];

static int setup(void **state)
{
    (void)state;
    return test_tmpdir("test_outfile", dir, sizeof dir);
}

static int teardown(void **state)
{
    (void)state;
    return test_rmtree(dir);
}

static const char *at(const char *name, char *buf, size_t size)
{
    snprintf(buf, size, "%s/%s", dir, name);
    return buf;
}

/* A character device 1:@minor (3 null, 7 full): a private node, else the system's. */
static const char *chardev(const char *name, unsigned minor, char *buf, size_t size)
{
    if (mknod(at(name, buf, size), S_IFCHR | 0666, makedev(1, minor)) == 0)
        return buf;
    snprintf(buf, size, "/dev/%s", minor == 7 ? "full" : "null");
    return buf;
}

static void slurp(const char *path, char *buf, size_t size)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    size_t n = fread(buf, 1, size - 1, f);
    buf[n] = '\0';
    fclose(f);
}

static int is_kind(const char *path, mode_t kind)
{
    struct stat st;
    return lstat(path, &st) == 0 && (st.st_mode & S_IFMT) == kind;
}

static void test_outfile_new_file_renamed_at_commit(void **state)
{
    char p[128], tmp[140], got[64];
    struct outfile of;
    (void)state;

    at("new.json", p, sizeof p);
    snprintf(tmp, sizeof tmp, "%s.tmp", p);
    assert_int_equal(outfile_open(&of, p), 0);
    fprintf(of.f, "hello\n");
    assert_int_equal(access(p, F_OK), -1); /* nothing at PATH before the commit */
    assert_true(is_kind(tmp, S_IFREG));
    assert_int_equal(outfile_commit(&of), 0);
    slurp(p, got, sizeof got);
    assert_string_equal(got, "hello\n");
    assert_int_equal(access(tmp, F_OK), -1);
}

static void test_outfile_abort_keeps_old_file(void **state)
{
    char p[128], tmp[140], got[64];
    struct outfile of;
    (void)state;

    at("old.json", p, sizeof p);
    snprintf(tmp, sizeof tmp, "%s.tmp", p);
    FILE *f = fopen(p, "w");
    fputs("old\n", f);
    fclose(f);
    assert_int_equal(outfile_open(&of, p), 0);
    fprintf(of.f, "half a rep");
    outfile_abort(&of);
    slurp(p, got, sizeof got);
    assert_string_equal(got, "old\n");
    assert_int_equal(access(tmp, F_OK), -1);
    assert_int_equal(outfile_open(&of, p), 0);
    fprintf(of.f, "new\n");
    assert_int_equal(outfile_commit(&of), 0);
    slurp(p, got, sizeof got);
    assert_string_equal(got, "new\n");
}

static void test_outfile_symlink_refused(void **state)
{
    char p[128], target[128], got[64];
    struct outfile of;
    (void)state;

    at("target.json", target, sizeof target);
    FILE *f = fopen(target, "w");
    fputs("keep\n", f);
    fclose(f);
    assert_int_equal(symlink(target, at("link.json", p, sizeof p)), 0);
    assert_int_equal(outfile_check(p), -ELOOP);
    assert_int_equal(outfile_open(&of, p), -ELOOP);
    assert_true(is_kind(p, S_IFLNK));
    slurp(target, got, sizeof got);
    assert_string_equal(got, "keep\n");
    assert_non_null(strstr(outfile_strerror(-ELOOP), "symbolic link"));
}

static void test_outfile_stale_tmp(void **state)
{
    char p[128], tmp[140], target[128], got[64];
    struct outfile of;
    (void)state;

    at("stale.json", p, sizeof p);
    snprintf(tmp, sizeof tmp, "%s.tmp", p);
    FILE *f = fopen(tmp, "w"); /* left by a killed run: replaced */
    fputs("stale", f);
    fclose(f);
    assert_int_equal(outfile_open(&of, p), 0);
    fputs("fresh\n", of.f);
    assert_int_equal(outfile_commit(&of), 0);
    slurp(p, got, sizeof got);
    assert_string_equal(got, "fresh\n");
    /* a PATH.tmp that is a link is neither followed nor removed */
    at("victim", target, sizeof target);
    f = fopen(target, "w");
    fputs("victim\n", f);
    fclose(f);
    assert_int_equal(symlink(target, tmp), 0);
    assert_int_equal(outfile_open(&of, p), -EEXIST);
    slurp(target, got, sizeof got);
    assert_string_equal(got, "victim\n");
    assert_true(is_kind(tmp, S_IFLNK));
}

static void test_outfile_null_device_in_place(void **state)
{
    char p[128];
    struct outfile of;
    (void)state;

    chardev("null", 3, p, sizeof p);
    assert_int_equal(outfile_check(p), 0);
    assert_int_equal(outfile_open(&of, p), 0);
    for (int i = 0; i < 10000; i++)
        fprintf(of.f, "line %d\n", i);
    assert_int_equal(outfile_commit(&of), 0);
    assert_true(is_kind(p, S_IFCHR));
}

static void test_outfile_full_device_enospc(void **state)
{
    char p[128], tmp[140];
    struct outfile of;
    (void)state;

    chardev("full", 7, p, sizeof p);
    snprintf(tmp, sizeof tmp, "%s.tmp", p);
    assert_int_equal(outfile_open(&of, p), 0);
    fprintf(of.f, "a small report\n"); /* buffered: the error comes at the commit */
    assert_int_equal(outfile_commit(&of), -ENOSPC);
    assert_true(is_kind(p, S_IFCHR));
    assert_int_equal(access(tmp, F_OK), -1);
    assert_int_equal(outfile_open(&of, p), 0);
    for (int i = 0; i < 100000; i++) /* errors while writing: the first one is kept */
        fprintf(of.f, "line %d\n", i);
    assert_int_equal(outfile_commit(&of), -ENOSPC);
    assert_int_equal(outfile_open(&of, p), 0);
    for (int i = 0; i < 100000; i++)
        fprintf(of.f, "line %d\n", i);
    assert_true(ferror(of.f));
    assert_int_equal(outfile_fail(&of, -EIO), -ENOSPC); /* a writer's bare -EIO explained */
    assert_true(is_kind(p, S_IFCHR));
}

static void test_outfile_fifo(void **state)
{
    char p[128], got[64];
    struct outfile of;
    (void)state;

    assert_int_equal(mkfifo(at("fifo", p, sizeof p), 0600), 0);
    assert_int_equal(outfile_check(p), 0);
    assert_int_equal(outfile_open(&of, p), -ENXIO); /* no reader: refused, not blocked */
    int rd = open(p, O_RDONLY | O_NONBLOCK);
    assert_true(rd >= 0);
    assert_int_equal(outfile_open(&of, p), 0);
    fputs("through\n", of.f);
    assert_int_equal(outfile_commit(&of), 0);
    ssize_t n = read(rd, got, sizeof got - 1);
    assert_int_equal(n, 8);
    got[n] = '\0';
    assert_string_equal(got, "through\n");
    close(rd);
    assert_true(is_kind(p, S_IFIFO));
}

static void test_outfile_directory_refused(void **state)
{
    struct outfile of;
    (void)state;
    assert_int_equal(outfile_open(&of, dir), -EISDIR);
    assert_int_equal(outfile_check(dir), -EISDIR);
}

static void test_outfile_checks_before_work(void **state)
{
    char p[128], q[128];
    (void)state;

    assert_int_equal(outfile_check(at("fine.json", p, sizeof p)), 0);
    assert_int_equal(access(p, F_OK), -1); /* a check creates nothing */
    assert_int_equal(outfile_check(at("missing/x.json", p, sizeof p)), -ENOENT);
    assert_int_equal(outfile_check("-"), 0);
    assert_int_equal(outfile_check_dir(at("plots", p, sizeof p)), 0);
    assert_int_equal(outfile_check_dir(dir), 0);
    assert_int_equal(outfile_check_dir(at("missing/plots", p, sizeof p)), -ENOENT);
    FILE *f = fopen(at("afile", q, sizeof q), "w");
    fclose(f);
    assert_int_equal(outfile_check_dir(q), -ENOTDIR);
    assert_int_equal(outfile_check(at("afile/x.json", p, sizeof p)), -ENOTDIR);
}

static void test_outfile_stdout(void **state)
{
    struct outfile of;
    (void)state;
    assert_int_equal(outfile_open(&of, "-"), 0);
    assert_ptr_equal(of.f, stdout);
    assert_int_equal(outfile_commit(&of), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_outfile_new_file_renamed_at_commit, setup, teardown),
        cmocka_unit_test_setup_teardown(test_outfile_abort_keeps_old_file, setup, teardown),
        cmocka_unit_test_setup_teardown(test_outfile_symlink_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_outfile_stale_tmp, setup, teardown),
        cmocka_unit_test_setup_teardown(test_outfile_null_device_in_place, setup, teardown),
        cmocka_unit_test_setup_teardown(test_outfile_full_device_enospc, setup, teardown),
        cmocka_unit_test_setup_teardown(test_outfile_fifo, setup, teardown),
        cmocka_unit_test_setup_teardown(test_outfile_directory_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_outfile_checks_before_work, setup, teardown),
        cmocka_unit_test_setup_teardown(test_outfile_stdout, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * testutil.h - helpers shared by the cmocka unit tests.
 *
 * cmocka 1.1.5 has no double assert (assert_float_equal casts to float), so the tests
 * compare doubles with assert_rel() and assert_abs(), which print both values.
 */
#ifndef GB_TESTUTIL_H
#define GB_TESTUTIL_H

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

/* |got - want| <= rel * |want| (want == 0: |got| <= rel). */
#define assert_rel(got, want, rel) test_assert_rel((got), (want), (rel), #got, __FILE__, __LINE__)
/* |got - want| <= abs_tol */
#define assert_abs(got, want, tol) test_assert_abs((got), (want), (tol), #got, __FILE__, __LINE__)

void test_assert_rel(double got, double want, double rel, const char *expr, const char *file,
                     int line);
void test_assert_abs(double got, double want, double tol, const char *expr, const char *file,
                     int line);

/* Path of a file under tests/data (the tests run from the repository root). */
const char *test_data_path(const char *name, char *buf, size_t size);

/* Read a one-column numeric file ('#' lines skipped) into a malloc'ed array; returns count. */
size_t test_read_column(const char *path, double **out);

/* n random counts, uniform in -amp..amp, from a seeded mt19937 (malloc'ed). */
int16_t *test_random_counts(size_t n, int amp, unsigned long seed);

/* A new directory /tmp/NAME.XXXXXX, its path into @buf (mkdtemp). Return: 0, or -1. */
int test_tmpdir(const char *name, char *buf, size_t size);

/* Remove @dir and everything below it (rm -rf). Return: 0, or -1. */
int test_rmtree(const char *dir);

/*
 * The textbook overlapping Allan variance of rate samples y[0..n-1] at cluster size m
 * (NIST SP 1065 eq. 11), from long-double prefix sums: the slow, obvious oracle.
 * Requires 2m <= n.
 */
double test_avar_textbook(const double *y, size_t n, size_t m);

#endif

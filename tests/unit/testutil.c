/*
 * testutil.c - relative/absolute double asserts and test-data readers (see testutil.h).
 */
#include "testutil.h"

#include <math.h>
#include <gsl/gsl_rng.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

void test_assert_rel(double got, double want, double rel, const char *expr, const char *file,
                     int line)
{
    double scale = want == 0.0 ? 1.0 : fabs(want);
    if (got == want) /* also equal infinities, whose difference is NaN */
        return;
    if (!(fabs(got - want) <= rel * scale)) {
        print_error("%s = %.17g, want %.17g (rel tol %g, rel err %.3g)\n", expr, got, want, rel,
                    fabs(got - want) / scale);
        _fail(file, line);
    }
}

void test_assert_abs(double got, double want, double tol, const char *expr, const char *file,
                     int line)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("%s = %.17g, want %.17g (abs tol %g)\n", expr, got, want, tol);
        _fail(file, line);
    }
}

const char *test_data_path(const char *name, char *buf, size_t size)
{
    snprintf(buf, size, "tests/data/%s", name);
    return buf;
}

size_t test_read_column(const char *path, double **out)
{
    FILE *f = fopen(path, "r");
    size_t n = 0, cap = 0;
    double *v = NULL;
    char line[256];

    *out = NULL;
    if (!f)
        return 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#' || line[0] == '\n')
            continue;
        if (n == cap) {
            size_t ncap = cap ? 2 * cap : 1024;
            double *nv = realloc(v, ncap * sizeof *nv);
            if (!nv)
                break;
            v = nv;
            cap = ncap;
        }
        v[n++] = strtod(line, NULL);
    }
    fclose(f);
    *out = v;
    return n;
}

int16_t *test_random_counts(size_t n, int amp, unsigned long seed)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    int16_t *c = malloc(n * sizeof *c);
    assert_non_null(r);
    assert_non_null(c);
    gsl_rng_set(r, seed);
    for (size_t i = 0; i < n; i++)
        c[i] = (int16_t)((long)gsl_rng_uniform_int(r, (unsigned long)(2 * amp + 1)) - amp);
    gsl_rng_free(r);
    return c;
}

double test_avar_textbook(const double *y, size_t n, size_t m)
{
    long double *P = malloc((n + 1) * sizeof *P);
    long double s = 0.0L;

    assert_non_null(P);
    assert_true(2 * m <= n);
    P[0] = 0.0L;
    for (size_t i = 0; i < n; i++)
        P[i + 1] = P[i] + (long double)y[i];
    for (size_t j = 0; j + 2 * m <= n; j++) {
        long double d = P[j + 2 * m] - 2.0L * P[j + m] + P[j];
        s += d * d;
    }
    free(P);
    return (double)(s / (2.0L * (long double)m * (long double)m * (long double)(n - 2 * m + 1)));
}

int test_tmpdir(const char *name, char *buf, size_t size)
{
    int n = snprintf(buf, size, "/tmp/%s.XXXXXX", name);
    return n > 0 && (size_t)n < size && mkdtemp(buf) ? 0 : -1;
}

int test_rmtree(const char *dir)
{
    char cmd[4200];
    int n = snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return n > 0 && (size_t)n < sizeof cmd && system(cmd) == 0 ? 0 : -1;
}

/*
 * test_bootstrap.c - parametric-bootstrap intervals (analysis/bootstrap.c): argument
 * validation, determinism, an interval around the coefficient of a clean N-only model,
 * nesting of the 68 % interval in the 95 % one, a coefficient fitted as 0, and the
 * lost-sample pattern (half the record lost widens the N interval), and bootstrap_run()'s
 * verdict interval (the same replicas at a family-wise level beyond their reach: it
 * contains the estimate's interval) and replica correlations.
 */
#include "testutil.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "analysis/avar.h"
#include "analysis/bootstrap.h"
#include "analysis/fit.h"
#include "core/terms.h"

#define BIT(t)  TERM_BIT(TERM_##t)
#define TAU0    (1.0 / 256.0)
#define LSB     0.07326
#define SAT     4368
#define NREC    32768u
#define MAXGRID 32

static int16_t pattern_full[NREC], pattern_half[NREC];
static uint64_t grid[MAXGRID];
static size_t ngrid;

static int setup(void **state)
{
    (void)state;
    /* only AVAR_MISSING positions matter; the other values are ignored */
    for (size_t i = 0; i < NREC; i++) {
        pattern_full[i] = 0;
        /* alternating 2048-sample stretches lost: half the samples */
        pattern_half[i] = (i / 2048) % 2 ? AVAR_MISSING : 0;
    }
    ngrid =
        avar_grid(AVAR_GRID_OCTAVE, 0, avar_default_m_max(NREC, AVAR_OVERLAPPING), grid, MAXGRID);
    return ngrid > 0 && ngrid <= MAXGRID ? 0 : -1;
}

static struct bootstrap_setup make_setup(unsigned mask, unsigned reps, double conf, uint64_t seed)
{
    return (struct bootstrap_setup){
        .pattern = pattern_full,
        .n = NREC,
        .lsb = LSB,
        .sat_counts = SAT,
        .tau0 = TAU0,
        .mean_dps = 0.25,
        .m = grid,
        .nm = ngrid,
        .fit = {.mask = mask, .n_samples = NREC, .est = AVAR_OVERLAPPING},
        .reps = reps,
        .confidence = conf,
        .seed = seed,
    };
}

static const double n_coef[TERM_COUNT] = {[TERM_N] = 0.05};

static void test_bootstrap_invalid_arguments(void **state)
{
    (void)state;
    double lo[TERM_COUNT] = {0}, hi[TERM_COUNT] = {0};
    const struct bootstrap_setup good = make_setup(BIT(N), 20, 0.95, 1);
    struct bootstrap_setup s;

    s = good;
    s.reps = 19;
    assert_int_equal(bootstrap_intervals(&s, n_coef, lo, hi), -EINVAL);
    s.reps = 0;
    assert_int_equal(bootstrap_intervals(&s, n_coef, lo, hi), -EINVAL);
    const double bad_conf[] = {0.0, 1.0, -0.5, 1.5, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad_conf / sizeof bad_conf[0]; i++) {
        s = good;
        s.confidence = bad_conf[i];
        assert_int_equal(bootstrap_intervals(&s, n_coef, lo, hi), -EINVAL);
    }
    s = good;
    s.pattern = NULL;
    assert_int_equal(bootstrap_intervals(&s, n_coef, lo, hi), -EINVAL);
    s = good;
    s.nm = 0;
    assert_int_equal(bootstrap_intervals(&s, n_coef, lo, hi), -EINVAL);
    s = good;
    s.m = NULL;
    assert_int_equal(bootstrap_intervals(&s, n_coef, lo, hi), -EINVAL);
    s = good;
    s.n = 0;
    assert_int_equal(bootstrap_intervals(&s, n_coef, lo, hi), -EINVAL);
    assert_int_equal(bootstrap_intervals(NULL, n_coef, lo, hi), -EINVAL);
    assert_int_equal(bootstrap_intervals(&good, NULL, lo, hi), -EINVAL);
    assert_int_equal(bootstrap_intervals(&good, n_coef, NULL, hi), -EINVAL);
    assert_int_equal(bootstrap_intervals(&good, n_coef, lo, NULL), -EINVAL);
    /* nothing written on error */
    for (int t = 0; t < TERM_COUNT; t++)
        assert_true(lo[t] == 0.0 && hi[t] == 0.0);
    /* reps = 20 is the least accepted */
    assert_int_equal(bootstrap_intervals(&good, n_coef, lo, hi), 0);
    assert_true(lo[TERM_N] > 0.0 && hi[TERM_N] > lo[TERM_N]);
}

static void test_bootstrap_deterministic(void **state)
{
    (void)state;
    double lo1[TERM_COUNT] = {0}, hi1[TERM_COUNT] = {0};
    double lo2[TERM_COUNT] = {0}, hi2[TERM_COUNT] = {0};
    double lo3[TERM_COUNT] = {0}, hi3[TERM_COUNT] = {0};
    const double coef[TERM_COUNT] = {[TERM_N] = 0.05, [TERM_K] = 0.1};
    struct bootstrap_setup s = make_setup(BIT(N) | BIT(K), 40, 0.95, 42);
    assert_int_equal(bootstrap_intervals(&s, coef, lo1, hi1), 0);
    assert_int_equal(bootstrap_intervals(&s, coef, lo2, hi2), 0);
    assert_memory_equal(lo1, lo2, sizeof lo1);
    assert_memory_equal(hi1, hi2, sizeof hi1);
    /* another seed, other replicas */
    s.seed = 43;
    assert_int_equal(bootstrap_intervals(&s, coef, lo3, hi3), 0);
    assert_true(lo3[TERM_N] != lo1[TERM_N] || hi3[TERM_N] != hi1[TERM_N]);
}

/* A stop flag (a signal) set: -EINTR before the first replica; unset: the same intervals. */
static void test_bootstrap_stop_flag(void **state)
{
    (void)state;
    double lo[TERM_COUNT] = {0}, hi[TERM_COUNT] = {0}, lo0[TERM_COUNT] = {0}, hi0[TERM_COUNT] = {0};
    const double coef[TERM_COUNT] = {[TERM_N] = 0.05, [TERM_K] = 0.1};
    volatile sig_atomic_t stop = 0;
    struct bootstrap_setup s = make_setup(BIT(N) | BIT(K), 40, 0.95, 42);
    assert_int_equal(bootstrap_intervals(&s, coef, lo0, hi0), 0);
    s.stop = &stop;
    assert_int_equal(bootstrap_intervals(&s, coef, lo, hi), 0);
    assert_memory_equal(lo, lo0, sizeof lo);
    assert_memory_equal(hi, hi0, sizeof hi);
    stop = SIGINT;
    assert_int_equal(bootstrap_intervals(&s, coef, lo, hi), -EINTR);
}

static void test_bootstrap_brackets_n(void **state)
{
    (void)state;
    double lo[TERM_COUNT] = {0}, hi[TERM_COUNT] = {0};
    struct bootstrap_setup s = make_setup(BIT(N), 60, 0.95, 7);
    assert_int_equal(bootstrap_intervals(&s, n_coef, lo, hi), 0);
    print_message("N 0.05: [%.6g, %.6g]\n", lo[TERM_N], hi[TERM_N]);
    assert_true(lo[TERM_N] < n_coef[TERM_N] && n_coef[TERM_N] < hi[TERM_N]);
    /* 2^15 white samples pin N to well under +-5 % */
    assert_true(lo[TERM_N] > 0.95 * n_coef[TERM_N] && hi[TERM_N] < 1.05 * n_coef[TERM_N]);
    /* terms outside the mask are left alone */
    for (int t = 0; t < TERM_COUNT; t++)
        if (t != TERM_N)
            assert_true(lo[t] == 0.0 && hi[t] == 0.0);
}

static void test_bootstrap_confidence_widens(void **state)
{
    (void)state;
    double lo68[TERM_COUNT] = {0}, hi68[TERM_COUNT] = {0};
    double lo95[TERM_COUNT] = {0}, hi95[TERM_COUNT] = {0};
    const double coef[TERM_COUNT] = {[TERM_N] = 0.05, [TERM_K] = 0.1};
    struct bootstrap_setup s = make_setup(BIT(N) | BIT(K), 40, 0.68, 9);
    assert_int_equal(bootstrap_intervals(&s, coef, lo68, hi68), 0);
    s.confidence = 0.95;
    assert_int_equal(bootstrap_intervals(&s, coef, lo95, hi95), 0);
    for (int t = TERM_N; t <= TERM_K; t++) {
        print_message("%s: 68 %% [%.5g, %.5g], 95 %% [%.5g, %.5g]\n", term_name((enum term)t),
                      lo68[t], hi68[t], lo95[t], hi95[t]);
        assert_true(hi95[t] - lo95[t] > hi68[t] - lo68[t]);
        /* the same replicas: the quantiles are nested */
        assert_true(lo95[t] <= lo68[t] && hi68[t] <= hi95[t]);
        assert_true(lo68[t] < coef[t] && coef[t] < hi68[t]);
    }
}

static void test_bootstrap_zero_coefficient(void **state)
{
    (void)state;
    double lo[TERM_COUNT] = {0}, hi[TERM_COUNT] = {0};
    /* K fitted as 0: it is not simulated, the replicas' K are fits to white noise */
    const double coef[TERM_COUNT] = {[TERM_N] = 0.05, [TERM_K] = 0.0};
    struct bootstrap_setup s = make_setup(BIT(N) | BIT(K), 40, 0.95, 5);
    assert_int_equal(bootstrap_intervals(&s, coef, lo, hi), 0);
    print_message("K 0: [%.5g, %.5g]\n", lo[TERM_K], hi[TERM_K]);
    assert_true(lo[TERM_K] == 0.0);
    assert_true(hi[TERM_K] >= 0.0 && isfinite(hi[TERM_K]));
    /* white noise alone: any K the replicas find is small next to N's scale */
    assert_true(hi[TERM_K] < 0.05);
    assert_true(lo[TERM_N] < coef[TERM_N] && coef[TERM_N] < hi[TERM_N]);
}

static void test_bootstrap_lost_pattern_widens(void **state)
{
    (void)state;
    double lof[TERM_COUNT] = {0}, hif[TERM_COUNT] = {0};
    double loh[TERM_COUNT] = {0}, hih[TERM_COUNT] = {0};
    struct bootstrap_setup s = make_setup(BIT(N), 100, 0.95, 13);
    assert_int_equal(bootstrap_intervals(&s, n_coef, lof, hif), 0);
    s.pattern = pattern_half;
    assert_int_equal(bootstrap_intervals(&s, n_coef, loh, hih), 0);
    double wf = hif[TERM_N] - lof[TERM_N], wh = hih[TERM_N] - loh[TERM_N];
    print_message("N width: full %.5g, half lost %.5g (ratio %.3f, ~sqrt(2) expected)\n", wf, wh,
                  wh / wf);
    assert_true(wh > 1.15 * wf);
    assert_true(loh[TERM_N] < n_coef[TERM_N] && n_coef[TERM_N] < hih[TERM_N]);
}

static void test_bootstrap_verdict_interval_nests(void **state)
{
    (void)state;
    double lo[TERM_COUNT] = {0}, hi[TERM_COUNT] = {0};
    const double coef[TERM_COUNT] = {[TERM_N] = 0.05, [TERM_K] = 0.1};
    struct bootstrap_setup s = make_setup(BIT(N) | BIT(K), 40, 0.95, 9);
    struct bootstrap_out o;

    assert_int_equal(bootstrap_intervals(&s, coef, lo, hi), 0);
    assert_int_equal(bootstrap_run(&s, coef, &o), 0); /* verdict_confidence 0: the same */
    for (int t = TERM_N; t <= TERM_K; t++)
        assert_true(o.vlo[t] == lo[t] && o.vhi[t] == hi[t] && o.lo[t] == lo[t]);
    s.verdict_confidence = 0.9966; /* 40 replicas reach 95.1 % at most: the normal tail */
    assert_int_equal(bootstrap_run(&s, coef, &o), 0);
    assert_int_equal(o.replicas, 40);
    for (int t = TERM_N; t <= TERM_K; t++) {
        print_message("%s: 95 %% [%.5g, %.5g], 99.66 %% [%.5g, %.5g]\n", term_name((enum term)t),
                      o.lo[t], o.hi[t], o.vlo[t], o.vhi[t]);
        assert_true(o.lo[t] == lo[t] && o.hi[t] == hi[t]);
        assert_true(o.vlo[t] > 0.0 && o.vlo[t] < lo[t] && hi[t] < o.vhi[t] && isfinite(o.vhi[t]));
        assert_true(o.corr[t][t] == 1.0);
    }
    assert_true(o.corr[TERM_N][TERM_K] == o.corr[TERM_K][TERM_N]);
    assert_true(fabs(o.corr[TERM_N][TERM_K]) < 1.0 && o.corr[TERM_N][TERM_K] != 0.0);
    assert_true(o.corr[TERM_N][TERM_B] == 0.0); /* B not fitted */
    s.verdict_confidence = 0.9;                 /* below the estimate's own level */
    assert_int_equal(bootstrap_run(&s, coef, &o), -EINVAL);
    s.verdict_confidence = 1.0;
    assert_int_equal(bootstrap_run(&s, coef, &o), -EINVAL);
    assert_int_equal(bootstrap_run(&s, coef, NULL), -EINVAL);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bootstrap_invalid_arguments),
        cmocka_unit_test(test_bootstrap_deterministic),
        cmocka_unit_test(test_bootstrap_stop_flag),
        cmocka_unit_test(test_bootstrap_brackets_n),
        cmocka_unit_test(test_bootstrap_confidence_widens),
        cmocka_unit_test(test_bootstrap_zero_coefficient),
        cmocka_unit_test(test_bootstrap_lost_pattern_widens),
        cmocka_unit_test(test_bootstrap_verdict_interval_nests),
    };
    return cmocka_run_group_tests_name("bootstrap", tests, setup, NULL);
}

/*
 * test_terms.c - the noise-model terms' names, units and order (core/terms.c): the order
 * and units terms.h documents, the name <-> index round trip, the refusals (out-of-range
 * index: NULL; unknown, NULL or wrong-case name: -1) and the term masks.
 */
#include "testutil.h"

#include "core/terms.h"

#include <string.h>

/* terms.h's table, in its order: name, unit, description. */
static const struct {
    enum term t;
    const char *name, *unit, *what;
} documented[] = {
    {TERM_N, "N", "deg/sqrt(s)", "angle random walk"},
    {TERM_K, "K", "deg/s/sqrt(s)", "rate random walk"},
    {TERM_B, "B", "deg/s", "bias instability"},
    {TERM_R, "R", "deg/s^2", "rate ramp"},
    {TERM_Q, "Q", "deg", "angle quantization"},
    {TERM_G, "G", "deg/s", "Gauss-Markov bias (sigma)"},
    {TERM_V, "V", "deg/s", "vibration (peak amplitude)"},
};

static void test_terms_documented_names_and_units(void **state)
{
    (void)state;
    assert_int_equal(sizeof documented / sizeof documented[0], TERM_COUNT);
    for (size_t i = 0; i < TERM_COUNT; i++) {
        assert_int_equal(documented[i].t, (int)i); /* the enum's order is the table's */
        assert_string_equal(term_name(documented[i].t), documented[i].name);
        assert_string_equal(term_unit(documented[i].t), documented[i].unit);
        assert_string_equal(term_describe(documented[i].t), documented[i].what);
    }
}

static void test_terms_name_round_trip(void **state)
{
    (void)state;
    for (int t = 0; t < TERM_COUNT; t++) {
        const char *name = term_name((enum term)t);
        assert_non_null(name);
        assert_int_equal(strlen(name), 1);
        assert_int_equal(term_from_name(name), t);
    }
}

static void test_terms_out_of_range_is_null(void **state)
{
    const enum term bad[] = {TERM_COUNT, (enum term)(TERM_COUNT + 1), (enum term)1000};
    (void)state;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_null(term_name(bad[i]));
        assert_null(term_unit(bad[i]));
        assert_null(term_describe(bad[i]));
    }
}

static void test_terms_from_name_rejects_unknown(void **state)
{
    const char *bad[] = {"", "n", "k", "NN", "N ", " N", "X", "ARW", "TERM_N"};
    (void)state;
    assert_int_equal(term_from_name(NULL), -1);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        assert_int_equal(term_from_name(bad[i]), -1);
}

static void test_terms_masks(void **state)
{
    (void)state;
    assert_int_equal(TERM_COUNT, 7);
    assert_int_equal(TERM_ALL, 0x7Fu);
    for (int t = 0; t < TERM_COUNT; t++) {
        assert_int_equal(TERM_BIT(t), 1u << t);
        assert_true(TERM_ALL & TERM_BIT(t));
    }
    assert_int_equal(TERM_ALL & ~((1u << TERM_COUNT) - 1u), 0);
    /* the IEEE 952 five: N K B R Q, not G or V */
    assert_int_equal(TERM_IEEE, TERM_BIT(TERM_N) | TERM_BIT(TERM_K) | TERM_BIT(TERM_B) |
                                    TERM_BIT(TERM_R) | TERM_BIT(TERM_Q));
    assert_false(TERM_IEEE & TERM_BIT(TERM_G));
    assert_false(TERM_IEEE & TERM_BIT(TERM_V));
    assert_int_equal(__builtin_popcount(TERM_IEEE), 5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_terms_documented_names_and_units),
        cmocka_unit_test(test_terms_name_round_trip),
        cmocka_unit_test(test_terms_out_of_range_is_null),
        cmocka_unit_test(test_terms_from_name_rejects_unknown),
        cmocka_unit_test(test_terms_masks),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

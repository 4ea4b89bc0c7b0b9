/*
 * test_taugrid.c - the tau grid of an analysis (analysis/taugrid.c): a named grid above
 * the cap thinned to exactly the cap, spread over the whole range (first and last m
 * kept), a grid below the cap untouched, and an explicit list's dropped, rounded and
 * merged values counted and said.
 */
#include "testutil.h"

#include "analysis/taugrid.h"

#include <string.h>

static void test_taugrid_all_thinned_over_the_whole_range(void **state)
{
    uint64_t m[128];
    struct taugrid_note note;
    char text[512];
    (void)state;

    /* quick.ini: n = 30720, m_max = 7680 (before: the first 128 m, tau <= 0.5 s) */
    size_t k = taugrid_build(AVAR_GRID_ALL, 0, NULL, 0, 1.0 / 256, 7680, m, 128, &note);
    assert_int_equal(k, 128);
    assert_int_equal(m[0], 1);
    assert_int_equal(m[127], 7680);
    for (size_t i = 1; i < k; i++)
        assert_true(m[i] > m[i - 1]);
    assert_int_equal(note.asked, 7680);
    assert_int_equal(note.thinned, 7680 - 128);
    assert_non_null(strstr(taugrid_note_text(&note, 1.0 / 256, text, sizeof text),
                           "7680 tau points asked, 128 analyzed"));

    k = taugrid_build(AVAR_GRID_PER_DECADE, 1000, NULL, 0, 1.0 / 256, 7680, m, 128, &note);
    assert_int_equal(k, 128);
    assert_int_equal(m[0], 1);
    assert_true(m[127] == 7674); /* the per-decade grid's last point */
    assert_int_equal(note.thinned, note.asked - 128);

    /* the octave grid fits: used as asked, nothing said */
    k = taugrid_build(AVAR_GRID_OCTAVE, 0, NULL, 0, 1.0 / 256, 7680, m, 128, &note);
    assert_int_equal(k, 13);
    assert_int_equal(note.thinned, 0);
    assert_string_equal(taugrid_note_text(&note, 1.0 / 256, text, sizeof text), "");
}

static void test_taugrid_list_drops_rounds_and_merges_with_a_word(void **state)
{
    static const double taus[] = {0.001, 0.1, 1.0, 1.001, 10.0, 100.0};
    uint64_t m[128];
    struct taugrid_note note;
    char text[512];
    (void)state;

    size_t k = taugrid_build(AVAR_GRID_OCTAVE, 0, taus, 6, 0.01, 1000, m, 128, &note);
    assert_int_equal(k, 3); /* m = 10, 100, 1000 */
    assert_int_equal(m[0], 10);
    assert_int_equal(m[2], 1000);
    assert_int_equal(note.below, 1);  /* 0.001 < tau0 / 2 */
    assert_int_equal(note.beyond, 1); /* 100 s > 1000 tau0 */
    assert_int_equal(note.merged, 1); /* 1.001 -> m = 100 */
    assert_int_equal(note.rounded, 1);
    taugrid_note_text(&note, 0.01, text, sizeof text);
    assert_non_null(strstr(text, "1 below tau0/2 = 0.005 s dropped"));
    assert_non_null(strstr(text, "1 beyond the stop tau 10 s dropped"));
    assert_non_null(strstr(text, "1 merged with another on the same m"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_taugrid_all_thinned_over_the_whole_range),
        cmocka_unit_test(test_taugrid_list_drops_rounds_and_merges_with_a_word),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * test_typical.c - typical coefficients beside a characterization (analysis/typical.c):
 * the built-in ADIS16250 values, config/datasheet.ini read as a scene giving the same
 * ones, a scene's first and named gyro (absent terms NaN, the source naming file and
 * gyro), an unknown gyro (-ENOENT with a message) and a scene that cannot be loaded.
 * The tests run from the repository root (config/ is read there).
 */
#include "testutil.h"

#include "analysis/typical.h"
#include "core/terms.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define TWO_GYROS                                                                                  \
    "[scene]\nrate = 100 Hz\nduration = 60 s\n"                                                    \
    "[gyro X]\ncan_id = 0x250\nN = 0.03 deg/sqrt(s)\nK = 0.002 deg/s/sqrt(s)\n"                    \
    "[gyro Yaw]\ncan_id = 0x251\nN = 0.07 deg/sqrt(s)\nB = 0.01 deg/s\nQ = 0.004 deg\n"

/* @text into a fresh temporary .ini file; its path in @path (a mkstemps template). */
static void write_scene(char *path, const char *text)
{
    int fd = mkstemps(path, 4);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    assert_non_null(f);
    assert_true(fputs(text, f) >= 0);
    assert_int_equal(fclose(f), 0);
}

static void test_typical_adis16250_values(void **state)
{
    struct typical t;
    (void)state;
    memset(&t, 0x55, sizeof t);
    typical_adis16250(&t);
    assert_true(t.coef[TERM_N] == 0.056);
    assert_true(t.coef[TERM_B] == 0.016);
    for (int i = 0; i < TERM_COUNT; i++)
        if (i != TERM_N && i != TERM_B)
            assert_true(isnan(t.coef[i]));
    assert_string_equal(t.source, "ADIS16250 datasheet, unconfirmed");
}

/* typical.h: config/datasheet.ini holds the same values as the built-in ones. */
static void test_typical_datasheet_scene_matches_builtin(void **state)
{
    struct typical a, b;
    char err[256] = "";
    (void)state;
    typical_adis16250(&a);
    assert_int_equal(typical_from_scene("config/datasheet.ini", NULL, &b, err, sizeof err), 0);
    for (int i = 0; i < TERM_COUNT; i++) {
        assert_int_equal(isnan(a.coef[i]), isnan(b.coef[i]));
        if (!isnan(a.coef[i]))
            assert_true(a.coef[i] == b.coef[i]);
    }
    assert_string_equal(b.source, "config/datasheet.ini, gyro Z");
}

static void test_typical_from_scene_first_and_named(void **state)
{
    char path[] = "/tmp/test_typical_XXXXXX.ini", want[160], err[256] = "";
    struct typical t;
    (void)state;
    write_scene(path, TWO_GYROS);

    assert_int_equal(typical_from_scene(path, NULL, &t, err, sizeof err), 0);
    assert_true(t.coef[TERM_N] == 0.03);
    assert_true(t.coef[TERM_K] == 0.002);
    for (int i = 0; i < TERM_COUNT; i++)
        if (i != TERM_N && i != TERM_K)
            assert_true(isnan(t.coef[i]));
    snprintf(want, sizeof want, "%s, gyro X", path);
    assert_string_equal(t.source, want);

    assert_int_equal(typical_from_scene(path, "Yaw", &t, err, sizeof err), 0);
    assert_true(t.coef[TERM_N] == 0.07);
    assert_true(t.coef[TERM_B] == 0.01);
    assert_true(t.coef[TERM_Q] == 0.004);
    assert_true(isnan(t.coef[TERM_K]));
    assert_true(isnan(t.coef[TERM_R]));
    snprintf(want, sizeof want, "%s, gyro Yaw", path);
    assert_string_equal(t.source, want);
    assert_int_equal(unlink(path), 0);
}

static void test_typical_unknown_gyro_is_enoent(void **state)
{
    char path[] = "/tmp/test_typical_XXXXXX.ini", want[256], err[256] = "";
    struct typical t;
    (void)state;
    write_scene(path, TWO_GYROS);
    assert_int_equal(typical_from_scene(path, "Z", &t, err, sizeof err), -ENOENT);
    snprintf(want, sizeof want, "%s: no gyro 'Z'", path);
    assert_string_equal(err, want);
    assert_int_equal(typical_from_scene(path, "x", &t, err, sizeof err), -ENOENT); /* case */
    assert_int_equal(unlink(path), 0);
}

static void test_typical_unloadable_scene_fails(void **state)
{
    char path[] = "/tmp/test_typical_XXXXXX.ini", err[256] = "";
    struct typical t;
    (void)state;
    assert_true(typical_from_scene("/nonexistent-dir/none.ini", NULL, &t, err, sizeof err) < 0);
    assert_true(strlen(err) > 0);
    err[0] = '\0';
    write_scene(path, "[scene]\nrate = 100 Hz\n"); /* no duration, no gyro */
    assert_int_equal(typical_from_scene(path, NULL, &t, err, sizeof err), -EINVAL);
    assert_true(strlen(err) > 0);
    assert_int_equal(unlink(path), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_typical_adis16250_values),
        cmocka_unit_test(test_typical_datasheet_scene_matches_builtin),
        cmocka_unit_test(test_typical_from_scene_first_and_named),
        cmocka_unit_test(test_typical_unknown_gyro_is_enoent),
        cmocka_unit_test(test_typical_unloadable_scene_fails),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * test_progress.c - the live progress line (analysis/progress.c): the exact text (frames,
 * samples per gyro of the scene's count, lost, frames/s, elapsed, remaining at the
 * slowest gyro's rate), "?" when the remaining time is unknown, h:mm:ss past an hour, a
 * buffer too small refused; progress_update() at most every PROGRESS_PERIOD_MS (by the
 * clock it is given), the frame rate since the previous line, a shorter line blanking
 * the longer one before it, and the newline at the end only when a line was shown.
 */
#include "testutil.h"

#include "analysis/progress.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const names[] = {"X", "Y", "Z"};

static void test_progress_format_line(void **state)
{
    const uint64_t samples[] = {30000, 15000, 29000};
    struct progress_view v = {.frames = 74001,
                              .ngyros = 3,
                              .names = names,
                              .samples = samples,
                              .expected = 75000,
                              .lost = 2,
                              .frame_rate = 2999.6,
                              .elapsed_s = 10.0};
    char buf[256];
    (void)state;

    /* Y is the slowest: 60000 more at 1500/s = 40 s */
    int n = progress_format(&v, buf, sizeof buf);
    assert_int_equal(n, (int)strlen(buf));
    assert_string_equal(buf, "\rframes 74001 | samples X 30000 Y 15000 Z 29000 of 75000 | lost 2 "
                             "| 3000 frames/s | elapsed 0:10 | remaining 0:40");
    v.elapsed_s = 3725.4; /* 1:02:05 */
    v.expected = 0;       /* no count: remaining unknown */
    progress_format(&v, buf, sizeof buf);
    assert_non_null(strstr(buf, "Z 29000 | lost"));
    assert_non_null(strstr(buf, "elapsed 1:02:05 | remaining ?"));
    const uint64_t none[] = {0, 0, 0};
    v.samples = none;
    v.expected = 100;
    progress_format(&v, buf, sizeof buf);
    assert_non_null(strstr(buf, "remaining ?")); /* no rate yet */
    assert_int_equal(progress_format(&v, buf, 20), -ENOSPC);
    assert_int_equal(progress_format(NULL, buf, sizeof buf), -EINVAL);
}

static void test_progress_update_rate_limited(void **state)
{
    static struct stream st;
    static struct progress p;
    struct capture_stats cs = {0};
    const uint32_t ids[] = {0x250, 0x251};
    char *text = NULL;
    size_t len = 0;
    (void)state;

    assert_int_equal(stream_init(&st, ids, 2, 0x7FF, 100), 0);
    FILE *f = open_memstream(&text, &len);
    assert_non_null(f);
    progress_init(&p, f, names, 1000, 10000);
    cs.frames = 100;
    st.g[0].n = st.g[1].n = 50;
    assert_int_equal(progress_update(&p, &st, &cs, 10000 + PROGRESS_PERIOD_MS - 1, 0), 0);
    assert_int_equal(progress_update(&p, &st, &cs, 10000 + PROGRESS_PERIOD_MS, 0), 1);
    cs.frames = 1100;
    st.g[0].n = st.g[1].n = 550;
    assert_int_equal(progress_update(&p, &st, &cs, 10000 + 2 * PROGRESS_PERIOD_MS - 1, 0), 0);
    assert_int_equal(progress_update(&p, &st, &cs, 10000 + 2 * PROGRESS_PERIOD_MS, 0), 1);
    /* forced, 1 ms later: no frames since, a shorter line padded to the last length */
    assert_int_equal(progress_update(&p, &st, &cs, 10000 + 2 * PROGRESS_PERIOD_MS + 1, 1), 1);
    progress_end(&p);
    fclose(f);
    char *l2 = strchr(text + 1, '\r'), *l3 = l2 ? strchr(l2 + 1, '\r') : NULL;
    assert_non_null(l3);
    assert_true(strncmp(text, "\rframes 100 | samples X 50 Y 50 of 1000 | lost 0 | 200 frames/s |",
                        64) == 0);
    assert_true(strncmp(l2, "\rframes 1100 | samples X 550 Y 550 of 1000 | lost 0 | 2000 frames/s",
                        67) == 0);
    assert_non_null(strstr(l3, "| 0 frames/s |"));
    assert_int_equal(strlen(l3), (size_t)(l3 - l2) + 1); /* padded to the previous length, + \n */
    assert_int_equal(text[len - 1], '\n');
    free(text);
    /* nothing shown: no newline */
    text = NULL;
    f = open_memstream(&text, &len);
    progress_init(&p, f, names, 1000, 0);
    progress_end(&p);
    fclose(f);
    assert_int_equal(len, 0);
    free(text);
    stream_free(&st);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_progress_format_line),
        cmocka_unit_test(test_progress_update_rate_limited),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/*
 * test_busnote.c - what the frames suggest of a scene that does not match the bus
 * (analysis/busnote.c): an id whose frames fail the raw-mirror CRC, a few CRC errors among
 * valid frames (no hint), CAN FD frames on a raw gyro's id, ARI frames from another source
 * address than the scene's.
 */
#include "testutil.h"

#include "analysis/busnote.h"
#include "analysis/stream.h"
#include "core/frame.h"
#include "core/j1939.h"

#include <linux/can.h>
#include <string.h>

#define END 0x24Fu

/* @n raw frames of gyro id @id (counter from 0), CRC computed over @crc_id. */
static void feed_raw(struct stream *s, uint32_t id, uint32_t crc_id, unsigned n)
{
    for (unsigned k = 0; k < n; k++) {
        struct frame_raw f = {.gyro_out = 0x8000, .range_code = 4, .seq = (uint8_t)k};
        uint8_t b[8];
        assert_int_equal(frame_raw_encode(crc_id, &f, b), 0);
        assert_int_equal(stream_feed(s, id, b, 8, NULL), 0);
    }
}

/* Whether a note of @bn contains @text. */
static bool has_note(const struct busnote *bn, const char *text)
{
    for (size_t i = 0; i < bn->n; i++)
        if (strstr(bn->text[i], text))
            return true;
    return false;
}

static void test_busnote_crc_hint(void **state)
{
    struct stream s;
    struct busnote bn;
    uint32_t ids[] = {0x18F};
    const char *names[] = {"X"};
    char buf[BUSNOTE_LEN];
    (void)state;

    /* frames of 0x250 re-sent on 0x18F: every CRC fails */
    assert_int_equal(stream_init(&s, ids, 1, END, 1000), 0);
    feed_raw(&s, 0x18F, 0x250, 50);
    assert_int_equal(busnote_format_text(&s.g[0], buf, sizeof buf), 1);
    assert_non_null(strstr(buf, "0x18F does not carry the raw-mirror format: 50 of its 50 "
                                "frames failed the CRC (50)"));
    busnote_collect(&s, names, 0, 0, NULL, &bn);
    assert_true(has_note(&bn, "0x18F does not carry the raw-mirror format"));
    stream_free(&s);

    /* 15 frames, all failing: too few to doubt the format; 16: said */
    assert_int_equal(stream_init(&s, ids, 1, END, 1000), 0);
    feed_raw(&s, 0x18F, 0x250, BUSNOTE_FORMAT_MIN - 1);
    assert_int_equal(busnote_format_text(&s.g[0], buf, sizeof buf), 0);
    feed_raw(&s, 0x18F, 0x250, 1);
    assert_int_equal(busnote_format_text(&s.g[0], buf, sizeof buf), 1);
    stream_free(&s);

    /* 3 CRC errors among 50 valid frames: counted, no hint */
    assert_int_equal(stream_init(&s, ids, 1, END, 1000), 0);
    feed_raw(&s, 0x18F, 0x18F, 50);
    feed_raw(&s, 0x18F, 0x250, 3);
    assert_int_equal(s.g[0].crc_errors, 3);
    assert_int_equal(busnote_format_text(&s.g[0], buf, sizeof buf), 0);
    busnote_collect(&s, names, 0, 0, NULL, &bn);
    assert_false(has_note(&bn, "does not carry"));
    stream_free(&s);
}

static void test_busnote_fd_on_raw_id(void **state)
{
    struct stream s;
    struct busnote bn;
    uint32_t ids[] = {0x250};
    const char *names[] = {"X"};
    uint8_t b[12] = {0};
    (void)state;

    assert_int_equal(stream_init(&s, ids, 1, END, 1000), 0);
    for (int k = 0; k < 5; k++)
        assert_int_equal(stream_feed_fd(&s, 0x250, b, 12, NULL), 0);
    busnote_collect(&s, names, 0, 0, NULL, &bn);
    assert_true(has_note(&bn, "gyro X: 5 CAN FD frames on its id 0x250"));
    assert_true(has_note(&bn, "format = fd-batch?"));
    stream_free(&s);
}

static void test_busnote_ari_source_address(void **state)
{
    struct stream s;
    struct busnote bn;
    uint32_t ids[] = {CAN_EFF_FLAG | j1939_id(3, J1939_PGN_ARI, 0x80)};
    const char *names[] = {"yaw"};
    struct j1939_ari a = {.has = {true, true, true}};
    uint8_t b[8];
    (void)state;

    assert_int_equal(j1939_ari_encode(&a, b), 0);
    assert_int_equal(stream_init(&s, ids, 1, END, 1000), 0);
    assert_int_equal(stream_set_ari(&s, 0, J1939_YAW), 0);
    for (int k = 0; k < 20; k++)
        assert_int_equal(
            stream_feed(&s, CAN_EFF_FLAG | j1939_id(3, J1939_PGN_ARI, 0x81), b, 8, NULL), 0);
    busnote_collect(&s, names, 0, 0, NULL, &bn);
    assert_true(has_note(&bn, "ARI frames seen from source address 0x81 (20 frames"));
    assert_true(has_note(&bn, "set j1939_sa = 0x81?"));
    /* the scene's own address sending more: no suggestion */
    for (int k = 0; k < 30; k++)
        assert_int_equal(stream_feed(&s, ids[0], b, 8, NULL), 0);
    busnote_collect(&s, names, 0, 0, NULL, &bn);
    assert_false(has_note(&bn, "set j1939_sa"));
    stream_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_busnote_crc_hint),
        cmocka_unit_test(test_busnote_fd_on_raw_id),
        cmocka_unit_test(test_busnote_ari_source_address),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

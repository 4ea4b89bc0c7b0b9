/*
 * test_crc8.c - CRC-8/SAE-J1850 (core/crc8.c): catalogue check value, empty input,
 * running vs one-shot agreement, and the table against a bit-by-bit reference.
 * Reference: CRC RevEng catalogue, "CRC-8/SAE-J1850" (check 0x4B).
 */
#include "testutil.h"

#include "core/crc8.h"

#include <string.h>

static const uint8_t check_input[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};

/* Straightforward MSB-first shift register, the definition the table must match. */
static uint8_t ref_crc8(const uint8_t *data, size_t len)
{
    uint8_t reg = 0xFF;

    for (size_t i = 0; i < len; i++) {
        reg ^= data[i];
        for (int b = 0; b < 8; b++)
            reg = (uint8_t)((reg & 0x80u) ? ((unsigned)reg << 1) ^ 0x1Du : (unsigned)reg << 1);
    }
    return (uint8_t)(reg ^ 0xFFu);
}

static void test_crc8_check_value(void **state)
{
    (void)state;
    assert_int_equal(crc8_j1850(check_input, sizeof check_input), 0x4B);
}

static void test_crc8_empty_input(void **state)
{
    (void)state;
    /* init 0xFF, xorout 0xFF: nothing processed gives 0x00 */
    assert_int_equal(crc8_j1850(check_input, 0), 0x00);
    assert_int_equal(crc8_j1850_update(0xFF, check_input, 0), 0xFF);
    assert_int_equal(crc8_j1850_update(0x5A, check_input, 0), 0x5A);
}

static void test_crc8_update_matches_one_shot(void **state)
{
    (void)state;
    for (size_t split = 0; split <= sizeof check_input; split++) {
        uint8_t reg = crc8_j1850_update(0xFF, check_input, split);
        reg = crc8_j1850_update(reg, check_input + split, sizeof check_input - split);
        assert_int_equal(reg ^ 0xFF, 0x4B);
    }
    /* byte at a time */
    uint8_t reg = 0xFF;
    for (size_t i = 0; i < sizeof check_input; i++)
        reg = crc8_j1850_update(reg, &check_input[i], 1);
    assert_int_equal(reg ^ 0xFF, crc8_j1850(check_input, sizeof check_input));
}

static void test_crc8_matches_bitwise_reference(void **state)
{
    uint8_t buf[300];

    (void)state;
    for (size_t i = 0; i < sizeof buf; i++)
        buf[i] = (uint8_t)(i * 37u + 11u);
    /* every single byte value (exercises every table entry) */
    for (unsigned v = 0; v < 256; v++) {
        uint8_t b = (uint8_t)v;
        assert_int_equal(crc8_j1850(&b, 1), ref_crc8(&b, 1));
    }
    for (size_t n = 0; n <= sizeof buf; n += 7)
        assert_int_equal(crc8_j1850(buf, n), ref_crc8(buf, n));
}

static void test_crc8_frame_example(void **state)
{
    /* frame.h example: id 0x250 LE, then bytes 0..6 of 250#55BF2280140007C3 */
    static const uint8_t msg[] = {0x50, 0x02, 0x55, 0xBF, 0x22, 0x80, 0x14, 0x00, 0x07};

    (void)state;
    assert_int_equal(crc8_j1850(msg, sizeof msg), 0xC3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc8_check_value),
        cmocka_unit_test(test_crc8_empty_input),
        cmocka_unit_test(test_crc8_update_matches_one_shot),
        cmocka_unit_test(test_crc8_matches_bitwise_reference),
        cmocka_unit_test(test_crc8_frame_example),
    };
    return cmocka_run_group_tests_name("crc8", tests, NULL, NULL);
}

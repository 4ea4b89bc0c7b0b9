/*
 * test_canif.c - the libsocketcan wrapper's error paths on the host, which has no CAN
 * interface: an unknown interface, a bad name, and a non-CAN interface (lo) that has
 * neither bit timing nor a controller state. The real controller (slcan) is tested in
 * tests/integration/test_canif.sh.
 */
#include "testutil.h"

#include "core/canif.h"

#include <errno.h>
#include <string.h>

static void test_canif_unknown_interface(void **state)
{
    struct canif_status st;
    uint32_t bps = 7;
    (void)state;
    assert_int_equal(canif_bitrate("gbnosuch0", &bps), -ENODEV);
    assert_int_equal(bps, 7);
    assert_int_equal(canif_status("gbnosuch0", &st), -ENODEV);
}

static void test_canif_bad_arguments(void **state)
{
    struct canif_status st;
    uint32_t bps;
    (void)state;
    assert_int_equal(canif_bitrate("a-name-far-too-long", &bps), -EINVAL);
    assert_int_equal(canif_bitrate("", &bps), -EINVAL);
    assert_int_equal(canif_bitrate(NULL, &bps), -EINVAL);
    assert_int_equal(canif_bitrate("lo", NULL), -EINVAL);
    assert_int_equal(canif_status("lo", NULL), -EINVAL);
    assert_int_equal(canif_status(NULL, &st), -EINVAL);
}

static void test_canif_not_a_controller(void **state)
{
    struct canif_status st = {.state = CANIF_BUS_OFF};
    uint32_t bps = 7;
    (void)state;
    assert_int_equal(canif_bitrate("lo", &bps), -EOPNOTSUPP);
    assert_int_equal(bps, 7);
    assert_int_equal(canif_status("lo", &st), 0);
    assert_int_equal(st.state, CANIF_STATE_NA);
}

static void test_canif_configure_paths(void **state)
{
    const char *step = "x";
    unsigned tx = 7, rx = 7;
    (void)state;
    /* lo is not a controller: nothing to configure, nothing changed */
    assert_int_equal(canif_configure("lo", 250000, 100, &step), -EOPNOTSUPP);
    assert_string_equal(step, "");
    assert_int_equal(canif_configure("gbnosuch0", 250000, -1, NULL), -ENODEV);
    assert_int_equal(canif_configure("", 0, -1, NULL), -EINVAL);
    assert_int_equal(canif_restart("lo"), -EOPNOTSUPP);
    assert_int_equal(canif_restart("gbnosuch0"), -ENODEV);
    assert_int_equal(canif_berr("lo", &tx, &rx), -EOPNOTSUPP);
    assert_int_equal(tx, 7);
    assert_int_equal(canif_berr("lo", NULL, &rx), -EINVAL);
}

static void test_canif_state_names(void **state)
{
    (void)state;
    assert_string_equal(canif_state_name(CANIF_ERROR_ACTIVE), "error-active");
    assert_string_equal(canif_state_name(CANIF_ERROR_PASSIVE), "error-passive");
    assert_string_equal(canif_state_name(CANIF_BUS_OFF), "bus-off");
    assert_string_equal(canif_state_name(CANIF_STATE_NA), "n/a");
    assert_string_equal(canif_state_name((enum canif_state)99), "unknown");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_canif_unknown_interface),
        cmocka_unit_test(test_canif_bad_arguments),
        cmocka_unit_test(test_canif_not_a_controller),
        cmocka_unit_test(test_canif_configure_paths),
        cmocka_unit_test(test_canif_state_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

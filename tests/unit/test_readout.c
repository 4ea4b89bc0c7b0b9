/*
 * test_readout.c - which internal sample a host read returns: the floor is exact at the
 * integer points of j r (256 Hz read at 50 Hz), the seq advance per read is floor(r) or
 * ceil(r), reads faster than the device repeat samples, and readout_reads() is the
 * smallest covering count.
 */
#include "testutil.h"

#include "core/readout.h"

static void test_readout_paper_ratio_exact(void **state)
{
    (void)state;
    /* r = 5.12 = 128/25: j r is an integer exactly at multiples of 25 */
    for (uint64_t q = 0; q < 40000; q++)
        assert_int_equal(readout_sample(256.0, 50.0, 25 * q), 128 * q);
    assert_int_equal(readout_sample(256.0, 50.0, 1), 5);
    assert_int_equal(readout_sample(256.0, 50.0, 24), 122); /* 122.88 */
    for (uint64_t j = 1; j < 100000; j++) {
        uint64_t d = readout_sample(256.0, 50.0, j) - readout_sample(256.0, 50.0, j - 1);
        assert_true(d == 5 || d == 6);
    }
    assert_int_equal(readout_sample(256.0, 50.0, 999999999), 5119999994); /* 5119999994.88 */
}

static void test_readout_faster_and_equal(void **state)
{
    (void)state;
    for (uint64_t j = 0; j < 1000; j++) {
        assert_int_equal(readout_sample(100.0, 200.0, j), j / 2);
        assert_int_equal(readout_sample(256.0, 256.0, j), j);
        assert_int_equal(readout_sample(100.0, 50.0, j), 2 * j);
    }
}

/* Equal rates that are not representable (SMPL_PRD 0x01: 1 / 3.906 ms = 256.016... Hz, the
 * same double for device and host): every read is its own sample, over 10^7 reads (the
 * double-rounded quotient once fell an ulp short and repeated samples 16383, 32766, ...). */
static void test_readout_equal_unrepresentable(void **state)
{
    (void)state;
    const double hz[] = {1.0 / 0.003906, 1.0 / 0.060540, 1.0 / 0.07812, 1000.0 / 3.0};
    for (size_t i = 0; i < sizeof hz / sizeof hz[0]; i++)
        for (uint64_t j = 0; j < 10000000; j += (j < 100000 ? 1 : 7))
            assert_int_equal(readout_sample(hz[i], hz[i], j), j);
    /* twice the rate: exactly 2j; half: j / 2 */
    for (uint64_t j = 0; j < 1000000; j++) {
        assert_int_equal(readout_sample(2.0 * hz[0], hz[0], j), 2 * j);
        assert_int_equal(readout_sample(hz[0], 2.0 * hz[0], j), j / 2);
    }
}

static void test_readout_reads(void **state)
{
    (void)state;
    assert_int_equal(readout_reads(256.0, 50.0, 384000), 75000);
    assert_int_equal(readout_reads(256.0, 50.0, 384001), 75001);
    assert_int_equal(readout_reads(256.0, 256.0, 30720), 30720);
    assert_int_equal(readout_reads(100.0, 200.0, 1000), 2000);
    assert_int_equal(readout_reads(100.0, 50.0, 1001), 501);
    for (uint64_t n = 1; n < 3000; n++) {
        uint64_t j = readout_reads(256.0, 50.0, n);
        assert_true(readout_sample(256.0, 50.0, j) >= n);
        assert_true(readout_sample(256.0, 50.0, j - 1) < n);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_readout_paper_ratio_exact),
        cmocka_unit_test(test_readout_faster_and_equal),
        cmocka_unit_test(test_readout_equal_unrepresentable),
        cmocka_unit_test(test_readout_reads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

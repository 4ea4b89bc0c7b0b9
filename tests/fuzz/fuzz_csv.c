/*
 * fuzz_csv.c - libFuzzer target: the record reader (input_read) on any bytes, as CSV in
 * deg/s, as CSV of counts, and as raw int16: accepted records hold only finite values,
 * refusals name the place.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/input.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void one(const uint8_t *data, size_t size, enum input_format fmt, enum input_unit unit)
{
    struct input_options opt;
    struct input_record rec = {0};
    char err[512] = "";

    input_options_default(&opt);
    opt.format = fmt;
    opt.unit = unit;
    opt.lsb_dps = unit == INPUT_LSB ? 0.07326 : 0;
    opt.max_samples = 1u << 16;
    FILE *f = fmemopen((void *)data, size, "rb");
    if (!f)
        return;
    int r = input_read(f, "fuzz.csv", &opt, &rec, err, sizeof err);
    fclose(f);
    if (r == -EINVAL && strncmp(err, "fuzz.csv", 8) != 0)
        abort();
    if (r == 0) { /* never infinite; NaN only for a lost sample, and every one counted */
        uint64_t lost = 0;
        for (size_t i = 0; rec.rate && i < rec.n; i++) {
            if (isinf(rec.rate[i]))
                abort();
            lost += isnan(rec.rate[i]);
        }
        for (size_t i = 0; rec.counts && i < rec.n; i++)
            lost += rec.counts[i] == INT16_MIN;
        if (lost != rec.missing || lost >= rec.n)
            abort();
    }
    input_record_free(&rec);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0)
        return 0;
    one(data, size, INPUT_CSV, INPUT_DEG_S);
    one(data, size, INPUT_CSV, INPUT_LSB);
    one(data, size, INPUT_S16, INPUT_LSB);
    return 0;
}

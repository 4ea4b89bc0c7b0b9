/*
 * fuzz_logread.c - libFuzzer target: the candump -L log reader (logread_stream) on any
 * bytes, through fmemopen. A malformed line must give -EINVAL with a "NAME:LINE:" message;
 * nothing may crash, leak or hang.
 */
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/frame.h"
#include "analysis/logread.h"
#include "analysis/stream.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const uint32_t ids[] = {0x250, 0x251};
    static struct stream st;
    struct logread_stats ls;
    char err[512] = "";

    if (size == 0)
        return 0;
    FILE *f = fmemopen((void *)data, size, "r");
    if (!f)
        return 0;
    if (stream_init(&st, ids, 2, FRAME_DEFAULT_END_ID, 1u << 16) != 0)
        abort();
    int r = logread_stream(f, "fuzz.log", &st, &ls, err, sizeof err);
    if (r == -EINVAL && strncmp(err, "fuzz.log:", 9) != 0)
        abort(); /* every malformed line is named */
    fclose(f);
    stream_free(&st);
    return 0;
}

/*
 * fuzz_frame.c - libFuzzer target: every frame decoder through the stream classifier
 * (stream_feed: raw mirror, end of run, and whatever formats the stream knows), plus the
 * decoders called directly. Input: 4 bytes CAN id (LE, flags included), 1 byte length,
 * the data; repeated, so sequences of frames reach the timeline logic.
 * Invariants checked: a decoded raw frame re-encodes to the same payload; no crash,
 * no sanitizer report, no timeline beyond max_samples.
 */
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/frame.h"
#include "core/j1939.h"
#include "analysis/stream.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const uint32_t ids[] = {0x250, 0x251, 0x252};
    static struct stream st;

    if (stream_init(&st, ids, 3, FRAME_DEFAULT_END_ID, 4096) != 0)
        abort();
    while (size >= 5) {
        uint32_t id = (uint32_t)data[0] | (uint32_t)data[1] << 8 | (uint32_t)data[2] << 16 |
                      (uint32_t)data[3] << 24;
        uint8_t len = data[4];
        data += 5, size -= 5;
        size_t n = len < size ? len : size;
        uint8_t buf[64] = {0};
        memcpy(buf, data, n > sizeof buf ? sizeof buf : n);
        if (stream_feed(&st, id, buf, len > 64 ? 64 : len, NULL) == -ENOMEM)
            break;

        struct frame_raw f;
        uint8_t again[FRAME_DLC];
        if (frame_raw_decode(id & 0x1FFFFFFFu, buf, len, &f) == 0 &&
            (frame_raw_encode(id & 0x1FFFFFFFu, &f, again) != 0 || memcmp(again, buf, FRAME_DLC)))
            abort(); /* decode and encode disagree */
        struct frame_end e;
        (void)frame_end_decode(id & 0x1FFFFFFFu, buf, len, &e);
        struct j1939_ari a;
        (void)j1939_ari_decode(buf, len, &a);
        data += n, size -= n;
    }
    (void)stream_finish(&st);
    for (size_t i = 0; i < st.ngyros; i++)
        if (st.g[i].n > st.max_samples)
            abort();
    stream_free(&st);
    return 0;
}

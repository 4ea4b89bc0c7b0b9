/*
 * decode.c - one frame of a scene as DBC-named signals (decode.h).
 */
#include "analysis/decode.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/types.h>

#include "analysis/logread.h"
#include "core/canlog.h"
#include "core/infile.h"
#include "core/frame.h"
#include "core/j1939.h"

/* A line being written: overflow is remembered, not a crash. */
struct out {
    char *buf;
    size_t size, n;
    bool full;
};

static void put(struct out *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(struct out *o, const char *fmt, ...)
{
    va_list ap;
    int k;

    if (o->full)
        return;
    va_start(ap, fmt);
    k = vsnprintf(o->buf + o->n, o->size - o->n, fmt, ap);
    va_end(ap);
    if (k < 0 || (size_t)k >= o->size - o->n)
        o->full = true;
    else
        o->n += (size_t)k;
}

static void sig(struct out *o, const char *name, long long raw)
{
    put(o, " %s=%lld", name, raw);
}

static void phys(struct out *o, const char *name, double v)
{
    put(o, " %s.phys=%.9g", name, v);
}

/* ND (bit 15) and EA (bit 14) of an output word, as NAME_EA, NAME_ND. */
static void flags(struct out *o, const char *prefix, uint16_t word)
{
    put(o, " %s_EA=%d %s_ND=%d", prefix, (word & FRAME_WORD_EA) != 0, prefix,
        (word & FRAME_WORD_ND) != 0);
}

static void status_bits(struct out *o, uint8_t status)
{
    static const char *const st[8] = {"SUPPLY_LOW", "SUPPLY_HIGH",    "FLASH_FAIL", "SPI_FAIL",
                                      "OVER_RANGE", "SELF_TEST_FAIL", "ALARM1",     "ALARM2"};

    for (unsigned b = 0; b < 8; b++)
        sig(o, st[b], ((unsigned)status >> b) & 1u);
}

static void raw_signals(struct out *o, const struct frame_raw *f, uint8_t crc)
{
    char rate[24];
    int16_t c = frame_gyro_counts(f->gyro_out), t = frame_temp_counts(f->temp_out);

    snprintf(rate, sizeof rate, "GYRO_RATE_%.0f", frame_range_dps(f->range_code));
    sig(o, "RANGE_CODE", f->range_code);
    sig(o, rate, c);
    put(o, " GYRO_EA=%d GYRO_ND=%d", (f->gyro_out & FRAME_WORD_EA) != 0,
        (f->gyro_out & FRAME_WORD_ND) != 0);
    sig(o, "TEMP", t);
    flags(o, "TEMP", f->temp_out);
    sig(o, "FILTER_M", f->filter_m);
    status_bits(o, f->status);
    sig(o, "SEQ", f->seq);
    sig(o, "CRC", crc);
    phys(o, rate, c * frame_range_lsb(f->range_code));
    phys(o, "TEMP", FRAME_TEMP_ZERO_C + t * FRAME_TEMP_LSB_C);
}

/* A batch frame: BATCH_RATE_<k>_<range>, BATCH_EA_<k>, BATCH_ND_<k> for k = 1..count. */
static void batch_signals(struct out *o, const struct frame_batch *b, uint8_t crc)
{
    double lsb = frame_range_lsb(b->range_code);
    char name[40];

    sig(o, "BATCH_SEQ", b->seq);
    sig(o, "BATCH_COUNT", b->count);
    sig(o, "RANGE_CODE", b->range_code);
    sig(o, "FILTER_M", b->filter_m);
    status_bits(o, b->status);
    for (unsigned k = 1; k <= b->count; k++) {
        uint16_t w = b->gyro_out[k - 1];
        snprintf(name, sizeof name, "BATCH_RATE_%u_%.0f", k, frame_range_dps(b->range_code));
        sig(o, name, frame_gyro_counts(w));
        put(o, " BATCH_EA_%u=%d BATCH_ND_%u=%d", k, (w & FRAME_WORD_EA) != 0, k,
            (w & FRAME_WORD_ND) != 0);
    }
    sig(o, "TEMP", frame_temp_counts(b->temp_out));
    flags(o, "TEMP", b->temp_out);
    sig(o, "OVER_MASK", b->over_mask);
    sig(o, "BATCH_CRC", crc);
    for (unsigned k = 1; k <= b->count; k++) {
        snprintf(name, sizeof name, "BATCH_RATE_%u_%.0f", k, frame_range_dps(b->range_code));
        phys(o, name, frame_gyro_counts(b->gyro_out[k - 1]) * lsb);
    }
    phys(o, "TEMP", FRAME_TEMP_ZERO_C + frame_temp_counts(b->temp_out) * FRAME_TEMP_LSB_C);
}

static void hk_signals(struct out *o, const struct frame_hk *h, uint8_t crc)
{
    sig(o, "SUPPLY_OUT", h->supply_out & 0x0FFF);
    flags(o, "SUPPLY", h->supply_out);
    sig(o, "AUX_ADC", h->aux_adc & 0x0FFF);
    flags(o, "AUX", h->aux_adc);
    sig(o, "ANGL_OUT", h->angl_out & 0x3FFF);
    flags(o, "ANGL", h->angl_out);
    sig(o, "HK_SEQ", h->seq);
    sig(o, "HK_CRC", crc);
    phys(o, "SUPPLY_OUT", (h->supply_out & 0x0FFF) * FRAME_SUPPLY_LSB_V);
    phys(o, "AUX_ADC", (h->aux_adc & 0x0FFF) * FRAME_AUX_LSB_V);
    phys(o, "ANGL_OUT", (h->angl_out & 0x3FFF) * FRAME_ANGLE_LSB_DEG);
}

static void ari_signals(struct out *o, const uint8_t *data)
{
    static const char *const rate[3] = {"PITCH_RATE", "ROLL_RATE", "YAW_RATE"};
    static const char *const fom[3] = {"PITCH_FOM", "ROLL_FOM", "YAW_FOM"};
    unsigned raw[3];

    for (int ax = 0; ax < 3; ax++) {
        raw[ax] = (unsigned)(data[2 * ax] | data[2 * ax + 1] << 8);
        sig(o, rate[ax], raw[ax]);
    }
    for (int ax = 0; ax < 3; ax++)
        sig(o, fom[ax], (data[6] >> (2 * ax)) & 3u);
    sig(o, "LATENCY", data[7]);
    for (int ax = 0; ax < 3; ax++)
        phys(o, rate[ax], raw[ax] * J1939_RATE_LSB_DPS + J1939_RATE_OFFSET_DPS);
    phys(o, "LATENCY", data[7] * J1939_LATENCY_LSB_MS);
}

/* The kind of frame @id is in @sc: "raw", "hk", "end", "ari", "fd-batch", or NULL. */
static const char *kind_of(const struct scene *sc, uint32_t id)
{
    if (id == sc->end_id)
        return "end";
    for (size_t i = 0; i < sc->ngyros; i++) {
        const struct scene_gyro *g = &sc->gyro[i];
        if (scene_gyro_id(g) == id)
            return g->format == SCENE_FMT_J1939      ? "ari"
                   : g->format == SCENE_FMT_FD_BATCH ? "fd-batch"
                                                     : "raw";
        if (g->format == SCENE_FMT_RAW && g->has_housekeeping &&
            scene_gyro_housekeeping_id(g) == id)
            return "hk";
    }
    return NULL;
}

int decode_frame(const struct scene *sc, uint32_t can_id, const uint8_t *data, unsigned len,
                 char *buf, size_t size)
{
    struct out o = {.buf = buf, .size = size};
    const char *kind;
    int rc = -EPROTO;

    if (!sc || !data || !buf || size == 0)
        return -EINVAL;
    kind = kind_of(sc, can_id);
    if (!kind)
        return 0;
    buf[0] = '\0';
    if (can_id & FRAME_ID_EXT)
        put(&o, "%08X %s", (unsigned)(can_id & ~FRAME_ID_EXT), kind);
    else
        put(&o, "%03X %s", (unsigned)can_id, kind);
    if (kind[0] == 'f') {
        struct frame_batch b;
        if ((rc = frame_batch_decode(can_id, data, len, &b)) == 0)
            batch_signals(&o, &b, data[len - 1]);
    } else if (kind[0] == 'r') {
        struct frame_raw f;
        if ((rc = frame_raw_decode(can_id, data, len, &f)) == 0)
            raw_signals(&o, &f, data[7]);
    } else if (kind[0] == 'h') {
        struct frame_hk h;
        if ((rc = frame_hk_decode(can_id, data, len, &h)) == 0)
            hk_signals(&o, &h, data[7]);
    } else if (kind[0] == 'e') {
        struct frame_end e;
        if ((rc = frame_end_decode(can_id, data, len, &e)) == 0) {
            sig(&o, "END_TYPE", data[0]);
            sig(&o, "END_NGYROS", e.ngyros);
            sig(&o, "END_SAMPLES", e.samples);
            sig(&o, "END_STOPPED", e.stopped);
            sig(&o, "END_CRC", data[7]);
        }
    } else {
        struct j1939_ari a;
        if ((rc = j1939_ari_decode(data, len, &a)) == 0)
            ari_signals(&o, data);
    }
    if (rc)
        put(&o, " invalid %s", frame_reject_why(rc));
    return o.full ? -ENOSPC : 1;
}

int decode_log(const struct scene *sc, FILE *in, const char *name, FILE *out, char *err,
               size_t errsz)
{
    char line[LOGREAD_LINE_MAX + 2], buf[DECODE_LINE_MAX];
    size_t len;
    unsigned long long no = 0;
    int rc = 0, got;

    while ((got = infile_line(in, line, sizeof line, &len)) == 1) {
        struct canlog_frame f;
        const char *why = "malformed line";
        no++;
        int r = canlog_parse(line, &f, &why);
        if (r < 0) {
            snprintf(err, errsz, "%s:%llu: %s", name, no, why ? why : "malformed line");
            rc = -EINVAL;
            break;
        }
        if (r == 1 || (f.kind != CANLOG_DATA && f.kind != CANLOG_FD))
            continue;
        uint32_t id = f.can_id | (f.extended ? FRAME_ID_EXT : 0u);
        if (decode_frame(sc, id, f.data, f.len, buf, sizeof buf) == 1 &&
            fprintf(out, "%s\n", buf) < 0) {
            rc = -EIO;
            break;
        }
    }
    if (!rc && got == -E2BIG) {
        snprintf(err, errsz, "%s:%llu: line longer than %d characters", name, no + 1,
                 LOGREAD_LINE_MAX);
        rc = -EINVAL;
    } else if (!rc && got == -EIO) {
        snprintf(err, errsz, "%s: read error", name);
        rc = -EIO;
    }
    return rc;
}

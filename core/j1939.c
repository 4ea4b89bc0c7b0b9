/*
 * j1939.c - SAE J1939 identifiers and the Angular Rate Information message (see j1939.h
 * for the bit layout and the range conventions).
 *
 * Every field is moved with explicit shifts and masks, little-endian, so the code does
 * not depend on host byte order, struct padding or bit-field layout.
 * References: SAE J1939-21 (identifier, PDU1/PDU2, PGN), SAE J1939-71 (parameter ranges:
 * valid, indicator, error, not available), SAE J1939DA (PGN 61482 ARI).
 */
#include "core/j1939.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>

#define J1939_PRIO_SHIFT   26
#define J1939_PRIO_MASK    0x7u
#define J1939_PGN_SHIFT    8
#define J1939_SA_MASK      0xFFu
#define J1939_FOM_MASK     0x3u
#define J1939_B7_UNUSED    0xC0u  /* byte 7 bits 7-8, sent as 1s */
#define J1939_RATE_RAW_MAX 64000u /* +250 deg/s, the encoder's clamp */

static void put_le16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

static uint16_t get_le16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (p[1] << 8));
}

uint32_t j1939_id(unsigned priority, unsigned pgn, unsigned sa)
{
    return ((uint32_t)(priority & J1939_PRIO_MASK) << J1939_PRIO_SHIFT) |
           ((uint32_t)(pgn & J1939_PGN_MAX) << J1939_PGN_SHIFT) | (uint32_t)(sa & J1939_SA_MASK);
}

bool j1939_pgn_is_pdu2(unsigned pgn)
{
    return ((pgn >> 8) & 0xFFu) >= J1939_PDU2_MIN_PF;
}

int j1939_id_parse(uint32_t id, struct j1939_idf *f)
{
    unsigned pgn;

    if (!f || id > J1939_ID_MAX)
        return -EINVAL;
    pgn = (unsigned)(id >> J1939_PGN_SHIFT) & J1939_PGN_MAX;
    f->priority = (unsigned)(id >> J1939_PRIO_SHIFT) & J1939_PRIO_MASK;
    f->sa = (unsigned)id & J1939_SA_MASK;
    if (j1939_pgn_is_pdu2(pgn)) {
        f->pgn = pgn;
        f->da = J1939_DA_GLOBAL;
    } else {
        f->pgn = pgn & ~0xFFu;
        f->da = pgn & 0xFFu;
    }
    return 0;
}

uint16_t j1939_rate_raw(double rate_dps)
{
    if (isnan(rate_dps))
        return (uint16_t)J1939_U16_NA;
    if (rate_dps <= -J1939_RATE_CLAMP_DPS)
        return 0;
    if (rate_dps >= J1939_RATE_CLAMP_DPS)
        return (uint16_t)J1939_RATE_RAW_MAX;
    /* (rate + 250) * 128 lies in (0, 64000); round half away from zero */
    return (uint16_t)round((rate_dps - J1939_RATE_OFFSET_DPS) / J1939_RATE_LSB_DPS);
}

double j1939_rate_dps(uint16_t raw)
{
    return (double)raw * J1939_RATE_LSB_DPS + J1939_RATE_OFFSET_DPS;
}

int16_t j1939_rate_counts(uint16_t raw)
{
    int v = (int)raw - (int)J1939_RATE_ZERO_RAW;

    return (int16_t)(v > INT16_MAX ? INT16_MAX : v);
}

static uint8_t latency_raw(double ms)
{
    if (isnan(ms))
        return (uint8_t)J1939_U8_NA;
    if (ms <= 0.0)
        return 0;
    if (ms >= J1939_U8_VALID_MAX * J1939_LATENCY_LSB_MS)
        return (uint8_t)J1939_U8_VALID_MAX;
    return (uint8_t)round(ms / J1939_LATENCY_LSB_MS);
}

int j1939_ari_encode(const struct j1939_ari *a, uint8_t out[J1939_DLC])
{
    unsigned foms = J1939_B7_UNUSED;

    if (!a || !out)
        return -EINVAL;
    for (unsigned i = 0; i < 3; i++)
        if (a->has[i] && (isnan(a->rate_dps[i]) || a->fom[i] > J1939_FOM_MASK))
            return -EINVAL;

    for (unsigned i = 0; i < 3; i++) {
        uint16_t raw = (uint16_t)J1939_U16_NA;
        unsigned fom = J1939_FOM_NA;

        if (a->has[i]) {
            raw = j1939_rate_raw(a->rate_dps[i]);
            fom = fabs(a->rate_dps[i]) > J1939_RATE_CLAMP_DPS ? J1939_FOM_ERROR : a->fom[i];
        }
        put_le16(&out[2 * i], raw);
        foms |= fom << (2 * i);
    }
    out[6] = (uint8_t)foms;
    out[7] = latency_raw(a->latency_ms);
    return 0;
}

int j1939_ari_decode(const uint8_t *data, unsigned len, struct j1939_ari *a)
{
    struct j1939_ari r;

    if (!data || !a)
        return -EINVAL;
    if (len != J1939_DLC)
        return -EMSGSIZE;

    for (unsigned i = 0; i < 3; i++) {
        uint16_t raw = get_le16(&data[2 * i]);

        if (raw <= J1939_U16_VALID_MAX) {
            r.has[i] = true;
            r.rate_dps[i] = j1939_rate_dps(raw);
            r.fom[i] = (uint8_t)((data[6] >> (2 * i)) & J1939_FOM_MASK);
        } else {
            /* 0xFB00-0xFEFF: indicator, reserved, error; 0xFF00-0xFFFF: not available */
            r.has[i] = false;
            r.rate_dps[i] = NAN;
            r.fom[i] = (uint8_t)(raw >= J1939_U16_NA_MIN ? J1939_FOM_NA : J1939_FOM_ERROR);
        }
    }
    r.latency_ms = data[7] <= J1939_U8_VALID_MAX ? data[7] * J1939_LATENCY_LSB_MS : NAN;
    *a = r;
    return 0;
}

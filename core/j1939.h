/*
 * j1939.h - SAE J1939 identifiers and the Angular Rate Information message (ARI,
 * PGN 61482 = 0xF02A), what navigation ECUs read from a yaw-rate or IMU sensor.
 * Encode and decode go field by field with explicit byte order (J1939: little-endian);
 * no struct is ever laid over frame bytes.
 *
 * 29-bit identifier (J1939-21):
 *
 *   bits 28..26  priority (0 highest .. 7)
 *   bit  25      EDP (extended data page), bit 24 DP (data page)
 *   bits 23..16  PF, PDU format
 *   bits 15..8   PS, PDU specific: PF >= 240 (PDU2, broadcast): group extension, part
 *                of the PGN; PF < 240 (PDU1, peer to peer): destination address, not
 *                part of the PGN (the PGN's low byte is 0)
 *   bits 7..0    SA, source address
 *
 *   id = priority << 26 | PGN << 8 | SA, the PDU1 destination in the PGN's low byte.
 *   ARI, priority 3 (its default), SA 0x80: 0x0CF02A80.
 *
 * ARI payload, PDU2 broadcast, DLC 8, every 10 ms. J1939 numbers bytes from 1
 * (byte 1 = data[0]) and bits from 1 (bit 1 = the least significant):
 *
 *   byte  content
 *   1-2   pitch rate, SPN 4983, uint16 LE: 1/128 deg/s per bit, offset -250 deg/s
 *   3-4   roll rate,  SPN 4984, same scaling
 *   5-6   yaw rate,   SPN 4985, same scaling, positive clockwise seen from above
 *   7     bits 1-2 pitch FOM (SPN 4986), bits 3-4 roll FOM (4987), bits 5-6 yaw FOM
 *         (4988): 0 ok, 1 degraded, 2 error, 3 not available; bits 7-8 not defined by
 *         the PGN: sent as 11b (J1939 fills undefined bits with 1s), ignored on receipt
 *   8     measurement latency, SPN 4989: 0.5 ms per bit, 0..250 = 0..125 ms
 *
 * Axes: Z-down vehicle frame (+X forward, +Y right, +Z down): pitch about Y, roll about
 * X, yaw about Z. raw = round((rate + 250) * 128): 0 deg/s = 0x7D00, -250 = 0x0000.
 *
 * Range conventions of the 2-byte rates (J1939-71 "parameter ranges", 2-byte
 * parameters): 0x0000-0xFAFF valid signal (-250 .. +251.9921875 deg/s; the data range
 * often quoted as "-250 .. 250.992" is 0x0000-0xFA7F, not the top of the valid range);
 * 0xFB00-0xFBFF parameter-specific indicator, 0xFC00-0xFDFF reserved, 0xFE00-0xFEFF
 * error indicator, 0xFF00-0xFFFF not available. 1-byte latency: 0x00-0xFA valid,
 * 0xFB-0xFD indicator/reserved, 0xFE error, 0xFF not available.
 *
 *   encode: an absent rate -> 0xFFFF and FOM 3; a rate beyond +-250 deg/s is clamped to
 *           +-250 (0x0000 / 0xFA00) and its FOM is 2 (error), as sensors report an
 *           over-range; otherwise the caller's FOM. Latency: clamped to 0..125 ms,
 *           NaN -> 0xFF (not available). Bits 7-8 of byte 7 -> 11b.
 *   decode: 0x0000-0xFAFF -> has, the rate, the FOM as sent; 0xFB00-0xFEFF (indicator,
 *           reserved, error: no valid reading) -> !has, NaN, FOM 2; 0xFF00-0xFFFF (not
 *           available) -> !has, NaN, FOM 3. Latency 0x00-0xFA -> 0.5 ms per bit,
 *           0xFB-0xFF -> NaN.
 *
 * Example: yaw 12.5 deg/s, pitch and roll absent, yaw FOM 0, latency 5 ms:
 *   0CF02A80#FFFFFFFF4083CF0A  (yaw raw 32000 + 12.5 * 128 = 33600 = 0x8340; byte 7
 *   0xCF = bits 7-8 11b, yaw FOM 00b, roll FOM 11b, pitch FOM 11b; latency 10 = 0x0A)
 */
#ifndef GB_J1939_H
#define GB_J1939_H

#include <stdbool.h>
#include <stdint.h>

#define J1939_DLC         8
#define J1939_ID_MAX      0x1FFFFFFFu /* 29 bits */
#define J1939_PGN_MAX     0x3FFFFu    /* 18 bits: EDP, DP, PF, PS */
#define J1939_PDU2_MIN_PF 240u        /* PF >= 240: PDU2, PS is the group extension */
#define J1939_DA_GLOBAL   0xFFu       /* destination of a broadcast (PDU2) */

#define J1939_PGN_ARI       61482u /* 0xF02A, Angular Rate Information */
#define J1939_ARI_PRIORITY  3u     /* default priority */
#define J1939_ARI_PERIOD_MS 10u    /* transmission repetition rate */

/* Rate scaling: deg/s per bit, offset, raw of 0 deg/s, and the encoder's clamp. */
#define J1939_RATE_LSB_DPS    (1.0 / 128.0)
#define J1939_RATE_OFFSET_DPS (-250.0)
#define J1939_RATE_ZERO_RAW   32000u /* 0x7D00 */
#define J1939_RATE_CLAMP_DPS  250.0

/* 2-byte parameter ranges (J1939-71). */
#define J1939_U16_VALID_MAX 0xFAFFu
#define J1939_U16_ERROR_MIN 0xFE00u /* 0xFE00-0xFEFF error indicator */
#define J1939_U16_NA_MIN    0xFF00u /* 0xFF00-0xFFFF not available */
#define J1939_U16_NA        0xFFFFu

/* Latency: ms per bit, largest valid raw value, not available. */
#define J1939_LATENCY_LSB_MS 0.5
#define J1939_U8_VALID_MAX   0xFAu
#define J1939_U8_NA          0xFFu

/* Figure of merit (2 bits). */
#define J1939_FOM_OK       0u
#define J1939_FOM_DEGRADED 1u
#define J1939_FOM_ERROR    2u
#define J1939_FOM_NA       3u

/* Axis indices of struct j1939_ari. */
#define J1939_PITCH 0
#define J1939_ROLL  1
#define J1939_YAW   2

/** The fields of a 29-bit J1939 identifier. */
struct j1939_idf {
    unsigned priority; /* 0..7 */
    unsigned pgn;      /* 18 bits; PDU1: low byte 0 */
    unsigned da;       /* PDU1: the PS byte; PDU2: J1939_DA_GLOBAL */
    unsigned sa;       /* source address */
};

/** One ARI message, in engineering units. */
struct j1939_ari {
    bool has[3];        /* pitch, roll, yaw: a reading is present */
    double rate_dps[3]; /* pitch, roll, yaw; deg/s (decode: NaN when !has) */
    uint8_t fom[3];     /* figure of merit, J1939_FOM_* */
    double latency_ms;  /* measurement latency; NaN = not available */
};

/**
 * j1939_id() - the 29-bit identifier priority << 26 | PGN << 8 | SA.
 * For a PDU1 PGN (PF < 240) pass the destination address in the PGN's low byte
 * (pgn | da). Out-of-range arguments are masked to their field (priority 3 bits,
 * PGN 18 bits, SA 8 bits).
 */
uint32_t j1939_id(unsigned priority, unsigned pgn, unsigned sa);

/**
 * j1939_id_parse() - split a 29-bit identifier. PDU2 (PF >= 240): pgn includes PS and
 * da = J1939_DA_GLOBAL; PDU1: pgn has PS cleared and da = PS.
 * Return: 0, or -EINVAL for an id above 29 bits or a NULL pointer.
 */
int j1939_id_parse(uint32_t id, struct j1939_idf *f);

/** j1939_pgn_is_pdu2() - whether PF (bits 15..8 of the PGN) is 240 or more. */
bool j1939_pgn_is_pdu2(unsigned pgn);

/**
 * j1939_ari_encode() - write the 8 ARI payload bytes (see the table above).
 * Return: 0, or -EINVAL for a NULL pointer, a FOM above 3 for a present rate, or a
 * present rate that is NaN. Beyond +-250 deg/s (inf included) the rate is clamped and
 * its FOM sent as 2.
 */
int j1939_ari_encode(const struct j1939_ari *a, uint8_t out[J1939_DLC]);

/**
 * j1939_ari_decode() - parse an ARI payload (range conventions above).
 * Return: 0; -EMSGSIZE when len != 8 (before any byte is read); -EINVAL for a NULL
 * pointer. @a is written only when 0 is returned.
 */
int j1939_ari_decode(const uint8_t *data, unsigned len, struct j1939_ari *a);

/**
 * j1939_rate_raw() - the 2-byte raw value of a rate: round((rate + 250) * 128), clamped
 * to 0x0000..0xFA00 (+-250 deg/s); NaN -> J1939_U16_NA.
 */
uint16_t j1939_rate_raw(double rate_dps);

/** j1939_rate_dps() - rate of a valid raw value: raw / 128 - 250 deg/s (no range check). */
double j1939_rate_dps(uint16_t raw);

/**
 * j1939_rate_counts() - raw - 32000: signed counts of 1/128 deg/s about zero
 * (-32000 .. 32255 for the valid 0x0000..0xFAFF; meaningful only for valid raw values,
 * saturated at INT16_MAX above 0xFD7F, where raw - 32000 no longer fits).
 */
int16_t j1939_rate_counts(uint16_t raw);

#endif

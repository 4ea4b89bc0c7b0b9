/*
 * frame.h - the CAN wire format of gyrobench: the ADIS16250 raw-register mirror frame
 * and the end-of-run frame. Shared by the simulator and the analyzer; the only place
 * that knows the byte layout. Encode and decode go field by field with explicit byte
 * order (little-endian); no struct is ever laid over frame bytes.
 *
 * CAN ids: 11-bit (standard, <= 0x7FF) or 29-bit (extended, <= 0x1FFFFFFF; a gyro's
 * id_format = extended). Every function here takes the id with FRAME_ID_EXT (the same
 * bit as SocketCAN's CAN_EFF_FLAG) set for a 29-bit id. The CRC covers the id as 2 bytes
 * LE for an 11-bit id and as 4 bytes LE (the 29-bit value, bits 31..29 zero) for a
 * 29-bit id, so a frame cannot be taken for one of the other id format.
 *
 * Raw-register mirror frame, classic CAN, 11- or 29-bit id (default 0x250 + gyro index), DLC 8:
 *
 *   byte  content
 *   0-1   GYRO_OUT word verbatim, LE: bit 15 ND (new data), bit 14 EA (error/alarm),
 *         bits 13..0 rate, 14-bit two's complement, LSB by range (0.07326 deg/s at +-320)
 *   2-3   TEMP_OUT word verbatim, LE: bit 15 ND, bit 14 EA, bits 11..0 temperature,
 *         12-bit two's complement, 0.1453 degC/LSB, 0 = +25 degC (bits 13..12 zero)
 *   4     bits 0-2 range code (SENS_AVG[10:8]: 1 = +-80, 2 = +-160, 4 = +-320 deg/s),
 *         bits 3-5 filter M (SENS_AVG[2:0], 2^M taps), bits 6-7 reserved (0)
 *   5     STATUS bits 0-5 (0 supply < 4.75 V, 1 supply > 5.25 V, 2 flash update fail,
 *         3 SPI fail, 4 over-range, 5 self-test fail), bit 6 alarm 1, bit 7 alarm 2
 *   6     sequence counter: +1 per internal sample, wraps 255 -> 0
 *   7     CRC-8/SAE-J1850 over the CAN id (2 or 4 bytes LE, above), then bytes 0-6
 *
 * Example: +-320, -12.5 deg/s -> -171 LSB, 30 degC, M = 2, no errors, SEQ 7:
 *   250#55BF2280140007C3
 * The same with id_format = extended, can_id = 0x1F000250 (CRC over 50 02 00 1F first):
 *   1F000250#55BF228014000793
 *
 * Housekeeping frame, classic CAN, DLC 8, the gyro's id format, id housekeeping_id
 * (default can_id + 0x10), sent with one read in P (scene.h) right after that read's
 * raw-mirror frame: the ADIS16250's slow output registers, words verbatim as the device
 * holds them (bit 15 ND, bit 14 EA as in GYRO_OUT):
 *
 *   byte  content
 *   0-1   SUPPLY_OUT word LE: bits 11..0 supply voltage, 12-bit unsigned, 1.8315 mV/LSB
 *         (bits 13..12 zero)
 *   2-3   AUX_ADC word LE: bits 11..0 auxiliary ADC input, 12-bit unsigned, 0.6105 mV/LSB
 *         (bits 13..12 zero)
 *   4-5   ANGL_OUT word LE: bits 13..0 integrated angle, 14-bit unsigned, 0.03663 deg/LSB,
 *         wrapping 16383 -> 0 (600.1 deg a turn of the counter)
 *   6     sequence counter of the internal sample the words belong to (= byte 6 of the
 *         raw-mirror frame sent just before it)
 *   7     CRC-8/SAE-J1850 over the CAN id (2 or 4 bytes LE, above), then bytes 0-6
 *
 * Example: 5.0 V (2730 LSB), AUX 0 V, ANGL_OUT 100 LSB (3.663 deg), SEQ 7, id 0x260:
 *   260#AA8A0080648007FF
 *
 * CAN FD batch frame (format = fd-batch, batch = N): N consecutive internal samples of
 * one gyro in one CAN FD frame (sent with BRS), on the gyro's can_id (11- or 29-bit), one
 * frame per N reads (the last one of a run may carry fewer, k <= N):
 *
 *   byte        content
 *   0           sequence counter of the first sample (+1 per sample after it, mod 256)
 *   1           k, the samples in this frame (1..N)
 *   2           bits 0-2 range code, bits 3-5 filter M, bits 6-7 reserved (0)
 *   3           STATUS bits OR-ed over the k samples (byte 5 of the raw frame)
 *   4..3+2k     k GYRO_OUT words verbatim, LE, oldest first (ND, EA per sample)
 *   4+2k..5+2k  TEMP_OUT word of the last sample, LE
 *   6+2k..      over-range mask, ceil(k/8) bytes: bit j of byte j/8 = sample j over range
 *   then        zero padding up to the last byte of the frame
 *   last        CRC-8/SAE-J1850 over the CAN id (2 or 4 bytes LE), then every byte
 *               before it (padding included)
 * The frame length is the smallest valid CAN FD length (8, 12, 16, 20, 24, 32, 48, 64)
 * that holds 7 + 2k + ceil(k/8) bytes: k <= 26 (k = 26: 63 bytes in a 64-byte frame). A
 * sample's STATUS is the batch's without over-range, plus over-range from the mask.
 * Example k = 8: 7 + 16 + 1 = 24 bytes exactly (the DBC's GYRO_X_FD8, 0x280).
 *
 * End-of-run frame, classic CAN, 11-bit id (default 0x24F), DLC 8, sent by gyro-sim
 * after the last sample so that the analyzer stops by itself:
 *
 *   byte  content
 *   0     0x45 ('E'), frame type "end of run"
 *   1     number of gyros in the run
 *   2-5   samples sent per gyro, uint32 LE
 *   6     flags: bit 0 = 1 the run was stopped before the scene's end (gyro-sim stopped by
 *         SIGINT/SIGTERM: fewer samples sent than the scene holds), 0 complete; bits 1-7
 *         reserved (0). Logs written before the flag existed have 0 here (read as
 *         complete; the analyzer also compares the count with the scene's).
 *   7     CRC-8/SAE-J1850 over the CAN id as 2 bytes LE, then bytes 0-6
 */
#ifndef GB_FRAME_H
#define GB_FRAME_H

#include <stdbool.h>
#include <stdint.h>

#define FRAME_DLC             8
#define FRAME_DEFAULT_BASE_ID 0x250u
#define FRAME_DEFAULT_END_ID  0x24Fu
#define FRAME_END_TYPE        0x45u
#define FRAME_ID_EXT          0x80000000u /* 29-bit id flag (= CAN_EFF_FLAG) */
#define FRAME_SFF_MAX         0x7FFu
#define FRAME_EFF_MAX         0x1FFFFFFFu

/* Output-word flag bits (GYRO_OUT, TEMP_OUT). */
#define FRAME_WORD_ND 0x8000u
#define FRAME_WORD_EA 0x4000u

/* STATUS bits as carried in byte 5. */
#define FRAME_ST_SUPPLY_LOW  0x01u
#define FRAME_ST_SUPPLY_HIGH 0x02u
#define FRAME_ST_FLASH_FAIL  0x04u
#define FRAME_ST_SPI_FAIL    0x08u
#define FRAME_ST_OVER_RANGE  0x10u
#define FRAME_ST_SELF_TEST   0x20u
#define FRAME_ST_ALARM1      0x40u
#define FRAME_ST_ALARM2      0x80u

/* Range codes (SENS_AVG[10:8]). */
#define FRAME_RANGE_80  1u
#define FRAME_RANGE_160 2u
#define FRAME_RANGE_320 4u

/** One raw-mirror frame's fields, as on the wire (words verbatim). */
struct frame_raw {
    uint16_t gyro_out;  /* GYRO_OUT word: ND, EA, 14-bit data */
    uint16_t temp_out;  /* TEMP_OUT word: ND, EA, 12-bit data */
    uint8_t range_code; /* 1, 2 or 4 */
    uint8_t filter_m;   /* 0..7 */
    uint8_t status;     /* FRAME_ST_* */
    uint8_t seq;        /* sequence counter */
};

/** One housekeeping frame's fields, words verbatim (ND, EA and data). */
struct frame_hk {
    uint16_t supply_out; /* SUPPLY_OUT word: ND, EA, 12-bit data */
    uint16_t aux_adc;    /* AUX_ADC word: ND, EA, 12-bit data */
    uint16_t angl_out;   /* ANGL_OUT word: ND, EA, 14-bit data */
    uint8_t seq;         /* the internal sample's sequence counter */
};

#define FRAME_BATCH_MAX 26 /* samples in one CAN FD batch frame */
#define FRAME_FD_MAX    64 /* CAN FD payload bytes */

/** A CAN FD batch frame's fields. */
struct frame_batch {
    uint8_t seq;        /* the first sample's counter */
    uint8_t count;      /* k, 1..FRAME_BATCH_MAX */
    uint8_t range_code; /* 1, 2 or 4 */
    uint8_t filter_m;   /* 0..7 */
    uint8_t status;     /* STATUS OR-ed over the samples */
    uint16_t gyro_out[FRAME_BATCH_MAX];
    uint16_t temp_out;  /* the last sample's */
    uint32_t over_mask; /* bit j: sample j over range */
};

/** The end-of-run frame's fields. */
struct frame_end {
    uint8_t ngyros;
    uint32_t samples; /* per gyro */
    bool stopped;     /* byte 6 bit 0: the run was cut short (FRAME_END_STOPPED) */
};

#define FRAME_END_STOPPED 0x01u /* byte 6 of the end-of-run frame: the run was stopped */

/**
 * frame_raw_encode() - write the 8 payload bytes of a raw-mirror frame, CRC included.
 * @can_id: the frame's CAN id (11-bit <= 0x7FF, or FRAME_ID_EXT | 29-bit id); it enters
 * the CRC.
 * Return: 0, or -EINVAL for an id out of its range, a range code not 1/2/4, filter_m > 7,
 * TEMP_OUT bits 13..12 set, or a NULL pointer.
 */
int frame_raw_encode(uint32_t can_id, const struct frame_raw *f, uint8_t out[FRAME_DLC]);

/**
 * frame_raw_decode() - parse a raw-mirror payload.
 * @len: the frame's data length; must be FRAME_DLC.
 * Return: 0; -EMSGSIZE when len != 8; -EBADMSG when the CRC does not match, or @can_id
 * is out of range (no such frame can have been encoded); -EPROTO when the CRC matches but
 * a field is invalid (range code not 1/2/4, byte 4 bits 6-7 or TEMP_OUT bits 13..12
 * set); -EINVAL for a NULL pointer. @f is written only when 0 is returned.
 */
int frame_raw_decode(uint32_t can_id, const uint8_t *data, unsigned len, struct frame_raw *f);

/**
 * frame_end_encode() - write an end-of-run payload.
 * Return: 0, or -EINVAL for an id out of range (as frame_raw_encode()) or a NULL pointer.
 */
int frame_end_encode(uint32_t can_id, const struct frame_end *e, uint8_t out[FRAME_DLC]);

/**
 * frame_end_decode() - parse an end-of-run payload.
 * Return: 0; -EMSGSIZE (len != 8); -EBADMSG (CRC, or id out of range); -EPROTO (byte 0 is not
 * FRAME_END_TYPE, or a reserved bit 1-7 of byte 6 is set); -EINVAL (NULL pointer). @e is written
 * only when 0 is returned.
 */
int frame_end_decode(uint32_t can_id, const uint8_t *data, unsigned len, struct frame_end *e);

/** frame_id_valid() - true for an 11-bit id, or FRAME_ID_EXT | a 29-bit id. */
bool frame_id_valid(uint32_t can_id);

/**
 * frame_hk_encode() - write a housekeeping payload, CRC included.
 * Return: 0, or -EINVAL for an id out of range, SUPPLY_OUT or AUX_ADC bits 13..12 set,
 * or a NULL pointer.
 */
int frame_hk_encode(uint32_t can_id, const struct frame_hk *h, uint8_t out[FRAME_DLC]);

/**
 * frame_hk_decode() - parse a housekeeping payload.
 * Return: 0; -EMSGSIZE (len != 8); -EBADMSG (CRC, or id out of range); -EPROTO (SUPPLY_OUT
 * or AUX_ADC bits 13..12 set); -EINVAL (NULL pointer). @h is written only when 0 is
 * returned.
 */
int frame_hk_decode(uint32_t can_id, const uint8_t *data, unsigned len, struct frame_hk *h);

/**
 * frame_batch_len() - the CAN FD length of a batch frame of @count samples (above); 0 for
 * @count 0 or above FRAME_BATCH_MAX.
 */
unsigned frame_batch_len(unsigned count);

/**
 * frame_batch_encode() - write a batch payload of frame_batch_len(b->count) bytes into
 * @out (FRAME_FD_MAX long), CRC included. Return: the length, or -EINVAL (id out of range,
 * count 0 or > FRAME_BATCH_MAX, range code not 1/2/4, filter_m > 7, TEMP_OUT bits 13..12
 * set, mask bits beyond count, NULL pointer).
 */
int frame_batch_encode(uint32_t can_id, const struct frame_batch *b, uint8_t *out);

/**
 * frame_batch_decode() - parse a batch payload.
 * Return: 0; -EMSGSIZE (@len is not frame_batch_len() of byte 1, or byte 1 is 0 or above
 * FRAME_BATCH_MAX); -EBADMSG (CRC, or id out of range); -EPROTO (range code, reserved
 * bits, TEMP_OUT bits 13..12, mask bits beyond k, padding not zero); -EINVAL (NULL).
 */
int frame_batch_decode(uint32_t can_id, const uint8_t *data, unsigned len, struct frame_batch *b);

/** frame_u12_word() - a SUPPLY_OUT or AUX_ADC word from counts (0..4095, clamped) and flags. */
uint16_t frame_u12_word(int counts, bool nd, bool ea);

/** frame_angle_word() - an ANGL_OUT word: @counts modulo 2^14 (wrapping), and flags. */
uint16_t frame_angle_word(int64_t counts, bool nd, bool ea);

/** frame_gyro_counts() - the 14-bit two's-complement rate of a GYRO_OUT word, in LSB. */
int16_t frame_gyro_counts(uint16_t word);

/** frame_temp_counts() - the 12-bit two's-complement value of a TEMP_OUT word, in LSB. */
int16_t frame_temp_counts(uint16_t word);

/**
 * frame_gyro_word() - a GYRO_OUT word from counts (-8192..8191; others are clamped) and flags.
 */
uint16_t frame_gyro_word(int counts, bool nd, bool ea);

/** frame_temp_word() - a TEMP_OUT word from counts (-2048..2047, clamped) and flags. */
uint16_t frame_temp_word(int counts, bool nd, bool ea);

/**
 * frame_reject_why() - a decode function's negative return in words, for a frame that
 * does not carry the format: "crc" (-EBADMSG: CRC, or an id out of range), "length"
 * (-EMSGSIZE), "fields" (-EPROTO: range code, reserved bits), "unknown" otherwise.
 */
const char *frame_reject_why(int rc);

/** frame_range_dps() - full-scale range in deg/s for a range code (80/160/320); 0 if invalid. */
double frame_range_dps(unsigned range_code);

/**
 * frame_range_lsb() - GYRO_OUT LSB in deg/s for a range code (0.01832/0.03663/0.07326);
 * 0 if invalid.
 */
double frame_range_lsb(unsigned range_code);

/* Housekeeping registers: SUPPLY_OUT and AUX_ADC LSB (V), ANGL_OUT LSB (deg). */
#define FRAME_SUPPLY_LSB_V     1.8315e-3
#define FRAME_AUX_LSB_V        0.6105e-3
#define FRAME_ANGLE_LSB_DEG    0.03663
#define FRAME_ANGLE_WRAP       16384u /* ANGL_OUT is 14-bit unsigned: modulo 2^14 */
#define FRAME_SUPPLY_NOMINAL_V 5.0
#define FRAME_SUPPLY_LOW_V     4.75 /* STATUS bit 0 below */
#define FRAME_SUPPLY_HIGH_V    5.25 /* STATUS bit 1 above */

/* TEMP_OUT scale: degC per LSB and the temperature at 0 LSB. */
#define FRAME_TEMP_LSB_C  0.1453
#define FRAME_TEMP_ZERO_C 25.0

#endif

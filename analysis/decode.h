/*
 * decode.h - the analyzer's own decode of one frame of a scene, as named signals: the
 * names and raw values of core/gyrobench.dbc, so that a DBC decoder's output can be
 * compared with it signal by signal (tests/integration/test_dbc.sh). Written by
 * gyro-analyze --decode-out FILE for a --log.
 *
 * One line per frame of the scene (other frames are not written):
 *
 *   ID KIND NAME=RAW ... [NAME.phys=VALUE ...]
 *
 * ID the CAN id in hex (3 digits, or 8 for a 29-bit id, as candump -L), KIND one of raw,
 * hk, end, ari, fd-batch. RAW is the signal's raw value as a DBC decoder gives it (signed
 * for the two's-complement signals GYRO_RATE_*, TEMP, BATCH_RATE_*); VALUE is the
 * physical value the analyzer computes from its own constants (frame.h, j1939.h), for
 * the scaled signals, printed with %.9g. A frame whose payload does not decode is written
 * as "ID KIND invalid WHY", WHY one of crc, length, fields (frame_reject_why()).
 *
 * Signals per kind, in DBC order:
 *   raw   RANGE_CODE, GYRO_RATE_80|160|320 (the one RANGE_CODE selects), GYRO_EA, GYRO_ND,
 *         TEMP, TEMP_EA, TEMP_ND, FILTER_M, SUPPLY_LOW, SUPPLY_HIGH, FLASH_FAIL, SPI_FAIL,
 *         OVER_RANGE, SELF_TEST_FAIL, ALARM1, ALARM2, SEQ, CRC
 *   hk    SUPPLY_OUT, SUPPLY_EA, SUPPLY_ND, AUX_ADC, AUX_EA, AUX_ND, ANGL_OUT, ANGL_EA,
 *         ANGL_ND, HK_SEQ, HK_CRC
 *   end   END_TYPE, END_NGYROS, END_SAMPLES, END_CRC
 *   ari   PITCH_RATE, ROLL_RATE, YAW_RATE, PITCH_FOM, ROLL_FOM, YAW_FOM, LATENCY
 *   fd-batch  BATCH_SEQ, BATCH_COUNT, RANGE_CODE, FILTER_M, the 8 STATUS bits as for raw,
 *         per sample k = 1..count BATCH_RATE_<k>_80|160|320, BATCH_EA_<k>, BATCH_ND_<k>,
 *         then TEMP, TEMP_EA, TEMP_ND, OVER_MASK, BATCH_CRC (the DBC's GYRO_X_FD8 is the
 *         batch = 8 case)
 */
#ifndef GB_DECODE_H
#define GB_DECODE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "core/scene.h"

#define DECODE_LINE_MAX 1024 /* a comfortable size for decode_frame()'s @buf */

/**
 * decode_frame() - the line of one frame (@can_id with FRAME_ID_EXT for a 29-bit id),
 * without a newline, into @buf.
 * Return: 1 a line was written (a frame of the scene, valid or "invalid"); 0 the frame is
 * not one of the scene's (nothing written); -EINVAL for a NULL pointer; -ENOSPC when
 * @size is too small.
 */
int decode_frame(const struct scene *sc, uint32_t can_id, const uint8_t *data, unsigned len,
                 char *buf, size_t size);

/**
 * decode_log() - every frame of a candump -L log @in (named @name in messages) through
 * decode_frame(), one line each (with '\n') to @out; lines that are not frames and
 * frames of other ids are skipped (CAN FD frames are decoded: fd-batch).
 * Return: 0; -EINVAL a malformed line (@err says "NAME:LINE: why"); -EIO a write failed.
 */
int decode_log(const struct scene *sc, FILE *in, const char *name, FILE *out, char *err,
               size_t errsz);

#endif

/*
 * crc8.h - CRC-8/SAE-J1850: poly 0x1D, init 0xFF, no reflection, xorout 0xFF.
 * check("123456789") = 0x4B. Used by the wire format (frame.h) over the CAN id and payload.
 */
#ifndef GB_CRC8_H
#define GB_CRC8_H

#include <stddef.h>
#include <stdint.h>

/** crc8_j1850() - the CRC of @len bytes (init and xorout applied). */
uint8_t crc8_j1850(const uint8_t *data, size_t len);

/**
 * crc8_j1850_update() - continue a running CRC register over more bytes.
 * Start with reg = 0xFF; the final CRC is reg ^ 0xFF.
 */
uint8_t crc8_j1850_update(uint8_t reg, const uint8_t *data, size_t len);

#endif

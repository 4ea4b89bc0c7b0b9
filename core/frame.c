/*
 * frame.c - encode/decode of the gyrobench CAN frames (see frame.h for the byte tables):
 * raw mirror, housekeeping, end of run.
 *
 * Every field is moved with explicit shifts and masks, little-endian, so the code does
 * not depend on host byte order, struct padding or bit-field layout. The CRC is
 * CRC-8/SAE-J1850 (crc8.h) over the CAN id as two bytes LE (11-bit) or four (29-bit),
 * then payload bytes 0..6; it sits in byte 7.
 * References: Analog Devices ADIS16250 data sheet (GYRO_OUT, TEMP_OUT, SENS_AVG, STATUS
 * registers); SAE J1850 (CRC).
 */
#include "frame.h"

#include "crc8.h"
#include "core/adis_limits.h"

#include <errno.h>
#include <stddef.h>
#include <string.h>

#define FRAME_GYRO_DATA  0x3FFFu
#define FRAME_TEMP_DATA  0x0FFFu
#define FRAME_TEMP_RSVD  0x3000u
#define FRAME_RANGE_MASK 0x07u
#define FRAME_M_SHIFT    3
#define FRAME_M_MASK     0x07u
#define FRAME_B4_RSVD    0xC0u

bool frame_id_valid(uint32_t can_id)
{
    return (can_id & FRAME_ID_EXT) ? (can_id & ~FRAME_ID_EXT) <= FRAME_EFF_MAX
                                   : can_id <= FRAME_SFF_MAX;
}

/* CRC over the id (2 bytes LE, or 4 for a 29-bit id) and payload bytes 0..n-1. */
static uint8_t frame_crc_n(uint32_t can_id, const uint8_t *data, unsigned n)
{
    uint32_t v = can_id & ~FRAME_ID_EXT;
    uint8_t id[4] = {(uint8_t)(v & 0xFFu), (uint8_t)((v >> 8) & 0xFFu),
                     (uint8_t)((v >> 16) & 0xFFu), (uint8_t)(v >> 24)};
    uint8_t reg = crc8_j1850_update(0xFFu, id, (can_id & FRAME_ID_EXT) ? 4 : 2);

    reg = crc8_j1850_update(reg, data, n);
    return (uint8_t)(reg ^ 0xFFu);
}

/* The classic frames' CRC: bytes 0..6. */
static uint8_t frame_crc(uint32_t can_id, const uint8_t *data)
{
    return frame_crc_n(can_id, data, FRAME_DLC - 1);
}

static void put_le16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

static uint16_t get_le16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (p[1] << 8));
}

static bool range_code_valid(unsigned code)
{
    return code == FRAME_RANGE_80 || code == FRAME_RANGE_160 || code == FRAME_RANGE_320;
}

/* Common checks of a received payload: length, then CRC. */
static int frame_check(uint32_t can_id, const uint8_t *data, unsigned len)
{
    if (!data)
        return -EINVAL;
    if (len != FRAME_DLC)
        return -EMSGSIZE;
    if (!frame_id_valid(can_id) || frame_crc(can_id, data) != data[FRAME_DLC - 1])
        return -EBADMSG;
    return 0;
}

int frame_raw_encode(uint32_t can_id, const struct frame_raw *f, uint8_t out[FRAME_DLC])
{
    if (!f || !out || !frame_id_valid(can_id))
        return -EINVAL;
    if (!range_code_valid(f->range_code) || f->filter_m > FRAME_M_MASK)
        return -EINVAL;
    if (f->temp_out & FRAME_TEMP_RSVD)
        return -EINVAL;

    put_le16(&out[0], f->gyro_out);
    put_le16(&out[2], f->temp_out);
    out[4] = (uint8_t)(f->range_code | (f->filter_m << FRAME_M_SHIFT));
    out[5] = f->status;
    out[6] = f->seq;
    out[7] = frame_crc(can_id, out);
    return 0;
}

int frame_raw_decode(uint32_t can_id, const uint8_t *data, unsigned len, struct frame_raw *f)
{
    int rc = frame_check(can_id, data, len);
    uint16_t temp;

    if (rc)
        return rc;
    if (!f)
        return -EINVAL;
    temp = get_le16(&data[2]);
    if (!range_code_valid(data[4] & FRAME_RANGE_MASK) || (data[4] & FRAME_B4_RSVD) ||
        (temp & FRAME_TEMP_RSVD))
        return -EPROTO;

    f->gyro_out = get_le16(&data[0]);
    f->temp_out = temp;
    f->range_code = (uint8_t)(data[4] & FRAME_RANGE_MASK);
    f->filter_m = (uint8_t)((data[4] >> FRAME_M_SHIFT) & FRAME_M_MASK);
    f->status = data[5];
    f->seq = data[6];
    return 0;
}

int frame_end_encode(uint32_t can_id, const struct frame_end *e, uint8_t out[FRAME_DLC])
{
    if (!e || !out || !frame_id_valid(can_id))
        return -EINVAL;

    out[0] = (uint8_t)FRAME_END_TYPE;
    out[1] = e->ngyros;
    for (unsigned i = 0; i < 4; i++)
        out[2 + i] = (uint8_t)((e->samples >> (8 * i)) & 0xFFu);
    out[6] = e->stopped ? (uint8_t)FRAME_END_STOPPED : 0;
    out[7] = frame_crc(can_id, out);
    return 0;
}

int frame_end_decode(uint32_t can_id, const uint8_t *data, unsigned len, struct frame_end *e)
{
    int rc = frame_check(can_id, data, len);
    uint32_t samples = 0;

    if (rc)
        return rc;
    if (!e)
        return -EINVAL;
    if (data[0] != FRAME_END_TYPE || (data[6] & ~FRAME_END_STOPPED) != 0)
        return -EPROTO;

    for (unsigned i = 0; i < 4; i++)
        samples |= (uint32_t)data[2 + i] << (8 * i);
    e->ngyros = data[1];
    e->samples = samples;
    e->stopped = (data[6] & FRAME_END_STOPPED) != 0;
    return 0;
}

int frame_hk_encode(uint32_t can_id, const struct frame_hk *h, uint8_t out[FRAME_DLC])
{
    if (!h || !out || !frame_id_valid(can_id))
        return -EINVAL;
    if ((h->supply_out & FRAME_TEMP_RSVD) || (h->aux_adc & FRAME_TEMP_RSVD))
        return -EINVAL;

    put_le16(&out[0], h->supply_out);
    put_le16(&out[2], h->aux_adc);
    put_le16(&out[4], h->angl_out);
    out[6] = h->seq;
    out[7] = frame_crc(can_id, out);
    return 0;
}

int frame_hk_decode(uint32_t can_id, const uint8_t *data, unsigned len, struct frame_hk *h)
{
    int rc = frame_check(can_id, data, len);
    uint16_t supply, aux;

    if (rc)
        return rc;
    if (!h)
        return -EINVAL;
    supply = get_le16(&data[0]);
    aux = get_le16(&data[2]);
    if ((supply & FRAME_TEMP_RSVD) || (aux & FRAME_TEMP_RSVD))
        return -EPROTO;
    h->supply_out = supply;
    h->aux_adc = aux;
    h->angl_out = get_le16(&data[4]);
    h->seq = data[6];
    return 0;
}

unsigned frame_batch_len(unsigned count)
{
    static const unsigned fd_len[] = {8, 12, 16, 20, 24, 32, 48, 64};
    unsigned need = 7 + 2 * count + (count + 7) / 8;

    if (count == 0 || count > FRAME_BATCH_MAX)
        return 0;
    for (size_t i = 0; i < sizeof fd_len / sizeof fd_len[0]; i++)
        if (fd_len[i] >= need)
            return fd_len[i];
    return 0;
}

int frame_batch_encode(uint32_t can_id, const struct frame_batch *b, uint8_t *out)
{
    unsigned k = b ? b->count : 0, len = frame_batch_len(k), p = 4;

    if (!b || !out || !frame_id_valid(can_id) || len == 0)
        return -EINVAL;
    if (!range_code_valid(b->range_code) || b->filter_m > FRAME_M_MASK ||
        (b->temp_out & FRAME_TEMP_RSVD) || (k < 32 && (b->over_mask >> k)))
        return -EINVAL;
    memset(out, 0, len);
    out[0] = b->seq;
    out[1] = (uint8_t)k;
    out[2] = (uint8_t)(b->range_code | (b->filter_m << FRAME_M_SHIFT));
    out[3] = b->status;
    for (unsigned j = 0; j < k; j++, p += 2)
        put_le16(&out[p], b->gyro_out[j]);
    put_le16(&out[p], b->temp_out);
    p += 2;
    for (unsigned j = 0; j < (k + 7) / 8; j++)
        out[p + j] = (uint8_t)(b->over_mask >> (8 * j));
    out[len - 1] = frame_crc_n(can_id, out, len - 1);
    return (int)len;
}

int frame_batch_decode(uint32_t can_id, const uint8_t *data, unsigned len, struct frame_batch *b)
{
    unsigned k, p, mbytes;
    uint32_t mask = 0;

    if (!data || !b)
        return -EINVAL;
    if (len < 2 || (k = data[1]) == 0 || k > FRAME_BATCH_MAX || len != frame_batch_len(k))
        return -EMSGSIZE;
    if (!frame_id_valid(can_id) || frame_crc_n(can_id, data, len - 1) != data[len - 1])
        return -EBADMSG;
    p = 4 + 2 * k;
    mbytes = (k + 7) / 8;
    for (unsigned j = 0; j < mbytes; j++)
        mask |= (uint32_t)data[p + 2 + j] << (8 * j);
    for (unsigned j = p + 2 + mbytes; j < len - 1; j++)
        if (data[j])
            return -EPROTO;
    if (!range_code_valid(data[2] & FRAME_RANGE_MASK) || (data[2] & FRAME_B4_RSVD) ||
        (get_le16(&data[p]) & FRAME_TEMP_RSVD) || (mask >> k))
        return -EPROTO;
    b->seq = data[0];
    b->count = (uint8_t)k;
    b->range_code = (uint8_t)(data[2] & FRAME_RANGE_MASK);
    b->filter_m = (uint8_t)((data[2] >> FRAME_M_SHIFT) & FRAME_M_MASK);
    b->status = data[3];
    for (unsigned j = 0; j < k; j++)
        b->gyro_out[j] = get_le16(&data[4 + 2 * j]);
    b->temp_out = get_le16(&data[p]);
    b->over_mask = mask;
    return 0;
}

int16_t frame_gyro_counts(uint16_t word)
{
    int v = (int)(word & FRAME_GYRO_DATA);

    if (v & 0x2000)
        v -= 0x4000;
    return (int16_t)v;
}

int16_t frame_temp_counts(uint16_t word)
{
    int v = (int)(word & FRAME_TEMP_DATA);

    if (v & 0x0800)
        v -= 0x1000;
    return (int16_t)v;
}

static unsigned clamp_bits(int counts, int lo, int hi, unsigned mask)
{
    if (counts < lo)
        counts = lo;
    if (counts > hi)
        counts = hi;
    return (unsigned)counts & mask;
}

static unsigned flag_bits(bool nd, bool ea)
{
    return (nd ? FRAME_WORD_ND : 0u) | (ea ? FRAME_WORD_EA : 0u);
}

uint16_t frame_gyro_word(int counts, bool nd, bool ea)
{
    unsigned data = clamp_bits(counts, ADIS_GYRO_COUNTS_MIN, ADIS_GYRO_COUNTS_MAX, FRAME_GYRO_DATA);

    return (uint16_t)(data | flag_bits(nd, ea));
}

uint16_t frame_temp_word(int counts, bool nd, bool ea)
{
    return (uint16_t)(clamp_bits(counts, ADIS_TEMP_OUT_MIN, ADIS_TEMP_OUT_MAX, FRAME_TEMP_DATA) |
                      flag_bits(nd, ea));
}

uint16_t frame_u12_word(int counts, bool nd, bool ea)
{
    return (uint16_t)(clamp_bits(counts, 0, ADIS_U12_MAX, FRAME_TEMP_DATA) | flag_bits(nd, ea));
}

uint16_t frame_angle_word(int64_t counts, bool nd, bool ea)
{
    int64_t m = counts % (int64_t)FRAME_ANGLE_WRAP;

    if (m < 0)
        m += FRAME_ANGLE_WRAP;
    return (uint16_t)((unsigned)m | flag_bits(nd, ea));
}

const char *frame_reject_why(int rc)
{
    return rc == -EBADMSG    ? "crc"
           : rc == -EMSGSIZE ? "length"
           : rc == -EPROTO   ? "fields"
                             : "unknown";
}

double frame_range_dps(unsigned range_code)
{
    switch (range_code) {
    case FRAME_RANGE_80:
        return 80.0;
    case FRAME_RANGE_160:
        return 160.0;
    case FRAME_RANGE_320:
        return 320.0;
    default:
        return 0.0;
    }
}

double frame_range_lsb(unsigned range_code)
{
    switch (range_code) {
    case FRAME_RANGE_80:
        return 0.01832;
    case FRAME_RANGE_160:
        return 0.03663;
    case FRAME_RANGE_320:
        return 0.07326;
    default:
        return 0.0;
    }
}

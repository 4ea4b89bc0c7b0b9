/*
 * busload.h - the CAN bus budget of a scene: how much of a bus its frames take in the
 * worst case, whether that fits, and what would fit instead.
 *
 * Frame lengths (ISO 11898-1; the same counting as the Linux kernel's can_frame_bits()
 * in include/linux/can/length.h). Classical CAN, n data bytes (0..8), header
 * H = 19 bits (SOF, 11-bit id, RTR, IDE, r0, DLC) or 39 bits (29-bit id: SOF, base id,
 * SRR, IDE, id extension, RTR, r1, r0, DLC):
 *
 *   bits = H + 8n + 16 (CRC 15 + delimiter) + stuffing + 9 (ACK slot and delimiter, EOF 7)
 *          + 3 (intermission)
 *
 * Stuffing is counted on SOF..CRC (H + 8n + 16 bits); the worst case, a stuff bit after
 * the first 5 equal bits and then after every 4 more, adds floor((H + 8n + 16 - 1) / 4).
 * 8 bytes, 11-bit id: 111 bits without stuffing, 135 worst case; 29-bit id: 160 worst.
 *
 * CAN FD, n data bytes rounded up to a valid FD length (0..8, 12, 16, 20, 24, 32, 48, 64)
 * and sent with BRS, counted in two phases:
 *   nominal (arbitration) bit rate: SOF, id (11, or 11 + SRR + IDE + 18), RRS, IDE (11-bit
 *     id only), FDF, res, BRS = 17 or 36 bits, plus their worst-case stuff bits, plus
 *     CRC delimiter 1, ACK 2, EOF 7, intermission 3;
 *   data bit rate: ESI, DLC 4, data 8n, the rest of the dynamic stuff bits, and the CRC
 *     field: stuff count 4 + CRC 17 (n <= 16) or 21, with its fixed stuff bits
 *     ceil((4 + CRC) / 4).
 * Worst-case dynamic stuffing is floor((header + 8n - 1) / 4) over SOF..data (header =
 * 22 or 41 bits), as in the kernel; the bits that fall in the arbitration phase are
 * floor((17 or 36 - 1) / 4), the rest go to the data phase. The bit-rate switch at the
 * BRS and CRC-delimiter sample points is taken at the bit boundary (BRS and the CRC
 * delimiter count as nominal bits). 64 bytes, 11-bit id, worst case: 34 nominal + 678
 * data bits; t = 34/f_nom + 678/f_data.
 *
 * The load limit: a scene fits when its worst-case load is at most BUSLOAD_LIMIT = 0.8 of
 * the bit rate. Why 0.8 and not 1.0: the load is a long-run average, but the frames of
 * all gyros are queued at the same instant every sample period and go out back to back
 * by arbitration; an error frame (up to 20 bits + 3 intermission) plus the retransmission
 * of a 135-bit frame costs ~158 bits, and the bus must absorb such bursts and any other
 * node's traffic (or a slow controller's inter-frame gap) without the transmit queue
 * growing from one period to the next. The 25 % of the used bits that the limit leaves
 * free (0.2 / 0.8) pay for about one error frame and retransmission in every five frames
 * sent, on top of the worst-case stuffing already counted, and 0.8 is the usual design
 * rule for CAN bus load (keep it under 70..80 %). Exactly at the limit fits.
 */
#ifndef GB_BUSLOAD_H
#define GB_BUSLOAD_H

#include <stdbool.h>
#include <stddef.h>

struct scene;

#define BUSLOAD_LIMIT       0.8 /* highest worst-case load fraction that fits */
#define BUSLOAD_MSG_MAX     256 /* a comfortable size for busload_fits()'s @msg */
#define BUSLOAD_MIN_BITRATE 10e3
#define BUSLOAD_MAX_BITRATE 1e6
#define BUSLOAD_FRAME_BYTES 8 /* the raw-mirror frame's DLC (frame.h) */

/* The standard classical-CAN bit rates busload_scene() suggests from, lowest first. */
#define BUSLOAD_STD_BITRATES                                                                       \
    {                                                                                              \
        125e3, 250e3, 500e3, 1e6                                                                   \
    }

/**
 * busload_frame_bits() - bits on the bus of one classical CAN data frame, intermission
 * included.
 * @data_bytes: 0..8
 * @extended:   29-bit id (else 11-bit)
 * @worst_case: add the worst-case stuff bits (else none)
 * Return: the bit count; 0 for @data_bytes > 8.
 */
unsigned busload_frame_bits(unsigned data_bytes, bool extended, bool worst_case);

/**
 * busload_fd_frame_bits() - bits of one CAN FD frame (with BRS) in each phase, as
 * counted above. @data_bytes 0..64, rounded up to a valid FD length. @nominal_bits and
 * @data_bits may be NULL.
 * Return: 0, or -EINVAL for @data_bytes > 64 (nothing written).
 */
int busload_fd_frame_bits(unsigned data_bytes, bool extended, bool worst_case,
                          unsigned *nominal_bits, unsigned *data_bits);

/**
 * busload_fd_frame_s() - duration of one CAN FD frame with BRS, intermission included:
 * nominal_bits / @nominal_bps + data_bits / @data_bps, in seconds.
 * Return: the time; NAN for @data_bytes > 64 or a bit rate that is not finite and > 0.
 */
double busload_fd_frame_s(unsigned data_bytes, bool extended, bool worst_case, double nominal_bps,
                          double data_bps);

/** The budget of a scene on a bus, worst case. */
struct busload_result {
    double bitrate_bps;          /* the bus analysed */
    size_t ngyros;               /* gyros of the scene */
    double rate_hz;              /* frames per second and frame source: the scene's read_rate
                                    (its sample rate unless read_rate is set: one frame per
                                    host read) */
    unsigned frame_bits;         /* worst-case bits of one raw-mirror frame (135) */
    size_t frames_per_period;    /* frames per read period: one per raw gyro, one per J1939
                                    ARI message (source address) */
    double hk_frames_per_period; /* housekeeping frames per read period: 1 / P per gyro
                                    with housekeeping (one every P reads, scene.h) */
    double fd_frames_per_period; /* CAN FD batch frames per read period: 1 / batch per
                                    fd-batch gyro */
    double period_bits;          /* their worst-case bits: 135 per raw or housekeeping frame with an
                                    11-bit id, 160 with a 29-bit id (ARI, id_format = extended); a
                                    CAN FD batch frame counts nominal_bits + data_bits x bitrate /
                                    fd_data_bitrate (its duration in nominal bits), 1 / batch of it */
    double frames_per_s;         /* (frames_per_period + hk_ and fd_frames_per_period) * rate_hz
                                    (the end-of-run frame left out) */
    double bits_per_s;           /* period_bits * rate_hz */
    double load;                 /* bits_per_s / bitrate_bps: the worst-case load fraction */
    bool fits;                   /* load <= BUSLOAD_LIMIT */
    /* What would fit: */
    double max_rate_hz;     /* highest (read) rate that fits ngyros gyros at bitrate_bps */
    int max_smpl_prd;       /* the fastest SMPL_PRD whose rate (tau0 = t_B (N_S + 1), t_B =
                               1.953 ms, or 60.54 ms with bit 7) is <= max_rate_hz, i.e. the
                               nearest from below; -1 when even 0xFF is too fast */
    double max_smpl_prd_hz; /* that SMPL_PRD's rate; 0 when max_smpl_prd is -1 */
    double min_bitrate_bps; /* lowest of BUSLOAD_STD_BITRATES that fits the scene as it is;
                               0 when none does */
};

/**
 * busload_scene() - the worst-case budget of @sc on a classical CAN bus of @bitrate bit/s:
 * every raw-format gyro sends one 8-byte raw-mirror frame (11-bit id: 135 bits worst
 * case, 29-bit with id_format = extended: 160) per host read (per sample period when the
 * scene has no read_rate) and, with housekeeping, one 8-byte housekeeping frame (same id
 * format) every P reads; every J1939 source address one 8-byte ARI (29-bit id, 160);
 * every fd-batch gyro one CAN FD frame of frame_batch_len(batch) bytes with BRS every
 * batch reads, its data phase at the scene's fd_data_bitrate (busload_fd_frame_bits()).
 * Return: 0, or -EINVAL (NULL pointer, or @bitrate not finite and > 0; @res untouched).
 */
int busload_scene(const struct scene *sc, double bitrate, struct busload_result *res);

/**
 * busload_format() - the budget in one line without a newline, e.g. "bus load 13.8 % of
 * 250 kbit/s worst case (512 frames/s)" (the load with 3 significant digits, more when
 * 3 would print a load above the limit as the limit). Return: as snprintf; -EINVAL for
 * a NULL @res.
 */
int busload_format(const struct busload_result *res, char *buf, size_t size);

/**
 * busload_fits() - the rule: true when @res->load <= BUSLOAD_LIMIT. @msg (size @msgsz,
 * may be NULL) receives one line without a newline: when it fits, busload_format()'s
 * line; when not, that line, the limit and what would fit, e.g. "bus load 81 % of
 * 500 kbit/s worst case (3000 frames/s) exceeds the 80 % limit; would fit: rate <=
 * 987.7 Hz for 3 gyros (smpl_prd = 0x00, 512 Hz), or bitrate 1000 kbit/s" (or "(no
 * smpl_prd is that slow)", "; no classical CAN bitrate up to 1000 kbit/s carries this
 * rate"). Truncated to @msgsz. A NULL @res is false (message "no bus budget").
 */
bool busload_fits(const struct busload_result *res, char *msg, size_t msgsz);

/**
 * busload_parse_bitrate() - a bit rate as users write it: plain bit/s ("500000"), with
 * vcan-setup's suffixes ("250k", "1M") or with a unit ("500 kbit/s", units.h).
 * Return: 0, or -EINVAL when it is none of these or outside BUSLOAD_MIN_BITRATE ..
 * BUSLOAD_MAX_BITRATE (10 kbit/s .. 1 Mbit/s); @bps is written only on success.
 */
int busload_parse_bitrate(const char *text, double *bps);

#endif

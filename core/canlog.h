/*
 * canlog.h - can-utils log lines ("candump -L" format), formatted and parsed.
 *
 *   (1700000000.123456) vcan0 250#55BF2280140007C3
 *
 * Writing always uses the fixed can-utils format: ten-digit seconds, six fractional
 * digits, the interface name, the compact frame syntax of can-utils lib.c:
 *   <3 hex id>#<data>           11-bit id (upper-case hex)
 *   <8 hex id>#<data>           29-bit id (always 8 digits)
 *   <id>#R / #R<len>            remote frame
 *   <id>##<flags><data>         CAN FD (flags nibble: BRS 1, ESI 2, FDF 4)
 *   2000xxxx#<data>             error frame (CAN_ERR_FLAG 0x20000000 in an 8-digit id)
 * Reading accepts what real logs contain: 6 or 9 fractional digits, a trailing " T" or
 * " R" (candump -x), lower- or upper-case hex, '.' between data bytes, "_9".."_F" raw
 * DLC suffixes on 8-byte classic frames, the FD flags nibble masked to BRS/ESI, comment
 * lines ('#'), blank lines and "DROPCOUNT" lines (reported as skipped).
 * Pure functions with caller buffers: no I/O here.
 */
#ifndef GB_CANLOG_H
#define GB_CANLOG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define CANLOG_IFNAME_MAX 16 /* IFNAMSIZ */
#define CANLOG_DATA_MAX   64
#define CANLOG_LINE_MAX   256 /* longest line canlog_format() can produce, with NUL */

/** canlog_frame.kind */
enum canlog_kind {
    CANLOG_DATA = 0, /* classic data frame */
    CANLOG_FD,       /* CAN FD data frame */
    CANLOG_REMOTE,   /* remote-transmission request */
    CANLOG_ERROR,    /* error frame (can_id holds the error class bits) */
};

/** One logged frame. */
struct canlog_frame {
    uint64_t sec;  /* timestamp, seconds */
    uint32_t nsec; /* and nanoseconds (from 6 digits: usec * 1000) */
    char iface[CANLOG_IFNAME_MAX];
    enum canlog_kind kind;
    uint32_t can_id;  /* 11- or 29-bit id, flags stripped (error frames: the error class) */
    bool extended;    /* written as 8 hex digits */
    uint8_t len;      /* data bytes (remote frames: requested length) */
    uint8_t raw_dlc;  /* 9..15 when a "_X" suffix was given on an 8-byte frame, else 0 */
    uint8_t fd_flags; /* CANFD_BRS 0x01 | CANFD_ESI 0x02, masked */
    uint8_t data[CANLOG_DATA_MAX];
};

/**
 * canlog_format() - one log line for @f, with '\n' and NUL, into @buf.
 * Fields used per kind: DATA/REMOTE write raw_dlc as "_X" when it is not 0 (it must then
 * be 9..15 with len 8); FD writes fd_flags & 0x03 as the flags nibble (FDF is not
 * written); ERROR always writes an 8-digit id with 0x20000000 set (can_id <= 0x1FFFFFFF,
 * @extended ignored). nsec is truncated to microseconds.
 * Return: the line length without the NUL, -ENOSPC if @size is too small (then @buf, if
 * @size > 0, holds ""), -EINVAL if the frame is not representable (len > 8 for classic,
 * remote or error frames, an FD length that is no DLC length, id out of range, bad raw
 * DLC, nsec >= 1e9, an interface name empty, longer than 15 or with blanks/control
 * characters, an unknown kind) or a pointer is NULL.
 */
int canlog_format(const struct canlog_frame *f, char *buf, size_t size);

/**
 * canlog_parse() - parse one line (with or without its trailing "\n" or "\r\n").
 * Strict about the frame: ids exactly 3 (<= 0x7FF) or 8 hex digits; an 8-digit id with
 * 0x20000000 set is an error frame (kind CANLOG_ERROR, can_id = id & 0x1FFFFFFF, classic
 * data only), otherwise it must be <= 0x1FFFFFFF; classic data <= 8 bytes; FD lengths
 * 0..8, 12, 16, 20, 24, 32, 48, 64; remote "R", "R0".."R8" (a length of 8 may carry "_X"
 * too, as in can-utils); each data byte may be preceded by one '.'. Leading blanks and
 * runs of blanks between the three fields are accepted; after the frame only " T",
 * " R", "\r", "\n" may follow. Never reads past the NUL; no allocation.
 * Return: 0 a frame was parsed into @f; 1 the line is not a frame and is to be skipped
 * (blank, a '#' comment, a DROPCOUNT line; leading blanks allowed); -EINVAL the line is
 * malformed (or @line/@f is NULL). @f is zeroed before parsing, whatever the result.
 * When @why is not NULL it is set to NULL, and on -EINVAL to a static string saying what
 * is wrong (e.g. "invalid hex in data", "missing timestamp '('").
 */
int canlog_parse(const char *line, struct canlog_frame *f, const char **why);

#endif

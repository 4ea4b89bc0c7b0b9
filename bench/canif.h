/*
 * canif.h - what a CAN interface says about itself, through libsocketcan (netlink):
 * its configured bit rate and its controller state. The only file that calls
 * libsocketcan; nothing here prints or exits.
 *
 * A virtual interface (vcan, vxcan) has no bit timing and no controller state: those
 * calls return -EOPNOTSUPP, and the caller falls back to the scene's or the user's bit
 * rate (gyro-sim) or reports the state as "n/a" (gyro-analyze). A real controller
 * (can0 on a USB adapter, slcan, ...) reports the bit rate that `ip link set can0 type
 * can bitrate 500000` configured.
 */
#ifndef GB_CANIF_H
#define GB_CANIF_H

#include <stdint.h>

/** The controller states of <linux/can/netlink.h>, plus "not reported". */
enum canif_state {
    CANIF_ERROR_ACTIVE = 0, /* error counters < 96 */
    CANIF_ERROR_WARNING,    /* < 128 */
    CANIF_ERROR_PASSIVE,    /* < 256 */
    CANIF_BUS_OFF,          /* >= 256: the controller has left the bus */
    CANIF_STOPPED,
    CANIF_SLEEPING,
    CANIF_STATE_NA, /* a virtual interface: no controller */
};

/**
 * The state of one interface. (Error counters are not read: libsocketcan prints to
 * stderr for every driver that does not report them.)
 */
struct canif_status {
    enum canif_state state;
};

/**
 * canif_bitrate() - the bit rate configured on @ifname, bit/s.
 * Return: 0; -ENODEV (no such interface); -EOPNOTSUPP (no bit timing: a virtual
 * interface, or a controller whose bit rate was never set); -EINVAL (NULL or a name
 * longer than IFNAMSIZ - 1).
 */
int canif_bitrate(const char *ifname, uint32_t *bps);

/**
 * canif_status() - the controller state of @ifname.
 * Return: 0 (st->state CANIF_STATE_NA for a virtual interface); -ENODEV; -EINVAL.
 */
int canif_status(const char *ifname, struct canif_status *st);

/** canif_state_name() - "error-active", ..., "bus-off", "n/a"; "unknown" out of range. */
const char *canif_state_name(enum canif_state s);

#endif

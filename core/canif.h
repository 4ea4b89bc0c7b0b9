/*
 * canif.h - what a CAN interface says about itself, through libsocketcan (netlink):
 * its configured bit rate and its controller state. The only file that calls
 * libsocketcan; nothing here prints or exits.
 *
 * libsocketcan prints its own failures on stderr; canif silences them (file descriptor 2
 * points at /dev/null during each call, so this is not thread-safe) and returns errno
 * values instead.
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

/** State and error counters of one interface. */
struct canif_status {
    enum canif_state state;
    int has_berr;          /* the driver reports its error counters */
    unsigned txerr, rxerr; /* transmit / receive error counters (0 without has_berr) */
};

/**
 * canif_bitrate() - the bit rate configured on @ifname, bit/s.
 * Return: 0; -ENODEV (no such interface); -EOPNOTSUPP (no bit timing: a virtual
 * interface, or a controller whose bit rate was never set); -EINVAL (NULL or a name
 * longer than IFNAMSIZ - 1).
 */
int canif_bitrate(const char *ifname, uint32_t *bps);

/**
 * canif_status() - the controller state of @ifname and its error counters (canif_berr).
 * Return: 0 (st->state CANIF_STATE_NA for a virtual interface); -ENODEV; -EINVAL.
 */
int canif_status(const char *ifname, struct canif_status *st);

/**
 * canif_configure() - set up a real controller and bring it up: stop it, set @bps
 * (0: keep the configured bit rate) and @restart_ms (the kernel's automatic restart
 * after bus-off; < 0: keep), start it again (also after a refused setting).
 * @step: the step that failed ("stop", "bit rate", "restart-ms", "start"), "" on
 * success; may be NULL.
 * Return: 0; -EOPNOTSUPP (a virtual interface: nothing to configure, nothing changed);
 * -ENODEV; -EPERM (no CAP_NET_ADMIN, nothing changed); -EINVAL (the driver refused the
 * bit rate or restart-ms: not supported); -EIO (stop or start failed).
 */
int canif_configure(const char *ifname, uint32_t bps, int restart_ms, const char **step);

/**
 * canif_restart() - restart a controller that is bus-off (manual restart, restart-ms 0).
 * Return: 0; -EOPNOTSUPP (virtual); -ENODEV; -EPERM; -EBUSY (not bus-off: the kernel
 * restarts only a bus-off controller).
 */
int canif_restart(const char *ifname);

/**
 * canif_berr() - the controller's transmit and receive error counters.
 * Return: 0; -EOPNOTSUPP (virtual, or the driver does not report them); -ENODEV; -EINVAL.
 */
int canif_berr(const char *ifname, unsigned *txerr, unsigned *rxerr);

/** canif_state_name() - "error-active", ..., "bus-off", "n/a"; "unknown" out of range. */
const char *canif_state_name(enum canif_state s);

#endif

/*
 * canif.c - interface bit rate and controller state through libsocketcan (canif.h).
 */
#include "canif.h"

#include <errno.h>
#include <net/if.h>
#include <string.h>

#include <libsocketcan.h>

/* The name is usable and the interface exists. */
static int check_name(const char *ifname)
{
    if (!ifname || !*ifname || strlen(ifname) >= IFNAMSIZ)
        return -EINVAL;
    return if_nametoindex(ifname) ? 0 : -ENODEV;
}

int canif_bitrate(const char *ifname, uint32_t *bps)
{
    struct can_bittiming bt;
    int err = check_name(ifname);

    if (err || !bps)
        return err ? err : -EINVAL;
    memset(&bt, 0, sizeof bt);
    if (can_get_bittiming(ifname, &bt) != 0 || bt.bitrate == 0)
        return -EOPNOTSUPP;
    *bps = bt.bitrate;
    return 0;
}

int canif_status(const char *ifname, struct canif_status *st)
{
    int state, err = check_name(ifname);

    if (err || !st)
        return err ? err : -EINVAL;
    memset(st, 0, sizeof *st);
    if (can_get_state(ifname, &state) != 0 || state < 0 || state >= (int)CANIF_STATE_NA) {
        st->state = CANIF_STATE_NA;
        return 0;
    }
    st->state = (enum canif_state)state;
    return 0;
}

const char *canif_state_name(enum canif_state s)
{
    static const char *const names[] = {
        "error-active", "error-warning", "error-passive", "bus-off", "stopped", "sleeping", "n/a"};
    return (unsigned)s < sizeof names / sizeof names[0] ? names[s] : "unknown";
}

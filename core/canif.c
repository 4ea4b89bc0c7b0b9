/*
 * canif.c - interface bit rate, state and set-up through libsocketcan (canif.h).
 *
 * libsocketcan reports its own failures on stderr ("no link data found" for every vcan,
 * "RTNETLINK answers: ..."): each call runs between quiet_begin() and quiet_end(), with
 * file descriptor 2 on /dev/null, and the callers print one message of their own.
 */
#include "core/canif.h"

#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <libsocketcan.h>

#define CAP_NET_ADMIN_BIT 12 /* linux/capability.h */

/* The saved stderr while libsocketcan runs. */
struct quiet {
    int saved;
};

static struct quiet quiet_begin(void)
{
    struct quiet q = {.saved = -1};
    int null = open("/dev/null", O_WRONLY | O_CLOEXEC);

    fflush(stderr);
    if (null >= 0) {
        q.saved = dup(STDERR_FILENO);
        if (q.saved >= 0)
            dup2(null, STDERR_FILENO);
        close(null);
    }
    return q;
}

static void quiet_end(struct quiet q)
{
    if (q.saved >= 0) {
        dup2(q.saved, STDERR_FILENO);
        close(q.saved);
    }
}

/* The name is usable and the interface exists. */
static int check_name(const char *ifname)
{
    if (!ifname || !*ifname || strlen(ifname) >= IFNAMSIZ)
        return -EINVAL;
    return if_nametoindex(ifname) ? 0 : -ENODEV;
}

/* The controller state, or -1 for an interface without one (virtual). */
static int get_state(const char *ifname)
{
    struct quiet q = quiet_begin();
    int state, r = can_get_state(ifname, &state);
    quiet_end(q);
    return r == 0 && state >= 0 && state < (int)CANIF_STATE_NA ? state : -1;
}

/* Whether this process has CAP_NET_ADMIN (libsocketcan does not keep netlink's errno). */
static int net_admin(void)
{
    char line[256];
    int yes = 0;
    FILE *f = fopen("/proc/self/status", "re");

    while (f && fgets(line, sizeof line, f))
        if (strncmp(line, "CapEff:", 7) == 0)
            yes = (int)((strtoull(line + 7, NULL, 16) >> CAP_NET_ADMIN_BIT) & 1u);
    if (f)
        fclose(f);
    return yes;
}

int canif_bitrate(const char *ifname, uint32_t *bps)
{
    struct can_bittiming bt;
    int err = check_name(ifname), r;

    if (err || !bps)
        return err ? err : -EINVAL;
    memset(&bt, 0, sizeof bt);
    struct quiet q = quiet_begin();
    r = can_get_bittiming(ifname, &bt);
    quiet_end(q);
    if (r != 0 || bt.bitrate == 0)
        return -EOPNOTSUPP;
    *bps = bt.bitrate;
    return 0;
}

int canif_berr(const char *ifname, unsigned *txerr, unsigned *rxerr)
{
    struct can_berr_counter bc;
    int err = check_name(ifname), r;

    if (err || !txerr || !rxerr)
        return err ? err : -EINVAL;
    memset(&bc, 0, sizeof bc);
    struct quiet q = quiet_begin();
    r = get_state(ifname) < 0 ? -1 : can_get_berr_counter(ifname, &bc);
    quiet_end(q);
    if (r != 0)
        return -EOPNOTSUPP;
    *txerr = bc.txerr;
    *rxerr = bc.rxerr;
    return 0;
}

int canif_status(const char *ifname, struct canif_status *st)
{
    int state, err = check_name(ifname);

    if (err || !st)
        return err ? err : -EINVAL;
    memset(st, 0, sizeof *st);
    state = get_state(ifname);
    st->state = state < 0 ? CANIF_STATE_NA : (enum canif_state)state;
    if (state >= 0)
        st->has_berr = canif_berr(ifname, &st->txerr, &st->rxerr) == 0;
    return 0;
}

int canif_configure(const char *ifname, uint32_t bps, int restart_ms, const char **step)
{
    int err = check_name(ifname), r = 0;
    const char *dummy;

    if (!step)
        step = &dummy;
    *step = "";
    if (err)
        return err;
    if (get_state(ifname) < 0)
        return -EOPNOTSUPP;
    if (!net_admin())
        return -EPERM;
    struct quiet q = quiet_begin();
    if (can_do_stop(ifname) != 0)
        *step = "stop", r = -EIO;
    else if (bps && can_set_bitrate(ifname, bps) != 0)
        *step = "bit rate", r = -EINVAL;
    else if (restart_ms >= 0 && can_set_restart_ms(ifname, (__u32)restart_ms) != 0)
        *step = "restart-ms", r = -EINVAL;
    if (can_do_start(ifname) != 0 && !r) /* up again even after a refused setting */
        *step = "start", r = -EIO;
    quiet_end(q);
    return r;
}

int canif_restart(const char *ifname)
{
    int state, err = check_name(ifname), r;

    if (err)
        return err;
    state = get_state(ifname);
    if (state < 0)
        return -EOPNOTSUPP;
    if (!net_admin())
        return -EPERM;
    if (state != CANIF_BUS_OFF)
        return -EBUSY;
    struct quiet q = quiet_begin();
    r = can_do_restart(ifname);
    quiet_end(q);
    return r == 0 ? 0 : -EIO;
}

const char *canif_state_name(enum canif_state s)
{
    static const char *const names[] = {
        "error-active", "error-warning", "error-passive", "bus-off", "stopped", "sleeping", "n/a"};
    return (unsigned)s < sizeof names / sizeof names[0] ? names[s] : "unknown";
}

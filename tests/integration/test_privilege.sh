#!/bin/bash
# test_privilege.sh - least privilege (issue 6.6): gyro-sim and gyro-analyze run as an
# unprivileged user (nobody: setpriv --reuid=65534 --regid=65534 --clear-groups, no
# capabilities) on vcan0 and the run passes: only vcan-setup (creating the interface)
# needs CAP_NET_ADMIN. Without it the analyzer's SO_RCVBUFFORCE falls back to SO_RCVBUF
# (capped by net.core.rmem_max), so the sender is paced. Run inside vcan-setup as root:
#   ./vcan-setup --auto vcan0 -- tests/integration/test_privilege.sh
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
IF=${GB_IFACE:-vcan0}
BIN=${GB_BIN:-bin}

if [ "$(id -u)" -ne 0 ] || ! command -v setpriv >/dev/null; then
  echo "# skipped: needs root and setpriv to drop to nobody"
  summary test_privilege
  exit
fi
W=$T_DIR/nobody
mkdir -m 0777 "$W"
chmod 0711 "$T_DIR"
AS_NOBODY=(setpriv --reuid=65534 --regid=65534 --clear-groups --inh-caps=-all --bounding-set=-all)
check "setpriv drops to uid 65534 with no effective capabilities" \
  eval '[ "$("${AS_NOBODY[@]}" sh -c "id -u; grep CapEff /proc/self/status")" = "$(printf "65534\nCapEff:\t0000000000000000")" ]'

# The kernel is the sandbox's own there: let an unprivileged SO_RCVBUF reach 8 MiB, as an
# administrator would on a bench (net.core.rmem_max). A native host's sysctl is left alone.
if [ "${VCAN_SETUP_MODE:-}" = sandbox ] && [ -w /proc/sys/net/core/rmem_max ]; then
  echo 16777216 >/proc/sys/net/core/rmem_max
fi
printf '[scene]\nrate = 256 Hz\nduration = 30 s\nseed = 1\n[gyro X]\nN = 0.05 deg/sqrt(s)\n' >"$W/p.ini"
chmod 0644 "$W/p.ini"
timeout 120 "${AS_NOBODY[@]}" "$BIN/gyro-analyze" --scene "$W/p.ini" --iface "$IF" --idle 3 \
  --report "$W/p.json" --quiet 2>"$T_DIR/an.txt" &
apid=$!
sleep 1
timeout 120 "${AS_NOBODY[@]}" "$BIN/gyro-sim" "$W/p.ini" --iface "$IF" --speed 4 2>"$T_DIR/sim.txt"
sst=$?
wait $apid
ast=$?
cat "$T_DIR/sim.txt" "$T_DIR/an.txt"
check "gyro-sim as nobody on $IF: exit 0 (got $sst)" [ "$sst" -eq 0 ]
check "gyro-analyze as nobody on $IF: exit 0 (got $ast)" [ "$ast" -eq 0 ]
check "as nobody: verdict pass, 7680 frames, none lost" \
  [ "$(json "$W/p.json" '(r["verdict"], r["gyros"][0]["frames"], r["gyros"][0]["lost_samples"])')" = "('pass', 7680, 0)" ]
check "as nobody: the analyzer got the 8 MiB buffer through SO_RCVBUF (no socket drops)" \
  [ "$(json "$W/p.json" 'r["bus"]["socket_drops"]')" = 0 ]
"${AS_NOBODY[@]}" ip link add dev gbtest0 type vcan 2>/dev/null
st=$?
ip link del gbtest0 2>/dev/null
check "as nobody, creating an interface is refused (exit $st): that needs CAP_NET_ADMIN" [ "$st" -ne 0 ]

summary test_privilege

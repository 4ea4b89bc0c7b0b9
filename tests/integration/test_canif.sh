#!/bin/bash
# test_canif.sh - a real CAN controller driver: the kernel's slcan (serial-line CAN)
# driver on a pseudo-terminal, whose far end (slcan_pty.py) records what the driver
# transmits. Unlike vcan it has bit timing and a controller state, read through
# libsocketcan (core/canif.c):
#   - gyro-bench --bitrate/--restart-ms configures the controller (as root; unprivileged
#     it says CAP_NET_ADMIN and exits 3), gyro-sim takes the bus bit rate from it and
#     refuses a scene that does not fit at 20 kbit/s;
#   - gyro-analyze captures on slcan0 (the CAN core's local loopback) and reports the
#     controller state, error-active;
#   - the frames the driver wrote to the tty (SLCAN ASCII) are byte for byte those of
#     gyro-sim --out with the same seed.
# Runs as root inside ./vcan-setup (the sandbox insmods slcan.ko from the UML modules;
# a native kernel needs modprobe slcan).
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}
IF=slcan0

load_slcan() {
  [ -d /sys/module/slcan ] && return 0
  local ko=/usr/lib/uml/modules/$(uname -r)/kernel/drivers/net/can/slcan/slcan.ko
  if [ -f "$ko" ]; then insmod "$ko"; else modprobe slcan; fi
}
if ! load_slcan 2>"$T_DIR/mod.err"; then
  not_ok "load the slcan driver: $(cat "$T_DIR/mod.err")"
  summary test_canif
  exit
fi
ok "slcan driver loaded"

cat >"$T_DIR/s.ini" <<'INI'
[scene]
rate     = 256 Hz
duration = 10 s
seed     = 5
[gyro X]
can_id   = 0x250
N        = 0.05 deg/sqrt(s)
INI

/usr/bin/python3 tests/integration/slcan_pty.py "$IF" "$T_DIR/tty.out" "$T_DIR/ready" &
pty_pid=$!
for _ in $(seq 50); do [ -s "$T_DIR/ready" ] && break; sleep 0.1; done
check "slcand attached $IF to a pty (rc $(cat "$T_DIR/ready" 2>/dev/null))" \
  [ "$(cat "$T_DIR/ready" 2>/dev/null)" = 0 ]

# gyro-bench configures the controller (libsocketcan) before it starts the nodes.
# 20 kbit/s: 256 frames/s of a 135-bit worst-case frame is 173 %: the simulator refuses.
"$BIN/gyro-bench" run "$T_DIR/s.ini" --iface "$IF" --bitrate 20k --fast >/dev/null 2>"$T_DIR/slow.err"
st=$?
cat "$T_DIR/slow.err"
check "gyro-bench --bitrate 20k: the scene is refused, exit 2 (got $st)" [ "$st" -eq 2 ]
check "the refusal names the controller's bit rate" \
  grep -q "of 20 kbit/s.*bit rate from $IF's controller" "$T_DIR/slow.err"

# Unprivileged, the controller cannot be configured: said so, exit 3, nothing started.
if command -v setpriv >/dev/null; then
  setpriv --reuid=65534 --regid=65534 --clear-groups "$BIN/gyro-bench" run "$T_DIR/s.ini" \
    --iface "$IF" --bitrate 250k --fast >/dev/null 2>"$T_DIR/perm.err"
  st=$?
  cat "$T_DIR/perm.err"
  check "unprivileged gyro-bench --bitrate: exit 3 naming CAP_NET_ADMIN (got $st)" \
    exited_saying "$st" 3 "$T_DIR/perm.err" CAP_NET_ADMIN
fi

# slcan has no restart after bus-off: the driver refuses restart-ms, said so, exit 3,
# and the controller is up again.
"$BIN/gyro-bench" run "$T_DIR/s.ini" --iface "$IF" --restart-ms 100 --fast >/dev/null \
  2>"$T_DIR/rs.err"
st=$?
cat "$T_DIR/rs.err"
check "slcan refuses --restart-ms: exit 3 naming the step (got $st)" \
  exited_saying "$st" 3 "$T_DIR/rs.err" "refused the restart-ms step"
check "the controller is up again after the refusal" \
  grep -q "state UP" <<<"$(ip link show "$IF")"

"$BIN/gyro-bench" run "$T_DIR/s.ini" --iface "$IF" --bitrate 250k --fast \
  --report "$T_DIR/r.json" >"$T_DIR/an.txt" 2>"$T_DIR/sim.err"
st=$?
cat "$T_DIR/sim.err"
details=$(ip -details link show "$IF" | tr -s ' \t' ' ' | tr '\n' ';')
echo "# $details"
check "gyro-bench on $IF exits 0 (got $st)" [ "$st" -eq 0 ]
check "the controller is up at 250 kbit/s" grep -q "state UP.*bitrate 250000[ ;]" <<<"$details"
check "gyro-sim took 250 kbit/s from the controller" \
  grep -q "of 250 kbit/s.*bit rate from $IF's controller" "$T_DIR/sim.err"
if [ -s "$T_DIR/r.json" ]; then
  check "report: controller error-active" \
    [ "$(json "$T_DIR/r.json" "r['bus']['controller_state']")" = error-active ]
  check "report: 2560 frames, 0 lost" \
    [ "$(json "$T_DIR/r.json" "(r['gyros'][0]['frames'], r['gyros'][0]['lost_samples'])")" = "(2560, 0)" ]
else
  not_ok "gyro-analyze wrote no report"
fi
grep -q 'controller error-active' "$T_DIR/an.txt" && ok "text report names the controller state" ||
  { cat "$T_DIR/an.txt"; not_ok "text report names the controller state"; }
check "no libsocketcan chatter on stderr" fails grep -q berr_counter "$T_DIR/sim.err"

sleep 0.5
kill -TERM "$pty_pid"
wait "$pty_pid"
# The driver's SLCAN lines (t + 3 hex id + length + data) against the log of the same run.
"$BIN/gyro-sim" "$T_DIR/s.ini" --out "$T_DIR/ref.log" --quiet
tr '\r' '\n' <"$T_DIR/tty.out" | sed -n 's/^t\([0-9A-F]\{3\}\)8\([0-9A-F]\{16\}\)$/\1#\2/p' \
  | tr 'A-F' 'a-f' >"$T_DIR/tty.frames"
awk '{ print tolower($3) }' "$T_DIR/ref.log" | sed 's/^0*\([0-9a-f]\{3\}#\)/\1/' >"$T_DIR/ref.frames"
n_tty=$(wc -l <"$T_DIR/tty.frames")
check "the driver transmitted 2561 frames on the tty (got $n_tty)" [ "$n_tty" -eq 2561 ]
check "the tty frames equal gyro-sim --out's, byte for byte" \
  cmp -s "$T_DIR/tty.frames" "$T_DIR/ref.frames"
check "the driver opened the adapter at 250 kbit/s (SLCAN 'S5')" \
  grep -q $'S5\r' "$T_DIR/tty.out"

# A virtual interface has no bit timing: the scene's bit rate is used, and said so.
if [ -d /sys/class/net/vcan0 ]; then
  "$BIN/gyro-bench" run "$T_DIR/s.ini" --iface vcan0 --restart-ms 100 --fast --quiet \
    >/dev/null 2>"$T_DIR/v.err"
  st=$?
  cat "$T_DIR/v.err"
  check "gyro-bench on vcan0 with --restart-ms says it does not apply and carries on (exit $st)" \
    exited_saying "$st" 0 "$T_DIR/v.err" "vcan0: virtual interface: bit rate and state not applicable"
  "$BIN/gyro-sim" "$T_DIR/s.ini" --iface vcan0 --fast 2>"$T_DIR/v.err"
  check "on vcan0 gyro-sim uses the scene's bit rate and says why" \
    grep -q "of 500 kbit/s.*bit rate from the scene, the interface has no bit timing" "$T_DIR/v.err"
fi
summary test_canif

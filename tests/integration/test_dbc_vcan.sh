#!/bin/bash
# test_dbc_vcan.sh - a third-party receiver on real SocketCAN: /usr/bin/python3's `can`
# module (Debian python3-can, interface socketcan) receives gyro-sim's frames on vcan0
# and decodes them through core/gyrobench.dbc with canmatrix (dbc_check.py); every
# signal equals gyro-analyze's decode of the log of the same scene and seed, and the
# received bytes equal the log's. Run inside vcan-setup:
#   ./vcan-setup --auto vcan0 -- tests/integration/test_dbc_vcan.sh
# Asserts counts and values; never timing.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
IF=${GB_IFACE:-vcan0}
BIN=${GB_BIN:-bin}
PY=/usr/bin/python3

if ! "$PY" -c 'import can, canmatrix' 2>/dev/null; then
  not_ok "$PY lacks can or canmatrix (apt-get install python3-can python3-canmatrix)"
  summary test_dbc_vcan
  exit 1
fi

# Raw 11-bit with housekeeping, raw 29-bit, J1939 ARI and CAN FD batches of 8 in one
# scene: 3 classic frames per read (200 reads), 4 housekeeping frames (2 Hz for 2 s), 25
# CAN FD frames, the end-of-run frame: 630 frames.
cat >"$T_DIR/s.ini" <<'INI'
[scene]
rate     = 100 Hz
duration = 2 s
seed     = 9
[gyro X]
can_id   = 0x250
housekeeping = 2 Hz
N        = 0.05 deg/sqrt(s)
profile  = constant 30 deg/s
[gyro E]
id_format = extended
can_id   = 0x1F000250
N        = 0.05 deg/sqrt(s)
[gyro P]
format   = j1939
j1939_axis = pitch
N        = 0.05 deg/sqrt(s)
[gyro F]
format   = fd-batch
batch    = 8
can_id   = 0x280
N        = 0.05 deg/sqrt(s)
INI
"$BIN/gyro-sim" "$T_DIR/s.ini" --out "$T_DIR/sim.log" --quiet
"$BIN/gyro-analyze" --scene "$T_DIR/s.ini" --log "$T_DIR/sim.log" --decode-out "$T_DIR/sim.dec" \
  --quiet >/dev/null
n=$(wc -l <"$T_DIR/sim.log")
check "the scene's log: 630 frames (got $n)" [ "$n" -eq 630 ]

"$PY" tests/integration/dbc_check.py --listen "$IF" "$T_DIR/live.log" "$n" >"$T_DIR/listen.txt" 2>&1 &
ls=$!
for _ in $(seq 600); do # python3 imports can and binds its socket (slow in the sandbox)
  [ -e "$T_DIR/live.log.ready" ] && break
  sleep 0.1
done
check "python3-can bound its socket" [ -e "$T_DIR/live.log.ready" ]
"$BIN/gyro-sim" "$T_DIR/s.ini" --iface "$IF" --quiet # real time: 2 s
sim_st=$?
wait "$ls"
ls_st=$?
cat "$T_DIR/listen.txt"
check "gyro-sim on $IF: exit 0 (got $sim_st)" [ "$sim_st" -eq 0 ]
check "python3-can received all $n frames (exit $ls_st)" [ "$ls_st" -eq 0 ]
# ids and bytes (an FD line's flags nibble, BRS, as the log's: the kernel's FDF bit is
# not in python-can's flags)
awk '{ print $3 }' "$T_DIR/sim.log" >"$T_DIR/sim.frames"
awk '{ print $3 }' "$T_DIR/live.log" >"$T_DIR/live.frames"
diff "$T_DIR/sim.frames" "$T_DIR/live.frames" | head -4
check "the bytes received equal the log's, frame by frame" cmp -s "$T_DIR/sim.frames" "$T_DIR/live.frames"
"$PY" tests/integration/dbc_check.py core/gyrobench.dbc "$T_DIR/sim.dec" "$T_DIR/live.log" \
  2>/dev/null >"$T_DIR/chk.txt"
st=$?
cat "$T_DIR/chk.txt"
check "received frames through the DBC = gyro-analyze's decode, every signal" [ "$st" -eq 0 ]
check "raw, housekeeping, 29-bit raw, ARI, CAN FD batch and end-of-run all decoded" \
  grep -q "630 frames (ari 200, end 1, fd-batch 25, hk 4, raw 400)" "$T_DIR/chk.txt"

summary test_dbc_vcan

#!/bin/bash
# test_unseen_bus.sh - live captures that main got wrong (issue 13), over real SocketCAN:
# only cangen traffic on the bus (foreign frames kept both timers alive: the capture never
# ended), gyro-sim stopped by SIGINT (its end-of-run frame made the run look complete), and
# a paced run that will saturate (said before it starts, not only after).
# Run inside vcan-setup:
#   ./vcan-setup --auto vcan0 -- tests/integration/test_unseen_bus.sh
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
IF=${GB_IFACE:-vcan0}
BIN=${GB_BIN:-bin}

# 1. cangen on id 0x123 every 2 ms, nothing of the scene: the capture ends by its start
#    timeout (exit 3, "no frames"), and the report lists the id with its count and rate.
cangen "$IF" -I 123 -L 8 -D i -g 2 &
CG=$!
timeout 60 "$BIN/gyro-analyze" --scene config/quick.ini --iface "$IF" --start-timeout 5 \
  --idle 3 --report "$T_DIR/f.json" >"$T_DIR/f.txt" 2>&1
st=$?
kill "$CG"
wait "$CG" 2>/dev/null
cat "$T_DIR/f.txt"
check "cangen only: the capture ends (not killed by timeout 60; got $st)" [ "$st" -ne 124 ]
check "cangen only: ended by 'no frames', exit 3" exited_saying "$st" 3 "$T_DIR/f.txt" "ended by no frames"
check "cangen only: the foreign id listed with its count" \
  grep -qE "bus: foreign ids \(not of this scene\): 0x123 [0-9]+ frames \([0-9.]+ /s\)" "$T_DIR/f.txt"
check "cangen only: JSON foreign_ids holds 0x123 with frames and a rate" \
  [ "$(json "$T_DIR/f.json" '[(x["id_hex"], x["frames"] > 100, x["rate_hz"] > 10) for x in r["bus"]["foreign_ids"]]')" = "[('0x123', True, True)]" ]

# 2. gyro-sim paced, stopped by SIGINT after ~2 s: its end-of-run frame says "stopped";
#    the analyzer marks the report partial and says how many samples of the scene came.
"$BIN/gyro-analyze" --scene config/quick.ini --iface "$IF" --start-timeout 20 --idle 3 \
  --bootstrap 20 --report "$T_DIR/s.json" >"$T_DIR/s.txt" 2>&1 &
AN=$!
sleep 1
"$BIN/gyro-sim" config/quick.ini --iface "$IF" --quiet &
SIM=$!
sleep 2
kill -INT "$SIM"
wait "$SIM"
wait "$AN"
cat "$T_DIR/s.txt"
check "SIGINT: the end-of-run frame was seen and says stopped" \
  [ "$(json "$T_DIR/s.json" '(r["bus"]["end_of_run"], r["bus"]["end_stopped"])')" = "(True, True)" ]
check "SIGINT: the report is partial" [ "$(json "$T_DIR/s.json" 'r["partial"]')" = True ]
check "SIGINT: 'the simulator was stopped: N of 30720 samples'" \
  grep -qE "note: the simulator was stopped: [0-9]+ of 30720 samples" "$T_DIR/s.txt"

# 3. A paced run that will saturate: gyro-sim says so before it starts (when and which
#    gyro, from the scene), and still counts what saturated at the end. 3 s on the bus.
printf '%s\n' '[scene]' 'name = sat' 'rate = 256 Hz' 'duration = 3 s' 'seed = 1' '[gyro X]' \
  'can_id = 0x250' 'range = 80 deg/s' 'N = 0.05 deg/sqrt(s)' \
  'profile = steps 0 deg/s 1 s, 200 deg/s 2 s' '[gyro Y]' 'can_id = 0x251' \
  'N = 0.05 deg/sqrt(s)' >"$T_DIR/sat.ini"
"$BIN/gyro-sim" "$T_DIR/sat.ini" --iface "$IF" --quiet 2>"$T_DIR/sat.err"
st=$?
cat "$T_DIR/sat.err"
check "paced saturation: warned before the run, from t = 1 s, gyro X only (exit $st)" \
  exited_saying "$st" 0 "$T_DIR/sat.err" "gyro-sim: warning: gyro X will saturate from t = 1 s of the 3 s run (bias, rate ramp and profile give 200 deg/s there, beyond its range of 80.0218 deg/s; 66.7 % of the run)"
check "paced saturation: the forecast is the first line, the count after the run follows" \
  [ "$(grep -n "will saturate" "$T_DIR/sat.err" | cut -d: -f1),$(grep -c "gyro Y" "$T_DIR/sat.err")" = "1,0" ]
check "paced saturation: the observed share after the run" \
  grep -qF "gyro X: 512 of 768 samples (66.7 %) saturated" "$T_DIR/sat.err"

summary unseen-bus

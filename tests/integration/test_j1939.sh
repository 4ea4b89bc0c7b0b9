#!/bin/bash
# test_j1939.sh - J1939 ARI over real SocketCAN (vcan0): config/ecu-j1939.ini through
# gyro-bench, three gyros in one ARI message (29-bit id 0x0CF02A80), and candump -L of
# ARI lines decoded offline. Run inside vcan-setup:
#   ./vcan-setup --auto vcan0 -- tests/integration/test_j1939.sh
# Asserts counts, losses and verdicts; never timing.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
IF=${GB_IFACE:-vcan0}
SPEED=${GB_SPEED:-4} # 100 Hz x 4: one ARI every 2.5 ms, as test_bench.sh paces
BIN=${GB_BIN:-bin}

# 1. The whole scene (30 min, 180000 ARI), unpaced: verdict pass, nothing lost. Unpaced,
#    receive times say nothing (--fast): losses could come only from the end-of-run count.
"$BIN/gyro-bench" run config/ecu-j1939.ini --iface "$IF" --fast --report "$T_DIR/ecu.json" \
  >"$T_DIR/ecu.txt" 2>&1
st=$?
cat "$T_DIR/ecu.txt"
check "ecu-j1939 over $IF: exit 0 (got $st)" [ "$st" -eq 0 ]
check "ecu-j1939: report verdict pass" [ "$(json "$T_DIR/ecu.json" 'r["verdict"]')" = pass ]
check "ecu-j1939: pitch, roll, yaw from one ARI id 0x0CF02A80" \
  [ "$(json "$T_DIR/ecu.json" '[(g["j1939"]["axis"], g["can_id"]) for g in r["gyros"]]')" = \
    "[('pitch', 217066112), ('roll', 217066112), ('yaw', 217066112)]" ]
check "ecu-j1939: 180000 frames per gyro, 0 lost" \
  [ "$(json "$T_DIR/ecu.json" 'all(g["frames"] == 180000 and g["lost_samples"] == 0 for g in r["gyros"])')" = True ]
check "ecu-j1939: end-of-run frame seen" [ "$(json "$T_DIR/ecu.json" 'r["bus"]["end_of_run"]')" = True ]

# 2. Paced at x$SPEED, a 2-minute copy (B left out: 2 min cannot pin it down, see the
#    scene's comment), with candump beside the analyzer: losses by receive time are
#    looked for, none is found, and candump's ARI lines decode offline to the same result.
sed -e 's|^duration = 30 min.*|duration = 2 min|' -e '/^B  *=/d' config/ecu-j1939.ini \
  >"$T_DIR/short.ini"
check "the short copy differs from the scene" fails cmp -s config/ecu-j1939.ini "$T_DIR/short.ini"
candump_start "$IF"
"$BIN/gyro-bench" run "$T_DIR/short.ini" --iface "$IF" --speed "$SPEED" \
  --report "$T_DIR/short.json" >"$T_DIR/short.txt" 2>&1
st=$?
candump_stop
cat "$T_DIR/short.txt"
check "paced ARI x$SPEED: exit 0 (got $st)" [ "$st" -eq 0 ]
check "paced ARI: verdict pass" [ "$(json "$T_DIR/short.json" 'r["verdict"]')" = pass ]
# A sender late in the loaded one-CPU sandbox leaves receive-time gaps that the end-of-run
# count then undoes (gaps_undone, printed above); what is asserted is the outcome.
check "paced ARI: 12000 frames per gyro, 0 lost (by receive time or at the end)" \
  [ "$(json "$T_DIR/short.json" 'all(g["frames"] == 12000 and g["lost_samples"] == 0 and g["j1939"]["lost_by_time"] == 0 for g in r["gyros"])')" = True ]
n=$(grep -c " 0CF02A80#" "$T_DIR/candump.log")
check "candump recorded 12000 ARI lines (got $n)" [ "$n" -eq 12000 ]
"$BIN/gyro-analyze" --scene "$T_DIR/short.ini" --log "$T_DIR/candump.log" --speed "$SPEED" \
  --report "$T_DIR/offline.json" --quiet
st=$?
check "offline analysis of candump's ARI lines: exit 0 (got $st)" [ "$st" -eq 0 ]
same=$(python3 - "$T_DIR/short.json" "$T_DIR/offline.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
keys = ("frames", "lost_samples", "avar", "terms")
print(all(ga[k] == gb[k] for ga, gb in zip(a["gyros"], b["gyros"]) for k in keys))
PY
)
check "offline estimates, intervals and AVAR of the ARI log equal the live ones" [ "$same" = True ]

# 3. A log from gyro-sim (timestamps k tau0) with ARI frames cut out: the gaps are found
#    by receive time, the missing samples stored as missing.
"$BIN/gyro-sim" "$T_DIR/short.ini" --out "$T_DIR/sim.log" --quiet
awk 'NR % 1000 != 500' "$T_DIR/sim.log" >"$T_DIR/cut.log"
"$BIN/gyro-analyze" --scene "$T_DIR/short.ini" --log "$T_DIR/cut.log" \
  --report "$T_DIR/cut.json" --quiet
check "12 ARI cut from the log: 12 lost per gyro, all by receive time" \
  [ "$(json "$T_DIR/cut.json" 'all(g["lost_samples"] == 12 and g["j1939"]["lost_by_time"] == 12 and g["missing_samples"] == 12 for g in r["gyros"])')" = True ]

summary test_j1939

#!/bin/bash
# test_bench.sh - the whole bench over real SocketCAN (vcan0), with real can-utils.
# Run inside vcan-setup (native vcan or the user-mode-Linux sandbox):
#   ./vcan-setup --auto vcan0 -- tests/integration/test_bench.sh
# Asserts counts, sequence gaps and verdicts; never timing.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
IF=${GB_IFACE:-vcan0}
SPEED=${GB_SPEED:-4} # candump must keep up in the one-CPU sandbox, even on a loaded host
BIN=${GB_BIN:-bin}

# 1. The quick scene passes over vcan0, and candump beside the analyzer records exactly
#    the frames the analyzer counted.
candump_start "$IF"
"$BIN/gyro-bench" run config/quick.ini --iface "$IF" --speed "$SPEED" \
  --report "$T_DIR/quick.json" >"$T_DIR/quick.txt" 2>&1
st=$?
candump_stop
cat "$T_DIR/quick.txt"
check "quick scene over $IF: exit 0 (got $st)" [ "$st" -eq 0 ]
check "quick scene: report verdict pass" [ "$(json "$T_DIR/quick.json" 'r["verdict"]')" = pass ]
for i in 0 1; do
  id=$(json "$T_DIR/quick.json" "'%03X' % r['gyros'][$i]['can_id']")
  frames=$(json "$T_DIR/quick.json" "r['gyros'][$i]['frames']")
  lost=$(json "$T_DIR/quick.json" "r['gyros'][$i]['lost_samples']")
  n=$(grep -c " $id#" "$T_DIR/candump.log")
  check "gyro $i: all 30720 frames, none lost (frames $frames, lost $lost)" \
    [ "$frames" -eq 30720 -a "$lost" -eq 0 ]
  check "gyro $i: candump recorded exactly the analyzer's count ($n vs $frames)" [ "$n" -eq "$frames" ]
done
check "end-of-run frame seen" [ "$(json "$T_DIR/quick.json" 'r["bus"]["end_of_run"]')" = True ]

# 2. The candump log analyzed offline gives the same numbers as the live analysis.
"$BIN/gyro-analyze" --scene config/quick.ini --log "$T_DIR/candump.log" \
  --report "$T_DIR/offline.json" --quiet
st=$?
check "offline analysis of the candump log: exit 0 (got $st)" [ "$st" -eq 0 ]
same=$(python3 - "$T_DIR/quick.json" "$T_DIR/offline.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
keys = ("frames", "lost_samples", "crc_errors", "avar", "terms")
print(all(ga[k] == gb[k] for ga, gb in zip(a["gyros"], b["gyros"]) for k in keys))
PY
)
check "offline estimates, intervals and AVAR equal the live ones" [ "$same" = True ]

# 3. Doubling the injected N on the analyzer's side makes the check fail, exit 1.
sed 's|^N *= 0.05 deg/sqrt(s)|N = 0.10 deg/sqrt(s)|' config/quick.ini >"$T_DIR/doubled.ini"
check "the doubled scene differs from quick.ini" fails cmp -s config/quick.ini "$T_DIR/doubled.ini"
"$BIN/gyro-sim" config/quick.ini --out "$T_DIR/sim.log" --quiet
"$BIN/gyro-analyze" --scene "$T_DIR/doubled.ini" --log "$T_DIR/sim.log" \
  --report "$T_DIR/doubled.json" --quiet
st=$?
check "doubled injected N: exit 1 (got $st)" [ "$st" -eq 1 ]
check "doubled injected N: gyro X term N fails" \
  [ "$(json "$T_DIR/doubled.json" 'r["gyros"][0]["terms"]["N"]["verdict"]')" = fail ]

# 4. The same seed gives byte-identical frames (log and live).
"$BIN/gyro-sim" config/quick.ini --out "$T_DIR/sim2.log" --quiet
check "same seed, same frames (two logs)" \
  cmp -s <(cut -d' ' -f3 "$T_DIR/sim.log") <(cut -d' ' -f3 "$T_DIR/sim2.log")
check "same seed, same frames (log vs bus, end-of-run frame included)" \
  cmp -s <(cut -d' ' -f3 "$T_DIR/sim.log") <(cut -d' ' -f3 "$T_DIR/candump.log")
"$BIN/gyro-sim" config/quick.ini --seed 2 --out "$T_DIR/sim3.log" --quiet
check "another seed, other frames" \
  fails cmp -s <(cut -d' ' -f3 "$T_DIR/sim.log") <(cut -d' ' -f3 "$T_DIR/sim3.log")

# 5. The paper's three-gyro scene completes and reports all three gyros.
"$BIN/gyro-bench" run config/seed-imu.ini --iface "$IF" --fast --report "$T_DIR/seed.json" \
  >"$T_DIR/seed.txt" 2>&1
st=$?
cat "$T_DIR/seed.txt"
check "seed-imu: completes with a verdict (exit 0 or 1, got $st)" [ "$st" -le 1 ]
check "seed-imu: three gyros reported" [ "$(json "$T_DIR/seed.json" 'len(r["gyros"])')" -eq 3 ]
check "seed-imu: every gyro analyzed, 75000 samples each" \
  [ "$(json "$T_DIR/seed.json" 'all(g.get("samples") == 75000 and g["error"] is None for g in r["gyros"])')" = True ]

# 5b. Host reads over the bus: a 256 SPS gyro (SENS_AVG M = 2) read at 50 Hz for 2 min:
#     6000 frames per gyro on vcan, none lost, the read-rate check passes (seed 1).
printf '[scene]\nrate = 256 Hz\nread_rate = 50 Hz\nduration = 2 min\n[gyro X]\nfilter = 2\nN = 0.05 deg/sqrt(s)\nK = 0.1 deg/s/sqrt(s)\n' >"$T_DIR/reads.ini"
"$BIN/gyro-bench" run "$T_DIR/reads.ini" --iface "$IF" --speed "$SPEED" --bootstrap 100 \
  --report "$T_DIR/reads.json" >"$T_DIR/reads.txt" 2>&1
st=$?
cat "$T_DIR/reads.txt"
check "read at 50 Hz over $IF: exit 0 (got $st)" [ "$st" -eq 0 ]
check "read at 50 Hz: 6000 reads received, none lost, tau0 20 ms" \
  [ "$(json "$T_DIR/reads.json" '(lambda g: g["frames"] == 6000 and g["lost_samples"] == 0 and g["samples"] == 6000 and abs(g["tau0_s"] - 0.02) < 1e-15)(r["gyros"][0])')" = True ]
check "read at 50 Hz: end-of-run frame counts the 6000 reads" \
  [ "$(json "$T_DIR/reads.json" 'r["bus"]["end_samples"]')" -eq 6000 ]

# 6. Bad input: a dead interface and a broken scene.
"$BIN/gyro-analyze" --scene config/quick.ini --iface nosuch0 --quiet 2>"$T_DIR/err.txt"
st=$?
check "dead interface: exit 3 (got $st)" [ "$st" -eq 3 ]
check "dead interface: message names it" grep -q nosuch0 "$T_DIR/err.txt"
printf '[scene]\nrate = 256 Hz\nduration = 1 min\n[gyro X]\nN = 0.05 deg/s\n' >"$T_DIR/bad.ini"
"$BIN/gyro-sim" "$T_DIR/bad.ini" --iface "$IF" 2>"$T_DIR/err.txt"
st=$?
check "broken scene: exit 2 (got $st)" [ "$st" -eq 2 ]
check "broken scene: message names file and line 5" grep -q "bad.ini:5:" "$T_DIR/err.txt"

summary test_bench

#!/bin/bash
# test_interop.sh - gyrobench among Debian's can-utils on real SocketCAN (vcan0):
#   - canplayer replays a gyro-sim log onto the bus; the live analysis of the replay
#     gives the same numbers as the offline analysis of the log;
#   - cangen's foreign traffic on other ids during a run is ignored and counted exactly;
#   - log2asc accepts gyro-sim's log (Vector ASC), one line per frame.
# Run inside vcan-setup:  ./vcan-setup --auto vcan0 -- tests/integration/test_interop.sh
# Asserts counts and analysis results; never timing.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
IF=${GB_IFACE:-vcan0}
BIN=${GB_BIN:-bin}
A="$BIN/gyro-analyze"

# A 20 s two-gyro scene: 2 x 5120 frames and the end-of-run frame.
cat >"$T_DIR/s.ini" <<'INI'
[scene]
name     = interop
rate     = 256 Hz
duration = 20 s
seed     = 11
[gyro X]
can_id   = 0x250
N        = 0.05 deg/sqrt(s)
[gyro Y]
can_id   = 0x251
N        = 0.04 deg/sqrt(s)
bias     = 0.1 deg/s
INI
"$BIN/gyro-sim" "$T_DIR/s.ini" --out "$T_DIR/s.log" --log-iface "$IF" --quiet
"$A" --scene "$T_DIR/s.ini" --log "$T_DIR/s.log" --report "$T_DIR/offline.json" --quiet
check "offline analysis of the log: exit 0" [ $? -eq 0 ]

# 1. canplayer replays the log; the analyzer listens live. -g 1: one frame per ms
#    (10241 frames in ~10 s), slower than the log's time base needs, within the sandbox.
"$A" --scene "$T_DIR/s.ini" --iface "$IF" --report "$T_DIR/replay.json" --quiet --idle 5 \
  >"$T_DIR/replay.txt" 2>&1 &
an=$!
sleep 1
canplayer -I "$T_DIR/s.log" -g 1 -t "$IF=$IF"
cp_st=$?
wait "$an"
an_st=$?
cat "$T_DIR/replay.txt"
check "canplayer replayed the log (exit $cp_st)" [ "$cp_st" -eq 0 ]
check "live analysis of the replay: exit 0 (got $an_st)" [ "$an_st" -eq 0 ]
same=$(python3 - "$T_DIR/offline.json" "$T_DIR/replay.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
keys = ("frames", "lost_samples", "crc_errors", "duplicates", "avar", "terms")
print(all(x[k] == y[k] for x, y in zip(a["gyros"], b["gyros"]) for k in keys)
      and a["bus"]["end_of_run"] == b["bus"]["end_of_run"] == True)
PY
)
check "replayed live = offline: frames, losses, AVAR and terms identical" [ "$same" = True ]

# 2. cangen sends 1000 frames on other ids while the simulator runs (-I 0x300: fixed id,
#    -L 8, -g 2 ms, -n 1000); the analyzer counts them as foreign, the gyros are intact.
"$A" --scene "$T_DIR/s.ini" --iface "$IF" --report "$T_DIR/foreign.json" --quiet \
  >"$T_DIR/foreign.txt" 2>&1 &
an=$!
sleep 1
cangen "$IF" -I 300 -L 8 -D i -g 2 -n 1000 &
cg=$!
"$BIN/gyro-sim" "$T_DIR/s.ini" --iface "$IF" --speed 4 --quiet
sim_st=$?
wait "$cg"
cg_st=$?
wait "$an"
an_st=$?
check "gyro-sim beside cangen: exit 0 (got $sim_st), cangen exit $cg_st" \
  [ "$sim_st" -eq 0 -a "$cg_st" -eq 0 ]
check "analysis beside cangen: exit 0 (got $an_st)" [ "$an_st" -eq 0 ]
if [ -s "$T_DIR/foreign.json" ]; then
  fr=$(json "$T_DIR/foreign.json" "r['bus']['foreign_frames']")
  check "cangen's frames counted as foreign: $fr of 1000 (cangen finished first)" [ "$fr" -eq 1000 ]
  same=$(python3 - "$T_DIR/offline.json" "$T_DIR/foreign.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
print(all(x[k] == y[k] for x, y in zip(a["gyros"], b["gyros"])
          for k in ("frames", "lost_samples", "crc_errors", "bad_frames", "avar", "terms")))
PY
)
  check "foreign traffic changed nothing in the gyros' analysis" [ "$same" = True ]
else
  not_ok "the analyzer beside cangen wrote no report"
fi

# 3. log2asc converts gyro-sim's log: a header and one line per frame.
log2asc -I "$T_DIR/s.log" -O "$T_DIR/s.asc" "$IF"
st=$?
check "log2asc accepts the log (exit $st)" [ "$st" -eq 0 ]
n=$(grep -cE '^ *[0-9]+\.[0-9]+ +1 +25[01] +Rx +d 8 ' "$T_DIR/s.asc")
check "log2asc wrote 10240 gyro frames as ASC data lines (got $n)" [ "$n" -eq 10240 ]
check "log2asc: the end-of-run frame too" grep -qE '^ *[0-9.]+ +1 +24F +Rx +d 8 45 02 00 14 00 00 00' "$T_DIR/s.asc"

summary test_interop

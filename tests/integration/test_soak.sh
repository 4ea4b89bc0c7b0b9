#!/bin/bash
# test_soak.sh - the soak test (issue 6.2): three gyros over real SocketCAN (vcan0) for
# at least GB_SOAK_S seconds of wall time (default 600; make test runs 60), paced at
# GB_SOAK_SPEED times real time (default 4: three gyros at 256 Hz = 3072 frames/s
# nominal). In the one-CPU sandbox on a loaded host the sender cannot keep that pace (it
# then sends flat out, the highest rate the bench produces; the run takes longer than
# GB_SOAK_S, never less) and the analyzer keeps up with it: the frame rate achieved is
# printed (docs/testing.md, "Soak"). Nothing may be
# lost: every gyro has every sample the end-of-run frame counts, no sequence gap, and the
# socket's SO_MEMINFO drop counter is 0 - the two accounts agree. The analyzer's peak RSS
# and bytes per sample (JSON "resources") are printed.
# Run inside vcan-setup:  ./vcan-setup --auto vcan0 -- tests/integration/test_soak.sh
# Asserts counts; the rate is a setting, never a measured pass condition.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
IF=${GB_IFACE:-vcan0}
BIN=${GB_BIN:-bin}
SOAK_S=${GB_SOAK_S:-600}
SPEED=${GB_SOAK_SPEED:-4}
RATE=256
# scene seconds = wall seconds x speed; samples per gyro = scene seconds x rate
SCENE_S=$((SOAK_S * SPEED))
SAMPLES=$((SCENE_S * RATE))
cat >"$T_DIR/soak.ini" <<INI
[scene]
name     = soak
rate     = $RATE Hz
duration = $SCENE_S s
seed     = 7
[gyro X]
can_id   = 0x250
N        = 0.05 deg/sqrt(s)
[gyro Y]
can_id   = 0x251
N        = 0.04 deg/sqrt(s)
[gyro Z]
can_id   = 0x252
N        = 0.06 deg/sqrt(s)
INI
echo "soak: $SOAK_S s at --speed $SPEED: 3 gyros x $RATE Hz x $SPEED = $((3 * RATE * SPEED)) frames/s, $SAMPLES samples per gyro"
"$BIN/gyro-analyze" --scene "$T_DIR/soak.ini" --iface "$IF" --report "$T_DIR/soak.json" \
  --bootstrap 20 --idle 10 >"$T_DIR/soak.txt" 2>"$T_DIR/err.txt" &
an=$!
sleep 1
start=$(date +%s)
"$BIN/gyro-sim" "$T_DIR/soak.ini" --iface "$IF" --speed "$SPEED" --quiet
sim_st=$?
end=$(date +%s)
wait "$an"
st=$?
cat "$T_DIR/err.txt"
grep -E "^(bus|resources|gyro|verdict)" "$T_DIR/soak.txt"
wall=$((end - start))
echo "soak: the simulator sent for $wall s of wall time:" \
  "$(((3 * SAMPLES + 1) / (wall > 0 ? wall : 1))) frames/s achieved"
check "soak: the simulator finished (exit $sim_st)" [ "$sim_st" -eq 0 ]
check "soak: the analyzer finished with a verdict (exit $st)" [ "$st" -le 1 ]
check "soak: the end-of-run frame counts $SAMPLES samples per gyro" \
  [ "$(json "$T_DIR/soak.json" 'r["bus"]["end_of_run"] and r["bus"]["end_samples"]')" = "$SAMPLES" ]
check "soak: every gyro has all $SAMPLES frames, none lost, no duplicate" \
  [ "$(json "$T_DIR/soak.json" "all(g['frames'] == $SAMPLES and g['lost_samples'] == 0 and g['duplicates'] == 0 for g in r['gyros'])")" = True ]
check "soak: SO_MEMINFO drops 0 (agrees with the sequence counters)" \
  [ "$(json "$T_DIR/soak.json" 'r["bus"]["socket_drops"]')" = 0 ]
check "soak: resources reported (peak RSS, bytes per sample)" \
  [ "$(json "$T_DIR/soak.json" 'r["resources"]["peak_rss_kib"] > 0 and r["resources"]["bytes_per_sample"] > 0')" = True ]
echo "soak: peak RSS $(json "$T_DIR/soak.json" 'r["resources"]["peak_rss_kib"]') KiB," \
  "$(json "$T_DIR/soak.json" '"%.2f" % r["resources"]["bytes_per_sample"]') bytes per sample"
summary test_soak

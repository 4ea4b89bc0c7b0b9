#!/bin/bash
# test_faults.sh - faults on the bus (gyro-sim --fault, sim/fault.h) over real SocketCAN
# (vcan0): for each fault the live analyzer counts exactly what gyro-sim says it
# injected, its Allan variance equals the log-path analysis of the same faults (same
# seed: the same frames), no duplicated, corrupted or stuck sample reaches the estimator
# (the AVAR equals the clean run's, or the clean log's without the faulted frames), gaps
# are excluded (the m = 1 cluster count is the number of adjacent pairs received), the
# verdict is pass or unidentifiable (never fail), nothing hangs (timeouts). Then the
# interface set down/up and deleted mid-capture. Run inside vcan-setup:
#   ./vcan-setup --auto vcan0 -- tests/integration/test_faults.sh
# Asserts counts and exit codes; never timing.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
IF=${GB_IFACE:-vcan0}
BIN=${GB_BIN:-bin}
TMO=180 # s, per program: a hang fails the check instead of the whole run

# One gyro of config/quick.ini (N and K), 2 min at 256 SPS: 30720 reads.
printf '[scene]\nrate = 256 Hz\nduration = 120 s\nseed = 1\n[gyro X]\ncan_id = 0x250\nrange = 320 deg/s\nN = 0.05 deg/sqrt(s)\nK = 0.1 deg/s/sqrt(s)\n' >"$T_DIR/f.ini"
READS=30720

# injected NAME FILE: gyro-sim's count NAME from its "faults injected:" line.
injected() { sed -n "s/.*faults injected:.*[ ,]$1 \([0-9]*\).*/\1/p" "$2"; }
# g FILE KEY: gyro 0's KEY in a report.
g() { json "$1" "r['gyros'][0]['$2']"; }

# live NAME SPEC: the analyzer on $IF, gyro-sim --fast with SPEC; then the log path.
live() {
  local n=$1 spec=$2
  timeout $TMO "$BIN/gyro-analyze" --scene "$T_DIR/f.ini" --iface "$IF" --idle 3 \
    --start-timeout 30 --bootstrap 50 --report "$T_DIR/$n.json" --avar-out "$T_DIR/$n.avar" \
    --quiet 2>"$T_DIR/$n.an" &
  local apid=$!
  sleep 1
  timeout $TMO "$BIN/gyro-sim" "$T_DIR/f.ini" --iface "$IF" --fast --fault "$spec" \
    2>"$T_DIR/$n.sim"
  local sst=$?
  wait $apid
  AST=$?
  check "$n: gyro-sim exit 0 (got $sst)" [ "$sst" -eq 0 ]
  timeout $TMO "$BIN/gyro-sim" "$T_DIR/f.ini" --out "$T_DIR/$n.log" --t0 1000 --fault "$spec" \
    --quiet
  timeout $TMO "$BIN/gyro-analyze" --scene "$T_DIR/f.ini" --log "$T_DIR/$n.log" --bootstrap 50 \
    --report "$T_DIR/$n.off.json" --avar-out "$T_DIR/$n.off.avar" --quiet
  check "$n: live AVAR equals the log path's (same faults, same seed)" \
    cmp -s "$T_DIR/$n.avar" "$T_DIR/$n.off.avar"
  local v
  v=$(json "$T_DIR/$n.json" 'r["verdict"]')
  check "$n: exit 0 or 1 (got $AST), verdict pass or unidentifiable (got $v)" \
    [ "$AST" -le 1 -a \( "$v" = pass -o "$v" = unidentifiable \) ]
  grep "faults injected" "$T_DIR/$n.sim"
}

# pairs LOG: adjacent reads both received (the log's timestamps are t0 + k / 256 s).
pairs() {
  python3 - "$1" <<'PY'
import sys
ks = set()
for line in open(sys.argv[1]):
    f = line.split()
    if len(f) == 3 and f[2].startswith("250#"):
        ks.add(round((float(f[0].strip("()")) - 1000) * 256))
print(sum(1 for k in ks if k + 1 in ks))
PY
}
# m1 AVAR: the m = 1 cluster count.
m1() { awk -F, '$3 == 1 { print $4 }' "$1"; }

# without LOG REF OUT: REF's lines but those whose frame LOG has changed (corrupted,
# stuck) or put out of place (a raw frame one counter step behind the previous one: late,
# dropped by the analyzer). Frames are matched with their slot k = (t - 1000) 256, one
# slot of slack (the frame a reordering sent early keeps its place in the record); the
# payload alone is not unique (the counter wraps every 256 samples).
without() {
  python3 - "$1" "$2" "$3" <<'PY'
import sys
def rows(p):
    out = []
    for l in open(p):
        if l.startswith("("):
            f = l.split()
            out.append((round((float(f[0].strip("()")) - 1000) * 256), f[2], l))
    return out
fault, ref = rows(sys.argv[1]), rows(sys.argv[2])
have, prev = set(), None
for k, fr, _ in fault:
    if fr.startswith("250#"):
        s = int(fr[16:18], 16)
        late = prev is not None and (prev - s) & 0xFF == 1
        prev = s
        if late:
            continue
    have.add((k, fr))
with open(sys.argv[3], "w") as o:
    for k, fr, l in ref:
        if (k, fr) in have or (k - 1, fr) in have:
            o.write(l)
PY
}
# same_as_clean_without NAME: NAME's AVAR equals the clean log's without its faulted frames.
same_as_clean_without() {
  without "$T_DIR/$1.log" "$T_DIR/clean.log" "$T_DIR/$1.ref.log"
  "$BIN/gyro-analyze" --scene "$T_DIR/f.ini" --log "$T_DIR/$1.ref.log" --bootstrap 50 \
    --avar-out "$T_DIR/$1.ref.avar" --quiet
  check "$1: AVAR equals the clean log's without the faulted frames" \
    cmp -s "$T_DIR/$1.avar" "$T_DIR/$1.ref.avar"
}

# 0. The clean run, the reference for the faults that must leave the samples alone.
live clean "drop=0"
check "clean: 30720 frames, none lost" \
  [ "$(g "$T_DIR/clean.json" frames)" -eq $READS -a "$(g "$T_DIR/clean.json" lost_samples)" -eq 0 ]

# 1. drop: each dropped frame is one lost sample; the gaps are excluded, not filled.
live drop "drop=0.0005"
d=$(injected dropped "$T_DIR/drop.sim")
check "drop: lost = dropped ($(g "$T_DIR/drop.json" lost_samples) vs $d > 0)" \
  [ "$d" -gt 0 -a "$(g "$T_DIR/drop.json" lost_samples)" -eq "$d" ]
check "drop: frames + lost = $READS samples" \
  [ $(($(g "$T_DIR/drop.json" frames) + d)) -eq $READS -a "$(g "$T_DIR/drop.json" samples)" -eq $READS ]
check "drop: m = 1 clusters = adjacent pairs received ($(m1 "$T_DIR/drop.avar") vs $(pairs "$T_DIR/drop.log"))" \
  [ "$(m1 "$T_DIR/drop.avar")" -eq "$(pairs "$T_DIR/drop.log")" ]

# 2. burst of 256: invisible to the 8-bit counter, counted by the end-of-run frame.
live burst "burst=256@5000"
check "burst: lost = 256 (got $(g "$T_DIR/burst.json" lost_samples)), by the end-of-run count" \
  [ "$(g "$T_DIR/burst.json" lost_samples)" -eq 256 -a "$(json "$T_DIR/burst.json" 'r["bus"]["end_samples"]')" -eq $READS ]

# 3. dup: counted and dropped: the AVAR is the clean run's, byte for byte.
live dup "dup=0.01"
d=$(injected duplicated "$T_DIR/dup.sim")
check "dup: duplicates = $d > 0, none lost" \
  [ "$d" -gt 0 -a "$(g "$T_DIR/dup.json" duplicates)" -eq "$d" -a "$(g "$T_DIR/dup.json" lost_samples)" -eq 0 ]
check "dup: AVAR equals the clean run's" cmp -s "$T_DIR/dup.avar" "$T_DIR/clean.avar"

# 4. reorder: a late frame is one lost and one duplicate, never a sample out of place.
timeout $TMO "$BIN/gyro-sim" "$T_DIR/f.ini" --out "$T_DIR/clean.log" --t0 1000 --quiet
live reorder "reorder=0.0005"
d=$(injected reordered "$T_DIR/reorder.sim")
check "reorder: lost = duplicates = reordered = $d > 0" \
  [ "$d" -gt 0 -a "$(g "$T_DIR/reorder.json" lost_samples)" -eq "$d" -a "$(g "$T_DIR/reorder.json" duplicates)" -eq "$d" ]
same_as_clean_without reorder

# 5. corrupt: CRC errors, each one lost sample.
live corrupt "corrupt=0.0005"
d=$(injected corrupted "$T_DIR/corrupt.sim")
check "corrupt: crc_errors = lost = corrupted = $d > 0" \
  [ "$d" -gt 0 -a "$(g "$T_DIR/corrupt.json" crc_errors)" -eq "$d" -a "$(g "$T_DIR/corrupt.json" lost_samples)" -eq "$d" ]
same_as_clean_without corrupt

# 6. stuck: 50 repeats with ND = 0 are stale (dropped), their samples lost.
live stuck "stuck=X@1000+50"
check "stuck: stale = lost = 50 (got $(g "$T_DIR/stuck.json" stale), $(g "$T_DIR/stuck.json" lost_samples))" \
  [ "$(g "$T_DIR/stuck.json" stale)" -eq 50 -a "$(g "$T_DIR/stuck.json" lost_samples)" -eq 50 ]
same_as_clean_without stuck

# 7. error frames and foreign frames: counted on the bus, the samples untouched.
live other "errframes=7,foreign=0.01"
d=$(injected foreign "$T_DIR/other.sim")
check "errframes: error_frames = 7 (got $(json "$T_DIR/other.json" 'r["bus"]["error_frames"]'))" \
  [ "$(json "$T_DIR/other.json" 'r["bus"]["error_frames"]')" -eq 7 ]
check "foreign: foreign_frames = $d > 0" \
  [ "$d" -gt 0 -a "$(json "$T_DIR/other.json" 'r["bus"]["foreign_frames"]')" -eq "$d" ]
check "errframes, foreign: AVAR equals the clean run's" cmp -s "$T_DIR/other.avar" "$T_DIR/clean.avar"

# 8. The interface set down and up mid-capture (a paced run of 20 s at x2: 10 s).
# mid_run NAME ACTION...: analyzer and paced sender on $IF, ACTION 3 s in; SST, AST.
printf '[scene]\nrate = 256 Hz\nduration = 20 s\nseed = 1\n[gyro X]\nN = 0.05 deg/sqrt(s)\n' >"$T_DIR/s.ini"
mid_run() {
  local n=$1
  shift
  timeout 60 "$BIN/gyro-analyze" --scene "$T_DIR/s.ini" --iface "$IF" --idle 3 \
    --report "$T_DIR/$n.json" --quiet 2>"$T_DIR/$n.an" &
  local apid=$!
  sleep 1
  timeout 60 "$BIN/gyro-sim" "$T_DIR/s.ini" --iface "$IF" --speed 2 2>"$T_DIR/$n.sim" &
  local spid=$!
  sleep 3
  "$@"
  wait $spid
  SST=$?
  wait $apid
  AST=$?
  cat "$T_DIR/$n.sim" "$T_DIR/$n.an"
}
down_up() {
  ip link set "$IF" down
  sleep 1
  ip link set "$IF" up
}
if [ "$(id -u)" -eq 0 ]; then
  mid_run down down_up
  check "down/up: gyro-sim ends, no hang (exit $SST, not 124)" [ "$SST" -ne 124 ]
  check "down/up: gyro-analyze ends, no hang (exit $AST, not 124)" [ "$AST" -ne 124 ]
  check "down/up: a report of what was received" [ -s "$T_DIR/down.json" ]

  # 9. The interface deleted mid-capture: exit 3 with a message, the report still written.
  mid_run del ip link del "$IF"
  check "deleted: gyro-sim exits 3 (got $SST)" [ "$SST" -eq 3 ]
  check "deleted: gyro-analyze exits 3 (got $AST)" [ "$AST" -eq 3 ]
  check "deleted: the message names $IF" grep -q "$IF: capture failed" "$T_DIR/del.an"
  check "deleted: a report from what was received (frames > 0)" \
    [ "$(g "$T_DIR/del.json" frames)" -gt 0 ]
  ip link add dev "$IF" type vcan && ip link set up "$IF"
else
  echo "# skipped: interface down/up and delete need root (the sandbox has it)"
fi

summary test_faults

#!/bin/bash
# test_unseen.sh - what a log cannot say by itself is said (issue 13): a J1939 capture
# analyzed with a --speed it was not sent at, a capture cut before its end-of-run frame,
# timestamps going backwards or jumping by years, a Vector ASC log given as --log, and a
# scene that does not match the bus: frames of another format on a gyro's id, ARI frames
# from another source address, CAN FD frames on a raw gyro's id.
# Host only (logs written by gyro-sim --out). Asserts counts and messages, never timing.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}

# 1. J1939, 1 minute, real-time stamps (gyro-sim --out: 10 ms apart), the last 100 ARI and
#    the end-of-run frame cut: analyzed with --speed 30 (0.33 ms assumed) every frame was a
#    gap on main (lost beyond the 6000 samples the scene holds). The frames' own period is
#    used and said; the shortfall is named.
sed -e 's|^duration = 30 min.*|duration = 1 min|' -e '/^B  *=/d' config/ecu-j1939.ini \
  >"$T_DIR/j.ini"
"$BIN/gyro-sim" "$T_DIR/j.ini" --out "$T_DIR/j.log" --quiet --t0 1700000000
head -n -101 "$T_DIR/j.log" >"$T_DIR/jcut.log"
"$BIN/gyro-analyze" --scene "$T_DIR/j.ini" --log "$T_DIR/jcut.log" --speed 30 --bootstrap 20 \
  --report "$T_DIR/j.json" >"$T_DIR/j.txt" 2>&1
st=$?
check "J1939 --speed 30 on a 10 ms log: exit 0 (got $st)" [ "$st" -eq 0 ]
check "J1939 --speed 30: no gyro loses more than the scene holds" \
  [ "$(json "$T_DIR/j.json" 'all(g["lost_samples"] <= 6000 for g in r["gyros"])')" = True ]
check "J1939 --speed 30: 0 lost (the frames' period, 10 ms, is used)" \
  [ "$(json "$T_DIR/j.json" '[g["lost_samples"] for g in r["gyros"]]')" = "[0, 0, 0]" ]
check "J1939 --speed 30: the report says which period judged the losses" \
  grep -qF "gyro pitch: the ARI frames came every 10 ms (median of the first 32), not the 0.3333 ms assumed" "$T_DIR/j.txt"
check "J1939 cut: 'end of run not seen, 100 short' (text)" \
  grep -qF "note: gyro yaw: end of run not seen, 100 short (5900 of the scene's 6000" "$T_DIR/j.txt"
check "J1939 cut: the notes in the JSON report" \
  [ "$(json "$T_DIR/j.json" 'sum("100 short" in n for n in r["bus"]["notes"])')" = 3 ]
# the same log at its own speed (the default): no period note, the shortfall still said
"$BIN/gyro-analyze" --scene "$T_DIR/j.ini" --log "$T_DIR/jcut.log" --bootstrap 20 \
  >"$T_DIR/j1.txt" 2>&1
check "J1939 at its own speed: no period note, the shortfall said" \
  eval '! grep -q "ARI frames came every" "$T_DIR/j1.txt" && grep -qF "100 short" "$T_DIR/j1.txt"'

# 2. Timestamps backwards (line 50, so line 51 jumps back ahead) and years ahead (line 80,
#    so line 81 goes back) in a quick.ini log: warned on stderr and in the report, with the
#    first place of each.
"$BIN/gyro-sim" config/quick.ini --out "$T_DIR/q.log" --quiet --t0 1700000000
awk 'NR == 50 { sub(/^\(1700000000/, "(1690000000") } NR == 80 { sub(/^\(1700000000/, "(1900000000") } { print }' \
  "$T_DIR/q.log" >"$T_DIR/qt.log"
check "the edited log differs" fails cmp -s "$T_DIR/q.log" "$T_DIR/qt.log"
"$BIN/gyro-analyze" --scene config/quick.ini --log "$T_DIR/qt.log" --bootstrap 20 \
  --report "$T_DIR/qt.json" >"$T_DIR/qt.txt" 2>"$T_DIR/qt.err"
check "timestamps: stderr warns, backwards twice, first at line 50" \
  grep -qF "timestamps go backwards 2 times (first at $T_DIR/qt.log:50)" "$T_DIR/qt.err"
check "timestamps: the jumps named, first at line 51" \
  grep -qF "jump forward by more than a day 2 times (first at $T_DIR/qt.log:51)" "$T_DIR/qt.err"
check "timestamps: the note in the text report" grep -qF "note: $T_DIR/qt.log: the timestamps go backwards" "$T_DIR/qt.txt"
check "timestamps: the note in the JSON report" \
  [ "$(json "$T_DIR/qt.json" 'sum("timestamps go backwards" in n for n in r["bus"]["notes"])')" = 1 ]
"$BIN/gyro-analyze" --scene config/quick.ini --log "$T_DIR/q.log" --bootstrap 20 >/dev/null \
  2>"$T_DIR/q.err"
check "timestamps: an intact log gives no warning" fails grep -q "timestamps" "$T_DIR/q.err"

# 3. A Vector ASC log: named, the conversion said, exit 2.
printf 'date Mon Jan 1 10:00:00.000 am 2024\nbase hex  timestamps absolute\n   0.001000 1  250             Rx   d 8 00 00 00 00 00 00 00 00\n' >"$T_DIR/v.asc"
"$BIN/gyro-analyze" --scene config/quick.ini --log "$T_DIR/v.asc" >"$T_DIR/v.txt" 2>&1
st=$?
check "ASC log: exit 2, named, asc2log suggested" \
  exited_saying "$st" 2 "$T_DIR/v.txt" "$T_DIR/v.asc:1: a Vector ASC log"
check "ASC log: the conversion command" grep -qF "asc2log -I $T_DIR/v.asc -O FILE.log" "$T_DIR/v.txt"

# 4. A scene that does not match the log: the scene's X on 0x18F, the log's 0x250 frames
#    moved there (every CRC fails: the CRC covers the id); the J1939 scene's j1939_sa 0x81
#    for a log from 0x80; X's frames sent as CAN FD (##) frames. Each hint on stderr, in
#    the text report and in the JSON notes.
# mismatch SCENE LOG NAME: analyze, the report in NAME.json, .txt, .err; the status in st
mismatch() {
  "$BIN/gyro-analyze" --scene "$1" --log "$2" --bootstrap 20 --report "$T_DIR/$3.json" \
    >"$T_DIR/$3.txt" 2>"$T_DIR/$3.err"
  st=$?
}
sed 's/^can_id   = 0x250/can_id   = 0x18F/' config/quick.ini >"$T_DIR/x18f.ini"
sed 's/ 250#/ 18F#/' "$T_DIR/q.log" >"$T_DIR/q18f.log"
mismatch "$T_DIR/x18f.ini" "$T_DIR/q18f.log" c
check "CRC on 0x18F: exit 3, 'does not carry the raw-mirror format' on stderr (got $st)" \
  exited_saying "$st" 3 "$T_DIR/c.err" "gyro X: no frames received: 0x18F does not carry the raw-mirror format: 30720 of its 30720 frames failed the CRC (30720)"
check "CRC on 0x18F: the note in the text report" \
  grep -qF "note: 0x18F does not carry the raw-mirror format" "$T_DIR/c.txt"
check "CRC on 0x18F: the note in the JSON report, gyro Y analyzed" \
  [ "$(json "$T_DIR/c.json" '(sum("0x18F does not carry" in n for n in r["bus"]["notes"]), r["gyros"][1]["error"])')" = "(1, None)" ]
sed 's/^j1939_sa   = 0x80/j1939_sa   = 0x81/' "$T_DIR/j.ini" >"$T_DIR/j81.ini"
mismatch "$T_DIR/j81.ini" "$T_DIR/jcut.log" sa
check "ARI from 0x80, scene 0x81: exit 3, 'set j1939_sa = 0x80?' per gyro (got $st)" \
  exited_saying "$st" 3 "$T_DIR/sa.err" "gyro yaw: no frames received: ARI frames seen from source address 0x80 (5900 frames, id 0x0CF02A80): set j1939_sa = 0x80?"
check "ARI source address: one note in the JSON report" \
  [ "$(json "$T_DIR/sa.json" 'sum("set j1939_sa = 0x80?" in n for n in r["bus"]["notes"])')" = 1 ]
awk '{ if ($3 ~ /^250#/) sub(/#/, "##0", $3); print }' "$T_DIR/q.log" >"$T_DIR/qfd.log"
mismatch config/quick.ini "$T_DIR/qfd.log" fd
cat "$T_DIR/fd.err" >>"$T_DIR/fd.txt"
check "CAN FD frames on raw 0x250: 'format = fd-batch?'" \
  grep -qF "note: gyro X: 30720 CAN FD frames on its id 0x250, where the scene expects classic raw-mirror frames: format = fd-batch?" "$T_DIR/fd.txt"
check "CAN FD frames on raw 0x250: the hint in gyro X's error" \
  grep -qF "gyro X: no frames received: 30720 CAN FD frames on its id 0x250" "$T_DIR/fd.txt"
check "an intact log has no format hint" fails grep -q "does not carry\|j1939_sa =\|fd-batch?" "$T_DIR/qt.txt"

summary unseen

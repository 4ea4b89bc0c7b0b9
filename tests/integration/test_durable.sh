#!/bin/bash
# test_durable.sh - the live capture made durable, over real SocketCAN (vcan0):
#   - --save FILE writes every frame received in candump -L format (gyro, foreign, remote
#     frames); the saved log analyzed offline gives the live numbers; its frames are the
#     simulator's own log, frame for frame;
#   - an unwritable --save path is refused at once (exit 3); a full disk (a 64 KiB tmpfs,
#     else /dev/full) stops the capture with exit 3, a partial report and a log of whole
#     lines;
#   - SIGINT and SIGTERM stop the capture: exit 4, a report marked partial, a log that
#     offline gives the same frame counts; SIGKILL leaves a log of whole lines that is a
#     prefix of what was sent;
#   - the progress line: on a terminal (script -qc gives a pty), never in a pipe, not with
#     --quiet, forced by --progress.
# Run inside vcan-setup:  ./vcan-setup --auto vcan0 -- tests/integration/test_durable.sh
# Asserts counts and file contents; never timing.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
IF=${GB_IFACE:-vcan0}
BIN=${GB_BIN:-bin}
A="$BIN/gyro-analyze"
# Saved logs go to the sandbox's own tmpfs when there is one (hostfs writes are slow
# system calls in user-mode Linux); the directory is removed at the end.
SAVE_DIR="$T_DIR"
if [ "${VCAN_SETUP_MODE:-}" = sandbox ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then
  SAVE_DIR=$(mktemp -d /dev/shm/durable.XXXXXX)
  trap 'rm -rf "$T_DIR" "$SAVE_DIR"; [ -n "${SMALL:-}" ] && umount "$SMALL" 2>/dev/null' EXIT
fi

# whole_lines FILE: every line is a candump -L line of $IF and the file ends with '\n'.
whole_lines() {
  [ -s "$1" ] && [ "$(tail -c 1 "$1" | od -An -c | tr -d ' ')" = '\n' ] &&
    ! grep -Evq "^\([0-9]{10}\.[0-9]{6}\) $IF ([0-9A-F]{3}|[0-9A-F]{8})#(R[0-8]?|([0-9A-F]{2})*)$" "$1"
}

# same_counts LIVE.json OFFLINE.json KEYS...: the gyros agree on these keys.
same_counts() {
  python3 - "$@" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
keys = sys.argv[3:]
ok = len(a["gyros"]) == len(b["gyros"]) and all(
    x[k] == y[k] for x, y in zip(a["gyros"], b["gyros"]) for k in keys)
print(ok)
PY
}

# A 20 s two-gyro scene: 2 x 5120 frames and the end-of-run frame.
cat >"$T_DIR/s.ini" <<'INI'
[scene]
name     = durable
rate     = 256 Hz
duration = 20 s
seed     = 5
[gyro X]
can_id   = 0x250
N        = 0.05 deg/sqrt(s)
[gyro Y]
can_id   = 0x251
N        = 0.04 deg/sqrt(s)
INI
sed 's/^duration = 20 s/duration = 30 min/' "$T_DIR/s.ini" >"$T_DIR/long.ini"
"$BIN/gyro-sim" "$T_DIR/s.ini" --out "$T_DIR/sim.log" --log-iface "$IF" --quiet

# 1. --save: live = offline, and the saved frames are the simulator's, plus the foreign
#    and remote frames cansend put on the bus before the run.
"$A" --scene "$T_DIR/s.ini" --iface "$IF" --save "$SAVE_DIR/save.log" --report "$T_DIR/live.json" \
  --bootstrap 50 >"$T_DIR/live.txt" 2>&1 &
an=$!
sleep 1
cansend "$IF" 123#R
cansend "$IF" 1ABCDE00#DEADBEEF
"$BIN/gyro-sim" "$T_DIR/s.ini" --iface "$IF" --speed 2 --quiet
wait "$an"
st=$?
cat "$T_DIR/live.txt"
check "--save live capture: exit 0 (got $st)" [ "$st" -eq 0 ]
check "--save: every line candump -L (10+6 digit time, $IF, frame), ends with a newline" \
  whole_lines "$SAVE_DIR/save.log"
check "--save: the remote and the 29-bit foreign frame are saved" \
  [ "$(grep -c -e ' 123#R$' -e ' 1ABCDE00#DEADBEEF$' "$SAVE_DIR/save.log")" -eq 2 ]
check "--save: the gyro frames are the simulator's log, frame for frame (end-of-run too)" \
  cmp -s <(grep -v -e ' 123#R$' -e ' 1ABCDE00#' "$SAVE_DIR/save.log" | cut -d' ' -f3) \
  <(cut -d' ' -f3 "$T_DIR/sim.log")
check "--save: the message counts the saved frames (10243)" grep -q "10243 frames saved" "$T_DIR/live.txt"
"$A" --scene "$T_DIR/s.ini" --log "$SAVE_DIR/save.log" --report "$T_DIR/off.json" --bootstrap 50 \
  --quiet
check "saved log offline: exit 0 (got $?)" [ $? -eq 0 ]
check "saved log offline = live: frames, losses, AVAR, terms" \
  [ "$(same_counts "$T_DIR/live.json" "$T_DIR/off.json" frames lost_samples crc_errors avar terms)" = True ]
check "saved log offline = live: foreign 1, remote 1" \
  [ "$(json "$T_DIR/off.json" '(r["bus"]["foreign_frames"], r["bus"]["remote_frames"])')" = "$(json "$T_DIR/live.json" '(r["bus"]["foreign_frames"], r["bus"]["remote_frames"])')" ]
check "live report: not partial, resources reported" \
  [ "$(json "$T_DIR/live.json" 'r["partial"] is False and r["partial_reason"] is None and r["resources"]["peak_rss_kib"] > 0 and r["resources"]["bytes_per_sample"] > 0')" = True ]

# 2. An unwritable path: refused before the capture (no frame is waited for).
timeout 20 "$A" --scene "$T_DIR/s.ini" --iface "$IF" --save /nonexistent-dir/x.log --quiet \
  --start-timeout 60 2>"$T_DIR/err.txt"
st=$?
check "unwritable --save path: exit 3 at once (got $st)" [ "$st" -eq 3 ]
check "unwritable --save path: the message names it" grep -q "/nonexistent-dir/x.log" "$T_DIR/err.txt"

# 3. A full disk: a 64 KiB tmpfs (about 1300 lines), else /dev/full.
SMALL="$T_DIR/small"
mkdir -p "$SMALL"
if mount -t tmpfs -o size=64k tmpfs "$SMALL" 2>/dev/null; then
  full="$SMALL/save.log"
else
  SMALL=""
  full=/dev/full
fi
"$A" --scene "$T_DIR/s.ini" --iface "$IF" --save "$full" --report "$T_DIR/full.json" \
  --bootstrap 20 >"$T_DIR/full.txt" 2>"$T_DIR/err.txt" &
an=$!
sleep 1
"$BIN/gyro-sim" "$T_DIR/s.ini" --iface "$IF" --speed 4 --quiet
wait "$an"
st=$?
cat "$T_DIR/err.txt"
check "full disk ($full): exit 3 (got $st)" [ "$st" -eq 3 ]
check "full disk: the message names the file and says why" \
  grep -q "$full: cannot write the saved capture: No space left on device" "$T_DIR/err.txt"
check "full disk: the capture stopped early, ended by save failed" grep -q "ended by save failed" "$T_DIR/err.txt"
check "full disk: the report was written, partial (save failed)" \
  [ "$(json "$T_DIR/full.json" 'r["partial"] is True and r["partial_reason"] == "save failed" and 0 < r["gyros"][0]["frames"] < 5120')" = True ]
if [ -n "$SMALL" ]; then
  check "full disk: the log holds whole lines only (cut back to the last whole batch)" whole_lines "$full"
  "$A" --scene "$T_DIR/s.ini" --log "$full" --quiet --bootstrap 20 2>"$T_DIR/err.txt"
  st=$?
  check "full disk: the log reads offline without a cut line (exit $st)" \
    [ "$st" -ne 2 -a "$st" -ne 3 ]
  check "full disk: no cut-line warning" fails grep -q "cut" "$T_DIR/err.txt"
  umount "$SMALL"
  SMALL=""
else
  ok "full disk on /dev/full: nothing to read back (no tmpfs mount here)"
fi

# 4. SIGINT and SIGTERM: exit 4, a partial report, the log re-analyzable with the same
#    frame counts.
for sig in INT TERM; do
  rm -f "$SAVE_DIR/sig.log"
  "$A" --scene "$T_DIR/long.ini" --iface "$IF" --save "$SAVE_DIR/sig.log" \
    --report "$T_DIR/sig.json" --bootstrap 20 >"$T_DIR/sig.txt" 2>"$T_DIR/err.txt" &
  an=$!
  sleep 1
  "$BIN/gyro-sim" "$T_DIR/long.ini" --iface "$IF" --quiet &
  sim=$!
  for _ in $(seq 100); do
    [ "$(wc -l <"$SAVE_DIR/sig.log" 2>/dev/null || echo 0)" -ge 2000 ] && break
    sleep 0.2
  done
  kill -"$sig" "$an"
  wait "$an"
  st=$?
  kill "$sim" 2>/dev/null
  wait "$sim" 2>/dev/null
  cat "$T_DIR/err.txt"
  check "SIG$sig: exit 4 (got $st)" [ "$st" -eq 4 ]
  check "SIG$sig: JSON partial, reason SIG$sig" \
    [ "$(json "$T_DIR/sig.json" "r['partial'] is True and r['partial_reason'] == 'SIG$sig'")" = True ]
  check "SIG$sig: the text report says partial" grep -q "^partial: the capture was cut short (SIG$sig)" "$T_DIR/sig.txt"
  check "SIG$sig: the saved log is whole lines" whole_lines "$SAVE_DIR/sig.log"
  "$A" --scene "$T_DIR/long.ini" --log "$SAVE_DIR/sig.log" --report "$T_DIR/sigoff.json" \
    --bootstrap 20 --quiet
  check "SIG$sig: the saved log offline has the live frame and loss counts" \
    [ "$(same_counts "$T_DIR/sig.json" "$T_DIR/sigoff.json" frames lost_samples samples)" = True ]
done

# 5. SIGKILL: the log is complete up to the last batch written: whole lines, a prefix of
#    what the simulator sent, analyzable offline.
"$BIN/gyro-sim" "$T_DIR/long.ini" --out "$T_DIR/long.log" --log-iface "$IF" --quiet
rm -f "$SAVE_DIR/kill.log"
"$A" --scene "$T_DIR/long.ini" --iface "$IF" --save "$SAVE_DIR/kill.log" --quiet &
an=$!
sleep 1
"$BIN/gyro-sim" "$T_DIR/long.ini" --iface "$IF" --speed 4 --quiet &
sim=$!
for _ in $(seq 100); do
  [ "$(wc -l <"$SAVE_DIR/kill.log" 2>/dev/null || echo 0)" -ge 3000 ] && break
  sleep 0.2
done
kill -KILL "$an"
wait "$an" 2>/dev/null
kill "$sim" 2>/dev/null
wait "$sim" 2>/dev/null
n=$(wc -l <"$SAVE_DIR/kill.log")
check "SIGKILL: the log holds whole lines ($n)" whole_lines "$SAVE_DIR/kill.log"
check "SIGKILL: its frames are the first $n the simulator sent" \
  cmp -s <(cut -d' ' -f3 "$SAVE_DIR/kill.log") <(head -n "$n" "$T_DIR/long.log" | cut -d' ' -f3)
"$A" --scene "$T_DIR/long.ini" --log "$SAVE_DIR/kill.log" --report "$T_DIR/kill.json" \
  --bootstrap 20 --quiet 2>"$T_DIR/err.txt"
st=$?
check "SIGKILL: the log reads offline (exit $st, not 2 or 3)" [ "$st" -ne 2 -a "$st" -ne 3 ]
check "SIGKILL: offline, all $n frames read, none lost" \
  [ "$(json "$T_DIR/kill.json" "sum(g['frames'] for g in r['gyros']) == $n and all(g['lost_samples'] == 0 for g in r['gyros'])")" = True ]

# 6. The progress line: a pty (script -qc) shows it, a pipe does not, --quiet silences it,
#    --progress forces it.
progress_run() { # OUT ARGS...: a 20 s run with these extra analyzer arguments
  local out=$1
  shift
  "$@" >"$out" 2>&1 &
  local pid=$!
  sleep 1
  "$BIN/gyro-sim" "$T_DIR/s.ini" --iface "$IF" --speed 4 --quiet
  wait "$pid"
}
AR=(--scene "$T_DIR/s.ini" --iface "$IF" --bootstrap 20)
progress_run "$T_DIR/tty.txt" script -qfec "$A ${AR[*]}" /dev/null
check "progress on a terminal: '\\r' lines with frames, samples of 5120, lost, rate, times" \
  grep -aqE $'\rframes [0-9]+ \\| samples X [0-9]+ Y [0-9]+ of 5120 \\| lost [0-9]+ \\| [0-9]+ frames/s \\| elapsed [0-9]+:[0-9]{2} \\| remaining' "$T_DIR/tty.txt"
check "progress on a terminal: the last line counts all 10241 frames" \
  grep -aq $'\rframes 10241 | samples X 5120 Y 5120 of 5120' "$T_DIR/tty.txt"
progress_run "$T_DIR/ttyq.txt" script -qfec "$A ${AR[*]} --quiet" /dev/null
check "progress with --quiet on a terminal: none" fails grep -aq $'\rframes' "$T_DIR/ttyq.txt"
progress_run "$T_DIR/pipe.txt" "$A" "${AR[@]}"
check "progress in a pipe: none" fails grep -aq $'\rframes' "$T_DIR/pipe.txt"
progress_run "$T_DIR/forced.txt" "$A" "${AR[@]}" --progress --quiet
check "--progress in a pipe: shown" grep -aq $'\rframes 10241 | samples X 5120 Y 5120' "$T_DIR/forced.txt"

summary test_durable

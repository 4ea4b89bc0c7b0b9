#!/bin/bash
# test_hostile_files.sh - the hostile catalogue's files that are not text (issue 13), on the
# host: outputs onto devices, links, FIFOs, directories and missing directories; inputs
# that are FIFOs or endless devices, lines without end; SIGINT/SIGTERM in the long phases.
# Each case states the exit, the message (naming the path or option) and what must be
# left: a device node or FIFO still that (never replaced by a regular file), a link and
# its target untouched, nothing written that looks valid. Every case runs under a
# timeout (a FIFO that blocks open() is a 124) and a memory limit (/dev/zero read as one
# line grows without bound: the limit keeps main's failure from taking the machine).
# Device nodes are private (mknod in the scratch directory): a bug replaces those, never
# /dev/null. Without root (no mknod) the device cases are skipped, saying so.
#   tests/integration/test_hostile_files.sh
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}
TMO=20
D=$T_DIR

# A 20 s version of quick.ini, its log, a CSV record, a 120 MB tail of blank lines (about
# 2 s of reading on an idle machine, 17 ns a byte: the signal, sent at the reading's mark,
# lands while reading).
sed 's/^duration *=.*/duration = 20 s/' config/quick.ini >"$D/s.ini"
"$BIN/gyro-sim" "$D/s.ini" --out "$D/q.log" --quiet >/dev/null 2>&1 || not_ok "gyro-sim: the test log"
python3 - "$D" <<'PY'
import random, sys
d = sys.argv[1]
random.seed(1)
open(d + "/r.csv", "w").write("".join("%.6f\n" % random.gauss(0, 1) for _ in range(4096)))
open(d + "/blank", "w").write("\n" * (120 << 20))
open(d + "/long.csv", "w").write("0," + "1" * (10 << 20) + "\n")
PY
cat "$D/q.log" "$D/blank" >"$D/slow.log"
(echo 0.1; echo 0.2; cat "$D/blank") >"$D/slow.csv"
mkfifo "$D/fifo"
printf 'not a report\n' >"$D/target"
ln -s "$D/target" "$D/link"
DEV=0
mknod "$D/null" c 1 3 2>/dev/null && mknod "$D/full" c 1 7 2>/dev/null && DEV=1

# ana ARGS...: gyro-analyze on the test log with ARGS, status in $st, stderr in $D/err.
ana() {
  (ulimit -v 2000000; timeout $TMO "$BIN/gyro-analyze" --scene "$D/s.ini" --log "$D/q.log" \
    --quiet "$@" >/dev/null 2>"$D/err")
  st=$?
}
# said TEXT...: every TEXT is in $D/err and the message is printable.
said() {
  local t
  for t in "$@"; do grep -qF -- "$t" "$D/err" || return 1; done
  ! LC_ALL=C grep -q '[^[:print:]]' "$D/err"
}
# is KIND PATH: PATH is still a c (char device), p (FIFO), l (link), f (regular file).
is() {
  case $1 in
  c) [ -c "$2" ] ;; p) [ -p "$2" ] ;; l) [ -L "$2" ] ;; f) [ -f "$2" ] && [ ! -L "$2" ] ;;
  esac
}
# case_ok WHAT WANT CONDITION...: exit WANT and CONDITION, else the message shown.
case_ok() {
  local what=$1 want=$2
  shift 2
  if [ "$st" -eq "$want" ] && "$@"; then
    ok "$what: exit $st"
  else
    not_ok "$what: exit $st (want $want), '$(head -c 300 "$D/err" | tr -c '[:print:]\n' '?')'"
  fi
}
both() { "$1" "${@:2:2}" && "${@:4}"; } # both is-args... said-args: two conditions
untouched() { [ "$(cat "$D/target")" = "not a report" ] && is l "$D/link"; }

# ---- outputs -------------------------------------------------------------------------
if [ $DEV -eq 1 ]; then
  ana --report "$D/null"
  case_ok "--report onto a null device node: written in place, the node kept" 0 is c "$D/null"
  ana --report "$D/full"
  case_ok "--report onto a full device: the error named, the node kept" 3 \
    both is c "$D/full" said "$D/full" "No space left on device"
  ana --junit "$D/full"
  case_ok "--junit onto a full device: not exit 0" 3 \
    both is c "$D/full" said "$D/full" "JUnit" "No space left on device"
  ana --avar-out "$D/null" --report "$D/null"
  case_ok "--avar-out and --report onto the null node" 0 is c "$D/null"
  "$BIN/gyro-sim" "$D/s.ini" --out "$D/full" --quiet >/dev/null 2>"$D/err"
  st=$?
  case_ok "gyro-sim --out onto a full device: ENOSPC named" 3 \
    both is c "$D/full" said "$D/full" "No space left on device"
else
  for c in null full junit-full avar-null sim-full; do ok "device case $c # SKIP no mknod (not root)"; done
fi
ana --report "$D/link"
case_ok "--report onto a symbolic link: refused, link and target untouched" 3 \
  both untouched "" "" said "--report" "$D/link" "symbolic link"
ana --junit "$D/link"
case_ok "--junit onto a symbolic link: refused" 3 both untouched "" "" said "--junit" "symbolic link"
ana --decode-out "$D/link"
case_ok "--decode-out onto a symbolic link: refused" 3 both untouched "" "" said "symbolic link"
"$BIN/gyro-sim" "$D/s.ini" --out "$D/link" --quiet >/dev/null 2>"$D/err"
st=$?
case_ok "gyro-sim --out onto a symbolic link: refused, the target not overwritten" 3 \
  both untouched "" "" said "$D/link" "symbolic link"
"$BIN/gyro-sim" "$D/s.ini" --out "$D/sim.log" --truth "$D/link" --quiet >/dev/null 2>"$D/err"
st=$?
case_ok "gyro-sim --truth onto a symbolic link: refused" 3 both untouched "" "" said "symbolic link"
ln -s "$D/target" "$D/r.json.tmp"
ana --report "$D/r.json"
case_ok "--report whose PATH.tmp is a link: refused, nothing written through it" 3 \
  both untouched "" "" said "$D/r.json" "PATH.tmp exists"
[ -e "$D/r.json" ] && not_ok "--report with a linked PATH.tmp left $D/r.json"
rm -f "$D/r.json.tmp"
ana --report "$D/fifo"
case_ok "--report onto a FIFO without a reader: refused at once, the FIFO kept" 3 \
  both is p "$D/fifo" said "$D/fifo" "FIFO with no reader"
timeout $TMO cat "$D/fifo" >"$D/from_fifo" &
cat_pid=$!
ana --report "$D/fifo"
wait "$cat_pid"
case_ok "--report onto a FIFO with a reader: the report goes through it" 0 \
  both is p "$D/fifo" python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$D/from_fifo"
ana --junit "$D"
case_ok "--junit onto a directory: refused before the analysis" 3 said "--junit" "a directory"
ana --report "$D/nodir/r.json"
case_ok "--report into a missing directory: said before the analysis" 3 \
  said "--report" "$D/nodir/r.json" "does not exist" "before the analysis"
ana --plot "$D/nodir/figs"
case_ok "--plot into a missing parent: the directory named, not 'gnuplot not found'" 3 \
  both said "--plot" "does not exist" fails grep -q "gnuplot not found" "$D/err"
ana --avar-out "$D/nodir/a.csv" --report "$D/ok.json"
case_ok "--avar-out into a missing directory: no other output written first" 3 \
  both said "--avar-out" "" fails test -e "$D/ok.json"

# ---- inputs --------------------------------------------------------------------------
ana_in() { # ana_in ARGS...: gyro-analyze with ARGS only
  (ulimit -v 2000000; timeout $TMO "$BIN/gyro-analyze" --quiet "$@" >/dev/null 2>"$D/err")
  st=$?
}
ana_in --scene "$D/s.ini" --log "$D/fifo"
case_ok "--log a FIFO: refused, open() does not block" 3 said "$D/fifo" "a FIFO, not a regular file"
ana_in --scene "$D/s.ini" --log /dev/zero
case_ok "--log /dev/zero: refused, memory bounded" 3 said "/dev/zero" "a character device"
ana_in --csv "$D/fifo" --rate 100 --unit deg/s
case_ok "--csv a FIFO: refused" 3 said "$D/fifo" "a FIFO"
ana_in --raw "$D/fifo" --format s16 --rate 100 --unit LSB --lsb 0.07326
case_ok "--raw a FIFO: refused" 3 said "$D/fifo" "a FIFO"
ana_in --scene "$D/fifo" --log "$D/q.log"
case_ok "--scene a FIFO: refused" 2 said "$D/fifo" "a FIFO"
(ulimit -v 2000000; timeout $TMO "$BIN/gyro-sim" "$D/fifo" --out "$D/x.log" >/dev/null 2>"$D/err")
st=$?
case_ok "gyro-sim scene a FIFO: refused" 2 said "$D/fifo" "a FIFO"
for prof in "$D/fifo" /dev/zero "$D/long.csv"; do
  sed "s|^K .*|profile = file $prof|" "$D/s.ini" >"$D/p.ini"
  (ulimit -v 2000000; timeout $TMO "$BIN/gyro-sim" "$D/p.ini" --out "$D/x.log" >/dev/null 2>"$D/err")
  st=$?
  case $prof in
  */long.csv) case_ok "profile file with a 10 MB line: error at file:1" 2 said "$prof:1:" "line longer than" ;;
  *) case_ok "profile file $(basename "$prof"): refused" 2 said "$prof" "not a regular file" ;;
  esac
done
head -c 300000 /dev/zero | tr '\0' 'x' >"$D/xline.log"
ana_in --scene "$D/s.ini" --log "$D/q.log" --decode-out "$D/dec.txt"
st0=$st
ana_in --scene "$D/s.ini" --log "$D/xline.log" --decode-out "$D/dec2.txt"
case_ok "--decode-out of a log with a 300 kB line: error at file:1, no output" 3 \
  both said "$D/xline.log:1:" "longer than" fails test -e "$D/dec2.txt"
[ "$st0" -le 1 ] || not_ok "--decode-out of the good log: exit $st0"

# ---- signals -------------------------------------------------------------------------
# run_sig SIG PHASE ARGS...: gyro-analyze ARGS in the background, SIG as soon as it says
# PHASE began (GB_PHASE_MARKS, gyro-analyze.c: the mark comes with the handlers in place
# and the phase under way, so no timing is assumed); it must end within 15 s of the
# signal (else it is killed: st 137). $el: seconds it took.
run_sig() {
  local sig=$1 phase=$2 pid t0 i
  shift 2
  t0=$(date +%s)
  GB_PHASE_MARKS=1 "$BIN/gyro-analyze" --quiet "$@" >/dev/null 2>"$D/err" &
  pid=$!
  for ((i = 0; i < 600; i++)); do
    grep -qF "gyro-analyze: phase: $phase" "$D/err" 2>/dev/null && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.05
  done
  kill -"$sig" "$pid" 2>/dev/null
  for ((i = 0; i < 150; i++)); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -KILL "$pid" 2>/dev/null
  wait "$pid"
  st=$?
  el=$(($(date +%s) - t0))
}
partial() { [ "$(json "$1" "r['partial_reason']")" = "$2" ]; }
run_sig TERM reading --scene "$D/s.ini" --log "$D/slow.log" --report "$D/sig1.json"
case_ok "SIGTERM while reading a log: stops, partial report (${el} s)" 4 \
  both said "reading stopped by SIGTERM" "" partial "$D/sig1.json" "SIGTERM while reading the log"
run_sig INT analysis --scene "$D/s.ini" --log "$D/q.log" --bootstrap 50000 --report "$D/sig2.json"
case_ok "SIGINT during the bootstrap: stops between replicas, partial report (${el} s)" 4 \
  both said "analysis stopped by SIGINT" "" partial "$D/sig2.json" "SIGINT during the analysis"
run_sig TERM reading --csv "$D/slow.csv" --rate 100 --unit deg/s --report "$D/sig3.json"
case_ok "SIGTERM while reading a CSV: stops, nothing that looks like a report (${el} s)" 4 \
  both said "stopped by a signal" "no report" fails test -e "$D/sig3.json"

summary test_hostile_files

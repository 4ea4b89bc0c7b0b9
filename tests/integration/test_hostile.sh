#!/bin/bash
# test_hostile.sh - the hostile inputs catalogue (tests/hostile/, issue 6.5), on the host:
# logs, scenes and CSV records that are truncated, malformed, absurd, binary or huge.
# Each runs under a timeout and must: exit with the expected status (2 for a bad file;
# 3 where the file is well-formed but holds no usable data: an empty log, two samples, a
# log whose only cut line is its last one without '\n' - a write cut short, left out with a
# warning naming FILE:LINE so that a killed capture stays readable (logread.h)),
# print a message naming the file (and FILE:LINE: where there is a line), never crash
# (status >= 128, a sanitizer report) nor hang (timeout), never echo raw non-printable
# bytes, write nothing that looks valid after a refusal (no log; a report only when its
# verdict is "error", as after exit 3 for a file without usable data). The cases are
# tests/hostile/files.txt; large inputs (10 MB lines) are generated here, not committed.
#   tests/integration/test_hostile.sh
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}
H=tests/hostile
TMO=30

# One 10 MB line each: a log, a scene, a CSV.
python3 - "$T_DIR" <<'PY'
import sys
d = sys.argv[1]
big = "0" * (10 << 20)
open(d + "/long_line.log", "w").write("(1000.000000) vcan0 250#" + big + "\n")
open(d + "/long_line.ini", "w").write("[scene]\nrate = 256 Hz\nname = " + big + "\n")
open(d + "/long_line.csv", "w").write("0.1\n" + big + "\n")
PY

# run KIND FILE STATUS LINE: gyro-analyze (log, csv) or gyro-sim (scene) on FILE.
run() {
  local kind=$1 f=$2 want=$3 line=$4 st
  rm -f "$T_DIR/out.json" "$T_DIR/out.log"
  case $kind in
  log) timeout $TMO "$BIN/gyro-analyze" --scene config/quick.ini --log "$f" --quiet \
    --report "$T_DIR/out.json" >/dev/null 2>"$T_DIR/err" ;;
  scene) timeout $TMO "$BIN/gyro-sim" "$f" --out "$T_DIR/out.log" --quiet >/dev/null 2>"$T_DIR/err" ;;
  csv) timeout $TMO "$BIN/gyro-analyze" --csv "$f" --rate 100 --unit deg/s --quiet \
    --report "$T_DIR/out.json" >/dev/null 2>"$T_DIR/err" ;;
  esac
  st=$?
  local where=$f
  [ "$line" -gt 0 ] && where="$f:$line:"
  local msg
  msg=$(head -c 200 "$T_DIR/err" | tr -c '[:print:]\n' '?')
  local wrote="" # after a refusal: no log, and no report unless one that says "error"
  if [ "$st" -ne 0 ]; then
    [ -e "$T_DIR/out.log" ] && wrote="out.log"
    [ -e "$T_DIR/out.json" ] && [ "$(json "$T_DIR/out.json" 'r["verdict"]')" != error ] &&
      wrote="$wrote out.json (verdict not error)"
  fi
  if [ "$st" -eq "$want" ] && grep -qF -- "$where" "$T_DIR/err" && [ -z "$wrote" ] &&
    ! LC_ALL=C grep -q '[^[:print:]]' "$T_DIR/err"; then
    ok "$kind $(basename "$f"): exit $st, '$msg'"
  else
    not_ok "$kind $(basename "$f"): exit $st (want $want, a crash >= 128, a hang 124), message '$msg' (want '$where', printable)${wrote:+, wrote $wrote}"
  fi
}

while read -r kind f want line; do
  case $kind in '' | '#'*) continue ;; esac
  f=${f/#@/$T_DIR}
  run "$kind" "$f" "$want" "$line"
done <$H/files.txt

summary test_hostile

#!/bin/bash
# test_hostile.sh - the hostile inputs catalogue (tests/hostile/, issue 6.5), on the host:
# logs, scenes and CSV records that are truncated, malformed, absurd, binary or huge.
# Each runs under a timeout and must: exit with the expected status (2 for a bad file;
# 3 where the file is well-formed but holds no usable data: an empty log, two samples, a
# log whose only cut line is its last one without '\n' - a write cut short, left out with a
# warning naming FILE:LINE so that a killed capture stays readable (logread.h)),
# print a message naming the file (and FILE:LINE: where there is a line), never crash
# (status >= 128, a sanitizer report) nor hang (timeout), never echo raw non-printable
# bytes. Large inputs (10 MB lines) are generated here, not committed.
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
  case $kind in
  log) timeout $TMO "$BIN/gyro-analyze" --scene config/quick.ini --log "$f" --quiet \
    >/dev/null 2>"$T_DIR/err" ;;
  scene) timeout $TMO "$BIN/gyro-sim" "$f" --out "$T_DIR/out.log" --quiet >/dev/null 2>"$T_DIR/err" ;;
  csv) timeout $TMO "$BIN/gyro-analyze" --csv "$f" --rate 100 --unit deg/s --quiet \
    >/dev/null 2>"$T_DIR/err" ;;
  esac
  st=$?
  local where=$f
  [ "$line" -gt 0 ] && where="$f:$line:"
  local msg
  msg=$(head -c 200 "$T_DIR/err" | tr -c '[:print:]\n' '?')
  if [ "$st" -eq "$want" ] && grep -qF -- "$where" "$T_DIR/err" &&
    ! LC_ALL=C grep -q '[^[:print:]]' "$T_DIR/err"; then
    ok "$kind $(basename "$f"): exit $st, '$msg'"
  else
    not_ok "$kind $(basename "$f"): exit $st (want $want, a crash >= 128, a hang 124), message '$msg' (want '$where', printable)"
  fi
}

#   kind  file                               exit line
while read -r kind f want line; do
  case $kind in '' | '#'*) continue ;; esac
  f=${f/#@/$T_DIR}
  run "$kind" "$f" "$want" "$line"
done <<EOF2
log   $H/logs/truncated.log             3 2
log   $H/logs/truncated_time.log        3 2
log   $H/logs/truncated_mid.log         2 2
log   $H/logs/invalid_hex.log           2 1
log   $H/logs/id_sff_range.log          2 1
log   $H/logs/id_eff_range.log          2 1
log   $H/logs/dlc9.log                  2 1
log   $H/logs/nul.log                   2 1
log   $H/logs/non_utf8.log              2 1
log   $H/logs/escape_seq.log            2 1
log   $H/logs/bad_time.log              2 1
log   $H/logs/empty.log                 3 0
log   @/long_line.log                   2 1
scene $H/scenes/key_before_section.ini  2 1
scene $H/scenes/negative.ini            2 5
scene $H/scenes/nan.ini                 2 5
scene $H/scenes/inf.ini                 2 5
scene $H/scenes/absurd_n.ini            2 5
scene $H/scenes/absurd_b.ini            2 5
scene $H/scenes/unknown_unit.ini        2 5
scene $H/scenes/no_scene_section.ini    2 0
scene $H/scenes/no_gyro.ini             2 0
scene $H/scenes/dup_scene.ini           2 4
scene $H/scenes/dup_gyro.ini            2 6
scene $H/scenes/rate_zero.ini           2 2
scene $H/scenes/duration_years.ini      2 3
scene $H/scenes/duration_huge_s.ini     2 3
scene $H/scenes/non_utf8.ini            2 5
scene $H/scenes/nul.ini                 2 5
scene $H/scenes/escape_seq.ini          2 4
scene $H/scenes/empty.ini               2 0
scene @/long_line.ini                   2 0
# nan.csv holds only missing values (nan, NaN, -nan: lost samples): no samples
csv   $H/csv/nan.csv                    2 0
csv   $H/csv/inf.csv                    2 2
csv   $H/csv/garbage.csv                2 2
csv   $H/csv/non_utf8.csv               2 2
csv   $H/csv/nul.csv                    2 2
csv   $H/csv/overflow.csv               2 2
csv   $H/csv/empty.csv                  2 0
csv   $H/csv/short.csv                  3 0
csv   @/long_line.csv                   2 2
EOF2

summary test_hostile

#!/bin/bash
# test_misuse.sh - misuse on the host (issue 13): first the named cases (a saturated
# scene, absurd and subnormal rates, a rate record's JSON), then a seeded random misuse
# run: combinations of gyro-analyze and gyro-sim options and inputs (valid and invalid
# values, wrong files, conflicting options, truncated logs), each under a timeout. Every
# run must not crash (status >= 128, a sanitizer report), not hang (timeout: 124), and,
# when its input was invalid, not exit 0 with a report written.
#   tests/integration/test_misuse.sh [SEED] [RUNS]     (default 1 and 300; ~30 s)
# GB_BIN selects the programs (default bin/; a sanitizer build there is used as is).
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}
SEED=${1:-1}
RUNS=${2:-300}
TMO=20
D=$T_DIR

# --- inputs ---------------------------------------------------------------------------
cat >"$D/small.ini" <<'EOF'
[scene]
name = small
rate = 256 Hz
duration = 8 s
seed = 1
[gyro X]
can_id = 0x250
range = 320 deg/s
N = 0.05 deg/sqrt(s)
K = 0.1 deg/s/sqrt(s)
EOF
# the whole record saturated: a constant 200 deg/s at range 80
cat >"$D/sat.ini" <<'EOF'
[scene]
name = sat
rate = 256 Hz
duration = 20 s
seed = 1
[gyro X]
can_id = 0x250
range = 80 deg/s
N = 0.05 deg/sqrt(s)
profile = constant 200 deg/s
EOF
# mostly saturated but analyzable: R = 100 deg/s^2 over 120 s at range 320 (97 %)
cat >"$D/satr.ini" <<'EOF'
[scene]
name = satr
rate = 256 Hz
duration = 120 s
seed = 1
[gyro X]
can_id = 0x250
range = 320 deg/s
R = 100 deg/s^2
EOF
"$BIN/gyro-sim" "$D/small.ini" --out "$D/small.log" --quiet
python3 - "$D" <<'PY'
import random, struct, sys
d = sys.argv[1]
r = random.Random(1)
lines = open(d + "/small.log").read().splitlines(True)
open(d + "/cut_end.log", "w").write("".join(lines[:1000]) + lines[1000][:17])
open(d + "/cut_mid.log", "w").write("".join(lines[:500]) + lines[500][:17] + "\n" + "".join(lines[501:]))
open(d + "/good.csv", "w").write("rate_dps\n" + "".join("%.6f\n" % r.gauss(0, 0.8) for _ in range(2048)))
open(d + "/tiny.csv", "w").write("".join("%g\n" % (1e-310 * r.gauss(0, 1)) for _ in range(3000)))
open(d + "/huge.csv", "w").write("".join("%g\n" % (1e300 * r.gauss(0, 1)) for _ in range(3000)))
open(d + "/huge.f64", "wb").write(b"".join(struct.pack("<d", 1e300 * r.gauss(0, 1)) for _ in range(3000)))
open(d + "/good.f32", "wb").write(b"".join(struct.pack("<f", r.gauss(0, 0.8)) for _ in range(2048)))
open(d + "/good.s16", "wb").write(b"".join(struct.pack("<h", int(r.gauss(0, 11))) for _ in range(2048)))
open(d + "/odd.s16", "wb").write(open(d + "/good.s16", "rb").read()[:-1])
open(d + "/binary.bin", "wb").write(bytes(r.getrandbits(8) for _ in range(5000)))
open(d + "/empty", "w").close()
PY

# --- the named cases ------------------------------------------------------------------
"$BIN/gyro-sim" "$D/sat.ini" --out "$D/sat.log" --quiet 2>"$D/err"
st=$?
check "gyro-sim warns of a scene saturating the whole record (exit $st)" \
  exited_saying "$st" 0 "$D/err" "gyro X: 5120 of 5120 samples (100 %) saturated"
timeout $TMO "$BIN/gyro-analyze" --scene "$D/sat.ini" --log "$D/sat.log" --bootstrap 20 \
  --report "$D/sat.json" >"$D/out" 2>"$D/err"
st=$?
check "the analyzer names saturation as the reason (exit $st)" \
  exited_saying "$st" 3 "$D/out" "analysis failed: saturated: 5120 of 5120 samples"
check "... in the JSON report's error" \
  [ "$(json "$D/sat.json" 'r["gyros"][0]["error"].startswith("saturated: 5120 of 5120")')" = True ]

"$BIN/gyro-sim" "$D/satr.ini" --out "$D/satr.log" --quiet 2>"$D/err"
st=$?
check "gyro-sim warns of a record 97 % saturated (exit $st)" \
  exited_saying "$st" 0 "$D/err" "(97.3 %) saturated"
timeout $TMO "$BIN/gyro-analyze" --scene "$D/satr.ini" --log "$D/satr.log" --bootstrap 20 \
  --report "$D/satr.json" >"$D/out" 2>"$D/err"
st=$?
check "a mostly saturated but analyzable record carries a warning line (exit $st)" \
  grep -qF "warning: 29900 of 30720 samples (97.3 %) saturated" "$D/out"
check "... and a JSON warning" \
  [ "$(json "$D/satr.json" '"97.3 %" in (r["gyros"][0]["warning"] or "")')" = True ]
check "a record without saturation has no warning (JSON null)" \
  [ "$(timeout $TMO "$BIN/gyro-analyze" --scene "$D/small.ini" --log "$D/small.log" \
    --bootstrap 20 --report "$D/small.json" --quiet; json "$D/small.json" 'r["gyros"][0]["warning"]')" = None ]

# rates no gyro can give: exit 2, the sample named, nothing written
for c in "tiny.csv|--csv|a subnormal number" "huge.csv|--csv|beyond any gyro's range" \
  "huge.f64|--raw|beyond any gyro's range"; do
  IFS='|' read -r f opt want <<<"$c"
  rm -f "$D/r.json"
  timeout $TMO "$BIN/gyro-analyze" "$opt" "$D/$f" --format f64 --rate 100 --unit deg/s \
    --report "$D/r.json" --quiet 2>"$D/err"
  st=$?
  [ "$opt" = --csv ] && {
    timeout $TMO "$BIN/gyro-analyze" "$opt" "$D/$f" --rate 100 --unit deg/s \
      --report "$D/r.json" --quiet 2>"$D/err"
    st=$?
  }
  check "$f: refused as '$want', exit $st, no report" \
    exited_saying "$st" 2 "$D/err" "$want"
  check "$f: no report written" [ ! -e "$D/r.json" ]
done
timeout $TMO "$BIN/gyro-analyze" --scene "$D/small.ini" --gyro X --csv "$D/huge.csv" --rate 256 \
  --unit deg/s --quiet 2>"$D/err"
st=$?
check "a rate beyond the scene gyro's range is refused (exit $st)" \
  exited_saying "$st" 2 "$D/err" "beyond the scene gyro's range"

# a rate record: lsb_dps is null (no resolution), not 0.0; no stationarity (counts only)
timeout $TMO "$BIN/gyro-analyze" --csv "$D/good.csv" --rate 256 --unit deg/s --bootstrap 20 \
  --report "$D/rate.json" --quiet
check "a rate record's JSON lsb_dps is null" \
  [ "$(json "$D/rate.json" 'r["gyros"][0]["lsb_dps"]')" = None ]
check "a rate record's stationarity is null (docs/analysis.md: counts records only)" \
  [ "$(json "$D/rate.json" 'r["gyros"][0]["stationarity"]')" = None ]
timeout $TMO "$BIN/gyro-analyze" --raw "$D/good.s16" --format s16 --rate 256 --unit LSB \
  --lsb 0.07326 --bootstrap 20 --report "$D/counts.json" --quiet
check "a counts record keeps its lsb_dps and its stationarity" \
  [ "$(json "$D/counts.json" '(r["gyros"][0]["lsb_dps"], r["gyros"][0]["stationarity"] is not None)')" = "(0.07326, True)" ]

# --- random misuse --------------------------------------------------------------------
RANDOM=$SEED
pick() { # pick WORD...: one of them, at random
  local a=("$@")
  echo "${a[RANDOM % ${#a[@]}]}"
}
# Each list: "valid|value" or "bad|value" (bad: the run must not succeed with a report).
A_INPUT=("ok|--scene $D/small.ini --log $D/small.log" "ok|--scene $D/small.ini --log $D/cut_end.log"
  "bad|--scene $D/small.ini --log $D/cut_mid.log" "bad|--scene $D/small.ini --log $D/binary.bin"
  "bad|--scene $D/small.ini --log $D/small.ini" "bad|--scene $D/small.ini --log $D/missing.log"
  "bad|--scene $D/small.log --log $D/small.log" "bad|--scene $D/small.ini --log $D/empty"
  "ok|--csv $D/good.csv --rate 256 --unit deg/s" "bad|--csv $D/tiny.csv --rate 100 --unit deg/s"
  "bad|--csv $D/huge.csv --rate 100 --unit deg/s" "bad|--csv $D/small.log --rate 256 --unit deg/s"
  "bad|--csv $D/binary.bin --rate 256 --unit deg/s" "bad|--csv $D/good.csv --unit deg/s"
  "ok|--raw $D/good.f32 --format f32 --rate 256 --unit deg/s"
  "bad|--raw $D/huge.f64 --format f64 --rate 100 --unit deg/s"
  "bad|--raw $D/odd.s16 --format s16 --rate 256 --unit LSB --lsb 0.07326"
  "ok|--raw $D/good.s16 --format s16 --rate 256 --unit LSB --lsb 0.07326"
  "bad|--raw $D/good.s16 --rate 256 --unit LSB --lsb 0.07326"
  "bad|--csv $D/good.csv --raw $D/good.f32 --format f32 --rate 256 --unit deg/s"
  "bad|--scene $D/small.ini --log $D/small.log --csv $D/good.csv --rate 256 --unit deg/s"
  "bad|--csv $D/good.csv --rate 0 --unit deg/s" "bad|--csv $D/good.csv --rate -5 --unit deg/s"
  "bad|--csv $D/good.csv --rate nan --unit deg/s" "bad|--csv $D/good.csv --rate 256 --unit furlong")
A_OPT=("ok|" "ok|--bootstrap 20" "bad|--bootstrap 5" "bad|--bootstrap -1" "bad|--bootstrap x"
  "ok|--confidence 0.9 --bootstrap 20" "bad|--confidence 95" "bad|--confidence 0" "bad|--confidence nan"
  "ok|--taus decade --bootstrap 20" "ok|--taus 0.1,1 --bootstrap 20" "bad|--taus -1" "bad|--taus nonsense"
  "ok|--fit slope --bootstrap 20" "bad|--fit magic" "ok|--estimator non-overlapping --bootstrap 20"
  "bad|--estimator fast" "bad|--terms X,Y" "ok|--seed 7 --bootstrap 20" "bad|--seed -3"
  "bad|--filter 9" "bad|--column 0" "bad|--vib-hz -2" "bad|--no-such-option"
  "bad|--bootstrap 20 --bootstrap 30")
S_OPT=("ok|" "ok|--seed 3" "bad|--seed x" "bad|--speed 0" "bad|--speed -1" "bad|--bitrate 0"
  "bad|--fault drop=2" "bad|--fault nonsense" "bad|--t0 abc" "bad|--nope" "bad|--seed 1 --seed 2")
S_SCENE=("ok|$D/small.ini" "ok|$D/sat.ini" "bad|$D/small.log" "bad|$D/binary.bin" "bad|$D/missing.ini"
  "bad|$D/empty")

fails_run=0
slow=0
for ((i = 0; i < RUNS; i++)); do
  rm -f "$D/m.json" "$D/m.log"
  if ((RANDOM % 4 == 0)); then
    s=$(pick "${S_SCENE[@]}")
    o=$(pick "${S_OPT[@]}")
    # shellcheck disable=SC2086
    cmd=("$BIN/gyro-sim" ${s#*|} --out "$D/m.log" --quiet ${o#*|})
    out=$D/m.log
  else
    s=$(pick "${A_INPUT[@]}")
    o=$(pick "${A_OPT[@]}")
    # shellcheck disable=SC2086
    cmd=("$BIN/gyro-analyze" ${s#*|} ${o#*|} --report "$D/m.json" --quiet)
    out=$D/m.json
  fi
  bad=0
  [ "${s%%|*}" = bad ] || [ "${o%%|*}" = bad ] && bad=1
  timeout $TMO "${cmd[@]}" >/dev/null 2>"$D/err"
  st=$?
  why=""
  if [ "$st" -eq 124 ]; then
    why="hang (timeout ${TMO} s)"
  elif [ "$st" -ge 128 ] || grep -q "Sanitizer\|runtime error" "$D/err"; then
    why="crash (exit $st)"
  elif [ "$bad" -eq 1 ] && [ "$st" -eq 0 ] && [ -s "$out" ]; then
    why="exit 0 with output on an invalid input"
  fi
  if [ -n "$why" ]; then
    fails_run=$((fails_run + 1))
    not_ok "misuse run $i: $why: ${cmd[*]#"$D/"}"
  fi
  [ "$st" -eq 124 ] && slow=$((slow + 1))
done
check "random misuse, seed $SEED: $RUNS runs, none crashed, hung or succeeded on invalid input" \
  [ "$fails_run" -eq 0 ]

summary misuse

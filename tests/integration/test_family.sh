#!/bin/bash
# test_family.sh - characterization chooses its model family (analysis/family.h; host, no
# bus). A part like issue 12's real recording (100 Hz, its own SENS_AVG-like filter M = 3,
# N 0.04 deg/sqrt(s), B 0.007 deg/s; 20 min here, 3 seeds) is simulated by gyro-sim,
# converted to a CSV of deg/s and characterized with the defaults (--csv --rate 100
# --unit deg/s): the family must be M = 3 without G, N within 5 % and B inside its own
# interval and below 1.5x the injected (the unfiltered fit of 1 h gave B 0.06, 9x, and no
# N). A control run with --filter 0 (the family forced unfiltered) must show what this
# fixes (N or B missing or off by more than 3x; seed 3: K 0.43 and Q, neither N nor B),
# so the checks can fail. A textbook record (quick.ini's X, N + K, no filter) keeps the
# unfiltered family without G.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
SIM="${GB_BIN:-bin}/gyro-sim"
ANA="${GB_BIN:-bin}/gyro-analyze"

cat >"$T_DIR/part.ini" <<'INI'
[scene]
name = part
rate = 100 Hz
duration = 20 min
[gyro X]
range = 80 deg/s
filter = 3
N = 0.04 deg/sqrt(s)
B = 0.007 deg/s
INI

# csv SCENE SEED LSB OUT: the counts of gyro X (from --truth) in deg/s
csv() {
  "$SIM" "$1" --out /dev/null --truth "$T_DIR/truth.csv" --seed "$2" -q &&
    awk -F, -v lsb="$3" 'NR > 1 && $3 == "X" { printf "%.6f\n", $14 * lsb }' "$T_DIR/truth.csv" >"$4"
}

for seed in 1 2 3; do
  csv "$T_DIR/part.ini" "$seed" 0.018315 "$T_DIR/p.csv"
  "$ANA" --csv "$T_DIR/p.csv" --rate 100 --unit deg/s --bootstrap 50 --seed "$seed" \
    --report "$T_DIR/p$seed.json" >"$T_DIR/p$seed.txt"
  check "filtered part seed $seed: the family is SENS_AVG M=3, no G" \
    [ "$(json "$T_DIR/p$seed.json" "(r['gyros'][0]['model_family']['filter_m'], r['gyros'][0]['model_family']['gm'])")" = "(3, False)" ]
  check "filtered part seed $seed: N within 5 % of 0.04, B inside its interval and < 1.5 x 0.007" \
    python3 - "$T_DIR/p$seed.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))["gyros"][0]["terms"]
n, b = t["N"], t["B"]
assert abs(n["estimate"] / 0.04 - 1) < 0.05, n
assert b["ci"][0] <= b["estimate"] <= b["ci"][1] and b["estimate"] < 1.5 * 0.007, b
PY
  check "filtered part seed $seed: the text names the family" \
    grep -q 'model family: filter SENS_AVG M=3' "$T_DIR/p$seed.txt"
done

"$ANA" --csv "$T_DIR/p.csv" --rate 100 --unit deg/s --bootstrap 50 --filter 0 \
  --report "$T_DIR/f0.json" >/dev/null
check "control: --filter 0 on the same record (no family) misses N or B by > 3x (the bias fixed)" \
  python3 - "$T_DIR/f0.json" <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))["gyros"][0]
assert "model_family" not in g, g.keys()
t = g["terms"]
def off(name, truth):
    return name not in t or not (truth / 3 < t[name]["estimate"] < 3 * truth)
assert off("N", 0.04) or off("B", 0.007), t
PY

csv config/quick.ini 1 0.07326 "$T_DIR/q.csv"
"$ANA" --csv "$T_DIR/q.csv" --rate 256 --unit deg/s --bootstrap 50 --report "$T_DIR/q.json" >/dev/null
check "textbook record (quick.ini X, N + K): the unfiltered family, no G" \
  [ "$(json "$T_DIR/q.json" "(r['gyros'][0]['model_family']['filter_m'], r['gyros'][0]['model_family']['gm'])")" = "(0, False)" ]
summary test_family

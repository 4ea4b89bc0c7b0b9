#!/bin/bash
# test_autofit.sh - --fit auto characterization (analysis/autofit.h), end to end on host:
# gyro-sim records of one gyro (2 min at 256 Hz), characterized by gyro-analyze through a
# bridge scene without terms. (a) The false inclusion over seeds: N + K (quick X's values)
# and N alone, 8 seeds each, 3 + 4 absent candidates: 56 trials; at the target rate 5 %
# the count X ~ Bin(56, 0.05) exceeds 9 with probability 0.0009, so more than 9 kept
# absent terms fails (the pre-calibration test kept R in 10 % of long N + K records and
# K, B in 5-17 % of long N and N + B records: check_select). (b) Every dropped candidate
# has an upper bound "T < bound" in text and JSON. (c) A sub-LSB white record (N = 0.001
# deg/sqrt(s): constant counts) is characterized, exit 0, N in [0, bound], not exit 3.
# (d) K alone (0.1 deg/s/sqrt(s): 0.085 LSB per sample, the rounding staircase; autofit.h),
# 8 seeds, absent N, B, R, Q: 32 trials; more than 6 kept fails (Bin(32, 0.05): P 0.0009;
# before the staircase test B was kept in 93 %, Q in 63 %, the forced N in 100 % of
# records), and K's interval covers 0.1 in at least 6 of 8 (Bin(8, 0.95): P 0.006; before:
# K 0.145-0.150, intervals [0.135, 0.143]).
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}

scene() { # NAME TERMS...
  local f="$T_DIR/$1.ini"; shift
  printf '[scene]\nname = s\nrate = 256 Hz\nduration = 2 min\nseed = 1\n[gyro X]\ncan_id = 0x250\nrange = 320 deg/s\nfilter = 0\n' >"$f"
  for t in "$@"; do echo "$t" >>"$f"; done
}
scene bridge
scene nk "N = 0.05 deg/sqrt(s)" "K = 0.1 deg/s/sqrt(s)"
scene n "N = 0.05 deg/sqrt(s)"
scene sub "N = 0.001 deg/sqrt(s)"
scene zero "N = 0.0005 deg/sqrt(s)"
scene k "K = 0.1 deg/s/sqrt(s)"

kept=0 trials=0 nodrop=0
for case in nk n; do
  for seed in 1 2 3 4 5 6 7 8; do
    "$BIN/gyro-sim" "$T_DIR/$case.ini" --out "$T_DIR/r.log" --seed "$seed" --quiet || exit 1
    "$BIN/gyro-analyze" --scene "$T_DIR/bridge.ini" --log "$T_DIR/r.log" --bootstrap 20 \
      --seed "$seed" --report "$T_DIR/r.json" >"$T_DIR/r.txt"
    out=$(python3 - "$T_DIR/r.json" "$case" "$T_DIR/r.txt" <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))["gyros"][0]
present = {"nk": {"N", "K"}, "n": {"N"}}[sys.argv[2]]
absent = {"N", "K", "B", "R", "Q"} - present
kept = sum(t in g["terms"] for t in absent)
txt = open(sys.argv[3]).read()
dropped = g.get("dropped", {})
ok = all(t in dropped and 0 < dropped[t]["bound"] < float("inf") and ("    %s < " % t) in txt
         for t in absent if t not in g["terms"])
print(kept, len(absent), 0 if ok else 1)
PY
)
    set -- $out
    kept=$((kept + $1)) trials=$((trials + $2)) nodrop=$((nodrop + $3))
  done
done
echo "absent candidates kept: $kept of $trials"
check "--fit auto: absent terms kept $kept of $trials (<= 9: binomial at 5 %, P 0.0009)" [ "$kept" -le 9 ]
check "--fit auto: every dropped candidate has a finite bound, in text and JSON ($nodrop records without)" \
  [ "$nodrop" -eq 0 ]

"$BIN/gyro-sim" "$T_DIR/sub.ini" --out "$T_DIR/s.log" --quiet || exit 1
"$BIN/gyro-analyze" --scene "$T_DIR/bridge.ini" --log "$T_DIR/s.log" --bootstrap 20 \
  --report "$T_DIR/s.json" >"$T_DIR/s.txt"
st=$?
check "sub-LSB white record characterized: exit 0, not 3 (got $st)" [ "$st" -eq 0 ]
check "sub-LSB N = 0.001: N near the exact rounded value 0.000680, inside its own interval" \
  python3 -c 'import json,sys; t=json.load(open(sys.argv[1]))["gyros"][0]["terms"]["N"]; assert t["ci"][0] <= t["estimate"] <= t["ci"][1] and abs(t["estimate"] / 0.00068 - 1) < 0.1, t' "$T_DIR/s.json"
"$BIN/gyro-sim" "$T_DIR/zero.ini" --out "$T_DIR/z.log" --quiet || exit 1
"$BIN/gyro-analyze" --scene "$T_DIR/bridge.ini" --log "$T_DIR/z.log" --bootstrap 20 \
  --report "$T_DIR/z.json" >"$T_DIR/z.txt"
st=$?
check "constant record (N = 0.0005: no count ever moves): exit 0, not 3 (got $st)" [ "$st" -eq 0 ]
check "constant record: N in [0, bound], the bound above the injected 0.0005" \
  python3 -c 'import json,sys; t=json.load(open(sys.argv[1]))["gyros"][0]["terms"]["N"]; assert t["ci"][0] == 0 and 0.0005 < t["ci"][1] < 0.002, t' "$T_DIR/z.json"
kkept=0 kcov=0
for seed in 1 2 3 4 5 6 7 8; do
  "$BIN/gyro-sim" "$T_DIR/k.ini" --out "$T_DIR/k.log" --seed "$seed" --quiet || exit 1
  "$BIN/gyro-analyze" --scene "$T_DIR/bridge.ini" --log "$T_DIR/k.log" --bootstrap 20 \
    --seed "$seed" --report "$T_DIR/k.json" >/dev/null
  out=$(python3 - "$T_DIR/k.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))["gyros"][0]["terms"]
k = t.get("K", {"ci": [1, 0]})
print(sum(n in t for n in ("N", "B", "R", "Q")), int(k["ci"][0] <= 0.1 <= k["ci"][1]))
PY
)
  set -- $out
  kkept=$((kkept + $1)) kcov=$((kcov + $2))
done
echo "K alone: absent candidates kept $kkept of 32, K covered $kcov of 8"
check "--fit auto, K alone (staircase): absent terms kept $kkept of 32 (<= 6: binomial at 5 %, P 0.0009)" \
  [ "$kkept" -le 6 ]
check "--fit auto, K alone: K's interval covers 0.1 in $kcov of 8 (>= 6: binomial at 95 %, P 0.006)" \
  [ "$kcov" -ge 6 ]
summary test_autofit

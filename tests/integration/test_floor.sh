#!/bin/bash
# test_floor.sh - the device floor (analysis/analyze.h) over 20 seeds each (host, no bus):
# a K-only scene (the rounding floor fitted as the nuisance N_q, B_q), sub-LSB white
# noise (N_eff the exact rounded value, not Sheppard's), and a deterministic R-only scene
# (its estimate never outside its interval with a pass or fail).
#
# Binomial tolerance: X, the seeds of 20 whose 95 % interval holds the effective truth,
# is Bin(20, 0.95) for honest intervals; a scene fails when X < 16 (P(X < 16) = 0.0026).
# 3 such scenes: an honest analysis fails this script with probability below 1 %.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
SIM="${GB_BIN:-bin}/gyro-sim"
ANA="${GB_BIN:-bin}/gyro-analyze"

scene() { # name term-lines...
  local n=$1; shift
  { printf '[scene]\nname = %s\nrate = 256 Hz\nduration = 60 s\n[gyro X]\ncan_id = 0x250\nrange = 320 deg/s\n' "$n"
    printf '%s\n' "$@"; } >"$T_DIR/$n.ini"
}
scene konly 'K = 0.1 deg/s/sqrt(s)'
scene nsub 'N = 0.001 deg/sqrt(s)'
scene nsubbias 'N = 0.0015 deg/sqrt(s)' 'bias = 0.03 deg/s'
scene ronly 'R = 0.01 deg/s^2'

# verdicts NAME: one line "pass|fail|..." per seed, from the JSON report
verdicts() {
  for seed in $(seq 1 20); do
    "$SIM" "$T_DIR/$1.ini" --out "$T_DIR/$1.log" --seed "$seed" -q
    "$ANA" --scene "$T_DIR/$1.ini" --log "$T_DIR/$1.log" --fast --bootstrap 100 \
      --report "$T_DIR/$1.json" >/dev/null
    json "$T_DIR/$1.json" 'r["gyros"][0]["verdict"]'
  done >"$T_DIR/$1.v"
}

for n in konly nsub nsubbias; do
  verdicts "$n"
  p=$(grep -c '^pass$' "$T_DIR/$n.v")
  check "$n: 20 seeds, >= 16 pass (got $p: $(sort "$T_DIR/$n.v" | uniq -c | tr -s ' \n' ' '))" [ "$p" -ge 16 ]
done
# K alone moving >= 0.02 LSB per sample: the exact staircase (analyze.c exact_staircase())
# is the floor, in the model; otherwise the fitted nuisance terms N_q, B_q.
fl=$(json "$T_DIR/konly.json" '",".join(sorted(r["gyros"][0]["device_floor"])) + "," + ",".join(r["gyros"][0]["terms"])')
check "konly: the device floor is reported, not verdicted (got $fl)" \
  [ "$fl" = "staircase,K" -o "$fl" = "B,N,K" ]
check "nsub: effective N is the exact rounded value 0.000680, not Sheppard's 0.001657" \
  [ "$(json "$T_DIR/nsub.json" '"%.4g" % r["gyros"][0]["terms"]["N"]["effective"]')" = "0.00068" ]

verdicts ronly
bad=$(grep -c -e '^pass$' -e '^fail$' "$T_DIR/ronly.v")
est_out=$(json "$T_DIR/ronly.json" 'str(not (r["gyros"][0]["terms"]["R"]["ci"][0] <= r["gyros"][0]["terms"]["R"]["estimate"] <= r["gyros"][0]["terms"]["R"]["ci"][1]))')
check "ronly (deterministic staircase): an estimate outside its interval is never pass or fail ($bad of 20; outside: $est_out)" \
  [ "$est_out" = False -o "$bad" -eq 0 ]
check "ronly: the inconclusive verdict says why" \
  [ "$(json "$T_DIR/ronly.json" 'r["gyros"][0]["terms"]["R"].get("reason", "")')" = "estimate outside its own interval" ]
summary test_floor

#!/bin/bash
# test_map.sh - the 50-seed slice of the calibration map (gyro-bench map, bench/grid.h,
# docs/calibration-map.md) over tests/data/map-slice.grid: a K-only scene, R-only scenes
# (R = 0.01 and 100 deg/s^2: never pass or fail), sub-LSB white noise (N = 0.001
# deg/sqrt(s) at 256 Hz) and quick.ini's N + K pair, host only (no bus).
#
# Thresholds at a false-alarm level of 0.1 % (two-sided 0.05 % each way), from Bin(50, p):
#   false fails of a cell (the run verdict is family-wise at 95 %, p = 0.05): <= 9 of 50
#     (P(X > 9) = 0.0002);
#   coverage of a resolved term's 95 % interval (p = 0.95): >= 41 of 50 (P(X < 41) =
#     0.0004; 50 of 50 is chance at P = 0.077, so over-coverage is not tested here).
# About 9 checks: an honest build fails this script with probability below 0.5 %.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BENCH="${GB_BIN:-bin}/gyro-bench"

"$BENCH" map tests/data/map-slice.grid --workers 1 --out "$T_DIR/map" >"$T_DIR/map.out" 2>"$T_DIR/map.err"
st=$?
check "map ran the slice (exit $st: $(head -c 300 "$T_DIR/map.err"))" [ "$st" -eq 0 ]
cat "$T_DIR/map.out"
TSV="$T_DIR/map/map.tsv"

# col NAME TERM FIELD: one field of map.tsv's line for cell NAME and term TERM
col() {
  awk -F'\t' -v c="$1" -v t="$2" -v f="$3" \
    'NR == 1 { for (i = 1; i <= NF; i++) k[$i] = i; next } $1 == c && $7 == t { print $k[f] }' "$TSV"
}
le() { [ -n "$1" ] && [ "$1" -le "$2" ]; }
ge() { [ -n "$1" ] && [ "$1" -ge "$2" ]; }

for cell in K0.1-120s R0.01-120s R100-120s N0.001-120s N0.05_K0.1-120s; do
  t=${cell%%[0-9]*}
  check "$cell: 50 runs" [ "$(col "$cell" "$t" runs)" = 50 ]
  f=$(col "$cell" "$t" fail)
  check "$cell: false fails <= 9 of 50 (got $f)" le "$f" 9
done
for ct in K0.1-120s:K R100-120s:R N0.001-120s:N N0.05_K0.1-120s:N N0.05_K0.1-120s:K; do
  c=${ct%:*} t=${ct#*:}
  r=$(col "$c" "$t" resolved) k=$(col "$c" "$t" covered)
  check "$c $t: resolved (got $r) and its 95 % interval covers in >= 41 of 50 runs (got $k)" \
    ge "$((r * ${k:-0}))" 41
done
for c in R0.01-120s; do
  p=$(col "$c" R pass) f=$(col "$c" R fail)
  check "$c: R never passes or fails (pass $p, fail $f of 50)" [ "${p:-x}${f:-x}" = 00 ]
done
check "the table lists the cells and the heat-map data is written" \
  [ "$(grep -c -e '^K0.1-120s' -e '^R100-120s' "$T_DIR/map.out")" -eq 2 -a -s "$T_DIR/map/map.dat" ]
summary test_map

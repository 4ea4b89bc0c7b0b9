#!/bin/bash
# test_staircase.sh - a correct simulation of a sub-LSB term beside another input does
# not fail (analysis/staircase.h): the seeded slice tests/data/staircase.grid (B 0.02 beside
# K 0.01, B 0.016 beside R 0.001, 30 s, no N; 10 runs each) through gyro-bench map, host
# only. Deterministic (seeded): before the criterion 7 of these 20 runs failed on B (the
# rounding's staircase taken for B); now every term is inconclusive ("sub-LSB staircase")
# or unidentifiable.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BENCH="${GB_BIN:-bin}/gyro-bench"

"$BENCH" map tests/data/staircase.grid --workers 1 --check --out "$T_DIR/map" \
  >"$T_DIR/map.out" 2>"$T_DIR/map.err"
st=$?
cat "$T_DIR/map.out"
check "map ran the slice and no cell missed its target (exit $st: $(head -c 300 "$T_DIR/map.err"))" \
  [ "$st" -eq 0 ]
TSV="$T_DIR/map/map.tsv"

# col NAME TERM FIELD: one field of map.tsv's line for cell NAME and term TERM
col() {
  awk -F'\t' -v c="$1" -v t="$2" -v f="$3" \
    'NR == 1 { for (i = 1; i <= NF; i++) k[$i] = i; next } $1 == c && $7 == t { print $k[f] }' "$TSV"
}
for ct in K0.01_B0.02-30s:K B0.016_R0.001-30s:B; do
  c=${ct%:*} t=${ct#*:}
  check "$c: 10 runs, none fails, none passes (runs $(col "$c" "$t" runs), fail $(col "$c" "$t" fail), pass $(col "$c" "$t" pass))" \
    [ "$(col "$c" "$t" runs)/$(col "$c" "$t" fail)/$(col "$c" "$t" pass)" = 10/0/0 ]
done
summary test_staircase

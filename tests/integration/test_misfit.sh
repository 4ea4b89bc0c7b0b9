#!/bin/bash
# test_misfit.sh - misfit is said (analysis/gof.h, analyze.h "Misfit"; host, no bus): the
# goodness of fit in text, JSON and JUnit; the misfit flag on known misfits, with no pass
# on them: the issue's alternating +-8191 counts fitted with N alone, a Gauss-Markov
# scene analyzed as N + K, a SENS_AVG M = 3 record analyzed as unfiltered; and few false
# flags on correct simulations.
#
# Binomial tolerance: on correct records the flag is Bin(n, p), p = 0.01 nominal per gyro
# (quick measured 5 of 200 gyro-records, 2.5 %, docs/analysis.md); 20 gyro-records may
# flag at most 2 (P(X >= 3) = 0.001 at p = 0.01, 0.013 at the measured 2.5 %). The known
# misfits were flagged in every seed measured (G as N + K and M = 3 as M = 0: seeds 1-3,
# p = 1/201 each), so each must be flagged here.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}
SIM="$BIN/gyro-sim"
ANA="$BIN/gyro-analyze"
XSD=tests/data/junit.xsd

scene() { # name term-lines...
  local n=$1
  shift
  { printf '[scene]\nname = %s\nrate = 256 Hz\nduration = 120 s\n[gyro X]\ncan_id = 0x250\nrange = 320 deg/s\n' "$n"
    printf '%s\n' "$@"; } >"$T_DIR/$n.ini"
}
scene gm 'N = 0.05 deg/sqrt(s)' 'G = 0.5 deg/s 1 s'
scene gm-as-nk 'N = 0.05 deg/sqrt(s)' 'K = 0.1 deg/s/sqrt(s)'
scene filt 'filter = 3' 'N = 0.5 deg/sqrt(s)' 'K = 0.1 deg/s/sqrt(s)'
scene filt-as-0 'filter = 0' 'N = 0.5 deg/sqrt(s)' 'K = 0.1 deg/s/sqrt(s)'
scene alt 'N = 33.35 deg/sqrt(s)'

# A correct record: the fit's numbers everywhere, no flag.
"$SIM" config/quick.ini --out "$T_DIR/q.log" --quiet
"$ANA" --scene config/quick.ini --log "$T_DIR/q.log" --report "$T_DIR/q.json" \
  --junit "$T_DIR/q.xml" >"$T_DIR/q.txt"
check "quick: exit 0" [ $? -eq 0 ]
check "quick: a fit line per gyro in the text" [ "$(grep -c '^    fit: chi2/dof' "$T_DIR/q.txt")" -eq 2 ]
check "quick: JSON fit_quality with chi2/dof, dof, p against 200 replicas, the worst deviation" \
  python3 - "$T_DIR/q.json" <<'PY'
import json, math, sys
r = json.load(open(sys.argv[1]))
for g in r["gyros"]:
    q = g["fit_quality"]
    assert q["replicas"] == 200 and q["testable"] and q["level"] == 0.01, q
    assert q["dof"] == q["points"] - q["params"] and q["params"] == 2, q
    assert math.isclose(q["chi2_dof"], q["chi2"] / q["dof"]), q
    assert 1 / 201 <= q["p"] <= 1, q
    w = q["worst_deviation"]
    assert math.isfinite(w["bands"]) and w["tau_s"] > 0, w
    assert g["misfit"] is False and g["misfit_reason"] is None, g
PY
check "quick: JUnit validates, with fit.X.* properties, misfit false" \
  bash -c "xmllint --noout --schema $XSD '$T_DIR/q.xml' 2>/dev/null &&
           grep -q '<property name=\"fit.X.misfit\" value=\"false\"/>' '$T_DIR/q.xml' &&
           grep -q '<property name=\"fit.Y.p\" value=\"0\\.[0-9]*\"/>' '$T_DIR/q.xml'"
"$ANA" --scene config/quick.ini --log "$T_DIR/q.log" --fit slope --json >"$T_DIR/qs.json"
check "quick --fit slope: the slope fit's goodness of fit too" \
  [ "$(json "$T_DIR/qs.json" "all(g['fit_quality']['replicas'] == 200 for g in r['gyros'])")" = True ]

# False flags on correct records: quick seeds 2..11, 100 replicas (the least that can flag).
flags=0
for seed in $(seq 2 11); do
  "$SIM" config/quick.ini --out "$T_DIR/s.log" --seed "$seed" --quiet
  "$ANA" --scene config/quick.ini --log "$T_DIR/s.log" --seed "$seed" --bootstrap 100 --json >"$T_DIR/s.json"
  flags=$((flags + $(json "$T_DIR/s.json" "sum(g['misfit'] for g in r['gyros'])")))
done
check "quick, 10 seeds x 2 gyros: at most 2 false misfit flags (got $flags)" [ "$flags" -le 2 ]

# The issue's case: alternating +-8191 counts with N alone: 33.35 outside its interval.
python3 -c 'print("\n".join("8191" if i % 2 else "-8191" for i in range(30720)))' >"$T_DIR/alt.csv"
"$ANA" --csv "$T_DIR/alt.csv" --rate 256 --unit LSB --lsb 0.07326 --terms N \
  --report "$T_DIR/alt.json" --junit "$T_DIR/alt.xml" >"$T_DIR/alt.txt"
check "alternating counts, characterized: MODEL MISFIT in the text" grep -q 'MODEL MISFIT' "$T_DIR/alt.txt"
check "alternating counts: JSON misfit, by chi2 and by the estimate outside its interval" \
  [ "$(json "$T_DIR/alt.json" "r['gyros'][0]['misfit_reason']")" = \
    "chi2 beyond the replicas; estimate outside its own interval" ]
check "alternating counts: JUnit validates, fit.GYRO.misfit true (GYRO: the file's name)" \
  bash -c "xmllint --noout --schema $XSD '$T_DIR/alt.xml' 2>/dev/null &&
           grep -q '<property name=\"fit\..*alt\.csv\.misfit\" value=\"true\"/>' '$T_DIR/alt.xml'"
"$ANA" --csv "$T_DIR/alt.csv" --rate 256 --unit LSB --lsb 0.07326 --scene "$T_DIR/alt.ini" \
  --gyro X --json >"$T_DIR/altv.json"
check "alternating counts against a scene of N 33.35: no pass (inconclusive)" \
  [ "$(json "$T_DIR/altv.json" "(r['gyros'][0]['verdict'], r['gyros'][0]['misfit'])")" = \
    "('inconclusive', True)" ]

# A model lacking a term or the filter: flagged by chi2 in every seed, no pass.
misfit_case() { # sim-scene analyze-scene seeds...
  local sim=$1 ana=$2 seed bad=0
  shift 2
  for seed in "$@"; do
    "$SIM" "$T_DIR/$sim.ini" --out "$T_DIR/m.log" --seed "$seed" --quiet
    "$ANA" --scene "$T_DIR/$ana.ini" --log "$T_DIR/m.log" --seed "$seed" --json \
      --junit "$T_DIR/$ana-$seed.xml" >"$T_DIR/m.json"
    [ "$(json "$T_DIR/m.json" "(r['gyros'][0]['misfit_reason'], any(t['verdict'] == 'pass' for t in r['gyros'][0]['terms'].values()), r['gyros'][0]['verdict'] != 'pass')")" = \
      "('chi2 beyond the replicas', False, True)" ] || bad=$((bad + 1))
  done
  echo "$bad"
}
check "G scene analyzed as N + K: misfit by chi2, no pass (seeds 1-3)" [ "$(misfit_case gm gm-as-nk 1 2 3)" -eq 0 ]
check "G as N + K: N would pass: JUnit failure type misfit, validates" \
  bash -c "xmllint --noout --schema $XSD '$T_DIR/gm-as-nk-1.xml' 2>/dev/null &&
           grep -q '<failure type=\"misfit\" message=\"N inconclusive: model misfit' '$T_DIR/gm-as-nk-1.xml'"
check "SENS_AVG M = 3 analyzed as M = 0: misfit by chi2, no pass (seeds 1-2)" \
  [ "$(misfit_case filt filt-as-0 1 2)" -eq 0 ]

summary test_misfit

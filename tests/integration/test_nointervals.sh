#!/bin/bash
# test_nointervals.sh - gyro-analyze's estimates-only mode (--intervals none, and its
# synonym --bootstrap 0; analysis/analyze.h "Estimates only"): the coefficients without
# intervals, nothing judged, exit 5; text, JSON (interval fields null, "intervals":
# "none") and JUnit (every term skipped with the reason); a conflicting --bootstrap R
# refused; and the default path (the bootstrap) unchanged by the option: the same report
# with and without --intervals bootstrap on a seeded record. Host only, no bus; ~20 s.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}
A="$BIN/gyro-analyze"
XSD=tests/data/junit.xsd
LOG="$T_DIR/quick.log"

# same_text A B / same_json A B: two reports equal but for the run's peak RSS (it varies).
same_text() { cmp -s <(grep -v '^resources:' "$1") <(grep -v '^resources:' "$2"); }
same_json() {
  python3 -c 'import json,sys; a,b=(json.load(open(f)) for f in sys.argv[1:]); [r.pop("resources",None) for r in (a,b)]; sys.exit(a!=b)' "$1" "$2"
}

"$BIN/gyro-sim" config/quick.ini --out "$LOG" --quiet
check "gyro-sim writes the seeded quick.ini log" [ -s "$LOG" ]

# Estimates only, against the scene's injected values: not judged, exit 5.
"$A" --scene config/quick.ini --log "$LOG" --intervals none --junit "$T_DIR/n.xml" \
  >"$T_DIR/n.txt" 2>"$T_DIR/n.err"
st=$?
"$A" --scene config/quick.ini --log "$LOG" --intervals none --json >"$T_DIR/n.json" 2>/dev/null
check "--intervals none with injected values: exit 5 (not judged), not 0 nor 1" [ "$st" -eq 5 ]
check "text: the head says no intervals" grep -qF 'no intervals (--intervals none: estimates only, nothing judged)' "$T_DIR/n.txt"
check "text: each term not judged" [ "$(grep -cE '^    [NK] .* not judged ' "$T_DIR/n.txt")" -eq 4 ]
check "text: the run inconclusive with the reason" grep -qx 'verdict: inconclusive: no intervals (--intervals none)' "$T_DIR/n.txt"
check "text: no stationarity analysis" fails grep -q 'zero offset' "$T_DIR/n.txt"
check "JSON: intervals none" [ "$(json "$T_DIR/n.json" 'r["intervals"]')" = none ]
check "JSON: run verdict inconclusive" [ "$(json "$T_DIR/n.json" 'r["verdict"]')" = inconclusive ]
check "JSON: every term's ci and verdict interval null, verdict not judged" \
  [ "$(json "$T_DIR/n.json" 'all(t["ci"] == [None, None] and t["verdict_interval"] == [None, None] and t["verdict"] == "not judged" and t["reason"] == "no intervals (--intervals none)" and t["estimate"] > 0 for g in r["gyros"] for t in g["terms"].values())')" = True ]
check "JSON: each gyro's verdict_reason" \
  [ "$(json "$T_DIR/n.json" 'all(g["verdict_reason"] == "no intervals (--intervals none)" for g in r["gyros"])')" = True ]
check "JSON: no stationarity, no fit quality" \
  [ "$(json "$T_DIR/n.json" 'all(g["stationarity"] is None and g["fit_quality"] is None for g in r["gyros"])')" = True ]
check "JUnit: valid against the schema" xmllint --noout --schema "$XSD" "$T_DIR/n.xml"
check "JUnit: 4 tests, 4 skipped, 0 failures" grep -q 'tests="4" failures="0" errors="0" skipped="4"' "$T_DIR/n.xml"
check "JUnit: the skip says why" [ "$(grep -c '<skipped message="[NK] = [0-9.e-]* [^"]*, not judged: no intervals (--intervals none)"' "$T_DIR/n.xml")" -eq 4 ]

# The synonym: --bootstrap 0 is --intervals none, the same report.
"$A" --scene config/quick.ini --log "$LOG" --bootstrap 0 >"$T_DIR/b0.txt" 2>/dev/null
st=$?
check "--bootstrap 0: exit 5" [ "$st" -eq 5 ]
check "--bootstrap 0: the same report as --intervals none" same_text "$T_DIR/n.txt" "$T_DIR/b0.txt"

# Without injected values (a record alone): nothing to compare with, exit 0 as ever.
python3 - "$T_DIR/r.s16" <<'EOF'
import random, struct, sys
random.seed(3)
with open(sys.argv[1], "wb") as f:
    f.write(struct.pack("<30000h", *(round(random.gauss(0, 12)) for _ in range(30000))))
EOF
"$A" --raw "$T_DIR/r.s16" --format s16 --rate 256 --unit LSB --lsb 0.07326 --intervals none \
  --avar-out "$T_DIR/a.csv" >"$T_DIR/r.txt" 2>&1
st=$?
check "a record alone, --intervals none: exit 0 (nothing to compare with)" [ "$st" -eq 0 ]
check "a record alone: --fit auto says it selects without replicas" grep -qF 'fit auto: terms selected by the chi-square difference test alone' "$T_DIR/r.txt"
check "a record alone: N estimated, no interval" grep -qE '^    N  -  +-  +[0-9.]+ +- +none' "$T_DIR/r.txt"
check "a record alone: the curve is written" [ "$(wc -l <"$T_DIR/a.csv")" -gt 5 ]

# Conflicts and limits: usage errors (exit 2) naming both.
"$A" --scene config/quick.ini --log "$LOG" --bootstrap 100 --intervals none >/dev/null 2>"$T_DIR/c1.err"
check "--bootstrap 100 --intervals none refused (exit 2)" exited_saying $? 2 "$T_DIR/c1.err" '--bootstrap R and --intervals none'
"$A" --scene config/quick.ini --log "$LOG" --intervals bootstrap --bootstrap 0 >/dev/null 2>"$T_DIR/c2.err"
check "--intervals bootstrap --bootstrap 0 refused (exit 2)" exited_saying $? 2 "$T_DIR/c2.err" '--bootstrap 0 and --intervals bootstrap'
"$A" --scene config/quick.ini --log "$LOG" --bootstrap 10 >/dev/null 2>"$T_DIR/c3.err"
check "--bootstrap 10 still refused (exit 2)" exited_saying $? 2 "$T_DIR/c3.err" '10 is below the minimum of 20 (or 0: no intervals, as --intervals none)'
"$A" --scene config/quick.ini --log "$LOG" --intervals gls >/dev/null 2>"$T_DIR/c4.err"
check "--intervals gls: not (yet) one of them (exit 2)" exited_saying $? 2 "$T_DIR/c4.err" "'gls' is not one of bootstrap, none"

# The default path is the bootstrap, unchanged by the option's existence.
"$A" --scene config/quick.ini --log "$LOG" --bootstrap 50 --json >"$T_DIR/d.json" 2>/dev/null
st_d=$?
"$A" --scene config/quick.ini --log "$LOG" --bootstrap 50 --json --intervals bootstrap \
  >"$T_DIR/e.json" 2>/dev/null
st_e=$?
check "default and --intervals bootstrap: the same exit" [ "$st_d" -eq "$st_e" ]
check "default and --intervals bootstrap: the same report" same_json "$T_DIR/d.json" "$T_DIR/e.json"
check "default: bootstrap intervals, judged" \
  [ "$(json "$T_DIR/d.json" 'r["intervals"] == "bootstrap" and r["bootstrap_replicas"] == 50 and all(t["ci"][0] is not None and t["verdict"] != "not judged" for g in r["gyros"] for t in g["terms"].values())')" = True ]

summary test_nointervals

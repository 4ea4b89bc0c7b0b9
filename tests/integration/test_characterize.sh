#!/bin/bash
# test_characterize.sh - the path of a real sensor (host, no bus): a part behind a bridge
# that sends the raw-mirror frame (a scene whose gyro names only its device settings and
# no terms), and a CSV from any logger. Without injected terms the analyzer
# characterizes: --fit auto picks the terms, estimates and intervals come with the
# stationarity findings and the datasheet's typical values beside them; no verdict.
# The "sensor" here is gyro-sim running config/datasheet.ini (N 0.056, B 0.016, M = 2).
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}
A="$BIN/gyro-analyze"

"$BIN/gyro-sim" config/datasheet.ini --out "$T_DIR/part.log" --quiet
rate=$(sed -n 's/^rate *= *\([0-9.]*\) *Hz.*/\1/p' config/datasheet.ini)
smpl=$(sed -n 's/^smpl_prd *= *\([0-9a-fx]*\).*/\1/p' config/datasheet.ini)
cat >"$T_DIR/bridge.ini" <<INI
; the bench's own part: its id, range and SENS_AVG setting, no noise terms
[scene]
name     = bridge
${smpl:+smpl_prd = $smpl}${rate:+rate = $rate Hz}
duration = 10 min
[gyro X]
can_id   = 0x250
range    = 320 deg/s
filter   = 2
INI
"$A" --scene "$T_DIR/bridge.ini" --log "$T_DIR/part.log" --report "$T_DIR/c.json" >"$T_DIR/c.txt"
st=$?
cat "$T_DIR/c.txt"
check "a gyro without terms is characterized: exit 0 (got $st)" [ "$st" -eq 0 ]
check "characterization: overall verdict none" [ "$(json "$T_DIR/c.json" "r['verdict']")" = none ]
check "characterization: --fit auto kept N and B (no K, R, Q injected or found)" \
  [ "$(json "$T_DIR/c.json" "sorted(r['gyros'][0]['terms'])")" = "['B', 'N']" ]
check "characterization: N's typical value beside it (0.056 deg/sqrt(s), the datasheet's)" \
  [ "$(json "$T_DIR/c.json" "r['gyros'][0]['terms']['N']['typical']['value']")" = 0.056 ]
check "characterization: the part's N (0.056) is inside its 95 % interval (seeded run)" \
  python3 -c 'import json,sys; t=json.load(open(sys.argv[1]))["gyros"][0]["terms"]["N"]; assert t["ci"][0] <= 0.056 <= t["ci"][1], t' "$T_DIR/c.json"
check "characterization: the table states estimate / typical" \
  grep -q 'N: typical 0.056 deg/sqrt(s) (ADIS16250 datasheet, unconfirmed): estimate / typical = ' "$T_DIR/c.txt"
check "characterization: stationarity findings reported" grep -q 'zero offset .* deg/s .*trend' "$T_DIR/c.txt"

# A CSV of counts from any logger, with the part's filter setting.
python3 - "$T_DIR/part.log" "$T_DIR/part.csv" <<'PY'
import sys
out = open(sys.argv[2], "w")
out.write("time_s,gyro_lsb\n")
k = 0
for line in open(sys.argv[1]):
    i, d = line.split()[2].split("#")
    if int(i, 16) != 0x250:
        continue
    b = bytes.fromhex(d)
    w = (b[0] | b[1] << 8) & 0x3FFF
    out.write("%.6f,%d\n" % (k / 256.0, w - 0x4000 if w & 0x2000 else w))
    k += 1
PY
# SMPL_PRD 0x01: tau0 = 2 x 1.953 ms, 256.016 SPS
CSV_RATE=$(python3 -c 'print(repr(1 / 0.003906))')
"$A" --csv "$T_DIR/part.csv" --column 2 --rate "$CSV_RATE" --unit LSB --lsb 0.07326 --filter 2 \
  --report "$T_DIR/csv.json" --quiet
check "CSV characterization with --filter 2: exit 0" [ $? -eq 0 ]
check "CSV and bridge characterization agree (same counts, same filter: same AVAR and terms)" \
  python3 - "$T_DIR/c.json" "$T_DIR/csv.json" <<'PY'
import json, sys
a, b = (json.load(open(p))["gyros"][0] for p in sys.argv[1:3])
assert [(p["m"], p["avar"]) for p in a["avar"]] == [(p["m"], p["avar"]) for p in b["avar"]]
for t in a["terms"]:
    assert abs(a["terms"][t]["estimate"] / b["terms"][t]["estimate"] - 1) < 1e-9, t
PY
# The same part as rates in deg/s: the replicas go through the same filter, so the
# intervals match the counts path (they did not: unfiltered replicas put N's interval
# below its own estimate).
python3 -c 'import sys; [print("%.5f" % (int(l.split(",")[1]) * 0.07326)) for l in open(sys.argv[1]) if l[0].isdigit()]' \
  "$T_DIR/part.csv" >"$T_DIR/rates.csv"
"$A" --csv "$T_DIR/rates.csv" --rate "$CSV_RATE" --unit deg/s --filter 2 --report "$T_DIR/r.json" --quiet
check "CSV of rates with --filter 2: exit 0" [ $? -eq 0 ]
check "rates path: each estimate inside its interval; N's interval within 1 % of the counts path's" \
  python3 - "$T_DIR/r.json" "$T_DIR/csv.json" <<'PY'
import json, sys
a, b = (json.load(open(p))["gyros"][0]["terms"] for p in sys.argv[1:3])
for t in a:
    assert a[t]["ci"][0] <= a[t]["estimate"] <= a[t]["ci"][1], (t, a[t])
for k in (0, 1):
    assert abs(a["N"]["ci"][k] / b["N"]["ci"][k] - 1) < 0.01, (a["N"], b["N"])
PY
"$A" --csv "$T_DIR/part.csv" --column 2 --rate 256 --unit LSB --lsb 0.07326 --filter 2 \
  --typical config/datasheet.ini:Z --report "$T_DIR/t.json" --quiet
check "--typical SCENE:GYRO names its source" \
  [ "$(json "$T_DIR/t.json" "r['gyros'][0]['terms']['N']['typical']['source']")" = "config/datasheet.ini, gyro Z" ]
"$A" --csv "$T_DIR/part.csv" --column 2 --rate 256 --unit LSB --lsb 0.07326 --filter 2 \
  --typical none --report "$T_DIR/n.json" --quiet
check "--typical none: no typical values" \
  [ "$(json "$T_DIR/n.json" "r['gyros'][0]['terms']['N']['typical']")" = None ]
"$A" --csv "$T_DIR/part.csv" --column 2 --rate 256 --unit LSB --lsb 0.07326 \
  --typical config/datasheet.ini:Q --quiet 2>"$T_DIR/e.txt"
st=$?
check "--typical with an unknown gyro: exit 2, named (got $st)" \
  exited_saying "$st" 2 "$T_DIR/e.txt" "no gyro 'Q'"
"$A" --csv "$T_DIR/part.csv" --column 2 --rate 256 --unit LSB --lsb 0.07326 --filter 8 \
  --quiet 2>/dev/null
check "--filter 8: exit 2 (SENS_AVG M is 0..7)" [ $? -eq 2 ]

# The built-in typical values (analysis/typical.c) are those of config/datasheet.ini (one
# source of truth), as the analyzer reports them: the five IEEE terms fitted by slopes so
# that each is in the report, with the built-in values and with --typical
# config/datasheet.ini:Z (the file as the analyzer reads it, units converted).
slopes() { # REPORT [--typical ...]
  "$A" --csv "$T_DIR/part.csv" --column 2 --rate 256 --unit LSB --lsb 0.07326 --filter 2 \
    --terms Q,N,B,K,R --fit slope --quiet --report "$@"
}
slopes "$T_DIR/typ-builtin.json"
slopes "$T_DIR/typ-file.json" --typical config/datasheet.ini:Z
check "built-in ADIS16250 typical values (report) = config/datasheet.ini's, term by term" \
  python3 - "$T_DIR/typ-builtin.json" "$T_DIR/typ-file.json" config/datasheet.ini <<'PY'
import json, re, sys
b, f = (json.load(open(p))["gyros"][0]["terms"] for p in sys.argv[1:3])
val = lambda ts: {t: (v["typical"] or {}).get("value") for t, v in ts.items()}
named = set(re.findall(r"^([A-Z]) *=", open(sys.argv[3]).read().split("[gyro Z]")[1], re.M))
assert sorted(b) == sorted("QNBKR") and sorted(f) == sorted(b), (b, f)
assert val(b) == val(f), (val(b), val(f))
assert {t for t, v in val(b).items() if v is not None} == named, (val(b), named)
assert all(v["typical"]["source"] == "ADIS16250 datasheet, unconfirmed" for v in b.values() if v["typical"])
print("typical values: built-in %s, config/datasheet.ini %s" % (val(b), val(f)))
PY
summary test_characterize

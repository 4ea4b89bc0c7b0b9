#!/bin/bash
# test_devtable.sh - gyro-analyze's deviation tables (--deviation, analysis/devtable.h) on
# the published NBS14 sets (tests/data/, phase and frequency input) against
# tests/data/expected_values.csv, and the command-line cases of issue 14: a tau list over
# 128 values, a lone .5, the decade grid 1-2-4, a 2-sample record, --confidence on the
# bounds, --input angle equal to the rate, a failed coefficient fit that keeps the curve,
# a tau's interval independent of the other tau asked for, and a gyro with a rate
# profile (no table: a warning). Host only, no bus; ~5 s.
#
# Tolerances: a deviation agrees with a published value within one unit of its last
# printed digit (plus 1e-12 relative for the decimal-binary conversions): the sources
# round inconsistently in the last digit (NBS14 10-point at m = 1, where HDEV = OHDEV by
# definition: 70.80608 and 70.80607 printed; ours 70.806071); the bounds of Stable32's PHASE.DAT run
# within 1e-3 relative where our noise type is the one Stable32 identified, and that type
# equal at >= 95 % of the tau (issue 14's targets).
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
A="${GB_BIN:-bin}/gyro-analyze"
D=tests/data

# table NAME FILE ARGS...: the deviation tables of FILE (tau0 = 1 s) into $T_DIR/NAME.csv
table() {
  local name=$1 file=$2
  shift 2
  "$A" --csv "$file" --rate 1 --deviation all --dev-out "$T_DIR/$name.csv" -q "$@" \
    2>"$T_DIR/$name.err"
}

table p10 $D/nbs14_10pt_phase.txt --input phase
check "NBS14 10-point phase: a table alone runs (exit 0)" [ $? -eq 0 ]
table f10 $D/nbs14_10pt_freq.txt --unit 1
check "NBS14 10-point frequency (9 samples): a table alone runs (exit 0)" [ $? -eq 0 ]
table c10 $D/nbs14_10pt_freq.txt --unit LSB --lsb 1
check "NBS14 10-point frequency as integer counts: runs (exit 0)" [ $? -eq 0 ]
table p1k $D/nbs14_1000pt_phase.txt --input phase --taus 1,2,4,8,10,16,32,64,100,128,256,1000
check "NBS14 1000-point phase: runs (exit 0)" [ $? -eq 0 ]
table f1k $D/nbs14_1000pt_freq.txt --unit 1 --taus 1,2,4,8,10,16,32,64,100,128,256,1000
check "NBS14 1000-point frequency: runs (exit 0)" [ $? -eq 0 ]
# Theo1's tau is 0.75 m tau0: the published m = 10, 100, 1000 are tau 7.5, 75, 750 s.
for n in p1k f1k; do
  f=$D/nbs14_1000pt_phase.txt a="--input phase"
  [ $n = f1k ] && f=$D/nbs14_1000pt_freq.txt a="--unit 1"
  "$A" --csv $f --rate 1 $a --deviation theo1 --taus 7.5,75,750 --dev-out "$T_DIR/$n-t.csv" -q
  tail -n +2 "$T_DIR/$n-t.csv" >>"$T_DIR/$n.csv"
done
check "Theo1 at tau 7.5, 75, 750 s: m = 10, 100, 1000" \
  [ "$(cut -d, -f4 "$T_DIR/p1k-t.csv" | tail -n +2 | tr '\n' ' ')" = "10 100 1000 " ]

# compare.py: every published row whose deviation the table has, against the tables.
cat >"$T_DIR/compare.py" <<'PY'
import csv, math, sys
tdir, which = sys.argv[1], sys.argv[2]
def load(name):
    rows = {}
    for r in csv.DictReader(open(f"{tdir}/{name}.csv")):
        rows[(r["kind"], int(r["m"]))] = r
    return rows
def kind_of(stat):
    s = stat.split()[0].lower()
    return s
def within_digits(ours, text):
    t = text.strip()
    mant = t.split("e")[0].split("E")[0]
    dec = len(mant.split(".")[1]) if "." in mant else 0
    exp = int(t.lower().split("e")[1]) if "e" in t.lower() else 0
    half = 10.0 ** (exp - dec)
    return abs(ours - float(t)) <= half + 1e-12 * abs(float(t))
tables = {n: load(n) for n in ("p10", "f10", "c10", "p1k", "f1k")}
kinds = {k for t in tables.values() for (k, _) in t}
bad, checked, alpha_same, alpha_n, bound_bad = [], 0, 0, 0, []
for r in csv.DictReader(open("tests/data/expected_values.csv")):
    k = kind_of(r["statistic"])
    if k not in kinds:
        continue
    m = int(round(float(r["tau_s"])))
    ds = r["dataset"]
    names = ["p10", "f10", "c10"] if ds.startswith("nbs14_10pt") else ["p1k", "f1k"]
    if ds.startswith("nbs14_1000pt_phase"):
        names = ["p1k"]
    for n in names:
        row = tables[n].get((k, m))
        if row is None:
            bad.append(f"{n} {k} m={m}: no row")
            continue
        checked += 1
        if not within_digits(float(row["dev"]), r["dev"]):
            bad.append(f"{n} {k} m={m}: {row['dev']} vs {r['dev']}")
        if which == "bounds" and r["dev_min_68pct"]:
            alpha_n += 1
            if row["alpha"] != "" and int(row["alpha"]) == int(r["alpha"]):
                alpha_same += 1
                for col, pub in (("dev_lo", r["dev_min_68pct"]), ("dev_hi", r["dev_max_68pct"])):
                    if not abs(float(row[col]) / float(pub) - 1) <= 1e-3:
                        bound_bad.append(f"{k} m={m} {col} {row[col]} vs {pub}")
if which == "values":
    print(f"{checked} values checked; off: {bad[:6]}")
    sys.exit(0 if checked and not bad else 1)
print(f"{alpha_same}/{alpha_n} noise types as Stable32's; bounds off: {bound_bad[:6]}")
sys.exit(0 if alpha_n and alpha_same >= 0.95 * alpha_n and not bound_bad else 1)
PY
check "every published NBS14 deviation the branch has: within the printed digits ($(python3 "$T_DIR/compare.py" "$T_DIR" values))" \
  python3 "$T_DIR/compare.py" "$T_DIR" values
check "PHASE.DAT bounds within 1e-3 of Stable32's, its noise type at >= 95 % of tau ($(python3 "$T_DIR/compare.py" "$T_DIR" bounds))" \
  python3 "$T_DIR/compare.py" "$T_DIR" bounds
check "10-point: integer counts give the rates' deviations (to 1e-12 relative)" python3 -c "
import csv, sys
a, b = (list(csv.DictReader(open(f))) for f in ('$T_DIR/c10.csv', '$T_DIR/f10.csv'))
sys.exit(0 if len(a) == len(b) > 0 and all(x['kind'] == y['kind'] and x['m'] == y['m'] and
         abs(float(x['dev']) / float(y['dev']) - 1) < 1e-12 for x, y in zip(a, b)) else 1)"

# The NBS14 10-point set with a coefficient fit (--terms N): 9 samples are enough.
"$A" --csv $D/nbs14_10pt_freq.txt --rate 1 --unit 1 --terms N --bootstrap 20 \
  --report "$T_DIR/f10fit.json" -q 2>/dev/null
check "NBS14 10-point with --terms N: analyzed (exit 0, N estimated)" \
  [ "$(json "$T_DIR/f10fit.json" '"N" in r["gyros"][0]["terms"]')" = True ]

# A white-noise record (4000 samples, seeded), and its angle (cumulative sum x tau0).
python3 - "$T_DIR" <<'PY'
import random, sys
random.seed(14)
y = [random.gauss(0, 1) for _ in range(4000)]
open(f"{sys.argv[1]}/w.csv", "w").write("\n".join("%.17g" % v for v in y) + "\n")
c = [random.randint(-10, 10) for _ in range(4000)]
open(f"{sys.argv[1]}/c.csv", "w").write("\n".join(str(v) for v in c) + "\n")
x, ang, s = 0.0, [0.0], 0
for v in y:
    x += v * 0.01
    ang.append(x)
open(f"{sys.argv[1]}/wa.csv", "w").write("\n".join("%.17g" % v for v in ang) + "\n")
ca = [0]
for v in c:
    s += v
    ca.append(s)
open(f"{sys.argv[1]}/ca.csv", "w").write("\n".join(str(v) for v in ca) + "\n")
PY
W="$T_DIR/w.csv"

taus=$(python3 -c "print(','.join('%g' % (0.01 * (i + 1)) for i in range(200)))")
"$A" --csv "$W" --rate 100 --unit deg/s --deviation oadev --taus "$taus" \
  --dev-out "$T_DIR/t200.csv" -q 2>"$T_DIR/t200.err"
check "--taus with 200 values: accepted (exit 0)" [ $? -eq 0 ]
check "--taus with 200 values: 200 table rows" [ "$(tail -n +2 "$T_DIR/t200.csv" | wc -l)" -eq 200 ]
"$A" --csv "$W" --rate 100 --unit deg/s --taus "$taus" --bootstrap 20 --terms N \
  --avar-out "$T_DIR/t200a.csv" -q 2>"$T_DIR/t200a.err"
check "--taus with 200 values and a fit: the fit's 128 points said" \
  grep -q "200 tau points asked, 128 analyzed" "$T_DIR/t200a.err"

"$A" --csv "$W" --rate 100 --unit deg/s --deviation adev --taus .5 --dev-out "$T_DIR/half.csv" -q
check "--taus .5: accepted, m = 50" [ "$(tail -n +2 "$T_DIR/half.csv" | cut -d, -f4)" = 50 ]

"$A" --csv "$W" --rate 100 --unit deg/s --deviation adev --taus decade --dev-out "$T_DIR/dec.csv" -q
check "--taus decade: m = 1 2 4 10 20 40 100 200 400 1000 (1-2-4, up to n/4)" \
  [ "$(tail -n +2 "$T_DIR/dec.csv" | cut -d, -f4 | tr '\n' ' ')" = "1 2 4 10 20 40 100 200 400 1000 " ]

"$A" --csv "$W" --rate 100 --unit deg/s --deviation hdev --taus 0.01,30 --dev-out "$T_DIR/far.csv" \
  -q 2>"$T_DIR/far.err"
check "a tau beyond the estimator's limit: said (hdev, 30 s of a 40 s record)" \
  grep -q "hdev: .*1 beyond the stop tau" "$T_DIR/far.err"
"$A" --csv "$W" --rate 100 --unit deg/s --deviation adev --taus 0.015 --dev-out "$T_DIR/rnd.csv" \
  -q 2>"$T_DIR/rnd.err"
check "a tau rounded to m: said" grep -q "rounded to a multiple of tau0" "$T_DIR/rnd.err"

printf '1.5\n-0.5\n' >"$T_DIR/two.csv" # ADEV m = 1 from 2 rates (3 phase points)
"$A" --csv "$T_DIR/two.csv" --rate 1 --unit 1 --deviation adev --dev-out "$T_DIR/two.out" -q
check "a 2-sample record: one ADEV row (m = 1, 1 term, dev = |y1 - y0|/sqrt 2)" \
  python3 -c "import csv,sys; r=list(csv.DictReader(open('$T_DIR/two.out'))); sys.exit(0 if len(r)==1 and r[0]['m']=='1' and r[0]['n']=='1' and abs(float(r[0]['dev'])-2/2**0.5)<1e-15 else 1)"

"$A" --csv "$W" --rate 100 --unit deg/s --deviation oadev --dev-out "$T_DIR/c68.csv" \
  --avar-out "$T_DIR/a68.csv" --bootstrap 20 --terms N -q
"$A" --csv "$W" --rate 100 --unit deg/s --deviation oadev --dev-out "$T_DIR/c95.csv" \
  --avar-out "$T_DIR/a95.csv" --bootstrap 20 --terms N --confidence 0.95 -q
check "--confidence 0.95: the table's and --avar-out's bounds widen around the same deviation" \
  python3 -c "
import csv, sys
def rows(f): return list(csv.DictReader(open(f)))
ok = True
for f68, f95, lo, hi, v in (('$T_DIR/c68.csv', '$T_DIR/c95.csv', 'dev_lo', 'dev_hi', 'dev'),
                            ('$T_DIR/a68.csv', '$T_DIR/a95.csv', 'ci_lo', 'ci_hi', 'adev')):
    a, b = rows(f68), rows(f95)
    ok = ok and len(a) == len(b) > 0 and all(
        x[v] == y[v] and float(y[lo]) < float(x[lo]) < float(x[v]) < float(x[hi]) < float(y[hi])
        for x, y in zip(a, b))
sys.exit(0 if ok and rows('$T_DIR/c95.csv')[0]['confidence'] == '0.95' else 1)"

"$A" --csv "$T_DIR/wa.csv" --rate 100 --unit deg/s --input angle --deviation oadev,mdev \
  --dev-out "$T_DIR/ang.csv" -q
"$A" --csv "$W" --rate 100 --unit deg/s --deviation oadev,mdev --dev-out "$T_DIR/rate.csv" -q
check "--input angle: the same table as the rate (to 1e-9 relative)" python3 -c "
import csv, sys
a, b = (list(csv.DictReader(open(f))) for f in ('$T_DIR/ang.csv', '$T_DIR/rate.csv'))
sys.exit(0 if len(a) == len(b) > 0 and all(x['m'] == y['m'] and x['n'] == y['n'] and
         abs(float(x['dev']) / float(y['dev']) - 1) < 1e-9 for x, y in zip(a, b)) else 1)"
"$A" --csv "$T_DIR/ca.csv" --rate 100 --unit LSB --lsb 0.01 --input angle --deviation oadev \
  --dev-out "$T_DIR/cang.csv" -q
"$A" --csv "$T_DIR/c.csv" --rate 100 --unit LSB --lsb 1 --deviation oadev --dev-out "$T_DIR/crate.csv" -q
check "--input angle of integer counts: exactly the rate counts' table" \
  [ -n "$(tail -n +2 "$T_DIR/crate.csv")" -a "$(cut -d, -f2-5,9 "$T_DIR/cang.csv")" = "$(cut -d, -f2-5,9 "$T_DIR/crate.csv")" ]

"$A" --csv "$W" --rate 100 --unit deg/s --taus 0.01,0.02,0.04 --bootstrap 20 \
  --avar-out "$T_DIR/fail.csv" --deviation oadev --dev-out "$T_DIR/faild.csv" -q 2>"$T_DIR/fail.err"
st=$?
check "a failed coefficient fit (3 tau, 5 candidate terms): exit 1, not 3 (got $st)" [ "$st" -eq 1 ]
check "a failed coefficient fit: the curve is written (3 lines) and the table too" \
  [ "$(tail -n +2 "$T_DIR/fail.csv" | wc -l)" -eq 3 -a "$(tail -n +2 "$T_DIR/faild.csv" | wc -l)" -eq 3 ]
check "a failed coefficient fit: said" grep -q "coefficient fit failed" "$T_DIR/fail.err"

"$A" --csv $D/nbs14_1000pt_freq.txt --rate 1 --unit 1 --bootstrap 20 --terms N \
  --avar-out "$T_DIR/oct.csv" -q 2>/dev/null
"$A" --csv $D/nbs14_1000pt_freq.txt --rate 1 --unit 1 --bootstrap 20 --terms N --taus 64,128,256 \
  --avar-out "$T_DIR/from64.csv" -q 2>/dev/null
check "a tau's EDF does not depend on the other tau asked for (m = 128: octave list vs from m = 64)" \
  [ "$(grep ',128,' "$T_DIR/oct.csv" | cut -d, -f7-9)" = "$(grep ',128,' "$T_DIR/from64.csv" | cut -d, -f7-9)" ]

# A scene gyro with a rate profile: its counts hold the commanded rate, so no table, said.
printf '[scene]\nrate = 100 Hz\nduration = 10 s\n[gyro X]\nprofile = steps 0 deg/s 2 s, 10 deg/s 3 s\nN = 0.05 deg/sqrt(s)\n' \
  >"$T_DIR/prof.ini"
"${GB_BIN:-bin}/gyro-sim" "$T_DIR/prof.ini" --out "$T_DIR/prof.log" --quiet
"$A" --scene "$T_DIR/prof.ini" --log "$T_DIR/prof.log" --deviation adev --dev-out "$T_DIR/prof.csv" \
  -q 2>"$T_DIR/prof.err"
check "a gyro with a rate profile: no table rows" [ "$(tail -n +2 "$T_DIR/prof.csv" | wc -l)" -eq 0 ]
check "a gyro with a rate profile: a warning naming the gyro and why" \
  grep -q "gyro X: warning: no deviation table: gyro X has a rate profile" "$T_DIR/prof.err"

summary test_devtable

#!/bin/bash
# test_reports.sh - the reports people and CI servers read (host, no bus): JUnit XML
# validated by xmllint against tests/data/junit.xsd (pass, fail and error cases, escaping,
# the numbers in the failure message), --json on stdout equal to --report FILE.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}
A="$BIN/gyro-analyze"
XSD=tests/data/junit.xsd

# A log whose name needs escaping in XML.
LOG="$T_DIR/run&<1>.log"
"$BIN/gyro-sim" config/quick.ini --out "$LOG" --quiet
"$A" --scene config/quick.ini --log "$LOG" --junit "$T_DIR/pass.xml" --bootstrap 50 --quiet
check "quick scene from a log: exit 0" [ $? -eq 0 ]
check "JUnit (pass) validates against junit.xsd" xmllint --noout --schema "$XSD" "$T_DIR/pass.xml"
check "JUnit: 4 testcases (2 gyros x N, K), 0 failures" \
  grep -q '<testsuites name="gyrobench" tests="4" failures="0" errors="0" skipped="0">' "$T_DIR/pass.xml"
check "JUnit: the log's name is escaped (&amp; &lt; &gt;)" grep -q 'run&amp;&lt;1&gt;.log' "$T_DIR/pass.xml"
check "JUnit: each testcase carries its numbers with units" \
  grep -q '<system-out>N (angle random walk): estimate [0-9.e-]* deg/sqrt(s), 95 % interval' "$T_DIR/pass.xml"
check "no JUnit temporary file left" fails ls "$T_DIR"/pass.xml.tmp

# The same frames against a scene that claims twice the N of gyro X: a failure.
sed '0,/^N *=.*/s//N = 0.1 deg\/sqrt(s)/' config/quick.ini >"$T_DIR/wrong.ini"
"$A" --scene "$T_DIR/wrong.ini" --log "$LOG" --junit "$T_DIR/fail.xml" --bootstrap 50 --quiet
check "wrong scene: exit 1" [ $? -eq 1 ]
check "JUnit (fail) validates" xmllint --noout --schema "$XSD" "$T_DIR/fail.xml"
check "JUnit: 1 failure of type fail on quick.X N (the scene keeps its name)" \
  python3 - "$T_DIR/fail.xml" <<'PY'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
assert root.get("failures") == "1", root.attrib
fails = [(tc.get("classname"), tc.get("name"), f) for tc in root.iter("testcase")
         for f in tc.findall("failure")]
assert len(fails) == 1, fails
cls, name, f = fails[0]
assert (cls, name, f.get("type")) == ("quick.X", "N", "fail"), (cls, name, f.attrib)
msg = f.get("message")
assert "deg/sqrt(s)" in msg and "effective truth" in msg and "injected 0.1" in msg, msg
print("# " + msg)
PY

# A gyro with no frames: an error testcase.
grep -v '^([0-9.]*) [a-z0-9]* 251#' "$LOG" >"$T_DIR/only-x.log"
"$A" --scene config/quick.ini --log "$T_DIR/only-x.log" --junit "$T_DIR/err.xml" --bootstrap 50 --quiet
st=$?
check "a gyro without frames: exit 3 (got $st)" [ "$st" -eq 3 ]
check "JUnit (error) validates" xmllint --noout --schema "$XSD" "$T_DIR/err.xml"
check "JUnit: gyro Y is one error testcase 'analysis'" \
  grep -q '<testcase classname="quick.Y" name="analysis" time="0">' "$T_DIR/err.xml"
check "JUnit: errors=\"1\"" grep -q 'errors="1"' "$T_DIR/err.xml"

# Characterization (no scene): terms skipped, not passed.
"$BIN/gyro-sim" config/arw-only.ini --out "$T_DIR/a.log" --quiet
python3 - "$T_DIR/a.log" "$T_DIR/a.csv" <<'PY'
import sys
out = open(sys.argv[2], "w")
for line in open(sys.argv[1]):
    f = line.split()[2]
    i, d = f.split("#")
    if len(d) != 16 or int(i, 16) == 0x24F:
        continue
    b = bytes.fromhex(d)
    w = (b[0] | b[1] << 8) & 0x3FFF
    out.write("%d\n" % (w - 0x4000 if w & 0x2000 else w))
PY
rate=$(sed -n 's/^rate *= *\([0-9.]*\) *Hz.*/\1/p' config/arw-only.ini)
"$A" --csv "$T_DIR/a.csv" --rate "$rate" --unit LSB --lsb 0.07326 --junit "$T_DIR/ch.xml" \
  --bootstrap 50 --quiet
check "characterization: exit 0" [ $? -eq 0 ]
check "JUnit (characterization) validates" xmllint --noout --schema "$XSD" "$T_DIR/ch.xml"
check "JUnit: characterized terms are skipped (no injected value)" \
  grep -q '<skipped message="N = .* deg/sqrt(s), 95 % interval .*(no injected value)"' "$T_DIR/ch.xml"

# --json: the report on stdout, the same document as --report FILE, and no table.
"$A" --scene config/quick.ini --log "$LOG" --json --report "$T_DIR/r.json" --bootstrap 50 \
  >"$T_DIR/stdout.json"
check "--json: exit 0" [ $? -eq 0 ]
check "--json on stdout equals --report FILE" cmp -s "$T_DIR/stdout.json" "$T_DIR/r.json"
check "--json: stdout is JSON only (no table)" \
  python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$T_DIR/stdout.json"

# --plot DIR: gnuplot draws PNG and SVG from data files written beside them.
"$A" --scene config/quick.ini --log "$LOG" --plot "$T_DIR/plots" --bootstrap 50 --quiet
check "--plot: exit 0" [ $? -eq 0 ]
for g in X Y; do
  for fig in adev ma; do
    check "--plot: $g-$fig.png is a PNG" \
      [ "$(head -c 8 "$T_DIR/plots/$g-$fig.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ]
    check "--plot: $g-$fig.svg is well-formed XML" xmllint --noout "$T_DIR/plots/$g-$fig.svg"
  done
done
check "--plot: X-adev.dat has one line per tau of the report (plus a header)" \
  [ "$(($(wc -l <"$T_DIR/plots/X-adev.dat") - 1))" -eq "$(json "$T_DIR/r.json" "len(r['gyros'][0]['avar'])")" ]
check "--plot: the model file names its columns and units" \
  grep -q '^# tau_s fit_total_dps N_dps K_dps' "$T_DIR/plots/X-model.dat"
check "--plot: the fitted total at the shortest tau equals the report's N fit within 1 %" \
  python3 - "$T_DIR/plots/X-model.dat" "$T_DIR/r.json" <<'PY'
import json, math, sys
rows = [l.split() for l in open(sys.argv[1]) if not l.startswith("#")]
r = json.load(open(sys.argv[2]))["gyros"][0]
n, k = r["terms"]["N"]["estimate"], r["terms"]["K"]["estimate"]
tau, total = float(rows[0][0]), float(rows[0][1])
expect = math.sqrt(n * n / tau + k * k * tau / 3)  # the continuous-time model; m = 1 differs by O(1/m)
assert abs(total / expect - 1) < 0.01, (total, expect)
PY
(cd "$T_DIR/plots" && gnuplot X.gp) && ok "--plot: the saved script redraws (gnuplot X.gp)" ||
  not_ok "--plot: the saved script redraws (gnuplot X.gp)"
GB_GNUPLOT=/nonexistent/gnuplot "$A" --scene config/quick.ini --log "$LOG" --plot "$T_DIR/p2" \
  --bootstrap 50 --quiet 2>"$T_DIR/e.txt"
st=$?
check "--plot without gnuplot: exit 3 with the apt-get hint (got $st)" \
  exited_saying "$st" 3 "$T_DIR/e.txt" 'gnuplot not found: apt-get install gnuplot-nox'

# An unwritable JUnit path: exit 3, named, before the analysis (outfile_check()).
"$A" --scene config/quick.ini --log "$LOG" --junit /nonexistent/dir/j.xml --bootstrap 50 \
  --quiet 2>"$T_DIR/e.txt"
st=$?
check "unwritable --junit: exit 3 naming the path (got $st)" \
  exited_saying "$st" 3 "$T_DIR/e.txt" '--junit /nonexistent/dir/j.xml: cannot write there: the directory does not exist'

summary test_reports

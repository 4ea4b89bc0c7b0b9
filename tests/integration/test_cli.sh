#!/bin/bash
# test_cli.sh - the programs' file paths and options, no bus needed (runs on the host):
# gyro-sim --out logs, gyro-analyze on logs, CSV and raw records, grids, fit methods,
# --avar-out, characterization without a scene, and bad input with exit codes.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}
A="$BIN/gyro-analyze"

"$BIN/gyro-sim" config/quick.ini --out "$T_DIR/q.log" --t0 1000 --quiet
check "gyro-sim --out: 61441 lines (2 x 30720 samples + end of run)" \
  [ "$(wc -l <"$T_DIR/q.log")" -eq 61441 ]
check "gyro-sim --t0: first timestamp (1000.000000)" \
  [ "$(head -c 19 "$T_DIR/q.log")" = "(0000001000.000000)" ]

# Gyro X's counts as a CSV in LSB: the same exact counts as the log.
python3 - "$T_DIR/q.log" "$T_DIR/x.csv" "$T_DIR/x.s16" <<'PY'
import struct, sys
out = open(sys.argv[2], "w"); raw = open(sys.argv[3], "wb")
out.write("gyro_x_lsb\n")
for line in open(sys.argv[1]):
    f = line.split()[2]
    if not f.startswith("250#"):
        continue
    b = bytes.fromhex(f[4:])
    w = (b[0] | b[1] << 8) & 0x3FFF
    w = w - 0x4000 if w & 0x2000 else w
    out.write("%d\n" % w); raw.write(struct.pack("<h", w))
PY
"$A" --scene config/quick.ini --log "$T_DIR/q.log" --report "$T_DIR/log.json" --quiet
check "log analysis of the quick scene passes" [ $? -eq 0 ]
"$A" --csv "$T_DIR/x.csv" --rate 256 --unit LSB --lsb 0.07326 --scene config/quick.ini \
  --gyro X --report "$T_DIR/csv.json" --quiet
check "CSV record compared with scene gyro X passes" [ $? -eq 0 ]
check "CSV counts give the same AVAR as the CAN log (exact integers both ways)" \
  [ "$(python3 -c 'import json,sys; a=json.load(open(sys.argv[1]))["gyros"][0]["avar"]; b=json.load(open(sys.argv[2]))["gyros"][0]["avar"]; print(a==b)' "$T_DIR/log.json" "$T_DIR/csv.json")" = True ]
"$A" --raw "$T_DIR/x.s16" --format s16 --rate 256 --unit LSB --lsb 0.07326 \
  --report "$T_DIR/raw.json" --quiet
st=$?
check "raw s16 characterization without a scene: exit 0 (got $st)" [ "$st" -eq 0 ]
check "characterization: verdict none, fit auto" \
  [ "$(json "$T_DIR/raw.json" 'r["verdict"] + "," + r["fit"]')" = "none,auto" ]
check "characterization: auto keeps N and K" \
  [ "$(json "$T_DIR/raw.json" '",".join(sorted(r["gyros"][0]["terms"]))')" = "K,N" ]
check "file records have no bus object" [ "$(json "$T_DIR/raw.json" 'r["bus"]')" = None ]

"$A" --scene config/quick.ini --log "$T_DIR/q.log" --taus 0.01,0.1,1,10 \
  --avar-out "$T_DIR/avar.csv" --quiet
check "--avar-out header" \
  [ "$(head -n 1 "$T_DIR/avar.csv")" = "gyro,tau_s,m,clusters,avar,adev,edf,ci_lo,ci_hi" ]
check "--taus list: 4 points per gyro (8 lines + header)" [ "$(wc -l <"$T_DIR/avar.csv")" -eq 9 ]
check "--taus list: tau 0.1 s rounds to m = 26 (0.1016 s)" grep -q '^X,0.1015625,26,' "$T_DIR/avar.csv"
check "--avar-out: ci_lo < adev < ci_hi on every line" python3 - "$T_DIR/avar.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
sys.exit(0 if rows and all(float(r["ci_lo"]) < float(r["adev"]) < float(r["ci_hi"]) for r in rows) else 1)
PY
"$A" --scene config/quick.ini --log "$T_DIR/q.log" --fit slope --report "$T_DIR/slope.json" --quiet
check "--fit slope runs and says so" [ "$(json "$T_DIR/slope.json" 'r["fit"]')" = slope ]
"$A" --scene config/quick.ini --log "$T_DIR/q.log" --estimator non-overlapping --taus decade \
  --report "$T_DIR/nonov.json" --quiet
check "non-overlapping estimator on a decade grid (1-2-4): first m are 1 2 4 10" \
  [ "$(json "$T_DIR/nonov.json" '[p["m"] for p in r["gyros"][0]["avar"]][:4]')" = "[1, 2, 4, 10]" ]

# Bad input: exit 2 and a message naming the place.
printf 'rate\n0.1\n0.2\ninf\n' >"$T_DIR/bad.csv"
"$A" --csv "$T_DIR/bad.csv" --rate 10 --unit deg/s 2>"$T_DIR/err" >/dev/null
st=$?
check "CSV with inf: exit 2 (got $st)" [ "$st" -eq 2 ]
check "CSV with inf: message names file and line 4" grep -q "bad.csv:4:" "$T_DIR/err"
head -n 100 "$T_DIR/q.log" >"$T_DIR/broken.log"
echo "(1000.5) vcan0 250#00" >>"$T_DIR/broken.log"
"$A" --scene config/quick.ini --log "$T_DIR/broken.log" 2>"$T_DIR/err" >/dev/null
st=$?
check "broken log line: exit 2 (got $st)" [ "$st" -eq 2 ]
check "broken log line: message names file and line 101" grep -q "broken.log:101:" "$T_DIR/err"
"$A" --csv "$T_DIR/x.csv" --unit deg/s 2>/dev/null
check "--csv without --rate: usage error, exit 2" [ $? -eq 2 ]
"$A" --scene config/quick.ini --log "$T_DIR/q.log" --taus sometimes 2>/dev/null
check "bad --taus: exit 2" [ $? -eq 2 ]
"$A" --scene config/quick.ini --log /nonexistent.log 2>/dev/null
check "missing log file: exit 3" [ $? -eq 3 ]
for p in gyro-sim gyro-analyze gyro-bench; do
  "$BIN/$p" --help | grep -q '^usage:'
  check "$p --help prints a usage line" [ $? -eq 0 ]
  "$BIN/$p" --version | grep -q '(gyrobench)'
  check "$p --version" [ $? -eq 0 ]
done

# Profiles and the truth file; the bus budget.
printf '[scene]\nrate = 100 Hz\nduration = 10 s\n[gyro X]\nprofile = steps 0 deg/s 2 s, 10 deg/s 3 s\nbias = 0.5 deg/s\nN = 0.05 deg/sqrt(s)\n' >"$T_DIR/prof.ini"
"$BIN/gyro-sim" "$T_DIR/prof.ini" --out "$T_DIR/prof.log" --truth "$T_DIR/truth.csv" --quiet
check "--truth: header and one line per sample (1000 + 1)" [ "$(wc -l <"$T_DIR/truth.csv")" -eq 1001 ]
check "--truth: the step profile is 10 deg/s from t = 2 s, and input = true + bias + N" python3 - "$T_DIR/truth.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
ok = all(float(r["true_dps"]) == (10.0 if int(r["k"]) >= 200 else 0.0) for r in rows)
ok = ok and all(abs(float(r["input_dps"]) - float(r["true_dps"]) - float(r["bias_dps"]) - float(r["N_dps"])) < 1e-8 for r in rows)
ok = ok and all(int(r["counts"]) == round(float(r["input_dps"]) / 0.07326) for r in rows)
sys.exit(0 if ok else 1)
PY
sed 's|^profile = .*|profile = wobble 3 deg/s|' "$T_DIR/prof.ini" >"$T_DIR/badprof.ini"
"$BIN/gyro-sim" "$T_DIR/badprof.ini" --out "$T_DIR/x.log" 2>"$T_DIR/err"
check "bad profile: exit 2 (got $?)" [ $? -eq 2 ] 
check "bad profile: message names file and line 5" grep -q "badprof.ini:5: profile" "$T_DIR/err"
printf '[scene]\nrate = 1 kHz\nduration = 10 s\nbitrate = 500 kbit/s\n[gyro X]\nN = 0.05 deg/sqrt(s)\n[gyro Y]\nN = 0.05 deg/sqrt(s)\n[gyro Z]\nN = 0.05 deg/sqrt(s)\n' >"$T_DIR/heavy.ini"
"$BIN/gyro-sim" "$T_DIR/heavy.ini" --iface vcan0 2>"$T_DIR/err"
st=$?
check "three gyros at 1 kHz on 500 kbit/s: refused, exit 2 (got $st)" [ "$st" -eq 2 ]
check "refusal says what would fit" grep -q "would fit" "$T_DIR/err"
"$BIN/gyro-sim" "$T_DIR/heavy.ini" --out "$T_DIR/heavy.log" 2>"$T_DIR/err"
check "the same scene to a log is not refused" [ $? -eq 0 ]
"$BIN/gyro-sim" "$T_DIR/heavy.ini" --iface nosuch0 --bitrate 1000000 2>"$T_DIR/err"
check "at 1 Mbit/s it fits (then fails on the missing interface, exit 3)" [ $? -eq 3 ]

# A scene with a true-rate profile: the analyzer takes the profile out before estimating.
printf '[scene]\nrate = 256 Hz\nduration = 2 min\n[gyro X]\nprofile = sine 30 deg/s 0.5 Hz\nN = 0.05 deg/sqrt(s)\nK = 0.1 deg/s/sqrt(s)\n' >"$T_DIR/sine.ini"
"$BIN/gyro-sim" "$T_DIR/sine.ini" --out "$T_DIR/sine.log" --quiet
"$A" --scene "$T_DIR/sine.ini" --log "$T_DIR/sine.log" --bootstrap 100 --quiet
check "a 30 deg/s sine profile is taken out: N and K pass (seed 1)" [ $? -eq 0 ]

# Presets: every scene in config/ parses and simulates; the short ones pass their own check
# (datasheet.ini runs through the SENS_AVG filter M = 2: the filtered white basis and the
# filtered bootstrap replicas are what make it pass).
for f in config/*.ini; do
  "$BIN/gyro-sim" "$f" --out /dev/null --quiet
  check "preset $(basename "$f") simulates" [ $? -eq 0 ]
done
for p in arw-only datasheet; do
  "$BIN/gyro-sim" "config/$p.ini" --out "$T_DIR/$p.log" --quiet
  "$A" --scene "config/$p.ini" --log "$T_DIR/$p.log" --bootstrap 100 --quiet
  check "preset $p.ini passes its own check (seed 1)" [ $? -eq 0 ]
done

# G (Gauss-Markov) and V (vibration) end to end: gyro-sim --out, then gyro-analyze --log.
"$BIN/gyro-sim" config/gm-vibration.ini --out "$T_DIR/gv.log" --quiet
"$A" --scene config/gm-vibration.ini --log "$T_DIR/gv.log" --report "$T_DIR/gv.json" --quiet
st=$?
check "gm-vibration.ini: N, G, Tc and V pass (seed 1, exit $st)" [ "$st" -eq 0 ]
check "gm-vibration.ini: report has G.tc (unit s, inside) and V at 12.5 Hz, peak" \
  [ "$(json "$T_DIR/gv.json" 'sorted(r["gyros"][0]["terms"]), r["gyros"][0]["terms"]["G"]["tc"]["unit"], r["gyros"][0]["terms"]["G"]["tc"]["inside"], r["gyros"][0]["terms"]["V"]["frequency_hz"], r["gyros"][0]["terms"]["V"]["amplitude"]')" = "(['G', 'N', 'V'], 's', True, 12.5, 'peak')" ]
check "gm-vibration.ini: the Tc interval brackets the injected 2 s" \
  [ "$(json "$T_DIR/gv.json" 'r["gyros"][0]["terms"]["G"]["tc"]["ci"][0] < 2 < r["gyros"][0]["terms"]["G"]["tc"]["ci"][1]')" = True ]
printf '[scene]\nrate = 100 Hz\nduration = 20 s\n[gyro X]\nN = 0.05 deg/sqrt(s)\nG = 0.01 deg/s 0.2 s\nV = 0.3 deg/s 7 Hz\n' >"$T_DIR/gvt.ini"
"$BIN/gyro-sim" "$T_DIR/gvt.ini" --out /dev/null --truth "$T_DIR/gvt.csv" --quiet
check "--truth: G_dps and V_dps columns; input = bias + N + G + V; |V| <= 0.3" python3 - "$T_DIR/gvt.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
ok = len(rows) == 2000 and all(abs(float(r["input_dps"]) - float(r["N_dps"]) - float(r["G_dps"]) - float(r["V_dps"])) < 1e-8 for r in rows)
ok = ok and max(abs(float(r["V_dps"])) for r in rows) <= 0.3 and all(float(r["K_dps"]) == 0 for r in rows)
sys.exit(0 if ok else 1)
PY
printf '[scene]\nrate = 256 Hz\nduration = 2 min\n[gyro X]\nN = 0.05 deg/sqrt(s)\nG = 0.05 deg/s 1000 s\n' >"$T_DIR/gmfar.ini"
"$BIN/gyro-sim" "$T_DIR/gmfar.ini" --out "$T_DIR/gmfar.log" --quiet
"$A" --scene "$T_DIR/gmfar.ini" --log "$T_DIR/gmfar.log" --bootstrap 50 --report "$T_DIR/gmfar.json" >"$T_DIR/gmfar.txt"
st=$?
check "Tc = 1000 s in a 2 min record: exit 1 (got $st), G and Tc unidentifiable" \
  [ "$st" -eq 1 -a "$(json "$T_DIR/gmfar.json" 'r["gyros"][0]["terms"]["G"]["verdict"] + "," + r["gyros"][0]["terms"]["G"]["tc"]["verdict"]')" = "unidentifiable,unidentifiable" ]
printf '[scene]\nrate = 100 Hz\nduration = 20 s\n[gyro X]\nV = 0.3 deg/s 60 Hz\n' >"$T_DIR/alias.ini"
"$BIN/gyro-sim" "$T_DIR/alias.ini" --out /dev/null 2>"$T_DIR/err"
st=$?
check "V above Nyquist: refused, exit 2 (got $st)" [ "$st" -eq 2 ]
check "V above Nyquist: message names file:line and V" grep -q "alias.ini:5: V" "$T_DIR/err"
"$A" --raw "$T_DIR/x.s16" --format s16 --rate 256 --unit LSB --lsb 0.07326 --terms N,V 2>/dev/null
check "--terms with V but no --vib-hz: exit 2" [ $? -eq 2 ]
# Host reads (read_rate): the paper's 256 SPS part read at 50 Hz for 25 min passes on the
# log path; its N is judged at the read rate (aliasing and the filter's overlap). Lost
# reads in the log are counted exactly (never interpolated), across the counter's wrap.
"$BIN/gyro-sim" config/paper-50hz.ini --out "$T_DIR/paper.log" --t0 1000 --quiet
check "paper-50hz: 75001 reads + end of run" [ "$(wc -l <"$T_DIR/paper.log")" -eq 75002 ]
check "paper-50hz: read instants 20 ms apart" [ "$(sed -n 3p "$T_DIR/paper.log" | cut -c1-19)" = "(0000001000.040000)" ]
"$A" --scene config/paper-50hz.ini --log "$T_DIR/paper.log" --bootstrap 100 \
  --report "$T_DIR/paper.json" --quiet
check "paper-50hz (seed 1): N and B pass at the read rate, exit 0 (got $?)" [ $? -eq 0 ]
check "paper-50hz: 75001 reads at tau0 = 20 ms, N_eff = N sqrt(gain + rounding) with gain > 1" \
  [ "$(json "$T_DIR/paper.json" '(lambda g: g["samples"] == 75001 and abs(g["tau0_s"] - 0.02) < 1e-15 and g["n_gain"] > 1.02 and g["terms"]["N"]["effective"] > 0.0567)(r["gyros"][0])')" = True ]
# drop read 10 and reads 48..50 (internal samples 245..261: across the 255 -> 0 wrap)
awk 'NR != 11 && (NR < 49 || NR > 51)' "$T_DIR/paper.log" >"$T_DIR/paper-lost.log"
"$A" --scene config/paper-50hz.ini --log "$T_DIR/paper-lost.log" --bootstrap 100 \
  --report "$T_DIR/paper-lost.json" --quiet
check "paper-50hz with 4 reads removed: lost 4, frames 74997, timeline still 75001" \
  [ "$(json "$T_DIR/paper-lost.json" '(lambda g: g["lost_samples"] == 4 and g["frames"] == 74997 and g["samples"] == 75001 and g["missing_samples"] == 4)(r["gyros"][0])')" = True ]
# reads twice as fast as the device: the repeats (ND = 0) are dropped, the record is the
# internal samples, the same numbers as reading at the internal rate
printf '[scene]\nrate = 256 Hz\nread_rate = 512 Hz\nduration = 2 min\n[gyro X]\nN = 0.05 deg/sqrt(s)\nK = 0.1 deg/s/sqrt(s)\n' >"$T_DIR/fastread.ini"
printf '[scene]\nrate = 256 Hz\nduration = 2 min\n[gyro X]\nN = 0.05 deg/sqrt(s)\nK = 0.1 deg/s/sqrt(s)\n' >"$T_DIR/sameread.ini"
"$BIN/gyro-sim" "$T_DIR/fastread.ini" --out "$T_DIR/fastread.log" --quiet
"$BIN/gyro-sim" "$T_DIR/sameread.ini" --out "$T_DIR/sameread.log" --quiet
check "read at 512 Hz: 61440 frames + end of run" [ "$(wc -l <"$T_DIR/fastread.log")" -eq 61441 ]
"$A" --scene "$T_DIR/fastread.ini" --log "$T_DIR/fastread.log" --bootstrap 100 --report "$T_DIR/fastread.json" --quiet
check "read at 512 Hz: passes (exit $?)" [ $? -eq 0 ]
"$A" --scene "$T_DIR/sameread.ini" --log "$T_DIR/sameread.log" --bootstrap 100 --report "$T_DIR/sameread.json" --quiet
check "read at 512 Hz: the AVAR of the 30720 internal samples, as read at 256 Hz" \
  [ "$(python3 -c 'import json,sys; a=json.load(open(sys.argv[1]))["gyros"][0]; b=json.load(open(sys.argv[2]))["gyros"][0]; print(a["avar"]==b["avar"] and a["samples"]==30720 and a["duplicates"]==0)' "$T_DIR/fastread.json" "$T_DIR/sameread.json")" = True ]
printf '[scene]\nrate = 256 Hz\nread_rate = 1 Hz\nduration = 1 min\n[gyro X]\n' >"$T_DIR/r256.ini"
"$BIN/gyro-sim" "$T_DIR/r256.ini" --out /dev/null 2>"$T_DIR/err"
check "read_rate 1 Hz of 256 Hz (r = 256 > 128): exit 2 (got $?)" [ $? -eq 2 ]
check "r > 128: message names file, line 3 and the key" grep -q "r256.ini:3: read_rate" "$T_DIR/err"

summary test_cli

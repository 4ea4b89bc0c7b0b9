#!/bin/bash
# test_hostile_cli.sh - the command-line part of the hostile-input catalogue (issue 13):
# tests/hostile/cli/cases.txt, one misuse per line with its expected exit and message
# (numbers read whole or refused with the option and its range, words with their list,
# records read as they are or refused: columns, decimal commas, gaps, wrong raw formats,
# units accepted, conflicting or repeated options refused naming both, the tau grid's
# thinning, dropping and rounding said, a scene's unknown key with every known key).
# Each runs under a timeout on the host (no bus: live cases are refused before opening
# the interface) and must exit as listed (never a crash >= 128 or a hang 124), print the
# message, and after a refusal (exit 2) leave no output file behind; after another
# failure (exit 3) no report but one whose verdict is "error".
#   tests/integration/test_hostile_cli.sh
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}
TMO=60

"$BIN/gyro-sim" config/quick.ini --out "$T_DIR/q.log" --quiet
python3 - "$T_DIR" <<'PY'
import random, struct, sys
d = sys.argv[1]
rng = random.Random(13)
x = [rng.gauss(0.0, 0.5) for _ in range(3000)]
open(d + "/x.csv", "w").write("rate_dps\n" + "".join("%.6f\n" % v for v in x))
open(d + "/other.csv", "w").write("rate_dps\n" + "".join("%.6f\n" % v for v in x))
open(d + "/x.s16", "wb").write(b"".join(struct.pack("<h", int(round(v / 0.07326))) for v in x))
open(d + "/noterms.ini", "w").write("[scene]\nrate = 100 Hz\nduration = 30 s\n[gyro X]\n")
# records read silently wrong on main: several columns, decimal commas, gaps, wrong formats
t = [3599.99 + i * 0.01 for i in range(3000)]
open(d + "/multi.csv", "w").write("time_s,rate_dps,temp_c\n" + "".join(
    "%.2f,%.6f,25.0\n" % (a, v) for a, v in zip(t, x)))
open(d + "/comma.csv", "w").write("".join(("%.6f\n" % v).replace(".", ",") for v in x))
open(d + "/semi.csv", "w").write("t;rate\n" + "".join(
    ("%.2f;%.6f\n" % (i * 0.01, v)).replace(".", ",") for i, v in enumerate(x)))
g = ["time,rate_dps"]
for i, v in enumerate(x):
    if 1000 <= i < 1010:  # ten deleted lines: one time gap
        continue
    g.append("%.2f,%s" % (i * 0.01, ["", "nan", "NA"][i % 3] if i % 500 == 7 else "%.6f" % v))
open(d + "/gaps.csv", "w").write("\n".join(g) + "\n")
open(d + "/f32.bin", "wb").write(b"".join(struct.pack("<f", v) for v in x))
open(d + "/f32odd.bin", "wb").write(b"".join(struct.pack("<f", v) for v in x[:2999]))
# f32 near a constant (read as f64 it is not absurd: about 3e-5 deg/s); gyro-sim's GYRO_OUT
# counts of the quick.ini log as raw s16 (a device record that must be read)
open(d + "/f32c.bin", "wb").write(b"".join(struct.pack("<f", 0.5 + 0.02 * v) for v in x))
counts = []
log = open(d + "/q.log").read().splitlines()
for ln in log:
    i, _, h = ln.split()[2].partition("#")
    if i == "250":
        w = int(h[2:4] + h[0:2], 16) & 0x3FFF
        counts.append(w - 0x4000 if w & 0x2000 else w)
open(d + "/sim.s16", "wb").write(b"".join(struct.pack("<h", c) for c in counts))
# a new user's files: a BOM, UTF-16, CAN FD and error frames in a candump log
text = "rate_dps\n" + "".join("%.6f\n" % v for v in x)
open(d + "/bom.csv", "w", encoding="utf-8-sig").write(text)
open(d + "/u16.csv", "w", encoding="utf-16").write(text)
open(d + "/u16le.csv", "w", encoding="utf-16-le").write(text)
open(d + "/u16.ini", "w", encoding="utf-16").write(open("tests/hostile/scenes/crlf.ini").read())
open(d + "/u16.log", "w", encoding="utf-16").write("\n".join(log[:100]) + "\n")
fd, err, badfd = [], [], []
for k, ln in enumerate(log):
    for out in (fd, err, badfd):
        out.append(ln)
    if k % 100 == 50:
        t = ln.split()[0]
        fd.append(t + " vcan0 123##1" + "11" * 16)
        err.append(t + " vcan0 20000080#0000000000000000")
        badfd.append(t + " vcan0 123##1" + "11" * 15)
for name, lines in (("fd", fd), ("errf", err), ("badfd", badfd)):
    open(d + "/" + name + ".log", "w").write("\n".join(lines) + "\n")
PY
"$BIN/gyro-sim" tests/hostile/scenes/crlf.ini --out "$T_DIR/crlf.log" --quiet

# one EXIT MESSAGE COMMAND: run COMMAND (placeholders replaced) and judge it.
one() {
  local want=$1 msg=$2 cmd=$3 st ok=1 why=""
  local -a args
  cmd=${cmd//@T/$T_DIR}
  cmd=${cmd//@LOG/$T_DIR/q.log}
  cmd=${cmd//@CSV/$T_DIR/x.csv}
  cmd=${cmd//@S16/$T_DIR/x.s16}
  cmd=${cmd//@NOTERMS/$T_DIR/noterms.ini}
  msg=${msg//@T/$T_DIR}
  msg=${msg//@CSV/$T_DIR/x.csv}
  msg=${msg//@NOTERMS/$T_DIR/noterms.ini}
  eval "args=($cmd)"
  rm -rf "$T_DIR"/out*
  timeout $TMO nice -n 10 "$BIN/${args[0]}" "${args[@]:1}" >"$T_DIR/stdout" 2>"$T_DIR/err"
  st=$?
  [ "$st" -eq "$want" ] || { ok=0; why="exit $st, want $want"; }
  case $msg in
  json:*)
    [ "$(json "$T_DIR/out.json" "${msg#json: }" 2>&1)" = True ] || { ok=0; why="$why; $msg false"; } ;;
  *) grep -qF -- "$msg" "$T_DIR/err" || { ok=0; why="$why; message not said"; } ;;
  esac
  if [ "$want" -eq 2 ] && compgen -G "$T_DIR/out*" >/dev/null; then
    ok=0
    why="$why; wrote $(cd "$T_DIR" && echo out*)"
  elif [ "$want" -ne 0 ] && [ -e "$T_DIR/out.json" ] &&
    [ "$(json "$T_DIR/out.json" 'r["verdict"]')" != error ]; then
    ok=0
    why="$why; wrote a report whose verdict is not error"
  fi
  local said
  said=$(head -n 1 "$T_DIR/err" | cut -c1-160)
  if [ "$ok" -eq 1 ]; then
    ok "${args[0]} ${cmd#* }: exit $st, '$said'"
  else
    not_ok "${args[0]} ${cmd#* }: ${why#; } (said '$said')"
  fi
}

while IFS= read -r line; do
  case $line in '' | '#'*) continue ;; esac
  want=${line%% | *}
  rest=${line#* | }
  msg=${rest%% | *}
  cmd=${rest#* | }
  one "$want" "$msg" "$cmd"
done <tests/hostile/cli/cases.txt

summary test_hostile_cli

#!/bin/bash
# bench_allantools.sh - the whole process against allantools (`make bench` runs it):
#   ALLANTOOLS=DIR tests/perf/bench_allantools.sh
# DIR is a checkout of aewallin/allantools (the folder holding the allantools package; it is
# never copied into this repository), else an allantools importable by /usr/bin/python3.
# allantools needs numpy and scipy (Debian python3-numpy python3-scipy: scripts/deps.sh
# bench). Without them the section says so and skips (exit 0).
#
# The same files, whole processes (start-up, reading, work, writing), one after the other,
# GB_REPEAT (3) runs each, the median wall time and ratio printed:
#   1. 1e7 int16 counts (white N plus a random walk, seeded), --raw s16 at 256 Hz:
#      gyro-analyze's default analysis (exact AVAR on the octave grid, fit, 200 bootstrap
#      replicas, verdict, --avar-out) against allantools.oadev(taus="octave") on the same
#      file read by numpy (np.fromfile, the counts times the LSB: fractional frequency).
#   2. the same with --bootstrap 20 (the fewest replicas gyro-analyze takes).
#   3. the deviation table alone (gyro-analyze --deviation), when this build has it.
# Nothing is asserted: it measures. Env: GB_BIN (bin), GB_REPEAT (3), GB_N (10000000).
set -u
cd "$(dirname "$0")/../.." || exit 2
BIN=${GB_BIN:-bin}
REPEAT=${GB_REPEAT:-3}
N=${GB_N:-10000000}
PY=/usr/bin/python3
echo
echo "== 5. Whole process against allantools (same files, one after the other, $REPEAT runs each)"
if [ -n "${ALLANTOOLS:-}" ]; then
  if [ ! -f "$ALLANTOOLS/allantools/__init__.py" ]; then
    echo "   skipped: ALLANTOOLS=$ALLANTOOLS holds no allantools/__init__.py"
    exit 0
  fi
  export PYTHONPATH="$ALLANTOOLS${PYTHONPATH:+:$PYTHONPATH}"
fi
if ! "$PY" -c 'import numpy, scipy, allantools' 2>/dev/null; then
  echo "   skipped: no allantools for $PY (set ALLANTOOLS=DIR to a checkout of"
  echo "   aewallin/allantools; it needs python3-numpy and python3-scipy: scripts/deps.sh bench)"
  exit 0
fi
D=$(mktemp -d "${TMPDIR:-/tmp}/gyrobench-allan.XXXXXX")
trap 'rm -rf "$D"' EXIT
"$PY" - "$D/counts.s16" "$N" <<'EOF'
import sys
import numpy as np
rng = np.random.default_rng(20260101)
n = int(sys.argv[2])
c = rng.normal(0.0, 40.0, n) + np.cumsum(rng.normal(0.0, 0.01, n))
np.clip(np.round(c), -8191, 8191).astype("<i2").tofile(sys.argv[1])
EOF
cat >"$D/oadev.py" <<'EOF'
import sys
import numpy as np
import allantools
y = np.fromfile(sys.argv[1], dtype="<i2") * 0.07326
taus, ad, ade, ns = allantools.oadev(y, rate=256.0, data_type="freq", taus="octave")
np.savetxt(sys.argv[2], np.column_stack([taus, ad, ns]), delimiter=",")
EOF
echo "   $N int16 counts ($(($(stat -c %s "$D/counts.s16") / 1000000)) MB), 256 Hz; allantools $("$PY" -c \
  'import allantools; print(getattr(allantools, "__version__", "(no version)"))' 2>/dev/null), numpy" \
  "$("$PY" -c 'import numpy; print(numpy.__version__)')"
echo "   load average at start: $(cut -d' ' -f1-3 /proc/loadavg), nproc $(nproc)"

median() { sort -g | awk '{v[NR]=$1} END {print (NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2)}'; }

# wall CMD...: the median wall time of REPEAT runs of CMD (its output discarded).
wall() {
  local t0 t1
  for _ in $(seq "$REPEAT"); do
    t0=$EPOCHREALTIME
    "$@" >/dev/null 2>"$D/err" || { echo "   failed: $* ($(head -c 300 "$D/err"))" >&2; }
    t1=$EPOCHREALTIME
    awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}'
  done | median
}

RAW=(--raw "$D/counts.s16" --format s16 --rate 256 --unit LSB --lsb 0.07326 --taus octave)
t_at=$(wall "$PY" "$D/oadev.py" "$D/counts.s16" "$D/at.csv")
row() { # LABEL SECONDS
  awk -v l="$1" -v g="$2" -v a="$t_at" \
    'BEGIN {printf "   %-52s %8.2f s   allantools oadev %6.2f s   ratio %6.2fx %s\n", l, g, a, a / g,
      (g < a ? "faster" : "slower")}'
}
printf '   %-52s %10s   %s\n' "gyro-analyze (whole process)" "wall" "allantools (whole process)"
row "default analysis (200 bootstrap replicas)" \
  "$(wall "$BIN/gyro-analyze" "${RAW[@]}" --avar-out "$D/ga.csv" -q)"
row "--bootstrap 20" "$(wall "$BIN/gyro-analyze" "${RAW[@]}" --avar-out "$D/ga.csv" --bootstrap 20 -q)"
if "$BIN/gyro-analyze" --help 2>&1 | grep -q -- '--deviation'; then
  row "deviation table (--deviation adev --bootstrap 20)" \
    "$(wall "$BIN/gyro-analyze" "${RAW[@]}" --deviation adev --bootstrap 20 -q)"
else
  echo "   deviation table: this gyro-analyze has no --deviation (skipped)"
fi
echo "   (ratio = allantools' wall / gyro-analyze's: above 1, gyro-analyze is faster)"

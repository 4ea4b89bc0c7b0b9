#!/bin/bash
# test_stats.sh - the statistics commands of gyro-bench (host, no bus): the 50-seed
# calibration of the coefficient intervals (quick.ini and calib-b.ini, a scene with B),
# the sweep as a job list (--jobs, each job run on its own, merge) against the local run,
# and the planner's output.
#
# Calibration tolerance (bench/calib.h): X, the runs of 50 whose 95 % interval holds
# the effective truth, is Bin(50, 0.95) for honest intervals; --check fails a term when
# X < 42 (P(X < 42) = 0.00076 < 0.001), or when |bias| > 3.29 SE (two-sided 0.1 %). No
# upper limit exists at 50 runs (P(X = 50) = 0.077): over-wide intervals are not caught
# here (make check-stats, 200 runs, prints the coverage for that). 50 runs x 2 scenes x
# 4 + 2 terms: the chance that an honest set of intervals fails some check is below 1 %.
# Bootstrap: 100 replicas here (200 in check-stats) to keep the test near a minute.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
GB="${GB_BIN:-bin}/gyro-bench"

for scene in quick calib-b; do
  "$GB" calibrate "config/$scene.ini" --runs 50 --bootstrap 100 --check \
    --out "$T_DIR/cal-$scene" >"$T_DIR/cal-$scene.txt"
  st=$?
  cat "$T_DIR/cal-$scene.txt"
  check "calibrate $scene, 50 seeds: every term covers >= 42/50 and |bias| <= 3.29 SE (exit $st)" \
    [ "$st" -eq 0 ]
  rows=$(grep -c '^| [A-Za-z0-9_.-]* | [NKBRQGV] | 50 |' "$T_DIR/cal-$scene.txt")
  want=$(grep -c '^[NKBRQGV] *=' "config/$scene.ini")
  check "calibrate $scene: one table row per injected term ($rows of $want)" [ "$rows" -eq "$want" ]
done

# A small scene for the sweep: 1 gyro, 20 s at 128 Hz.
cat >"$T_DIR/small.ini" <<INI
[scene]
rate     = 128 Hz
duration = 20 s
seed     = 3
[gyro X]
N = 0.05 deg/sqrt(s)
K = 0.1 deg/s/sqrt(s)
INI
"$GB" tradeoff "$T_DIR/small.ini" --runs 3 --bootstrap 20 --workers 2 --out "$T_DIR/local" \
  >"$T_DIR/local.md" 2>"$T_DIR/local.err"
st=$?
cat "$T_DIR/local.err"
check "tradeoff runs locally (exit $st)" [ "$st" -eq 0 ]
check "tradeoff: the grid=all skip is said" grep -q "grid=all skipped" "$T_DIR/local.err"
check "tradeoff: summary.csv, summary.md, tradeoff.gp written" \
  test -s "$T_DIR/local/summary.csv" -a -s "$T_DIR/local/summary.md" -a -s "$T_DIR/local/tradeoff.gp"
if command -v gnuplot >/dev/null; then
  check "tradeoff: the plot is drawn" test -s "$T_DIR/local/tradeoff.png"
fi
n=$(tail -n +2 "$T_DIR/local/summary.csv" | wc -l)
check "tradeoff: 8 settings x 2 terms in the summary ($n)" [ "$n" -eq 16 ]

"$GB" tradeoff "$T_DIR/small.ini" --runs 3 --bootstrap 20 --jobs --out "$T_DIR/jobs" >"$T_DIR/jobs.txt"
check "tradeoff --jobs: one command per job (8 settings x 3 runs)" [ "$(wc -l <"$T_DIR/jobs.txt")" -eq 24 ]
check "tradeoff --jobs: each a --only S:R job" grep -q -- "--only 8:2 --out $T_DIR/jobs\$" "$T_DIR/jobs.txt"
tac "$T_DIR/jobs.txt" | bash # in reverse order: the order must not matter
"$GB" merge "$T_DIR/jobs" >/dev/null
check "merge exits 0" [ $? -eq 0 ]
# every column but the wall time (the last) is the same as the local run's
cut -d, -f1-15 "$T_DIR/local/summary.csv" >"$T_DIR/a.csv"
cut -d, -f1-15 "$T_DIR/jobs/summary.csv" >"$T_DIR/b.csv"
check "merge of the job list = the local run (all but wall time)" cmp -s "$T_DIR/a.csv" "$T_DIR/b.csv"

out=$("$GB" plan config/quick.ini --target K=10% --target N=1%)
echo "$out"
check "plan: a record length per gyro and target" [ "$(echo "$out" | grep -c 'record [0-9.]* s')" -eq 4 ]
check "plan: K=10% needs 10 min of quick.ini (EDF model)" \
  grep -q "gyro X K: .*target +-10 %: record 600 s" <<<"$out"
check "plan: the analysis time" grep -q "about [0-9.]* s on this machine" <<<"$out"
check "plan: the bus load" grep -q "bus: bus load 13.8 % of 500 kbit/s" <<<"$out"
"$GB" plan config/quick.ini --target K=200% 2>/dev/null
check "plan: a target of 200 % is refused (exit 2)" [ $? -eq 2 ]
"$GB" plan config/quick.ini 2>/dev/null
check "plan: no target is refused (exit 2)" [ $? -eq 2 ]
summary test_stats

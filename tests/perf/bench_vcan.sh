#!/bin/bash
# bench_vcan.sh - the bench's speed over real SocketCAN (vcan), with real can-utils, in
# one run (`make bench` calls it inside vcan-setup):
#   ./vcan-setup --auto vcan0 -- tests/perf/bench_vcan.sh
#
# 3. Capture: a rate ladder (a 2-gyro scene at 256 Hz = 512 frames/s, sent paced by
#    gyro-sim --speed 1..32 (2 s of wall time each), then --fast), received at the same time by gyro-analyze (via
#    gyro-bench run) and by `candump -L > file` on the same traffic. Per rung: the rate
#    offered (the frames sent over the span of candump's timestamps), the frames each receiver
#    lost (analyzer: lost_samples of its report; candump: frames missing from its log).
# 4. End to end: config/seed-imu.ini (3 gyros, 25 min = 1500 s of record) through vcan
#    with gyro-bench run --fast (capture + analysis, 200 bootstrap replicas): wall time, and
#    the sender's system calls (frames per sendmmsg call, printed by gyro-sim).
#    Pacing: gyro-sim paced in real time at 256 Hz and 1 kHz (one gyro), its own lateness
#    percentiles (printed by gyro-sim), and the gaps between frames measured from
#    candump's timestamps, side by side with `cangen -g` at the same period.
# Both receivers get the same receive buffer, 8 MiB (gyro-analyze's default; candump -r).
# Nothing here is asserted: it measures. Env: GB_IFACE (vcan0), GB_REPEAT (3 per rung).
set -u
cd "$(dirname "$0")/../.." || exit 2
IF=${GB_IFACE:-vcan0}
BIN=${GB_BIN:-bin}
REPEAT=${GB_REPEAT:-3}
RCVBUF=8388608
D=$(mktemp -d "${TMPDIR:-/tmp}/gyrobench-perf.XXXXXX")
trap 'rm -rf "$D" "${SHM:-}"' EXIT
# In the sandbox the kernel is ours: allow the 8 MiB receive buffers, and write candump's
# log to the sandbox's own tmpfs (a hostfs write is a slow system call there).
SHM=""
if [ "${VCAN_SETUP_MODE:-}" = sandbox ]; then
  [ -w /proc/sys/net/core/rmem_max ] && echo 16777216 >/proc/sys/net/core/rmem_max
  [ -d /dev/shm ] && [ -w /dev/shm ] && SHM=$(mktemp -d /dev/shm/gb-perf.XXXXXX)
fi
LOGDIR=${SHM:-$D}

now() { echo "$EPOCHREALTIME"; } # bash 5: no process (a process costs ~0.1 s in UML)

echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg) (inside the sandbox: its own)"
echo "vcan: mode ${VCAN_SETUP_MODE:-native}, kernel $(uname -r), nproc $(nproc) inside" \
  "(the sandbox is user-mode Linux: one CPU, system calls ~35 us)"

# candump_start LOG: candump -L with the receivers' common buffer, in the background.
candump_start() {
  candump -r "$RCVBUF" -L "$IF" >"$1" &
  CD_PID=$!
  sleep 0.5
}
candump_stop() {
  sleep 0.3
  kill -INT "$CD_PID" 2>/dev/null
  wait "$CD_PID" 2>/dev/null
}

# ladder_scene SPEED: 2 gyros at 256 Hz, 2 s of wall time at SPEED.
LADDER_HZ=256
LADDER_S=2
ladder_scene() {
  printf '[scene]\nname = ladder\nrate = %s Hz\nduration = %s s\nseed = 1\n' "$LADDER_HZ" \
    "$((LADDER_S * $1))"
  printf '[gyro X]\ncan_id = 0x250\nN = 0.05 deg/sqrt(s)\n'
  printf '[gyro Y]\ncan_id = 0x251\nN = 0.05 deg/sqrt(s)\n'
}

# rung SPEED MODE: one run; prints "offered_fps analyzer_lost candump_lost expected".
rung() {
  local speed=$1 mode=$2 log="$LOGDIR/rung.log" sc="$D/ladder.ini"
  ladder_scene "$speed" >"$sc"
  candump_start "$log"
  "$BIN/gyro-bench" run "$sc" --iface "$IF" $mode --bootstrap 20 --report "$D/rung.json" \
    >"$D/rung.txt" 2>&1
  candump_stop
  # analyzer: "gyro X  id 0x250  frames N  lost L ..." lines of its table; candump: the log
  local exp=$((2 * LADDER_HZ * LADDER_S * speed))
  awk -v want="$exp" 'FNR == NR { if ($1 == "gyro" && $5 == "frames") { fr += $6; lost += $8 }; next }
    NF == 3 && ($3 ~ /^25[01]#/) { t = substr($1, 2, length($1) - 2) + 0; if (!n) t0 = t; t1 = t; n++ }
    END { printf "%.0f %d %d %d\n", (want - 1) / (t1 - t0), lost + (want - fr - lost), want - n, want }' \
    "$D/rung.txt" "$log"
}

median() { sort -n | awk '{v[NR]=$1} END {print (NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2)}'; }

echo
echo "== 3. Capture: highest loss-free frame rate, gyro-analyze and candump -L on the same traffic"
echo "   2 gyros at $LADDER_HZ Hz ($((2 * LADDER_HZ)) frames/s at speed 1), $LADDER_S s of nominal wall time per"
echo "   rung, $REPEAT runs per rung; nominal = the rate gyro-sim is asked for; offered = frames"
echo "   sent / span of candump's timestamps (median of the runs); lost frames of each run"
echo "   (sequence gaps for gyro-analyze, missing lines for candump); 8 MiB receive buffers"
echo
printf '   %-10s %8s %13s %13s | %-20s | %-20s\n' "sender" "frames" "nominal" "offered" \
  "gyro-analyze lost" "candump -L lost"
for s in 1 2 4 8 16 32 fast; do
  if [ "$s" = fast ]; then sp=32 mode=--fast; else sp=$s mode="--speed $s"; fi
  rm -f "$D/offered"
  al="" cl="" exp=0
  for _ in $(seq "$REPEAT"); do
    read -r off a c exp < <(rung "$sp" "$mode")
    echo "$off" >>"$D/offered"
    al="$al $a" cl="$cl $c"
  done
  label=$([ "$s" = fast ] && echo "--fast" || echo "--speed $s")
  nominal=$([ "$s" = fast ] && echo "unpaced" || echo "$((2 * LADDER_HZ * s)) fr/s")
  printf '   %-10s %8d %13s %8.0f fr/s | %-20s | %-20s\n' "$label" "$exp" "$nominal" \
    "$(median <"$D/offered")" "${al# }" "${cl# }"
done
echo "   (lost: frames per run, one figure per run; the sender retries ENOBUFS, so a loss"
echo "    is always the receiver's: its socket buffer overflowed while it did not run)"

echo
echo "== 4a. End to end: config/seed-imu.ini (3 gyros x 75000 samples, 1500 s of record)"
echo "   gyro-bench run --fast (capture, exact AVAR, fit, 200 bootstrap replicas), $REPEAT runs"
echo "   capture = span of candump's timestamps of the run (first to last frame); the rest"
echo "   of the wall time is start-up and the analysis after the end-of-run frame"
rm -f "$D/e2e"
for _ in $(seq "$REPEAT"); do
  candump_start "$LOGDIR/seed.log"
  t0=$(now)
  "$BIN/gyro-bench" run config/seed-imu.ini --iface "$IF" --fast --report "$D/seed.json" \
    >"$D/seed.txt" 2>&1
  st=$?
  t1=$(now)
  candump_stop
  awk -v a="$t0" -v b="$t1" -v st="$st" 'FNR == NR { if ($1 == "gyro" && $5 == "frames") lost += $8; next }
    NF == 3 && ($3 ~ /^25[012]#/) { t = substr($1, 2, length($1) - 2) + 0; if (!n) t0 = t; t1 = t; n++ }
    END { w = b - a; s = t1 - t0
      printf "   run: %.2f s wall (capture %.2f s, %.0f frames/s; the rest %.2f s), exit %d, " \
        "analyzer lost %d samples, candump lost %d frames; %.0fx real time\n",
        w, s, n / s, w - s, st, lost, 225000 - n, 1500 / w }' "$D/seed.txt" "$LOGDIR/seed.log"
  awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}' >>"$D/e2e"
  sed -n 's/^gyro-sim: \(.*send system calls.*\)/   sender: \1 (sendmmsg)/p' "$D/seed.txt"
done
awk -v w="$(median <"$D/e2e")" \
  'BEGIN {printf "   median %.2f s wall for 1500 s of record: %.0fx real time\n", w, 1500 / w}'

# gaps LOG ID PERIOD_S LABEL: percentiles of |gap - period| between frames of ID.
# (awk and sort, not python: starting python3 takes ~6 s in the sandbox)
gaps() {
  local rate
  rate=$(awk -v id="$2#" -v per="$3" -v out="$D/gaps" 'NF == 3 && index($3, id) == 1 {
      t = substr($1, 2, length($1) - 2) + 0
      if (n) { g = t - prev - per; print (g < 0 ? -g : g) > out } else t0 = t
      prev = t; n++ }
    END { printf "%d %.2f", n, (n - 1) / (prev - t0) }' "$1")
  sort -g "$D/gaps" | awk -v label="$4" -v per="$3" -v rate="$rate" '{ d[++m] = $1 }
    END { split(rate, r, " ")
      printf "   %-20s %6d frames %9.2f Hz (nominal %.2f)  |gap - period| p50 %.3f ms, " \
        "p99 %.3f ms, p99.9 %.3f ms, max %.3f ms\n", label, r[1], r[2], 1 / per,
        1e3 * d[int(0.5 * m) + 1], 1e3 * d[int(0.99 * m) + 1], 1e3 * d[int(0.999 * m) + 1], 1e3 * d[m] }'
}

echo
echo "== 4b. Pacing jitter: gyro-sim paced in real time (absolute deadlines) and cangen -g"
echo "   (relative sleeps), one frame per period, recorded by candump; gaps from candump's"
echo "   timestamps (the same instrument for both); gyro-sim's own lateness line below"
for spec in "256 20 3.90625" "1000 10 1"; do
  read -r hz secs gap_ms <<<"$spec"
  n=$((hz * secs))
  printf '[scene]\nrate = %s Hz\nduration = %s s\n[gyro X]\ncan_id = 0x250\nN = 0.05 deg/sqrt(s)\n' \
    "$hz" "$secs" >"$D/pace.ini"
  candump_start "$LOGDIR/pace.log"
  "$BIN/gyro-sim" "$D/pace.ini" --iface "$IF" --no-end 2>"$D/pace.txt"
  cangen "$IF" -g "$gap_ms" -n "$n" -I 300 -L 8 -D i
  candump_stop
  echo
  echo "   $hz Hz, $n frames each:"
  gaps "$LOGDIR/pace.log" 250 "$(awk -v h="$hz" 'BEGIN {print 1 / h}')" "gyro-sim"
  gaps "$LOGDIR/pace.log" 300 "$(awk -v g="$gap_ms" 'BEGIN {print g / 1000}')" "cangen -g $gap_ms"
  sed -n 's/^gyro-sim: pacing/   gyro-sim lateness (its own): pacing/p' "$D/pace.txt"
done
echo
echo "bench_vcan: done"

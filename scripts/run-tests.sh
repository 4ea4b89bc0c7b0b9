#!/bin/bash
# run-tests.sh - run every test of gyrobench and print one summary line.
#
#   scripts/run-tests.sh [--unit-only] UNIT_TEST_BINARY...
#
# 1. The cmocka unit tests (ASan + UBSan builds), on the host.
# 2. vcan-setup's own tests (they boot the user-mode-Linux sandbox explicitly).
# 3. The bench's integration tests over real SocketCAN, inside ./vcan-setup --auto
#    (native vcan where the kernel has it, else the sandbox).
# The last line is "tests: N passed, M failed"; the exit status is non-zero on any failure.
set -u
cd "$(dirname "$0")/.." || exit 2

unit_only=0
if [ "${1:-}" = --unit-only ]; then
  unit_only=1
  shift
fi
passed=0
failed=0
failed_names=()

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# Count cmocka's "[  PASSED  ] N test(s)." and "[  FAILED  ] N test(s)" lines.
run_unit() {
  local bin=$1 out p f
  out=$("$bin" 2>&1)
  local st=$?
  echo "$out"
  p=$(echo "$out" | sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' | tail -n 1)
  f=$(echo "$out" | sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' | tail -n 1)
  passed=$((passed + ${p:-0}))
  failed=$((failed + ${f:-0}))
  if [ "$st" -ne 0 ] && [ -z "$f" ]; then
    failed=$((failed + 1)) # crashed, or a sanitizer stopped it
  fi
  [ "$st" -eq 0 ] || failed_names+=("$(basename "$bin")")
}

# Count a TAP-style script's "NAME: N passed, M failed" line. Output is shown live and
# kept in a temporary file (tee to a file, never to /dev/stderr: reopening a redirected
# stream would truncate the caller's log).
run_script() {
  local name=$1 out p f tmp
  shift
  tmp=$(mktemp)
  "$@" 2>&1 | tee "$tmp"
  out=$(cat "$tmp")
  rm -f "$tmp"
  p=$(echo "$out" | sed -n 's/^[a-z0-9_-]*: \([0-9]*\) passed, \([0-9]*\) failed$/\1/p' | tail -n 1)
  f=$(echo "$out" | sed -n 's/^[a-z0-9_-]*: \([0-9]*\) passed, \([0-9]*\) failed$/\2/p' | tail -n 1)
  passed=$((passed + ${p:-0}))
  failed=$((failed + ${f:-0}))
  if [ -z "$p" ] && [ -z "$f" ]; then
    failed=$((failed + 1))
    failed_names+=("$name (no summary)")
  elif [ "${f:-0}" -ne 0 ]; then
    failed_names+=("$name")
  fi
}

echo "== unit tests (ASan + UBSan)"
for t in "$@"; do
  run_unit "$t"
done

if [ "$unit_only" -eq 0 ]; then
  echo "== the test scripts: no check with its message test outside it"
  run_script check-tests scripts/check-tests.sh
  echo "== programs on files (host)"
  run_script cli tests/integration/test_cli.sh
  run_script reports tests/integration/test_reports.sh
  run_script characterize tests/integration/test_characterize.sh
  run_script man tests/integration/test_man.sh
  run_script hostile tests/integration/test_hostile.sh
  run_script hostile-files tests/integration/test_hostile_files.sh
  run_script hostile-cli tests/integration/test_hostile_cli.sh
  run_script misuse tests/integration/test_misuse.sh
  run_script catalogue tests/integration/test_catalogue.sh
  run_script hardening tests/integration/test_hardening.sh
  run_script stats tests/integration/test_stats.sh
  run_script floor tests/integration/test_floor.sh
  run_script devtable tests/integration/test_devtable.sh
  run_script nointervals tests/integration/test_nointervals.sh
  echo "== what a log cannot say: a wrong --speed, a cut capture, bad timestamps, ASC"
  run_script unseen tests/integration/test_unseen.sh
  run_script autofit tests/integration/test_autofit.sh
  run_script familywise tests/integration/test_familywise.sh
  run_script map tests/integration/test_map.sh
  run_script staircase tests/integration/test_staircase.sh
  run_script misfit tests/integration/test_misfit.sh
  run_script family tests/integration/test_family.sh
  run_script dbc tests/integration/test_dbc.sh
  echo "== fuzzing (libFuzzer, 5 s per target; make fuzz for longer)"
  run_script fuzz make --no-print-directory fuzz FUZZ_TIME=5
  echo "== vcan-setup"
  run_script vcan-setup tests/integration/test_vcan_setup.sh
  echo "== bench over vcan"
  run_script bench ./vcan-setup --auto vcan0 -- tests/integration/test_bench.sh
  echo "== can-utils interop: canplayer replay, cangen foreign traffic, log2asc"
  run_script interop ./vcan-setup --auto vcan0 -- tests/integration/test_interop.sh
  echo "== a real controller driver (slcan on a pty): bit rate and state via libsocketcan"
  run_script canif ./vcan-setup --auto vcan0 -- tests/integration/test_canif.sh
  echo "== faults on the bus (gyro-sim --fault), the interface down/up and deleted"
  run_script faults ./vcan-setup --auto vcan0 -- tests/integration/test_faults.sh
  echo "== least privilege: both nodes as nobody on vcan0"
  run_script privilege ./vcan-setup --auto vcan0 -- tests/integration/test_privilege.sh
  echo "== durable capture: --save, full disk, SIGINT/SIGTERM/SIGKILL, progress line"
  run_script durable ./vcan-setup --auto vcan0 -- tests/integration/test_durable.sh
  echo "== soak, one minute (make soak: ten): three gyros, nothing lost, peak RSS"
  run_script soak env GB_SOAK_S=60 ./vcan-setup --auto vcan0 -- tests/integration/test_soak.sh
  echo "== J1939 ARI over vcan"
  run_script j1939 ./vcan-setup --auto vcan0 -- tests/integration/test_j1939.sh
  echo "== foreign traffic only (cangen), gyro-sim stopped by SIGINT"
  run_script unseen-bus ./vcan-setup --auto vcan0 -- tests/integration/test_unseen_bus.sh
  echo "== CAN FD batch frames over vcan"
  run_script fdbatch ./vcan-setup --auto vcan0 -- tests/integration/test_fdbatch.sh
  echo "== the DBC in python3-can and canmatrix over vcan"
  run_script dbc-vcan ./vcan-setup --auto vcan0 -- tests/integration/test_dbc_vcan.sh
  echo "== a rate-limited bus (tbf at 250 kbit/s): ENOBUFS waited out, nothing lost"
  run_script busrate ./vcan-setup --auto --bitrate 250k vcan0 -- tests/integration/test_busrate.sh
fi

if [ "${#failed_names[@]}" -gt 0 ]; then
  echo "failed: ${failed_names[*]}"
fi
echo "tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ]

# lib.sh - shared helpers of the integration tests (sourced, not run).
#
# TAP-style lines: "ok - what" / "not ok - what"; a summary line "NAME: N passed, M failed".
# JSON reports are read with python3's json module (jq is not assumed).

T_PASS=0
T_FAIL=0

# Debian's python3, not whatever shim is first on PATH: a pyenv shim costs ~20 s per start
# inside the sandbox (/usr/bin/python3: ~2 s there, the tests start it dozens of times).
if [ -x /usr/bin/python3 ]; then
  python3() { /usr/bin/python3 "$@"; }
fi

ok() { T_PASS=$((T_PASS + 1)); echo "ok - $*"; }
not_ok() { T_FAIL=$((T_FAIL + 1)); echo "not ok - $*"; }

# check DESCRIPTION COMMAND...: ok when COMMAND succeeds.
check() {
  local what=$1
  shift
  if "$@"; then ok "$what"; else not_ok "$what"; fi
}

# json FILE EXPR: print a Python expression evaluated on the report as r.
json() {
  python3 -c 'import json,sys; r=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$1" "$2"
}

summary() {
  echo "$1: $T_PASS passed, $T_FAIL failed"
  [ "$T_FAIL" -eq 0 ]
}

# A private scratch directory, removed at exit.
scratch() {
  T_DIR=$(mktemp -d "${TMPDIR:-/tmp}/gyrobench-test.XXXXXX")
  trap 'rm -rf "$T_DIR"' EXIT
}

# fails COMMAND...: succeeds when COMMAND fails (for check).
fails() { ! "$@"; }

# exited_saying STATUS WANT FILE TEXT: succeeds when STATUS is WANT and FILE contains TEXT
# (a fixed string), for check: the status and the message in one condition
# (`check "..." [ "$st" -eq 3 ] && grep ...` would leave the grep outside the check).
exited_saying() { [ "$1" -eq "$2" ] && grep -qF -- "$4" "$3"; }

# candump_start IFACE: candump -L of IFACE in the background, for candump_stop. In the
# user-mode-Linux sandbox the kernel is ours: candump gets a big receive buffer (-r needs
# rmem_max) and writes to the sandbox's own tmpfs (hostfs writes cost a slow system call);
# on a native host the host's sysctl is left alone.
candump_start() {
  if [ "${VCAN_SETUP_MODE:-}" = sandbox ] && [ -w /proc/sys/net/core/rmem_max ]; then
    echo 16777216 >/proc/sys/net/core/rmem_max
  fi
  CD_LOG="$T_DIR/candump.log"
  if [ "${VCAN_SETUP_MODE:-}" = sandbox ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then
    CD_LOG=$(mktemp /dev/shm/candump.XXXXXX)
  fi
  candump -r 8388608 -L "$1" >"$CD_LOG" &
  CD_PID=$!
  sleep 0.5
}

# candump_stop: stop candump_start's candump; its log is then $T_DIR/candump.log.
candump_stop() {
  sleep 0.5
  kill -INT "$CD_PID"
  wait "$CD_PID" 2>/dev/null
  if [ "$CD_LOG" != "$T_DIR/candump.log" ]; then
    mv "$CD_LOG" "$T_DIR/candump.log"
  fi
}

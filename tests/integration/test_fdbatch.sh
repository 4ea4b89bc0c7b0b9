#!/bin/bash
# test_fdbatch.sh - CAN FD batch frames (format = fd-batch) over real SocketCAN (vcan0,
# mtu 72 as vcan-setup sets it): gyro-bench runs a small scene of two fd-batch gyros
# (batch 8 on 0x280, batch 26 on the 29-bit 0x1F000300) beside a classic raw gyro; nothing
# is lost, the verdict passes, candump records the FD lines ("##1": BRS) and its log
# analyzed offline gives the live numbers. Run inside vcan-setup:
#   ./vcan-setup --auto vcan0 -- tests/integration/test_fdbatch.sh
# Asserts counts, losses and verdicts; never timing.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
IF=${GB_IFACE:-vcan0}
SPEED=${GB_SPEED:-4}
BIN=${GB_BIN:-bin}

# 30 s at 256 Hz: 7680 samples per gyro; X 960 FD frames of 8, Y 296 of 26 (the last
# one of 10), Z 7680 classic frames. The N intervals are 95 % each: seed 2 is one whose
# three intervals cover the truth (seed 3's Y does not, in raw format as well: the
# format does not change a sample).
cat >"$T_DIR/fd.ini" <<'INI'
[scene]
name     = fdbatch
rate     = 256 Hz
duration = 30 s
seed     = 2
[gyro X]
format   = fd-batch
batch    = 8
can_id   = 0x280
N        = 0.05 deg/sqrt(s)
[gyro Y]
format   = fd-batch
batch    = 26
id_format = extended
can_id   = 0x1F000300
N        = 0.05 deg/sqrt(s)
bias     = 0.2 deg/s
[gyro Z]
N        = 0.04 deg/sqrt(s)
INI
mtu=$(cat "/sys/class/net/$IF/mtu" 2>/dev/null)
check "$IF carries CAN FD (mtu $mtu)" [ "${mtu:-0}" -eq 72 ]
candump_start "$IF"
"$BIN/gyro-bench" run "$T_DIR/fd.ini" --iface "$IF" --speed "$SPEED" \
  --report "$T_DIR/live.json" >"$T_DIR/live.txt" 2>&1
st=$?
candump_stop
cat "$T_DIR/live.txt"
check "fd-batch over $IF: exit 0 (got $st)" [ "$st" -eq 0 ]
check "fd-batch: verdict pass" [ "$(json "$T_DIR/live.json" 'r["verdict"]')" = pass ]
check "fd-batch: 7680 samples per gyro, 0 lost, 0 CRC errors, end of run seen" \
  [ "$(json "$T_DIR/live.json" 'all(g["frames"] == 7680 and g["lost_samples"] == 0 and g["crc_errors"] == 0 for g in r["gyros"]) and r["bus"]["end_of_run"]')" = True ]
# candump writes the flags nibble after "##": BRS is bit 0 (the kernel may add FDF, 4)
n8=$(grep -c " 280##[13579BDF]" "$T_DIR/candump.log")
n26=$(grep -c " 1F000300##[13579BDF]" "$T_DIR/candump.log")
grep -m 1 " 280##" "$T_DIR/candump.log"
check "candump: 960 FD frames on 0x280 (got $n8), 296 on 0x1F000300 (got $n26), BRS set" \
  [ "$n8" -eq 960 -a "$n26" -eq 296 ]
"$BIN/gyro-analyze" --scene "$T_DIR/fd.ini" --log "$T_DIR/candump.log" --speed "$SPEED" \
  --report "$T_DIR/offline.json" --quiet
check "offline analysis of candump's FD log: exit 0 (got $?)" [ $? -eq 0 ]
same=$(python3 - "$T_DIR/live.json" "$T_DIR/offline.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
keys = ("frames", "lost_samples", "avar", "terms")
print(all(ga[k] == gb[k] for ga, gb in zip(a["gyros"], b["gyros"]) for k in keys))
PY
)
check "offline estimates and AVAR of the FD log equal the live ones" [ "$same" = True ]

summary test_fdbatch

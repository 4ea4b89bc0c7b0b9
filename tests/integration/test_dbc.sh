#!/bin/bash
# test_dbc.sh - core/gyrobench.dbc read by a real decoder: /usr/bin/python3's canmatrix
# (Debian python3-canmatrix; not a pyenv python3) decodes gyro-sim logs of every format
# the DBC covers - raw mirror with 11-bit ids (0x250..0x252) and housekeeping (0x260..
# 0x262), raw mirror with the 29-bit example id 0x1F000250, J1939 ARI (0x0CF02A80), CAN FD
# batch frames (batch = 8 on 0x280) and the end-of-run frame - and every signal is compared with gyro-analyze's own decode
# (--decode-out, analysis/decode.h) by tests/integration/dbc_check.py. Host only (logs).
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}
PY=/usr/bin/python3
DBC=core/gyrobench.dbc

if ! "$PY" -c 'import canmatrix' 2>/dev/null; then
  not_ok "$PY has no canmatrix (apt-get install python3-canmatrix)"
  summary test_dbc
  exit 1
fi

# decode NAME: gyro-sim's log of $T_DIR/NAME.ini, gyro-analyze's decode of it, canmatrix's.
decode() {
  "$BIN/gyro-sim" "$T_DIR/$1.ini" --out "$T_DIR/$1.log" --quiet &&
    "$BIN/gyro-analyze" --scene "$T_DIR/$1.ini" --log "$T_DIR/$1.log" \
      --decode-out "$T_DIR/$1.dec" --quiet >/dev/null
  local an=$? # 0 or 1: the verdicts (an ARI axis clipped at 250 deg/s) are not the subject
  check "$1: gyro-sim and gyro-analyze --decode-out ran (exit $an)" [ "$an" -le 1 -a -s "$T_DIR/$1.dec" ]
  "$PY" tests/integration/dbc_check.py "$DBC" "$T_DIR/$1.dec" "$T_DIR/$1.log" \
    2>/dev/null >"$T_DIR/$1.chk"
  local st=$?
  cat "$T_DIR/$1.chk"
  check "$1: canmatrix's decode equals gyro-analyze's, every signal" [ "$st" -eq 0 ]
}

# 1. Three 11-bit gyros, every range, housekeeping at 2, 8 and 1 Hz, a low and a high
#    supply (STATUS bits 0 and 1, EA), a filter, a temperature off 25 degC, and a 200 deg/s
#    sine that drives X over range (STATUS bit 4) and ANGL_OUT through its wrap.
cat >"$T_DIR/raw.ini" <<'INI'
[scene]
rate     = 256 Hz
duration = 10 s
seed     = 5
[gyro X]
housekeeping = 2 Hz
profile  = sine 330 deg/s 0.5 Hz
N        = 0.5 deg/sqrt(s)
[gyro Y]
range    = 80 deg/s
housekeeping = 8 Hz
supply   = 4.6 V
aux_adc  = 1.1 V
temperature = -10 degC
N        = 0.05 deg/sqrt(s)
[gyro Z]
range    = 160 deg/s
filter   = 3
supply   = 5.4 V
housekeeping = 1 Hz
profile  = constant -20 deg/s
N        = 0.05 deg/sqrt(s)
INI
decode raw
check "raw: 7680 raw, 110 housekeeping frames and the end-of-run frame decoded" \
  grep -q "7791 frames (end 1, hk 110, raw 7680)" "$T_DIR/raw.chk"
check "raw: X went over range, Y and Z carry supply low / high" \
  [ "$(grep -c ' OVER_RANGE=1' "$T_DIR/raw.dec")" -gt 0 -a \
    "$(grep '^251 raw' "$T_DIR/raw.dec" | grep -c 'SUPPLY_LOW=1')" -eq 2560 -a \
    "$(grep '^252 raw' "$T_DIR/raw.dec" | grep -c 'SUPPLY_HIGH=1')" -eq 2560 ]

# 2. The 29-bit example id of the DBC (id_format = extended).
cat >"$T_DIR/ext.ini" <<'INI'
[scene]
rate     = 100 Hz
duration = 20 s
[gyro X]
id_format = extended
can_id   = 0x1F000250
N        = 0.05 deg/sqrt(s)
profile  = sine 50 deg/s 1 Hz
INI
decode ext
check "ext: 2000 frames on 1F000250 and the end-of-run frame" \
  grep -q "2001 frames (end 1, raw 2000)" "$T_DIR/ext.chk"

# 3. J1939 ARI: three axes from SA 0x80 (id 0x0CF02A80), one over 250 deg/s (FOM 2).
cat >"$T_DIR/ari.ini" <<'INI'
[scene]
rate     = 100 Hz
duration = 20 s
[gyro P]
format   = j1939
j1939_axis = pitch
N        = 0.05 deg/sqrt(s)
[gyro R]
format   = j1939
j1939_axis = roll
profile  = sine 280 deg/s 0.5 Hz
[gyro Y]
format   = j1939
j1939_axis = yaw
filter   = 2
N        = 0.05 deg/sqrt(s)
INI
decode ari
check "ari: 2000 ARI and the end-of-run frame" grep -q "2001 frames (ari 2000, end 1)" "$T_DIR/ari.chk"

# 4. CAN FD batch frames, batch = 8 on 0x280 (the DBC's GYRO_X_FD8), every range over the
#    runs (the rate multiplexed on RANGE_CODE), a sine through over range (OVER_MASK) and
#    a low supply; 10 s at 256 Hz = 320 full batches (the DBC describes batch = 8 only).
for r in 80 160 320; do
  cat >"$T_DIR/fd$r.ini" <<INI
[scene]
rate     = 256 Hz
duration = 10 s
[gyro X]
format   = fd-batch
batch    = 8
can_id   = 0x280
range    = $r deg/s
supply   = 4.5 V
profile  = sine $((r + 40)) deg/s 1 Hz
N        = 0.5 deg/sqrt(s)
INI
  decode "fd$r"
  check "fd$r: 320 FD batch frames and the end-of-run frame" \
    grep -q "321 frames (end 1, fd-batch 320)" "$T_DIR/fd$r.chk"
  check "fd$r: samples over range marked in OVER_MASK" \
    [ "$(grep -c ' OVER_MASK=[1-9]' "$T_DIR/fd$r.dec")" -gt 0 ]
done

# 5. The check can fail: one payload byte changed in the log (the decode is made from the
#    good log) is a mismatch.
awk 'NR == 100 { sub(/#../, "#00") } { print }' "$T_DIR/raw.log" >"$T_DIR/bad.log"
check "the log with one byte changed differs" fails cmp -s "$T_DIR/raw.log" "$T_DIR/bad.log"
check "a changed byte is found as a mismatch" \
  fails "$PY" tests/integration/dbc_check.py "$DBC" "$T_DIR/raw.dec" "$T_DIR/bad.log" 2>/dev/null

summary test_dbc

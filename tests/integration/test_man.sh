#!/bin/bash
# test_man.sh - conventions (host): the man pages in man/ are what help2man makes of each
# program's current --help and --version (regenerated and compared: a new option without
# `make man` fails here); every long option of --help is in its page; --version of all
# four agrees with the Makefile's VERSION; `make install DESTDIR=... PREFIX=/usr` installs
# programs, pages, presets, the DBC and the README, and the installed programs run.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN=${GB_BIN:-bin}

if ! command -v help2man >/dev/null; then
  not_ok "help2man is not installed (apt-get install help2man)"
  summary test_man
  exit
fi
make --no-print-directory man MAN_DIR="$T_DIR/man" >/dev/null 2>"$T_DIR/man.err"
check "make man regenerates the four pages" [ $? -eq 0 ]
version=$(sed -n 's/^VERSION *:= *//p' Makefile)
for p in gyro-sim gyro-analyze gyro-bench vcan-setup; do
  check "man/$p.1 matches its program's --help (run make man after changing options)" \
    diff -u "man/$p.1" "$T_DIR/man/$p.1"
  exe=$BIN/$p
  [ "$p" = vcan-setup ] && exe=./vcan-setup
  missing=$("$exe" --help | grep -o -- '--[a-z][a-z0-9-]*' | sort -u | while read -r o; do
    grep -q -- "$(sed 's/-/\\\\-/g' <<<"$o")" "man/$p.1" || echo "$o"
  done)
  check "man/$p.1 names every long option of --help${missing:+ (missing: $missing)}" [ -z "$missing" ]
  check "$p --version says gyrobench $version" grep -q "(gyrobench) $version\$" <<<"$("$exe" --version)"
done

make --no-print-directory install DESTDIR="$T_DIR/root" PREFIX=/usr >"$T_DIR/install.log" 2>&1
check "make install DESTDIR PREFIX=/usr: exit 0" [ $? -eq 0 ]
R=$T_DIR/root/usr
for f in bin/gyro-sim bin/gyro-analyze bin/gyro-bench bin/vcan-setup share/man/man1/gyro-sim.1 \
  share/man/man1/vcan-setup.1 share/gyrobench/config/quick.ini share/gyrobench/gyrobench.dbc \
  share/doc/gyrobench/README.md; do
  check "installed $f" [ -s "$R/$f" ]
done
check "the installed gyro-sim runs the installed quick scene" \
  "$R/bin/gyro-sim" "$R/share/gyrobench/config/quick.ini" --out /dev/null --quiet
make --no-print-directory uninstall DESTDIR="$T_DIR/root" PREFIX=/usr >/dev/null 2>&1
check "make uninstall removes what install put there" \
  [ -z "$(find "$T_DIR/root" -type f)" ]
summary test_man

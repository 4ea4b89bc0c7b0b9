#!/bin/sh
# deps.sh - make sure the Debian packages gyrobench needs are installed.
#
#   scripts/deps.sh build   compiler, pkg-config and the libraries
#   scripts/deps.sh demo    build + what vcan-setup needs (iproute2, kmod, user-mode-linux)
#   scripts/deps.sh test    demo + cmocka, can-utils, python3 (with python3-can and
#                           python3-canmatrix: the DBC tests), xmllint, gnuplot, clang and
#                           libclang-rt-dev (libFuzzer's and ASan's runtimes, which clang
#                           pulls in only as a Recommends), help2man (integration tests,
#                           JUnit validation, plots, fuzzing, man pages)
#   scripts/deps.sh bench   test + python3-numpy, python3-scipy (make bench's section against
#                           allantools, which needs them; allantools itself is not packaged:
#                           ALLANTOOLS=DIR, docs/benchmarks.md)
#   scripts/deps.sh fresh   debootstrap (make check-fresh: a fresh Debian 12 root)
#
# As root, missing packages are installed with apt-get (after one 'apt-get update').
# Otherwise the exact apt-get line is printed and the script exits 1.
set -eu

build_pkgs="gcc make pkg-config libc6-dev libgsl-dev libjansson-dev libinih-dev libsocketcan-dev libxml2-dev"
demo_pkgs="$build_pkgs iproute2 kmod user-mode-linux"
test_pkgs="$demo_pkgs libcmocka-dev can-utils python3 python3-can python3-canmatrix libxml2-utils gnuplot-nox clang libclang-rt-dev help2man"
bench_pkgs="$test_pkgs python3-numpy python3-scipy"

case "${1:-test}" in
build) want=$build_pkgs ;;
demo) want=$demo_pkgs ;;
test) want=$test_pkgs ;;
bench) want=$bench_pkgs ;;
fresh) want=debootstrap ;;
*) echo "usage: $0 build|demo|test|bench|fresh" >&2; exit 2 ;;
esac

missing=""
for p in $want; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  case "$status" in
  *"install ok installed"*) ;;
  *) missing="$missing $p" ;;
  esac
done
[ -z "$missing" ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  echo "gyrobench needs these Debian packages:$missing" >&2
  echo "install them as root with:" >&2
  echo "  apt-get install -y --no-install-recommends$missing" >&2
  exit 1
fi
echo "deps: installing$missing" >&2
export DEBIAN_FRONTEND=noninteractive
# shellcheck disable=SC2086
if ! apt-get install -y --no-install-recommends $missing >/dev/null 2>&1; then
  apt-get update >/dev/null
  apt-get install -y --no-install-recommends $missing
fi

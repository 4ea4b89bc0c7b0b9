#!/bin/bash
# check-fresh.sh - the README's two commands on a truly fresh machine.
#
#   scripts/check-fresh.sh          (make check-fresh; as root)
#
# 1. A minimal Debian 12 root: debootstrap --variant=minbase bookworm, then only make and
#    git (apt-get --no-install-recommends), in build/check-fresh/root.
# 2. HEAD's committed tree (git archive HEAD: what a clone gets, nothing uncommitted or
#    built) in /root/gyrobench inside it.
# 3. In a chroot, as root, with /proc, /sys, /dev, /dev/pts and a tmpfs on /dev/shm
#    mounted (vcan-setup boots user-mode Linux there): `make demo`, then `make test-build`
#    (every package scripts/deps.sh installs, every program, unit test and fuzz target).
# Exit 0 when every step passed; else 1 and the failing step's log is shown (all logs
# are kept in build/check-fresh/). Everything is unmounted and the root removed on every
# exit path; the whole run is also in a private mount namespace (unshare -m), so even a
# SIGKILL leaves no mount behind.
#
# Caches (the root itself starts minimal every run): the minbase packages as a
# `debootstrap --make-tarball` tarball (rebuilt after 30 days) and apt's downloaded .debs,
# both in FRESH_CACHE (default /var/cache/gyrobench-fresh). FRESH_MIRROR overrides the
# mirror (default: the first Debian URI of /etc/apt/sources.list*); FRESH_KEEP=1 keeps
# the root (unmounted) for inspection. FRESH_FULL=1 runs the whole `make test` there instead
# of `make test-build` (the suite a second time: about as long as make test itself).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD

suite=bookworm
cache=${FRESH_CACHE:-/var/cache/gyrobench-fresh}
work=$repo/build/check-fresh
root=$work/root

say() { echo "check-fresh: $*"; }

if [ "$(id -u)" -ne 0 ]; then
  say "needs root (debootstrap, chroot, mount)" >&2
  exit 1
fi

# Everything below runs in a private mount namespace: the mounts die with it.
if [ -z "${GB_FRESH_NS:-}" ] && command -v unshare >/dev/null; then
  GB_FRESH_NS=1 exec unshare --mount --propagation private "$0" "$@"
fi

scripts/deps.sh fresh

mirror_default() {
  local u
  u=$(sed -n 's/^URIs:[[:space:]]*\([^[:space:]]*\/debian\)\/*$/\1/p' \
    /etc/apt/sources.list.d/*.sources 2>/dev/null | head -n 1)
  [ -n "$u" ] || u=$(sed -n 's/^deb[[:space:]]\+\(\[[^]]*\][[:space:]]\+\)\?\([^[:space:]]*\/debian\)\/\?[[:space:]].*/\2/p' \
    /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null | head -n 1)
  echo "${u:-http://deb.debian.org/debian}"
}
mirror=${FRESH_MIRROR:-$(mirror_default)}
arch=$(dpkg --print-architecture)
tarball=$cache/minbase-$suite-$arch.tgz

# Mount points under $root, in mount order; cleanup unmounts them in reverse.
mounted=()
step_pid=
mnt() { # mnt TARGET MOUNT-ARGS...
  local t=$1
  shift
  mkdir -p "$t"
  mount "$@" "$t"
  mounted+=("$t")
}

# Kill what still runs inside the root (by pid: only processes this check started), then
# unmount, then remove the root (--one-file-system: never into a mount left behind).
mounts_under_root() { awk -v r="$root/" 'index($2, r) == 1 { print $2 }' /proc/mounts; }
cleanup() {
  local st=$? p i left
  set +e
  trap - EXIT INT TERM
  [ -n "$step_pid" ] && kill -KILL -- "-$step_pid" 2>/dev/null
  for i in 1 2 3 4 5 6 7 8 9 10; do # until nothing runs in the root (at most ~5 s)
    left=
    for p in /proc/[0-9]*; do
      if [ "$(readlink "$p/root" 2>/dev/null)" = "$root" ]; then
        kill -KILL "${p#/proc/}" 2>/dev/null && left=1
      fi
    done
    [ -z "$left" ] && break
    sleep 0.5
  done
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    umount "${mounted[$i]}" 2>/dev/null || umount -l "${mounted[$i]}" || st=1
  done
  left=$(mounts_under_root)
  if [ -n "$left" ]; then
    say "still mounted, root kept: $left" >&2
    st=1
  elif [ -d "$root" ] && [ "${FRESH_KEEP:-0}" != 1 ]; then
    rm -rf --one-file-system "$root"
  fi
  exit "$st"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# step NAME LOG COMMAND...: run COMMAND with its output in LOG; one line with the time.
# COMMAND runs as a background job in its own process group (set -m) that the script waits
# for: a signal interrupts the wait at once and cleanup kills the group.
set -m
step_pid=
step() {
  local name=$1 log=$2 t0 st=0
  shift 2
  t0=$(date +%s)
  "$@" >"$log" 2>&1 </dev/null &
  step_pid=$!
  wait "$step_pid" || st=$?
  step_pid=
  if [ "$st" -ne 0 ]; then
    say "$name: FAILED (exit $st) after $(($(date +%s) - t0)) s; the end of $log:"
    tail -n 40 "$log" | sed 's/^/  | /'
    exit 1
  fi
  say "$name: ok ($(($(date +%s) - t0)) s)"
}

make_tarball() {
  local tmp
  mkdir -p "$cache"
  tmp=$(mktemp -d "$work/tarball.XXXXXX")
  debootstrap --variant=minbase --make-tarball="$tarball.part" "$suite" "$tmp/r" "$mirror"
  rm -rf "$tmp"
  mv "$tarball.part" "$tarball"
}

bootstrap() {
  debootstrap --variant=minbase --unpack-tarball="$tarball" "$suite" "$root" "$mirror"
  cp /etc/resolv.conf "$root/etc/resolv.conf"
}

# The command as root on a fresh machine: a login's environment, nothing else, but make
# on every core (MAKEFLAGS=-jN, FRESH_JOBS; what gets installed and built is the same).
in_root() {
  chroot "$root" /usr/bin/env -i HOME=/root USER=root LOGNAME=root TERM=dumb \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    MAKEFLAGS="-j${FRESH_JOBS:-$(nproc)}" "$@"
}

add_make_git() {
  in_root apt-get update
  in_root env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends make git
}

copy_tree() {
  mkdir -p "$root/root/gyrobench"
  git -C "$repo" archive --format=tar HEAD | tar -x -C "$root/root/gyrobench"
}

t_start=$(date +%s)
mkdir -p "$work"
if [ -n "$(mounts_under_root)" ]; then
  say "$root has mounts (another check-fresh running?): $(mounts_under_root)" >&2
  trap - EXIT
  exit 1
fi
rm -rf --one-file-system "$root" # a previous run's, killed before its cleanup
say "Debian $suite minbase from $mirror, HEAD $(git -C "$repo" rev-parse --short HEAD); logs in build/check-fresh/"
if [ ! -s "$tarball" ] || [ -n "$(find "$tarball" -mtime +30)" ]; then
  step "minbase tarball (cached in $cache)" "$work/tarball.log" make_tarball
fi
step "debootstrap minbase" "$work/debootstrap.log" bootstrap
mnt "$root/proc" -t proc proc
mnt "$root/sys" -t sysfs sysfs
mnt "$root/dev" --bind /dev
mnt "$root/dev/pts" --bind /dev/pts
mnt "$root/dev/shm" -t tmpfs -o mode=1777 tmpfs
mkdir -p "$cache/archives/partial"
mnt "$root/var/cache/apt/archives" --bind "$cache/archives"
step "apt-get install make git" "$work/make-git.log" add_make_git
step "copy HEAD's tree" "$work/copy.log" copy_tree
step "make demo" "$work/demo.log" in_root sh -c 'cd /root/gyrobench && make demo'
if [ "${FRESH_FULL:-0}" = 1 ]; then
  step "make test" "$work/test.log" in_root sh -c 'cd /root/gyrobench && make test'
else
  step "make test-build" "$work/test-build.log" in_root sh -c 'cd /root/gyrobench && make test-build'
fi
say "passed in $(($(date +%s) - t_start)) s"

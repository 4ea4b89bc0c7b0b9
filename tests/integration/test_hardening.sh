#!/bin/bash
# test_hardening.sh - the binaries' hardening (issue 6.6), checksec-like, from readelf:
# PIE (ELF type DYN with an interpreter), full RELRO (a GNU_RELRO segment and BIND_NOW),
# the stack protector (__stack_chk_fail imported), FORTIFY_SOURCE (a *_chk function
# imported), no executable stack (GNU_STACK RW). On the host:
#   tests/integration/test_hardening.sh
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
BIN=${GB_BIN:-bin}

for b in gyro-sim gyro-analyze gyro-bench; do
  f=$BIN/$b
  h=$(readelf -h "$f" 2>/dev/null)
  l=$(readelf -lW "$f" 2>/dev/null)
  d=$(readelf -dW "$f" 2>/dev/null)
  s=$(readelf --dyn-syms -W "$f" 2>/dev/null)
  check "$b: PIE (type DYN, with an interpreter)" \
    eval 'grep -q "Type: *DYN" <<<"$h" && grep -q INTERP <<<"$l"'
  check "$b: full RELRO (GNU_RELRO and BIND_NOW)" \
    eval 'grep -q GNU_RELRO <<<"$l" && grep -Eq "BIND_NOW|FLAGS.*NOW" <<<"$d"'
  check "$b: stack protector (__stack_chk_fail)" grep -q '__stack_chk_fail' <<<"$s"
  check "$b: FORTIFY_SOURCE (a *_chk function)" grep -Eq ' __[a-z_]+_chk(@|$| )' <<<"$s"
  check "$b: non-executable stack (GNU_STACK RW)" \
    eval 'grep GNU_STACK <<<"$l" | grep -qv RWE'
done

summary test_hardening

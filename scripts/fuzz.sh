#!/bin/bash
# fuzz.sh SECONDS TARGET... - run each libFuzzer target (built by `make fuzz`): first
# every regression input of tests/fuzz/regress/TARGET/ once, then SECONDS of fuzzing from
# its seeds. A crash stops with exit 1 and names the input (kept in build/fuzz/crashes/).
# Last line: "fuzz: N passed, M failed" (targets).
set -u
secs=$1
shift
failed=0
mkdir -p build/fuzz/crashes
for t in "$@"; do
  bin=build/fuzz/fuzz_$t
  corpus=build/fuzz/corpus-$t
  mkdir -p "$corpus"
  case $t in
  scene) seeds=config ;;
  *) seeds=tests/fuzz/seeds/$t ;;
  esac
  reg=tests/fuzz/regress/$t
  if [ -d "$reg" ] && [ -n "$(ls -A "$reg")" ]; then
    if ! "$bin" "$reg"/* >"build/fuzz/$t-regress.log" 2>&1; then
      echo "fuzz $t: a regression input fails (build/fuzz/$t-regress.log)"
      failed=$((failed + 1))
      continue
    fi
  fi
  # -rss_limit_mb: the targets bound their allocations; -max_len: longer than a 4 KiB log line.
  if "$bin" -max_total_time="$secs" -max_len=8192 -rss_limit_mb=2048 -timeout=10 \
    -artifact_prefix=build/fuzz/crashes/"$t"- -print_final_stats=1 "$corpus" "$seeds" \
    >"build/fuzz/$t.log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "build/fuzz/$t.log")
    echo "fuzz $t: ok, ${runs:-?} inputs in ${secs} s, corpus $(ls "$corpus" | wc -l) files"
  else
    echo "fuzz $t: FAILED (build/fuzz/$t.log):"
    grep -E '^(==[0-9]+==ERROR|SUMMARY|artifact_prefix|Test unit written)' "build/fuzz/$t.log" | head -5
    failed=$((failed + 1))
  fi
done
echo "fuzz: $(($# - failed)) passed, $failed failed"
[ "$failed" -eq 0 ]

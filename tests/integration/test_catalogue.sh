#!/bin/bash
# test_catalogue.sh - the hostile-input catalogue is whole (issue 13): tests/hostile/
# catalogue.sh --check on the tree (every case of the hostile scripts listed with its
# exit, message and what may be written; at least 100 cases; docs/hostile-catalogue.md
# current), then the check itself on copies with one fault each, which it must find: a
# wrong exit, a case missing from the list, a listed case the script lacks, a stale doc,
# a minimum above the count. Host only, a few seconds.
#   tests/integration/test_catalogue.sh
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch

tests/hostile/catalogue.sh --check >"$T_DIR/out" 2>&1
st=$?
check "the catalogue: whole and consistent, 100 cases or more ($(tail -n 1 "$T_DIR/out"))" \
  exited_saying "$st" 0 "$T_DIR/out" "0 problems"
n=$(tests/hostile/catalogue.sh --count)
check "--count: $n cases, at least 100" [ "$n" -ge 100 ]

# copy: a private tree with what catalogue.sh reads; FAULT, run on it, must be found.
copy() {
  rm -rf "$T_DIR/t"
  mkdir -p "$T_DIR/t/tests/integration" "$T_DIR/t/docs"
  cp -r tests/hostile "$T_DIR/t/tests/"
  cp tests/integration/test_hostile_files.sh tests/integration/test_misuse.sh \
    tests/integration/test_unseen.sh tests/integration/test_unseen_bus.sh "$T_DIR/t/tests/integration/"
  cp docs/hostile-catalogue.md "$T_DIR/t/docs/"
}
# found WHAT TEXT [MIN]: the check on the faulty copy fails, saying TEXT.
found() {
  "$T_DIR/t/tests/hostile/catalogue.sh" --check ${3:+"$3"} >"$T_DIR/f" 2>&1
  local s=$?
  check "a fault found: $1" exited_saying "$s" 1 "$T_DIR/f" "$2"
}
S=$T_DIR/t/tests/hostile/scripted.txt
copy
sed -i '0,/| 3 | \$D\/fifo |/s//| 2 | $D\/fifo |/' "$S"
found "a wrong exit" "exit 2, but tests/integration/test_hostile_files.sh says 3"
copy
sed -i '/SIGTERM while reading a CSV/d' "$S"
found "a case missing from the list" "is not in tests/hostile/scripted.txt"
copy
sed -i 's/| --log a FIFO: refused, open() does not block$/| --log a FIFO: refused at once/' "$S"
found "a listed case its script lacks" "no case '--log a FIFO: refused at once'"
copy
echo "2 | a new message | gyro-sim config/quick.ini --out @T/out.log --seed x" >>"$T_DIR/t/tests/hostile/cli/cases.txt"
found "a stale doc" "docs/hostile-catalogue.md is not the current table"
copy
found "fewer cases than the minimum" "fewer than 100000" 100000

summary test_catalogue

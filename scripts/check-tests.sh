#!/bin/bash
# check-tests.sh - the test scripts' own hygiene: no status check whose message test
# stands outside it.
#
#   scripts/check-tests.sh [FILE.sh...]     (default: every tests/**/*.sh)
#
# `check "msg" [ "$st" -eq 3 ] && grep -q "the message" err` runs the grep after check,
# not inside it: check reports on the status alone and returns 0, so the message half can
# never fail the test (and `check ... || x` never runs x). The whole condition belongs
# inside the check: `check "msg" exited_saying "$st" 3 err "the message"` (lib.sh) or
# another function that tests both. This finds a `check` command followed by &&, || or
# | in the same list, also across backslash-continued lines; quotes, $(...), [[ ]], (( )),
# comments and here-documents are read as the shell reads them, so an && inside them is
# not one.
#
# First a self-test: planted bad and good examples in a temporary directory must be
# flagged and passed. TAP-style lines; the last line is "check-tests: N passed, M failed".
set -u
cd "$(dirname "$0")/.." || exit 2

PY=python3
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3

# scan FILE...: print "FILE:LINE: check ... followed by OP (line L)" for each finding;
# exit 0 when there is none, 1 when there is one, 2 on an error.
scan() {
  "$PY" - "$@" <<'PY'
import re, sys

KEYWORDS = {"then", "do", "else", "elif", "if", "while", "until", "!", "{", "time"}


class Masker:
    """The shell text with everything that is not top-level syntax masked as 'x':
    quotes, $(...), ${...}, `...`, [[ ]], (( )), comments and here-document bodies.
    Backslash-newline continuations are joined. Each output char keeps its line."""

    def __init__(self, text):
        self.s = text
        self.i = 0
        self.line = 1
        self.out = []   # (char, line)
        self.heredocs = []  # pending (delimiter, strip_tabs)

    def peek(self, k=0):
        j = self.i + k
        return self.s[j] if j < len(self.s) else ""

    def adv(self, emit=None):
        c = self.s[self.i]
        self.i += 1
        if emit is not None:
            self.out.append((emit, self.line))
        if c == "\n":
            self.line += 1
        return c

    def word_start(self):
        return self.i == 0 or self.s[self.i - 1] in " \t\n;&|()<>{}"

    # -- skipping (masked) constructs; each starts at its opening text -------------
    def skip_sq(self):
        self.adv("x")
        while self.i < len(self.s) and self.peek() != "'":
            self.adv("x")
        if self.i < len(self.s):
            self.adv("x")

    def skip_dq(self):
        self.adv("x")
        while self.i < len(self.s):
            c = self.peek()
            if c == "\\":
                self.adv("x")
                if self.i < len(self.s):
                    self.adv("x")
            elif c == '"':
                self.adv("x")
                return
            elif c == "$" and self.peek(1) in "({":
                self.skip_dollar()
            elif c == "`":
                self.skip_bt()
            else:
                self.adv("x")

    def skip_bt(self):
        self.adv("x")
        while self.i < len(self.s):
            c = self.peek()
            if c == "\\":
                self.adv("x")
                if self.i < len(self.s):
                    self.adv("x")
            elif c == "`":
                self.adv("x")
                return
            else:
                self.adv("x")

    def skip_parens(self, depth):
        """Up to the ')' that closes @depth open parentheses, quote-aware."""
        while self.i < len(self.s) and depth > 0:
            c = self.peek()
            if c == "\\":
                self.adv("x")
                if self.i < len(self.s):
                    self.adv("x")
            elif c == "'":
                self.skip_sq()
            elif c == '"':
                self.skip_dq()
            elif c == "`":
                self.skip_bt()
            elif c == "#" and self.word_start():
                while self.i < len(self.s) and self.peek() != "\n":
                    self.adv()
            elif c == "(":
                depth += 1
                self.adv("x")
            elif c == ")":
                depth -= 1
                self.adv("x")
            else:
                self.adv("x")

    def skip_dollar(self):
        if self.peek(1) == "(":
            self.adv("x")
            self.adv("x")
            self.skip_parens(1)
        else:  # ${...}
            self.adv("x")
            self.adv("x")
            depth = 1
            while self.i < len(self.s) and depth > 0:
                c = self.peek()
                if c == "\\":
                    self.adv("x")
                    if self.i < len(self.s):
                        self.adv("x")
                elif c == "'":
                    self.skip_sq()
                elif c == '"':
                    self.skip_dq()
                elif c == "$" and self.peek(1) in "({":
                    self.skip_dollar()
                elif c == "{":
                    depth += 1
                    self.adv("x")
                elif c == "}":
                    depth -= 1
                    self.adv("x")
                else:
                    self.adv("x")

    def skip_dbr(self):
        """[[ ... ]]: up to the ']]' word."""
        self.adv("x")
        self.adv("x")
        while self.i < len(self.s):
            c = self.peek()
            if c == "\\":
                self.adv("x")
                if self.i < len(self.s):
                    self.adv("x")
            elif c == "'":
                self.skip_sq()
            elif c == '"':
                self.skip_dq()
            elif c == "$" and self.peek(1) in "({":
                self.skip_dollar()
            elif c == "]" and self.peek(1) == "]" and self.s[self.i - 1] in " \t\n":
                self.adv("x")
                self.adv("x")
                return
            else:
                self.adv("x")

    def read_heredoc_word(self):
        """After '<<' or '<<-': note the delimiter for the next newline."""
        strip = False
        if self.peek() == "-":
            strip = True
            self.adv("x")
        while self.peek() in " \t" and self.peek():
            self.adv("x")
        word = ""
        while self.i < len(self.s) and self.peek() not in " \t\n;&|<>()":
            c = self.peek()
            if c in "'\"\\":
                self.adv("x")
                continue
            word += c
            self.adv("x")
        if word:
            self.heredocs.append((word, strip))

    def skip_heredoc_bodies(self):
        for word, strip in self.heredocs:
            while self.i < len(self.s):
                end = self.s.find("\n", self.i)
                end = len(self.s) if end < 0 else end
                body = self.s[self.i:end]
                self.i = min(end + 1, len(self.s))
                self.line += 1
                if (body.lstrip("\t") if strip else body) == word:
                    break
        self.heredocs = []

    def run(self):
        while self.i < len(self.s):
            c = self.peek()
            if c == "\\" and self.peek(1) == "\n":
                self.adv()
                self.adv()  # a continuation: the line goes on
            elif c == "\\":
                self.adv("x")
                if self.i < len(self.s):
                    self.adv("x")
            elif c == "'":
                self.skip_sq()
            elif c == '"':
                self.skip_dq()
            elif c == "`":
                self.skip_bt()
            elif c == "$" and self.peek(1) == "'":
                self.adv("x")
                self.skip_sq()
            elif c == "$" and self.peek(1) in "({":
                self.skip_dollar()
            elif c == "#" and self.word_start():
                while self.i < len(self.s) and self.peek() != "\n":
                    self.adv()
            elif c == "[" and self.peek(1) == "[" and self.word_start():
                self.skip_dbr()
            elif c == "(" and self.peek(1) == "(" and self.word_start():
                self.adv("x")
                self.adv("x")
                self.skip_parens(2)
            elif c == "<" and self.peek(1) == "<" and self.peek(2) != "<":
                self.adv("<")
                self.adv("<")
                self.read_heredoc_word()
            elif c == "<" and self.peek(1) == "<":
                for _ in range(3):
                    self.adv("<")
            elif c == "\n":
                self.adv("\n")
                if self.heredocs:
                    self.skip_heredoc_bodies()
            else:
                self.adv(c)
        return self.out


def findings(text):
    """(line of the check, the operator, its line) for each check followed by &&, ||, |."""
    out = Masker(text).run()
    s = "".join(c for c, _ in out)
    lines = [ln for _, ln in out]
    found = []
    cmd = None       # the current simple command's first word
    cmd_line = 0
    need_cmd = True  # the next word is a command word
    i = 0
    n = len(s)
    while i < n:
        c = s[i]
        two = s[i:i + 2]
        if two in ("&&", "||") or (c == "|" and not (i > 0 and s[i - 1] == ">")):
            op = "|&" if two == "|&" else (two if two in ("&&", "||") else "|")
            if cmd == "check":
                found.append((cmd_line, op, lines[i]))
            cmd, need_cmd = None, True
            i += len(op)
        elif c in ";\n()" or (c == "&" and not (i > 0 and s[i - 1] in "<>") and s[i + 1:i + 2] != ">"):
            cmd, need_cmd = None, True
            i += 1
        elif c in " \t":
            i += 1
        else:
            m = re.match(r"[^\s;&|()]+", s[i:])
            word = m.group(0) if m else c
            if need_cmd:
                if word in KEYWORDS:
                    pass
                elif re.match(r"^[A-Za-z_][A-Za-z0-9_]*=", word):
                    pass  # an assignment before the command
                else:
                    cmd, cmd_line, need_cmd = word, lines[i], False
            i += len(word)
    return found


status = 0
for path in sys.argv[1:]:
    try:
        text = open(path, encoding="utf-8", errors="replace").read()
    except OSError as e:
        print("%s: %s" % (path, e.strerror), file=sys.stderr)
        status = 2
        continue
    for line, op, opline in findings(text):
        where = "" if opline == line else " (line %d)" % opline
        print("%s:%d: check followed by %s%s: that part is outside the check" %
              (path, line, op, where))
        status = max(status, 1)
sys.exit(status)
PY
}

passed=0
failed=0
ok() { passed=$((passed + 1)); echo "ok - $*"; }
not_ok() { failed=$((failed + 1)); echo "not ok - $*"; }

if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(find tests -name '*.sh' -type f | LC_ALL=C sort)
fi

# Self-test: each planted example must be flagged (bad) or passed (good).
# shellcheck disable=SC2016 # the examples are shell text, not to be expanded here
tmp=$(mktemp -d "${TMPDIR:-/tmp}/check-tests.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
plant() { # NAME EXPECT(bad|good) TEXT
  printf '%s\n' "$3" >"$tmp/$1.sh"
  local got
  got=$(scan "$tmp/$1.sh")
  local st=$?
  if [ "$2" = bad ] && [ "$st" -eq 1 ] && [ -n "$got" ]; then
    ok "self-test: $1 is flagged ($(echo "$got" | head -n 1 | sed 's|.*/||'))"
  elif [ "$2" = good ] && [ "$st" -eq 0 ] && [ -z "$got" ]; then
    ok "self-test: $1 is not flagged"
  else
    not_ok "self-test: $1: expected $2, scan exit $st: $got"
  fi
}
plant one-line bad 'check "exit 3 named" [ "$st" -eq 3 ] && grep -q "named" "$T_DIR/e.txt"'
plant continued bad 'check "exit 3 named (got $st)" \
  [ "$st" -eq 3 ] && grep -q "named" "$T_DIR/e.txt"'
plant two-continuations bad 'if true; then
  check "exit 3 named" \
    [ "$st" -eq 3 ] \
    || grep -q "named" "$T_DIR/e.txt"
fi'
plant or-form bad 'check "status" [ "$st" -eq 0 ] || echo failed'
plant pipe-form bad 'check "status" grep -q x "$f" | tee log'
plant after-syntax bad '[[ -d $d ]] && n=$((n + 1))
x=$(echo ")" # a comment )
)
python3 - <<'"'"'PY'"'"'
print("check x [ 1 ] && y")
PY
check "after [[ ]], \$( # ), a here-document" [ "$st" -eq 0 ] &&
  grep -q x "$f"'
plant good-inside good 'check "exit 3 named (got $st)" \
  sh -c '"'"'[ "$1" -eq 3 ] && grep -q named "$2"'"'"' _ "$st" "$T_DIR/e.txt"
check "in a string: a && b || c" [ "$(echo "a && b")" = "a && b" ]
[ "$x" = 1 ] && check "guarded check" [ 1 -eq 1 ]
check "a [[ ]] inside" bash -c "[[ 1 == 1 && 2 == 2 ]]"
# check "a comment" [ 1 ] && grep x
cat <<EOF
check "in a here-document" [ 1 ] && grep x
EOF
check "plain" [ 1 -eq 1 ]'

for f in "${files[@]}"; do
  got=$(scan "$f")
  st=$?
  if [ "$st" -eq 0 ]; then
    ok "$f: every check holds its whole condition"
  else
    not_ok "$f: a check with a part outside it (exit $st):"
    echo "$got" | sed 's/^/#   /'
  fi
done

echo "check-tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ]

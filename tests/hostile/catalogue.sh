#!/bin/bash
# catalogue.sh - the hostile-input catalogue (issue 13): one list of every hostile case,
# from the files that the tests run:
#   tests/hostile/cli/cases.txt   command-line misuse and misread records
#                                 (tests/integration/test_hostile_cli.sh)
#   tests/hostile/files.txt       hostile logs, scenes and CSV files (test_hostile.sh)
#   tests/hostile/scripted.txt    the cases coded in scripts (FIFOs, devices, links,
#                                 signals, saturation, unseen log and bus cases):
#                                 SCRIPT | EXIT | MESSAGE | WRITTEN | WHAT, WHAT the
#                                 case's description in SCRIPT, as written there (its
#                                 header says the fields)
# Each case has its expected exit status, the message it must say and what may be left
# written ("nothing": no output at all; "error report": a report whose verdict is error;
# "partial report"; "-": exit 0, the output is the answer and is checked).
#   tests/hostile/catalogue.sh --count        the number of cases
#   tests/hostile/catalogue.sh --table        the catalogue as a Markdown table
#   tests/hostile/catalogue.sh --check [MIN]  the catalogue is whole and consistent: every
#       case of the scripts is in scripted.txt and every row there is a case of its
#       script, with the same exit (where the script states one) and a message the
#       script holds; no row lacks an exit or a message; at least MIN (100) cases;
#       docs/hostile-catalogue.md holds the table as --table prints it. Exit 0 or 1.
# The expectations themselves are run by the tests named above (make test); this check
# keeps the list and the tests one. Regenerate the doc after a change:
#   tests/hostile/catalogue.sh --doc >docs/hostile-catalogue.md
set -u
cd "$(dirname "$0")/../.." || exit 2
exec python3 - "$@" <<'PY'
import os, re, sys

H = "tests/hostile"
SCRIPTS = ["tests/integration/test_hostile_files.sh", "tests/integration/test_misuse.sh",
           "tests/integration/test_unseen.sh", "tests/integration/test_unseen_bus.sh"]
DOC = "docs/hostile-catalogue.md"
DESC = re.compile(r'^\s*(?:check|case_ok)\s+"((?:[^"\\]|\\.)*)"')


def data_lines(path):
    for n, line in enumerate(open(path), 1):
        if line.strip() and not line.startswith("#"):
            yield n, line.rstrip("\n")


def cli_rows():
    for n, line in data_lines(H + "/cli/cases.txt"):
        want, msg, cmd = line.split(" | ", 2)
        wrote = {"0": "-", "2": "nothing"}.get(want, "error report at most")
        yield ("cli/cases.txt:%d" % n, want, msg, wrote, cmd)


def file_rows():
    prog = {"log": "gyro-analyze --scene config/quick.ini --log %s",
            "scene": "gyro-sim %s --out OUT", "csv": "gyro-analyze --csv %s --rate 100"}
    for n, line in data_lines(H + "/files.txt"):
        kind, f, want, at = line.split()
        where = f if at == "0" else "%s:%s:" % (f, at)
        yield ("files.txt:%d" % n, want, where, "nothing" if want == "2" else
               "error report at most", prog[kind] % f)


def scripted_rows():
    for n, line in data_lines(H + "/scripted.txt"):
        f = line.split(" | ")
        if len(f) != 5:
            sys.exit("%s/scripted.txt:%d: want 5 fields, got %d" % (H, n, len(f)))
        if f[1] != "setup":
            yield ("%s:%d" % (os.path.basename(f[0]), n), f[1], f[2], f[3], f[4], f[0])


def statements(path):
    """Each check/case_ok statement of PATH (continuation lines joined): desc -> text."""
    out, lines = {}, open(path).read().split("\n")
    i = 0
    while i < len(lines):
        text = lines[i]
        while text.endswith("\\") and i + 1 < len(lines):
            i += 1
            text = text[:-1] + " " + lines[i].strip()
        m = DESC.match(text)
        if m:
            out.setdefault(m.group(1), text)
        i += 1
    return out


def stated_exit(text):
    m = re.search(r'^\s*case_ok\s+"(?:[^"\\]|\\.)*"\s+(\d+)', text) or \
        re.search(r'exited_saying\s+"\$st"\s+(\d+)', text)
    return m.group(1) if m else None


def check(minimum):
    bad = []
    rows = list(cli_rows()) + list(file_rows())
    seen = {s: set() for s in SCRIPTS}
    setup = {(f[0], f[4]) for f in (l.split(" | ") for _, l in data_lines(H + "/scripted.txt"))
             if len(f) == 5 and f[1] == "setup"}
    for where, want, msg, wrote, what, script in scripted_rows():
        if script not in seen:
            bad.append("%s: %s is not one of the catalogued scripts" % (where, script))
            continue
        st = statements(script)
        if what not in st:
            bad.append("%s: no case '%s' in %s" % (where, what, script))
            continue
        seen[script].add(what)
        e = stated_exit(st[what])
        if e is not None and want != "any" and e != want:
            bad.append("%s: exit %s, but %s says %s" % (where, want, script, e))
        if msg != "-" and msg not in open(script).read():
            bad.append("%s: the message '%s' is not in %s" % (where, msg, script))
        rows.append((where, want, msg, wrote, what))
    for script, got in seen.items():
        for what in statements(script):
            if what not in got and (script, what) not in setup:
                bad.append("%s: case '%s' is not in %s/scripted.txt" % (script, what, H))
    for r in rows:
        if not re.fullmatch(r"\d+|any", r[1]) or not r[2]:
            bad.append("%s: no exit or no message" % r[0])
    if len(rows) < minimum:
        bad.append("%d cases, fewer than %d" % (len(rows), minimum))
    if not os.path.exists(DOC) or open(DOC).read() != doc():
        bad.append("%s is not the current table: tests/hostile/catalogue.sh --doc >%s"
                   % (DOC, DOC))
    for b in bad:
        print("not ok - " + b)
    print("%s - the hostile catalogue: %d cases, %d problems"
          % ("ok" if not bad else "not ok", len(rows), len(bad)))
    return 1 if bad else 0


def all_rows():
    return list(cli_rows()) + list(file_rows()) + [r[:5] for r in scripted_rows()]


def cell(s):
    return s.replace("|", "\\|").replace("\n", " ")


def table():
    out = ["| # | where | exit | message (stderr, report) | written | case |",
           "| --- | --- | --- | --- | --- | --- |"]
    for k, (where, want, msg, wrote, what) in enumerate(all_rows(), 1):
        out.append("| %d | %s | %s | `%s` | %s | `%s` |"
                   % (k, where, want, cell(msg), wrote, cell(what)))
    return "\n".join(out) + "\n"


def doc():
    return ("# The hostile-input catalogue\n\n"
            "Every hostile case the tests run (issue 13): its expected exit status, the\n"
            "message it must say, and what may be left written after it (`nothing`: no\n"
            "output at all; `error report at most`: no report, or one whose verdict is\n"
            "`error`; `partial report`: marked partial; `-`: exit 0, the output is the\n"
            "answer and the case checks it). Placeholders: `@T` the test's scratch\n"
            "directory, `@LOG` a log of config/quick.ini, `@CSV`/`@S16` a 3000-sample record\n"
            "(tests/hostile/cli/cases.txt says how each input is made).\n\n"
            "Generated by `tests/hostile/catalogue.sh --doc` from tests/hostile/cli/cases.txt,\n"
            "tests/hostile/files.txt and tests/hostile/scripted.txt; `make test` runs every\n"
            "case (test_hostile_cli.sh, test_hostile.sh, test_hostile_files.sh, test_misuse.sh,\n"
            "test_unseen.sh, test_unseen_bus.sh) and test_catalogue.sh checks that this list\n"
            "and those tests are one, with at least 100 cases.\n\n" + table())


args = sys.argv[1:] or ["--count"]
if args[0] == "--count":
    print(len(all_rows()))
elif args[0] == "--table":
    sys.stdout.write(table())
elif args[0] == "--doc":
    sys.stdout.write(doc())
elif args[0] == "--check":
    sys.exit(check(int(args[1]) if len(args) > 1 else 100))
else:
    sys.exit("usage: tests/hostile/catalogue.sh --count | --table | --doc | --check [MIN]")
PY

#!/bin/bash
# test_familywise.sh - the run's verdict controls its family-wise false-fail rate (host,
# no bus): config/seed-imu.ini (three gyros, five terms each, 25 min at 50 Hz: m = 15
# verdicted terms), simulated and analyzed offline over 20 seeds (101-120, not the seeds
# 1-40 the rule was measured on), 100 bootstrap replicas (200 is the default; 100 keeps
# the test near 2 minutes on one core: ~5 s per seed).
#
# Binomial bound: every run is a correct simulation, so a run that fails is a false
# fail. The rule (analysis/analyze.h: Sidak at confidence^(1/m), K/B/R trade-offs
# unidentifiable) promises P(fail) <= 0.05 per run; X, the failing runs of 20, is then
# at most Bin(20, 0.05): P(X >= 4) = 0.016. The test fails at X >= 4. Before the rule
# (per-term 95 % verdicts, main at e33fe31) 18 of these 20 runs failed.
# Not all unidentifiable: N and Q (pinned down in every run) must still be judged (pass
# or fail; inconclusive only where the gyro's fit is flagged misfit), at least 6 terms per run pass on average; every trade-off names a partner that is itself not pinned down (an interval open
# or wider than a factor 10, or trading off itself); and the verdict
# interval contains the estimate's interval.
set -u
cd "$(dirname "$0")/../.." || exit 2
. tests/integration/lib.sh
scratch
BIN="${GB_BIN:-bin}"
SCENE=config/seed-imu.ini

for s in $(seq 101 120); do
  "$BIN/gyro-sim" "$SCENE" --out "$T_DIR/s.log" --seed "$s" -q
  "$BIN/gyro-analyze" --scene "$SCENE" --log "$T_DIR/s.log" --fast --bootstrap 100 \
    --report "$T_DIR/r$s.json" -q
  echo "seed $s: exit $?"
done

python3 - "$T_DIR" >"$T_DIR/tally.txt" <<'PY'
import glob, json, sys
runs = [json.load(open(p)) for p in sorted(glob.glob(sys.argv[1] + "/r*.json"))]
fails = sum(r["verdict"] == "fail" for r in runs)
fam = [r.get("family") or {} for r in runs]  # a report without the rule: {} (fails)
fam_ok = all(f.get("rule") == "sidak" and f.get("m") == 15
             and abs(f.get("level", 0) - 0.95 ** (1 / 15)) < 1e-9 for f in fam)
nq_pass = partner_ok = nested = True
counts = {}
misfit = 0
for r in runs:
    for g in r["gyros"]:
        t = g["terms"]
        for name, term in t.items():
            counts[term["verdict"]] = counts.get(term["verdict"], 0) + 1
            lo, hi = term["ci"]
            vlo, vhi = term.get("verdict_interval") or [None, None]
            vlo = float("inf") if vlo is None else vlo
            hi = float("inf") if hi is None else hi
            vhi = float("inf") if vhi is None else vhi
            nested = nested and vlo <= lo and hi <= vhi
            tr = term.get("tradeoff")
            if tr:
                p = t[tr["with"]]
                plo, phi = p["ci"]
                pinned = plo > 0 and phi is not None and phi / plo <= 10 and not p.get("tradeoff")
                partner_ok = partner_ok and name in "KBR" and tr["with"] in "KBR" and not pinned \
                    and term["verdict"] == "unidentifiable"
        misfit += bool(g.get("misfit"))
        nq_pass = nq_pass and all(t[k]["verdict"] in ("pass", "fail") or (
            g.get("misfit") and t[k]["verdict"] == "inconclusive") for k in "NQ")
print(len(runs), fails, int(fam_ok), int(nq_pass), int(partner_ok), int(nested),
      counts.get("pass", 0), counts.get("unidentifiable", 0), counts.get("fail", 0), misfit)
PY
read -r n fails fam nq partner nested npass nunid nfail nmis <"$T_DIR/tally.txt"
echo "runs $n, failed $fails; terms: pass $npass, unidentifiable $nunid, fail $nfail; misfit gyros $nmis of 60"
check "20 reports written ($n)" [ "$n" -eq 20 ]
check "false fails $fails of 20 runs < 4 (honest rule: P(X >= 4) = 0.016)" [ "$fails" -lt 4 ]
check "every report says the rule: family {sidak, m = 15, level 0.95^(1/15)}" [ "$fam" -eq 1 ]
check "N and Q of every gyro are judged (pass or fail; inconclusive only on a gyro flagged misfit), never unidentifiable" [ "$nq" -eq 1 ]
# the misfit flag (analyze.h: p <= 0.01 against the replicas, or an estimate outside its
# own interval) on correct records: X ~ Bin(60, ~0.01-0.03); P(X >= 8) < 0.001 at 0.03
check "misfit flagged on at most 7 of 60 correct gyro records (got $nmis)" [ "$nmis" -le 7 ]
check "a trade-off names a K/B/R partner not pinned down (wide, open or trading off)" [ "$partner" -eq 1 ]
check "each verdict interval contains the estimate's interval" [ "$nested" -eq 1 ]
check "at least 6 terms per run pass on average ($npass of 300)" [ "$npass" -ge 120 ]
summary familywise

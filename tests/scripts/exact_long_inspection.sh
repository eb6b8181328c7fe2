#!/usr/bin/env bash
# `run --exact` stays exact over a long belief update: 1,000 inspections of
# a good widget (programs/shipreject.pg through bench/inspect_long.pg,
# --truth fl=false, so every reply is ok). By the paper (section 5),
# after k OKs Bel(neg(fl)) = 0.7 / (0.7 + 0.3 * 0.1^k); each value is
# computed here with Python's fractions and must equal the "bel_exact"
# fraction of the JSON Lines event in lowest terms, digit for digit (the
# denominator of the last one has about 1,000 digits, far beyond 64 bits).
# The double-mode run gives the same values as doubles: "bel" is within
# 1e-12 of the fraction, which needs JSON to print all of a double's digits
# (rounded to 10 decimals, 700/703 = 0.99573257467994... was off by 2e-11).
#
#   bash tests/scripts/exact_long_inspection.sh build/pgolog
set -u
PGOLOG=${1:?usage: exact_long_inspection.sh PATH/TO/pgolog}
export NO_COLOR=1 PGOLOG_HISTORY=
exec python3 - "$PGOLOG" <<'PY'
import json, subprocess, sys
from fractions import Fraction as F
sys.path.insert(0, "tests/scripts")
import checks
from checks import ok, finish
checks.quiet = True

pg = sys.argv[1]
def run(extra):
    p = subprocess.run([pg, "run", "bench/inspect_long.pg", "--main", "longInspect", "--seed", "1",
                        "--truth", "fl=false", "--watch", "neg(fl)", "--format", "json", *extra],
                       capture_output=True, text=True, timeout=120)
    ok(p.returncode == 0, "run " + " ".join(extra) + " exits 0", p.stderr)
    return [json.loads(l) for l in p.stdout.splitlines() if l.strip()]

def expected(k):
    return F(7, 10) / (F(7, 10) + F(3, 10) * F(1, 10) ** k)

ev = run(["--exact"])
oks = [e for e in ev if e.get("action") == "reply(inspect,ok)"]
ok(len(oks) == 1000, "1000 ok replies", len(oks))
bad = []
for k, e in enumerate(oks, 1):
    want = expected(k)
    text = str(want)  # Fraction prints n/d in lowest terms
    got = e.get("bel_exact", {}).get("neg(fl)")
    if got != text:
        bad.append((k, got, text))
ok(not bad, "every Bel(neg(fl)) after k OKs is 0.7/(0.7+0.3*0.1^k) exactly, k = 1..1000",
   bad[:1] and f"k={bad[0][0]}: got {str(bad[0][1])[:80]}..., expected {bad[0][2][:80]}...")
ok(oks[0]["bel_exact"]["neg(fl)"] == "70/73", "after one OK: 70/73 (the paper)")
last = str(expected(1000))
ok(len(last.split("/")[1]) >= 1000, "the last denominator has 1000 digits", len(last.split("/")[1]))
ok(ev[-1].get("event") == "end" and ev[-1].get("status") == "final", "the run ends final", ev[-1])
ok(ev[-1].get("t") == 10000, "1000 inspections of 10 s end at t = 10000", ev[-1].get("t"))

evd = run([])
oksd = [e for e in evd if e.get("action") == "reply(inspect,ok)"]
ok(len(oksd) == 1000, "double mode: 1000 ok replies", len(oksd))
ok(all("bel_exact" not in e for e in evd), "double mode: no bel_exact")
far = [(k, e["bel"]["neg(fl)"]) for k, e in enumerate(oksd, 1) if abs(e["bel"]["neg(fl)"] - float(expected(k))) > 1e-12]
ok(not far, "double mode: each belief within 1e-12 of the fraction", far[:3])
finish()
PY

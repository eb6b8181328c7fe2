#!/usr/bin/env bash
# The analysis features under --samples (issue 13): dist(E) intervals per
# value, given(Q, G), --explain masses, and --traces K with --samples N.
#
# Hand values (derived in the golden tests named):
#   dist(heads), three tosses at 0.3 (analysis/dist_binomial_heads.pg):
#     Binomial(3, 0.3) = 0.343, 0.441, 0.189, 0.027; E[heads | heads >= 1] = 100/73
#   savePaint's dist(start) (analysis/dist_savepaint_closed_loop.pg): 50 -> 0.27,
#     60 -> 0.027, 70 -> 0.703 (closed loop)
#   explain_register_wait.pg: reg(done) never replies 0.3, not running 0.7
# Checks, for seeds 1, 2, 3:
#   - each value's "interval" is the 95% Wilson interval of its p = k/N
#     (recomputed here) and the values' p sum to the final mass (1 here);
#   - each estimate is within 4 standard errors sqrt(p(1-p)/N) of the hand
#     value (fails by chance with probability 6e-5 per check);
#   - --traces K --samples N --seed S prints K runs; each run's probability
#     is that of its path by hand (0.7*0.5 from fl=false, 0.3*0.5 from
#     fl=true), its first action is a iff fl was true initially, and run i is
#     sample i of the projection: the fraction of the K traces that end with
#     fl (fl initially, or heads) is the projection's P(fl) with N = K.
#
#   bash tests/scripts/analysis_sampled.sh build/pgolog
set -u
PGOLOG=${1:?usage: analysis_sampled.sh PATH/TO/pgolog}
export NO_COLOR=1 PGOLOG_HISTORY=
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cat > "$TMP/tr.pg" <<'PG'
fluent(fl).
action(a). action(b).
initially(fl, [0.3 : true, 0.7 : false]).
proc(main, [if(fl, a, b), prob(0.5, set(fl))]).
PG
exec python3 - "$PGOLOG" "$TMP/tr.pg" <<'PY'
import json, math, subprocess, sys
from fractions import Fraction as F
sys.path.insert(0, "tests/scripts")
from checks import ok, finish

pg, trfile = sys.argv[1], sys.argv[2]
Z = 1.959963984540054

def run(args):
    p = subprocess.run([pg] + args, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        print(p.stderr)
    return json.loads(p.stdout) if p.returncode == 0 else None

def wilson(k, n):
    p = k / n
    d = 1 + Z * Z / n
    c = (p + Z * Z / (2 * n)) / d
    h = Z / d * math.sqrt(p * (1 - p) / n + Z * Z / (4 * n * n))
    return (0.0 if k == 0 else max(0.0, c - h)), (1.0 if k == n else min(1.0, c + h))

def check_dist(label, q, n, hand):
    vals = {v["value"]: v for v in q["values"]}
    ok(sorted(vals) == sorted(hand), f"{label}: values {sorted(hand)}", sorted(vals))
    ok(abs(sum(v["p"] for v in q["values"]) - 1) < 1e-9, f"{label}: p sum to 1")
    for x, p0 in hand.items():
        v = vals.get(x)
        if v is None:
            continue
        k = round(v["p"] * n)
        lo, hi = wilson(k, n)
        ok(abs(v["interval"][0] - lo) < 1e-9 and abs(v["interval"][1] - hi) < 1e-9,
           f"{label}: value {x}: Wilson interval of {k}/{n}", v["interval"])
        se = math.sqrt(p0 * (1 - p0) / n)
        ok(abs(v["p"] - p0) <= 4 * se, f"{label}: value {x}: {v['p']} within 4 SE of {p0}")

binom = {0: 0.343, 1: 0.441, 2: 0.189, 3: 0.027}
# E[heads | heads >= 1] and the variance of heads given heads >= 1
cond = {k: F(p).limit_denominator(1000) / F(657, 1000) for k, p in binom.items() if k >= 1}
m = sum(k * p for k, p in cond.items())
var = sum(k * k * p for k, p in cond.items()) - m * m
ok(m == F(100, 73), "hand: E[heads | heads >= 1] = 100/73")
for seed in (1, 2, 3):
    n = 4000
    j = run(["project", "tests/golden/analysis/dist_binomial_heads.pg", "--samples", str(n), "--seed", str(seed),
             "--format", "json"])
    if not ok(j is not None, f"binomial seed {seed}: runs"):
        continue
    qs = {q["name"]: q for q in j["queries"]}
    check_dist(f"binomial seed {seed}", qs["h"], n, binom)
    e = qs["eh1"]
    se = math.sqrt(float(var) / (n * 0.657))
    ok(abs(e["value"] - 100 / 73) <= 4 * se, f"binomial seed {seed}: E[heads|heads>=1] {e['value']} near 100/73")
    ok(qs["none"]["value"] is None, f"binomial seed {seed}: given with P(G) = 0 is null")

    n = 2000
    j = run(["project", "programs/shipreject.pg", "--main", "savePaint", "--query", "dist(start)",
             "--samples", str(n), "--seed", str(seed), "--format", "json"])
    if ok(j is not None, f"savePaint seed {seed}: runs"):
        check_dist(f"savePaint seed {seed}", j["queries"][0], n, {50: 0.27, 60: 0.027, 70: 0.703})

    n = 2000
    j = run(["project", "tests/golden/analysis/explain_register_wait.pg", "--explain", "--samples", str(n),
             "--seed", str(seed), "--format", "json"])
    if ok(j is not None, f"explain seed {seed}: runs"):
        b = j["explain"]["blocked"][0]
        ok(b["what"] == "?(reg(done)\\=nil)" and b["mass"] == 1, f"explain seed {seed}: every run waits for reg(done)")
        why = {w["status"]: w["mass"] for w in b["why"]}
        se = math.sqrt(0.3 * 0.7 / n)
        ok(abs(why.get("never replies", -1) - 0.3) <= 4 * se, f"explain seed {seed}: never replies near 0.3", why)
        ok(abs(why.get("not running", -1) - 0.7) <= 4 * se, f"explain seed {seed}: not running near 0.7", why)
        ok(abs(sum(why.values()) - 1) < 1e-9, f"explain seed {seed}: the reasons add up to 1")

    k = 40
    j = run(["project", trfile, "--samples", str(k), "--seed", str(seed), "--traces", str(k), "--query", "fl",
             "--format", "json"])
    if not ok(j is not None and len(j["traces"]) == k, f"traces seed {seed}: {k} sampled runs"):
        continue
    ends_fl = 0
    for t in j["traces"]:
        init = t["initial_values"]["fl"]
        acts = [s["action"] for s in t["actions"]]
        ok(acts[0] == ("a" if init else "b"), f"traces seed {seed}: first action follows fl", t)
        ok(abs(t["probability"] - (0.15 if init else 0.35)) < 1e-12, f"traces seed {seed}: the path's probability", t)
        ends_fl += 1 if init or "tossHead" in acts else 0
    ok(abs(j["queries"][0]["value"] - ends_fl / k) < 1e-12,
       f"traces seed {seed}: the traces are the projection's samples ({ends_fl}/{k})", j["queries"][0])
finish()
PY

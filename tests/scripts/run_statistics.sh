#!/usr/bin/env bash
# Statistical agreement of `pgolog run` (online execution on the simulated
# world) with `pgolog project` (exact closed-loop projection).
#
# For savePaint (programs/shipreject.pg) and the tiger plan (programs/
# tiger.pg), N = 2000 runs with the fixed seeds 1..N; the frequency of each
# outcome must lie within 4 standard errors, 4*sqrt(p(1-p)/N), of the exact
# probability p that `project --exact` gives (for p = 0.27, N = 2000 that is
# +-0.040; a correct sampler fails one such check with probability 6e-5, and
# since the seeds are fixed the test is deterministic). The exact values are
# also compared with the hand computations (see tests/golden/run/
# savepaint_projection.pg and tests/golden/tiger/tiger_projection.pg).
#
# Starting pgolog costs ~0.1 s per process, so the 2000 runs go through one
# piped REPL session (`:seed S` then `run(P).`, JSON Lines as pgolog run
# prints them); that the REPL's run is `pgolog run` is checked on seeds
# 1..40: the end events must be identical.
#
#   bash tests/scripts/run_statistics.sh build/pgolog
set -u
PGOLOG=${1:?usage: run_statistics.sh PATH/TO/pgolog}
export NO_COLOR=1 PGOLOG_HISTORY=
exec python3 - "$PGOLOG" <<'PY'
import json, math, subprocess, sys
sys.path.insert(0, "tests/scripts")
from checks import ok, finish

pg = sys.argv[1]
N = 2000

def project(path, main, queries, extra=()):
    args = [pg, "project", path, "--main", main, "--exact", "--format", "json", *extra]
    for q in queries:
        args += ["--query", q]
    p = subprocess.run(args, capture_output=True, text=True, timeout=60)
    d = json.loads(p.stdout)
    return {q["name"]: q["value"] for q in d["queries"]}

def repl_runs(path, main, seeds):
    inp = ":format json\n" + "".join(f":seed {s}\nrun({main}).\n" for s in seeds)
    p = subprocess.run([pg, "repl", path], input=inp, capture_output=True, text=True, timeout=120)
    ends = []
    for line in p.stdout.splitlines():
        try:
            d = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(d, dict) and d.get("event") == "end":
            ends.append(d)
    return ends

def cli_end(path, main, seed):
    p = subprocess.run([pg, "run", path, "--main", main, "--seed", str(seed), "--format", "json"],
                       capture_output=True, text=True, timeout=30)
    return json.loads(p.stdout.splitlines()[-1])

def check(label, ends, outcomes, exact, hand):
    for name, pred in outcomes.items():
        p = exact[name]
        ok(abs(p - hand[name]) <= 1e-9, f"{label}: project P({name}) = {p} = hand value {hand[name]}")
        k = sum(1 for e in ends if pred(e))
        f = k / len(ends)
        tol = 4 * math.sqrt(p * (1 - p) / len(ends))
        ok(abs(f - p) <= tol, f"{label}: frequency of {name} {k}/{len(ends)} = {f:.4f}, exact {p:.4f}, tolerance +-{tol:.4f}")

# --- savePaint ---------------------------------------------------------------
sp = "programs/shipreject.pg"
ends = repl_runs(sp, "savePaint", range(1, N + 1))
ok(len(ends) == N and all(e["status"] == "final" for e in ends), f"savePaint: {N} REPL runs, all final")
same = all(cli_end(sp, "savePaint", s) == ends[s - 1] for s in range(1, 41))
ok(same, "savePaint: pgolog run --seed S ends exactly as the REPL's run with :seed S (S = 1..40)")
t = lambda e: e["truth"]
outcomes = {
    "fl": lambda e: t(e)["fl"],
    "inspections=1": lambda e: t(e)["inspections"] == 1,
    "inspections=2": lambda e: t(e)["inspections"] == 2,
    "inspections=3": lambda e: t(e)["inspections"] == 3,
    "pa": lambda e: t(e)["pa"],
    "fl&er": lambda e: t(e)["fl"] and t(e)["er"],
    "start=50": lambda e: e["t"] == 50,
}
# hand: P(fl) = 0.3; inspections 1/2/3: 0.27, 0.027, 0.703; P(pa) = 0.95;
# falsely shipped 0.3*0.1^3; ends at 10*n + 40: P(t=50) = P(n=1).
hand = {"fl": 0.3, "inspections=1": 0.27, "inspections=2": 0.027, "inspections=3": 0.703,
        "pa": 0.95, "fl&er": 0.0003, "start=50": 0.27}
exact = project(sp, "savePaint", list(outcomes))
check("savePaint", ends, outcomes, exact, hand)

# --- tiger -------------------------------------------------------------------
tg = "programs/tiger.pg"
ends = repl_runs(tg, "main", range(1, N + 1))
ok(len(ends) == N and all(e["status"] == "final" for e in ends), f"tiger: {N} REPL runs, all final")
same = all(cli_end(tg, "main", s) == ends[s - 1] for s in range(1, 41))
ok(same, "tiger: pgolog run --seed S ends exactly as the REPL's run with :seed S (S = 1..40)")
outcomes = {
    "opened=tiger": lambda e: t(e)["opened"] == t(e)["tiger"],
    "listens=2": lambda e: t(e)["listens"] == 2,
    "listens=4": lambda e: t(e)["listens"] == 4,
    "tiger=left": lambda e: t(e)["tiger"] == "left",
}
# hand: eaten 0.0225/0.745; the walk ends after 2n listens w.p.
# 0.745*0.255^(n-1): 0.745, 0.189975; the prior 1/2.
hand = {"opened=tiger": 0.0225 / 0.745, "listens=2": 0.745, "listens=4": 0.745 * 0.255, "tiger=left": 0.5}
exact = project(tg, "main", list(outcomes), ["--horizon", "60"])
check("tiger", ends, outcomes, exact, hand)

finish()
PY

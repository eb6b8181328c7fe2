#!/usr/bin/env bash
# solve against independent reference values (tests/solve/expectimax.py, in
# exact fractions, sharing no code with pgolog):
#  - the tiger POMDP of programs/tiger_solve.pg for horizons 0 to 9:
#    `project --exact`'s policy value equals the separate expectimax;
#  - the fully observable corridor of tests/data/corridor_mdp.pg (the state
#    sensed every step) for horizons 1 to 8: the policy value equals value
#    iteration on the same MDP, averaged over the three start cells; and the
#    double-mode value agrees within 1e-9;
#  - with the memo off (PGOLOG_SOLVE_NO_MEMO=1, for bench/) the tiger's values
#    are the same, with no memo hits and more decision nodes evaluated.
#
#   bash tests/scripts/solve_reference.sh build/pgolog
set -u
PGOLOG=${1:?usage: solve_reference.sh PATH/TO/pgolog}
export NO_COLOR=1
exec python3 - "$PGOLOG" <<'PY'
import json, os, subprocess, sys, tempfile
from fractions import Fraction
sys.path.insert(0, "tests/scripts")
from checks import ok, finish

pg = sys.argv[1]

def reference(kind, h):
    p = subprocess.run([sys.executable, "tests/solve/expectimax.py", kind, str(h)], capture_output=True, text=True)
    return Fraction(p.stdout.strip())

def policy_value(path, main, exact=True):
    args = [pg, "project", path, "--main", main, "--format", "json"] + (["--exact"] if exact else [])
    p = subprocess.run(args, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        return None, p.stderr
    d = json.loads(p.stdout)
    return (Fraction(d["policy_value_exact"]) if exact else d["policy_value"]), d

with tempfile.TemporaryDirectory() as tmp:
    tiger = os.path.join(tmp, "tiger_h.pg")
    with open(tiger, "w") as f:
        f.write("include('%s').\n" % os.path.abspath("programs/tiger_solve.pg"))
        for h in range(10):
            f.write(f"proc(h{h}, tigerPlan({h})).\n")
    for h in range(10):
        v, d = policy_value(tiger, f"h{h}")
        r = reference("tiger", h)
        ok(v == r, f"tiger H={h}: policy value {v} = expectimax {r}", d)
    v, d = policy_value(tiger, "h9", exact=False)
    ok(v is not None and abs(v - float(reference("tiger", 9))) <= 1e-9, f"tiger H=9 in double mode: {v}", d)

    for h in (3, 6):
        args = [pg, "project", tiger, "--main", f"h{h}", "--exact", "--stats", "--format", "json"]
        on = json.loads(subprocess.run(args, capture_output=True, text=True, timeout=120).stdout)
        p = subprocess.run(args, capture_output=True, text=True, timeout=120, env=dict(os.environ, PGOLOG_SOLVE_NO_MEMO="1"))
        off = json.loads(p.stdout)
        ok(off["policy_value_exact"] == on["policy_value_exact"] == str(reference("tiger", h)),
           f"tiger H={h} with the memo off: the same value {off['policy_value_exact']}")
        ok(off["stats"]["memo_hits"] == 0 and off["stats"]["decision_nodes"] > on["stats"]["decision_nodes"],
           f"tiger H={h}: memo off evaluates {off['stats']['decision_nodes']} decision nodes (on: {on['stats']['decision_nodes']}, {on['stats']['memo_hits']} hits), no hits")

for h in range(1, 9):
    v, d = policy_value("tests/data/corridor_mdp.pg", f"h{h}")
    r = reference("corridor", h)
    ok(v == r, f"corridor H={h}: policy value {v} = value iteration {r}", d)
    vd, d = policy_value("tests/data/corridor_mdp.pg", f"h{h}", exact=False)
    ok(vd is not None and abs(vd - float(r)) <= 1e-9, f"corridor H={h} in double mode: {vd}", d)

finish()
PY

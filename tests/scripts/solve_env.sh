#!/usr/bin/env bash
# run --env of a plan with solve (programs/fetch_solve.pg): the controller
# decides each choice point from its belief while an external environment
# (tests/env/scripted_env.py) plays the camera and the trip. The camera's
# reading is fixed to notSeen, so the run is determined. Values derived by
# hand in tests/golden/solve/fetch_looks_first.pg: look 16, nil 8; after not
# seen (belief 1/7, the look's cost paid) kitchen -47/7, office 103/7.
#
#   bash tests/scripts/solve_env.sh build/pgolog
set -u
PGOLOG=${1:?usage: solve_env.sh PATH/TO/pgolog}
export NO_COLOR=1
exec python3 - "$PGOLOG" <<'PY'
import json, subprocess, sys
sys.path.insert(0, "tests/scripts")
from checks import ok, finish

pg = sys.argv[1]
env = ("python3 tests/env/scripted_env.py --process camera:2:camera --process fetch:5:fetched "
       "--replies camera=notSeen --replies fetched=done")
p = subprocess.run([pg, "run", "programs/fetch_solve.pg", "--seed", "1", "--exact", "--format", "json", "--env", env],
                   capture_output=True, text=True, timeout=60)
ev = [json.loads(l) for l in p.stdout.splitlines() if l.strip()]
choices = [e for e in ev if e.get("event") == "choice"]
ok(p.returncode == 0 and ev and ev[-1].get("status") == "final", "the run ends final", p.stdout + p.stderr)
ok(len(choices) == 2, "two choice events", choices)
if len(choices) == 2:
    first, second = choices
    ok(first["t"] == 0 and [(o["option"], o["exact"]) for o in first["options"]] == [("look", "16"), ("nil", "8")]
       and first["choice"] == "look", "t=0: look 16, nil 8: look", first)
    ok(second["t"] == 2 and [(o["option"], o["exact"]) for o in second["options"]] == [("kitchen", "-47/7"), ("office", "103/7")]
       and second["choice"] == "office", "t=2 after notSeen: kitchen -47/7, office 103/7: office", second)
sends = [e["action"] for e in ev if e.get("source") == "controller"]
ok(sends == ["send(fork,camera)", "send(goto,office)", "send(fork,fetch)"], "the controller looks, then fetches from the office", sends)
finish()
PY

#!/usr/bin/env bash
# Statistical agreement of `pgolog run` of a plan with solve (the controller
# decides every choice from its belief) with `pgolog project` of it (the
# exact closed-loop projection under the optimal policy).
#
# The tiger of programs/tiger_solve.pg (horizon 4): N = 1500 runs with the
# fixed seeds 1..N through one piped REPL session. The mean final reward must
# lie within 4 standard errors (4 s/sqrt(N), s the sample standard deviation)
# of the policy value that `project --exact` gives, which is 84533/20000 by
# hand (tests/golden/solve/tiger_values.pg); the frequency of opening the
# tiger's door within 4 sqrt(p(1-p)/N) of its exact probability. Every run
# has a choice event at t = 0 whose values are those of `pgolog policy`.
# The seeds are fixed, so the test is deterministic.
#
#   bash tests/scripts/solve_run_agreement.sh build/pgolog
set -u
PGOLOG=${1:?usage: solve_run_agreement.sh PATH/TO/pgolog}
export NO_COLOR=1 PGOLOG_HISTORY=
exec python3 - "$PGOLOG" <<'PY'
import json, math, subprocess, sys
sys.path.insert(0, "tests/scripts")
from checks import ok, finish

pg = sys.argv[1]
N = 1500
path = "programs/tiger_solve.pg"

p = subprocess.run([pg, "project", path, "--exact", "--format", "json"], capture_output=True, text=True, timeout=60)
d = json.loads(p.stdout)
value = d["policy_value"]
ok(d["policy_value_exact"] == "84533/20000", f"project: policy value {d['policy_value_exact']} = 84533/20000 (by hand)")
eaten = [q for q in d["queries"] if q["name"] == "eaten"][0]["value"]

inp = ":format json\n" + "".join(f":seed {s}\nrun(main).\n" for s in range(1, N + 1))
p = subprocess.run([pg, "repl", path], input=inp, capture_output=True, text=True, timeout=300)
ends, first_choices = [], []
for line in p.stdout.splitlines():
    try:
        e = json.loads(line)
    except json.JSONDecodeError:
        continue
    if not isinstance(e, dict):
        continue
    if e.get("event") == "end":
        ends.append(e)
    if e.get("event") == "choice" and e.get("t") == 0:
        first_choices.append(e)
ok(len(ends) == N and all(e["status"] == "final" for e in ends), f"{N} REPL runs, all final", p.stderr[-2000:])
rewards = [e["truth"]["reward"] for e in ends]
mean = sum(rewards) / len(rewards)
sd = math.sqrt(sum((r - mean) ** 2 for r in rewards) / (len(rewards) - 1))
tol = 4 * sd / math.sqrt(len(rewards))
ok(abs(mean - value) <= tol, f"mean reward {mean:.4f} vs policy value {value:.4f}, tolerance +-{tol:.4f}")
k = sum(1 for e in ends if e["truth"]["reward"] <= -100)  # only the tiger's door costs 100
f = k / len(ends)
tol = 4 * math.sqrt(eaten * (1 - eaten) / len(ends))
ok(abs(f - eaten) <= tol, f"frequency of being eaten {k}/{len(ends)} = {f:.4f}, exact {eaten:.4f}, tolerance +-{tol:.4f}")

pol = json.loads(subprocess.run([pg, "policy", path, "--format", "json"], capture_output=True, text=True, timeout=60).stdout)
root = pol["nodes"][pol["roots"][0]["node"] - 1]
want = [(o["option"], o["value"]) for o in root["options"]]
ok(len(first_choices) == N and all([(o["option"], o["value"]) for o in c["options"]] == want and c["choice"] == root["choice"]
                                   for c in first_choices),
   f"every run's first choice event has the policy's values {want} and takes {root['choice']}")

# pgolog run prints the same choice event as the REPL's run.
p = subprocess.run([pg, "run", path, "--seed", "1", "--format", "json"], capture_output=True, text=True, timeout=60)
cli = [json.loads(l) for l in p.stdout.splitlines() if l.strip()]
ok(cli and cli[-1] == ends[0], "pgolog run --seed 1 ends as the REPL's run with :seed 1", p.stdout)
ok(any(e.get("event") == "choice" and e["choice"] == root["choice"] for e in cli), "pgolog run prints choice events")
finish()
PY

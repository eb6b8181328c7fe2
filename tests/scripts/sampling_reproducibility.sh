#!/usr/bin/env bash
# Reproducibility of Monte Carlo projection (`project --samples N`):
#   - the same --seed gives byte-identical query values and intervals (the
#     JSON text from "samples" to "stats", which holds timings) across runs;
#   - --threads 1, 2 and 3 give identical query values and intervals for one
#     seed (each sample is seeded from (seed, sample index), so the result
#     does not depend on how samples are split between threads);
#   - different seeds give different estimates (for the seeds used here; with
#     2000 samples two seeds giving the same estimate of every random query
#     would be a coincidence of probability far below 1e-3);
#   - the seed is printed in text output ("(N samples, seed S)") and in JSON;
#     without --seed one is chosen, printed, and reproduces the run when given.
#
#   bash tests/scripts/sampling_reproducibility.sh build/pgolog
set -u
PGOLOG=${1:?usage: sampling_reproducibility.sh PATH/TO/pgolog}
export NO_COLOR=1 PGOLOG_HISTORY=
exec python3 - "$PGOLOG" <<'PY'
import json, re, subprocess, sys
sys.path.insert(0, "tests/scripts")
from checks import ok, finish

pg = sys.argv[1]

def run(args):
    return subprocess.run([pg] + args, capture_output=True, text=True, timeout=60)

def body(out):
    # The JSON text without the "stats" member (seconds differ between runs).
    i = out.find('"samples"')
    j = out.find(',"stats"')
    return out[i:j] if i >= 0 and j > i else None

programs = [
    ("savePaint", ["programs/shipreject.pg", "--main", "savePaint"], 2000),
    ("tiger", ["programs/tiger.pg"], 2000),
    ("widgets20", ["bench/widgets20.pg"], 3000),
    ("coins3", ["tests/golden/sampling/coins3.pg"], 2000),
]

for label, prog, n in programs:
    base = ["project"] + prog + ["--samples", str(n), "--format", "json"]
    a = run(base + ["--seed", "42"])
    b = run(base + ["--seed", "42"])
    ok(a.returncode == 0 and b.returncode == 0, f"{label}: exit codes {a.returncode}, {b.returncode}")
    ba, bb = body(a.stdout), body(b.stdout)
    ok(ba is not None and ba == bb, f"{label}: seed 42 twice: identical JSON from samples to stats")
    for t in ("1", "2", "3"):
        c = run(base + ["--seed", "42", "--threads", t])
        ok(body(c.stdout) == ba, f"{label}: --threads {t} gives the same values and intervals as without --threads")
    d = run(base + ["--seed", "43"])
    try:
        qa = [(q["value"], q["interval"]) for q in json.loads(a.stdout)["queries"]]
        qd = [(q["value"], q["interval"]) for q in json.loads(d.stdout)["queries"]]
        ok(qa != qd, f"{label}: seeds 42 and 43 give different estimates")
        ok(json.loads(d.stdout)["seed"] == 43, f"{label}: JSON seed 43")
    except (json.JSONDecodeError, KeyError) as e:
        ok(False, f"{label}: JSON: {e}")

# Text output prints the sample count and the seed.
t = run(["project", "programs/shipreject.pg", "--samples", "500", "--seed", "12345"])
ok(t.returncode == 0 and "(500 samples, seed 12345)" in t.stdout, "text output names '(500 samples, seed 12345)'")
ok("95% [" in t.stdout, "text output prints 95% intervals")

# Without --seed: a seed is chosen and printed (text and JSON), and giving it
# back reproduces the run.
t = run(["project", "programs/shipreject.pg", "--main", "savePaint", "--samples", "500"])
m = re.search(r"\(500 samples, seed (\d+)\)", t.stdout)
ok(t.returncode == 0 and m is not None, "without --seed the text output prints the chosen seed")
if m:
    again = run(["project", "programs/shipreject.pg", "--main", "savePaint", "--samples", "500", "--seed", m.group(1)])
    ok(again.stdout == t.stdout,
       f"--seed {m.group(1)} reproduces the text output of the run that chose it")
j = run(["project", "programs/shipreject.pg", "--main", "savePaint", "--samples", "500", "--format", "json"])
try:
    dj = json.loads(j.stdout)
    s = dj.get("seed")
    ok(isinstance(s, int) and not isinstance(s, bool) and s >= 0, f"without --seed the JSON has an integer seed ({s})")
    ok(dj.get("samples") == 500, "JSON samples = 500")
    again = run(["project", "programs/shipreject.pg", "--main", "savePaint", "--samples", "500", "--format", "json", "--seed", str(s)])
    ok(body(again.stdout) == body(j.stdout), "the printed JSON seed reproduces the run")
except (json.JSONDecodeError, TypeError) as e:
    ok(False, f"without --seed: JSON: {e}: {j.stdout!r}")
j2 = run(["project", "programs/shipreject.pg", "--main", "savePaint", "--samples", "500", "--format", "json"])
try:
    ok(json.loads(j2.stdout)["seed"] != json.loads(j.stdout)["seed"], "two runs without --seed choose different seeds")
except (json.JSONDecodeError, KeyError) as e:
    ok(False, f"JSON: {e}")

finish()
PY

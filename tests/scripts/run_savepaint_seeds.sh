#!/usr/bin/env bash
# The paper's savePaint never inspects more than three times (section 6):
# `pgolog run programs/shipreject.pg --main savePaint --format json` with the
# seeds 1..300; every run must end with status final, truth.inspections <= 3,
# and each of 1, 2 and 3 inspections must occur.
#
# Why at most three: a notok reply makes Bel(fl) = 1 (loop ends); after k OKs
# Bel(fl) = 0.3*0.1^k/(0.7+0.3*0.1^k) = 3/73, 3/703 (> 0.001), 3/7003
# (=< 0.001, loop ends). P(1, 2, 3 inspections) = 0.27, 0.027, 0.703, so over
# 300 seeds "2" is missed with probability 0.973^300 = 3e-4 (the seeds are
# fixed: deterministic).
# Also: the run ends at t = 10*n + 40 (n inspections, 30 s of paint wait,
# 10 s of ship/reject); it ships (no reject) iff every reply was ok, i.e. iff
# Bel(fl) < 1, so er is true only for a flawed widget with n = 3; the
# inspection counter in the trace matches (n countInspection events).
#
#   bash tests/scripts/run_savepaint_seeds.sh build/pgolog
set -u
PGOLOG=${1:?usage: run_savepaint_seeds.sh PATH/TO/pgolog}
export NO_COLOR=1
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
seq 1 300 | xargs -P 2 -I{} sh -c '"$0" run programs/shipreject.pg --main savePaint --seed {} --format json > "$1/{}.jsonl" 2>"$1/{}.err"; echo $? > "$1/{}.rc"' "$PGOLOG" "$TMP"
exec python3 - "$TMP" <<'PY'
import json, os, sys
sys.path.insert(0, "tests/scripts")
from checks import ok, finish
d = sys.argv[1]
counts = {}
problems = []
for s in range(1, 301):
    rc = open(f"{d}/{s}.rc").read().strip()
    err = open(f"{d}/{s}.err").read()
    lines = [json.loads(l) for l in open(f"{d}/{s}.jsonl") if l.strip()]
    end = lines[-1]
    start = lines[0]
    n = end.get("truth", {}).get("inspections")
    counts[n] = counts.get(n, 0) + 1
    acts = [e.get("action") for e in lines]
    why = []
    if rc != "0": why.append(f"exit code {rc}")
    if err: why.append(f"stderr: {err!r}")
    if start.get("event") != "start" or start.get("seed") != s: why.append("start event/seed")
    if end.get("event") != "end" or end.get("status") != "final": why.append(f"end {end}")
    if not isinstance(n, int) or not 1 <= n <= 3: why.append(f"inspections {n}")
    if acts.count("countInspection") != n or acts.count("send(fork,inspect)") != n: why.append("inspection events")
    if isinstance(n, int) and end.get("t") != 10 * n + 40: why.append(f"end time {end.get('t')}")
    ok_all = acts.count("reply(inspect,ok)") == n
    if ok_all != ("send(fork,ship)" in acts) or ok_all == ("send(fork,reject)" in acts): why.append("ship/reject choice")
    fl, er = end["truth"]["fl"], end["truth"]["er"]
    if er != (fl and ok_all): why.append("er")
    if why:
        problems.append((s, why))
ok(not problems, "300 runs end final with 1 to 3 inspections, at t = 10n+40, ship iff all ok",
   "\n".join(f"seed {s}: {'; '.join(why)}" for s, why in problems[:10]))
for n in (1, 2, 3):
    ok(counts.get(n, 0) > 0, f"{counts.get(n, 0)} runs with {n} inspection(s)", counts)
finish()
PY

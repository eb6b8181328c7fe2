#!/usr/bin/env bash
# `--stats` is deterministic: the same program run again in a new process
# prints the same counts, interned terms and states and collections
# included (only seconds and the peak resident set are measurements). Before
# session 11 the stepper's direct-mapped resolution caches chose their
# slots by the addresses of terms and fluent parts, so which resolutions
# were answered again, what was interned and when a collection ran changed
# with address-space randomisation (widgets N = 10: 3,303 to 3,501 states,
# 7 to 13 collections over four runs). Checked on 2^10 initial situations
# of the widgets domain, whose value is P(all flaws detected) = 0.97^10 by
# hand, and on the closed loop of the tiger.
#
#   bash tests/scripts/stats_deterministic.sh build/pgolog
set -u
PGOLOG=${1:?usage: stats_deterministic.sh PATH/TO/pgolog}
export NO_COLOR=1
exec python3 - "$PGOLOG" <<'PY'
import json, subprocess, sys
sys.path.insert(0, "tests/scripts")
from checks import ok, finish, widgets_program

pg = sys.argv[1]
MEASURED = {"seconds", "peak_memory_kb"}

def run(args):
    p = subprocess.run([pg, "project"] + args + ["--stats", "--format", "json"], capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        return None, p.stderr
    return json.loads(p.stdout), ""

w10 = widgets_program(10)

for name, args, check in (
        ("widgets N=10", [w10], ("allDetected", 0.97 ** 10, 1e-9)),
        ("tiger closed loop, horizon 60", ["programs/tiger.pg", "--horizon", "60"], None)):
    first, err = run(args)
    ok(first is not None, f"{name}: runs", err)
    if first is None:
        continue
    if check:
        v = [q["value"] for q in first["queries"] if q["name"] == check[0]][0]
        ok(abs(v - check[1]) <= check[2], f"{name}: {check[0]} = {v} matches the hand value {check[1]:.10g}")
    stats = {k: v for k, v in first["stats"].items() if k not in MEASURED}
    ok({"terms", "states", "collected", "collections"} <= stats.keys(), f"{name}: --stats has the interned and collected counts", str(stats))
    for i in range(4):
        again, err = run(args)
        if again is None:
            ok(False, f"{name}: runs again", err)
            continue
        s2 = {k: v for k, v in again["stats"].items() if k not in MEASURED}
        ok(s2 == stats, f"{name}: run {i + 2} prints the same statistics", f"{s2} vs {stats}")
        ok(again["queries"] == first["queries"], f"{name}: run {i + 2} prints the same numbers")

finish()
PY

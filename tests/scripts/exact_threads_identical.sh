#!/usr/bin/env bash
# Exact projection with --threads K in floating point prints identical
# numbers (JSON values carry 10 decimals) for K = 1, 2 and 3 and over
# repeated runs: each initial situation is
# one task with a fresh private generation of terms, so the order in which
# weights are added does not depend on which tasks a worker ran before
# (before session 2's review it could, in the last bits). Checked on 2^8
# initial situations of the widgets domain (P(all flaws detected) = 0.97^8 by
# hand, within 1e-9: JSON rounds to 10 decimals) and on the tiger's closed loop (P(eaten) = 0.0225/0.745
# by hand, horizon 100: within 1e-6 of the unbounded value, see tiger.pg).
#
#   bash tests/scripts/exact_threads_identical.sh build/pgolog
set -u
PGOLOG=${1:?usage: exact_threads_identical.sh PATH/TO/pgolog}
export NO_COLOR=1
exec python3 - "$PGOLOG" <<'PY'
import json, subprocess, sys
sys.path.insert(0, "tests/scripts")
from checks import ok, finish, widgets_program

pg = sys.argv[1]

def queries(args):
    p = subprocess.run([pg, "project"] + args + ["--format", "json"], capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        return None, p.stderr
    doc = json.loads(p.stdout)
    # repr of the printed floats
    return [(q["name"], repr(q["value"])) for q in doc["queries"]] + [("final", repr(doc["final"]))], ""

w8 = widgets_program(8)

for name, args, check in (
        ("widgets N=8", [w8], ("allDetected", 0.97 ** 8, 1e-9)),
        ("tiger closed loop, horizon 100", ["programs/tiger.pg", "--horizon", "100"], ("eaten", 0.0225 / 0.745, 1e-6))):
    base, err = queries(args + ["--threads", "1"])
    ok(base is not None, f"{name}: --threads 1 runs", err)
    if base is None:
        continue
    v = float(dict(base)[check[0]])
    ok(abs(v - check[1]) <= check[2], f"{name}: {check[0]} = {v} matches the hand value {check[1]:.10g}")
    for k in (2, 3, 2, 3):
        got, err = queries(args + ["--threads", str(k)])
        ok(got == base, f"{name}: --threads {k} prints the same numbers as --threads 1", f"{got} vs {base} {err}")

finish()
PY

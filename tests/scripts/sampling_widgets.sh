#!/usr/bin/env bash
# The many-object domain bench/widgets20.pg (20 widgets, flawed with 0.3
# each: 2^20 initial situations): sampling takes over where exact
# enumeration blows up.
#   - `project --samples 5000 --seed 1` succeeds (exit 0, final 1) and its 95%
#     intervals contain the hand values P(all detected) = 0.97^20 = 0.5438 and
#     E[detectedCount] = 20 * 0.3 * 0.9 = 5.4 (deterministic for this seed;
#     the same over seeds 1..3 in sampling_agreement.sh), both estimates
#     within 4 standard errors (SE sqrt(0.5438*0.4562/5000) = 0.0070 and
#     sqrt(20*0.27*0.73/5000) = 0.028);
#   - with --threads 2 the result is the same.
# Exact projection of widgets20 under --max-configs 100000 should fail fast
# (exit 1, a message naming --max-configs); it currently takes ~10 minutes
# before failing, so that check is tests/scripts/sampling_widgets_max_configs.sh.pending;
# the 8-widget version is tests/golden/sampling/widgets8_max_configs.pg.
#
#   bash tests/scripts/sampling_widgets.sh build/pgolog
set -u
PGOLOG=${1:?usage: sampling_widgets.sh PATH/TO/pgolog}
export NO_COLOR=1 PGOLOG_HISTORY=
exec python3 - "$PGOLOG" <<'PY'
import json, math, subprocess, sys, time
sys.path.insert(0, "tests/scripts")
from checks import ok, finish

pg = sys.argv[1]

exact = {"allDetected": 0.97 ** 20, "detectedCount": 5.4}
var = {"allDetected": 0.97 ** 20 * (1 - 0.97 ** 20), "detectedCount": 20 * 0.27 * 0.73}
n = 5000
outs = {}
for threads in ("1", "2"):
    t0 = time.time()
    p = subprocess.run([pg, "project", "bench/widgets20.pg", "--samples", str(n), "--seed", "1", "--threads", threads,
                        "--format", "json"], capture_output=True, text=True, timeout=50)
    dt = time.time() - t0
    ok(p.returncode == 0, f"--samples {n} --seed 1 --threads {threads}: exit {p.returncode} in {dt:.1f} s {p.stderr.strip()}")
    try:
        d = json.loads(p.stdout)
    except json.JSONDecodeError:
        ok(False, f"not JSON: {p.stdout!r}")
        continue
    outs[threads] = d["queries"]
    ok(d.get("final") == 1 and d.get("samples") == n and d.get("seed") == 1, f"threads {threads}: final 1, samples {n}, seed 1")
    q = {x["name"]: x for x in d["queries"]}
    for name, e in exact.items():
        lo, hi = q[name]["interval"]
        v = q[name]["value"]
        ok(lo <= e <= hi, f"threads {threads}: {name}: exact {e:.4f} in the 95% interval [{lo:.4f}, {hi:.4f}]")
        se = math.sqrt(var[name] / n)
        ok(abs(v - e) <= 4 * se, f"threads {threads}: {name}: estimate {v:.4f} within 4 SE ({4 * se:.4f}) of {e:.4f}")
ok(outs.get("1") is not None and outs.get("1") == outs.get("2"), "--threads 1 and --threads 2 give the same queries")

finish()
PY

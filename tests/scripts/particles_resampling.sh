#!/usr/bin/env bash
# PENDING (bug): with --particles N and a belief that is really resampled,
# Bel(fl(w1)) after the first ok reply must be close to the exact 3/73.
#
# Domain: tests/golden/sampling/particles_widgets.pg (10 widgets, 1024
# initial situations, noisy sensor on w1: notok with 0.9 if flawed). With
# N = 300 the belief is resampled (1024 > 300): about 0.3 N = 90 particles
# have fl(w1); at t = 10 their inspection splits them into notok (0.9) and
# ok (0.1), so about 9 (Binomial(90, 0.1), sd 2.8) keep ok, and after the ok
# Bel(fl(w1)) = k/(k + 210) = 3/73 = 0.041 +- 0.012. Expected: within
# 3*sqrt(p(1-p)/N) = 0.034 of 3/73 in at least 18 of the seeds 1..20 (a
# correct filter misses with probability about 1e-3 per seed: k =< 1).
#
# Actual: within tolerance in 6 of 20 seeds; 12 give Bel = 0 (no fl(w1)
# particle kept the ok branch, which a correct filter does with probability
# 0.9^90 = 8e-5), one gives 0.28. With N = 100 over seeds 1..100: 84 runs
# give 0 and 11 give 0.3 (all fl(w1) particles kept ok).
# Likely cause: systematic resampling (belief.cpp, Updater::resample) with
# one grid offset u runs before the observation, on the configurations split
# by the process's prob; after the first resampling each particle's weight is
# a whole number of grid steps, so the notok/ok sub-slots of all fl(w1)
# particles sit at the same offset from the grid and are kept all together
# or not at all, instead of independently (multinomial or residual
# resampling, or resampling after weighting, would not have this).
#
#   bash tests/scripts/particles_resampling.sh.pending build/pgolog
set -u
PGOLOG=${1:?usage: particles_resampling.sh PATH/TO/pgolog}
export NO_COLOR=1 PGOLOG_HISTORY=
exec python3 - "$PGOLOG" <<'PY'
import json, math, subprocess, sys
sys.path.insert(0, "tests/scripts")
from checks import ok, finish

pg = sys.argv[1]
F = "tests/golden/sampling/particles_widgets.pg"
N = 300
p = 3 / 73
tol = 3 * math.sqrt(p * (1 - p) / N)
good = 0
vals = []
for seed in range(1, 21):
    r = subprocess.run([pg, "run", F, "--particles", str(N), "--seed", str(seed), "--truth", "fl(w1)=false",
                        "--watch", "fl(w1)", "--horizon", "100", "--format", "json"],
                       capture_output=True, text=True, timeout=30)
    evs = [json.loads(l) for l in r.stdout.splitlines() if l.strip()]
    first = [e for e in evs if e.get("action") == "reply(inspect,ok)"][:1]
    v = first[0]["bel"]["fl(w1)"] if first else None
    vals.append(v)
    if v is not None and abs(v - p) <= tol:
        good += 1
ok(good >= 18, f"Bel(fl(w1)) after the first ok within {tol:.4f} of 3/73 in {good} of 20 seeds", vals)
finish()
PY

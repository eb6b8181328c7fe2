#!/usr/bin/env bash
# Monte Carlo projection (`project --samples N --seed S`) agrees with the exact
# values on programs where exact projection also runs.
#
# For each program and query the exact value is a hand computation (stated
# below, and compared with `project` exact enumeration where that is
# feasible). For the seeds 1, 2, 3 the script checks:
#   - the JSON has "samples": N and "seed": S, each query an "interval"
#     [low, high] with low <= value <= high;
#   - a probability's interval is the 95% Wilson interval of value = k/N
#     (recomputed here, z = 1.959963984540054); an expectation's interval is
#     symmetric around the value, with half-width z*s/sqrt(N) where s (the
#     sample standard deviation) is within 25% of the hand-computed one
#     (0 when the quantity is the same in every run);
#   - the exact value lies inside the interval. A 95% interval misses the
#     exact value 1 time in 20 by chance, so over the K (57) checks
#     whose value is random a correct sampler misses about K/20; the test
#     allows up to m misses, the smallest m with P(Binomial(K, 0.05) > m) <
#     0.001 (m = 9 for K = 57), and prints each miss. Where the value is not
#     random (the exact value is 0 or 1, or an expectation is the same in
#     every run) a miss is a failure. The seeds are fixed, so the test is
#     deterministic: with seeds 1, 2, 3 it sees 2 misses (seed 2: savePaint
#     painted, 3.0 standard errors off; tiger eaten, 2.4). Over seeds 1..150
#     the z-scores of those estimates had mean 0.02 and sd 1.04 / 1.03;
#   - the point estimate is within 4 standard errors sqrt(var/N) of the exact
#     value (var = p(1-p) for a probability, the hand-computed variance for an
#     expectation); by chance it fails with probability 6e-5 per check.
#
#   bash tests/scripts/sampling_agreement.sh build/pgolog
set -u
PGOLOG=${1:?usage: sampling_agreement.sh PATH/TO/pgolog}
export NO_COLOR=1 PGOLOG_HISTORY=
exec python3 - "$PGOLOG" <<'PY'
import json, math, subprocess, sys
sys.path.insert(0, "tests/scripts")
from checks import ok, finish
import checks
checks.quiet = True

pg = sys.argv[1]
Z = 1.959963984540054
SEEDS = [1, 2, 3]
random_checks = 0
misses = []

def pgolog(args, timeout=60):
    p = subprocess.run([pg] + args, capture_output=True, text=True, timeout=timeout)
    return p

def wilson(p, n):
    d = 1 + Z * Z / n
    c = (p + Z * Z / (2 * n)) / d
    h = Z / d * math.sqrt(max(p * (1 - p), 0) / n + Z * Z / (4 * n * n))
    return max(0.0, c - h), min(1.0, c + h)

# (label, file, main, extra args, N, {query: (kind, exact, variance or None)})
# variance None for probabilities: p(1-p).
P, E = "probability", "expectation"
cases = []

# Three fair coins (tests/golden/sampling/coins3.pg): P(all heads) = 1/8,
# P(no heads) = 1/8, P(heads >= 2) = 4/8; heads ~ Binomial(3, 1/2):
# E = 1.5, Var = 3/4; duration 3 in every run.
cases.append(("coins3", "tests/golden/sampling/coins3.pg", "main", [], 2000, {
    "allHeads": (P, 0.125, None), "noHeads": (P, 0.125, None), "twoOrMore": (P, 0.5, None),
    "heads": (E, 1.5, 0.75), "duration": (E, 3.0, 0.0)}))

# shipreject main: falselyShipped = 0.3*0.1 = 0.03; nothing else random;
# every run lasts 20 s.
cases.append(("shipreject main", "programs/shipreject.pg", "main", [], 2000, {
    "falselyShipped": (P, 0.03, None), "wronglyRejected": (P, 0.0, None), "painted": (P, 0.0, None),
    "processed": (P, 1.0, None), "duration": (E, 20.0, 0.0), "inspectionsMade": (E, 0.0, 0.0)}))

# progEx: painted 0.95, falselyShipped 0.03, duration 50 in every run.
cases.append(("progEx", "programs/shipreject.pg", "progEx", [], 2000, {
    "painted": (P, 0.95, None), "falselyShipped": (P, 0.03, None), "processed": (P, 1.0, None),
    "duration": (E, 50.0, 0.0)}))

# savePaint (closed loop): inspections n = 1, 2, 3 with 0.27, 0.027, 0.703
# (tests/golden/run/savepaint_projection.pg). E[n] = 2.433,
# E[n^2] = 0.27 + 4*0.027 + 9*0.703 = 6.705, Var[n] = 6.705 - 2.433^2 =
# 0.785511; duration = 10 n + 40: E = 64.33, Var = 100 Var[n] = 78.5511.
# falselyShipped = 0.3*0.1^3 = 0.0003; painted 0.95.
vn = 6.705 - 2.433 ** 2
cases.append(("savePaint", "programs/shipreject.pg", "savePaint", [], 2000, {
    "falselyShipped": (P, 0.0003, None), "painted": (P, 0.95, None),
    "inspections=1": (P, 0.27, None), "inspections=2": (P, 0.027, None), "inspections=3": (P, 0.703, None),
    "inspectionsMade": (E, 2.433, vn), "duration": (E, 64.33, 100 * vn)}))

# tiger (closed loop): the walk ends after K pairs of listens, K geometric
# with success 0.745: P(eaten) = 0.0225/0.745; listens = 2K, E = 2/0.745,
# Var = 4 * 0.255/0.745^2; P(tiger = left) = 1/2; 'sure' in every run.
cases.append(("tiger", "programs/tiger.pg", "main", [], 2000, {
    "eaten": (P, 0.0225 / 0.745, None), "listened": (E, 2 / 0.745, 4 * 0.255 / 0.745 ** 2),
    "tiger=left": (P, 0.5, None), "sure": (P, 1.0, None)}))

# widgets20 (bench/widgets20.pg): P(all detected) = 0.97^20 = 0.5438;
# detected ~ Binomial(20, 0.27): E = 5.4, Var = 20*0.27*0.73 = 3.942.
cases.append(("widgets20", "bench/widgets20.pg", "main", [], 5000, {
    "allDetected": (P, 0.97 ** 20, None), "detectedCount": (E, 5.4, 20 * 0.27 * 0.73)}))

# The hand values are the exact projection's (where it is feasible).
for label, path, main, extra, n, qs in cases:
    if label == "widgets20":
        continue  # 2^20 initial situations: exact enumeration is what sampling replaces
    args = ["project", path, "--main", main, "--format", "json"] + extra
    if label == "tiger":
        args += ["--horizon", "60"]  # the cut mass is below 1e-17
    for q in qs:
        args += ["--query", q]
    p = pgolog(args)
    try:
        d = json.loads(p.stdout)
        got = {q["name"]: q["value"] for q in d["queries"]}
    except (json.JSONDecodeError, KeyError):
        ok(False, f"{label}: exact projection: {p.stdout} {p.stderr}")
        continue
    for q, (kind, exact, var) in qs.items():
        ok(abs(got[q] - exact) <= 1e-9, f"{label}: exact projection {q} = {got[q]}, hand value {exact}")

for label, path, main, extra, n, qs in cases:
    for seed in SEEDS:
        args = ["project", path, "--main", main, "--samples", str(n), "--seed", str(seed), "--format", "json"] + extra
        for q in qs:
            args += ["--query", q]
        p = pgolog(args)
        tag = f"{label} seed {seed}"
        ok(p.returncode == 0, f"{tag}: exit {p.returncode}: {p.stderr}")
        try:
            d = json.loads(p.stdout)
        except json.JSONDecodeError:
            ok(False, f"{tag}: not JSON: {p.stdout!r}")
            continue
        ok(d.get("samples") == n, f"{tag}: samples = {d.get('samples')}, expected {n}")
        ok(d.get("seed") == seed, f"{tag}: seed = {d.get('seed')}, expected {seed}")
        ok(d.get("final") == 1 and d.get("blocked") == 0 and d.get("cut") == 0,
           f"{tag}: final/blocked/cut = {d.get('final')}/{d.get('blocked')}/{d.get('cut')}, expected 1/0/0")
        got = {q["name"]: q for q in d.get("queries", [])}
        for q, (kind, exact, var) in qs.items():
            r = got.get(q)
            if r is None:
                ok(False, f"{tag}: no query {q}")
                continue
            v, iv = r.get("value"), r.get("interval")
            ok(r.get("kind") == kind, f"{tag}: {q} kind {r.get('kind')}, expected {kind}")
            if not (isinstance(iv, list) and len(iv) == 2 and all(isinstance(x, (int, float)) for x in iv)):
                ok(False, f"{tag}: {q} interval {iv!r} is not [low, high]")
                continue
            lo, hi = iv
            eps = 1e-9
            ok(lo - eps <= v <= hi + eps, f"{tag}: {q} value {v} not in its interval [{lo}, {hi}]")
            if kind == P:
                wl, wh = wilson(v, n)
                ok(abs(lo - wl) <= 1e-8 and abs(hi - wh) <= 1e-8,
                   f"{tag}: {q} interval [{lo}, {hi}], Wilson interval of {v} with n = {n} is [{wl}, {wh}]")
                var = exact * (1 - exact)
            else:
                hw = (hi - lo) / 2
                ok(abs((lo + hi) / 2 - v) <= 1e-8, f"{tag}: {q} normal interval [{lo}, {hi}] not centred on {v}")
                want = Z * math.sqrt(var / n)
                ok(abs(hw - want) <= max(0.25 * want, 1e-9),
                   f"{tag}: {q} half-width {hw}, expected z*sd/sqrt(N) = {want} (+-25%)")
            inside = lo - eps <= exact <= hi + eps
            random_value = var > 0
            if random_value:
                random_checks += 1
                if not inside:
                    misses.append(f"{tag}: exact {q} = {exact} not in the 95% interval [{lo}, {hi}] (value {v})")
            else:
                ok(inside, f"{tag}: exact {q} = {exact} not in the 95% interval [{lo}, {hi}] (not random)")
            se = math.sqrt(var / n)
            ok(abs(v - exact) <= 4 * se + 1e-9,
               f"{tag}: {q} estimate {v}, exact {exact}, more than 4 standard errors ({4 * se:.5f}) apart")

# The miss budget for the random checks.
def binom_tail(k, p, m):  # P(X > m), X ~ Binomial(k, p)
    return 1 - sum(math.comb(k, i) * p ** i * (1 - p) ** (k - i) for i in range(m + 1))
m = 0
while binom_tail(random_checks, 0.05, m) >= 0.001:
    m += 1
for x in misses:
    print("miss (allowed by chance):", x)
ok(len(misses) <= m, f"{len(misses)} of {random_checks} random exact values outside their 95% intervals; at most {m} expected (P < 0.001)")
print(f"exact value inside the 95% interval: {random_checks - len(misses)} of {random_checks} random checks ({len(misses)} misses, at most {m} allowed)")
finish()
PY

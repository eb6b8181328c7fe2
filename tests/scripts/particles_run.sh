#!/usr/bin/env bash
# `pgolog run --particles N`: the belief state kept as at most N weighted
# particles (systematic resampling whenever a belief has more than N
# configurations), with a warning on stderr when an observation is predicted
# by few particles.
#
# 1. savePaint (programs/shipreject.pg), --truth fl=false, N = 1000, seeds
#    1..3: Bel(fl) starts at 0.3 and after the first ok reply is close to the
#    exact 0.03/(0.03+0.7) = 3/73 = 0.0410959, within 3*sqrt(p(1-p)/N)
#    (+-0.0188); the run ends final. (The exact run, without --particles,
#    gives 3/73 to 1e-9.)
# 2. savePaint, --truth fl=true, N = 2, seeds 1..8: at t = 10 the belief has
#    3 configurations (fl & notok 0.27, fl & ok 0.03, neg(fl) & ok 0.7), more
#    than 2, so it is resampled to 2 particles; depending on the seed the
#    notok configuration keeps a particle or not. Each run ends final (exit 0)
#    or, when the world's notok is predicted by no particle, with status
#    error, a message with "probability 0", and exit 1. For these seeds both
#    happen (deterministic for fixed seeds).
# 3. A degeneracy warning: 200 equally likely places (weight 0.005 each),
#    N = 100: systematic resampling with step 0.01 keeps every other place,
#    so 5 of the 10 places p1..p10 where the sensor says yes; the true place
#    p3 gives yes, predicted by a fraction 0.05 < 1/10 of the particles:
#    stderr warns ("particle filter degenerating ... reply(look,yes)"); the
#    run ends final with Bel(pos in p1..p10) = 1.
# 4. N = 1, two equally likely states, a perfect sensor: the one particle is
#    one of the states, so of --truth tiger=left and --truth tiger=right
#    exactly one run ends with status error "probability 0" (exit 1) and the
#    other final (exit 0).
# 5. --particles 0 and --particles N --exact are usage errors (exit 2).
#
#   bash tests/scripts/particles_run.sh build/pgolog
set -u
PGOLOG=${1:?usage: particles_run.sh PATH/TO/pgolog}
export NO_COLOR=1 PGOLOG_HISTORY=
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
python3 - "$TMP" <<'PY'
import sys
d = sys.argv[1]
import shutil
shutil.copy("tests/data/look200.pg", f"{d}/look.pg")  # 200 places, yes in p1..p10
with open(f"{d}/two.pg", "w") as f:
    f.write("""domain(door, [left, right]).
fluent(tiger, door).
initially(tiger, [0.5 : left, 0.5 : right]).
proc(listenProc, [waitTime(1), if(tiger = left, reply(hear, left), reply(hear, right))]).
process(listen, listenProc).
proc(main, [send(fork, listen), ?(reg(hear) \\= nil)]).
""")
PY
exec python3 - "$PGOLOG" "$TMP" <<'PY'
import json, math, subprocess, sys
sys.path.insert(0, "tests/scripts")
from checks import ok, finish

pg, tmp = sys.argv[1], sys.argv[2]

def run(args):
    p = subprocess.run([pg, "run"] + args + ["--format", "json"], capture_output=True, text=True, timeout=30)
    evs = []
    for line in p.stdout.splitlines():
        try:
            evs.append(json.loads(line))
        except json.JSONDecodeError:
            pass
    return p, evs

def end(evs):
    return evs[-1] if evs and evs[-1].get("event") == "end" else {}

sp = "programs/shipreject.pg"

# 1. savePaint, fl = false, N = 1000.
p_ok = 3 / 73
N = 1000
for seed in (1, 2, 3):
    p, evs = run([sp, "--main", "savePaint", "--particles", str(N), "--seed", str(seed), "--truth", "fl=false", "--watch", "fl"])
    tag = f"savePaint --particles {N} --seed {seed} --truth fl=false"
    ok(p.returncode == 0 and end(evs).get("status") == "final", f"{tag}: exit {p.returncode}, status {end(evs).get('status')}")
    b0 = [e["bel"]["fl"] for e in evs if "bel" in e][:1]
    tol0 = 3 * math.sqrt(0.3 * 0.7 / N)
    ok(b0 and abs(b0[0] - 0.3) <= tol0, f"{tag}: first Bel(fl) = {b0} within {tol0:.4f} of 0.3")
    r = [e for e in evs if e.get("action") == "reply(inspect,ok)"][:1]
    tol = 3 * math.sqrt(p_ok * (1 - p_ok) / N)
    ok(r and abs(r[0]["bel"]["fl"] - p_ok) <= tol,
       f"{tag}: Bel(fl) after the first ok = {r[0]['bel']['fl'] if r else None}, 3/73 = {p_ok:.6f} +- {tol:.4f}")
p, evs = run([sp, "--main", "savePaint", "--seed", "1", "--truth", "fl=false", "--watch", "fl"])
r = [e for e in evs if e.get("action") == "reply(inspect,ok)"][:1]
ok(r and abs(r[0]["bel"]["fl"] - p_ok) <= 1e-9, "exact belief (no --particles): Bel(fl) after the first ok = 3/73")

# 2. savePaint, fl = true, N = 2.
kinds = set()
for seed in range(1, 9):
    p, evs = run([sp, "--main", "savePaint", "--particles", "2", "--seed", str(seed), "--truth", "fl=true", "--watch", "fl"])
    e = end(evs)
    tag = f"savePaint --particles 2 --seed {seed} --truth fl=true"
    if e.get("status") == "final":
        kinds.add("final")
        ok(p.returncode == 0, f"{tag}: final, exit {p.returncode}")
    elif e.get("status") == "error":
        kinds.add("error")
        ok(p.returncode == 1 and "probability 0" in e.get("message", "") and "probability 0" in p.stderr,
           f"{tag}: error with 'probability 0' in the end event and on stderr, exit {p.returncode}: {e.get('message')}")
    else:
        ok(False, f"{tag}: no final/error end event (exit {p.returncode}): {p.stdout[-300:]} {p.stderr}")
ok(kinds == {"final", "error"}, f"savePaint --particles 2: seeds 1..8 give both final and 'probability 0' runs ({sorted(kinds)})")

# 3. Degeneracy warning.
inset = " v ".join(f"pos = p{i}" for i in range(1, 11))
p, evs = run([f"{tmp}/look.pg", "--particles", "100", "--seed", "1", "--truth", "pos=p3", "--watch", inset])
e = end(evs)
ok(p.returncode == 0 and e.get("status") == "final", f"look --particles 100: final, exit {p.returncode}")
ok("particle" in p.stderr and "reply(look,yes)" in p.stderr and "warning" in p.stderr,
   f"look --particles 100: stderr warns that reply(look,yes) is predicted by few particles: {p.stderr.strip()!r}")
r = [x for x in evs if x.get("action") == "reply(look,yes)"][:1]
ok(r and abs(r[0]["bel"][inset] - 1) <= 1e-9, "look --particles 100: Bel(pos in p1..p10) = 1 after yes")
b0 = [x["bel"][inset] for x in evs if "bel" in x][:1]
ok(b0 and abs(b0[0] - 0.05) <= 1e-9, f"look --particles 100: before the reply Bel(pos in p1..p10) = 5/100 ({b0})")
p, evs = run([f"{tmp}/look.pg", "--seed", "1", "--truth", "pos=p3", "--watch", inset])
ok(p.returncode == 0 and "particle" not in p.stderr, "look without --particles: no particle warning")
b0 = [x["bel"][inset] for x in evs if "bel" in x][:1]
ok(b0 and abs(b0[0] - 0.05) <= 1e-9, "look without --particles: Bel(pos in p1..p10) = 10/200 = 0.05")

# 4. N = 1: one of the two truths is predicted by no particle.
res = {}
for t in ("left", "right"):
    p, evs = run([f"{tmp}/two.pg", "--particles", "1", "--seed", "1", "--truth", f"tiger={t}"])
    e = end(evs)
    res[t] = (e.get("status"), p.returncode, "probability 0" in e.get("message", ""))
ok(sorted(res.values()) == [("error", 1, True), ("final", 0, False)],
   f"two states, --particles 1: one truth final (exit 0), the other error 'probability 0' (exit 1): {res}")

# 5. Usage errors.
p = subprocess.run([pg, "run", sp, "--main", "savePaint", "--particles", "0"], capture_output=True, text=True, timeout=30)
ok(p.returncode == 2 and "--particles" in p.stderr, f"--particles 0: exit {p.returncode}, {p.stderr.strip()!r}")
p = subprocess.run([pg, "run", sp, "--main", "savePaint", "--particles", "10", "--exact"], capture_output=True, text=True, timeout=30)
ok(p.returncode == 2 and "--exact" in p.stderr, f"--particles with --exact: exit {p.returncode}, {p.stderr.strip()!r}")

finish()
PY

#!/usr/bin/env bash
# pgolog-plot (scripts/pgolog-plot) draws every kind of pgolog JSON:
#   * a run (pgolog run --format json --watch ...): beliefs over time;
#   * a projection (one object), several plans (an array of objects, as
#     several --main give), a sweep (an array with "sweep" members) and the
#     bars of a dist query;
#   * a policy tree (pgolog policy --format json).
# Runs and projections come from real pgolog output; where pgolog does not
# produce the JSON yet (dist, sweep, policy), small fixtures in
# tests/data/plot/ follow CLI.md's shapes, with numbers by hand:
#   dist_navigation.json: dist(moves) of programs/navigation.pg (two legs of
#     at most three moves, each arriving with 0.8): P(2) = 0.8^2 = 0.64,
#     P(3) = 2 * 0.8 * 0.16 + 0.2^3 = 0.264, P(4) = 0.8 * 0.04 + 0.16^2 +
#     0.032 * 0.8 = 0.0832, P(5) = 0.16 * 0.04 + 0.032 * 0.16 = 0.01152,
#     P(6) = 0.032 * 0.04 = 0.00128 (sum 1, mean 2.47008 as in
#     tests/golden/programs/navigation.pg);
#   sweep_deadline.json: programs/delivery_deadline.pg with the door
#     probability p swept over 0.1, 0.3, 0.5: P(by 20) = (1-p)^3 = 0.729,
#     0.343, 0.125 and E[time] = 15 + 30p = 18, 24, 30;
#   policy_tiger.json: the tiger's first choice points; opening a door at
#     belief 0.5 is worth 0.5 * 10 - 0.5 * 100 = -45, at 0.85 the tiger's
#     door -83.5 and the other -6.5 (the listen values are placeholders: the
#     test checks the drawing, not the policy).
# Each picture is checked: a PNG by its signature, its IHDR size and its
# byte size; an SVG by parsing it with xml.etree and finding the series
# labels (formulas, plans, swept values, query names, dist values) in its
# text. Bad input exits 1 with "pgolog-plot: error:" and no traceback; bad
# usage exits 2.
#
#   bash tests/scripts/plot.sh build/pgolog
set -u
PGOLOG=${1:?usage: plot.sh PATH/TO/pgolog}
export NO_COLOR=1 PGOLOG_HISTORY=
exec python3 - "$PGOLOG" <<'PY'
import json, os, struct, subprocess, sys, tempfile
import xml.etree.ElementTree as ET
sys.path.insert(0, "tests/scripts")
from checks import ok, finish

pg = sys.argv[1]
plot = "scripts/pgolog-plot"
tmp = tempfile.mkdtemp(prefix="pgolog_plot_")

def pgolog(*args):
    p = subprocess.run([pg, *args], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    return p.stdout

def write(name, text):
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write(text)
    return path

def draw(inp, out, *extra, stdin=None):
    return subprocess.run([plot, inp, "-o", os.path.join(tmp, out), *extra], input=stdin,
                          capture_output=True, text=True, timeout=120)

def png_ok(name, what):
    path = os.path.join(tmp, name)
    data = open(path, "rb").read() if os.path.exists(path) else b""
    good = data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    w, h = struct.unpack(">II", data[16:24]) if good else (0, 0)
    ok(good and len(data) > 5000 and 300 <= w <= 4000 and 200 <= h <= 4000,
       f"{what}: a PNG ({len(data)} bytes, {w}x{h})")

def svg_texts(name):
    root = ET.parse(os.path.join(tmp, name)).getroot()
    return ["".join(e.itertext()) for e in root.iter() if e.tag.endswith("text")]

def svg_ok(name, what, labels):
    try:
        texts = svg_texts(name)
    except (ET.ParseError, OSError) as e:
        ok(False, f"{what}: the SVG parses", e)
        return
    ok(True, f"{what}: the SVG parses")
    for l in labels:
        ok(any(l in t for t in texts), f"{what}: the SVG has the label {l!r}", texts[:40])

# --- a run: beliefs over time (savePaint, the paper's belief-based plan)
run = pgolog("run", "programs/shipreject.pg", "--main", "savePaint", "--seed", "1",
             "--watch", "fl", "--watch", "pa", "--format", "json")
runf = write("run.jsonl", run)
p = draw(runf, "run.png")
ok(p.returncode == 0 and p.stderr == "", "run: drawn as PNG", p.stderr)
png_ok("run.png", "run")
p = draw(runf, "run.svg")
ok(p.returncode == 0, "run: drawn as SVG", p.stderr)
svg_ok("run.svg", "run", ["bel(fl)", "bel(pa)", "world reply", "controller action", "end: final"])
# one formula only, from standard input
p = draw("-", "run_pa.svg", "--watch", "pa", stdin=run)
ok(p.returncode == 0, "run from stdin with --watch pa", p.stderr)
texts = svg_texts("run_pa.svg")
ok(any("bel(pa)" in t for t in texts) and not any("bel(fl)" in t for t in texts),
   "run --watch pa draws only bel(pa)")
# two runs in one file: one series each
run2 = pgolog("run", "programs/tiger.pg", "--seed", "7", "--watch", "tiger = left", "--format", "json")
run3 = pgolog("run", "programs/tiger.pg", "--seed", "8", "--watch", "tiger = left", "--format", "json")
p = draw(write("runs.jsonl", run2 + run3), "runs.svg")
ok(p.returncode == 0, "two runs: drawn", p.stderr)
svg_ok("runs.svg", "two runs", ["bel(tiger = left) run 1 (seed 7)", "bel(tiger = left) run 2 (seed 8)"])

# --- a projection: one object
proj = pgolog("project", "programs/shipreject.pg", "--format", "json", "--samples", "300", "--seed", "2")
projf = write("proj.json", proj)
p = draw(projf, "proj.png")
ok(p.returncode == 0 and p.stderr == "", "projection: drawn as PNG", p.stderr)
png_ok("proj.png", "projection")
p = draw(projf, "proj.svg")
svg_ok("proj.svg", "projection", ["falselyShipped", "processed", "duration", "probabilities", "expected values"])
p = draw(projf, "proj_q.svg", "--query", "duration")
texts = svg_texts("proj_q.svg")
ok(any("duration" in t for t in texts) and not any("falselyShipped" in t for t in texts),
   "projection --query duration draws only that query")

# --- several plans: an array of single-plan objects (as several --main print)
plans = [json.loads(pgolog("project", "programs/shipreject.pg", "--main", m, "--format", "json"))
         for m in ("main", "progEx", "savePaint")]
ok(abs(plans[0]["queries"][0]["value"] - 0.03) < 1e-12, "main falsely ships with 0.03 (the paper)")
ok(abs(plans[2]["queries"][0]["value"] - 0.0003) < 1e-12, "savePaint falsely ships with 0.3 * 0.1^3 = 0.0003")
plansf = write("plans.json", json.dumps(plans))
p = draw(plansf, "plans.svg")
ok(p.returncode == 0, "several plans: drawn", p.stderr)
svg_ok("plans.svg", "several plans", ["main", "progEx", "savePaint", "falselyShipped", "painted"])

# --- a dist query (fixture in CLI.md's shape)
d = json.load(open("tests/data/plot/dist_navigation.json"))
vals = d["queries"][0]["values"]
ok(abs(sum(v["p"] for v in vals) - 1) < 1e-12, "the dist fixture sums to 1")
ok(abs(sum(v["value"] * v["p"] for v in vals) - 2.47008) < 1e-12, "the dist fixture's mean is 2.47008 (navigation.pg)")
p = draw("tests/data/plot/dist_navigation.json", "dist.svg")
ok(p.returncode == 0, "dist: drawn", p.stderr)
svg_ok("dist.svg", "dist", ["distribution of dist(moves) (moves)", "atOffice", "2", "3", "4", "5", "6"])
p = draw("tests/data/plot/dist_navigation.json", "dist.png")
png_ok("dist.png", "dist")

# --- a sweep (fixture): one series per swept value
sw = json.load(open("tests/data/plot/sweep_deadline.json"))
ok([round(x["queries"][0]["value"], 12) for x in sw] == [round((1 - q) ** 3, 12) for q in (0.1, 0.3, 0.5)],
   "the sweep fixture's P(by 20) is (1-p)^3")
p = draw("tests/data/plot/sweep_deadline.json", "sweep.svg")
ok(p.returncode == 0, "sweep: drawn", p.stderr)
svg_ok("sweep.svg", "sweep", ["pClosed=0.1", "pClosed=0.3", "pClosed=0.5", "byTwenty", "completion"])

# --- a policy (fixture in the shape of pgolog policy --format json)
p = draw("tests/data/plot/policy_tiger.json", "policy.svg")
ok(p.returncode == 0, "policy: drawn", p.stderr)
svg_ok("policy.svg", "policy", ["policy of 'tigerPlan'", "listen", "openDoor(left): -45", "bel(tiger = left)=0.85",
                                "p=0.5"])
p = draw("tests/data/plot/policy_tiger.json", "policy.png")
png_ok("policy.png", "policy")

# --- errors: exit 1 with a message and no traceback; usage: exit 2
def bad(text, what, expect, *extra, code=1):
    f = write("bad.json", text)
    p = draw(f, "bad.png", *extra)
    ok(p.returncode == code and "Traceback" not in p.stderr and expect in p.stderr,
       f"error: {what}", p.stderr)

bad("", "empty input", "pgolog-plot: error: ")
bad("{\"program\": \"main\"", "not JSON", "bad.json:1: not JSON")
bad("[1, 2]", "an array of something else", "not of pgolog project objects")
bad("{\"hello\": 1}", "an object of another kind", "not the JSON of pgolog project, run or policy")
bad(pgolog("run", "programs/tiger.pg", "--seed", "1", "--format", "json"), "a run without --watch",
    "the run has no watched beliefs")
bad(run, "--watch of a formula the run has not", "the run has no watched belief 'uc'", "--watch", "uc")
bad(proj, "--query of a query the projection has not", "no query 'nosuch'", "--query", "nosuch")
bad('{"program": "p", "final": 1, "queries": [{"name": "d", "kind": "distribution", "values": [{"p": 1}]}]}',
    "a dist value without a value", "needs \"value\" and \"p\"")
bad('{"program": "p", "final": 1, "queries": [{"name": "q", "kind": "probability", "value": "high"}]}',
    "a query value that is not a number", "should be a number")
bad('{"program": "p", "value": 1, "roots": [{"node": 9}], "nodes": [{"id": 1}]}', "a policy root that is no node",
    "is not one of its nodes")
p = subprocess.run([plot, os.path.join(tmp, "missing.json"), "-o", os.path.join(tmp, "x.png")],
                   capture_output=True, text=True)
ok(p.returncode == 1 and "cannot read" in p.stderr and "Traceback" not in p.stderr, "error: a missing file", p.stderr)
p = subprocess.run([plot, projf, "-o", os.path.join(tmp, "x.pdf")], capture_output=True, text=True)
ok(p.returncode == 2 and "-o must end in .png or .svg" in p.stderr, "usage: -o of another format", p.stderr)
p = subprocess.run([plot, projf], capture_output=True, text=True)
ok(p.returncode == 2, "usage: no -o", p.stderr)
p = subprocess.run([plot, "--help"], capture_output=True, text=True)
ok(p.returncode == 0 and "--output" in p.stdout and "--watch" in p.stdout and "--query" in p.stdout, "--help")
finish()
PY

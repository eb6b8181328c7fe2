#!/usr/bin/env bash
# Exact projection explores initial situations that can never meet one class
# at a time and frees each (docs/architecture.md, "Exploration order"), and
# --exact keeps fair-coin weights as cheap dyadic fractions.
# - widgets N = 10 (bench/widgets20.pg's model: fl(W) never changes, so its
#   2^10 initial situations are 2^10 classes): P(all flaws detected) =
#   0.97^10 and E[detected] = 10 * 0.3 * 0.9 = 2.7 by hand (exactly, with
#   Python fractions, under --exact). Memory: explored jointly this peaked at
#   137,781 live configurations and 66 MiB; one class (at most 2^10 runs of
#   the all-flawed situation) peaks below 8 * 2^10 configurations, and the
#   whole run below 32 MiB. --threads 2 and --no-merge give the same values.
# - coin heads N = 200 (bench/coin_heads.pg): P(heads = 100) = C(200,100)/2^200
#   exactly (Python math.comb), E[heads] = 100.
#
#   bash tests/scripts/exact_memory_classes.sh build/pgolog
set -u
PGOLOG=${1:?usage: exact_memory_classes.sh PATH/TO/pgolog}
export NO_COLOR=1
exec python3 - "$PGOLOG" <<'PY'
import json, math, os, subprocess, sys, tempfile
from fractions import Fraction
sys.path.insert(0, "tests/scripts")
from checks import ok, finish, widgets_program

pg = sys.argv[1]
d = tempfile.mkdtemp()

def project(path, args):
    p = subprocess.run([pg, "project", path, "--stats", "--format", "json"] + args, capture_output=True, text=True,
                       timeout=200)
    if p.returncode != 0:
        return None, p.stderr
    return json.loads(p.stdout.splitlines()[0]), ""

def query(doc, name):
    return next(q for q in doc["queries"] if q["name"] == name)

n = 10
w10 = widgets_program(n)

all_detected = Fraction(97, 100) ** n
detected = Fraction(27, 10)
doc, err = project(w10, [])
if ok(doc is not None, "widgets N=10 runs", err):
    v = query(doc, "allDetected")["value"]
    ok(abs(v - float(all_detected)) <= 1e-9, f"widgets: allDetected {v} = 0.97^10")
    ok(abs(query(doc, "detectedCount")["value"] - 2.7) <= 1e-9, "widgets: E[detected] = 2.7")
    st = doc["stats"]
    ok(st["peak_configurations"] < 8 * 2 ** n, f"widgets: peak {st['peak_configurations']} live configurations < 8 * 2^10")
    ok(st["peak_memory_kb"] < 32 * 1024, f"widgets: peak memory {st['peak_memory_kb']} KiB < 32 MiB")
    ok(st["merges"] == 0, "widgets: no merges (no two configurations ever meet)")
for extra in (["--threads", "2"], ["--no-merge"]):
    doc2, err = project(w10, extra)
    if ok(doc2 is not None, f"widgets N=10 {' '.join(extra)} runs", err):
        ok(abs(query(doc2, "allDetected")["value"] - float(all_detected)) <= 1e-9, f"widgets {' '.join(extra)}: 0.97^10")
docx, err = project(w10, ["--exact"])
if ok(docx is not None, "widgets N=10 --exact runs", err):
    ok(Fraction(query(docx, "allDetected")["exact"]) == all_detected, "widgets --exact: allDetected = 97^10/100^10")
    ok(Fraction(query(docx, "detectedCount")["exact"]) == detected, "widgets --exact: E[detected] = 27/10")
    ok(docx["final_exact"] == "1", "widgets --exact: final mass 1")

m = 200
src = open("bench/coin_heads.pg").read().replace("start < 1000", f"start < {m}").replace("heads = 500", f"heads = {m // 2}")
heads = os.path.join(d, "heads200.pg")
open(heads, "w").write(src)
hx, err = project(heads, ["--exact"])
if ok(hx is not None, "coin heads N=200 --exact runs", err):
    ok(Fraction(query(hx, "half")["exact"]) == Fraction(math.comb(m, m // 2), 2 ** m),
       "coin heads --exact: P(heads = 100) = C(200,100)/2^200")
    ok(query(hx, "meanHeads")["exact"] == "100", "coin heads --exact: E[heads] = 100")
hd, err = project(heads, [])
if ok(hd is not None, "coin heads N=200 runs", err):
    ok(abs(query(hd, "half")["value"] - math.comb(m, m // 2) / 2 ** m) <= 1e-9, "coin heads: P(heads = 100) in double")
finish()
PY

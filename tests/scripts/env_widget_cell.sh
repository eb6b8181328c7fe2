#!/usr/bin/env bash
# programs/widget_cell.py, the example external environment, driving the
# paper's savePaint (programs/shipreject.pg) through `pgolog run --env`:
# with cell seeds 1..8 and with a widget forced flawed / good, every run must
# end with status final (exit 0); the controller's decision must fit what the
# cell says: it rejects iff some inspection said notok, which only a flawed
# widget does (so a good widget is always shipped, and the cell reports no
# error unless a flawed widget passed three inspections, P = 0.001); at most
# three inspections; the cell's stderr log passes through; the cell is gone
# after the run.
#
#   bash tests/scripts/env_widget_cell.sh build/pgolog
set -u
PGOLOG=${1:?usage: env_widget_cell.sh PATH/TO/pgolog}
export NO_COLOR=1
exec python3 - "$PGOLOG" <<'PY'
import json, subprocess, sys
sys.path.insert(0, "tests/scripts")
from checks import ok, finish

pg = sys.argv[1]

cases = [(f"--seed {s}", None) for s in range(1, 9)] + [("--seed 1 --flawed", True), ("--seed 1 --good", False)]
flaws = set()
for cell_args, forced in cases:
    cmd = [pg, "run", "programs/shipreject.pg", "--main", "savePaint", "--format", "json",
           "--watch", "fl", "--env", f"python3 programs/widget_cell.py {cell_args}"]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
    except subprocess.TimeoutExpired:
        ok(False, f"cell {cell_args}: run finishes within 30 s")
        continue
    L = [json.loads(l) for l in p.stdout.splitlines() if l.strip()]
    acts = [e.get("action") for e in L]
    end = L[-1] if L else {}
    ok(p.returncode == 0 and end.get("event") == "end" and end.get("status") == "final",
       f"cell {cell_args}: run ends final", p.stdout + p.stderr)
    flawed = "the widget is flawed" in p.stderr
    good = "the widget is good" in p.stderr
    ok(flawed != good and "widget_cell: " in p.stderr and "widget_cell" not in p.stdout,
       f"cell {cell_args}: its log reaches stderr", p.stderr)
    if forced is not None:
        ok(flawed == forced, f"cell {cell_args}: widget {'flawed' if forced else 'good'} as asked")
    flaws.add(flawed)
    n = acts.count("send(fork,inspect)")
    notok = "reply(inspect,notok)" in acts
    ok(1 <= n <= 3 and (notok or n == 3), f"cell {cell_args}: {n} inspection(s)", acts)
    ok(("send(fork,reject)" in acts) == notok and ("send(fork,ship)" in acts) != notok,
       f"cell {cell_args}: rejects iff some inspection said notok", acts)
    ok(not notok or flawed, f"cell {cell_args}: notok only from a flawed widget")
    final_line = [l for l in p.stderr.splitlines() if "final widget" in l]
    ok(final_line and ("error=False" in final_line[0]) == (not (flawed and not notok)),
       f"cell {cell_args}: the cell reports an error iff a flawed widget was shipped", final_line)
    ok(all(l.get("source") == "world" for l in L if str(l.get("action", "")).startswith("reply(")),
       f"cell {cell_args}: every reply comes from the world")
ok(flaws == {True, False}, "both a flawed and a good widget occurred")
left = subprocess.run(["pgrep", "-f", "programs/widget_cell.py"], capture_output=True, text=True).stdout.split()
ok(not left, "no widget_cell process left", left)
finish()
PY

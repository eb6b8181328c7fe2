#!/usr/bin/env python3
"""solve on the tiger (programs/tiger_solve.pg) with a growing horizon: the
time, decision nodes and memo hits of `project --stats`, with the memo of
solve on and off (PGOLOG_SOLVE_NO_MEMO=1), in exact and double arithmetic.
A mode stops growing once one run takes longer than --budget seconds (or
hits the decision-node bound), so the whole script stays near a minute.

  python3 bench/solve_tiger.py [--pgolog build/pgolog] [--budget 8]
"""
import argparse
import json
import os
import subprocess
import tempfile
import time


def run(pg, path, h, exact, memo, budget):
    args = [pg, "project", path, "--main", f"h{h}", "--stats", "--format", "json"] + (["--exact"] if exact else [])
    env = dict(os.environ)
    if not memo:
        env["PGOLOG_SOLVE_NO_MEMO"] = "1"
    t0 = time.time()
    try:
        p = subprocess.run(args, capture_output=True, text=True, env=env, timeout=budget * 3)
    except subprocess.TimeoutExpired:
        return None, time.time() - t0, "timeout"
    secs = time.time() - t0
    if p.returncode != 0:
        return None, secs, p.stderr.strip().splitlines()[0][:70]
    return json.loads(p.stdout), secs, ""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pgolog", default="build/pgolog")
    ap.add_argument("--budget", type=float, default=8.0)
    a = ap.parse_args()
    horizons = [1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 15, 20, 25, 30, 40, 50]
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "tiger_h.pg")
        with open(path, "w") as f:
            f.write("include('%s').\n" % os.path.abspath("programs/tiger_solve.pg"))
            for h in horizons:
                f.write(f"proc(h{h}, tigerPlan({h})).\n")
        print("| arithmetic | memo | H | seconds | decision nodes | memo hits | policy value | note |")
        print("|---|---|---|---|---|---|---|---|")
        for exact in (True, False):
            for memo in (True, False):
                for h in horizons:
                    d, secs, note = run(a.pgolog, path, h, exact, memo, a.budget)
                    mode = ("exact" if exact else "double", "on" if memo else "off")
                    if d is None:
                        print(f"| {mode[0]} | {mode[1]} | {h} | {secs:.2f} | - | - | - | {note} |")
                        break
                    st = d["stats"]
                    value = d.get("policy_value_exact") or d["policy_value"]
                    if exact and len(str(value)) > 24:
                        value = f"{d['policy_value']:.6g} (exact)"
                    print(f"| {mode[0]} | {mode[1]} | {h} | {st['seconds']:.3f} | {st['decision_nodes']} | "
                          f"{st['memo_hits']} | {value} | |")
                    if secs > a.budget:
                        print(f"| {mode[0]} | {mode[1]} | > {h} | | | | | stopped: over the {a.budget:g} s budget |")
                        break


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""pgolog benchmark suite: prints one table with, per benchmark, the size, the
exact time, configurations (transitions) per second, the naive (--no-merge)
time where feasible and the ratio, sampling time and error, threads 1 vs 2;
then the table of issue 10's targets: pgolog against the plain-CPython
baseline (bench/baseline.py) on the same workloads, measured in this run.

  python3 bench/run.py [--pgolog build/pgolog] [--quick] [--only targets|suite]

Everything runs in this one invocation on this machine, so the ratios compare
like with like. Expected values in the 'error' column are the hand-computed
ones stated in each bench/*.pg file."""
import argparse
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import statistics
import time
from fractions import Fraction

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import baseline  # noqa: E402  (the hand values and their comparison)

# The baseline runs on Debian's plain CPython (python3 from /usr/bin), not
# whatever python3 is first on the PATH.
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable


def run(exe, args, timeout=600):
    t0 = time.perf_counter()
    p = subprocess.run([exe] + args, capture_output=True, text=True, timeout=timeout, cwd=ROOT)
    dt = time.perf_counter() - t0
    if p.returncode != 0:
        return None, dt, p.stderr.strip().splitlines()[0] if p.stderr.strip() else f"exit {p.returncode}"
    return p.stdout, dt, None


def project(exe, path, extra, timeout=600):
    out, dt, err = run(exe, ["project", path, "--format", "json", "--stats"] + extra, timeout)
    if err:
        return None, dt, err
    return json.loads(out.splitlines()[0]), dt, None


def best_of(k, f, spread=None):
    """The run with the least --stats seconds of k; `spread` (a list) receives
    (best, worst) seconds, to show the noise of this shared machine."""
    best, worst = None, 0.0
    for _ in range(k):
        doc, dt, e = f()
        if e:
            return doc, dt, e
        worst = max(worst, doc["stats"]["seconds"])
        if best is None or doc["stats"]["seconds"] < best[0]["stats"]["seconds"]:
            best = (doc, dt, e)
    if spread is not None:
        spread[:] = [best[0]["stats"]["seconds"], worst]
    return best


def noise(spread):
    return f"best of 3, worst +{100 * (spread[1] / max(spread[0], 1e-9) - 1):.0f}%"


def query(doc, name):
    for q in doc["queries"]:
        if q["name"] == name:
            return q
    raise KeyError(name)


def coin_file(tmp, n):
    src = open(os.path.join(HERE, "coin.pg")).read().replace("start < 1000", f"start < {n}")
    path = os.path.join(tmp, f"coin_{n}.pg")
    open(path, "w").write(src)
    return path


def heads_file(tmp, n):
    src = open(os.path.join(HERE, "coin_heads.pg")).read()
    src = src.replace("start < 1000", f"start < {n}").replace("heads = 500", f"heads = {n // 2}")
    path = os.path.join(tmp, f"heads_{n}.pg")
    open(path, "w").write(src)
    return path


def widgets_file(tmp, n):
    ws = ", ".join(f"w{i}" for i in range(1, n + 1))
    src = open(os.path.join(HERE, "widgets20.pg")).read()
    lines = [l for l in src.splitlines() if not l.startswith("initially(") and not l.startswith("domain(widget")]
    lines.insert(0, f"domain(widget, [{ws}]).")
    lines += [f"initially(fl(w{i}), [0.3 : true, 0.7 : false])." for i in range(1, n + 1)]
    path = os.path.join(tmp, f"widgets_{n}.pg")
    open(path, "w").write("\n".join(lines) + "\n")
    return path


def fmt(x, unit=""):
    if x is None:
        return "-"
    if isinstance(x, str):
        return x
    if x >= 100:
        return f"{x:,.0f}{unit}"
    if x >= 1:
        return f"{x:.2f}{unit}"
    return f"{x:.4f}{unit}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pgolog", default=os.path.join(ROOT, "build", "pgolog"))
    ap.add_argument("--quick", action="store_true", help="smaller sizes (for a smoke test)")
    ap.add_argument("--only", choices=["targets", "suite"],
                    help="only issue 10's targets against the baseline, or only the suite's table")
    a = ap.parse_args()
    exe = a.pgolog
    tmp = tempfile.mkdtemp(prefix="pgolog-bench-")
    print(f"pgolog benchmarks on {platform.node()} ({os.cpu_count()} cores, {platform.machine()}), "
          f"{time.strftime('%Y-%m-%d %H:%M')}, load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    if a.only != "targets":
        suite(exe, a.quick, tmp)
    if a.only != "suite":
        targets(exe, a.quick, tmp)


def print_table(head, rows):
    widths = [max(len(str(r[i])) for r in rows + [head]) for i in range(len(head))]
    print("| " + " | ".join(h.ljust(w) for h, w in zip(head, widths)) + " |")
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        print("| " + " | ".join(str(c).ljust(w) for c, w in zip(r, widths)) + " |")
    sys.stdout.flush()


def suite(exe, quick, tmp):
    """The suite's table (sessions 2 and 3)."""
    rows = []

    def row(name, size, exact_s=None, cps=None, naive_s=None, ratio=None, samp_s=None, err=None, t1=None, t2=None, note=""):
        rows.append([name, size, fmt(exact_s, "s"), fmt(cps), fmt(naive_s, "s"), fmt(ratio, "x") if ratio else "-",
                     fmt(samp_s, "s"), err or "-", fmt(t1, "s"), fmt(t2, "s"), note])
        print("  " + " | ".join(str(c) for c in rows[-1]), file=sys.stderr)

    # 1. coin loop: linear with merging, 2^N runs without. Best of three runs
    # (this machine is a VM whose speed varies by up to 1.5x from minute to
    # minute).
    sizes = [1000, 10000] if quick else [1000, 10000, 100000, 1000000]
    for n in sizes:
        sp = []
        doc, dt, e = best_of(3, lambda: project(exe, coin_file(tmp, n), []), sp)
        if e:
            row("coin loop", f"N={n}", note=e)
            continue
        st = doc["stats"]
        row("coin loop", f"N={n}", st["seconds"], st["transitions"] / max(st["seconds"], 1e-9),
            note=f"{st['configurations']} configs, {st['peak_memory_kb'] // 1024} MiB, {noise(sp)}")
    for n in ([12, 16] if quick else [16, 20]):
        path = coin_file(tmp, n)
        doc, dt, e = project(exe, path, [])
        nd, ndt, ne = project(exe, path, ["--no-merge"])
        if e or ne:
            row("coin loop vs naive", f"N={n}", note=e or ne)
            continue
        s, ns = doc["stats"]["seconds"], nd["stats"]["seconds"]
        row("coin loop vs naive", f"N={n}", s, doc["stats"]["transitions"] / max(s, 1e-9), ns, ns / max(s, 1e-9),
            note=f"{2 ** n} runs naive")

    # 1b. the coin loop counting heads: merging is everything (t+1
    # configurations at time t); double vs --exact, whose weights are
    # C(t,k)/2^t. The exact value must be C(N,N/2)/2^N.
    for n in ([100, 300] if quick else [100, 1000]):
        path = heads_file(tmp, n)
        sp, spx = [], []
        doc, dt, e = best_of(3, lambda: project(exe, path, []), sp)
        xd, xdt, xe = best_of(3, lambda: project(exe, path, ["--exact"]), spx)
        if e or xe:
            row("coin heads", f"N={n}", note=e or xe)
            continue
        truth = Fraction(math.comb(n, n // 2), 2 ** n)
        got = Fraction(query(xd, "half")["exact"])
        s, xs = doc["stats"]["seconds"], xd["stats"]["seconds"]
        row("coin heads", f"N={n}", s, doc["stats"]["transitions"] / max(s, 1e-9),
            err=f"P(heads=N/2) {query(doc, 'half')['value']:.6f}",
            note=f"{doc['stats']['peak_memory_kb'] // 1024} MiB, {noise(sp)}")
        row("coin heads --exact", f"N={n}", xs, xd["stats"]["transitions"] / max(xs, 1e-9), ratio=xs / max(s, 1e-9),
            err="= C(N,N/2)/2^N" if got == truth else "WRONG exact value",
            note=f"ratio = exact/double; {xd['stats']['peak_memory_kb'] // 1024} MiB, {noise(spx)}")

    # 2. the paper's savePaint, closed loop.
    sr = os.path.join(ROOT, "programs", "shipreject.pg")
    doc, dt, e = project(exe, sr, ["--main", "savePaint"])
    nd, ndt, ne = project(exe, sr, ["--main", "savePaint", "--no-merge"])
    few = "2000" if quick else "20000"  # samples of the closed loops
    sd, sdt, se = project(exe, sr, ["--main", "savePaint", "--samples", few, "--seed", "1"])
    sd2, sdt2, se2 = project(exe, sr, ["--main", "savePaint", "--samples", few, "--seed", "1", "--threads", "2"])
    if not (e or ne or se or se2):
        s = doc["stats"]["seconds"]
        est = query(sd, "inspectionsMade")["value"]
        row("savePaint closed loop", "3 inspections", s, doc["stats"]["transitions"] / max(s, 1e-9),
            nd["stats"]["seconds"], nd["stats"]["seconds"] / max(s, 1e-9), sd["stats"]["seconds"],
            f"E[insp] {est:.4f} vs 2.433", sd["stats"]["seconds"], sd2["stats"]["seconds"],
            f"sampling speed-up {sd['stats']['seconds'] / max(sd2['stats']['seconds'], 1e-9):.2f}x")
    else:
        row("savePaint closed loop", "", note=e or ne or se or se2)

    # 3. many objects: exact blows up as 3^N, sampling takes over. Memory per
    # live configuration: (peak resident set - that of a trivial projection)
    # / peak configurations.
    base, _, _ = project(exe, coin_file(tmp, 1), [])
    base_kb = base["stats"]["peak_memory_kb"] if base else 0
    for n in ([4, 6] if quick else [6, 8, 10, 11, 12]):
        sp = []
        doc, dt, e = best_of(3 if n >= 10 else 1, lambda: project(exe, widgets_file(tmp, n), []), sp)
        if e:
            row("widgets exact", f"N={n}", note=e)
            continue
        st = doc["stats"]
        s = st["seconds"]
        v = query(doc, "allDetected")["value"]
        per = (st["peak_memory_kb"] - base_kb) * 1024 / max(st["peak_configurations"], 1)
        row("widgets exact", f"N={n}", s, st["transitions"] / max(s, 1e-9),
            err=f"P(all) {v:.6f} = 0.97^{n} {0.97 ** n:.6f}",
            note=f"{st['configurations']} configs, peak {st['peak_configurations']} live, "
                 f"{st['peak_memory_kb'] // 1024} MiB, {per:.0f} B/live config"
                 + (f", {noise(sp)}" if n >= 10 else ""))
    # exact with threads: one initial situation per task, 1 vs 2 threads.
    n = 6 if quick else 9
    path = widgets_file(tmp, n)
    d1, _, e1 = project(exe, path, ["--threads", "1"])
    d2, _, e2 = project(exe, path, ["--threads", "2"])
    if not (e1 or e2):
        same = [q["value"] for q in d1["queries"]] == [q["value"] for q in d2["queries"]]
        row("widgets exact --threads", f"N={n}", d1["stats"]["seconds"],
            d1["stats"]["transitions"] / max(d1["stats"]["seconds"], 1e-9), t1=d1["stats"]["seconds"],
            t2=d2["stats"]["seconds"], err="identical" if same else "DIFFERENT",
            note=f"speed-up {d1['stats']['seconds'] / max(d2['stats']['seconds'], 1e-9):.2f}x")
    n = 8 if quick else 20
    path = widgets_file(tmp, n)
    doc, dt, e = project(exe, path, ["--max-configs", "2000000"], timeout=900)
    exact_note = e if e else f"exact {doc['stats']['seconds']:.1f}s"
    samples = "5000" if quick else "100000"
    s1, t1, e1 = project(exe, path, ["--samples", samples, "--seed", "7"])
    s2, t2, e2 = project(exe, path, ["--samples", samples, "--seed", "7", "--threads", "2"])
    if not (e1 or e2):
        q = query(s1, "allDetected")
        lo, hi = q["interval"]
        truth = 0.97 ** n
        inside = "inside" if lo <= truth <= hi else "OUTSIDE"
        row("widgets sampling", f"N={n}, {samples} samples", None, None, None, None, s1["stats"]["seconds"],
            f"{q['value']:.4f} [{lo:.4f},{hi:.4f}] {inside} 0.97^{n}={truth:.4f}", s1["stats"]["seconds"],
            s2["stats"]["seconds"],
            f"speed-up {s1['stats']['seconds'] / max(s2['stats']['seconds'], 1e-9):.2f}x, "
            f"{s1['stats']['peak_memory_kb'] // 1024} MiB; {exact_note[:60]}")

    # 4. tiger over 100 steps (closed loop, horizon 100).
    tg = os.path.join(ROOT, "programs", "tiger.pg")
    doc, dt, e = project(exe, tg, ["--horizon", "100"])
    sd, sdt, se = project(exe, tg, ["--samples", few, "--seed", "3"])
    sd2, sdt2, se2 = project(exe, tg, ["--samples", few, "--seed", "3", "--threads", "2"])
    if not (e or se or se2):
        s = doc["stats"]["seconds"]
        v = query(sd, "eaten")["value"]
        row("tiger closed loop", "horizon 100", s, doc["stats"]["transitions"] / max(s, 1e-9), None, None,
            sd["stats"]["seconds"], f"P(eaten) {v:.4f} vs {0.0225 / 0.745:.4f}", sd["stats"]["seconds"],
            sd2["stats"]["seconds"],
            f"sampling speed-up {sd['stats']['seconds'] / max(sd2['stats']['seconds'], 1e-9):.2f}x")
    else:
        row("tiger closed loop", "", note=e or se or se2)

    # 5. belief update over a long run: cost per action flat.
    base = open(os.path.join(HERE, "inspect_long.pg")).read()
    per = []
    for n in ([100, 1000] if quick else [1000, 10000]):
        path = os.path.join(HERE, f".inspect_{n}.pg")
        open(path, "w").write(base.replace("inspections < 1000", f"inspections < {n}"))
        out, dt, e = run(exe, ["run", path, "--main", "longInspect", "--seed", "1", "--truth", "fl=false",
                               "--format", "json"])
        os.remove(path)
        if e:
            row("belief update", f"{n} inspections", note=e)
            continue
        events = len(out.splitlines()) - 2
        per.append(dt / max(events, 1))
        row("belief update (run)", f"{n} inspections", dt, events / dt, note=f"{events} events, {1e6 * dt / events:.1f} us/event")
    if len(per) == 2:
        rows.append(["", "", "", "", "", "", "", f"per-event cost ratio (long/short) {per[1] / per[0]:.2f}", "", "", ""])

    # 6. the cost of exactness: the same run in double and --exact. After k
    # OKs Bel(neg(fl)) = 0.7/(0.7+0.3*0.1^k), so the exact weights grow by a
    # digit per inspection (1,000 digits at the end).
    n = 300 if quick else 1000
    path = os.path.join(HERE, f".inspect_exact_{n}.pg")
    open(path, "w").write(base.replace("inspections < 1000", f"inspections < {n}"))
    times = {}
    for mode, extra in (("double", []), ("exact", ["--exact"])):
        out, dt, e = run(exe, ["run", path, "--main", "longInspect", "--seed", "1", "--truth", "fl=false",
                               "--watch", "neg(fl)", "--format", "json"] + extra)
        if e:
            row(f"belief update (run, {mode})", f"{n} inspections", note=e)
            continue
        events = len(out.splitlines()) - 2
        times[mode] = dt
        row(f"belief update (run, {mode})", f"{n} inspections", dt, events / dt,
            note=f"{events} events, {1e6 * dt / events:.1f} us/event")
    os.remove(path)
    if len(times) == 2:
        rows.append(["", "", "", "", "", "", "", f"exact/double time {times['exact'] / times['double']:.1f}x", "", "",
                     ""])

    head = ["benchmark", "size", "exact", "transitions/s", "naive", "ratio", "sampling", "error / check", "1 thread",
            "2 threads", "notes"]
    print_table(head, rows)


# `--stats` bytes_per_configuration on main at 74b1e3d, before issue 10's
# work (bench/README.md, session 4, "Before"): the memory target is half.
BYTES_BEFORE = {"coin loop": 209, "coin heads": 138, "widgets exact": 208}


# No baseline run lasts longer than this (seconds): the machine is shared.
BASELINE_TIMEOUT = float(os.environ.get("PGOLOG_BENCH_BASELINE_TIMEOUT", "60"))


def run_baseline(args, timeout=120):
    """bench/baseline.py with `args`: its JSON document (None and the error
    on failure)."""
    try:
        out, dt, err = run(PYTHON, [os.path.join(HERE, "baseline.py")] + args, timeout)
    except subprocess.TimeoutExpired:
        return None, f"timeout {timeout}s"
    if err:
        return None, err
    return json.loads(out), None


def paired(k, fs, times=None):
    """Runs each of the functions fs (returning (seconds, document, error))
    k times (function i at most times[i] times), interleaved, so that the
    shared machine's slow minutes hit them alike; per function the run with
    the least seconds, and the worst."""
    best = [None] * len(fs)
    worst = [0.0] * len(fs)
    for rnd in range(k):
        for i, f in enumerate(fs):
            if (best[i] is not None and best[i][2]) or (times and rnd >= times[i]):
                continue
            r = f()
            if r[2]:
                best[i] = r
                continue
            worst[i] = max(worst[i], r[0])
            if best[i] is None or r[0] < best[i][0]:
                best[i] = r
    return best, worst


def targets(exe, quick, tmp):
    """Issue 10's targets: pgolog's --stats seconds against the baseline's
    (the projection alone in both), per workload, in this one run; every
    value checked against the hand value, pgolog's against the baseline's,
    and pgolog's configurations/transitions/merges against those of the
    node-by-node baseline (the same algorithm counts the same)."""
    rows = []
    head = ["workload", "size", "pgolog", "baseline (nodes)", "speed-up", "baseline (fused)", "speed-up", "target",
            "met", "values", "notes"]

    def row(*cells, note=None):
        cells = list(cells)
        if note is not None:
            cells += [None] * (len(head) - 1 - len(cells)) + [note]
        rows.append([c if c is not None else "-" for c in cells])
        print("  " + " | ".join(str(c) for c in rows[-1]), file=sys.stderr)

    def pg(path, extra, timeout=120):
        def f():
            doc, dt, e = project(exe, path, extra, timeout)
            return (doc["stats"]["seconds"] if doc else dt), doc, e
        return f

    def bl(name, n, extra, timeout=BASELINE_TIMEOUT):
        """A baseline run; stopped after `timeout` seconds (the machine is
        shared: no benchmark runs longer than a minute)."""
        def f():
            doc, e = run_baseline([name, str(n)] + extra, timeout)
            return (doc["stats"]["seconds"] if doc else float(timeout)), doc, e
        return f

    def timed_out(r):
        return r[2] is not None and r[2].startswith("timeout")

    def values(doc):
        return {q["name"]: q["value"] for q in doc["queries"]} if "queries" in doc and isinstance(
            doc["queries"], list) else doc["queries"]

    def same_values(a, b, rel=1e-9):
        va, vb = values(a), values(b)
        return all(math.isclose(va[q], vb[q], rel_tol=rel) for q in vb)

    def counts(pd, bd):
        keys = ("configurations", "transitions", "merges")
        if all(pd["stats"][k] == bd["stats"][k] for k in keys):
            return f"same counts as pgolog ({pd['stats']['configurations']:,} configs)"
        return "counts differ: pgolog " + "/".join(str(pd["stats"][k]) for k in keys) + \
            ", baseline " + "/".join(str(bd["stats"][k]) for k in keys)

    def check(name, n, pd, docs):
        """'ok' when pgolog and every baseline document give the hand values
        (and agree with each other), else what is wrong."""
        hand_doc = {"queries": {q: float(v) for q, v in baseline.hand_values(name, n).items()}}
        if not baseline.agrees({"queries": values(pd)}, name, n):
            return "pgolog WRONG"
        for d in docs:
            if d is not None and not (baseline.agrees(d, name, n) and same_values(pd, d) and same_values(d, hand_doc)):
                return "baseline WRONG"
        return "ok"

    def ratio(a, b):
        return f"{b / max(a, 1e-9):.2f}x"

    def met(ok):
        if quick:  # the targets are for the full sizes
            return "n/a (--quick)"
        return "yes" if ok else "NO"

    k = 1 if quick else 3
    mem = {}  # workload -> bytes_per_configuration

    # coin loop and coin heads: pgolog best of k, fused baseline best of k,
    # interleaved; the node-by-node baseline once (coin heads N = 2000 takes
    # it 30-55 s).
    for name, label, n, make in (("coin", "coin loop", 10000 if quick else 1000000, coin_file),
                                 ("heads", "coin heads", 200 if quick else 2000, heads_file)):
        path = make(tmp, n)
        (pr, fr, nr), worst = paired(k, [pg(path, []), bl(name, n, ["--fused"]), bl(name, n, [])], [k, k, 1])
        if any(r[2] for r in (pr, fr)) or (nr[2] and not timed_out(nr)):
            row(label, f"N={n}", note=next(r[2] for r in (pr, fr, nr) if r[2]))
            continue
        pd = pr[1]
        target = 10.0
        if "bytes_per_configuration" in pd["stats"]:
            mem[label] = pd["stats"]["bytes_per_configuration"]
        slow = timed_out(nr)  # then the node-by-node baseline took longer than nr[0]
        row(label, f"N={n}", fmt(pr[0], "s"),
            ("> " if slow else "") + fmt(nr[0], "s"), ("> " if slow else "") + ratio(pr[0], nr[0]), fmt(fr[0], "s"),
            ratio(pr[0], fr[0]), f">= {target:.0f}x", met(fr[0] / pr[0] >= target and nr[0] / pr[0] >= target),
            check(name, n, pd, [nr[1], fr[1]]),
            f"{'nodes baseline stopped at ' + nr[2] if slow else counts(pd, nr[1])}; "
            f"{pd['stats'].get('bytes_per_configuration', '-')} B/live config; "
            f"pgolog worst of {k} +{100 * (worst[0] / max(pr[0], 1e-9) - 1):.0f}%")

    # widgets exact: pgolog best of k; the baseline with merging and
    # without (trace enumeration), nodes and fused, once each; pgolog
    # --no-merge once.
    n = 6 if quick else 12
    path = widgets_file(tmp, n)
    (pr, nr, nn, fr, fn, pn), worst = paired(1, [pg(path, []), bl("widgets", n, []), bl("widgets", n, ["--no-merge"]),
                                                 bl("widgets", n, ["--fused"]),
                                                 bl("widgets", n, ["--fused", "--no-merge"]),
                                                 pg(path, ["--no-merge"])])
    if k > 1 and not pr[2]:
        (pr2,), _ = paired(k - 1, [pg(path, [])])
        if not pr2[2] and pr2[0] < pr[0]:
            pr = pr2
    err = next((r[2] for r in (pr, nr, nn, fr, fn, pn) if r[2]), None)
    if err:
        row("widgets exact", f"N={n}", note=err)
    else:
        pd = pr[1]
        if "bytes_per_configuration" in pd["stats"]:
            mem["widgets exact"] = pd["stats"]["bytes_per_configuration"]
        chk = check("widgets", n, pd, [nr[1], nn[1], fr[1], fn[1]])
        if chk == "ok" and not baseline.agrees({"queries": values(pn[1])}, "widgets", n):
            chk = "pgolog --no-merge WRONG"
        row("widgets exact", f"N={n}", fmt(pr[0], "s"), fmt(nr[0], "s"), ratio(pr[0], nr[0]), fmt(fr[0], "s"),
            ratio(pr[0], fr[0]), "< 1 s", met(pr[0] < 1.0), chk,
            f"{counts(pd, nr[1])}, {pd['stats']['merges']} merges; "
            f"{pd['stats'].get('bytes_per_configuration', '-')} B/live config")
        row("widgets vs trace enumeration", f"N={n}", fmt(pr[0], "s"), fmt(nn[0], "s"), ratio(pr[0], nn[0]),
            fmt(fn[0], "s"), ratio(pr[0], fn[0]), ">= 20x baseline --no-merge",
            met(nn[0] / pr[0] >= 20 and fn[0] / pr[0] >= 20), chk,
            f"baselines without merging; pgolog --no-merge {fmt(pn[0], 's')} = {ratio(pr[0], pn[0])}, "
            f"{counts(pn[1], nn[1])}")

    # memory: what the exact driver holds per live configuration.
    if mem:
        row("bytes per live configuration", "the rows above", None, None, None, None, None,
            "<= half of " + "/".join(str(BYTES_BEFORE[w]) for w in mem),
            met(all(2 * v <= BYTES_BEFORE[w] for w, v in mem.items())), "-",
            ", ".join(f"{k} {v}" for k, v in mem.items()) +
            " (`--stats` bytes_per_configuration, beyond interned states and programs); before: 74b1e3d")

    # start-up: wall time of `pgolog project` on a 5-line program, median.
    path = os.path.join(HERE, "startup.pg")
    times = []
    ok = True
    for _ in range(5 if quick else 20):
        out, dt, e = run(exe, ["project", path, "--format", "json"])
        if e:
            row("start-up", "5 lines", note=e)
            ok = False
            break
        times.append(dt)
        ok &= query(json.loads(out.splitlines()[0]), "half")["value"] == 0.375  # 3/8, exact in binary
    if times:
        med = statistics.median(times)
        row("start-up", "prelude + 5 lines", fmt(med, "s"), None, None, None, None, "< 5 ms", met(med < 0.005),
            "= 3/8" if ok else "WRONG", f"median of {len(times)} runs of `pgolog project` (wall, nothing subtracted), "
                                        f"min {min(times) * 1000:.1f} ms, max {max(times) * 1000:.1f} ms")

    # the baseline's own check against the hand values at small sizes
    chk = subprocess.run([PYTHON, os.path.join(HERE, "baseline.py"), "--check"], capture_output=True, text=True)
    lines = chk.stdout.splitlines()
    self_check = (f"{len(lines)} cases agree with the hand values" if chk.returncode == 0 else
                  f"FAILED: {sum(1 for x in lines if x.startswith('BAD'))} of {len(lines)} cases")
    print()
    print(f"issue 10 targets (load average at the end {' '.join(f'{x:.2f}' for x in os.getloadavg())}; "
          f"baseline.py --check: {self_check}):")
    print("pgolog's `--stats` seconds against bench/baseline.py's (the projection alone in both);")
    ver = subprocess.run([PYTHON, "--version"], capture_output=True, text=True).stdout.strip()
    print(f"speed-up = baseline / pgolog; 'met' needs the target against both baselines; baseline on {PYTHON} ({ver})")
    print_table(head, rows)


if __name__ == "__main__":
    main()

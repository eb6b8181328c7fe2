#!/usr/bin/env python3
"""pgolog benchmark suite: prints one table with, per benchmark, the size, the
exact time, configurations (transitions) per second, the naive (--no-merge)
time where feasible and the ratio, sampling time and error, threads 1 vs 2.

  python3 bench/run.py [--pgolog build/pgolog] [--quick]

Everything runs in this one invocation on this machine, so the ratios compare
like with like. Expected values in the 'error' column are the hand-computed
ones stated in each bench/*.pg file."""
import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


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


def best_of(k, f):
    best = None
    for _ in range(k):
        doc, dt, e = f()
        if e:
            return doc, dt, e
        if best is None or doc["stats"]["seconds"] < best[0]["stats"]["seconds"]:
            best = (doc, dt, e)
    return best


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
    a = ap.parse_args()
    exe = a.pgolog
    rows = []
    tmp = tempfile.mkdtemp(prefix="pgolog-bench-")

    def row(name, size, exact_s=None, cps=None, naive_s=None, ratio=None, samp_s=None, err=None, t1=None, t2=None, note=""):
        rows.append([name, size, fmt(exact_s, "s"), fmt(cps), fmt(naive_s, "s"), fmt(ratio, "x") if ratio else "-",
                     fmt(samp_s, "s"), err or "-", fmt(t1, "s"), fmt(t2, "s"), note])
        print("  " + " | ".join(str(c) for c in rows[-1]), file=sys.stderr)

    # 1. coin loop: linear with merging, 2^N runs without. Best of three runs
    # (this machine is a VM whose speed varies by up to 1.5x from minute to
    # minute).
    sizes = [1000, 10000, 100000] if a.quick else [1000, 10000, 100000, 1000000]
    for n in sizes:
        doc, dt, e = best_of(3, lambda: project(exe, coin_file(tmp, n), []))
        if e:
            row("coin loop", f"N={n}", note=e)
            continue
        st = doc["stats"]
        row("coin loop", f"N={n}", st["seconds"], st["transitions"] / max(st["seconds"], 1e-9),
            note=f"{st['configurations']} configs, {st['peak_memory_kb'] // 1024} MiB")
    for n in ([12, 16] if a.quick else [16, 20]):
        path = coin_file(tmp, n)
        doc, dt, e = project(exe, path, [])
        nd, ndt, ne = project(exe, path, ["--no-merge"])
        if e or ne:
            row("coin loop vs naive", f"N={n}", note=e or ne)
            continue
        s, ns = doc["stats"]["seconds"], nd["stats"]["seconds"]
        row("coin loop vs naive", f"N={n}", s, doc["stats"]["transitions"] / max(s, 1e-9), ns, ns / max(s, 1e-9),
            note=f"{2 ** n} runs naive")

    # 2. the paper's savePaint, closed loop.
    sr = os.path.join(ROOT, "programs", "shipreject.pg")
    doc, dt, e = project(exe, sr, ["--main", "savePaint"])
    nd, ndt, ne = project(exe, sr, ["--main", "savePaint", "--no-merge"])
    sd, sdt, se = project(exe, sr, ["--main", "savePaint", "--samples", "20000", "--seed", "1"])
    sd2, sdt2, se2 = project(exe, sr, ["--main", "savePaint", "--samples", "20000", "--seed", "1", "--threads", "2"])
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
    for n in ([4, 6] if a.quick else [6, 8, 10, 11]):
        doc, dt, e = project(exe, widgets_file(tmp, n), [])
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
                 f"{st['peak_memory_kb'] // 1024} MiB, {per:.0f} B/live config")
    # exact with threads: one initial situation per task, 1 vs 2 threads.
    n = 6 if a.quick else 9
    path = widgets_file(tmp, n)
    d1, _, e1 = project(exe, path, ["--threads", "1"])
    d2, _, e2 = project(exe, path, ["--threads", "2"])
    if not (e1 or e2):
        same = [q["value"] for q in d1["queries"]] == [q["value"] for q in d2["queries"]]
        row("widgets exact --threads", f"N={n}", d1["stats"]["seconds"],
            d1["stats"]["transitions"] / max(d1["stats"]["seconds"], 1e-9), t1=d1["stats"]["seconds"],
            t2=d2["stats"]["seconds"], err="identical" if same else "DIFFERENT",
            note=f"speed-up {d1['stats']['seconds'] / max(d2['stats']['seconds'], 1e-9):.2f}x")
    n = 12 if a.quick else 20
    path = widgets_file(tmp, n)
    doc, dt, e = project(exe, path, ["--max-configs", "2000000"], timeout=900)
    exact_note = e if e else f"exact {doc['stats']['seconds']:.1f}s"
    samples = "20000" if a.quick else "100000"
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
    sd, sdt, se = project(exe, tg, ["--samples", "20000", "--seed", "3"])
    sd2, sdt2, se2 = project(exe, tg, ["--samples", "20000", "--seed", "3", "--threads", "2"])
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
    for n in ([100, 1000] if a.quick else [1000, 10000]):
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
    n = 300 if a.quick else 1000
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
    widths = [max(len(str(r[i])) for r in rows + [head]) for i in range(len(head))]
    print(f"pgolog benchmarks on {platform.node()} ({os.cpu_count()} cores, {platform.machine()}), "
          f"{time.strftime('%Y-%m-%d %H:%M')}")
    print("| " + " | ".join(h.ljust(w) for h, w in zip(head, widths)) + " |")
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        print("| " + " | ".join(str(c).ljust(w) for c, w in zip(r, widths)) + " |")


if __name__ == "__main__":
    main()

#!/usr/bin/env bash
# Limits that bound time and memory (issue 14).
#
#  - proc(p(N), if(N > 0, [a, p(N-1), b])) with N = 3000: final with
#    probability 1 (the plan is deterministic: N a's then N b's), in well
#    under 20 s (it was cubic: N = 2000 took over a minute)
#  - the same recursion at N = 5000 and N = 40000 (80000 steps, under the
#    100000-step bound at one time point): linear time is a ratio of 8,
#    quadratic 64, cubic 512; the projection's own seconds (--stats, best of
#    two runs each) must grow by less than 24
#  - 40 independent priors (2^40 initial situations) with --max-configs
#    10000: 2^13 = 8192 <= 10000 < 2^14 = 16384, so the error is at the 14th
#    prior's clause (line 2 * 14 + 1 = 29, after the main on line 1), at once
#  - the same without --max-configs but --max-memory 50M: the clear
#    "out of memory (the memory ceiling is 50 MiB" error, exit 1
#  - --max-memory that is not a size: usage error (exit 2)
#  - a 10^5-deep recursion without an action: the no-progress error is
#    located at the procedure (line 1)
#  - --max-steps alone on a state that grows at one time point
#    (while(true, inc) at t = 0): with --max-steps 1000000 the run is cut
#    (cut 1) holding 1000001 configurations, in well under 1 GiB (memory
#    linear in N: about 400 bytes a step); with --max-steps 100000000 and
#    --max-memory 200M the clear out-of-memory error, exit 1 (before the
#    memory ceiling it grew to 7.7 GB in 116 s)
#  - a closed-loop (belief-based) plan whose loop forks a process on every
#    round and never waits, under --max-configs 10000 --horizon 20
#    --max-steps 10000: the --max-configs error, in well under 30 s (it took
#    75-90 s: each configuration runs one more process than the one before,
#    and the limit counted configurations only; now each counts with the
#    processes it runs, docs/cli.md). The counted bound (fewer than 1000
#    configurations expanded) is in the unit test "projection: --max-configs
#    bounds a closed loop that forks without waiting".
#  - the same plan sampled (--samples), as sampled traces (--traces with
#    --samples) and run (`pgolog run`, the simulated world): the same
#    --max-configs error ("run stopped" for run), in well under 30 s (before
#    session 6 they had no --max-configs: 85 s to --max-steps 10000, and
#    without --max-steps over a minute); a run's live configurations are
#    those it passed through at its current time point (spec-notes S25)
#  - while(true, a) with a := n + 1 (a new state at every step, one time
#    point): after k steps k + 1 configurations are live (the start and one
#    per step), so --max-configs 5 allows 4 steps (--max-steps 4: cut 1) and
#    refuses the 5th (--max-steps 5: the error), the same in exact
#    projection, sampling, --traces and sampled --traces
#
#   bash tests/scripts/limits.sh build/pgolog
set -u
PGOLOG=${1:?usage: limits.sh PATH/TO/pgolog}
export NO_COLOR=1
exec python3 - "$PGOLOG" <<'PY'
import json, os, subprocess, sys, tempfile, time
sys.path.insert(0, "tests/scripts")
from checks import ok, finish

pg = sys.argv[1]
tmp = tempfile.mkdtemp()

def write(name, text):
    path = os.path.join(tmp, name)
    open(path, "w").write(text)
    return path

def run(args, timeout=120):
    t0 = time.time()
    try:
        p = subprocess.run([pg, *args], capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return -1, "", "timeout", time.time() - t0
    return p.returncode, p.stdout, p.stderr, time.time() - t0

rec = write("rec.pg", "action(a).\naction(b).\nproc(p(N), if(N > 0, [a, p(N - 1), b])).\nproc(main, p(3000)).\n")
rc, out, err, secs = run(["project", rec, "--format", "json"], timeout=60)
ok(rc == 0 and json.loads(out)["final"] == 1, f"[a, p(N-1), b], N = 3000: final 1 in {secs:.1f} s", (rc, err[:300]))
ok(secs < 20, f"[a, p(N-1), b], N = 3000: {secs:.1f} s (< 20)")

def rec_seconds(n):
    path = write(f"rec{n}.pg", f"action(a).\naction(b).\nproc(p(N), if(N > 0, [a, p(N - 1), b])).\nproc(main, p({n})).\n")
    best = None
    for _ in range(2):
        rc, out, err, secs = run(["project", path, "--stats", "--format", "json"], timeout=120)
        if rc != 0:
            return None, err
        j = json.loads(out)
        if j["final"] != 1 or j["stats"]["transitions"] != 2 * n:
            return None, out
        best = j["stats"]["seconds"] if best is None else min(best, j["stats"]["seconds"])
    return best, ""
s1, e1 = rec_seconds(5000)
s2, e2 = rec_seconds(40000)
ok(s1 is not None and s2 is not None and s2 < 24 * max(s1, 0.01),
   f"[a, p(N-1), b]: N = 5000 {s1} s, N = 40000 {s2} s (ratio < 24; linear 8)", (e1, e2))

priors = write("priors40.pg", "proc(main, []).\n" + "".join(
    f"fluent(f{i}).\ninitially(f{i}, [0.5 : true, 0.5 : false]).\n" for i in range(40)))
rc, out, err, secs = run(["project", priors, "--max-configs", "10000"], timeout=60)
ok(rc == 1 and f"{priors}:29:1: error: more than 10000 initial situations" in err, "2^40 initial situations, --max-configs 10000: error at the 14th prior", err)
ok(secs < 10, f"2^40 initial situations: stopped in {secs:.1f} s (< 10)")

rc, out, err, secs = run(["project", priors, "--max-memory", "50M"], timeout=110)
ok(rc == 1 and "pgolog: error: out of memory (the memory ceiling is 50 MiB" in err, f"2^40 initial situations, --max-memory 50M: clear error in {secs:.1f} s", (rc, err))
rc, out, err, secs = run(["project", priors, "--max-memory", "lots"])
ok(rc == 2 and "--max-memory needs a size" in err, "--max-memory lots: usage error", err)
rc, out, err, secs = run(["check", priors, "--help"])
ok(rc == 0 and "--max-memory" in out, "--help lists --max-memory", out[-400:])

deep = write("deep.pg", "proc(p(N), if(N > 0, p(N - 1))).\nproc(main, p(100000)).\n")
rc, out, err, secs = run(["project", deep])
ok(rc == 1 and err.startswith(f"{deep}:1:1: error: no progress: 'p(90000)' recurses more than 20000 levels"),
   "10^5-deep recursion: located at the procedure", err)

grow = write("grow.pg", "fluent(n, number).\ninitially(n, 0).\naction(inc, [n := n + 1]).\nproc(main, while(true, inc)).\n")
rc, out, err, secs = run(["project", grow, "--max-steps", "1000000", "--stats", "--format", "json"], timeout=120)
j = json.loads(out) if rc == 0 else {}
ok(rc == 0 and j["cut"] == 1 and j["stats"]["peak_configurations"] == 1000001,
   f"--max-steps 1000000 on a growing state: cut 1, 1000001 configurations in {secs:.1f} s", (rc, err[:300]))
ok(rc == 0 and j["stats"]["peak_memory_kb"] < 1024 * 1024, f"--max-steps 1000000: peak {j.get('stats', {}).get('peak_memory_kb')} KB (< 1 GiB)")
rc, out, err, secs = run(["project", grow, "--max-steps", "100000000", "--max-memory", "200M"], timeout=110)
ok(rc == 1 and "pgolog: error: out of memory (the memory ceiling is 200 MiB" in err,
   f"--max-steps 100000000 --max-memory 200M: the clear error in {secs:.1f} s", (rc, err[:300]))

forks = write("forkloop.pg", """domain(door, [left, right]).
fluent(tiger, door).
initially(tiger, [0.5 : left, 0.5 : right]).
proc(listenProc, [waitTime(1), if(tiger = left, prob(0.85, reply(hear, left), reply(hear, right)),
                                                prob(0.85, reply(hear, right), reply(hear, left)))]).
process(listen, listenProc).
proc(main, while(bel(tiger = left) < 0.999999, send(fork, listen))).
""")
rc, out, err, secs = run(["project", forks, "--max-configs", "10000", "--horizon", "20", "--max-steps", "10000"], timeout=120)
ok(rc == 1 and err == "pgolog: error: more than 10000 configurations are live (--max-configs); projection stopped\n",
   "closed loop forking without waiting: the --max-configs error", (rc, err[:300]))
ok(secs < 30, f"closed loop forking without waiting: stopped in {secs:.1f} s (< 30)")
msg = "more than 10000 configurations are live (--max-configs); projection stopped"
for mode in (["--samples", "20", "--seed", "1"], ["--traces", "2", "--samples", "5", "--seed", "1"]):
    rc, out, err, secs = run(["project", forks, "--max-configs", "10000", "--horizon", "20", *mode], timeout=120)
    ok(rc == 1 and msg in err and secs < 30,
       f"closed loop forking without waiting, {' '.join(mode)}: the --max-configs error in {secs:.1f} s (< 30)", (rc, err[:300]))
rc, out, err, secs = run(["run", forks, "--max-configs", "10000", "--seed", "1", "--format", "json"], timeout=120)
end = json.loads(out.splitlines()[-1]) if out else {}
ok(end.get("event") == "end" and end.get("status") == "error" and secs < 30 and
   end.get("message") == "more than 10000 configurations are live (--max-configs); run stopped",
   f"run of the forking plan: status error (--max-configs) in {secs:.1f} s (< 30)", (rc, out[-300:], err[:300]))

count = write("count.pg", "fluent(n, number).\ninitially(n, 0).\naction(a, [n := n + 1]).\nproc(main, while(true, a)).\n")
for mode in ([], ["--samples", "3", "--seed", "1"], ["--traces", "1"], ["--traces", "1", "--samples", "1", "--seed", "1"]):
    name = " ".join(mode) or "exact"
    rc, out, err, secs = run(["project", count, "--max-configs", "5", "--max-steps", "4", "--format", "json", *mode])
    j = json.loads(out) if rc == 0 else {}
    ok(rc == 0 and j.get("cut") == 1, f"{name}: --max-configs 5 allows 4 steps at one time point (cut 1)", (rc, err[:300]))
    rc, out, err, secs = run(["project", count, "--max-configs", "5", "--max-steps", "5", *mode])
    ok(rc == 1 and err.endswith("pgolog: error: " + msg.replace("10000", "5") + "\n"),
       f"{name}: --max-configs 5 refuses the 5th step (6 configurations live)", (rc, err[-300:]))
finish()
PY

#!/usr/bin/env bash
# Limits that bound time and memory (issue 14).
#
#  - proc(p(N), if(N > 0, [a, p(N-1), b])) with N = 3000: final with
#    probability 1 (the plan is deterministic: N a's then N b's), in well
#    under 20 s (it was cubic: N = 2000 took over a minute)
#  - 40 independent priors (2^40 initial situations) with --max-configs
#    10000: 2^13 = 8192 <= 10000 < 2^14 = 16384, so the error is at the 14th
#    prior's clause (line 2 * 14 + 1 = 29, after the main on line 1), at once
#  - the same without --max-configs but --max-memory 50M: the clear
#    "out of memory (the memory ceiling is 50 MiB" error, exit 1
#  - --max-memory that is not a size: usage error (exit 2)
#  - a 10^5-deep recursion without an action: the no-progress error is
#    located at the procedure (line 1)
#  - a closed-loop (belief-based) plan whose loop forks a process on every
#    round and never waits, under --max-configs 10000 --horizon 20
#    --max-steps 10000: the --max-configs error, in well under 30 s (it took
#    75-90 s: each configuration runs one more process than the one before,
#    and the limit counted configurations only; now each counts with the
#    processes it runs, docs/cli.md). The counted bound (fewer than 1000
#    configurations expanded) is in the unit test "projection: --max-configs
#    bounds a closed loop that forks without waiting".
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
finish()
PY

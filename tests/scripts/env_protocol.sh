#!/usr/bin/env bash
# The external environment protocol of `pgolog run --env` (CLI.md), with the
# scripted environment tests/env/scripted_env.py playing the real processes.
#
# Hand computations (see tests/golden/run/shipreject_beliefs.pg and
# tests/golden/tiger/tiger_beliefs.pg): Bel(fl) = 0.3 before any reply;
# after one reply(inspect, ok) Bel(neg(fl)) = 0.7/0.73 = 70/73, Bel(fl) =
# 3/73; after two, 700/703; after three, 7000/7003 (savePaint stops: 3/7003
# =< 0.001, paints at 30, ships at 60, processed at 70). After notok Bel(fl)
# = 1 (paint at 10, reject at 40, processed at 50). Tiger: after left,left
# Bel(tiger = left) = 0.7225/0.745 = 289/298; after left,right 1/2.
#
# Also: what pgolog sends (one send message per send action, nil as null);
# malformed lines and zero-probability replies end the run with status
# error, exit code 1, a message naming the line, the trace before it kept;
# the environment's stderr passes through; an environment that closes its
# output while the plan waits ends the run (status blocked).
#
#   bash tests/scripts/env_protocol.sh build/pgolog
set -u
PGOLOG=${1:?usage: env_protocol.sh PATH/TO/pgolog}
export NO_COLOR=1
exec python3 - "$PGOLOG" <<'PY'
import json, os, subprocess, sys, tempfile
sys.path.insert(0, "tests/scripts")
from checks import ok, finish

pg = sys.argv[1]
ENV = "python3 tests/env/scripted_env.py"

def run(prog, env_args, *extra, main=None):
    args = [pg, "run", prog, "--env", f"{ENV} {env_args}", "--format", "json", *extra]
    if main:
        args += ["--main", main]
    try:
        p = subprocess.run(args, capture_output=True, text=True, timeout=30)
    except subprocess.TimeoutExpired as e:
        return -1, [{"timeout": True}], "timeout", "timeout after 30 s"
    lines = []
    for l in p.stdout.splitlines():
        try:
            lines.append(json.loads(l))
        except json.JSONDecodeError:
            lines.append({"unparsable": l})
    return p.returncode, lines, p.stderr, p.stdout

def after(lines, action, n=1):
    """The n-th event with this action."""
    hits = [e for e in lines if e.get("action") == action]
    return hits[n - 1] if len(hits) >= n else {}

def close(x, y):
    return isinstance(x, (int, float)) and abs(x - y) <= 1e-9

SP = "programs/shipreject.pg"
TG = "programs/tiger.pg"
W = ["--watch", "fl", "--watch", "neg(fl)"]

# 1. three OKs: the paper's numbers through --env
log = tempfile.mktemp()
rc, L, err, out = run(SP, f"--replies inspect=ok,ok,ok --log {log}", *W, main="savePaint")
ok(rc == 0 and L[-1].get("status") == "final" and L[-1].get("t") == 70, "savePaint, env replies ok,ok,ok: final at t=70", out + err)
ok(L[0].get("event") == "start" and L[0].get("world") == "env", "start event says world env", L[0])
ok(close(after(L, "send(fork,inspect)").get("bel", {}).get("fl"), 0.3), "Bel(fl) = 0.3 before any reply")
e = after(L, "reply(inspect,ok)", 1)
ok(e.get("t") == 10 and close(e.get("bel", {}).get("neg(fl)"), 70 / 73) and close(e["bel"].get("fl"), 3 / 73),
   "after one ok at t=10: Bel(neg(fl)) = 70/73, Bel(fl) = 3/73", e)
e = after(L, "reply(inspect,ok)", 2)
ok(e.get("t") == 20 and close(e.get("bel", {}).get("neg(fl)"), 700 / 703), "after two: 700/703", e)
e = after(L, "reply(inspect,ok)", 3)
ok(e.get("t") == 30 and close(e.get("bel", {}).get("neg(fl)"), 7000 / 7003), "after three: 7000/7003", e)
acts = [x.get("action") for x in L]
ok(acts.count("send(fork,inspect)") == 3 and after(L, "send(fork,ship)").get("t") == 60
   and "send(fork,reject)" not in acts and after(L, "reply(processed,t)").get("t") == 70,
   "three inspections, ship at 60, processed at 70", acts)
ok(all(x.get("source") in ("controller", "world") for x in L[1:-1]), "every event has a source")
sent = [json.loads(l) for l in open(log)] if os.path.exists(log) else []
os.unlink(log) if os.path.exists(log) else None
ok(sent[:2] == [{"type": "send", "id": "inspect", "value": None, "t": 0},
                {"type": "send", "id": "fork", "value": "inspect", "t": 0}],
   "to the environment: send(inspect,nil) as value null, then send(fork,inspect) at t=0", sent[:2])
ok([m["value"] for m in sent if m["id"] == "fork"] == ["inspect"] * 3 + ["paint", "ship"]
   and [m["t"] for m in sent if m["id"] == "fork"] == [0, 10, 20, 30, 60],
   "forks sent: inspect at 0, 10, 20, paint at 30, ship at 60", sent)
ok(len(sent) == acts.count("send(inspect,nil)") + acts.count("send(fork,inspect)") + 2,
   "one message per send action, nothing else", sent)

# 2. notok: Bel(fl) = 1, reject
rc, L, err, out = run(SP, "--replies inspect=notok", *W, main="savePaint")
e = after(L, "reply(inspect,notok)")
ok(rc == 0 and e.get("t") == 10 and close(e.get("bel", {}).get("fl"), 1), "after notok Bel(fl) = 1", out + err)
ok(after(L, "send(fork,reject)").get("t") == 40 and L[-1].get("status") == "final" and L[-1].get("t") == 50,
   "notok: reject at 40, final at 50", out)

# 3. exact arithmetic through the environment (text trace)
p = subprocess.run([pg, "run", SP, "--main", "savePaint", "--env", f"{ENV} --replies inspect=ok,ok,ok",
                    "--exact", "--watch", "neg(fl)"], capture_output=True, text=True, timeout=30)
ok(p.returncode == 0 and "(70/73)" in p.stdout and "(700/703)" in p.stdout and "(7000/7003)" in p.stdout
   and "final" in p.stdout, "--exact text trace shows 70/73, 700/703, 7000/7003", p.stdout + p.stderr)

# 4. tiger
TW = ["--watch", "tiger = left"]
rc, L, err, out = run(TG, "--replies hear=left,left", *TW)
e = after(L, "reply(hear,left)", 2)
ok(rc == 0 and close(after(L, "reply(hear,left)", 1).get("bel", {}).get("tiger = left"), 0.85)
   and close(e.get("bel", {}).get("tiger = left"), 0.7225 / 0.745),
   "tiger, left,left: Bel(tiger = left) = 0.85, then 0.7225/0.745", out + err)
ok(after(L, "openDoor(right)").get("t") == 2 and L[-1].get("status") == "final", "then opens the right door at t=2", out)
rc, L, err, out = run(TG, "--replies hear=left,right,left,left", *TW)
ok(close(after(L, "reply(hear,right)").get("bel", {}).get("tiger = left"), 0.5), "tiger, left,right: 1/2", out)
ok(close(after(L, "reply(hear,left)", 3).get("bel", {}).get("tiger = left"), 0.7225 / 0.745)
   and after(L, "openDoor(right)").get("t") == 4 and L[-1].get("status") == "final",
   "left,right,left,left: 0.7225/0.745 and the right door at t=4", out)

# 5. malformed lines: error, exit 1, named, trace kept
for bad in ['{"type":"reply"', "hello"]:
    rc, L, err, out = run(SP, f"--replies inspect=ok,ok,ok --bad-line '{bad}' --bad-after 1", *W, main="savePaint")
    end = L[-1] if L else {}
    ok(rc == 1, f"malformed line {bad!r}: exit code 1", f"rc={rc}\n{out}{err}")
    ok(end.get("event") == "end" and end.get("status") == "error" and bad in end.get("message", ""),
       f"malformed line {bad!r}: last event is end, status error, message quotes the line", end)
    ok("line" in end.get("message", "") and bad in err, f"malformed line {bad!r}: message names the line; stderr has it", err)
    e = after(L, "reply(inspect,ok)")
    ok(close(e.get("bel", {}).get("neg(fl)"), 70 / 73) and not any("unparsable" in x for x in L),
       f"malformed line {bad!r}: the events before it are kept (reply(inspect,ok) with 70/73)", out)
    ok(after(L, "reply(inspect,ok)", 2) == {}, f"malformed line {bad!r}: nothing after it is observed", out)

# 6. an unexpected reply: probability 0 under the model
rc, L, err, out = run(SP, "--early-reply inspect=ok", *W, main="savePaint")
end = L[-1] if L else {}
ok(rc == 1 and end.get("status") == "error" and "probability 0" in end.get("message", "")
   and "reply(inspect,ok)" in end.get("message", ""),
   "reply(inspect,ok) before any inspection: status error, 'probability 0'", out + err)
ok(L and L[0].get("event") == "start", "the trace before the error is kept (start event)", out)
# a reply value the model never produces
rc, L, err, out = run(SP, "--replies inspect=maybe", *W, main="savePaint")
end = L[-1] if L else {}
ok(rc == 1 and end.get("status") == "error" and "probability 0" in end.get("message", "")
   and "reply(inspect,maybe)" in end.get("message", "") and after(L, "send(fork,inspect)") != {},
   "reply(inspect,maybe): probability 0, after the trace so far", out + err)

# 7. the child's stderr passes through
rc, L, err, out = run(SP, "--replies inspect=notok --say 'scripted env: hello on stderr'", main="savePaint")
ok(rc == 0 and "scripted env: hello on stderr" in err and "scripted env" not in out,
   "the environment's stderr reaches pgolog's stderr (not stdout)", err)

# 8. the environment closes its output while the plan waits
rc, L, err, out = run(SP, "--replies inspect=ok --exit-when-done", *W, main="savePaint")
end = L[-1] if L else {}
ok(end.get("event") == "end" and end.get("status") in ("blocked", "error") and after(L, "reply(inspect,ok)") != {}
   and "no more replies" in err,
   "environment gone while waiting: the run ends (status blocked/error), trace kept", out + err)

# 9. --realtime with --horizon: the wall clock reaching the horizon cuts the
# run at once, when the wake time is later and when there is none.
import time as _time
d = tempfile.mkdtemp()
far = os.path.join(d, "far.pg")
with open(far, "w") as f:
    f.write("fluent(f).\nobservable(f).\nproc(main, [waitTime(100), set(f)]).\nproc(never, ?(f)).\n")
for main, what in (("main", "wake time 100"), ("never", "no wake time")):
    t0 = _time.monotonic()
    rc, L, err, out = run(far, "--linger", "--realtime", "--horizon", "0.5", main=main)
    wall = _time.monotonic() - t0
    end = L[-1] if L else {}
    ok(rc == 0 and end.get("status") == "cut" and close(end.get("t"), 0.5) and wall < 10,
       f"--realtime --horizon 0.5, {what}: cut at t=0.5 after {wall:.1f} s of wall time", out + err)

# 10. an environment command that does not exist: status error, exit 1, the
# shell's exit status 127 named (it used to end "blocked" with exit 0)
p = subprocess.run([pg, "run", SP, "--env", "/nonexistent/env-command", "--format", "json"],
                   capture_output=True, text=True, timeout=30)
last = json.loads(p.stdout.splitlines()[-1]) if p.stdout.strip() else {}
ok(p.returncode == 1 and last.get("status") == "error" and "status 127" in last.get("message", ""),
   "--env with a missing command: status error, exit 1, 'status 127'", p.stdout + p.stderr)

finish()
PY

#!/usr/bin/env bash
# `pgolog run --env` under environments that misbehave on purpose (issue 14):
# every fault ends the run with a located message and a JSON Lines trace
# whose last line is the `end` event, in bounded time.
#
#  - a line longer than the maximum (1 MiB): status error at once, the
#    message quotes at most an 80-byte prefix (the output stays small);
#    reading a 20 MB line takes well under the old quadratic seconds
#  - an environment that never answers, with --env-timeout 1: status error
#    after about a second
#  - SIGTERM / SIGINT to pgolog: end event with status interrupted, exit
#    143 / 130, the environment (which ignores its input) is gone
#  - an environment killed by a signal: "killed by signal 9 (SIGKILL)"
#  - integers above INT64_MAX, non-finite numbers: refused, not wrapped
#  - a raw 0xFF byte in a line: "not valid UTF-8 (byte 0xFF at column 23)"
#  - 20,000 sends to an environment that reads slowly: every one delivered
#    (counted by the environment); to one that stops reading: an error
#    naming the undelivered send, never a silent drop
#
#   bash tests/scripts/env_faults.sh build/pgolog
set -u
PGOLOG=${1:?usage: env_faults.sh PATH/TO/pgolog}
export NO_COLOR=1
exec python3 - "$PGOLOG" <<'PY'
import os, signal, subprocess, sys, time
sys.path.insert(0, "tests/scripts")
from checks import ok, finish
from pgrun import SHIPREJECT as SP, end_of, json_lines, scratch, write
import pgrun

pg = pgrun.binary()

def py_env(code):
    return "python3 " + write(f"env{abs(hash(code))}.py", code)

def run(env, *extra, prog=SP, main="savePaint", timeout=60):
    args = [pg, "run", prog, "--env", env, "--format", "json", *extra]
    if main:
        args += ["--main", main]
    r = pgrun.run(args, timeout=timeout)
    return r.rc, json_lines(r.out), r.err, r.secs, r.proc

# 1. a 20 MB line: the maximum is 1 MiB
env = py_env("import sys, time\nsys.stdout.write('{\"type\":\"time\",\"t\":\"' + 'x' * 20000000 + '\\n')\nsys.stdout.flush()\ntime.sleep(30)\n")
rc, lines, err, secs, p = run(env)
e = end_of(lines)
ok(rc == 1 and e.get("status") == "error", "20 MB line: status error, exit 1", (rc, e))
ok("longer than 1048576 bytes" in e.get("message", ""), "20 MB line: the maximum is named", e)
ok(len(p.stdout) + len(p.stderr) < 4000, "20 MB line: the output quotes only a prefix", len(p.stdout) + len(p.stderr))
ok(secs < 15, f"20 MB line: ends in {secs:.1f} s (< 15)")

# 2. an environment that never answers
rc, lines, err, secs, p = run("sleep 60", "--env-timeout", "1")
e = end_of(lines)
ok(rc == 1 and e.get("status") == "error" and "sent nothing for 1 second" in e.get("message", ""),
   "silent environment + --env-timeout 1: status error", (rc, e))
ok(1 <= secs < 10, f"silent environment: ends after {secs:.1f} s (1 to 10)")
rc, lines, err, secs, p = run("sleep 60", "--env-timeout", "0")
ok(rc == 2, "--env-timeout 0 is a usage error", rc)
p2 = subprocess.run([pg, "run", SP, "--env-timeout", "1"], capture_output=True, text=True)
ok(p2.returncode == 2 and "--env-timeout needs --env" in p2.stderr, "--env-timeout without --env: usage error", p2.stderr)

# 3. signals end a run cleanly
for sig, code, name in ((signal.SIGTERM, 143, "signal 15 (SIGTERM)"), (signal.SIGINT, 130, "signal 2 (SIGINT)")):
    pidfile = scratch(f"env{sig}.pid")
    # The environment ignores its input (and SIGINT): only pgolog's TERM/KILL can stop it.
    env = py_env(f"import os, signal, time\nsignal.signal(signal.SIGINT, signal.SIG_IGN)\nopen({pidfile!r}, 'w').write(str(os.getpid()))\ntime.sleep(120)\n")
    proc = subprocess.Popen([pg, "run", SP, "--main", "savePaint", "--format", "json", "--env", env],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    for _ in range(100):
        if os.path.exists(pidfile) and os.path.getsize(pidfile) > 0:
            break
        time.sleep(0.1)
    time.sleep(0.3)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=30)
    e = end_of(json_lines(out))
    ok(proc.returncode == code, f"{name}: exit {code}", proc.returncode)
    ok(e.get("status") == "interrupted" and name in e.get("message", ""), f"{name}: end event, status interrupted", e)
    envpid = int(open(pidfile).read())
    time.sleep(0.3)
    try:
        os.kill(envpid, 0)
        st = open(f"/proc/{envpid}/stat").read().split()[2]
        gone = st == "Z"
    except (ProcessLookupError, FileNotFoundError):
        gone = True
    ok(gone, f"{name}: the environment (pid {envpid}) is stopped")
    if not gone:
        os.kill(envpid, signal.SIGKILL)

# SIGTERM on the simulated world too (a run that waits on the wall clock)
loop = write("loop.pg", "proc(main, while(true, [waitTime(1)])).\n")
proc = subprocess.Popen([pg, "run", loop, "--format", "json", "--realtime"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
time.sleep(1.5)
proc.send_signal(signal.SIGTERM)
out, err = proc.communicate(timeout=30)
e = end_of(json_lines(out))
ok(proc.returncode == 143 and e.get("status") == "interrupted", "sim --realtime + SIGTERM: end event, exit 143", (proc.returncode, e))

# 4. an environment killed by a signal
rc, lines, err, secs, p = run("kill -9 $$")
e = end_of(lines)
ok(rc == 1 and "killed by signal 9 (SIGKILL)" in e.get("message", ""), "killed environment: the signal is named", e)

# 5. numbers out of range
for text, why in (('{"type":"time","t":18446744073709551615}', "out of range"),
                  ('{"type":"time","t":9223372036854775808}', "out of range"),
                  ('{"type":"reply","id":"inspect","value":-9223372036854775809}', "out of range"),
                  ('{"type":"time","t":1e400}', "out of range")):
    env = py_env(f"import sys, time\nprint({text!r}, flush=True)\ntime.sleep(5)\n")
    rc, lines, err, secs, p = run(env)
    e = end_of(lines)
    ok(rc == 1 and e.get("status") == "error" and why in e.get("message", "") and "backwards" not in e.get("message", ""),
       f"{text}: refused ({why})", e)

# 6. ill-formed UTF-8 in a line: refused, the trace stays valid JSON
env = py_env("import sys, time\nsys.stdout.buffer.write(b'{\"type\":\"reply\",\"id\":\"\\xff\",\"value\":1}\\n')\nsys.stdout.flush()\ntime.sleep(5)\n")
rc, lines, err, secs, p = run(env)
e = end_of(lines)
ok(rc == 1 and "not valid UTF-8 (byte 0xFF at column 23)" in e.get("message", ""), "0xFF in a line: located UTF-8 error", e)
ok("\\xFF" in e.get("message", ""), "0xFF in a line: quoted as \\xFF", e)

# 7. 20,000 sends
many = write("many.pg", """fluent(n, number).
observable(n).
action(bump, [n := n + 1]).
proc(main, [while(n < 20000, [send(x, n), bump]), ?(start >= 1)]).
""")
count = scratch("count")
# Reads slowly at first (the pipe fills, pgolog waits), then counts every line, then answers.
env = py_env(f"""import sys, time, json
time.sleep(2)
n = 0
for line in sys.stdin:
    json.loads(line)
    n += 1
    if n == 20000:
        break
open({count!r}, 'w').write(str(n))
print(json.dumps(dict(type='time', t=1)), flush=True)
""")
rc, lines, err, secs, p = run(env, prog=many, main=None)
e = end_of(lines)
ok(rc == 0 and e.get("status") == "final", "20,000 sends to a slow reader: status final", (rc, e, err[-300:]))
ok(os.path.exists(count) and open(count).read() == "20000", "20,000 sends to a slow reader: all delivered",
   open(count).read() if os.path.exists(count) else "no count")
rc, lines, err, secs, p = run("sleep 1", prog=many, main=None)
e = end_of(lines)
ok(rc == 1 and "could not be delivered" in e.get("message", ""), "an environment that stops reading: error naming the send", e)
finish()
PY

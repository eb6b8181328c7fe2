#!/usr/bin/env bash
# Hostile input outside the environment protocol (issue 14): ill-formed
# UTF-8 is refused where it enters (files, the command line, the REPL) with
# a located message, so that nothing invalid reaches JSON; the REPL's NUL
# line does not swallow the next inputs; huge REPL inputs cost linear time
# and their diagnostic quotes a short prefix once; time(T) must be finite.
#
#   bash tests/scripts/hostile_input.sh build/pgolog
set -u
PGOLOG=${1:?usage: hostile_input.sh PATH/TO/pgolog}
export NO_COLOR=1
exec python3 - "$PGOLOG" <<'PY'
import json, subprocess, sys
sys.path.insert(0, "tests/scripts")
from checks import ok, finish
from pgrun import SHIPREJECT as SP, write
import pgrun

pg = pgrun.binary()

def run(args, stdin=b"", timeout=60):
    r = pgrun.run([pg, *args], stdin=stdin, timeout=timeout)
    return r.rc, r.out, r.err, r.secs

# 1. a Latin-1 query name in a file ('été' in ISO 8859-1: E9 74 E9)
lat = write("latin1.pg", b"fluent(a).\ninitially(a, [0.5 : true, 0.5 : false]).\nquery('\xe9t\xe9', a).\nproc(main, []).\n")
for cmd in (["check", lat], ["project", lat, "--format", "json"], ["run", lat, "--format", "json"]):
    rc, out, err, _ = run(cmd)
    # Text mode prints nothing on stdout; JSON mode the error object (docs/cli.md).
    quiet = out == b"" if cmd[0] == "check" else json.loads(out)["error"]["line"] == 3
    ok(rc == 1 and f"{lat}:3:8: error: not valid UTF-8 (byte 0xE9)" in err and quiet,
       f"{cmd[0]}: Latin-1 in a file is a located error", (rc, err, out))
# a print in run --format json
lat2 = write("latin1_print.pg", b"proc(main, print('caf\xe9')).\n")
rc, out, err, _ = run(["run", lat2, "--format", "json"])
ok(rc == 1 and ":1:22: error: not valid UTF-8 (byte 0xE9)" in err, "print('caf\\xe9'): located error", err)
# the same names in UTF-8 are fine
utf = write("utf8.pg", "fluent(a).\ninitially(a, [0.5 : true, 0.5 : false]).\nquery('été', a).\nproc(main, print('café')).\n".encode())
rc, out, err, _ = run(["project", utf, "--format", "json"])
ok(rc == 0 and json.loads(out)["queries"][0]["name"] == "été" and json.loads(out)["queries"][0]["value"] == 0.5,
   "UTF-8 names pass through to JSON (P(a) = 0.5)", (rc, out, err))

# 2. the command line
p = subprocess.run([pg.encode(), b"project", SP.encode(), b"--main", b"m\xff"], capture_output=True)
ok(p.returncode == 2 and b"argument 3 is not valid UTF-8 (byte 0xFF at byte 2)" in p.stderr and b"'m\\xFF'" in p.stderr,
   "--main with 0xFF: usage error quoting it escaped", p.stderr)
p = subprocess.run([pg.encode(), b"project", SP.encode(), b"--query", b"'\xe9'"], capture_output=True)
ok(p.returncode == 2 and b"not valid UTF-8" in p.stderr, "--query with Latin-1: refused", p.stderr)

# 3. the REPL: text and JSON mode
def repl(lines, *files):
    data = lines if isinstance(lines, bytes) else "\n".join(lines).encode() + b"\n"
    return run(["repl", SP, *files], stdin=data)
rc, out, err, _ = repl(b"bel(fl).\ndo(print('caf\xe9')).\nbel(fl).\n")
ok(out.decode().splitlines() == ["bel(fl) = 0.3", "bel(fl) = 0.3"], "REPL: a Latin-1 input is refused, the session goes on", out)
ok("<input 2>:1:14: error: not valid UTF-8 (byte 0xE9)" in err, "REPL: located at the byte", err)
rc, out, err, _ = repl(b":format json\nbel(fl).\nobserve(reply('\xe9', x)).\nbel(fl).\n")
vals = [json.loads(l) for l in out.decode().splitlines()]
ok(len([v for v in vals if "bel" in json.dumps(v)]) >= 2 and "not valid UTF-8" in err, "REPL JSON mode: output stays JSON, the session survives", (out, err))

# 4. a line holding only a NUL byte: reported, and the next inputs still run
rc, out, err, _ = repl(b"bel(fl).\n\x00\nbel(fl).\n")
ok(out.decode().splitlines() == ["bel(fl) = 0.3", "bel(fl) = 0.3"], "REPL: NUL line does not swallow the next input", out)
ok("<input 2>:1:1: error: input is not text (contains a NUL byte)" in err, "REPL: NUL line reported at 1:1", err)

# 5. one unbalanced input of 50,000 lines: linear; one error
rc, out, err, secs = repl(b"proc(p,\n" + b"[a,\n" * 50000)
ok(secs < 10 and err.count("error:") == 1, f"REPL: 50,000 open lines: one error in {secs:.1f} s (< 10)", err[:300])
# 6. a 10 MB line: the diagnostic quotes a short prefix once
rc, out, err, secs = repl(b"bel(" + b"x" * 10_000_000 + b").\n")
ok(len(err) < 2000 and err.count("error:") == 1, f"REPL: 10 MB line: {len(err)} bytes of diagnostics (< 2000)", err[:300])
ok(secs < 20, f"REPL: 10 MB line handled in {secs:.1f} s (< 20)")

# 7. time must be finite (2e308 > DBL_MAX: inf; 1e308*10 overflows too)
rc, out, err, _ = repl(["time(1e308*10).", "time(5).", "bel(fl)."])
ok("time(T) needs a finite number" in err and "time is now 5" in out.decode(), "REPL: time(1e308*10) refused, time(5) fine", (out, err))
finish()
PY

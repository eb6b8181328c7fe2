"""Shared helpers of the script tests that feed pgolog hostile input
(env_faults.sh, hostile_input.sh): the binary under test, a scratch
directory, one timed run, and JSON Lines traces.

    import sys; sys.path.insert(0, "tests/scripts")
    import pgrun
    pg = pgrun.binary()            # sys.argv[1]
    r = pgrun.run([pg, "check", f]) # .rc .out (bytes) .err (str) .secs
    lines = pgrun.json_lines(r.out); pgrun.end_of(lines)
"""
import json
import os
import subprocess
import sys
import tempfile
import time

# The paper's ship/reject domain: the program most of these tests run.
SHIPREJECT = "programs/shipreject.pg"

_scratch = None


def binary():
    """The pgolog under test: the script's first argument."""
    return sys.argv[1]


def scratch(name=""):
    """A path in this test's scratch directory (made on first use)."""
    global _scratch
    if _scratch is None:
        _scratch = tempfile.mkdtemp()
    return os.path.join(_scratch, name)


def write(name, data):
    """Writes `data` (str or bytes) to scratch(name) and returns the path."""
    path = scratch(name)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())
    return path


class Result:
    def __init__(self, proc, secs):
        self.proc = proc
        self.rc = proc.returncode
        self.out = proc.stdout
        self.err = proc.stderr.decode("utf-8")  # diagnostics must be UTF-8: this raises if not
        self.secs = secs


def run(args, stdin=b"", timeout=60):
    """Runs args (pgolog and its arguments) to the end, at most `timeout`
    seconds, with stdin fed; its exit code, output, diagnostics and time."""
    t0 = time.time()
    p = subprocess.run(args, input=stdin, capture_output=True, timeout=timeout)
    return Result(p, time.time() - t0)


def json_lines(out):
    """The events of a JSON Lines trace (bytes); every line must be JSON."""
    return [json.loads(line) for line in out.decode().splitlines()]


def end_of(lines):
    """The trace's `end` event if it is the last line, else {}."""
    return lines[-1] if lines and lines[-1].get("event") == "end" else {}

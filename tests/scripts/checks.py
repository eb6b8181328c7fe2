"""Shared helpers of the script tests (tests/scripts/*.sh run their Python
part from the repository root and import this): a tally of named checks.

    import sys; sys.path.insert(0, "tests/scripts")
    from checks import ok, finish
    ok(value == expected, "what is checked", detail_shown_on_failure)
    finish()   # prints "N passed, M failed" and exits 1 if any failed

and widgets_program(n), bench/widgets20.pg's model with N widgets written
to a temporary directory.
"""
import os
import sys
import tempfile

passed = failed = 0
quiet = False  # when True, only failures are printed


def ok(cond, what, detail=""):
    global passed, failed
    if cond:
        passed += 1
        if not quiet:
            print("ok:", what)
    else:
        failed += 1
        print("FAIL:", what)
        if detail:
            print("   ", str(detail).replace("\n", "\n    "))
    return bool(cond)


def finish():
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


def widgets_program(n):
    """bench/widgets20.pg's model with n widgets (each flawed with probability
    0.3, fl(W) never changes: 2^n initial situations), written to a new
    temporary directory; returns the file's path."""
    src = open("bench/widgets20.pg").read()
    lines = [l for l in src.splitlines() if not l.startswith("initially(") and not l.startswith("domain(widget")]
    lines.insert(0, "domain(widget, [" + ", ".join(f"w{i}" for i in range(1, n + 1)) + "]).")
    lines += [f"initially(fl(w{i}), [0.3 : true, 0.7 : false])." for i in range(1, n + 1)]
    path = os.path.join(tempfile.mkdtemp(), f"widgets{n}.pg")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path

"""Shared helpers of the script tests (tests/scripts/*.sh run their Python
part from the repository root and import this): a tally of named checks.

    import sys; sys.path.insert(0, "tests/scripts")
    from checks import ok, finish
    ok(value == expected, "what is checked", detail_shown_on_failure)
    finish()   # prints "N passed, M failed" and exits 1 if any failed
"""
import sys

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

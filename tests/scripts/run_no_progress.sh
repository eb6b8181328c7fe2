#!/usr/bin/env bash
# pgolog run on the simulated world with a loop that executes actions forever
# at time 0 (tests/golden/run/no_progress.pg): the configuration recurs (the
# action changes nothing), so the run ends at once with status error, exit 1,
# and a diagnostic at the loop's line (it used to run forever, then for a
# million steps).
#
#   bash tests/scripts/run_no_progress.sh build/pgolog
set -u
PGOLOG=${1:?usage: run_no_progress.sh PATH/TO/pgolog}
export NO_COLOR=1
err=$(timeout 120 "$PGOLOG" run tests/golden/run/no_progress.pg --seed 1 2>&1 >/dev/null)
rc=$?
fail=0
if [ "$rc" -eq 1 ]; then echo "ok: exit 1"; else echo "FAIL: exit $rc, expected 1"; fail=1; fi
case "$err" in
  *"no_progress.pg:7:12: error: no progress: while loop returns to the same configuration at time 0 without time passing"*)
    echo "ok: the diagnostic names the loop's line and the rule" ;;
  *) echo "FAIL: diagnostic: $err"; fail=1 ;;
esac
exit $fail

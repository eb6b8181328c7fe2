#!/usr/bin/env bash
# PENDING (bug): exact projection of bench/widgets20.pg with --max-configs
# 100000 must stop with a clear error (exit 1, a message naming
# --max-configs) quickly: the model has 2^20 = 1048576 initial situations,
# each a live configuration at t = 0, far more than 100000.
# Actual: exit 1 with "more than 100000 configurations are live
# (--max-configs); projection stopped", but only after ~570 s (9.5 minutes);
# the initial situations are built first, merging equal states with a linear
# scan (quadratic in their number: 16 widgets 1.4 s, 17 5.6 s, 18 24.6 s,
# each widget x4), before the limit is looked at. Expected: well under 20 s.
#
#   bash tests/scripts/sampling_widgets_max_configs.sh.pending build/pgolog
set -u
PGOLOG=${1:?usage: sampling_widgets_max_configs.sh PATH/TO/pgolog}
export NO_COLOR=1 PGOLOG_HISTORY=
passed=0 failed=0
start=$(date +%s)
err=$(timeout 30 "$PGOLOG" project bench/widgets20.pg --max-configs 100000 2>&1 >/dev/null)
rc=$?
secs=$(( $(date +%s) - start ))
if [ "$rc" -eq 1 ] && printf '%s' "$err" | grep -q -- '--max-configs' && [ "$secs" -le 20 ]; then
  passed=$((passed + 1)); echo "ok: --max-configs 100000 stops in ${secs} s: $err"
else
  failed=$((failed + 1)); echo "FAIL: --max-configs 100000: exit $rc after ${secs} s (124 = timeout 30 s): $err"
fi
out=$("$PGOLOG" project bench/widgets20.pg --samples 5000 --seed 1 --max-configs 100000 --format json)
rc=$?
if [ "$rc" -eq 0 ] && printf '%s' "$out" | grep -q '"samples":5000'; then
  passed=$((passed + 1)); echo "ok: --samples 5000 --seed 1 succeeds under the same limit"
else
  failed=$((failed + 1)); echo "FAIL: --samples 5000: exit $rc"
fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]

#!/usr/bin/env bash
# PENDING (bug): with --world sim the true initial situation must be drawn
# from the model's prior, not from the controller's particle approximation.
#
# Two equally likely states (tiger left/right), a perfect sensor, and
# --particles 1: the one particle is left or right, and the true world is
# drawn from the prior independently of it, so about half the runs see a
# reply no particle predicts and end with status error "probability 0".
# Over seeds 1..40 a correct simulation gives such errors Binomial(40, 1/2)
# times: at least 10 except with probability 1e-3.
# Also: --truth fl=true on savePaint with --particles 1 must not warn that
# "the --truth situation has probability 0 under the initial belief" (the
# prior gives fl = true probability 0.3).
#
# Actual: cmd_run draws the truth from the resampled belief b0, so with one
# particle the world always equals the particle: 0 of 40 runs end in error;
# and the probability-0 warning appears for seeds whose particle is neg(fl).
#
#   bash tests/scripts/particles_truth_prior.sh.pending build/pgolog
set -u
PGOLOG=${1:?usage: particles_truth_prior.sh PATH/TO/pgolog}
export NO_COLOR=1 PGOLOG_HISTORY=
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cat > "$TMP/two.pg" <<'PG'
domain(door, [left, right]).
fluent(tiger, door).
initially(tiger, [0.5 : left, 0.5 : right]).
proc(listenProc, [waitTime(1), if(tiger = left, reply(hear, left), reply(hear, right))]).
process(listen, listenProc).
proc(main, [send(fork, listen), ?(reg(hear) \= nil)]).
PG
passed=0 failed=0
errors=0
for s in $(seq 1 40); do
  if "$PGOLOG" run "$TMP/two.pg" --particles 1 --seed "$s" --format json 2>/dev/null | tail -1 | grep -q '"status":"error"'; then
    errors=$((errors + 1))
  fi
done
if [ "$errors" -ge 10 ]; then
  passed=$((passed + 1)); echo "ok: $errors of 40 runs with one particle meet an unpredicted reply"
else
  failed=$((failed + 1)); echo "FAIL: only $errors of 40 runs with one particle meet an unpredicted reply (expected about 20)"
fi
warned=0
for s in 1 2 3 4 5 6; do
  if "$PGOLOG" run programs/shipreject.pg --main savePaint --particles 1 --seed "$s" --truth fl=true 2>&1 >/dev/null | grep -q 'probability 0 under the initial belief'; then
    warned=$((warned + 1))
  fi
done
if [ "$warned" -eq 0 ]; then
  passed=$((passed + 1)); echo "ok: --truth fl=true is not called probability 0 under the prior"
else
  failed=$((failed + 1)); echo "FAIL: $warned of 6 runs warn that --truth fl=true has probability 0 under the initial belief (its prior is 0.3)"
fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]

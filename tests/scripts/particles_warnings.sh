#!/usr/bin/env bash
# PENDING (bug, minor): the particle degeneracy warning.
# 1. savePaint --particles 1000 --seed 4 --truth fl=true: replies ok (t=10)
#    then notok (t=20). The belief never has more than 3 configurations, so
#    it is never resampled and is exact (Bel(fl) after the ok is 3/73 =
#    0.041095890410958..., which JSON prints to all its digits); nothing
#    degenerates. Expected: no "particle filter degenerating"
#    warning. Actual: "reply(inspect,notok) was predicted by a fraction
#    0.037 of the particles (about 36 of 1000); consider more --particles"
#    (the count multiplies by N, not by the configurations present:
#    min(N, entries*N) is always N).
# 2. 200 equally likely places, N = 100: resampling keeps every other place,
#    5 of the 10 places that give yes; the warning should say "about 5 of
#    100". Actual: "about 4 of 100" (0.0499999... * 100 truncated).
#
#   bash tests/scripts/particles_warnings.sh.pending build/pgolog
set -u
PGOLOG=${1:?usage: particles_warnings.sh PATH/TO/pgolog}
export NO_COLOR=1 PGOLOG_HISTORY=
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
python3 - "$TMP" <<'PY'
import sys
d = sys.argv[1]
import shutil
shutil.copy("tests/data/look200.pg", f"{d}/look.pg")  # 200 places, yes in p1..p10
PY
passed=0 failed=0
out=$("$PGOLOG" run programs/shipreject.pg --main savePaint --particles 1000 --seed 4 --truth fl=true --watch fl --format json 2>"$TMP/err")
if printf '%s' "$out" | grep -q 'reply(inspect,ok)","bel":{"fl":0.041095890410958' && ! grep -q 'degenerating' "$TMP/err"; then
  passed=$((passed + 1)); echo "ok: exact (never resampled) belief: no degeneracy warning"
else
  failed=$((failed + 1)); echo "FAIL: belief never resampled, yet: $(cat "$TMP/err")"
fi
"$PGOLOG" run "$TMP/look.pg" --particles 100 --seed 1 --truth pos=p3 >/dev/null 2>"$TMP/err2"
if grep -q 'about 5 of 100' "$TMP/err2"; then
  passed=$((passed + 1)); echo "ok: warning counts 5 of 100 particles"
else
  failed=$((failed + 1)); echo "FAIL: expected 'about 5 of 100': $(cat "$TMP/err2")"
fi
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]

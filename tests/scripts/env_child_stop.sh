#!/usr/bin/env bash
# EXPECTED TO FAIL (kept out of CTest as .pending): "the child is stopped when
# the run ends" (issue 3, item 4). pgolog starts COMMAND as `/bin/sh -c
# COMMAND` and, at the end of a run, signals only that shell's pid; dash
# forks the command (it does not exec it), so an environment that does not
# exit by itself when its stdin closes outlives pgolog.
#
# Checks: an environment that lingers after stdin closes (scripted_env.py
# --linger, which writes its own pid) must be gone once pgolog has exited;
# likewise one that ignores SIGTERM (pgolog escalates to SIGKILL); and no
# process of the environment's command is left.
#
#   bash tests/scripts/env_child_stop.sh.pending build/pgolog
set -u
PGOLOG=${1:?usage: env_child_stop.sh PATH/TO/pgolog}
export NO_COLOR=1
TMP=$(mktemp -d)
passed=0
failed=0
cleanup() {
  for f in "$TMP"/*.pid; do
    [ -f "$f" ] && kill -9 "$(cat "$f")" 2>/dev/null
  done
  rm -rf "$TMP"
}
trap cleanup EXIT
ok() { passed=$((passed + 1)); echo "ok: $1"; }
bad() { failed=$((failed + 1)); echo "FAIL: $1"; }

# A wrapper that ignores SIGTERM, then runs the scripted environment.
cat > "$TMP/noterm.py" <<'PYEOF'
import signal, sys, runpy
signal.signal(signal.SIGTERM, signal.SIG_IGN)
sys.argv = ["scripted_env.py"] + sys.argv[1:]
runpy.run_path("tests/env/scripted_env.py", run_name="__main__")
PYEOF

for kind in linger noterm; do
  if [ $kind = linger ]; then cmd="python3 tests/env/scripted_env.py"; else cmd="python3 $TMP/noterm.py"; fi
  start=$(date +%s)
  timeout 30 "$PGOLOG" run programs/shipreject.pg --main savePaint --format json \
    --env "$cmd --replies inspect=notok --linger --pidfile $TMP/$kind.pid" >"$TMP/$kind.out" 2>"$TMP/$kind.err"
  rc=$?
  secs=$(( $(date +%s) - start ))
  if [ $rc -eq 0 ] && tail -1 "$TMP/$kind.out" | grep -q '"status":"final"'; then ok "$kind: run ends final"; else bad "$kind: run did not end final (rc $rc)"; fi
  if [ "$secs" -le 10 ]; then ok "$kind: pgolog returns within 10 s ($secs s)"; else bad "$kind: pgolog took $secs s"; fi
  pid=$(cat "$TMP/$kind.pid" 2>/dev/null)
  sleep 0.5
  # A killed process may linger as a zombie until PID 1 reaps it: that is stopped too.
  state=$(ps -o stat= -p "$pid" 2>/dev/null | tr -d ' ')
  if [ -n "$pid" ] && { ! kill -0 "$pid" 2>/dev/null || [ "${state#Z}" != "$state" ]; }; then
    ok "$kind: the environment (pid $pid) is stopped"
  else
    bad "$kind: the environment (pid $pid) is still running after pgolog exited"
  fi
done

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]

#!/usr/bin/env bash
# Interactive test of `pgolog repl` through a real terminal (tmux): the
# prompt, tab completion of a name, history recall with Up, a multi-line
# clause, Ctrl-C cancelling an input and a long projection, an error and the
# session surviving it, the history file, Ctrl-D leaving.
#
#   bash tests/scripts/repl_tty.sh build/pgolog
set -u
PGOLOG=${1:?usage: repl_tty.sh PATH/TO/pgolog}
PGOLOG=$(cd "$(dirname "$PGOLOG")" && pwd)/$(basename "$PGOLOG")
ROOT=$(cd "$(dirname "$0")/../.." && pwd)

if ! command -v tmux >/dev/null 2>&1; then
  echo "skipped: no tmux"
  exit 0
fi

TMP=$(mktemp -d)
SESSION="pgolog_repl_tty_$$"
export TMUX_TMPDIR="$TMP"  # a private tmux server
cleanup() {
  tmux kill-session -t "$SESSION" >/dev/null 2>&1
  tmux kill-server >/dev/null 2>&1
  rm -rf "$TMP"
}
trap cleanup EXIT

passed=0
failed=0
ok() { passed=$((passed + 1)); echo "ok: $1"; }
bad() {
  failed=$((failed + 1))
  echo "FAIL: $1"
  echo "--- screen:"
  tmux capture-pane -p -t "$SESSION" 2>/dev/null | sed '/^$/d'
  echo "---"
}

screen() { tmux capture-pane -p -t "$SESSION" 2>/dev/null; }

# wait_for TEXT [SECONDS]: polls the screen until it contains TEXT (fixed string).
wait_for() {
  local text=$1 limit=${2:-10} i=0
  while [ "$i" -lt $((limit * 20)) ]; do
    if screen | grep -qF -- "$text"; then return 0; fi
    sleep 0.05
    i=$((i + 1))
  done
  return 1
}

# count TEXT: how many screen lines contain TEXT.
count() { screen | grep -cF -- "$1"; }

# wait_count TEXT N [SECONDS]: until at least N lines contain TEXT.
wait_count() {
  local text=$1 n=$2 limit=${3:-10} i=0
  while [ "$i" -lt $((limit * 20)) ]; do
    if [ "$(count "$text")" -ge "$n" ]; then return 0; fi
    sleep 0.05
    i=$((i + 1))
  done
  return 1
}

check() {  # check NAME COMMAND...
  local name=$1
  shift
  if "$@"; then ok "$name"; else bad "$name"; fi
}

HIST="$TMP/history"
tmux new-session -d -s "$SESSION" -x 120 -y 40 -c "$ROOT" \
  "env HOME='$TMP' PGOLOG_HISTORY='$HIST' TERM=xterm '$PGOLOG' repl programs/shipreject.pg; echo REPL-EXITED-\$?; sleep 30"

check "banner and prompt" wait_for "pgolog>"
check "banner names the file" wait_for "repl on programs/shipreject.pg"

# Tab completion: 'inspecti' is a prefix of the fluent inspections only.
tmux send-keys -t "$SESSION" 'bel(inspecti' Tab
check "tab completes inspecti to inspections" wait_for "pgolog> bel(inspections"
tmux send-keys -t "$SESSION" ' >= 0).' Enter
check "completed input evaluates" wait_for "bel(inspections>=0) = 1"

# History recall: Up brings back the previous input.
tmux send-keys -t "$SESSION" 'bel(fl).' Enter
check "bel(fl) = 0.3" wait_for "bel(fl) = 0.3"
tmux send-keys -t "$SESSION" Up
check "Up recalls the previous input" wait_count "pgolog> bel(fl)." 2
tmux send-keys -t "$SESSION" Enter
check "recalled input runs again" wait_count "bel(fl) = 0.3" 2

# A multi-line clause: the continuation prompt, then accepted.
tmux send-keys -t "$SESSION" 'proc(p,' Enter
check "continuation prompt" wait_for "   ...>"
tmux send-keys -t "$SESSION" 'nil).' Enter
check "multi-line clause accepted" wait_for "defined procedure 'p/0'"

# An error, and the session surviving it (the belief unchanged).
tmux send-keys -t "$SESSION" 'observe(reply(inspect, ok)).' Enter
check "zero-probability observation is an error" wait_for "error: the observation 'reply(inspect,ok)' has probability 0"
check "error shows its input location" wait_for "<input 5>:1:9: error:"
tmux send-keys -t "$SESSION" 'bel(fl).' Enter
check "session survives the error" wait_count "bel(fl) = 0.3" 3

# Ctrl-C cancels the current (multi-line) input.
tmux send-keys -t "$SESSION" 'bel(pa' Enter
wait_for "   ...>" 5
tmux send-keys -t "$SESSION" 'garbage' C-c
sleep 0.2
tmux send-keys -t "$SESSION" 'bel(neg(fl)).' Enter
check "Ctrl-C cancels the input" wait_for "bel(neg(fl)) = 0.7"

# Ctrl-C cancels a projection that never ends, without leaving.
tmux send-keys -t "$SESSION" 'project(while(true, [prob(0.5, set(pa), clip(pa)), waitTime(1)])).' Enter
sleep 1
tmux send-keys -t "$SESSION" C-c
check "Ctrl-C interrupts a long projection" wait_for "interrupted"
tmux send-keys -t "$SESSION" 'bel(fl & fl).' Enter
check "session goes on after the interrupt" wait_for "bel(fl&fl) = 0.3"

# Ctrl-D leaves with exit code 0.
tmux send-keys -t "$SESSION" C-d
check "Ctrl-D leaves (exit 0)" wait_for "REPL-EXITED-0"

# The history file holds the inputs (libedit encodes spaces as \040).
check "history file written" grep -qF 'bel(fl).' "$HIST"
check "multi-line input stored as one entry" grep -qF 'proc(p,\040nil).' "$HIST"

# A new session recalls the last session's input with Up.
tmux kill-session -t "$SESSION" >/dev/null 2>&1
tmux new-session -d -s "$SESSION" -x 120 -y 40 -c "$ROOT" \
  "env HOME='$TMP' PGOLOG_HISTORY='$HIST' TERM=xterm '$PGOLOG' repl programs/shipreject.pg; echo REPL-EXITED-\$?; sleep 30"
wait_for "pgolog>" 10
tmux send-keys -t "$SESSION" Up
check "history survives the session" wait_for "pgolog> bel(fl & fl)."
tmux send-keys -t "$SESSION" C-u ':quit' Enter
check ":quit leaves" wait_for "REPL-EXITED-0"

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]

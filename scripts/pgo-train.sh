#!/usr/bin/env bash
# The training runs of a profile-guided build (scripts/build.sh, docs/architecture.md
# "Building"): what a user runs, at small sizes, with the
# instrumented pgolog given as $1. Each run's output is thrown away; a run
# that fails stops the build (an instrumented binary that cannot project the
# shipped examples is no binary to optimise from). About ten seconds.
set -euo pipefail
exe=$1
root=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
p() { "$exe" "$@" > /dev/null; }

# exact projection: the coin loop, counting heads, many objects (double and exact)
sed 's/start < 1000/start < 20000/' "$root/bench/coin.pg" > "$tmp/coin.pg"
sed -e 's/start < 1000/start < 300/' -e 's/heads = 500/heads = 150/' "$root/bench/coin_heads.pg" > "$tmp/heads.pg"
python3 - "$root/bench/widgets20.pg" "$tmp/widgets.pg" <<'EOF'
import sys
src = open(sys.argv[1]).read().splitlines()
keep = [l for l in src if not l.startswith("initially(") and not l.startswith("domain(widget")]
n = 8
keep.insert(0, "domain(widget, [" + ", ".join(f"w{i}" for i in range(1, n + 1)) + "]).")
keep += [f"initially(fl(w{i}), [0.3 : true, 0.7 : false])." for i in range(1, n + 1)]
open(sys.argv[2], "w").write("\n".join(keep) + "\n")
EOF
p project "$tmp/coin.pg" --stats
p project "$tmp/heads.pg" --stats
p project "$tmp/heads.pg" --exact
p project "$tmp/widgets.pg" --stats
p project "$tmp/widgets.pg" --exact
p project "$tmp/widgets.pg" --samples 2000 --seed 1
p project "$root/bench/speeds.pg"
p project "$root/bench/startup.pg"

# the shipped examples: closed loops, sampling, explanations, solve
for f in "$root"/programs/*.pg; do
  p check "$f"
  p project "$f" --horizon 60
done
p project "$root/programs/shipreject.pg" --main savePaint --stats
p project "$root/programs/shipreject.pg" --main savePaint --exact
p project "$root/programs/shipreject.pg" --main progEx --explain
p project "$root/programs/shipreject.pg" --main savePaint --samples 2000 --seed 1
p project "$root/programs/tiger.pg" --horizon 100 --stats
p project "$root/programs/tiger.pg" --samples 2000 --seed 3
p project "$root/programs/tiger_solve.pg" --main tigerPlan
p policy "$root/programs/tiger_solve.pg"

# online execution: belief update over a run
# (in a copy of the layout it includes ../programs/shipreject.pg from:
# nothing is written into the source tree)
mkdir -p "$tmp/bench" "$tmp/programs"
cp "$root/programs/shipreject.pg" "$tmp/programs/"
sed 's/inspections < 1000/inspections < 300/' "$root/bench/inspect_long.pg" > "$tmp/bench/inspect.pg"
p run "$tmp/bench/inspect.pg" --main longInspect --seed 1 --truth fl=false --format json
p run "$root/programs/shipreject.pg" --main savePaint --seed 1

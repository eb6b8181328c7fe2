#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan, build dir build-fuzz/)
# and runs each for SECONDS (default 60). Usage:
#   scripts/fuzz.sh [SECONDS-PER-TARGET] [TARGET...]
# Targets: fuzz_check fuzz_project fuzz_env_line fuzz_repl_input (default all).
# PGOLOG_FUZZ_RUNS=N: a campaign, each target until N executions (or
# SECONDS); PGOLOG_FUZZ_LOGS=DIR puts the logs there (default build-fuzz/);
# PGOLOG_FUZZ_NO_BUILD=1 skips the build; PGOLOG_FUZZ_MAX_LEN=N sets
# libFuzzer's -max_len (default 4096 bytes); PGOLOG_FUZZ_TIMEOUT=S its
# per-input -timeout (default 20 s of wall time: a niced campaign on a busy
# machine wants more, docs/fuzzing.md).
# The corpus grows in build-fuzz/corpus/TARGET across runs (seeded from
# programs/, tests/ and stdlib/); crashing inputs are written to
# build-fuzz/crashes/ and the script exits 1. See docs/fuzzing.md.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_check fuzz_project fuzz_env_line fuzz_repl_input)
dir=build-fuzz
# PGOLOG_FUZZ_NO_BUILD=1 runs the targets as they are built (a campaign
# resumed while the sources change under it; docs/fuzzing.md names the
# commit each campaign's binaries were built from).
if [ -z "${PGOLOG_FUZZ_NO_BUILD:-}" ]; then
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_COMPILER=clang++ "-DCMAKE_CXX_FLAGS=-O1" \
        -DPGOLOG_FUZZ=ON > /dev/null
  cmake --build "$dir" -j 2 --target "${targets[@]}"
fi

seed() {  # seed DIR: the .pg sources of the repository
  mkdir -p "$1"
  find programs tests stdlib -name '*.pg' -size -8k | while read -r f; do
    cp "$f" "$1/$(echo "$f" | tr '/' '_')"
  done
}
seed_env() {  # seed DIR: protocol lines (the first byte picks the chunk size)
  mkdir -p "$1"
  printf '%s\n' '{"type":"reply","id":"inspect","value":"ok"}' '{"type":"time","t":12.5}' > "$1/ok"
  printf '%s\n' '{"type":"time","t":18446744073709551615}' '{"type":"reply","id":"x","value":null}' > "$1/wide"
  printf '\x07%s\n\n%s' '{"type":"reply","id":"fork","value":true}' '{"type":"time","t":1e3}' > "$1/chunks"
}

# PGOLOG_FUZZ_SEED=N fixes libFuzzer's random seed (scripts/test.sh sets 1, so
# that CI replays the same mutation sequence on every run); unset, each run
# draws a new seed, which is what a campaign wants.
seedarg=()
[ -n "${PGOLOG_FUZZ_SEED:-}" ] && seedarg=(-seed="$PGOLOG_FUZZ_SEED")
logs=${PGOLOG_FUZZ_LOGS:-$dir}
mkdir -p "$logs"
# A fuzzing process keeps every input's source text and interned terms (the
# process-wide tables pgolog keeps for its diagnostics): a few KB an
# execution. So a campaign (PGOLOG_FUZZ_RUNS) runs in processes of at most
# PGOLOG_FUZZ_SEGMENT executions (default 100000), each resuming from the
# corpus the one before left, until it has RUNS executions or SECONDS pass.
runs=${PGOLOG_FUZZ_RUNS:-}
segment=${PGOLOG_FUZZ_SEGMENT:-100000}
failed=0
mkdir -p "$dir/crashes"
for t in "${targets[@]}"; do
  corpus="$dir/corpus/$t"
  seeds="$dir/seeds/$t"
  mkdir -p "$corpus"
  if [ ! -d "$seeds" ]; then
    if [ "$t" = fuzz_env_line ]; then seed_env "$seeds"; else seed "$seeds"; fi
  fi
  dict=()
  [ "$t" != fuzz_env_line ] && dict=(-dict=tests/fuzz/pgolog.dict)
  log="$logs/$t.log"
  : > "$log"
  total=0 procs=0 rc=0 t0=$(date +%s)
  while :; do
    left=$((secs - ($(date +%s) - t0)))
    [ "$left" -gt 0 ] || break
    runsarg=()
    if [ -n "$runs" ]; then
      want=$((runs - total))
      [ "$want" -gt 0 ] || break
      [ "$want" -gt "$segment" ] && want=$segment
      runsarg=(-runs="$want")
    fi
    procs=$((procs + 1))
    echo "=== process $procs: ${runsarg[*]:-} -max_total_time=$left" >> "$log"
    set +e
    ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "$dir/tests/fuzz/$t" -max_total_time="$left" -max_len="${PGOLOG_FUZZ_MAX_LEN:-4096}" -timeout="${PGOLOG_FUZZ_TIMEOUT:-20}" -rss_limit_mb=3072 -print_final_stats=1 \
      -artifact_prefix="$dir/crashes/$t-" "${seedarg[@]}" "${runsarg[@]}" "${dict[@]}" "$corpus" "$seeds" >> "$log" 2>&1
    rc=$?
    set -e
    got=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
    [ "$rc" -eq 0 ] && total=$((total + got))
    [ "$rc" -eq 0 ] && [ -n "$runs" ] || break
  done
  took=$(($(date +%s) - t0))
  files=$(find "$corpus" -type f | wc -l)
  if [ "$rc" -ne 0 ]; then
    failed=1
    echo "$t: FAILED (exit $rc) after $total executions in earlier processes; see $log and $dir/crashes/"
    grep -m5 -E 'ERROR|SUMMARY|runtime error|deadly signal' "$log" || true
  else
    echo "$t: $total executions in $took s ($procs processes), corpus $files files, no crash"
  fi
done
exit $failed

#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test: the Release build's
# whole suite, the libFuzzer targets for a short fixed time, then the fast
# tests again under AddressSanitizer + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)
scripts/build.sh release
(cd build && ctest --output-on-failure -j "$jobs")
if [ "${PGOLOG_SKIP_FUZZ:-0}" != 1 ]; then
  # each libFuzzer target for 15 s from a fixed seed; fails on any crash (docs/fuzzing.md)
  PGOLOG_FUZZ_SEED=1 scripts/fuzz.sh 15
fi
if [ "${PGOLOG_SKIP_ASAN:-0}" != 1 ]; then
  scripts/build.sh asan
  (cd build-asan && ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -j "$jobs" -L fast)
fi

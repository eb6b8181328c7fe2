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
  scripts/fuzz.sh 15  # each libFuzzer target for 15 s; fails on any crash (docs/fuzzing.md)
fi
if [ "${PGOLOG_SKIP_ASAN:-0}" != 1 ]; then
  scripts/build.sh asan
  (cd build-asan && ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -j "$jobs" -L fast)
fi

#!/usr/bin/env bash
# Configures and builds pgolog. Usage: scripts/build.sh [release|asan]
#
# release is profile-guided (GCC): an instrumented pgolog is built in
# build-pgo/ and run on scripts/pgo-train.sh's workloads (about ten
# seconds), then build/ is compiled with that profile. PGOLOG_PGO=0 builds
# build/ without it (a quicker edit-compile cycle; switching rebuilds
# build/ once).
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-release}
jobs=$(nproc 2>/dev/null || echo 2)
case "$kind" in
  release)
    dir=build
    flags=(-DCMAKE_BUILD_TYPE=Release)
    if [ "${PGOLOG_PGO:-1}" != 0 ] && ${CXX:-c++} --version 2>/dev/null | grep -q "Free Software Foundation"; then
      prof="$PWD/build-pgo/profile"
      cmake -S . -B build-pgo -G Ninja -DCMAKE_BUILD_TYPE=Release -DPGOLOG_PGO=generate "-DPGOLOG_PGO_DIR=$prof" > /dev/null
      cmake --build build-pgo -j "$jobs" --target pgolog
      rm -rf "$prof"
      echo "-- training the profile-guided build (scripts/pgo-train.sh)"
      if ! scripts/pgo-train.sh build-pgo/pgolog; then
        echo "scripts/build.sh: a training run of the profile-guided build failed (above);" >&2
        echo "  PGOLOG_PGO=0 scripts/build.sh release builds without a profile" >&2
        exit 1
      fi
      flags+=(-DPGOLOG_PGO=use "-DPGOLOG_PGO_DIR=$prof")
    else
      flags+=(-DPGOLOG_PGO=off)
    fi
    ;;
  asan) dir=build-asan; flags=(-DCMAKE_BUILD_TYPE=None "-DCMAKE_CXX_FLAGS=-O1" -DPGOLOG_SANITIZE=ON) ;;
  *) echo "usage: scripts/build.sh [release|asan]" >&2; exit 2 ;;
esac
cmake -S . -B "$dir" -G Ninja "${flags[@]}" > /dev/null
cmake --build "$dir" -j "$jobs"

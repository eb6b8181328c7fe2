#!/usr/bin/env bash
# The main job: install what is missing, build, and project the paper's plan
# ("inspect; if OK ship, else reject") in programs/shipreject.pg.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release
echo
echo "\$ build/pgolog project programs/shipreject.pg"
build/pgolog project programs/shipreject.pg

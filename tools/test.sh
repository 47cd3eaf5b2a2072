#!/usr/bin/env bash
# README command 2: install what is missing, build, run the whole test suite.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/tools/build.sh"
build=${GRANFLOW_BUILD_DIR:-$root/build}
cd "$build"
ctest --output-on-failure -j"${GRANFLOW_JOBS:-$(nproc)}" --timeout 600

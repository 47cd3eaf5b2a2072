#!/usr/bin/env bash
# Configures and builds granflow in ./build (or $GRANFLOW_BUILD_DIR).
# Extra cmake arguments: this script's own, and GRANFLOW_CMAKE_ARGS (split at
# spaces; .ci/run sets -DGRANFLOW_WERROR=ON there). Parallel jobs:
# GRANFLOW_JOBS, default all cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${GRANFLOW_BUILD_DIR:-$root/build}
bash "$root/tools/install-deps.sh"
read -r -a extra <<<"${GRANFLOW_CMAKE_ARGS:-}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${extra[@]}" "$@" >/dev/null
cmake --build "$build" -j"${GRANFLOW_JOBS:-$(nproc)}"

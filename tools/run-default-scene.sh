#!/usr/bin/env bash
# README command 1: install what is missing, build, run the default scene.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/tools/build.sh"
build=${GRANFLOW_BUILD_DIR:-$root/build}
out="$root/runs/fountain-$(date +%Y%m%d-%H%M%S)"
"$build/bin/granflow" run "$root/scenarios/examples/fountain.yaml" --output "$out"

#!/usr/bin/env bash
# README command 1: install what is missing, build, run the default scene:
# a small shaken bed with gas (scenarios/paper/air_55Hz_G11_small.yaml:
# 3,000 bronze and glass particles settled, then shaken in air at 55 Hz,
# Gamma = 11, for 0.4 s; about three minutes on one core), which prints its
# outcome line (where the bronze went), then draw its pictures
# (tools/render.py) and say where they went.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/tools/build.sh"
build=${GRANFLOW_BUILD_DIR:-$root/build}
out="$root/runs/air_55Hz_G11_small-$(date +%Y%m%d-%H%M%S)"
"$build/bin/granflow" run "$root/scenarios/paper/air_55Hz_G11_small.yaml" --output "$out"
/usr/bin/python3 "$root/tools/render.py" snapshots "$out" > /dev/null
/usr/bin/python3 "$root/tools/render.py" mixing "$out" > /dev/null
echo "pictures: $out/pictures"

#!/usr/bin/env bash
# Installs this granflow build into a temporary prefix, builds the example
# plugin in examples/out_of_tree_plugin with find_package(granflow), and runs
# its settling scene: the final velocity must match Stokes' terminal velocity.
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
cmake -S "$src" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log"
cmake --build "$work/build" -j2 >"$work/build.log"
test -f "$work/build/granflow_stokes_drag.so"
export GRANFLOW_PLUGIN_PATH="$work/build"
"$work/prefix/bin/granflow" plugins | grep -q "stokes_drag  \[drag\]"
"$work/prefix/bin/granflow" run --quiet --output "$work/run" "$src/settling.yaml"
# v_z = p_z / m with m = 2525 * 4/3 pi r^3; v_t = m g / (3 pi mu d).
awk -F, 'NR > 1 { pz = $6 } END {
  pi = 3.141592653589793; r = 55e-6; m = 2525 * 4 / 3 * pi * r^3
  vt = m * 9.81 / (3 * pi * 1.8e-5 * 2 * r); v = -pz / m
  rel = (v - vt) / vt; if (rel < 0) rel = -rel
  printf "settling velocity %.6f m/s, Stokes terminal velocity %.6f m/s, relative difference %.2e\n", v, vt, rel
  exit (rel < 1e-4 ? 0 : 1) }' "$work/run/series.csv"

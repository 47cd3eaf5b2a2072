#!/usr/bin/env bash
# Runs settling.yaml and checks the sphere's final velocity against Stokes'
# terminal velocity v_t = (m - rho_g V) g / (3 pi mu d), m = rho V, V = (4/3) pi r^3
# (rho_g = 1.2 kg/m^3: the buoyancy of the air, 5e-4 of the weight).
# Usage: check_settling.sh GRANFLOW SCENE OUTPUT_DIR
set -euo pipefail
granflow=$1 scene=$2 out=$3
rm -rf "$out"
"$granflow" run --quiet --output "$out" "$scene"
awk -F, 'NR > 1 { pz = $6 } END {
  pi = 3.141592653589793; r = 55e-6; rho = 2525; mu = 1.8e-5; g = 9.81
  V = 4 / 3 * pi * r^3; m = rho * V; vt = (m - 1.2 * V) * g / (3 * pi * mu * 2 * r); v = -pz / m
  rel = (v - vt) / vt; if (rel < 0) rel = -rel
  printf "settling velocity %.6f m/s, Stokes terminal velocity %.6f m/s, relative difference %.2e\n", v, vt, rel
  exit (rel < 1e-4 ? 0 : 1) }' "$out/series.csv"

#!/usr/bin/env bash
# Issue 14 item 4: the Gamma = 9 frequency series, 25 to 200 Hz in 25 Hz
# steps, with `granflow sweep`, at half the reference width
# (scenarios/paper/checks/scan_G9_half.yaml: 15,000 particles, 0-15 s; the
# half width gave the reference size's classification at 55 Hz Gamma 11 and
# 130 Hz Gamma 10, docs/validation.md). One point at a time on all cores
# (THREADS=N: on N threads), on an otherwise idle machine: about 1.1e11
# particle-steps a point, about an hour on 2 threads (125 Hz: 3,352 s at
# 3.27e7 particle-steps/s, 2026-12-24), about 8 hours for the eight.
# JOBS=2 THREADS=1: two points at once, one thread each, each at its
# 1-thread rate: about 1.2x the work an hour of one point on two threads
# (which give 1.68x one at 130 Hz, docs/performance.md), but each point
# takes longer (about 2.5 hours), more than a session on a machine that
# does not keep its files.
# Longer than a sitting, so: run again to continue (an unfinished point goes
# on from its last checkpoint in $OUT, default runs/scan_G9_half), and each
# finished point's small files go to docs/validation/results/scan_G9_half/
# (KEEP=DIR to change; `sweep --keep`): commit them, and a clone on another
# machine counts those points done and runs the rest. The phase diagram
# (Gamma against f, a marker per outcome) is $OUT/phase_diagram.svg, copied
# to the kept folder; tools/render.py phase draws it as a PNG.
#   bash bench/run_G9_series.sh
#   THREADS=2 bash bench/run_G9_series.sh
#   JOBS=2 THREADS=1 bash bench/run_G9_series.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${OUT:-$root/runs/scan_G9_half}
keep=${KEEP:-$root/docs/validation/results/scan_G9_half}
targs=()
if [ -n "${THREADS:-}" ]; then targs=(--threads "$THREADS"); fi
gf="${GRANFLOW_BUILD_DIR:-$root/build}/bin/granflow"
[ -x "$gf" ] || bash "$root/tools/build.sh" >/dev/null
exec "$gf" sweep "$root/scenarios/paper/checks/scan_G9_half.yaml" \
  --vary components.box.frequency=25,50,75,100,125,150,175,200 --jobs "${JOBS:-1}" "${targs[@]}" \
  --output "$out" --keep "$keep"

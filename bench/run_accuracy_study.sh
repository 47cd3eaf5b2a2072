#!/usr/bin/env bash
# The accuracy study of docs/accuracy.md (issue 15 item 2): the reference bed
# with gas (bench/accuracy_reference_bed.yaml, 30,000 particles, 0.1 s of
# shaking at 55 Hz, Gamma = 11) under `granflow study`, one study per
# numerical setting, each listing its most accurate value first:
#   stiffness   k_n = 2000, 200, 20 N/m, the step scaled to each (t_c/10 of a
#               glass pair) and the gas step kept at 2.5e-5 s (linked keys)
#   integrator  velocity Verlet, symplectic Euler
#   grid        25 x 128 gas cells (0.33 mm), 13 x 64 (0.65 mm)
#   gas_every   a gas step every 6, 12, 24 particle steps
#   small_stiffness  the three stiffnesses on the small bed of the README's
#               default scene (3,000 particles, 0.4 s): the end state
# Two lanes of one run each (1 thread a run), so a 2-core machine is full and
# every cost is one core's. Results: $OUT/<study>/study.md, .csv, .svg.
# Resumable: run it again and finished points are kept.
#   bash bench/run_accuracy_study.sh                # all four
#   STUDIES="integrator grid" bash bench/run_accuracy_study.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${OUT:-$root/runs/accuracy}
studies=${STUDIES:-stiffness integrator grid gas_every small_stiffness}
bash "$root/tools/build.sh" >/dev/null
bash "$root/bench/unpack_bed.sh" >/dev/null
gf="${GRANFLOW_BUILD_DIR:-$root/build}/bin/granflow"
scene="$root/bench/accuracy_reference_bed.yaml"
mkdir -p "$out"

study() {  # NAME VARY [SCENE] [more --vary ...]
  local name=$1 vary=$2 sc=${3:-$scene}
  shift 3 2>/dev/null || shift $#
  "$gf" study "$sc" --vary "$vary" "$@" --jobs 1 --threads 1 --output "$out/$name" > "$out/$name.log" 2>&1 &&
    echo "$name: $out/$name/study.md" || echo "$name: failed, see $out/$name.log"
}
# k_n with the step scaled to t_c/10 of a glass pair (dt = 2.08e-6 s at
# 20 N/m; 2.08e-6 x 12/38 at 200, the nearest to 2.08e-6/sqrt(10) that keeps
# the gas step 2.496e-5 s a whole number of steps; 2.08e-7 at 2000), and
# every rate in steps scaled with it, so that the series sample the same
# instants (480, 1520 and 4800 steps: 9.984e-4 s).
stiffness='components.contact.stiffness,simulation.time_step,components.gas.every,components.series.every,components.segregation.every=2000 N/m:2.08e-7 s:120:4800:4800,200 N/m:6.568421e-7 s:38:1520:1520,20 N/m:2.08e-6 s:12:480:480'
lane_a() {
  for s in $studies; do
    case $s in
      stiffness) study stiffness "$stiffness" ;;
    esac
  done
}
lane_b() {
  for s in $studies; do
    case $s in
      integrator) study integrator 'components.integrator.type=velocity_verlet,symplectic_euler' ;;
      grid) study grid 'components.gas.cells=[25, 1, 128],[13, 1, 64]' ;;
      gas_every) study gas_every 'components.gas.every=6,12,24' ;;
      # The end state (SPEC §2: the paper found the same at k_n = 20, 200 and
      # 2000 N/m): the small bed of the README's default scene, 0.4 s, settled
      # anew at each stiffness; its pictures and cycle outputs left out.
      small_stiffness) study small_stiffness "$stiffness" "$root/scenarios/paper/air_55Hz_G11_small.yaml" \
        --vary components.snapshots.enabled=false --vary components.cycle.enabled=false \
        --vary components.cycle_series.enabled=false --vary components.walls.enabled=false ;;
    esac
  done
}
lane_a &
lane_b
wait

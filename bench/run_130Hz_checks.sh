#!/usr/bin/env bash
# The checks issue 14 item 3 asks for where an outcome differs from the
# paper's, on the 130 Hz, Gamma = 10 half-width scene of docs/validation.md
# row 9 (scenarios/paper/checks/air_130Hz_G10_half.yaml: a bronze band high
# in the bed under a thin glass cap, classified "top", where the paper has a
# glass-bronze-glass sandwich). Each check changes one thing and runs to
# 10 s, when row 9's layers had formed:
#   time_step   dt 1.04e-6 s (half), every rate in steps doubled so that the
#               gas step (2.5e-5 s) and the outputs keep their instants
#   stiffness   k_n 200 N/m (SPEC §2: the paper found the same outcome at 20,
#               200 and 2000 N/m), dt 6.568421e-7 s (t_c/10 of a glass pair,
#               the gas step 38 particle steps, as bench/run_accuracy_study.sh)
#   grid_coarse 6 x 64 gas cells (0.69 x 0.66 mm, about 6 diameters)
#   grid_fine   24 x 256 gas cells (0.17 mm, about 1.5 diameters)
#   beetstra, di_felice   another drag closure in place of Ergun / Wen-Yu
#   box_tall    the lid at 59.4 mm instead of 39.6 mm, the gas grid grown to
#               188 cells of the same height
#   seed        the same scene from another random mixed bed (seed 2009 for
#               2008): the control, how far the layers of two runs differ
#               when only the chance of the initial bed does
#   seed_2010   a third random bed (seed 2010): the control's second sample
# Each is a `granflow sweep` of one point (linked keys), so running the script
# again continues an unfinished check from its checkpoint and keeps the
# finished ones; CHECKS picks some. One check at a time, on all cores
# (THREADS=N: on N threads): run it on an otherwise idle machine; or two
# at once, one thread each: on a 2-core machine each kept its 1-thread
# rate (2026-12-23: beetstra and di_felice together, 4,300 s each), about
# 1.2x the work an hour of one at a time on two threads (which give 1.68x
# one, docs/performance.md). Cost at
# 1.8e7 particle-steps/s on 2 threads (docs/validation.md row 9): about
# 1.2 hours a check, 2.3 for time_step and 3.7 for stiffness; about 13 in all.
# Results: $OUT/<check>/sweep.csv (outcome, mixing index, time to form), and
# for the layers: python3 tools/layers.py $OUT/<check>/<point> --from 8 --to 10
# A finished check's small files (sweep --keep) also go to
# docs/validation/results/checks_130Hz/<check>/ (KEEP=DIR: DIR/<check>):
# commit them, and a clone on another machine counts that check done.
#   bash bench/run_130Hz_checks.sh
#   CHECKS="grid_coarse box_tall" bash bench/run_130Hz_checks.sh
#   CHECKS=box_tall THREADS=1 bash bench/run_130Hz_checks.sh & CHECKS=time_step THREADS=1 bash bench/run_130Hz_checks.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${OUT:-$root/runs/checks_130Hz}
keep=${KEEP:-$root/docs/validation/results/checks_130Hz}
checks=${CHECKS:-grid_coarse box_tall beetstra di_felice seed time_step grid_fine stiffness seed_2010}
targs=()
if [ -n "${THREADS:-}" ]; then targs=(--threads "$THREADS"); fi
gf="${GRANFLOW_BUILD_DIR:-$root/build}/bin/granflow"
[ -x "$gf" ] || bash "$root/tools/build.sh" >/dev/null
scene="$root/scenarios/paper/checks/air_130Hz_G10_half.yaml"
mkdir -p "$out"

# The scene's rates in particle steps (its resolved file lists them): gas
# every 12, segregation and series every 2404, cycle and cycle_series every
# 240, snapshots every 24038, walls every 10, checkpoints every 48077.
rates='components.gas.every,components.segregation.every,components.series.every,components.cycle.every,components.cycle_series.every,components.snapshots.every,components.walls.every,simulation.checkpoint.every'
vary_for() {
  case $1 in
    time_step) echo "simulation.time_step,$rates=1.04e-6 s:24:4808:4808:480:480:48076:20:96154" ;;
    stiffness) echo "components.contact.stiffness,simulation.time_step,$rates=200 N/m:6.568421e-7 s:38:7613:7613:760:760:76120:32:152244" ;;
    grid_coarse) echo "components.gas.cells=[6, 1, 64]" ;;
    grid_fine) echo "components.gas.cells=[24, 1, 256]" ;;
    beetstra) echo "components.drag.type=beetstra" ;;
    di_felice) echo "components.drag.type=di_felice" ;;
    box_tall) echo "components.box.hi,components.gas.hi,components.gas.cells=[4.125 mm, 0.65 mm, 59.4 mm]:[4.125 mm, 0.65 mm, 60.72 mm]:[12, 1, 188]" ;;
    seed) echo "simulation.seed=2009" ;;
    seed_2010) echo "simulation.seed=2010" ;;
    *) echo "bench/run_130Hz_checks.sh: no check '$1' (grid_coarse box_tall beetstra di_felice seed time_step grid_fine stiffness seed_2010)" >&2
       return 1 ;;
  esac
}
for c in $checks; do
  vary=$(vary_for "$c")
  if "$gf" sweep "$scene" --vary "$vary" --vary simulation.end_time=10 --jobs 1 "${targs[@]}" \
      --output "$out/$c" --keep "$keep/$c" > "$out/$c.log" 2>&1; then
    echo "$c: $out/$c/sweep.csv"
  else
    echo "$c: failed, see $out/$c.log"
  fi
done

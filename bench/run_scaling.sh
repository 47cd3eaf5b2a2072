#!/usr/bin/env bash
# Cost against particle count (issue 3: neighbour search and the whole step
# linear in N): the reference bed's physics on beds of 10^3 to 10^6
# particles cut from or tiled from the shared settled bed (bench/scaling/
# make_bed.py), STEPS steps each (default 500). Prints, per N, the
# particle-steps per second, the time per particle-step, and the neighbour
# list's time per particle and build; linear cost means flat columns.
#   bash bench/run_scaling.sh                  # 1e3 .. 1e6, 1 thread
#   THREADS=2 COUNTS="1000 100000" bash bench/run_scaling.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
steps=${STEPS:-500}
threads=${THREADS:-1}
counts=${COUNTS:-"1000 3000 10000 30000 100000 300000 1000000"}
work=${WORK:-/tmp/granflow-scaling}
mkdir -p "$work"
bash "$root/tools/build.sh" >/dev/null
bed=$(bash "$root/bench/unpack_bed.sh")
end=$(python3 -c "print($steps * 2.08e-6)")
printf "%9s %10s %14s %14s %16s %14s %8s\n" particles steps "p-steps/s" "ns/p-step" "neigh ns/p-step" "ms/build" builds
for n in $counts; do
  read -r length got < <(python3 "$root/bench/scaling/make_bed.py" "$bed" "$n" "$work/bed_$n.data")
  sed -e "s|end_time: 0.0208 s.*|end_time: $end s|" \
      -e "s|file: ../build/bench/bed_settled.data|file: $work/bed_$n.data|" \
      -e "s|hi: \[8.25 mm, 0.65 mm, 12 mm\]|hi: [$length m, 0.65 mm, 12 mm]|" \
      -e "s|  seed: 1|  seed: 1\n  threads: $threads|" \
      -e "/series:/d" "$root/bench/reference_bed.yaml" > "$work/scene_$n.yaml"
  "$root/build/bin/granflow" run --quiet --overwrite --output "$work/out_$n" "$work/scene_$n.yaml" > "$work/log_$n.txt"
  python3 - "$work/out_$n/timing.txt" "$got" "$steps" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
n, steps = int(sys.argv[2]), int(sys.argv[3])
perf = re.search(r"in ([0-9.]+) s \(step loop\) = ([0-9.e+]+) particle-steps/s.*; (\d+) neighbour-list builds", text)
loop, pss, builds = float(perf.group(1)), float(perf.group(2)), int(perf.group(3))
neigh = float(re.search(r"^neighbour list\s+\(core\)\s+pre_force\s+\d+\s+([0-9.]+)", text, re.M).group(1))
print(f"{n:9d} {steps:10d} {pss:14.4g} {1e9 / pss:14.1f} {1e9 * neigh / (n * steps):16.1f} "
      f"{1e3 * neigh / max(builds, 1):14.2f} {builds:8d}")
PY
done

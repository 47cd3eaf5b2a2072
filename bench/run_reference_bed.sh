#!/usr/bin/env bash
# The reference-bed benchmark (issue 3): granflow on bench/reference_bed.yaml
# and, in the same run, LAMMPS and LIGGGHTS on the same particles
# (bench/peers/run_peers.sh). Prints particle-steps per second, peak memory,
# the ratios, and the mean bed height at the end (relative to the box floor)
# as a check that the codes ran the same physics.
#   bash bench/run_reference_bed.sh            # 10,000 steps
#   STEPS=2000 bash bench/run_reference_bed.sh # shorter
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
steps=${STEPS:-10000}
work=${WORK:-/tmp/granflow-bench}
mkdir -p "$work"
bash "$root/tools/build.sh" >/dev/null
bed=$(bash "$root/bench/unpack_bed.sh")
dt=2.08e-6
end=$(python3 -c "print($steps * $dt)")
scene="$work/reference_bed.yaml"
sed "s|end_time: 0.0208 s.*|end_time: $end s|; s|file: ../build/bench/bed_settled.data|file: $bed|" \
  "$root/bench/reference_bed.yaml" > "$scene"
results="$work/results.txt"
: > "$results"

for threads in ${GRANFLOW_THREADS:-1 2}; do
  /usr/bin/time -v "$root/build/bin/granflow" run --quiet --overwrite --threads "$threads" --output "$work/granflow-t$threads" "$scene" \
    > "$work/granflow-t$threads.log" 2> "$work/granflow-t$threads.time"
  perf=$(grep '^performance:' "$work/granflow-t$threads.log")
  pss=$(echo "$perf" | sed -E 's/.*= ([0-9.e+]+) particle-steps\/s.*/\1/')
  rss=$(grep 'Maximum resident set size' "$work/granflow-t$threads.time" | awk '{print $NF}')
  # Mean height relative to the floor, which is at A sin(w t + pi) at the end
  # (the phase of bench/reference_bed.yaml).
  zrel=$(python3 - "$work/granflow-t$threads/series.csv" "$end" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
last = rows[-1]
t = float(last["time"]); w = 2 * math.pi * 55; A = 11 * 9.81 / w**2
z = (7500 * float(last["mean_z_bronze"]) + 22500 * float(last["mean_z_glass"])) / 30000
print(f"{z - A * math.sin(w * t + math.pi):.6e}")
PY
)
  echo "code=granflow threads=$threads particles=30000 steps=$steps particle_steps_per_s=$pss peak_rss_kb=$rss mean_z_end=$zrel" | tee -a "$results"
done

if ! bash "$root/bench/peers/run_peers.sh" --steps "$steps" --work "$work/peers" > "$work/peers.log" 2>&1; then
  cat "$work/peers.log"
  exit 1
fi
tee -a "$results" < "$work/peers/peers.txt"

python3 - "$results" <<'PY'
import sys
rows = [dict(kv.split("=", 1) for kv in line.split() if "=" in kv) for line in open(sys.argv[1])]
ours = {r["threads"]: r for r in rows if r.get("code") == "granflow" and "particle_steps_per_s" in r}
for r in rows:
    if "peer" not in r or "particle_steps_per_s" not in r:
        continue
    gf = ours.get(r.get("procs"))
    if gf is None:
        continue
    ratio = float(gf["particle_steps_per_s"]) / float(r["particle_steps_per_s"])
    mem = float(gf["peak_rss_kb"]) / float(r["peak_rss_kb"]) if r.get("peak_rss_kb") else float("nan")
    print(f"granflow {gf['threads']} thread(s) / {r['peer']} {r['procs']} rank(s): speed x{ratio:.2f}, peak memory x{mem:.2f}")
PY

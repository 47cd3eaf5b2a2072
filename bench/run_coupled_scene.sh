#!/usr/bin/env bash
# The gas benchmark (issue 10): bench/coupled_scene.yaml with and without the
# gas, on 1 and 2 threads, in one run. Prints particle-steps per second, the
# cost of the coupled run over the particles alone, the shares of the gas
# solver and of the coupling (from the timing table), and peak memory.
#   bash bench/run_coupled_scene.sh            # 10,000 steps
#   STEPS=2400 bash bench/run_coupled_scene.sh # shorter
# The bed comes from the repository (bench/unpack_bed.sh; as
# bench/run_reference_bed.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
steps=${STEPS:-10000}
work=${WORK:-/tmp/granflow-bench-gas}
mkdir -p "$work"
bash "$root/tools/build.sh" >/dev/null
bed=$(bash "$root/bench/unpack_bed.sh")
end=$(python3 -c "print($steps * 2.08e-6)")
sed "s|end_time: 0.0208 s.*|end_time: $end s|; s|file: ../build/bench/bed_settled.data|file: $bed|" \
  "$root/bench/coupled_scene.yaml" > "$work/with_gas.yaml"
# Without gas: the same file less the gas solver's block and the closure.
python3 - "$work/with_gas.yaml" "$work/no_gas.yaml" <<'PY'
import sys
out, skip = [], False
for line in open(sys.argv[1]):
    if line.startswith("  gas:") or line.startswith("  drag:"):
        skip = line.startswith("  gas:")
        continue
    if skip and line.startswith("    "):
        continue
    skip = False
    out.append(line)
open(sys.argv[2], "w").writelines(out)
PY
for threads in ${GRANFLOW_THREADS:-1 2}; do
  for scene in no_gas with_gas; do
    out="$work/$scene-t$threads"
    /usr/bin/time -v "$root/build/bin/granflow" run --quiet --overwrite --threads "$threads" --output "$out" \
      "$work/$scene.yaml" > "$out.log" 2> "$out.time"
    pss=$(grep '^performance:' "$out.log" | sed -E 's/.*= ([0-9.e+]+) particle-steps\/s.*/\1/')
    rss=$(grep 'Maximum resident set size' "$out.time" | awk '{print $NF}')
    shares=$(python3 - "$out/timing.txt" <<'PY'
import sys
gas = coupling = 0.0
for line in open(sys.argv[1]):
    f = line.split()
    if len(f) < 6 or not f[-1].replace(".", "").isdigit():
        continue
    if "compressible_gas" in line and "gas_step" in line:
        gas += float(f[-1])
    if line.startswith("gas coupling"):
        coupling += float(f[-1])
print(f"gas_solver_share={gas:.2f}% coupling_share={coupling:.2f}%")
PY
)
    echo "scene=$scene threads=$threads steps=$steps particle_steps_per_s=$pss peak_rss_kb=$rss $shares" | tee -a "$work/results.txt"
  done
done
python3 - "$work/results.txt" "$steps" <<'PY'
import sys
rows = [dict(kv.split("=", 1) for kv in l.split()) for l in open(sys.argv[1]) if l.strip()]
rows = [r for r in rows if r["steps"] == sys.argv[2]]
for t in sorted({r["threads"] for r in rows}):
    a = [r for r in rows if r["threads"] == t and r["scene"] == "no_gas"][-1]
    b = [r for r in rows if r["threads"] == t and r["scene"] == "with_gas"][-1]
    cost = float(a["particle_steps_per_s"]) / float(b["particle_steps_per_s"])
    mem = (float(b["peak_rss_kb"]) - float(a["peak_rss_kb"])) / 1024
    print(f"{t} thread(s): the coupled run costs x{cost:.3f} the particles alone (target <= 1.3); "
          f"gas adds {mem:.1f} MB peak memory; {b['gas_solver_share']} gas solver, {b['coupling_share']} coupling")
PY

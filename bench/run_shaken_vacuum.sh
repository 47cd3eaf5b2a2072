#!/usr/bin/env bash
# The shaken vacuum benchmark (issue 11): bench/shaken_vacuum.yaml (the
# reference bed shaken at 55 Hz, Gamma = 11 in vacuum, 0.3 s) under three
# rebuild rules, on 2 and 1 threads, in one run: "classic" (skin_growth 1,
# max_out_of_skin 0: fixed skins, rebuilt as soon as a particle is out of
# its skin; the rule when issue 11 was filed), "adaptive" (adaptive skins,
# max_out_of_skin 0) and "default" (adaptive skins, and the list kept while
# the few particles out of their skins touch no unlisted particle). Prints
# the step loop's rate, the neighbour builds, the steps the check kept the
# list, the neighbour list's and the contact forces' time, and the mixing
# index at the end, then the ratios to "classic".
#   bash bench/run_shaken_vacuum.sh
#   END=0.1 GRANFLOW_THREADS=2 bash bench/run_shaken_vacuum.sh   # shorter
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
end=${END:-0.3}
work=${WORK:-/tmp/granflow-bench-vacuum}
mkdir -p "$work"
bash "$root/tools/build.sh" >/dev/null
bed=$(bash "$root/bench/unpack_bed.sh")
sed "s|end_time: 0.3 s|end_time: $end s|; s|file: ../build/bench/bed_settled.data|file: $bed|" \
  "$root/bench/shaken_vacuum.yaml" > "$work/shaken_vacuum.yaml"
: > "$work/results.txt"
for threads in ${GRANFLOW_THREADS:-2 1}; do
  for rule in classic adaptive default; do
    out="$work/$rule-t$threads"
    case $rule in
      classic) settings=(--set components.contact.skin_growth=1 --set components.contact.max_out_of_skin=0) ;;
      adaptive) settings=(--set components.contact.max_out_of_skin=0) ;;
      default) settings=() ;;
    esac
    "$root/build/bin/granflow" run --quiet --overwrite --threads "$threads" --output "$out" "${settings[@]}" \
      "$work/shaken_vacuum.yaml" > "$out.log"
    python3 - "$out" "$rule" "$threads" "$end" >> "$work/results.txt" <<'PY'
import csv, re, sys
out, rule, threads, end = sys.argv[1:]
perf = re.search(r"x (\d+) steps in ([0-9.]+) s \(step loop\) = ([0-9.e+]+) particle-steps/s.*?; (\d+) neighbour-list builds \((\d+) steps kept",
                 open(out + ".log").read())
def seconds(row, stage):  # the row's total [s] in the run's table (the first table of timing.txt)
    for line in open(out + "/timing.txt"):
        if line.startswith(row) and stage in line.split():
            return float(line.split()[-3])
    return float("nan")
rows = list(csv.DictReader(open(out + "/series.csv")))
print(f"rule={rule} threads={threads} end={end} particle_steps_per_s={perf.group(3)} "
      f"step_loop_s={perf.group(2)} builds={perf.group(4)} kept={perf.group(5)} neighbour_list_s={seconds('neighbour list', 'pre_force')} "
      f"contact_s={seconds('contact ', 'force')} lacey={float(rows[-1]['segregation.mixing_index']):.3f}")
PY
    tail -1 "$work/results.txt"
  done
done
python3 - "$work/results.txt" <<'PY'
import sys
rows = [dict(kv.split("=", 1) for kv in l.split()) for l in open(sys.argv[1]) if l.strip()]
for t in sorted({r["threads"] for r in rows}):
    a = [r for r in rows if r["threads"] == t and r["rule"] == "classic"][-1]
    for rule in ("adaptive", "default"):
        b = [r for r in rows if r["threads"] == t and r["rule"] == rule][-1]
        print(f"{t} thread(s), {rule}: x{float(b['particle_steps_per_s']) / float(a['particle_steps_per_s']):.2f} "
              f"the classic rule's rate; builds {a['builds']} -> {b['builds']} ({b['kept']} steps kept by the check); "
              f"neighbour list {a['neighbour_list_s']} -> {b['neighbour_list_s']} s, contact forces {a['contact_s']} -> "
              f"{b['contact_s']} s; mixing index {a['lacey']} / {b['lacey']}")
PY

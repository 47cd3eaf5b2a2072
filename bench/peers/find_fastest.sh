#!/usr/bin/env bash
# Each peer's fastest configuration for the same physics (issue 11: compare
# against each peer at its best). For every peer and process count it runs
# the benchmark problem with make_inputs.py's defaults and with one setting
# changed at a time, settings that change the speed but not the physics:
#   newton off                      LAMMPS, 2 ranks (LIGGGHTS needs off always)
#   atom_modify sort 0 0 / 100 0    no spatial sort / sort every 100 steps
#                                   (default: every 1000 steps)
#   skin 10 / 40 / 60 / 80 um       (default 20 um; lists are checked every
#                                   step, so any skin gives the same contacts)
#   neighbor multi                  LAMMPS (polydisperse bins)
# then once more with every change that was faster than the defaults,
# together. Neither Debian build has an OpenMP package (`lmp -h`: no OPENMP
# among the installed packages, no /omp granular styles; LIGGGHTS 3.8.0
# has none), so 2 processes are 2 MPI ranks.
# Writes WORK/search.txt (every run, with config=) and WORK/fastest.conf
# (the fastest run per peer and process count, in run_peers.sh's --config
# format); copy that to bench/peers/fastest.conf to make it the default.
#   bash bench/peers/find_fastest.sh                 # about 30 min here
#   STEPS=3000 PEERS=lammps SKINS="40e-6" bash bench/peers/find_fastest.sh
#   bash bench/peers/find_fastest.sh --summary       # fastest.conf again from search.txt
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
WORK="${WORK:-/tmp/granflow-peer-search}"
STEPS="${STEPS:-10000}"
PEERS="${PEERS:-lammps liggghts}"
PROCS="${PROCS:-1 2}"
SKINS="${SKINS:-10e-6 40e-6 60e-6 80e-6}"
mkdir -p "$WORK"

variants() {  # peer procs: one variant per line, its flags separated by '|'
  echo ""
  if [ "$1" = lammps ] && [ "$2" -gt 1 ]; then echo "--newton|off"; fi
  echo "--sort|0 0"
  echo "--sort|100 0"
  for s in $SKINS; do echo "--skin|$s"; done
  if [ "$1" = lammps ]; then echo "--neigh|multi"; fi
}
run_variant() {  # peer procs variant
  local flags=() k=0
  if [ -n "$3" ]; then IFS='|' read -r -a flags <<< "$3"; fi
  k=$(wc -l < "$WORK/search.txt")  # (mpirun reads stdin: the runs get /dev/null, not the list of variants)
  bash "$HERE/run_peers.sh" --config none --peers "$1" --procs "$2" --steps "$STEPS" \
    --work "$WORK/run$k" -- "${flags[@]}" < /dev/null 2>> "$WORK/search.log" | grep '^peer=' | tee -a "$WORK/search.txt"
}
rate() { sed -n 's/.*particle_steps_per_s=\([^ ]*\).*/\1/p' <<< "$1"; }

summary_only=0
if [ "${1:-}" = --summary ]; then summary_only=1; else : > "$WORK/search.txt"; fi
for peer in $PEERS; do
  [ "$summary_only" = 1 ] && break
  for np in $PROCS; do
    base=""
    better=()
    while IFS= read -r v; do
      line=$(run_variant "$peer" "$np" "$v")
      if [ -z "$v" ]; then base=$(rate "$line"); continue; fi
      r=$(rate "$line")
      # kept for the combined run when more than 3% faster than the defaults
      if [ -n "$r" ] && [ -n "$base" ] && python3 -c "import sys; sys.exit(0 if $r > 1.03 * $base else 1)"; then
        better+=("$r $v")
      fi
    done < <(variants "$peer" "$np")
    # one value per setting (the faster one where two of a kind were faster)
    if [ ${#better[@]} -gt 1 ]; then
      combined=$(printf '%s\n' "${better[@]}" | sort -g -r | awk '{r=$1; sub(/^[^ ]* /, ""); split($0, f, "|");
        if (!(f[1] in seen)) { seen[f[1]]=1; out = out (out=="" ? "" : "|") $0 } } END {print out}')
      run_variant "$peer" "$np" "$combined" > /dev/null
    fi
  done
done

# The fastest run per (peer, procs), as run_peers.sh --config lines.
python3 - "$WORK/search.txt" > "$WORK/fastest.conf" <<'PY'
import shlex, sys
best = {}
for line in open(sys.argv[1]):
    kv = dict(w.split("=", 1) for w in line.split() if "=" in w)
    if "particle_steps_per_s" not in kv:
        continue
    key = (kv["peer"], kv["procs"])
    if key not in best or float(kv["particle_steps_per_s"]) > float(best[key]["particle_steps_per_s"]):
        best[key] = kv
print("# peer procs make_inputs.py flags  (bench/peers/find_fastest.sh; particle-steps/s of that run)")
for (peer, procs), kv in best.items():
    cfg = kv.get("config", "defaults")
    flags = [] if cfg == "defaults" else [f.replace("_", " ") for f in cfg.split(",")]
    print(f"{peer} {procs} {' '.join(shlex.quote(f) for f in flags)}  # {kv['particle_steps_per_s']}")
PY
cat "$WORK/fastest.conf"

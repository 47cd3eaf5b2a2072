#!/usr/bin/env bash
# Peer half of the granflow particle benchmark: run the shared settled bed in LAMMPS
# and LIGGGHTS (Debian packages) on 1 and 2 MPI ranks, and report particle-steps per
# second, peak RSS and the mean bed height at the end. See README.md next to this file.
#
# Usage: bench/peers/run_peers.sh [--work DIR] [--steps N] [--procs "1 2"]
#                                 [--peers "lammps liggghts"] [--repeats N] [--quiet-wait S]
#                                 [--config FILE|none] [-- make_inputs.py flags]
# Environment variables WORK, STEPS, PROCS, PEERS, REPEATS, QUIET_WAIT, CONFIG give the same defaults.
# --config FILE: each peer's fastest settings per process count (default: fastest.conf next
# to this file, written from bench/peers/find_fastest.sh's search); lines "peer procs
# make_inputs.py flags"; none: every run with make_inputs.py's defaults. The flags after --
# come after the file's, so they win.
# --quiet-wait S: before each run wait up to S seconds until the machine is idle (all CPUs
# together under 15% busy over 2 s), so that other jobs do not steal cores from the timing.
#
# Output: one line per (peer, procs) on stdout and in WORK/peers.txt, e.g.
#   peer=lammps procs=1 particles=30000 steps=10000 loop_s=... particle_steps_per_s=...
#   peak_rss_kb=... peak_rss_kb_per_rank=... neigh_pct=... cpu_pct=... mean_z_end=... ...
# With --repeats N > 1 every repeat goes to WORK/peers_all.txt and peers.txt keeps the
# fastest repeat of each (peer, procs). Logs of each run stay in WORK/<peer>-np<P>-r<k>/.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
WORK="${WORK:-/tmp/granflow-peers}"
STEPS="${STEPS:-10000}"
PROCS="${PROCS:-1 2}"
PEERS="${PEERS:-lammps liggghts}"
REPEATS="${REPEATS:-1}"
QUIET_WAIT="${QUIET_WAIT:-0}"
CONFIG="${CONFIG:-$HERE/fastest.conf}"
EXTRA=()
while [ $# -gt 0 ]; do
  case "$1" in
    --work) WORK="$2"; shift 2 ;;
    --steps) STEPS="$2"; shift 2 ;;
    --procs) PROCS="$2"; shift 2 ;;
    --peers) PEERS="$2"; shift 2 ;;
    --repeats) REPEATS="$2"; shift 2 ;;
    --quiet-wait) QUIET_WAIT="$2"; shift 2 ;;
    --config) CONFIG="$2"; shift 2 ;;
    --) shift; EXTRA=("$@"); break ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "run_peers.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done

log() { echo "run_peers: $*" >&2; }
if [ "$CONFIG" != none ] && [ ! -f "$CONFIG" ]; then
  echo "run_peers.sh: no config file $CONFIG (--config none runs make_inputs.py's defaults)" >&2
  exit 2
fi

# percent of all CPU time that was busy over the next $1 seconds (from /proc/stat)
busy_pct() {
  local a b
  a=$(awk '/^cpu /{print $2+$3+$4+$7+$8+$9, $2+$3+$4+$5+$6+$7+$8+$9}' /proc/stat)
  sleep "$1"
  b=$(awk '/^cpu /{print $2+$3+$4+$7+$8+$9, $2+$3+$4+$5+$6+$7+$8+$9}' /proc/stat)
  echo "$a $b" | awk '{d=$4-$2; printf "%d\n", (d>0 ? 100*($3-$1)/d : 0)}'
}
wait_quiet() {  # echoes the busy percentage seen last
  local t0=$SECONDS b
  b=$(busy_pct 2)
  while [ "$b" -ge 15 ] && [ $((SECONDS - t0)) -lt "$QUIET_WAIT" ]; do
    sleep 3; b=$(busy_pct 2)
  done
  echo "$b"
}

# --- 1. peers installed? (Debian 12: lammps 20220106 = "29 Sep 2021 Update 2", liggghts 3.8.0)
need=()
command -v lmp >/dev/null 2>&1 || need+=(lammps)
command -v liggghts >/dev/null 2>&1 || need+=(liggghts)
[ -x /usr/bin/time ] || need+=(time)
if [ ${#need[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "run_peers.sh: missing ${need[*]}; run as root or: apt-get install lammps liggghts time" >&2
    exit 1
  fi
  log "installing ${need[*]} (apt-get)"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >&2
fi
declare -A EXE=([lammps]=lmp [liggghts]=liggghts)

# MPI: both Debian binaries link Open MPI (libmpi.so.40); mpirun comes with mpi-default-bin.
MPIRUN=()
mpi_ok=1
command -v mpirun >/dev/null 2>&1 || mpi_ok=0
for p in $PEERS; do
  # (no grep -q here: with pipefail, an early grep exit can SIGPIPE ldd and fail the test)
  ldd "$(command -v "${EXE[$p]}")" | grep 'libmpi' >/dev/null || { mpi_ok=0; log "${EXE[$p]} is not linked against MPI"; }
done
if [ $mpi_ok = 1 ]; then
  MPIRUN=(mpirun)
  [ "$(id -u)" -eq 0 ] && MPIRUN+=(--allow-run-as-root)
fi
NCORES=$(nproc)
export OMP_NUM_THREADS=1   # the Debian LAMMPS is built with OpenMP; keep one thread per rank

# --- 2. inputs
mkdir -p "$WORK"
bash "$HERE/../unpack_bed.sh" >/dev/null
# (each run writes its own inputs with its settings, in run_one; these give the fixture
# and its particle count)
python3 "$HERE/make_inputs.py" --out "$WORK" --steps "$STEPS" "${EXTRA[@]}" >&2
NPART=$(awk '/ atoms$/ {print $1; exit}' "$(sed -n 's/^variable fixture *string *\([^ ]*\).*/\1/p' "$WORK/in.lammps")")

ALL="$WORK/peers_all.txt"
: > "$ALL"

# The settings of one (peer, procs) from the config file, one flag per line.
config_flags() {  # peer procs
  [ "$CONFIG" = none ] && return 0
  python3 - "$CONFIG" "$1" "$2" <<'PY'
import shlex, sys
for line in open(sys.argv[1]):
    w = shlex.split(line.split("#")[0])
    if len(w) >= 2 and w[0] == sys.argv[2] and w[1] == sys.argv[3]:
        print("\n".join(w[2:]))
PY
}

# --- 3. one run: prints its result line
run_one() {  # peer procs rep
  local peer=$1 np=$2 rep=$3
  local exe=${EXE[$peer]} d="$WORK/$peer-np$np-r$rep"
  rm -rf "$d"; mkdir -p "$d"
  local flags=() tag
  mapfile -t flags < <(config_flags "$peer" "$np")
  flags+=("${EXTRA[@]}")
  python3 "$HERE/make_inputs.py" --out "$d" --steps "$STEPS" "${flags[@]}" >/dev/null
  # the settings as one word for the result line: flags joined by ',', spaces as '_'
  tag=$(printf '%s\n' "${flags[@]}" | sed 's/ /_/g' | paste -sd, -)
  local load; load=$(wait_quiet)
  local rc=0 s0 s1 t0 t1
  s0=$(awk '/^cpu /{print $2+$3+$4+$7+$8+$9}' /proc/stat); t0=$(date +%s.%N)
  if [ "$np" -eq 1 ]; then
    # one process, started directly (Open MPI singleton), no mpirun
    ( cd "$d" && /usr/bin/time -v -o rss.0 "$exe" -in "in.$peer" -log log.txt >out.txt 2>err.txt ) || rc=$?
  else
    if [ $mpi_ok = 0 ]; then
      echo "peer=$peer procs=$np status=skipped reason=mpi_not_available"
      return 0
    fi
    local extra=()
    [ "$np" -gt "$NCORES" ] && extra=(--oversubscribe)
    # /usr/bin/time wraps each rank so that every rank's own peak RSS is recorded
    ( cd "$d" && "${MPIRUN[@]}" "${extra[@]}" -np "$np" \
        sh -c 'exec /usr/bin/time -v -o "rss.$OMPI_COMM_WORLD_RANK" "$@"' sh \
        "$exe" -in "in.$peer" -log log.txt >out.txt 2>err.txt ) || rc=$?
  fi
  s1=$(awk '/^cpu /{print $2+$3+$4+$7+$8+$9}' /proc/stat); t1=$(date +%s.%N)
  if [ $rc -ne 0 ] || ! grep -q '^Loop time of' "$d/out.txt"; then
    echo "peer=$peer procs=$np status=failed rc=$rc log=$d/out.txt"
    tail -5 "$d/out.txt" "$d/err.txt" >&2 || true
    return 0
  fi
  local rss_list rss_sum cpu
  rss_list=$(for f in "$d"/rss.*; do awk -F': ' '/Maximum resident set size/ {print $2}' "$f"; done | paste -sd, -)
  rss_sum=$(echo "$rss_list" | tr ',' '\n' | awk '{s+=$1} END {print s}')
  cpu=$(for f in "$d"/rss.*; do awk -F': ' '/Percent of CPU/ {sub("%","",$2); print $2}' "$f"; done | paste -sd, -)
  # CPU that other processes used while this run ran, in % of one core: all busy CPU
  # time on the machine (/proc/stat) minus this run's own user+system time
  local own others
  own=$(cat "$d"/rss.* | awk -F': ' '/User time|System time/ {s+=$2} END {print s}')
  others=$(awk -v a="$s0" -v b="$s1" -v t0="$t0" -v t1="$t1" -v own="$own" -v hz="$(getconf CLK_TCK)" \
    'BEGIN { o=100*((b-a)/hz-own)/(t1-t0); if (o<0) o=0; printf "%.0f", o }')
  awk -v peer="$peer" -v np="$np" -v npart="$NPART" -v rss="$rss_sum" -v rssl="$rss_list" \
      -v cpu="$cpu" -v load="$load" -v rep="$rep" -v others="$others" -v config="${tag:-defaults}" '
    /^Loop time of/ { loop=$4; steps=$9; atoms=$12 }
    /^Neigh +\|/ { neigh=$NF }                                    # LAMMPS breakdown table
    /^Neigh time \(%\)/ { neigh=$NF; gsub(/[()]/, "", neigh) }    # LIGGGHTS breakdown
    /^LIGGGHTS \(Version/ { ver=$4; sub(/,$/, "", ver) }
    /^LAMMPS \(/ { ver=$0; sub(/^LAMMPS \(/, "", ver); sub(/\).*$/, "", ver); gsub(/ /, "", ver) }
    /^Neighbor list builds/ { builds=$NF }
    /^Dangerous builds/ { dang=$NF }
    /^GRANFLOW_PEER/ { for (i=2;i<=NF;i++) { split($i,kv,"="); v[kv[1]]=kv[2] } }
    END {
      printf "peer=%s procs=%d particles=%d steps=%d loop_s=%.4f particle_steps_per_s=%.4g peak_rss_kb=%d peak_rss_kb_per_rank=%s neigh_pct=%s neigh_builds=%s dangerous_builds=%s cpu_pct=%s busy_before_pct=%s others_cpu_pct=%s mean_z_end=%s atoms_end=%s version=%s rep=%d config=%s\n", \
        peer, np, npart, steps, loop, npart*steps/loop, rss, rssl, neigh, builds, dang, cpu, load, others, v["mean_z_end"], v["atoms_end"], ver, rep, config
    }' "$d/out.txt"
}

log "work folder $WORK, $NPART particles, $STEPS steps, procs: $PROCS, peers: $PEERS, repeats: $REPEATS, cores: $NCORES, quiet-wait: ${QUIET_WAIT}s"
[ $mpi_ok = 1 ] || log "MPI NOT AVAILABLE: runs with more than 1 process are skipped"
for rep in $(seq 1 "$REPEATS"); do
  for peer in $PEERS; do
    for np in $PROCS; do
      log "running $peer on $np process(es), repeat $rep"
      run_one "$peer" "$np" "$rep" | tee -a "$ALL" >&2
    done
  done
done

# --- 4. results: fastest repeat per (peer, procs), in run order
awk '
  { key=""; ok=0; for (i=1;i<=NF;i++) { split($i,kv,"=");
      if (kv[1]=="peer"||kv[1]=="procs") key=key $i " ";
      if (kv[1]=="loop_s") { t=kv[2]+0; ok=1 } } 
    if (!(key in best)) { order[++n]=key; best[key]=$0; bt[key]=(ok?t:1e300) }
    else if (ok && t < bt[key]) { best[key]=$0; bt[key]=t } }
  END { for (i=1;i<=n;i++) print best[order[i]] }' "$ALL" > "$WORK/peers.txt"
cat "$WORK/peers.txt"
log "results in $WORK/peers.txt (all repeats: $ALL)"

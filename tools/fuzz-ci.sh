#!/usr/bin/env bash
# CI's fuzzing (.ci/run): every fuzz target of tools/fuzz.sh for SECONDS each
# (default 60), one after the other, from its committed seeds. Any crash,
# sanitizer report, hang or allocation over the target's bound fails it.
#   bash tools/fuzz-ci.sh 60
set -euo pipefail
seconds=${1:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
for target in scenario checkpoint checkpoint_dataset lammps_data particle_list; do
  echo "fuzz: $target for $seconds s"
  bash "$root/tools/fuzz.sh" "$target" "$seconds" 2>&1 | tail -n 40
done

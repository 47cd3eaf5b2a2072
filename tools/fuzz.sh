#!/usr/bin/env bash
# Fuzzes one target for SECONDS (default 600) with libFuzzer, AddressSanitizer
# and UndefinedBehaviorSanitizer (docs/fuzzing.md: what each target covers,
# its seeds and its bounds):
#   bash tools/fuzz.sh scenario 600            # the scenario loader
#   bash tools/fuzz.sh checkpoint 600          # checkpoints mutated byte by byte, then restarted from
#   bash tools/fuzz.sh checkpoint_dataset 600  # checkpoints changed dataset by dataset, then restarted from
#   bash tools/fuzz.sh lammps_data 600         # the lammps_data insertion's data file
#   bash tools/fuzz.sh particle_list 600       # the particle_list insertion's list
# Builds build-fuzz/ with clang (GRANFLOW_FUZZ_BUILD_DIR, GRANFLOW_JOBS).
# Exits non-zero on any crash, sanitizer report, leak, hang (10 s), single
# allocation over the target's bound (-malloc_limit_mb) or resident memory
# over 2 GiB (-rss_limit_mb); the input is left in build-fuzz/artifacts/TARGET/,
# the grown corpus in build-fuzz/corpus/TARGET/.
set -euo pipefail
usage="usage: bash tools/fuzz.sh TARGET [SECONDS]; TARGET: scenario, checkpoint, checkpoint_dataset, lammps_data, particle_list"
target=${1:?$usage}
seconds=${2:-600}
# Per target: the longest input, and the largest single allocation [MiB]. The
# readers' inputs are at most max_len bytes and what they allocate is bounded
# by the input's size, so anything near the bound is a count that was
# believed; a scene may ask for more (a few thousand particles, a grid).
case $target in
  scenario) max_len=8192 malloc_mb=2048 ;;
  checkpoint) max_len=131072 malloc_mb=64 ;;
  checkpoint_dataset) max_len=4096 malloc_mb=64 ;;
  lammps_data) max_len=16384 malloc_mb=64 ;;
  particle_list) max_len=8192 malloc_mb=64 ;;
  *) echo "$usage" >&2; exit 2 ;;
esac
root=$(cd "$(dirname "$0")/.." && pwd)
build=${GRANFLOW_FUZZ_BUILD_DIR:-$root/build-fuzz}
bash "$root/tools/install-deps.sh"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGRANFLOW_FUZZ=ON -DGRANFLOW_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j"${GRANFLOW_JOBS:-$(nproc)}" --target "${target}_fuzzer" granflow_plugins
corpus=$build/corpus/$target
artifacts=$build/artifacts/$target
mkdir -p "$corpus" "$artifacts"
# The seeds: the target's committed corpus (its top level only: known
# crashers elsewhere are kept out), and for the scenario loader every scene.
if [ -d "$root/tests/fuzz/corpus/$target" ]; then
  find "$root/tests/fuzz/corpus/$target" -maxdepth 1 -type f -exec cp {} "$corpus/" \;
fi
if [ "$target" = scenario ]; then
  find "$root/scenarios" "$root/tests/data/bad" -name '*.yaml' -exec cp {} "$corpus/" \;
fi
# A restart accepts only its own build's checkpoints: the byte-level target
# starts from one this build writes of its scene (tests/fuzz/checkpoint_scene.yaml).
if [ "$target" = checkpoint ]; then
  export GRANFLOW_FUZZ_SEED_OUT=$corpus/this_build.h5
fi
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# Leaks inside libhdf5 on damaged object headers (not ours to fix, and its
# frames cannot be told apart): ignored for the byte-level target only.
if [ "$target" = checkpoint ]; then
  export LSAN_OPTIONS=suppressions=$root/tests/fuzz/libhdf5.supp
fi
"$build/bin/${target}_fuzzer" "$corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -malloc_limit_mb="$malloc_mb" -max_len="$max_len" -artifact_prefix="$artifacts/" -print_final_stats=1

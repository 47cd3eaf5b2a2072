#!/usr/bin/env bash
# Fuzzes the scenario loader for N seconds (default 600) with libFuzzer,
# AddressSanitizer and UndefinedBehaviorSanitizer, starting from the scenes in
# scenarios/ and the bad-input cases in tests/data/bad. Exits non-zero on any
# crash or sanitizer report; crashing inputs are left in build-fuzz/artifacts.
#   bash tools/fuzz-scenario.sh 600
set -euo pipefail
seconds=${1:-600}
root=$(cd "$(dirname "$0")/.." && pwd)
build=${GRANFLOW_FUZZ_BUILD_DIR:-$root/build-fuzz}
bash "$root/tools/install-deps.sh"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGRANFLOW_FUZZ=ON -DGRANFLOW_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target scenario_fuzzer granflow_plugins
mkdir -p "$build/corpus" "$build/artifacts"
find "$root/scenarios" "$root/tests/data/bad" -name '*.yaml' -exec cp {} "$build/corpus/" \;
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
"$build/bin/scenario_fuzzer" "$build/corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -max_len=8192 -artifact_prefix="$build/artifacts/" -print_final_stats=1

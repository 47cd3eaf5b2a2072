#!/usr/bin/env bash
# Builds the unit, verification and golden tests with AddressSanitizer and
# UndefinedBehaviorSanitizer in ./build-asan and runs them; any sanitizer
# report fails (halt_on_error). Left out of this build: the install test, and
# the settling test (8e7 particle-steps: 170 s under ASan, 8 s without; the
# same contact code runs under ASan in the shorter contact tests).
# GRANFLOW_CMAKE_ARGS (extra cmake arguments, split at spaces) and
# GRANFLOW_JOBS (parallel jobs, default all cores) as in tools/build.sh.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${GRANFLOW_ASAN_BUILD_DIR:-$root/build-asan}
bash "$root/tools/install-deps.sh"
read -r -a extra <<<"${GRANFLOW_CMAKE_ARGS:-}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" -DGRANFLOW_SANITIZE=ON \
  "${extra[@]}" >/dev/null
cmake --build "$build" -j"${GRANFLOW_JOBS:-$(nproc)}"
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
cd "$build"
ctest --output-on-failure -j"${GRANFLOW_JOBS:-$(nproc)}" -L "unit|verification|golden" -E "^Settling\." --timeout 600

#!/usr/bin/env bash
# The tools that watch the code (docs/contributing.md), as CI runs them:
#   1. the dependency rules (tools/check_deps.sh);
#   2. the layout: every C++ file as .clang-format lays it out (clang-format
#      --dry-run; fix with: git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i);
#   3. clang-tidy with .clang-tidy (bugprone, performance, identifier naming)
#      on the core, the plugins, the app and the tests, warnings as errors
#      (not tests/fuzz: its targets are built apart, by clang with libFuzzer
#      (tools/fuzz.sh), and are in no compile_commands.json of the build).
# Needs a configured build tree with compile_commands.json: ./build, or
# $GRANFLOW_BUILD_DIR (tools/build.sh makes it). Exits non-zero on any finding.
#   bash tools/check.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${GRANFLOW_BUILD_DIR:-$root/build}
cd "$root"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
bash tools/check_deps.sh
echo "check: clang-format"
mapfile -t sources < <(git ls-files '*.cpp' '*.hpp' '*.h')
if ! clang-format --dry-run --Werror "${sources[@]}" 2>"$log"; then
  head -40 "$log" >&2
  echo "tools/check.sh: the files above are not laid out as .clang-format says;" \
    "fix with: git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i" >&2
  exit 1
fi
echo "check: clang-tidy (${GRANFLOW_JOBS:-$(nproc)} jobs)"
if [ ! -f "$build/compile_commands.json" ]; then
  echo "tools/check.sh: no $build/compile_commands.json; build first (bash tools/build.sh)" >&2
  exit 1
fi
mapfile -t units < <(git ls-files 'core/src/*.cpp' 'plugins/*.cpp' 'apps/*.cpp' 'tests/*.cpp' ':!tests/fuzz')
# (-Wno-error: the build's -Werror, for GCC's warnings, is not clang-tidy's business;
# xargs -P runs one clang-tidy per file on every core; -quiet drops the
# per-file summary lines, so what is printed is what is wrong)
if ! printf '%s\n' "${units[@]}" | xargs -P "${GRANFLOW_JOBS:-$(nproc)}" -n 1 \
    clang-tidy -p "$build" --quiet --extra-arg=-Wno-error >"$log" 2>&1; then
  grep -E "(warning|error):" -A3 "$log" >&2 || cat "$log" >&2
  echo "tools/check.sh: clang-tidy found the above" >&2
  exit 1
fi
echo "check: all clean"

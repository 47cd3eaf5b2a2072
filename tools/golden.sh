#!/usr/bin/env bash
# Regenerates the expected files of the golden-output tests and shows what
# changed, for review (docs/contributing.md, "Golden-output tests"):
#     bash tools/golden.sh                          every case
#     bash tools/golden.sh hertz_mindlin_cluster    the cases named (<plugin>_<case>)
# Builds granflow_golden_tests in ./build (or $GRANFLOW_BUILD_DIR), configured
# as tools/build.sh configures it (the build tools/test.sh tests), runs the
# cases with GRANFLOW_GOLDEN_UPDATE=1 (each rewrites its
# plugins/<family>/<plugin>/golden/<case>.expected.yaml, keeping its `steps`
# and `tolerance`), runs them again to compare, then prints git diff --stat and
# the diff of the expected files (new files in full). Commit the files with
# the change that moved them, saying why the values moved.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${GRANFLOW_BUILD_DIR:-$root/build}
bash "$root/tools/install-deps.sh"
read -r -a extra <<<"${GRANFLOW_CMAKE_ARGS:-}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${extra[@]}" >/dev/null
cmake --build "$build" -j"${GRANFLOW_JOBS:-$(nproc)}" --target granflow_golden_tests
exe=$build/bin/granflow_golden_tests

# The gtest filter of the cases named; a name that is no case is refused.
filter="*"
if [ $# -gt 0 ]; then
  cases=$("$exe" --gtest_list_tests | sed -n 's/^  MatchesItsExpectedFile\/\([A-Za-z0-9_]*\).*/\1/p')
  filter=""
  for c in "$@"; do
    if ! grep -qx -- "$c" <<<"$cases"; then
      echo "tools/golden.sh: no golden case '$c'; the cases are:" >&2
      sed 's/^/  /' <<<"$cases" >&2
      exit 2
    fi
    filter+="*/$c:"
  done
  filter=${filter%:}
fi

GRANFLOW_GOLDEN_UPDATE=1 "$exe" --gtest_filter="$filter" --gtest_brief=1
"$exe" --gtest_filter="$filter" --gtest_brief=1

cd "$root"
files=(':(glob)plugins/*/*/golden/*.expected.yaml')
echo
echo "== git diff --stat of the expected files"
git diff --stat -- "${files[@]}"
git diff --quiet -- "${files[@]}" && echo "(no tracked expected file changed)"
git diff -- "${files[@]}"
# New cases: their files are not in git yet, so show them whole.
git ls-files --others --exclude-standard -- "${files[@]}" | while read -r f; do
  git --no-pager diff --no-index -- /dev/null "$f" || true
done

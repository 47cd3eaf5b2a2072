#!/usr/bin/env bash
# Installs this granflow build into a temporary prefix, builds the example
# plugin in examples/out_of_tree_plugin with find_package(granflow), checks
# that `granflow plugins` lists it, and runs the example's own test (the
# settling scene against Stokes' terminal velocity).
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
cmake -S "$src" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log"
cmake --build "$work/build" -j2 >"$work/build.log"
test -f "$work/build/granflow_stokes_drag.so"
# (the listing is captured first: `| grep -q` closes the pipe at the match, and
# under pipefail the listing's later writes then fail with SIGPIPE once it
# is longer than one stdio buffer, 4 KB, as it became with long paths)
listing=$(GRANFLOW_PLUGIN_PATH="$work/build" "$work/prefix/bin/granflow" plugins)
grep -q "stokes_drag  \[drag\]" <<<"$listing"
ctest --test-dir "$work/build" --output-on-failure

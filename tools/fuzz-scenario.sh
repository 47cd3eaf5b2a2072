#!/usr/bin/env bash
# Fuzzes the scenario loader for N seconds (default 600): tools/fuzz.sh scenario N.
#   bash tools/fuzz-scenario.sh 600
exec bash "$(dirname "$0")/fuzz.sh" scenario "${1:-600}"

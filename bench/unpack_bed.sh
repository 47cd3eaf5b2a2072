#!/usr/bin/env bash
# Unpacks the settled reference bed shipped with the repository
# (bench/data/bed_settled.data.gz, checked against its SHA-256) into
# build/bench/ once, and prints its path. Every benchmark and the peers'
# inputs start from this file, so all codes start from the same particles.
#   bed=$(bash bench/unpack_bed.sh)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${GRANFLOW_BUILD_DIR:-$root/build}/bench
mkdir -p "$out"
bed="$out/bed_settled.data"
want=$(awk '{print $1}' "$root/bench/data/bed_settled.data.sha256")
if [ ! -f "$bed" ] || [ "$(sha256sum "$bed" | awk '{print $1}')" != "$want" ]; then
  gzip -dc "$root/bench/data/bed_settled.data.gz" > "$bed.tmp"
  got=$(sha256sum "$bed.tmp" | awk '{print $1}')
  if [ "$got" != "$want" ]; then
    echo "bench/unpack_bed.sh: the unpacked bed's SHA-256 is $got, expected $want" >&2
    rm -f "$bed.tmp"
    exit 1
  fi
  mv "$bed.tmp" "$bed"
fi
echo "$bed"

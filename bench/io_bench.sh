#!/usr/bin/env bash
# I/O benchmark: write a finely tessellated sphere (~2 million triangles) as binary STL, read it back
# (whole-file read + exact merge of shared points) and print times and triangles per second.
#   bench/io_bench.sh [BUILD_DIR] [-n TRIANGLES]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
shift || true
exe=$build/tests/io/io_bench
[ -x "$exe" ] || { echo "io_bench: build first (ninja -C $build)" >&2; exit 1; }
"$exe" -dir "${TMPDIR:-/tmp}" "$@"
if command -v gmsh > /dev/null; then
  f=${TMPDIR:-/tmp}/lumen_io_bench_gmsh_$$.stl
  "$exe" -dir "${TMPDIR:-/tmp}" -keep "$f" "$@" > /dev/null
  t0=$(date +%s.%N); gmsh -v 0 -0 "$f" -o /dev/null > /dev/null 2>&1 || true; t1=$(date +%s.%N)
  echo "gmsh reading the same file: $(echo "$t1 - $t0" | bc) s"
  rm -f "$f"
fi

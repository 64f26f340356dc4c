#!/usr/bin/env bash
# Repair benchmark: a fine arch phantom (`lumen phantom arch -phantom_spacing 0.2`, about 1.7 million
# triangles; with -tube a generated 2-million-triangle bent tube instead) as binary STL, then reading +
# repairing it (weld, clean, split, orient, fill, cap, self-intersection check) timed in-process by
# tests/repair/repair_bench (wall and CPU time, triangles per second), also without the self-intersection
# check, and `lumen repair` end to end.
#   bench/repair_bench.sh [BUILD_DIR] [-tube] [-n TRIANGLES]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
shift || true
tube=0
if [ "${1:-}" = "-tube" ]; then tube=1; shift; fi
exe=$build/tests/repair/repair_bench
[ -x "$exe" ] || { echo "repair_bench: build first (ninja -C $build)" >&2; exit 1; }
tmp=${TMPDIR:-/tmp}/lumen_repair_bench_$$
mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
if [ $tube = 0 ] && "$build/lumen" phantom arch -phantom_spacing 0.2 -o "$tmp/in.stl" > /dev/null 2>&1; then
  echo "input: lumen phantom arch -phantom_spacing 0.2"
else
  echo "input: generated bent tube"
  "$exe" -dir "$tmp" -keep "$tmp/in.stl" "$@" > /dev/null
fi
echo "--- read + repair (in-process)"
"$exe" -in "$tmp/in.stl" | tail -1
echo "--- read + repair without the self-intersection check"
"$exe" -in "$tmp/in.stl" -repair_selfintersections 0 | tail -1
echo "--- lumen repair end to end (process start, read, repair, write)"
t0=$(date +%s.%N)
"$build/lumen" repair "$tmp/in.stl" -o "$tmp/out.stl" | head -1
t1=$(date +%s.%N)
echo "lumen repair: $(echo "$t1 - $t0" | bc) s wall"

#!/usr/bin/env bash
# Repair benchmark: a fine (about 2 million triangles) arch phantom as binary STL, then reading + repairing
# it (weld, clean, split, orient, fill, cap) timed in-process, and `lumen repair` end to end.
# Uses `lumen phantom arch` when that command exists, else a generated bent tube (repair_bench).
#   bench/repair_bench.sh [BUILD_DIR] [-n TRIANGLES]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
shift || true
exe=$build/tests/repair/repair_bench
[ -x "$exe" ] || { echo "repair_bench: build first (ninja -C $build)" >&2; exit 1; }
tmp=${TMPDIR:-/tmp}/lumen_repair_bench_$$
mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
in=""
if "$build/lumen" phantom arch -phantom_spacing 0.2 -o "$tmp/arch.stl" > /dev/null 2>&1; then
  in="$tmp/arch.stl"
  echo "input: lumen phantom arch -phantom_spacing 0.2"
  "$exe" -in "$in" "$@"
else
  echo "input: generated bent tube (lumen phantom not available)"
  "$exe" -dir "$tmp" "$@"
  "$exe" -dir "$tmp" "$@" > /dev/null  # (warm cache)
fi
if [ -z "$in" ]; then
  # keep one file for the end-to-end run
  "$build/tests/repair/repair_bench" -dir "$tmp" -n 10 > /dev/null
fi

#!/usr/bin/env bash
# Phantom benchmark: `lumen phantom arch` at the default spacing (0.5 mm), the "raw" arch of ~112k
# triangles (0.78 mm) and the fine arch of ~2M triangles (0.18 mm; the repair/remesh benchmark input).
# Prints triangles, wall and CPU seconds, triangles per second, and the sparse sampling's ratio against a
# dense voxelisation of the same grid (nodes evaluated / grid nodes).
#   bench/phantom_bench.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
exe=$build/lumen
[ -x "$exe" ] || { echo "phantom_bench: build first (ninja -C $build)" >&2; exit 1; }
tmp=${TMPDIR:-/tmp}/lumen_phantom_bench_$$
mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
printf '%-34s %10s %8s %8s %12s %14s\n' "case" triangles wall_s cpu_s tri_per_s sampled/dense
for spec in "default:0.5" "raw:0.78" "fine:0.18"; do
  name=${spec%%:*} h=${spec##*:}
  /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$exe" phantom arch -phantom_spacing "$h" -o "$tmp/$name.stl" > "$tmp/log"
  read -r wall user sys < "$tmp/time"
  tri=$(sed -n 's/.* points, \([0-9]*\) triangles.*/\1/p' "$tmp/log")
  ratio=$(sed -n 's/.*grid \([0-9]*\) x \([0-9]*\) x \([0-9]*\) nodes.*(\([0-9]*\) nodes).*/\4 \1 \2 \3/p' "$tmp/log" | awk '{printf "%.4f", $1 / ($2 * $3 * $4)}')
  cpu=$(echo "$user + $sys" | bc)
  printf '%-34s %10d %8.2f %8.2f %12.0f %14s\n' "arch -phantom_spacing $h ($name)" "$tri" "$wall" "$cpu" "$(echo "$tri / $wall" | bc -l)" "$ratio"
done

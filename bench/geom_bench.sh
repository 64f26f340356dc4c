#!/usr/bin/env bash
# Spatial search benchmark: a noisy sphere of ~2 million triangles; AABB tree build, 100k closest points
# (in the box and near the surface), 100k rays, and the self-intersection check; then VTK's
# vtkStaticCellLocator on the same file and queries (peer; its times include Python call overhead,
# measured below with an empty call).
#   bench/geom_bench.sh [BUILD_DIR] [TRIANGLES]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
n=${2:-2000000}
exe=$build/tests/mesh/test_aabb
[ -x "$exe" ] || { echo "geom_bench: build first (ninja -C $build)" >&2; exit 1; }
f=${TMPDIR:-/tmp}/lumen_geom_bench_$$.stl
trap 'rm -f "$f"' EXIT
"$exe" -aabb_bench "$n" -aabb_bench_write "$f"
if /usr/bin/python3 -c "import vtk" 2> /dev/null; then
  /usr/bin/python3 "$here/bench/geom_bench_vtk.py" "$f" 100000
  /usr/bin/python3 -c "
import time
def f(a, b, c, d, e): return 0
t0 = time.process_time()
for q in range(100000): f([0.0] * 3, 1, 2, 3, 4)
print(f'python call overhead: {10 * (time.process_time() - t0):.2f} us per call')"
fi

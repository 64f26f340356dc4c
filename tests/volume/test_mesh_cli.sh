#!/usr/bin/env bash
# `lumen mesh` honours -remesh_triangles under its default radius grading, on the smoothed aortic arch
# (flat caps of few large input triangles, whose size field once tended to 0 and gave 10^5 triangles per
# cap and >4 CPU minutes): the count is within 4 % of the target, no cap takes more than a third of it,
# the volume is valid and conforming by ../shared/tools/meshcheck.py, and the run stays under 60 s CPU.
set -eu
exe=${LUMEN_EXE:?}
src=${LUMEN_SOURCE_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
case=$src/../shared/cases/aortic_arch/aorta2_smoothed.stl
[ -f "$case" ] || { echo "missing $case"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
N=8000
/usr/bin/time -f "%U %S" -o "$tmp/time" "$exe" mesh "$case" -o "$tmp/a.msh" -remesh_triangles $N -bl_layers 5 -bl_thickness_re 450 -mesh_surface "$tmp/s.msh" > "$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
/usr/bin/python3 "$src/../shared/tools/meshcheck.py" "$tmp/a.msh" --json > "$tmp/mc.json"
/usr/bin/python3 - "$tmp" $N <<'PY'
import json, re, sys
import meshio, numpy as np
tmp, N = sys.argv[1], int(sys.argv[2])
log = open(f"{tmp}/log").read()
u, s = map(float, open(f"{tmp}/time").read().split()[-2:])
n = int(re.search(r"triangles \d+ -> (\d+)", log).group(1))
m = meshio.read(f"{tmp}/s.msh")
names = {int(v[0]): k for k, v in m.field_data.items()}
tags = np.concatenate([m.cell_data["gmsh:physical"][i] for i, c in enumerate(m.cells) if c.type == "triangle"])
per = {names.get(int(g), str(g)): int((tags == g).sum()) for g in np.unique(tags)}
mc = json.load(open(f"{tmp}/mc.json"))
vf = mc["volume_faces"]
print(f"lumen mesh aorta2_smoothed -remesh_triangles {N}: {n} triangles ({per}), {mc['tetrahedra']} tets, {u + s:.2f} s CPU")
print(f"meshcheck: {mc['tet_nonpositive_volume']} non-positive, {vf['tri_faces_overshared']} over-shared, {vf['boundary_faces_not_in_surface']} boundary faces not in the surface")
fails = []
if abs(n / N - 1) > 0.04: fails.append(f"{n} triangles for a target of {N}")
big = max(v for k, v in per.items() if k != "wall")
if big > n / 3: fails.append(f"a cap holds {big} of {n} triangles")
if mc["tet_nonpositive_volume"] or vf["tri_faces_overshared"] or vf["boundary_faces_not_in_surface"]: fails.append("meshcheck: invalid or non-conforming")
if u + s > 60: fails.append(f"{u + s:.1f} s CPU (> 60)")
for f in fails: print("FAIL", f)
print(f"{4 - len(fails)} passed, {len(fails)} failed")
sys.exit(1 if fails else 0)
PY

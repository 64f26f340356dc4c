#!/usr/bin/env bash
# Volume meshing benchmark: lumen volume (advancing layers + TetGen core) against Gmsh's boundary-layer
# pipeline (geo.extrudeBoundaryLayer + Delaunay, bench/volume_bench_gmsh.py) with the same layers,
# on the aortic arch, both meshes checked by ../shared/tools/meshcheck.py.
#   bench/volume_bench.sh [SURFACE]   (default: the aortic arch repaired by lumen)
# Env: LUMEN_EXE (default build/lumen), BENCH_OUT (default /tmp/lumen_volume_bench), NL (5), G (1.2),
#      T (total thickness; default 1 mm for the phantom arch (mm, D ~ 25: D/sqrt(450) ~ 1.2), 0.1 for the
#      real arch (cm)), NT (remesh triangles, 24000), VSIZE (core size bound, default none: graded).
# Needs gmsh 4.8 and python3-gmsh (apt-get install -y gmsh python3-gmsh), python3-meshio.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
lumen=${LUMEN_EXE:-$here/build/lumen}
out=${BENCH_OUT:-/tmp/lumen_volume_bench}
check=$here/../shared/tools/meshcheck.py
NL=${NL:-5} G=${G:-1.2} NT=${NT:-24000} VSIZE=${VSIZE:-}
mkdir -p "$out"
surf=${1:-}
if [ -z "$surf" ]; then
  surf=$out/arch_surface.msh
  if "$lumen" -h | grep -q '^  remesh' && "$lumen" -h | grep -q '^  phantom'; then
    "$lumen" phantom arch -o "$out/arch_raw.stl" > /dev/null
    "$lumen" remesh "$out/arch_raw.stl" -o "$surf" -repair_cap 1 -remesh_triangles "$NT" > /dev/null
    T=${T:-1.0}
  else
    "$lumen" repair "$here/../shared/cases/aortic_arch/aorta2_smoothed.stl" -o "$surf" > /dev/null
    T=${T:-0.1}
  fi
fi
T=${T:-0.1}
vs=()
[ -n "$VSIZE" ] && vs=(-volume_size "$VSIZE")
h0=$(python3 -c "g=$G; n=$NL; t=$T; print(t*(g-1)/(g**n-1) if g != 1 else t/n)")
size=$(/usr/bin/python3 - "$surf" <<'PY'
import sys, meshio, numpy as np
m = meshio.read(sys.argv[1]); t = np.vstack([c.data for c in m.cells if c.type == "triangle"]); p = m.points
e = np.vstack([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
print(float(np.mean(np.linalg.norm(p[e[:, 0]] - p[e[:, 1]], axis=1))))
PY
)
echo "surface $surf: $NL layers, growth $G, thickness $T (first $h0), core size ${VSIZE:-graded}, gmsh surface size $size"

# CPU time (user + system) is the figure compared: the machine may be shared, wall clock is printed too
cpu() { python3 -c "import sys; e, u, s = open(sys.argv[1]).read().split(); print(f'{float(u) + float(s):.2f} {float(e):.2f}')" "$1"; }
# -volume_check_dihedral: the remeshed phantom at 24000 triangles has a 0.084-long cap rim edge (needle cap
# triangles, kappa 0.11) near (-31.1, -18.7, 127.2), which leaves 6 core tets below 10 degrees (4.17 at
# worst; docs/volume.md), so lumen volume's default check would refuse it: this timing benchmark switches
# the check off (CHECK=10 restores it) and prints the core's dihedral range.
CHECK=${CHECK:-0}
/usr/bin/time -f "%e %U %S" -o "$out/lumen.time" "$lumen" volume "$surf" -o "$out/lumen.msh" -bl_layers "$NL" -bl_growth "$G" -bl_thickness "$T" -volume_check_dihedral "$CHECK" "${vs[@]}" | sed 's/^/  /'
read -r tl wl <<< "$(cpu "$out/lumen.time")"
gmsh_ok=1
/usr/bin/time -f "%e %U %S" -o "$out/gmsh.time" /usr/bin/python3 "$here/bench/volume_bench_gmsh.py" "$surf" "$out/gmsh.msh" "$NL" "$h0" "$G" "$size" | sed 's/^/  /' || gmsh_ok=0
read -r tg wg <<< "$(cpu "$out/gmsh.time")"

summ() { /usr/bin/python3 "$check" "$1" --json | /usr/bin/python3 -c "
import json, sys
d = json.load(sys.stdin); f = d.get('volume_faces', {})
print(f\"tets {d.get('tetrahedra', 0)}, prisms {d.get('prisms', 0)}, non-positive tets {d.get('tet_nonpositive_volume', 0)}, invalid prisms {d.get('prism_invalid', 0)}, over-shared faces {f.get('tri_faces_overshared', 0) + f.get('quad_faces_overshared', 0)}, min dihedral {d.get('dihedral_min_deg', 0):.2f}\")"; }
echo "lumen: $tl s CPU ($wl s wall); $(summ "$out/lumen.msh")"
if [ $gmsh_ok = 1 ]; then
  echo "gmsh:  $tg s CPU ($wg s wall); $(summ "$out/gmsh.msh")"
  python3 -c "print(f'ratio gmsh/lumen CPU time: {$tg / $tl:.2f}')"
else
  echo "gmsh:  failed after $tg s"
fi

#!/usr/bin/env bash
# Remeshing benchmark: lumen remesh vs Gmsh's STL pipeline (classifySurfaces + createGeometry + 2D mesh
# at the same size, Debian's gmsh / python3-gmsh), on the shared aorta and (when `lumen phantom` is
# built) a raw aortic-arch phantom.  Prints both times, kappa_min / kappa_mean (meshcheck.py) and the
# time ratio.  Usage: bench/remesh_bench.sh [build/lumen]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
exe=${1:-$here/build/lumen}
cases=$here/../shared/cases
check=$here/../shared/tools/meshcheck.py
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if ! /usr/bin/python3 -c "import gmsh" 2>/dev/null; then
  echo "bench: installing gmsh (apt-get install -y gmsh python3-gmsh)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q gmsh python3-gmsh > /dev/null
fi
cat > "$tmp/gmsh_remesh.py" <<'PY'
import sys, time, math, gmsh
inp, out, ntri, angle = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
gmsh.initialize(); gmsh.option.setNumber("General.Terminal", 0)
gmsh.merge(inp)
# the same uniform size as lumen: area / (sqrt(3)/4 h^2) = ntri
import numpy as np
tags, coord, _ = gmsh.model.mesh.getNodes()
p = np.zeros((int(max(tags)) + 1, 3)); p[np.array(tags, dtype=int)] = np.array(coord).reshape(-1, 3)
_, _, tri = gmsh.model.mesh.getElements(2)
t = np.array(tri[0]).reshape(-1, 3).astype(int)
area = 0.5 * np.linalg.norm(np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]), axis=1).sum()
h = math.sqrt(4 * area / (math.sqrt(3) * ntri))
t0 = time.time()
gmsh.model.mesh.classifySurfaces(angle * math.pi / 180, True, True, math.pi)
gmsh.model.mesh.createGeometry()
gmsh.option.setNumber("Mesh.MeshSizeMin", h); gmsh.option.setNumber("Mesh.MeshSizeMax", h)
gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0); gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
gmsh.model.mesh.generate(2)
print("gmsh_time %.3f" % (time.time() - t0))
gmsh.write(out)
gmsh.finalize()
PY
kappa() { /usr/bin/python3 "$check" "$1" --ref "$2" --json | /usr/bin/python3 -c "import json,sys; d=json.load(sys.stdin); print('%d %.3f %.3f %.3f' % (d['triangles'], d['kappa']['min'], d['kappa']['mean'], 100*d['hausdorff_rel']))"; }
run() { # name input ntri angle
  local name=$1 in=$2 n=$3 angle=$4 tl tg kl kg
  local t0=$(date +%s.%N)
  "$exe" remesh "$in" -o "$tmp/$name.lumen.stl" -remesh_triangles "$n" > "$tmp/$name.lumen.log" 2>&1 || { echo "$name: lumen failed"; tail -3 "$tmp/$name.lumen.log"; return; }
  tl=$(echo "$(date +%s.%N) - $t0" | bc)
  kl=$(kappa "$tmp/$name.lumen.stl" "$in")
  if tg=$(timeout 600 /usr/bin/python3 "$tmp/gmsh_remesh.py" "$in" "$tmp/$name.gmsh.msh" "$n" "$angle" 2>&1 | grep gmsh_time | awk '{print $2}') && [ -n "$tg" ] && [ -f "$tmp/$name.gmsh.msh" ]; then
    kg=$(kappa "$tmp/$name.gmsh.msh" "$in")
  else
    tg=nan; kg="failed"
  fi
  echo "$name ($n triangles requested):"
  echo "  lumen : $(printf '%.2f' "$tl") s (whole command: read, repair, remesh, write); triangles kappa_min kappa_mean hausdorff% = $kl"
  echo "  gmsh  : $tg s (classify + geometry + 2D mesh); triangles kappa_min kappa_mean hausdorff% = $kg"
  [ "$tg" != nan ] && echo "  time ratio gmsh / lumen = $(echo "scale=2; $tg / $tl" | bc)"
  grep -E "time:" "$tmp/$name.lumen.log" | sed 's/^/  lumen stages: /'
}
run aorta "$cases/aorta_vmtk_raw/aorta-surface.stl" 9400 40
run aortic_arch "$cases/aortic_arch/aorta2.stl" 10000 40
if "$exe" -h 2>&1 | grep -q phantom; then
  "$exe" phantom arch -o "$tmp/arch_raw.stl" > /dev/null 2>&1 && run arch_phantom_raw "$tmp/arch_raw.stl" 20000 20 || echo "arch phantom: not generated"
else
  echo "arch phantom: lumen phantom is not built here (skipped)"
fi

#!/usr/bin/env bash
# Remeshing benchmark (issue 3): `lumen remesh` against Gmsh 4.8's own STL pipeline (python3-gmsh:
# classifySurfaces + createGeometry + 2D mesh at one uniform size), on
#   (a) the shared raw aorta (12.9k triangles -> ~9.4k),
#   (b) the raw aortic-arch phantom at 0.78 mm spacing (112k triangles -> ~20k; Gmsh is tried at its
#       default 40 degree feature angle, then 20 and 30: a failure is printed and the next angle used),
#   (c) the 2-million-triangle phantom (0.18 mm) -> ~200k triangles with lumen alone (target < 30 s wall;
#       patches are mapped and meshed on -remesh_threads N threads, default the cores up to 4; the wall
#       time is printed with the load average, since other jobs on the machine stretch it).
# Fairness: both sides are timed as whole processes (lumen: start-up, read, repair, remesh, write; Gmsh:
# python start-up, import, merge, classify, geometry, mesh, write), wall and CPU (user+sys) -- the
# machine may be shared, so CPU is the stable figure.  Gmsh's own core time (classify + geometry + mesh)
# is printed as well.  Equal triangle count: Gmsh's size is calibrated by one extra run (h scaled by
# sqrt(n_got / n_wanted)); the timed run is the calibrated one.  kappa_min / kappa_mean (eq. 7) and the
# two-sided Hausdorff distance come from the independent ../shared/tools/meshcheck.py for both.
# Usage: bench/remesh_bench.sh [build/lumen] [--no-2m] [--no-gmsh]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
exe=$here/build/lumen
do2m=1
dogmsh=1
for a in "$@"; do
  case $a in
    --no-2m) do2m=0 ;;
    --no-gmsh) dogmsh=0 ;;
    *) exe=$a ;;
  esac
done
cases=$here/../shared/cases
check=$here/../shared/tools/meshcheck.py
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if [ $dogmsh = 1 ] && ! $py -c "import gmsh" 2>/dev/null; then
  echo "bench: python3-gmsh is missing (apt-get install gmsh python3-gmsh); Gmsh runs skipped"
  dogmsh=0
fi
cat > "$tmp/gmsh_remesh.py" <<'PY'
import sys, time, math
t_start = time.time()
import gmsh
inp, out, h, angle = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
gmsh.initialize(); gmsh.option.setNumber("General.Terminal", 0)
gmsh.merge(inp)
t0 = time.time()
gmsh.model.mesh.classifySurfaces(angle * math.pi / 180, True, True, math.pi)
gmsh.model.mesh.createGeometry()
gmsh.option.setNumber("Mesh.MeshSizeMin", h); gmsh.option.setNumber("Mesh.MeshSizeMax", h)
gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0); gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
gmsh.model.mesh.generate(2)
t1 = time.time()
_, _, tri = gmsh.model.mesh.getElements(2)
n = sum(len(x) for x in tri) // 3
print("gmsh_core %.3f" % (t1 - t0)); print("gmsh_triangles %d" % n)
gmsh.write(out)
gmsh.finalize()
PY
# uniform size for N triangles of the input's area: area / (sqrt(3)/4 h^2) = N
size_for() { $py - "$1" "$2" <<'PY'
import sys, struct, math
import numpy as np
path, n = sys.argv[1], int(sys.argv[2])
data = open(path, 'rb').read()
if data[:5] == b'solid' and b'facet' in data[:512]:
    v = [list(map(float, l.split()[1:4])) for l in data.decode(errors='ignore').splitlines() if l.strip().startswith('vertex')]
    p = np.array(v).reshape(-1, 3, 3)
else:
    m = struct.unpack('<I', data[80:84])[0]
    p = np.frombuffer(data[84:84 + 50 * m], dtype=np.dtype([('n', '<f4', 3), ('v', '<f4', 9), ('a', '<u2')]))['v'].astype(float).reshape(-1, 3, 3)
area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1).sum()
print("%.9g" % math.sqrt(4 * area / (math.sqrt(3) * n)))
PY
}
quality() { # mesh ref -> "triangles kappa_min kappa_mean hausdorff%"
  $py "$check" "$1" --ref "$2" --json | $py -c "import json,sys; d=json.load(sys.stdin); print('%d %.3f %.3f %.3f' % (d['triangles'], d['kappa']['min'], d['kappa']['mean'], 100*d['hausdorff_rel']))"
}
timed() { # out_file cmd... : runs cmd, writes "wall user sys" to out_file, command output to out_file.log
  local f=$1; shift
  /usr/bin/time -f '%e %U %S' -o "$f" "$@" > "$f.log" 2>&1
}
cpu_of() { tail -1 "$1" | awk '{printf "%.2f", $2 + $3}'; }
wall_of() { tail -1 "$1" | awk '{printf "%.2f", $1}'; }
ratio() { $py -c "import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); print('%.1f' % (a / b) if b > 0 else 'inf')" "$1" "$2"; }

echo "remesh benchmark on $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg); lumen: $exe"
run() { # name input ntri "gmsh feature angles to try, in order"
  local name=$1 in=$2 n=$3 angles=$4
  local lo=$tmp/$name.lumen.stl lt=$tmp/$name.lumen.time
  if ! timed "$lt" "$exe" remesh "$in" -o "$lo" -remesh_triangles "$n"; then
    echo "$name: lumen failed"; tail -3 "$lt.log"; return
  fi
  local kl; kl=$(quality "$lo" "$in")
  echo "$name ($(basename "$in"), $n triangles requested):"
  echo "  lumen : whole command $(wall_of "$lt") s wall, $(cpu_of "$lt") s CPU; triangles kappa_min kappa_mean hausdorff% = $kl"
  grep -E "time:|patches" "$lt.log" | sed 's/^ */          /'
  [ $dogmsh = 1 ] || return 0
  local h0 h gt=$tmp/$name.gmsh.time go=$tmp/$name.gmsh.msh angle= a got=
  h0=$(size_for "$in" "$n")
  # first run at each angle until one works; it also calibrates the size
  for a in $angles; do
    rm -f "$go"
    if timed "$gt" timeout 900 $py "$tmp/gmsh_remesh.py" "$in" "$go" "$h0" "$a" && [ -s "$go" ]; then
      angle=$a; got=$(grep gmsh_triangles "$gt.log" | awk '{print $2}'); break
    fi
    echo "  gmsh at a ${a} deg feature angle: FAILED after $(wall_of "$gt" 2>/dev/null || echo ?) s ($(grep -m1 -iE 'error|exception' "$gt.log" | sed 's/^ *//' | cut -c1-100))"
  done
  [ -n "$angle" ] || return 0
  h=$($py -c "import math,sys; print('%.9g' % (float(sys.argv[1]) * math.sqrt(float(sys.argv[2]) / float(sys.argv[3]))))" "$h0" "$got" "$n")
  if ! timed "$gt" timeout 900 $py "$tmp/gmsh_remesh.py" "$in" "$go" "$h" "$angle" || [ ! -s "$go" ]; then
    echo "  gmsh  : FAILED at ${angle} deg after size calibration"; return
  fi
  local kg; kg=$(quality "$go" "$in")
  echo "  gmsh  : whole python run $(wall_of "$gt") s wall, $(cpu_of "$gt") s CPU (core classify+geometry+mesh $(grep gmsh_core "$gt.log" | awk '{print $2}') s wall, ${angle} deg feature angle, size calibrated from $got triangles); triangles kappa_min kappa_mean hausdorff% = $kg"
  echo "  time ratio gmsh / lumen (whole processes): CPU $(ratio "$(cpu_of "$gt")" "$(cpu_of "$lt")")x, wall $(ratio "$(wall_of "$gt")" "$(wall_of "$lt")")x"
}
run aorta "$cases/aorta_vmtk_raw/aorta-surface.stl" 9400 "40"
"$exe" phantom arch -o "$tmp/arch112k.stl" -phantom_spacing 0.78 > /dev/null 2>&1 || { echo "arch phantom: lumen phantom failed"; exit 1; }
run arch_phantom_112k "$tmp/arch112k.stl" 20000 "40 20 30"
if [ $do2m = 1 ]; then
  "$exe" phantom arch -o "$tmp/arch2m.stl" -phantom_spacing 0.18 > /dev/null 2>&1 || { echo "2M phantom: lumen phantom failed"; exit 1; }
  t=$tmp/arch2m.time
  if timed "$t" "$exe" remesh "$tmp/arch2m.stl" -o "$tmp/arch2m.lumen.stl" -remesh_triangles 200000; then
    echo "arch_phantom_2M ($(grep -m1 -oE '[0-9]+ -> [0-9]+' "$t.log" | head -1) triangles, 200000 requested):"
    nth=$(grep -oE "threads [0-9]+" "$t.log" | head -1 | awk '{print $2}')
    w=$(wall_of "$t")
    echo "  lumen : CPU $(cpu_of "$t") s, wall $w s with ${nth:-?} threads (load average $(cut -d' ' -f1 /proc/loadavg) on $(nproc) cores); triangles kappa_min kappa_mean hausdorff% = $(quality "$tmp/arch2m.lumen.stl" "$tmp/arch2m.stl")"
    echo "  target < 30 s wall: $($py -c "import sys; print('PASS' if float(sys.argv[1]) < 30 else 'FAIL (the machine is shared: compare the CPU figure / threads)')" "$w")"
    grep -E "time:|patches" "$t.log" | sed 's/^ */          /'
  else
    echo "arch_phantom_2M: lumen failed"; tail -3 "$t.log"
  fi
fi
echo "load average at the end $(cut -d' ' -f1-3 /proc/loadavg)"

#!/bin/sh
# remesh on shared real anatomy through the CLI, cross-checked with the independent meshcheck.py:
# closed/open topology kept, kappa (eq. 7), triangle count within 10 % of -remesh_triangles and the
# two-sided Hausdorff distance to the input within 0.5 % of its bounding-box diagonal.
set -e
exe=${LUMEN_EXE:-build/lumen}
root=${LUMEN_SOURCE_ROOT:-.}
cases=$root/../shared/cases
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { # name input map ntri kmin kmean [extra options]
  name=$1; in=$2; map=$3; n=$4; kmin=$5; kmean=$6; shift 6
  "$exe" remesh "$in" -o "$tmp/$name.stl" -remesh_triangles "$n" -remesh_map "$map" "$@" > "$tmp/$name.log" 2>&1 || { echo "FAIL $name: lumen remesh failed"; cat "$tmp/$name.log"; fail=1; return; }
  /usr/bin/python3 "$root/../shared/tools/meshcheck.py" "$tmp/$name.stl" --ref "$in" --json > "$tmp/$name.json"
  /usr/bin/python3 - "$tmp/$name.json" "$tmp/$name.log" "$name" "$n" "$kmin" "$kmean" <<'PY' || fail=1
import json, sys, re
d = json.load(open(sys.argv[1])); log = open(sys.argv[2]).read(); name = sys.argv[3]
n, kmin, kmean = int(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
k = d["kappa"]; s = d["surface"]
own = re.search(r"kappa min ([0-9.]+) mean ([0-9.]+)", log)
t = re.search(r"total ([0-9.]+) s", log)
print(f"{name}: {d['triangles']} triangles, kappa min {k['min']:.3f} mean {k['mean']:.3f} (lumen's own: {own.group(1)} {own.group(2)}), "
      f"Hausdorff {100*d['hausdorff_rel']:.3f} % of the diagonal, boundary edges {s['boundary_edges']}, non-manifold {s['nonmanifold_edges']}, {t.group(1)} s")
bad = []
if abs(d["triangles"] / n - 1) > 0.10: bad.append("triangle count")
if k["min"] < kmin or k["mean"] < kmean: bad.append("kappa")
if d["hausdorff_rel"] > 0.005: bad.append("distance")
if s["nonmanifold_edges"]: bad.append("non-manifold")
if abs(float(own.group(1)) - k["min"]) > 2e-3: bad.append("own kappa disagrees with meshcheck")
if bad:
    print("FAIL", name, ", ".join(bad)); sys.exit(1)
PY
}
# closed raw marching-cubes aorta (the paper's 12000-triangle aorta): both maps
check aorta_conformal "$cases/aorta_vmtk_raw/aorta-surface.stl" conformal 10000 0.5 0.965
check aorta_harmonic "$cases/aorta_vmtk_raw/aorta-surface.stl" harmonic 10000 0.15 0.93
# open ends kept open (3 loops): the boundary must stay
check aorta_open "$cases/aorta_vmtk_raw/aorta-surface-open-ends.stl" conformal 8000 0.5 0.965
check carotid "$cases/carotid_bifurcation/bifurcation.stl" conformal 8000 0.5 0.965
[ $fail = 0 ] && echo "remesh cases: all passed"
exit $fail

#!/usr/bin/env bash
# Remeshing quality on every shared case and every phantom, with both maps (issue 3 acceptance):
# output 2-manifold, closed when the input is closed or capped (else the same boundary loops), tags
# kept, kappa_min >= 0.5, kappa_mean >= 0.97, triangle count within 10 % of -remesh_triangles N and
# two-sided Hausdorff distance to the input <= 0.5 % of its bounding-box diagonal, all measured by the
# independent checker meshcheck.py (topology and tags by `lumen info`).  Prints one table row per run
# and exits non-zero when any run fails.
# Usage: bench/remesh_cases.sh [build/lumen] [case-regex]   (user+system CPU seconds per run in cpu_s)
set -uo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
exe=${1:-$here/build/lumen}
filter=${2:-}
cases=$here/../shared/cases
check=$here/../shared/tools/meshcheck.py
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
printf '%-22s %-9s %6s %6s %7s %7s %7s %6s %8s  %s\n' case map N tris k_min k_mean haus% cpu_s tags/top result
info() { "$exe" info "$1" 2>&1 || echo "lumen info $1: exit status $?"; }
want() { [ -z "$filter" ] || [[ $1 =~ $filter ]]; }
# run NAME REF N [lumen remesh arguments: inputs and options]
run() {
  local name=$1 ref=$2 n=$3
  shift 3
  want "$name" || return 0
  for map in conformal harmonic; do
    local out=$tmp/$name.$map.stl log=$tmp/$name.$map.log
    if ! /usr/bin/time -f '%U %S' -o "$tmp/time" "$exe" remesh "$@" -o "$out" -remesh_triangles "$n" -remesh_map "$map" > "$log" 2>&1; then
      printf '%-22s %-9s %6s %s\n' "$name" "$map" "$n" "FAIL: lumen remesh failed: $(grep -m1 -iE 'error|\[0\]' "$log" | cut -c1-100)"
      fail=1
      continue
    fi
    local cpu
    cpu=$(awk '{printf "%.1f", $1 + $2}' "$tmp/time")
    info "$ref" > "$tmp/in.info"
    info "$out" > "$tmp/out.info"
    /usr/bin/python3 "$check" "$out" --ref "$ref" --json > "$tmp/mc.json"
    /usr/bin/python3 - "$tmp/mc.json" "$tmp/in.info" "$tmp/out.info" "$name" "$map" "$n" "$cpu" "$*" <<'PY' || fail=1
import json, re, sys
d = json.load(open(sys.argv[1])); ii = open(sys.argv[2]).read(); oi = open(sys.argv[3]).read()
name, map_, n, cpu, args = sys.argv[4], sys.argv[5], int(sys.argv[6]), sys.argv[7], sys.argv[8]
def loops(s):
    m = re.search(r"boundary loops (\d+)", s)
    if m: return int(m.group(1))
    sys.stderr.write("%s %s: no 'boundary loops' in the output of lumen info:\n%s\n" % (name, map_, s[-800:]))
    return -1
def tags(s): return set(re.findall(r"tag \d+ (\S+):", s))
capped = ".stl BC" in args or "BC0.stl" in args
bad = []
k, s = d["kappa"], d["surface"]
if abs(d["triangles"] / n - 1) > 0.10: bad.append("count")
if k["min"] < 0.5: bad.append("kmin")
if k["mean"] < 0.97: bad.append("kmean")
if d["hausdorff_rel"] > 0.005: bad.append("hausdorff")
if s["nonmanifold_edges"]: bad.append("non-manifold")
want_loops = 0 if capped else loops(ii)
if loops(oi) != want_loops: bad.append("loops %d != %d" % (loops(oi), want_loops))
# tags: every input tag kept (capped inputs: wall + one tag per cap patch)
ncap = args.count("BC")
want_tags = max(1, len(tags(ii))) + ncap
if len(tags(oi)) != want_tags: bad.append("tags %d != %d" % (len(tags(oi)), want_tags))
top = "%d/%d" % (len(tags(oi)), loops(oi))
print("%-22s %-9s %6d %6d %7.3f %7.4f %7.3f %6s %8s  %s" % (name, map_, n, d["triangles"], k["min"], k["mean"], 100 * d["hausdorff_rel"], cpu, top, "pass" if not bad else "FAIL " + ",".join(bad)))
sys.exit(1 if bad else 0)
PY
  done
}
a=$cases/aorta_vmtk_raw
run aorta_closed "$a/aorta-surface.stl" 10000 "$a/aorta-surface.stl"
run aorta_open "$a/aorta-surface-open-ends.stl" 10000 "$a/aorta-surface-open-ends.stl"
run aortic_arch "$cases/aortic_arch/aorta2.stl" 20000 "$cases/aortic_arch/aorta2.stl"
run aortic_arch_smoothed "$cases/aortic_arch/aorta2_smoothed.stl" 20000 "$cases/aortic_arch/aorta2_smoothed.stl"
run carotid "$cases/carotid_bifurcation/bifurcation.stl" 10000 "$cases/carotid_bifurcation/bifurcation.stl"
run aneurysm "$cases/cerebral_aneurysm/aneurysm.stl" 10000 "$cases/cerebral_aneurysm/aneurysm.stl"
# binary-mask staircase (z steps of 10 voxel units) with a 1-2 voxel wide, 8-10 deep pit in the top cap:
# Taubin denoising for the maps, the curvature size field (graded, 1.15) refines the pit and the step
# corners (uniform size: Hausdorff 0.68 %, the pit's bottom 3.2 from the output)
run thoracic_aorta "$cases/thoracic_aorta_raw/aorta.stl" 10000 "$cases/thoracic_aorta_raw/aorta.stl" -remesh_smooth 10 -remesh_size_curvature 6 -remesh_gradation 1.15
# the airways carry spurious handles thinner than the uniform size (kappa_min 0.36-0.41 there): the
# curvature size field (4 edges per full turn of the largest principal curvature) refines them
run airways "$cases/airway_tree_raw/airways.stl" 20000 "$cases/airway_tree_raw/airways.stl" -remesh_size_curvature 4
c=$cases/coronary_tree
want coronary_capped && /usr/bin/python3 - "$tmp/coronary_ref.stl" "$c"/m1_fluid.stl "$c"/BC?.stl <<'PY'
import sys, meshio, numpy as np
ps, ts, off = [], [], 0
for f in sys.argv[2:]:
    m = meshio.read(f); p = np.asarray(m.points, float)[:, :3]
    t = np.concatenate([b.data for b in m.cells if b.type == "triangle"])
    ps.append(p); ts.append(t + off); off += len(p)
meshio.write(sys.argv[1], meshio.Mesh(np.concatenate(ps), [("triangle", np.concatenate(ts))]), binary=True)
PY
run coronary_capped "$tmp/coronary_ref.stl" 10000 "$c/m1_fluid.stl" "$c"/BC?.stl
for p in arch pipe bifurcation aneurysm; do
  want phantom_$p || continue
  "$exe" phantom $p -o "$tmp/phantom_$p.stl" > /dev/null 2>&1 || { echo "phantom $p failed"; fail=1; continue; }
  run phantom_$p "$tmp/phantom_$p.stl" 10000 "$tmp/phantom_$p.stl"
done
[ $fail = 0 ] && echo "remesh cases: all passed" || echo "remesh cases: FAILURES"
exit $fail

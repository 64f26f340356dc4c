#!/usr/bin/env bash
# Issue 4's acceptance sweep: `lumen mesh` (repair + remesh + volume) on every case of ../shared/cases and
# every phantom with 5 layers of total thickness D/sqrt(450), each mesh checked by `lumen quality -json`
# AND ../shared/tools/meshcheck.py (bench/volume_cases_check.py combines them): positive cells,
# conforming (interior faces on two cells, boundary exactly wall + caps), no overlap (cells' volume =
# enclosed volume), caps planar to 1e-9, >= 99 % of the wall with the full stack, core min dihedral >= 10.
# One table row per case (mc_inv: meshcheck's non-positive tets + invalid prisms; core_dih: the TetGen
# core's smallest dihedral; lay_dih: the split layer tets' smallest..largest dihedral, lumen quality);
# exits non-zero when any case fails.
#   bench/volume_cases.sh [NAME ...]     (default: all; names as in the table)
# Env: LUMEN_EXE (default build/lumen), BENCH_OUT (default /tmp/lumen_volume_cases), EXTRA (more options
#      for every run, e.g. "-volume_size_radius 0.5").
set -uo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
lumen=${LUMEN_EXE:-$here/build/lumen}
cases=$here/../shared/cases
check=$here/../shared/tools/meshcheck.py
out=${BENCH_OUT:-/tmp/lumen_volume_cases}
EXTRA=${EXTRA:-}
mkdir -p "$out"
BL="-bl_layers 5 -bl_thickness_re 450"

# name | input (a case file, or phantom:KIND[:options]) | extra options for lumen mesh.
# thoracic_aorta_raw: binary-mask marching cubes (staircase, z x10): Taubin denoising before the maps
# and a finer target (the default 5000 triangles leave 12-unit edges on a 445-unit aorta).
# aorta2_smoothed.stl: the same 20000 triangles as asked for the raw sibling's sweep in session 2 (the
# radius field only grades; -remesh_triangles sets the count).  Where the remesher folds a coarse surface
# through itself (thoracic at 10000, airways at 5000), lumen mesh remeshes with 1.4x the triangles
# (-mesh_retries) and says so in the log.
# airway_tree_raw: closed (no caps), genus 10: layers everywhere, core by TetGen; the 9 spurious handles
# shorter than 10 mm are cut first (with all 10 handles kept, the remesher fails on one patch at its default
# size; at -remesh_triangles 20000 it succeeds, and the layers then stop with a clear error at the 1.3 mm,
# 3-edge handle at (236.8, 165.1, 165.5), where the wall folds by more than 180 degrees).
table=(
  "carotid|$cases/carotid_bifurcation/bifurcation.stl|"
  "aortic_arch|$cases/aortic_arch/aorta2.stl|"
  "aortic_arch_smoothed|$cases/aortic_arch/aorta2_smoothed.stl|-remesh_triangles 20000"
  "aneurysm|$cases/cerebral_aneurysm/aneurysm.stl|"
  "aorta_open_ends|$cases/aorta_vmtk_raw/aorta-surface-open-ends.stl|"
  "aorta_closed|$cases/aorta_vmtk_raw/aorta-surface.stl|"
  "coronary|$cases/coronary_tree/m1_fluid.stl|"
  "thoracic_aorta_raw|$cases/thoracic_aorta_raw/aorta.stl|-remesh_smooth 20 -remesh_triangles 10000"
  "airway_tree_raw|$cases/airway_tree_raw/airways.stl|-repair_max_handle 10"
  "ph_arch|phantom:arch|"
  "ph_pipe|phantom:pipe|"
  "ph_bifurcation|phantom:bifurcation|"
  "ph_bifurcation_sharp_gap|phantom:bifurcation:-phantom_crotch sharp -phantom_gap 0.6 -phantom_spacing 0.15|"
  "ph_aneurysm|phantom:aneurysm|"
  "ph_aneurysm_apex|phantom:aneurysm:-phantom_site bifurcation|"
)

want=" $* "
rc=0
nrun=0
printf '%-26s %8s %6s %6s %10s %7s %6s %8s %13s %4s %9s %4s %8s %8s  %s\n' case tets prisms mc_inv min_vol full% reduc core_dih lay_dih caps cap_plan conf cpu_s wall_s result
for row in "${table[@]}"; do
  IFS='|' read -r name input opts <<< "$row"
  [ $# -gt 0 ] && [[ "$want" != *" $name "* ]] && continue
  nrun=$((nrun + 1))
  src=$input
  if [[ "$input" == phantom:* ]]; then
    kind=${input#phantom:}
    popts=""
    [[ "$kind" == *:* ]] && popts=${kind#*:} && kind=${kind%%:*}
    src=$out/$name.stl
    # shellcheck disable=SC2086
    "$lumen" phantom "$kind" -o "$src" $popts > "$out/$name.phantom.log" 2>&1 || { echo "$name: lumen phantom failed"; rc=1; continue; }
  fi
  rm -f "$out/$name.msh"
  # shellcheck disable=SC2086
  /usr/bin/time -f "%U %S %e" -o "$out/$name.time" "$lumen" mesh "$src" -o "$out/$name.msh" $BL $opts $EXTRA > "$out/$name.log" 2>&1
  lrc=$?
  tu=$(tail -n 1 "$out/$name.time" | awk '{print $1}'); ts=$(tail -n 1 "$out/$name.time" | awk '{print $2}'); tw=$(tail -n 1 "$out/$name.time" | awk '{print $3}')
  cpu=$(python3 -c "print(f'{$tu + $ts:.2f}')" 2>/dev/null || echo "?")
  if [ $lrc -ne 0 ] || [ ! -s "$out/$name.msh" ]; then
    printf '%-26s %s  FAIL: %s\n' "$name" "lumen mesh exit $lrc" "$(grep -m1 'error' "$out/$name.log")"
    rc=1
    continue
  fi
  "$lumen" quality "$out/$name.msh" -json > "$out/$name.quality.json" 2> "$out/$name.quality.err" || { echo "$name: lumen quality failed"; rc=1; continue; }
  /usr/bin/python3 "$check" "$out/$name.msh" --json > "$out/$name.meshcheck.json" 2> "$out/$name.meshcheck.err" || { echo "$name: meshcheck failed"; rc=1; continue; }
  res=$(/usr/bin/python3 "$here/bench/volume_cases_check.py" "$out/$name.msh" "$out/$name.meshcheck.json" "$out/$name.quality.json" "$out/$name.log") || { echo "$name: check failed"; rc=1; continue; }
  echo "$res" > "$out/$name.check.json"
  /usr/bin/python3 - "$name" "$cpu" "$tw" <<PY || rc=1
import json, sys
name, cpu, wall = sys.argv[1:4]
d = json.loads('''$res''')
ok = not d["fail"]
print(f"{name:<26} {d['tets']:>8} {d['prisms']:>6} {d['meshcheck_invalid']:>6} {d['min_volume']:>10.3g} {d['full_stack_pct']:>7.2f} {d['reduced_vertices']:>6} {d['core_min_dihedral']:>8.2f} {d['layer_min_dihedral']:>6.2f}..{d['layer_max_dihedral']:<6.1f} {d['ncaps']:>4} {d['cap_planarity']:>9.1e} {'yes' if d['conforming'] else 'NO':>4} {cpu:>8} {wall:>8}  {'ok' if ok else 'FAIL: ' + '; '.join(d['fail'])}")
sys.exit(0 if ok else 1)
PY
done
if [ $nrun = 0 ]; then
  echo "volume_cases.sh: no case named '$*' (the executable goes in LUMEN_EXE, not the arguments)" >&2
  exit 2
fi
exit $rc

#!/usr/bin/env bash
# The adaptation loop on the aortic-arch phantom at Re = 450 (issue 6 acceptance): solve -> Hessian metric of
# the velocity (intersected with a boundary-layer metric and the |WSS| wall metric) -> adapt -> transfer ->
# re-solve, CYCLES cycles, each restarting Newton from the transferred field (LmNSSetInitialGuess), writing the
# WSS along a section of the descending aorta per cycle; and a reference solve on a fine isotropic mesh with
# >= 10x the adapted meshes' tetrahedra (Newton from the start mesh's solution interpolated onto it,
# `lumen adapt start.msh -adapt_cycles 0 -adapt_reference fine.msh`; from a Stokes guess Newton at Re 450
# stagnates on the fine mesh).  Prints per cycle: tetrahedra, wall triangles, fine/adapted ratio, Newton
# iterations, times, the relative L2 difference of the |WSS| section profile from the fine one and from the
# previous cycle (bench/adapt_profile.py: one common centre and angle for all meshes, 720 common angles),
# PASS/FAIL (L2 <= 5 % and fine >= 10x adapted), and the verdict of the last cycle.
#   bench/adapt_loop.sh [WORKDIR] [CYCLES]      (long: many minutes on 2 cores; not in the default suite)
# The meshes are WORKDIR/iso<T>.msh (isotropic, no layers, remeshed walls of T triangles), shared with
# bench/adapt_reference.sh (the convergence of the reference itself); existing outputs are not redone.
# Env: PHANTOM_OPTS (options of `lumen phantom arch`, default "-phantom_noise 0 -phantom_spacing 0.25 -phantom_blur 2":
# a smooth wall, the same geometry at every remesh level; "" is the noisy default phantom of sessions 5-6),
# FINE_TRI (wall triangles of the fine mesh, 20000: 155.6k tets on the smooth phantom, ~13 GB with -ns_direct;
# 14000: 92.3k, 6 GB; 9000: 48.2k), COARSE_TRI (start mesh, 3000: 9.9k tets),
# COMPLEXITY (target metric complexity, 300), FLOW_OPTS (solver options, "-ns_direct -ns_curved_wall"), TAG
# (suffix of the reference's outputs, "c"), SURF (surface the boundary points are projected on,
# surf_iso<FINE_TRI>.vtp), METRIC_OPTS (the metric options; default below), LOOP_OPTS (more options), NAME
# (output prefix of the loop, "loop"), SKIP_FINE (do not run the reference solve).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
lumen=${LUMEN_EXE:-$here/build/lumen}
work=${1:-/tmp/lumen_adapt_loop}
cycles=${2:-4}
fine_tri=${FINE_TRI:-20000}
coarse_tri=${COARSE_TRI:-3000}
complexity=${COMPLEXITY:-300}
# the metric (docs/adapt.md, session 8, variant s8l18h6: against the 155.6k-tet reference (FINE_TRI 20000) 4.55 %
# at 11.3x at cycle 4, PASS; cycles 1-3 4.14 / 5.13 / 5.14 %; 3 of the 10 variants measured pass at cycle 4, the
# others are 5.0-12 %: single runs near 5 % scatter by ~0.5-1 %): a 1.8 mm wall-normal size kept by -adapt_bl_fixed (not
# scaled with the complexity, which then hardly matters: the layer and wall metric set the mesh), tangential size
# 5x it, tangential wall sizes from the |WSS| wall metric (error level 0.04) up to 9 mm, gradation 3, core up to
# 6 mm (13.8k tets at cycle 4).  Sessions 6-7's default (l2core8: first 2, aspect 4, core 8 mm, 8.0k tets) is
# 6.88 % against the 155.6k reference.  Goal weighting about the section is available (-adapt_goal_weight 3
# -adapt_goal_point 14.6,29.1,30 -adapt_goal_width 40).
metric="-adapt_bl -adapt_bl_fixed -adapt_bl_first 1.8 -adapt_bl_growth 0 -adapt_bl_thickness 0.5 -adapt_bl_aspect 5 -adapt_gradation 3"
metric+=" -adapt_hmin 0.5 -adapt_hmax 6 -adapt_amax 20 -adapt_wall_err 0.04 -adapt_wall_hmax 9"
flowopts=${FLOW_OPTS:--ns_direct -ns_curved_wall}
tag=${TAG:-c}
plane=13,28,30,0,0,1     # across the descending aorta, 20 mm below the arch's centre
ref=30,28,30             # angle 0 towards +x (patient left)
flow=(-mesh_unit mm -ns_re 450 $flowopts)
mkdir -p "$work"
cd "$work"
t() { /usr/bin/time -f "%U+%S s cpu %e s wall %M KB" -o "$1.time" "${@:2}"; }
. "$here/bench/adapt_phantom.sh"   # the phantom and its repair in WORKDIR (PHANTOM_OPTS)
for T in "$coarse_tri" "$fine_tri"; do   # the same names as bench/adapt_reference.sh, which can share WORKDIR
  [ -s iso$T.msh ] && continue
  [ -s surf_iso$T.vtp ] || t remesh_iso$T "$lumen" remesh rep.vtp -o surf_iso$T.vtp -remesh_map conformal -remesh_triangles "$T" > remesh_iso$T.log 2>&1
  t volume_iso$T "$lumen" volume surf_iso$T.vtp -o iso$T.msh -volume_no_layers > volume_iso$T.log 2>&1
done
surf=${SURF:-surf_iso$fine_tri.vtp}
[ -s "$surf" ] || "$lumen" remesh rep.vtp -o "$surf" -remesh_map conformal -remesh_triangles "$fine_tri" > remesh_surf.log 2>&1
fine=iso$fine_tri$tag
# the fine isotropic reference, Newton restarted from the start mesh's solution
if [ ! -s ${fine}_reference_section.csv ] && [ -z "${SKIP_FINE:-}" ]; then
  t $fine nice -n 5 "$lumen" adapt iso$coarse_tri.msh -o $fine.mesh -adapt_cycles 0 -adapt_reference iso$fine_tri.msh \
    -adapt_section "$plane" -adapt_section_ref "$ref" "${flow[@]}" -snes_monitor > $fine.log 2>&1
fi
# the loop: boundary points projected onto $surf
name=${NAME:-loop}
if [ ! -s "${name}_cycle${cycles}_section.csv" ]; then
  t $name nice -n 5 "$lumen" adapt iso$coarse_tri.msh -o $name.mesh -adapt_cycles "$cycles" -adapt_complexity "$complexity" \
    -adapt_surface "$surf" ${METRIC_OPTS:-$metric} \
    -adapt_section "$plane" -adapt_section_ref "$ref" "${flow[@]}" ${LOOP_OPTS:-} -snes_monitor > $name.log 2>&1
fi
/usr/bin/python3 - "$here/bench" "$ref" "$cycles" "$fine" "$name" <<'PY'
import os, re, sys
sys.path.insert(0, sys.argv[1])
import adapt_profile as ap
import adapt_meshstats as am
refpoint = [float(v) for v in sys.argv[2].split(",")]
cycles, fine, name = int(sys.argv[3]), sys.argv[4], sys.argv[5]
log = open(name + ".log").read()
fs = open(fine + ".log").read() if os.path.exists(fine + ".log") else ""
m = re.search(r"adapt reference -1: \d+ points, (\d+) tets, (\d+) unknowns, (\d+) Newton its, \d+ Krylov its, solve ([0-9.e+]+) s wall.*?(\d+) wall triangles", fs)
have_fine = m is not None and os.path.exists(fine + "_reference_section.csv")
if have_fine:
    fine_tets = int(m.group(1))
    fpts = ap.load(fine + "_reference_section.csv")
    fr = ap.frame(fpts, refpoint)
    fsam = ap.sample(ap.profile(fpts, fr))
    ft = open(fine + ".time").read().strip() if os.path.exists(fine + ".time") else "?"
    ext = None
    if os.path.exists(fine + "_extrapolated.csv"):  # from bench/adapt_reference.sh
        import csv
        ext = [float(r["wss_magnitude"]) for r in csv.DictReader(open(fine + "_extrapolated.csv"))]
        print("adapt_loop: Richardson-extrapolated profile %s_extrapolated.csv: the fine one is %.2f%% off it" % (fine, 100 * ap.l2(fsam, ext)))
    print("adapt_loop: fine isotropic reference %s: %d tets, %s wall triangles, %s unknowns, %s Newton its (%s); section %d points, mean |WSS| %.4g Pa"
          % (fine, fine_tets, m.group(5), m.group(2), m.group(3), ft, len(fpts), sum(fsam) / len(fsam)))
else:
    print("adapt_loop: no fine reference solve (%s_reference_section.csv or its log missing): only cycle-to-cycle differences" % fine)
print("%5s %8s %9s %8s %7s %9s %9s %9s %8s %8s %12s %8s %10s %11s %6s" % ("cycle", "tets", "wall_tri", "fine/ad", "newton", "solve_s", "adapt_s", "cpu_s", "edge_mm", "h1_mm", "wss_L2_fine", "bias", "L2_extrap", "L2_vs_prev", "5%"))
adapt_s = {int(a): float(b) for a, b in re.findall(r"adapt cycle (\d+): \d+ -> \d+ tets, [0-9.]+% unit edges, worst metric quality [0-9.e+-]+, ([0-9.]+) s", log)}
prev = last = None
for c, pts, tets, newton, solve, rest, cpu in re.findall(r"adapt cycle (\d+): (\d+) points, (\d+) tets, \d+ unknowns, (\d+) Newton its, \d+ Krylov its, solve ([0-9.e+]+) s wall(.*?)loop ([0-9.]+) s cpu", log):
    c, tets = int(c), int(tets)
    wt = re.search(r"(\d+) wall triangles", rest)
    cpts = ap.load("%s_cycle%d_section.csv" % (name, c))
    cur = ap.sample(ap.profile(cpts, fr if have_fine else ap.frame(cpts, refpoint)))
    e = ap.l2(cur, fsam) if have_fine else None
    dp = "%.2f%%" % (100 * ap.l2(cur, prev)) if prev else "-"
    prev = cur
    verdict = ("PASS" if e <= 0.05 and fine_tets >= 10 * tets else "FAIL") if have_fine else "n/a"
    last = (c, e, tets, verdict)
    st = am.stats("%s_cycle%d.mesh" % (name, c)) if os.path.exists("%s_cycle%d.mesh" % (name, c)) else None
    bias = "%+.1f%%" % (100 * (sum(cur) / sum(fsam) - 1)) if have_fine else "-"
    print("%5d %8d %9s %8s %7s %9s %9s %9s %8s %8s %12s %8s %10s %11s %6s" % (c, tets, wt.group(1) if wt else "?", "%.1f" % (fine_tets / tets) if have_fine else "-", newton, solve,
          "%.2f" % adapt_s.get(c, 0.0), cpu, "%.2f" % st["edge"] if st else "?", "%.2f" % st["height"] if st else "?",
          "%.2f%%" % (100 * e) if e is not None else "n/a", bias, "%.2f%%" % (100 * ap.l2(cur, ext)) if have_fine and ext else "-", dp, verdict))
print("(edge_mm: mean wall-triangle edge, h1_mm: mean wall-normal height of the tets on the wall, both within 6 mm of the section plane;"
      " bias: mean |WSS| on the section vs the fine one's; L2_extrap: vs the Richardson-extrapolated profile of bench/adapt_reference.sh, if there)")
if last and have_fine:
    c, e, tets, verdict = last
    print("adapt_loop: cycle %d: WSS section L2 %.2f%% vs fine (target <= 5%%), fine/adapted elements %.1f (target >= 10): %s" % (c, 100 * e, fine_tets / tets, verdict))
PY

#!/usr/bin/env bash
# The adaptation loop on the aortic-arch phantom at Re = 450 (issue 6 acceptance): solve -> Hessian metric of
# the velocity (intersected with a boundary-layer metric) at fixed complexity -> adapt -> transfer -> re-solve,
# CYCLES cycles, each restarting Newton from the transferred field (LmNSSetInitialGuess), writing the WSS along a
# section of the descending aorta per cycle; and a reference solve on a fine isotropic mesh with >= 10x the
# adapted meshes' tetrahedra.  Prints per cycle: tetrahedra, Newton iterations, times, and the relative L2
# difference of the WSS-magnitude section profile from the fine one (same plane, same angle about the
# section's centre from the same reference point, both interpolated onto 720 common angles), PASS/FAIL
# against 5 %.
# The fine reference: Newton at full Re from the start mesh's converged solution interpolated onto the fine
# mesh (`lumen adapt start.msh -adapt_cycles 0 -adapt_reference fine.msh`); from a Stokes guess Newton at
# Re 450 stagnates on the fine mesh (residual 9.1e-5 -> 7.8e-5 in 4 steps), and continuation in Re
# (-ns_re_steps) costs a factorisation per step more than this machine has time for.
#   bench/adapt_loop.sh [WORKDIR] [CYCLES]      (long: many minutes on 2 cores; not in the default suite)
# MID_TRI=N (env): also solve on an intermediate isotropic mesh of N wall triangles (restarted from the start
# mesh's solution) and print its L2 difference from the fine reference: is the reference converged?
# (measured: N = 6000 -> 26.5k tets, 6.4 %; the 11.6k start mesh is 10.4 % off.)
# Sizes (env): FINE_TRI (wall triangles of the fine surface, 9000: 47.7k tets), COARSE_TRI (start mesh,
# 3000), COMPLEXITY (target metric complexity of the adapted meshes, 320: about 4.4k tets), SOLVER
# (-ns_direct), WALL_ERR (-adapt_wall_err of the |WSS| wall metric, 0.005; 0: none), LOOP_OPTS (extra
# options of the loop).  Steps whose outputs exist in WORKDIR are not redone.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
lumen=${LUMEN_EXE:-$here/build/lumen}
work=${1:-/tmp/lumen_adapt_loop}
cycles=${2:-4}
fine_tri=${FINE_TRI:-9000}
coarse_tri=${COARSE_TRI:-3000}
complexity=${COMPLEXITY:-320}
solver=${SOLVER:--ns_direct}
plane=13,28,30,0,0,1     # across the descending aorta, 20 mm below the arch's centre
ref=30,28,30             # angle 0 towards +x (patient left)
flow=(-mesh_unit mm -ns_re 450 $solver)
mkdir -p "$work"
cd "$work"
t() { /usr/bin/time -f "%U+%S s cpu %e s wall %M KB" -o "$1.time" "${@:2}"; }
[ -s raw.stl ] || t phantom "$lumen" phantom arch -o raw.stl > phantom.log 2>&1
[ -s rep.vtp ] || t repair "$lumen" repair raw.stl -o rep.vtp > repair.log 2>&1
[ -s surf_fine.vtp ] || t remesh_fine "$lumen" remesh rep.vtp -o surf_fine.vtp -remesh_map conformal -remesh_triangles "$fine_tri" > remesh_fine.log 2>&1
[ -s surf_coarse.vtp ] || t remesh_coarse "$lumen" remesh rep.vtp -o surf_coarse.vtp -remesh_map conformal -remesh_triangles "$coarse_tri" > remesh_coarse.log 2>&1
[ -s fine.msh ] || t volume_fine "$lumen" volume surf_fine.vtp -o fine.msh -volume_no_layers > volume_fine.log 2>&1
[ -s start.msh ] || t volume_coarse "$lumen" volume surf_coarse.vtp -o start.msh -volume_no_layers > volume_coarse.log 2>&1
# the fine isotropic reference, Newton restarted from the start mesh's solution
if [ ! -s ref_reference_section.csv ] && [ -z "${SKIP_FINE:-}" ]; then
  t fine_solve "$lumen" adapt start.msh -o ref.mesh -adapt_cycles 0 -adapt_reference fine.msh -adapt_surface surf_fine.vtp \
    -adapt_section "$plane" -adapt_section_ref "$ref" "${flow[@]}" -snes_monitor > fine_solve.log 2>&1
fi
[ -s ref_reference_section.csv ] && cp ref_reference_section.csv fine_section.csv
# optional: the convergence check of the reference on an intermediate isotropic mesh
if [ -n "${MID_TRI:-}" ] && [ ! -s mid_reference_section.csv ]; then
  [ -s surf_mid.vtp ] || "$lumen" remesh rep.vtp -o surf_mid.vtp -remesh_map conformal -remesh_triangles "$MID_TRI" > remesh_mid.log 2>&1
  [ -s mid.msh ] || "$lumen" volume surf_mid.vtp -o mid.msh -volume_no_layers > volume_mid.log 2>&1
  t mid_solve "$lumen" adapt start.msh -o mid.mesh -adapt_cycles 0 -adapt_reference mid.msh -adapt_surface surf_mid.vtp \
    -adapt_section "$plane" -adapt_section_ref "$ref" "${flow[@]}" -snes_monitor > mid_solve.log 2>&1
fi
# the loop: boundary points projected onto the fine surface (the reference geometry)
if [ ! -s "adapt_cycle${cycles}_section.csv" ]; then
  t loop "$lumen" adapt start.msh -o adapt.mesh -adapt_cycles "$cycles" -adapt_complexity "$complexity" \
    -adapt_surface surf_fine.vtp -adapt_bl -adapt_bl_first 0.5 -adapt_bl_thickness 4 -adapt_hmin 0.2 -adapt_hmax 10 -adapt_amax 20 \
    -adapt_wall_err ${WALL_ERR:-0.005} -adapt_wall_hmax 8 \
    -adapt_section "$plane" -adapt_section_ref "$ref" "${flow[@]}" ${LOOP_OPTS:-} -snes_monitor > loop.log 2>&1
fi
fine_tets=$(grep -o '[0-9]* core tets' volume_fine.log | grep -o '[0-9]*')
/usr/bin/python3 - "$cycles" "$fine_tets" <<'PY'
import csv, math, os, re, sys
cycles, fine_tets = int(sys.argv[1]), int(sys.argv[2])
def profile(path):
    return sorted((float(r["angle_deg"]), float(r["wss_magnitude"])) for r in csv.DictReader(open(path)))
def at(rows, a):  # periodic linear interpolation in angle
    n = len(rows)
    for i in range(n):
        a0, w0 = rows[i]; a1, w1 = rows[(i + 1) % n]
        if i == n - 1: a1 += 360
        aa = a if a >= a0 else a + 360
        if a0 <= aa <= a1: return w0 + (w1 - w0) * (aa - a0) / max(a1 - a0, 1e-12)
    return rows[0][1]
grid = [0.5 * k for k in range(720)]
def l2(c, f):
    num = sum((at(c, a) - at(f, a)) ** 2 for a in grid); den = sum(at(f, a) ** 2 for a in grid)
    return math.sqrt(num / den)
fine = profile("fine_section.csv") if os.path.exists("fine_section.csv") else None
log = open("loop.log").read()
fs = open("fine_solve.log").read() if os.path.exists("fine_solve.log") else ""
m = re.search(r"adapt reference -1: \d+ points, \d+ tets, (\d+) unknowns, (\d+) Newton its, \d+ Krylov its, solve ([0-9.e+]+) s wall", fs)
mw = re.search(r"adapt reference -1: .*?(\d+) wall triangles", fs)
ft = open("fine_solve.time").read().strip() if os.path.exists("fine_solve.time") else "?"
if fine:
    print("adapt_loop: fine isotropic reference: %d tets, %s wall triangles, %s unknowns, %s Newton its, solve %s s wall (%s); section %d points, mean WSS %.4g Pa"
          % (fine_tets, mw.group(1) if mw else "?", m.group(1) if m else "?", m.group(2) if m else "?", m.group(3) if m else "?", ft, len(fine), sum(w for _, w in fine) / len(fine)))
else:
    print("adapt_loop: no fine reference solve (fine_section.csv missing): only cycle-to-cycle differences")
print("%5s %8s %9s %8s %7s %9s %9s %9s %12s %11s %6s" % ("cycle", "tets", "wall_tri", "fine/ad", "newton", "solve_s", "adapt_s", "cpu_s", "wss_L2_fine", "L2_vs_prev", "5%"))
prev = None
adapt_s = {int(a): float(b) for a, b in re.findall(r"adapt cycle (\d+): \d+ -> \d+ tets, [0-9.]+% unit edges, worst metric quality [0-9.e+-]+, ([0-9.]+) s", log)}
last = None
for c, pts, tets, newton, solve, rest, cpu in re.findall(r"adapt cycle (\d+): (\d+) points, (\d+) tets, \d+ unknowns, (\d+) Newton its, \d+ Krylov its, solve ([0-9.e+]+) s wall(.*?)loop ([0-9.]+) s cpu", log):
    c, tets = int(c), int(tets)
    wt = re.search(r"(\d+) wall triangles", rest)
    cur = profile("adapt_cycle%d_section.csv" % c)
    e = l2(cur, fine) if fine else None
    dp = "%.2f%%" % (100 * l2(cur, prev)) if prev else "-"
    prev = cur
    verdict = "n/a"
    if fine: verdict = "PASS" if e <= 0.05 and fine_tets >= 10 * tets else "FAIL"
    last = (c, e, tets, verdict)
    print("%5d %8d %9s %8.1f %7s %9s %9s %9s %12s %11s %6s" % (c, tets, wt.group(1) if wt else "?", fine_tets / tets, newton, solve, "%.2f" % adapt_s.get(c, 0.0), cpu,
          "%.2f%%" % (100 * e) if e is not None else "n/a", dp, verdict))
if fine and os.path.exists("mid_reference_section.csv"):
    mm = re.search(r"adapt reference -1: \d+ points, (\d+) tets", open("mid_solve.log").read())
    print("adapt_loop: intermediate isotropic mesh (%s tets): WSS section L2 %.2f%% vs fine; start mesh %.2f%% vs fine"
          % (mm.group(1) if mm else "?", 100 * l2(profile("mid_reference_section.csv"), fine),
             100 * l2(profile("adapt_cycle0_section.csv"), fine) if os.path.exists("adapt_cycle0_section.csv") else float("nan")))
if last and fine:
    c, e, tets, verdict = last
    print("adapt_loop: cycle %d: WSS section L2 %.2f%% vs fine (target <= 5%%), fine/adapted elements %.1f (target >= 10): %s" % (c, 100 * e, fine_tets / tets, verdict))
PY

#!/usr/bin/env bash
# Solver benchmark: a straight pipe (R = 1.5 mm, L = 15 mm, blood) at three refinements ~8x apart in cell count,
# at Re = 450 with the default block preconditioner (FGMRES + field-split Schur, grad-div), printing Newton
# iterations, Krylov iterations per Newton step, Jacobian assembly rate, time, peak memory, unknowns per second and
# the WSS error against 4 mu Q / (pi R_h^3) (R_h from the discrete inlet area).  Then the same P2-P1 problem on the
# medium mesh with FreeFEM++ (Newton, its default sparse direct solver), printing both times, both WSS errors and
# the ratio (both: max over the wall vertices of the middle third, each against 4 mu Q_h / (pi R_h^3) of its own
# discrete inflow and inlet area; lumen's WSS by its default recovery, FreeFEM's from the P2 gradient of a tet at the
# vertex).  Both times are of the whole process (mesh read, Stokes start, Newton, WSS, output), CPU = user + sys;
# both codes stop Newton at comparable accuracy (lumen: residual 1e-9 relative, FreeFEM: update 1e-7 relative).  Meshes come from lumen's test generator
# (build/tests/solver/solver_bench_mesh: graded rings, prisms split into tets).  Time is wall time (report CPU
# separately on a shared machine: both are printed, and the FreeFEM ratio is given for both).  "krylov/newton" is the
# outer FGMRES count per Newton step (every Navier-Stokes iteration, the Picard steps included, not the Stokes
# guess); "vel/outer" the mean number of inner velocity-block GMRES iterations per outer iteration (Stokes guess
# included), so krylov/newton x vel/outer is the inner (velocity-block) count per Newton step, the total work.  After the iterative levels the script prints the
# acceptance line: krylov/newton of the finest over the coarsest level run, PASS when at most 1.5x.  Env: RE (450), STEPS (1: Re continuation steps),
# LEVELS (default "0 1 2"; e.g. "0 1" skips the fine level), EXTRA (more lumen options, e.g. "-ns_schur pcd"),
# FREEFEM (1; 0 skips the comparison).
# Each level is solved twice: "iter" (the default block preconditioner) and "direct" (-ns_direct: GMRES + one kept
# MUMPS LU, the Stokes guess by the block preconditioner); MODES (default "iter direct") picks them, ITER_LEVELS /
# DIRECT_LEVELS (default LEVELS) the levels per mode; mode direct_gd0 is -ns_direct without the grad-div term
# (-ns_gamma 0), i.e. the discrete problem FreeFEM++ solves.  REPEAT (1): lumen runs per level and mode, the one
# with the median CPU time is printed (the FreeFEM++ run, 1-4 minutes, is done once).  BLAS: the dense kernels of MUMPS (and of FreeFEM++'s UMFPACK)
# run ~4x faster with OpenBLAS than with Debian's default reference BLAS; if libopenblas0-serial is installed, both
# codes run with it (LD_LIBRARY_PATH, BLAS=openblas, the default when present), BLAS=netlib keeps the system one.
# Usage: bench/solver_bench.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
gen=$build/tests/solver/solver_bench_mesh
lumen=$build/lumen
work=$(mktemp -d /tmp/lumen_solver_bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
RE=${RE:-450}
STEPS=${STEPS:-1}
levels=("3 24 3" "6 48 6" "12 96 12")   # rings, points per ring, layers: 8x cells per level
names=(coarse medium fine)
LEVELS=${LEVELS:-0 1 2}
EXTRA=${EXTRA:-}
MODES=${MODES:-iter direct}
REPEAT=${REPEAT:-1}
ITER_LEVELS=${ITER_LEVELS:-$LEVELS}
DIRECT_LEVELS=${DIRECT_LEVELS:-$LEVELS}
obdir=/usr/lib/x86_64-linux-gnu/openblas-serial
BLAS=${BLAS:-$([ -e "$obdir/libblas.so.3" ] && echo openblas || echo netlib)}
if [ "$BLAS" = openblas ]; then
  [ -e "$obdir/libblas.so.3" ] || { echo "BLAS=openblas: $obdir/libblas.so.3 missing (apt-get install libopenblas0-serial)"; exit 1; }
  export LD_LIBRARY_PATH=$obdir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
fi
echo "BLAS: $BLAS (lumen and FreeFEM++ alike)"
printf "%-18s %8s %9s %7s %14s %10s %12s %8s %8s %8s %9s %8s\n" level tets unknowns newton "krylov/newton" "vel/outer" "jac tets/s" wall_s cpu_s mem_MB "unk/s" wss_err%
for mode in $MODES; do
  case $mode in
    iter) lv=$ITER_LEVELS; opt="" ;;
    direct) lv=$DIRECT_LEVELS; opt="-ns_direct" ;;
    direct_gd0) lv=$DIRECT_LEVELS; opt="-ns_direct -ns_gamma 0" ;;
    *) echo "MODES: unknown mode $mode (iter, direct, direct_gd0)"; exit 1 ;;
  esac
for i in $lv; do
  set -- ${levels[$i]}
  [ -f "$work/${names[$i]}.msh" ] || "$gen" "$work/${names[$i]}.msh" 1.5 15 "$1" "$2" "$3" > /dev/null
  k=$mode$i
  ok=1
  for r in $(seq 1 "$REPEAT"); do
    /usr/bin/time -f "%M %U %S %e" -o "$work/mem$k.$r" "$lumen" solve "$work/${names[$i]}.msh" -o "$work/out$k" -mesh_unit mm -ns_re "$RE" -ns_re_steps "$STEPS" -fieldsplit_0_ksp_converged_reason $opt $EXTRA > "$work/log$k" 2>&1 || { echo "${names[$i]} ($mode): lumen solve failed:"; (grep -v fieldsplit_0_ "$work/log$k" || true) | tail -5; ok=0; break; }
  done
  [ $ok = 1 ] || continue
  # the run with the median CPU time (user + sys) of the REPEAT runs
  read -r mem ucpu scpu wall < <(for r in $(seq 1 "$REPEAT"); do cat "$work/mem$k.$r"; echo; done | awk 'NF == 4 {print $2 + $3, $0}' | sort -n | awk '{l[NR] = $2 " " $3 " " $4 " " $5} END {print l[int((NR + 1) / 2)]}')
  inner=$( (grep "fieldsplit_0_ solve" "$work/log$k" || true) | awk '{s += $NF} END {print s + 0}')  # none with -ns_direct
  python3 - "$work/out$k/summary.json" "$work/out$k/wall.vtp" "${names[$i]}/$mode" "$mem" "$ucpu" "$scpu" "$inner" "$wall" <<'PY'
import json, sys, math, re
s = json.load(open(sys.argv[1])); name = sys.argv[3]; mem = int(sys.argv[4]) / 1024
cpu = float(sys.argv[5]) + float(sys.argv[6]); inner = int(sys.argv[7])
q = -s["flow_rates"]["inlet"]; a = s["areas"]["inlet"]; mu = s["fluid"]["mu"]; Rh = math.sqrt(a / math.pi)
tau = 4 * mu * q / (math.pi * Rh ** 3)
txt = open(sys.argv[2]).read()
def arr(n):
    m = re.search(r'Name="%s"[^>]*>([^<]*)<' % n, txt); return [float(x) for x in m.group(1).split()]
pts = arr("Points"); w = arr("WSS_magnitude")
L = 15.0; errs = [abs(w[i] - tau) / tau for i in range(len(w)) if L / 3 <= pts[3 * i + 2] <= 2 * L / 3]
sv = s["solver"]; newton = sv["newton_its"]; steps = [h for h in s["history"] if h["step"] == "newton"]
kpn = sum(h["krylov_its"] for h in steps) / max(1, sum(h["newton_its"] for h in steps))
vpo = inner / max(1, sv["krylov_its"])
print("%-18s %8d %9d %7d %14.1f %10.1f %12.0f %8.1f %8.1f %8.1f %9.0f %8.3f" % (name, s["mesh"]["tetrahedra"], s["mesh"]["unknowns"], newton, kpn, vpo, sv["jacobian_tets_per_s"], float(sys.argv[8]), cpu, mem, s["mesh"]["unknowns"] / cpu, 100 * max(errs)))
open(sys.argv[1] + ".tau", "w").write("%.12g %.12g %.6g %s" % (tau, max(errs), cpu, sys.argv[8]))
open(sys.argv[1] + ".kpn", "w").write("%.6g %.6g\n" % (kpn, vpo))
PY
done
# acceptance: outer Krylov iterations per Newton step, finest over coarsest iterative level, at most 1.5x
if [ "$mode" = iter ]; then
  set -- $lv
  if [ $# -ge 2 ]; then
    first=$1; last=${!#}
    if [ -f "$work/outiter$first/summary.json.kpn" ] && [ -f "$work/outiter$last/summary.json.kpn" ]; then
      read -r k0 v0 < "$work/outiter$first/summary.json.kpn"
      read -r k1 v1 < "$work/outiter$last/summary.json.kpn"
      python3 -c "import sys; k0, k1, v0, v1 = map(float, sys.argv[1:5]); g = k1 / k0; w0, w1 = k0 * v0, k1 * v1; print('krylov/newton growth %s -> %s: outer (FGMRES) %.1f -> %.1f = %.2fx; inner (velocity-block) per outer %.1f -> %.1f = %.2fx, per Newton step %.0f -> %.0f = %.2fx; target outer <= 1.5x: %s; inner per Newton step <= 1.5x: %s' % (sys.argv[5], sys.argv[6], k0, k1, g, v0, v1, v1 / max(v0, 1e-30), w0, w1, w1 / max(w0, 1e-30), 'PASS' if g <= 1.5 else 'FAIL', 'PASS' if w1 <= 1.5 * w0 else 'FAIL'))" "$k0" "$k1" "$v0" "$v1" "${names[$first]}" "${names[$last]}"
    else
      echo "krylov/newton growth: FAIL (a level did not run: ${names[$first]} or ${names[$last]})"
    fi
  fi
fi
done
# FreeFEM++ on the medium mesh
ref=""
for mode in $MODES; do [ -f "$work/out${mode}1/summary.json" ] && { ref=$work/out${mode}1; break; }; done
[ "${FREEFEM:-1}" = 1 ] && [ -n "$ref" ] || exit 0
if ! command -v FreeFem++ > /dev/null; then
  echo "FreeFem++ missing: installing freefem++ (apt-get)"
  (apt-get install -y -q freefem++ libfreefem++-dev > /dev/null 2>&1) || { echo "FreeFem++ not available; skipping the comparison"; exit 0; }
fi
export FF_LOADPATH=${FF_LOADPATH:-/usr/lib/freefem++}
"$gen" "$work/medium.mesh" 1.5 15 6 48 6 > /dev/null
read -r tau _ _ < "$ref/summary.json.tau" || true
Q=$(python3 -c "import json; print(-json.load(open('$ref/summary.json'))['flow_rates']['inlet'])")
A=$(python3 -c "import json; print(json.load(open('$ref/summary.json'))['areas']['inlet'])")
cat > "$work/ns.edp" <<EOF2
load "msh3"
mesh3 Th = readmesh3("$work/medium.mesh");
real mu = 3.5e-3, rho = 1060, Q = $Q, A = $A, Rh = sqrt(A/pi);
real scale = 1e-3;
Th = movemesh3(Th, transfo=[x*scale, y*scale, z*scale]);
func uin = 2*Q/(pi*Rh^2) * max(0., 1 - (x^2+y^2)/((1.5e-3)^2)); // Q (m^3/s), A (m^2) from lumen's summary
fespace Vh(Th, P2); fespace Qh(Th, P1);
Vh u1, u2, u3, v1, v2, v3, du1, du2, du3; Qh p, q, dp;
macro grad(f) [dx(f), dy(f), dz(f)] //
macro div(a1,a2,a3) (dx(a1)+dy(a2)+dz(a3)) //
macro ugrad(a1,a2,a3,f) (a1*dx(f)+a2*dy(f)+a3*dz(f)) //
// Stokes start
solve stokes([u1,u2,u3,p],[v1,v2,v3,q]) = int3d(Th)(mu*(grad(u1)'*grad(v1)+grad(u2)'*grad(v2)+grad(u3)'*grad(v3)) - p*div(v1,v2,v3) - q*div(u1,u2,u3) - 1e-10*p*q)
  + on(1, u1=0, u2=0, u3=0) + on(2, u1=0, u2=0, u3=uin);
real t0 = clock();
real unorm = sqrt(u1[]'*u1[] + u2[]'*u2[] + u3[]'*u3[]);
for (int it = 0; it < 15; it++) {
  solve newton([du1,du2,du3,dp],[v1,v2,v3,q]) = int3d(Th)(mu*(grad(du1)'*grad(v1)+grad(du2)'*grad(v2)+grad(du3)'*grad(v3))
      + rho*(ugrad(u1,u2,u3,du1)*v1 + ugrad(u1,u2,u3,du2)*v2 + ugrad(u1,u2,u3,du3)*v3)
      + rho*(ugrad(du1,du2,du3,u1)*v1 + ugrad(du1,du2,du3,u2)*v2 + ugrad(du1,du2,du3,u3)*v3)
      - dp*div(v1,v2,v3) - q*div(du1,du2,du3) - 1e-10*dp*q)
    - int3d(Th)(-(mu*(grad(u1)'*grad(v1)+grad(u2)'*grad(v2)+grad(u3)'*grad(v3))
      + rho*(ugrad(u1,u2,u3,u1)*v1 + ugrad(u1,u2,u3,u2)*v2 + ugrad(u1,u2,u3,u3)*v3)
      - p*div(v1,v2,v3) - q*div(u1,u2,u3)))
    + on(1, 2, du1=0, du2=0, du3=0);
  u1[] += du1[]; u2[] += du2[]; u3[] += du3[]; p[] += dp[];
  real nr = sqrt(du1[]'*du1[] + du2[]'*du2[] + du3[]'*du3[]);
  cout << "newton " << it << " |du| " << nr << endl;
  if (nr < 1e-7 * unorm) break; // relative Newton update 1e-7 (FreeFEM's UMFPACK stagnates near 1e-7..1e-6)
}
cout << "FFNEWTON " << (clock() - t0) << endl;
// WSS at the wall vertices (r = 1.5 mm) of the middle third: mu |du_z/dn| with n radial
real L = 15e-3, err = 0;
Vh wz = mu*abs(dx(u3)*x/sqrt(x^2+y^2+1e-30) + dy(u3)*y/sqrt(x^2+y^2+1e-30));
int[int] lab = [1];
// reference from FreeFEM's own discrete inflow and cap area, as for lumen: 4 mu Q_h / (pi R_h^3)
real Qff = abs(int2d(Th, 2)(u3)), Aff = int2d(Th, 2)(1.), Rff = sqrt(Aff/pi);
real tau = 4*mu*Qff/(pi*Rff^3);
cout << "FFTAU " << tau << " lumen " << $tau << endl;
for (int i = 0; i < Th.nv; i++) {
  real xx = Th(i).x, yy = Th(i).y, zz = Th(i).z;
  if (abs(sqrt(xx^2 + yy^2) - 1.5e-3) < 1e-9 && zz >= L/3 && zz <= 2*L/3) err = max(err, abs(wz(xx, yy, zz) - tau)/tau);
}
cout << "FFWSSERR " << err << endl;
EOF2
/usr/bin/time -f "%e %M %U %S" -o "$work/fftime" FreeFem++ -nw "$work/ns.edp" > "$work/fflog" 2>&1 || { echo "FreeFem++ failed:"; tail -5 "$work/fflog"; exit 0; }
read -r fft ffmem ffu ffs < "$work/fftime"
fferr=$(grep "^FFWSSERR" "$work/fflog" | tail -n 1 | awk '{print $2}')
ffnewton=$(grep -c "^newton " "$work/fflog" || true)
for mode in $MODES; do
  [ -f "$work/out${mode}1/summary.json.tau" ] || continue
  read -r _ lerr lcpu lt < "$work/out${mode}1/summary.json.tau" || true
  python3 - "$lt" "$lerr" "$fft" "$fferr" "$ffmem" "$lcpu" "$ffu" "$ffs" "$mode" "$ffnewton" <<'PY'
import sys
lt, le, ft, fe, fm = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5]) / 1024
lc, fc = float(sys.argv[6]), float(sys.argv[7]) + float(sys.argv[8])
print("medium mesh, lumen %s: %.2f s wall, %.2f s CPU (WSS error %.3f %%); FreeFEM++ (%s Newton steps) %.2f s wall, %.2f s CPU, %.0f MB (WSS error %.3f %%): lumen %.1fx faster (wall), %.1fx (CPU)" % (sys.argv[9], lt, lc, 100 * le, sys.argv[10], ft, fc, fm, 100 * fe, ft / lt, fc / lc))
print("target (>= 10x CPU at equal or better WSS error), lumen %s: %s" % (sys.argv[9], "met" if fc / lc >= 10 and le <= fe else "NOT met"))
PY
done

#!/usr/bin/env bash
# Solver (suite 'long', scripts/setup.sh longtest): the aortic-arch phantom (mm) meshed with a boundary layer by the
# pipeline (lumen mesh: repair, remesh to TRIANGLES requested wall triangles, 2 prism layers split into tets, TetGen
# core) and solved at Re = 450 with the DEFAULT options: FGMRES + field-split Schur (grad-div Schur approximation,
# P2 -> P1 p-multigrid velocity block since session 7), inexact Newton (Eisenstat-Walker) after up to 10 Picard (Oseen) steps, adaptive Re
# continuation.  One meson test per mesh (solver_arch_1500, _2450, _3000: the meshes of docs/solver.md, 'Arch at
# Re 450'); each takes 2.5-4 CPU minutes, hence suite 'long'.
# Usage: test_arch_iterative.sh TRIANGLES [direct]
# Asserts: the Stokes guess and the final Newton solve at Re 450 converged (SNES reason CONVERGED_*) with no retried
# continuation step, Picard steps were taken, the Newton residual dropped by >= 1e8, the preconditioner was the
# field split, mass balance (inflow = sum of outflows) to 1e-8.  With 'direct': the same mesh solved with -ns_direct
# (MUMPS; with the same Picard steps: -ns_direct's default Newton from the Stokes guess stagnated on the 2450 mesh,
# residual 1.6e-5 after 14 iterations and 158 CPU s, docs/solver.md), and the wall shear stress of the iterative solve equals the direct one to 1e-6 relative (L2 over the wall
# nodes, and max); the flow is plausible (inlet mean pressure and the descending aorta's flow share, against the
# figures below).  Prints the figures: unknowns, Newton / Picard / Krylov iterations, CPU and wall time, memory.
set -u
exe=${LUMEN_EXE:?}
tri=${1:?usage: test_arch_iterative.sh TRIANGLES [direct]}
direct=${2:-}
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() { if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1"; fi; }
cpu() { /usr/bin/time -f '%U %S %e %M' -o "$tmp/t.$1" "${@:2}"; }

cpu phantom "$exe" phantom arch -phantom_spacing 1.0 -o "$tmp/arch.stl" > "$tmp/log.phantom" 2>&1
cpu mesh "$exe" mesh "$tmp/arch.stl" -o "$tmp/arch.msh" -remesh_triangles "$tri" -bl_layers 2 > "$tmp/log.mesh" 2>&1
rc=$?
check "lumen mesh exits 0 (rc $rc)" "[ $rc -eq 0 ] && [ -s '$tmp/arch.msh' ]"
grep -h '^volume:' "$tmp/log.mesh" | tail -n 1
cpu iter "$exe" solve "$tmp/arch.msh" -o "$tmp/iter" -mesh_unit mm -ns_re 450 > "$tmp/log.iter" 2>&1
rc=$?
check "default solve exits 0 (rc $rc)" "[ $rc -eq 0 ] && [ -s '$tmp/iter/summary.json' ]"
[ $rc -eq 0 ] || tail -n 5 "$tmp/log.iter"
if [ "$direct" = direct ]; then
  cpu direct "$exe" solve "$tmp/arch.msh" -o "$tmp/direct" -mesh_unit mm -ns_re 450 -ns_direct -ns_picard_its 10 > "$tmp/log.direct" 2>&1
  rc=$?
  check "-ns_direct solve exits 0 (rc $rc)" "[ $rc -eq 0 ] && [ -s '$tmp/direct/wall.vtp' ]"
fi
out=$($py - "$tmp" "$tri" "$direct" <<'PY'
import json, math, os, re, sys
d, tri, direct = sys.argv[1], sys.argv[2], sys.argv[3] == "direct"
s = json.load(open(d + "/iter/summary.json"))
sv = s["solver"]; h = s["history"]
newton = [x for x in h if x["step"] == "newton"]
kpn = sum(x["krylov_its"] for x in newton) / max(1, sum(x["newton_its"] for x in newton))
conv = [x for x in newton if x["reason"].startswith("CONVERGED")]
drop = min(x["residual0"] / max(x["residual"], 1e-300) for x in conv) if conv else 0
ok_reason = h[0]["reason"].startswith("CONVERGED") and h[-1]["reason"].startswith("CONVERGED") and h[-1]["inflow_scale"] == 1 and sv.get("failed_steps", 1) == 0
t = {}
for k in ("phantom", "mesh", "iter", "direct"):
    if os.path.exists(d + "/t." + k):
        u, sy, e, m = open(d + "/t." + k).read().split()[-4:]; t[k] = (float(u) + float(sy), float(e), int(m) / 1024)
print("arch %s triangles, Re 450: %d tets, %d unknowns; default: %d Newton iterations (%d Picard), %d Krylov (%.1f per Newton step at Re > 0), residual drop %.1e, %d retried continuation steps, reasons %s; mass imbalance %.1e"
      % (tri, s["mesh"]["tetrahedra"], s["mesh"]["unknowns"], sv["newton_its"], sv.get("picard_its", 0), sv["krylov_its"], kpn, drop, sv.get("failed_steps", 0), ",".join(x["reason"] for x in h), s["mass_imbalance"]))
print("CPU (wall) s, peak MB: mesh %.1f (%.1f), default solve %.1f (%.1f) %.0f MB" % (t["mesh"][0], t["mesh"][1], t["iter"][0], t["iter"][1], t["iter"][2])
      + (", -ns_direct solve %.1f (%.1f) %.0f MB" % t["direct"] if "direct" in t else ""))
rel = mx = 0
if direct:
    def arr(path, n):
        m = re.search(r'Name="%s"[^>]*>([^<]*)<' % n, open(path).read()); return [float(v) for v in m.group(1).split()]
    try:
        a = arr(d + "/direct/wall.vtp", "WSS"); b = arr(d + "/iter/wall.vtp", "WSS")
        rel = math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)) / sum(x * x for x in a)) if len(a) == len(b) else 1
        mx = max(abs(x - y) for x, y in zip(a, b)) / max(abs(x) for x in a) if len(a) == len(b) else 1
    except (OSError, AttributeError):
        rel = mx = 1
    print("WSS vs -ns_direct: L2 %.2e, max %.2e" % (rel, mx))
pin = s["mean_pressures"]["inlet"]; share = s["flow_rates"]["outlet_1"] / -s["flow_rates"]["inlet"]
print("inlet mean pressure %.2f Pa, outlet_1 (descending aorta) flow share %.4f" % (pin, share))
print("RESULT %d %d %d %d %.3e %.3e %.3e %d" % (ok_reason, sv["preconditioner"] == "fieldsplit", drop >= 1e8, sv.get("picard_its", 0) > 0, rel, mx, s["mass_imbalance"],
      abs(pin - 7.5) < 2.5 and 0.55 < share < 0.66))
PY
)
echo "$out" | grep -v '^RESULT'
read -r _ okr okp okd okpi rel mx mass okphys <<< "$(echo "$out" | grep '^RESULT')"
check "the Stokes guess and the Newton solve at Re 450 converged (SNES reason), no retried continuation step" "[ '${okr:-0}' = 1 ]"
check "default preconditioner is the field split" "[ '${okp:-0}' = 1 ]"
check "Newton residual dropped by >= 1e8" "[ '${okd:-0}' = 1 ]"
check "Picard steps before Newton (the default)" "[ '${okpi:-0}' = 1 ]"
if [ "$direct" = direct ]; then
  check "WSS matches -ns_direct to 1e-6 (L2 ${rel:-none}, max ${mx:-none})" "$py -c 'import sys; sys.exit(0 if float(\"${rel:-1}\") < 1e-6 and float(\"${mx:-1}\") < 1e-6 else 1)'"
fi
# the flow itself, against independent figures: the pipeline meshes of 1500 / 2450 / 3000 triangles give an inlet
# mean pressure of 8.3 / 7.2 / 6.9 Pa and an outlet_1 share of 0.607 / 0.607 / 0.603, an isotropic 11.6k-tet mesh of
# the finer phantom (spacing 0.5) 7.2 Pa; the size-field defect fixed in session 7 gave 24-285 Pa on such meshes
check "plausible flow: inlet mean pressure 7.5 +- 2.5 Pa, outlet_1 flow share in (0.55, 0.66)" "[ '${okphys:-0}' = 1 ]"
check "mass balance 1e-8 (${mass:-none})" "$py -c 'import sys; sys.exit(0 if float(\"${mass:-1}\") < 1e-8 else 1)'"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

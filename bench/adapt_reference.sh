#!/usr/bin/env bash
# Is the fine isotropic reference of the adaptation loop (bench/adapt_loop.sh) converged?  A sequence of
# isotropic all-tetrahedral meshes of the aortic-arch phantom (remeshed walls of TRIS wall triangles,
# `lumen volume -volume_no_layers`), each solved at Re = 450 (Newton from the start mesh's solution interpolated
# onto it, `lumen adapt start.msh -adapt_cycles 0 -adapt_reference M`), the |WSS| along the same section as the
# loop's; prints per mesh: tets, wall triangles, unknowns, Newton its, CPU time and memory, L2 of its profile vs
# the finest and vs the next finer, and the observed order p = ln(d12/d23)/ln(h1/h2) of the three finest (h the
# mean wall edge ~ sqrt(wall area / wall triangles)) with the Richardson estimate d23/(r^p - 1) of the finest
# mesh's own error.  Profiles: bench/adapt_profile.py (one common centre and angle for all meshes).
#   bench/adapt_reference.sh [WORKDIR]        (long: the 48.2k-tet solve is ~4 min CPU, 2.4 GB, the 92.3k-tet one
#   ~27 min CPU, 6.0 GB; not in the suite)
# Session 8's finer level: TRIS="3000 6000 9000 14000 20000" (155.6k tets, 708 874 unknowns): MUMPS needs 11.8 GB
# for the factors (1.29e9 entries; no METIS in this MUMPS, PORD ordering; BLR at 1e-6 compresses nothing), peak
# 12.9 GB with -ns_direct, 4 634 s CPU, 10 Newton its, 4 LU (docs/adapt.md, session 8); 28 000 triangles (251k tets) does not fit.
# (-ns_refactor_its 25 in FLOW_OPTS was meant to spare refactorisations, ~20 min each there: measured, it did not, 4 LU
# as with the default; GMRES with a stale LU took 54-77 iterations in the damped Newton steps.)
# Env: PHANTOM_OPTS (options of `lumen phantom arch`, default "-phantom_noise 0 -phantom_spacing 0.25 -phantom_blur 2":
# a smooth wall, the same geometry at every remesh level; "" is the noisy default phantom of sessions 5-6),
# TRIS (wall triangles of the remeshed surfaces, "3000 6000 9000 14000"; the first is the start mesh; the
# finest is the loop's reference, bench/adapt_loop.sh FINE_TRI, whose default is 20000 since session 8: add 20000 to
# TRIS to judge that reference),
# FLOW_OPTS (solver options, "-ns_direct -ns_curved_wall"), TAG (suffix of the output names, "c").
# Meshes WORKDIR/iso<T>.msh that exist are used as they are (e.g. those of bench/adapt_loop.sh).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
lumen=${LUMEN_EXE:-$here/build/lumen}
work=${1:-/tmp/lumen_adapt_loop}
tris=(${TRIS:-3000 6000 9000 14000})
flowopts=${FLOW_OPTS:--ns_direct -ns_curved_wall}
tag=${TAG:-c}
plane=13,28,30,0,0,1
ref=30,28,30
mkdir -p "$work"
cd "$work"
t() { /usr/bin/time -f "%U+%S s cpu %e s wall %M KB" -o "$1.time" "${@:2}"; }
. "$here/bench/adapt_phantom.sh"   # the phantom and its repair in WORKDIR (PHANTOM_OPTS)
for T in "${tris[@]}"; do
  [ -s iso$T.msh ] && continue
  [ -s surf_iso$T.vtp ] || "$lumen" remesh rep.vtp -o surf_iso$T.vtp -remesh_map conformal -remesh_triangles "$T" > remesh_iso$T.log 2>&1
  "$lumen" volume surf_iso$T.vtp -o iso$T.msh -volume_no_layers > volume_iso$T.log 2>&1
done
start=iso${tris[0]}.msh
for T in "${tris[@]:1}"; do
  [ -s iso$T${tag}_reference_section.csv ] && continue
  t iso$T$tag nice -n 5 "$lumen" adapt "$start" -o iso$T$tag.mesh -adapt_cycles 0 -adapt_reference iso$T.msh \
    -adapt_section "$plane" -adapt_section_ref "$ref" -mesh_unit mm -ns_re 450 $flowopts -snes_monitor > iso$T$tag.log 2>&1
done
/usr/bin/python3 - "$here/bench" "$ref" "$tag" "${tris[@]}" <<'PY'
import math, re, sys
sys.path.insert(0, sys.argv[1])
import adapt_profile as ap
refpoint = [float(v) for v in sys.argv[2].split(",")]
tag, tris = sys.argv[3], sys.argv[4:]
rows = []  # (T, tets, wall_tri, unknowns, newton, cpu, mem, csv)
def info(log, which):
    m = re.search(r"adapt %s -?\d+: \d+ points, (\d+) tets, (\d+) unknowns, (\d+) Newton its.*?(\d+) wall triangles, wall WSS mean ([0-9.e+-]+)" % which, open(log).read())
    return m.groups() if m else ("?",) * 5
first = "iso%s%s" % (tris[1], tag)
tets, unk, its, wt, _ = info(first + ".log", "cycle")
rows.append((tris[0], tets, wt, unk, its, "-", "-", first + "_cycle0_section.csv"))
for T in tris[1:]:
    b = "iso%s%s" % (T, tag)
    tets, unk, its, wt, _ = info(b + ".log", "reference")
    tm = open(b + ".time").read().split()
    rows.append((T, tets, wt, unk, its, tm[0], "%.1f GB" % (float(tm[6]) / 1e6), b + "_reference_section.csv"))
fine = ap.load(rows[-1][7])
fr = ap.frame(fine, refpoint)
S = [ap.sample(ap.profile(ap.load(r[7]), fr)) for r in rows]
# mean wall edge ~ sqrt(area/ntri), area the same surface: h ~ ntri^-1/2
h = [1 / math.sqrt(float(r[2])) for r in rows]
print("%8s %8s %9s %9s %7s %14s %8s %10s %11s %12s" % ("wall_tri", "tets", "wall_tri", "unknowns", "newton", "cpu_s(total)", "mem", "h/h_fine", "L2_vs_fine", "L2_vs_next"))
for i, r in enumerate(rows):
    dn = "%.2f%%" % (100 * ap.l2(S[i], S[i + 1])) if i + 1 < len(rows) else "-"
    print("%8s %8s %9s %9s %7s %14s %8s %10.2f %10.2f%% %12s" % (r[0], r[1], r[2], r[3], r[4], r[5], r[6], h[i] / h[-1], 100 * ap.l2(S[i], S[-1]), dn))
def order(i):  # observed order of the triple i, i+1, i+2 (NaN when the differences do not fall)
    d12, d23 = ap.l2(S[i], S[i + 1]), ap.l2(S[i + 1], S[i + 2])
    r12, r23 = h[i] / h[i + 1], h[i + 1] / h[i + 2]
    def g(p): return (r12 ** p - 1) * r23 ** p / (r23 ** p - 1) - d12 / d23
    lo, hi, p = 0.05, 8.0, float("nan")
    if g(lo) < 0 < g(hi):
        for _ in range(100):
            p = 0.5 * (lo + hi)
            if g(p) > 0: hi = p
            else: lo = p
    return d12, d23, r12, r23, p
for i in range(len(rows) - 3):  # the coarser triples (the finest one below)
    d12, d23, r12, r23, p = order(i)
    print("adapt_reference: triple %s/%s/%s: d12 %.2f%%, d23 %.2f%%: observed order p = %.2f, Richardson estimate of the error of the %s mesh %.2f%%" % (rows[i][0], rows[i + 1][0], rows[i + 2][0], 100 * d12, 100 * d23, p, rows[i + 2][0], 100 * d23 / (r23 ** p - 1)))
if len(rows) >= 3:
    # the finest triple; observed order with unequal ratios: d12/d23 = (r12^p - 1) r23^p / (r23^p - 1)
    d12, d23, r12, r23, p = order(len(rows) - 3)
    est = d23 / (r23 ** p - 1) if p == p else float("nan")
    if p == p:  # the Richardson-extrapolated profile f3 + (f3 - f2)/(r23^p - 1) on the common angles
        with open("iso%s%s_extrapolated.csv" % (tris[-1], tag), "w") as f:
            f.write("angle_deg,wss_magnitude\n")
            for a, w2, w3 in zip(ap.GRID, S[-2], S[-1]): f.write("%.6f,%.8g\n" % (a, w3 + (w3 - w2) / (r23 ** p - 1)))
        print("adapt_reference: wrote iso%s%s_extrapolated.csv (angles about the finest profile's centre)" % (tris[-1], tag))
    print("adapt_reference: d12 %.2f%%, d23 %.2f%% (h ratios %.2f, %.2f): observed order p = %.2f; Richardson estimate of the finest mesh's own L2 error %.2f%%" % (100 * d12, 100 * d23, r12, r23, p, 100 * est))
    # asymptotic?  the differences fall level by level and the observed orders of successive triples agree
    # (within a factor 1.5, p > 0.5): only then is the Richardson estimate of the finest mesh's error a measurement
    ps = [order(i)[4] for i in range(len(rows) - 2)]
    ds = [ap.l2(S[i], S[i + 1]) for i in range(len(rows) - 1)]
    falling = all(ds[i + 1] < ds[i] for i in range(len(ds) - 1))
    consistent = len(ps) >= 2 and all(q == q and q > 0.5 for q in ps) and max(ps) <= 1.5 * min(ps)
    print("adapt_reference: level differences %s, observed orders of the triples %s: %s" % (" -> ".join("%.2f%%" % (100 * d) for d in ds), ", ".join("%.2f" % q for q in ps),
          "asymptotic (falling, consistent orders): the finest mesh's own error is about %.2f%%" % (100 * est) if falling and consistent else
          "NOT asymptotic (%s): the Richardson estimate is not a measurement" % ("differences not falling" if not falling else "orders inconsistent" if len(ps) >= 2 else "one triple only, no check of the order")))
PY

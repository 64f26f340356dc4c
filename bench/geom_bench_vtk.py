#!/usr/bin/python3
"""Peer figures for bench/geom_bench.sh: VTK's vtkStaticCellLocator on the same STL and the same query
sequences as tests/mesh/test_aabb.c -aabb_bench (closest points in the box and near the surface,
rays from near the centre).  usage: geom_bench_vtk.py FILE.stl [NQUERIES]"""
import math
import sys
import time

import vtk

path = sys.argv[1]
nq = int(sys.argv[2]) if len(sys.argv) > 2 else 100000
r = vtk.vtkSTLReader()
r.SetFileName(path)
r.Update()
pd = r.GetOutput()
t0 = time.process_time()
loc = vtk.vtkStaticCellLocator()
loc.SetDataSet(pd)
loc.BuildLocator()
t1 = time.process_time()
print(f"vtk: {pd.GetNumberOfCells()} triangles, vtkStaticCellLocator build cpu {t1 - t0:.3f} s")
cp = [0.0, 0.0, 0.0]
cid = vtk.reference(0)
sid = vtk.reference(0)
d2 = vtk.reference(0.0)
for npass, name in ((0, "in the box"), (1, "near the surface")):
    s = 0.0
    t0 = time.process_time()
    for q in range(nq):
        u, v, w = (q * 7919) % nq / nq, (q * 104729) % nq / nq, (q * 1299709) % nq / nq
        if npass == 0:
            x = [-1.5 + 3 * u, -1.5 + 3 * v, -1.5 + 3 * w]
        else:
            th, ph, rr = math.pi * u, 2 * math.pi * v, 0.9 + 0.2 * w
            x = [rr * math.sin(th) * math.cos(ph), rr * math.sin(th) * math.sin(ph), rr * math.cos(th)]
        loc.FindClosestPoint(x, cp, cid, sid, d2)
        s += math.sqrt(d2.get())
    t1 = time.process_time()
    print(f"vtk: {nq} closest points {name}: cpu {t1 - t0:.3f} s ({1e6 * (t1 - t0) / nq:.2f} us each incl. Python call overhead, mean distance {s / nq:.6f})")
hits = 0
tt = vtk.reference(0.0)
xx = [0.0, 0.0, 0.0]
pc = [0.0, 0.0, 0.0]
t0 = time.process_time()
for q in range(nq):
    o = [0.5 * ((q * 7919) % nq) / nq - 0.25, 0.5 * ((q * 104729) % nq) / nq - 0.25, 0.0]
    d = [math.cos(q * 0.001), math.sin(q * 0.001), 0.3]
    p2 = [o[k] + 10 * d[k] for k in range(3)]
    hits += loc.IntersectWithLine(o, p2, 1e-12, tt, xx, pc, sid) != 0
t1 = time.process_time()
print(f"vtk: {nq} rays: cpu {t1 - t0:.3f} s ({1e6 * (t1 - t0) / nq:.2f} us each incl. Python call overhead), {hits} hits")

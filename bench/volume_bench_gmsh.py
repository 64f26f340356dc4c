#!/usr/bin/python3
"""Gmsh's boundary-layer pipeline on a capped, tagged surface, for bench/volume_bench.sh.

usage: volume_bench_gmsh.py SURFACE.msh OUT.msh NLAYERS FIRST GROWTH SIZE

The wall (physical group "wall") is written as an open STL, then as in Gmsh's own boundary-layer tutorial
(api/boundary_layer.py): merge, classifySurfaces, createGeometry, geo.extrudeBoundaryLayer inward with
NLAYERS layers (heights FIRST * GROWTH^k, recombined: prisms), plane caps on the boundary curves of the
top surfaces, a volume inside, 3D Delaunay.  Gmsh re-meshes the parametrised wall (it cannot close the
caps on the discrete mesh as given): its mesh size is set to SIZE, lumen's mean surface edge length, so
that both meshes have similar surfaces.  Prints the time of each step and in total.
"""
import math
import sys
import time

import gmsh
import meshio
import numpy as np

src, out, n, h0, g, size = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]), float(sys.argv[6])
m = meshio.read(src)
tri = np.vstack([c.data for c in m.cells if c.type == "triangle"])
tags = None
for key in ("gmsh:physical", "cell_tags"):
    if key in m.cell_data:
        tags = np.concatenate([d for d, c in zip(m.cell_data[key], m.cells) if c.type == "triangle"])
        break
wall_id = 1
if m.field_data:
    for name, (pid, dim) in m.field_data.items():
        if name == "wall" and dim == 2:
            wall_id = pid
wall = tri[tags == wall_id] if tags is not None else tri
stl = out + ".wall.stl"
meshio.write(stl, meshio.Mesh(m.points, [("triangle", wall)]))

heights, s = [], 0.0
for k in range(n):
    s += h0 * g ** k
    heights.append(s)

t0 = time.time()
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.merge(stl)
gmsh.model.mesh.classifySurfaces(math.pi, True, True)
gmsh.model.mesh.createGeometry()
gmsh.option.setNumber("Geometry.ExtrudeReturnLateralEntities", 0)
t1 = time.time()
# inward: the wall is outward oriented, so negative heights
e = gmsh.model.geo.extrudeBoundaryLayer(gmsh.model.getEntities(2), [1] * n, [-x for x in heights], True)
top_ent = [x for x in e if x[0] == 2]
top_surf = [x[1] for x in top_ent]
gmsh.model.geo.synchronize()
bnd = gmsh.model.getBoundary(top_ent)
loops = gmsh.model.geo.addCurveLoops([c[1] for c in bnd])
for l in loops:
    top_surf.append(gmsh.model.geo.addPlaneSurface([l]))
gmsh.model.geo.addVolume([gmsh.model.geo.addSurfaceLoop(top_surf)])
gmsh.model.geo.synchronize()
gmsh.option.setNumber("Mesh.MeshSizeMin", size)
gmsh.option.setNumber("Mesh.MeshSizeMax", size)
t2 = time.time()
gmsh.model.mesh.generate(3)
t3 = time.time()
gmsh.write(out)
gmsh.finalize()
print(f"gmsh: setup {t1 - t0:.2f} s, extrusion {t2 - t1:.2f} s, generate(3) {t3 - t2:.2f} s, total {t3 - t0:.2f} s")

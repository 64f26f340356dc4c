#!/usr/bin/python3
"""Writes the analytic adaptation cases of lumen's issue 6 as medit files, so any adapter (lumen adapt,
mmg3d, ...) can run them: a structured unit cube (n^3 cells, 6 tets each, faces tagged 11..16) and the
vertex metric of a planar tanh shock layer (normal size h0 at x = 0.5 growing to ht over delta,
tangential size ht) or an isotropic graded size.
usage: adapt_case.py N KIND OUT_PREFIX [h0 ht delta]   (KIND: shock | iso)"""
import math
import sys

def main():
    n, kind, prefix = int(sys.argv[1]), sys.argv[2], sys.argv[3]
    h0, ht, delta = ([float(a) for a in sys.argv[4:7]] + [0.005, 0.1, 0.05][len(sys.argv[4:7]):])[:3]
    idx = lambda i, j, k: (k * (n + 1) + j) * (n + 1) + i
    pts = [(i / n, j / n, k / n) for k in range(n + 1) for j in range(n + 1) for i in range(n + 1)]
    perms = [(0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)]
    tets = []
    def orient(a, b, c, d):
        u = [b[t] - a[t] for t in range(3)]; v = [c[t] - a[t] for t in range(3)]; w = [d[t] - a[t] for t in range(3)]
        return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])
    for k in range(n):
        for j in range(n):
            for i in range(n):
                for p in perms:
                    o = [i, j, k]; c = [idx(*o)]
                    for s in range(3):
                        o[p[s]] += 1; c.append(idx(*o))
                    if orient(*(pts[q] for q in c)) < 0:
                        c[2], c[3] = c[3], c[2]
                    tets.append(c)
    faces = {}
    outward = [(1, 2, 3), (0, 3, 2), (0, 1, 3), (0, 2, 1)]
    for c in tets:
        for f in outward:
            tri = tuple(c[q] for q in f); key = tuple(sorted(tri))
            faces[key] = None if key in faces else tri
    tris = []
    for tri in faces.values():
        if tri is None:
            continue
        g = [sum(pts[q][t] for q in tri) / 3 for t in range(3)]
        tag = 11 if g[0] < 1e-9 else 12 if g[0] > 1 - 1e-9 else 13 if g[1] < 1e-9 else 14 if g[1] > 1 - 1e-9 else 15 if g[2] < 1e-9 else 16
        tris.append((tri, tag))
    with open(prefix + ".mesh", "w") as f:
        f.write("MeshVersionFormatted 2\nDimension 3\nVertices\n%d\n" % len(pts))
        f.write("".join("%.17g %.17g %.17g 0\n" % p for p in pts))
        f.write("Tetrahedra\n%d\n" % len(tets))
        f.write("".join("%d %d %d %d 1\n" % tuple(q + 1 for q in c) for c in tets))
        f.write("Triangles\n%d\n" % len(tris))
        f.write("".join("%d %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1, tag) for t, tag in tris))
        f.write("End\n")
    with open(prefix + ".sol", "w") as f:
        f.write("MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n%d\n1 3\n" % len(pts))
        for x, y, z in pts:
            if kind == "iso":
                d = math.sqrt((x - .5) ** 2 + (y - .5) ** 2 + (z - .5) ** 2)
                h = h0 + (ht - h0) * min(d / 0.8, 1.0); m = 1 / (h * h)
                f.write("%.17g 0 %.17g 0 0 %.17g\n" % (m, m, m))
            else:
                hn = min(h0 + (ht - h0) * abs(math.tanh((x - 0.5) / delta)), ht)
                f.write("%.17g 0 %.17g 0 0 %.17g\n" % (1 / hn ** 2, 1 / ht ** 2, 1 / ht ** 2))
        f.write("End\n")
    print("adapt_case: wrote %s.mesh (%d points, %d tets, %d triangles) and %s.sol" % (prefix, len(pts), len(tets), len(tris), prefix))

main()

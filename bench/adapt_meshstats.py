#!/usr/bin/python3
"""Wall resolution of a medit .mesh near the section plane z = Z0 of bench/adapt_loop.sh: wall triangles
(boundary triangles of the most frequent tag) whose centroid is within DZ of the plane and within R of the
section centre: their count, mean edge length, and the wall-normal height 3V/A of the tetrahedra on them.
   adapt_meshstats.py MESH [Z0=30] [DZ=6] [CX,CY=14.6,29.1] [R=16]"""
import math, sys
from collections import Counter


def read_medit(path):
    tok = open(path).read().split()
    i, V, T, K = 0, [], [], []
    while i < len(tok):
        w = tok[i]
        if w == "Vertices":
            n = int(tok[i + 1]); i += 2
            V = [tuple(float(x) for x in tok[i + 4 * k:i + 4 * k + 3]) for k in range(n)]; i += 4 * n
        elif w == "Triangles":
            n = int(tok[i + 1]); i += 2
            T = [tuple(int(x) for x in tok[i + 4 * k:i + 4 * k + 4]) for k in range(n)]; i += 4 * n
        elif w == "Tetrahedra":
            n = int(tok[i + 1]); i += 2
            K = [tuple(int(x) - 1 for x in tok[i + 5 * k:i + 5 * k + 4]) for k in range(n)]; i += 5 * n
        else:
            i += 1
    return V, T, K


def stats(path, z0=30.0, dz=6.0, cx=14.6, cy=29.1, R=16.0):
    V, T, K = read_medit(path)
    wall = Counter(t[3] for t in T).most_common(1)[0][0]
    face = {}
    for k, t in enumerate(K):
        for j in range(4):
            f = tuple(sorted(t[:j] + t[j + 1:]))
            face[f] = (k, t[j])
    sub = lambda a, b: [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    cross = lambda a, b: [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    norm = lambda a: math.sqrt(a[0] ** 2 + a[1] ** 2 + a[2] ** 2)
    edges, heights, ntri = [], [], 0
    for t in T:
        if t[3] != wall: continue
        p = [V[t[j] - 1] for j in range(3)]
        c = [sum(q[d] for q in p) / 3 for d in range(3)]
        if abs(c[2] - z0) > dz or math.hypot(c[0] - cx, c[1] - cy) > R: continue
        ntri += 1
        for j in range(3): edges.append(norm(sub(p[j], p[(j + 1) % 3])))
        f = tuple(sorted(x - 1 for x in t[:3]))
        if f in face:
            n = cross(sub(p[1], p[0]), sub(p[2], p[0])); A = norm(n)
            h = abs(sum(n[d] * (V[face[f][1]][d] - p[0][d]) for d in range(3))) / A
            heights.append(h)
    heights.sort()
    return {"tets": len(K), "wall": sum(1 for t in T if t[3] == wall), "tag": wall, "near": ntri, "edge": sum(edges) / max(len(edges), 1),
            "emin": min(edges) if edges else 0, "emax": max(edges) if edges else 0, "height": sum(heights) / max(len(heights), 1),
            "hmed": heights[len(heights) // 2] if heights else 0}


def main():
    path = sys.argv[1]
    z0 = float(sys.argv[2]) if len(sys.argv) > 2 else 30.0
    dz = float(sys.argv[3]) if len(sys.argv) > 3 else 6.0
    cx, cy = (float(v) for v in (sys.argv[4] if len(sys.argv) > 4 else "14.6,29.1").split(","))
    R = float(sys.argv[5]) if len(sys.argv) > 5 else 16.0
    s = stats(path, z0, dz, cx, cy, R)
    print("%s: %d tets, %d wall triangles (tag %d); near the section (|z-%g| <= %g): %d wall triangles, edge mean %.2f mm (min %.2f max %.2f), first-tet height mean %.2f median %.2f mm"
          % (path, s["tets"], s["wall"], s["tag"], z0, dz, s["near"], s["edge"], s["emin"], s["emax"], s["height"], s["hmed"]))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""WSS section profiles of bench/adapt_loop.sh and bench/adapt_reference.sh (CSV of `lumen adapt -adapt_section`,
columns angle_deg,x,y,z,wss_magnitude,...).

Every profile is re-parametrised by the azimuth about ONE common centre (the area centroid of the reference
profile's section polygon, in the section plane), zero towards the common reference point, so the same angle
is the same wall position on every mesh (the solver's own angle is about each section's mean crossing point,
which moves with the mesh's point distribution); |WSS| is interpolated linearly in that angle (periodic) onto
720 common angles, and the relative L2 difference is sqrt(sum (a - b)^2 / sum b^2) over them (b the reference).
"""
import csv, math, sys

PLANE_N = (0.0, 0.0, 1.0)


def load(path):
    rows = list(csv.DictReader(open(path)))
    return [(float(r["x"]), float(r["y"]), float(r["z"]), float(r["wss_magnitude"])) for r in rows]


def frame(ref_pts, refpoint):
    """centre (area centroid of the polygon, points in the solver's angular order) and in-plane axes"""
    n = PLANE_N
    e1 = [refpoint[k] for k in range(3)]
    # polygon area centroid in the plane z = const (the bench's planes have normal +z)
    A = cx = cy = 0.0
    m = len(ref_pts)
    for i in range(m):
        x0, y0 = ref_pts[i][0], ref_pts[i][1]
        x1, y1 = ref_pts[(i + 1) % m][0], ref_pts[(i + 1) % m][1]
        c = x0 * y1 - x1 * y0
        A += c; cx += (x0 + x1) * c; cy += (y0 + y1) * c
    A *= 0.5
    c = (cx / (6 * A), cy / (6 * A), ref_pts[0][2])
    d = [e1[k] - c[k] for k in range(3)]
    dn = sum(d[k] * n[k] for k in range(3))
    d = [d[k] - dn * n[k] for k in range(3)]
    l = math.sqrt(sum(x * x for x in d))
    e1 = [x / l for x in d]
    e2 = [n[1] * e1[2] - n[2] * e1[1], n[2] * e1[0] - n[0] * e1[2], n[0] * e1[1] - n[1] * e1[0]]
    return c, e1, e2, abs(A)


def profile(pts, fr):
    c, e1, e2, _ = fr
    out = []
    for x, y, z, w in pts:
        r = (x - c[0], y - c[1], z - c[2])
        a = math.degrees(math.atan2(sum(r[k] * e2[k] for k in range(3)), sum(r[k] * e1[k] for k in range(3)))) % 360.0
        out.append((a, w))
    return sorted(out)


def at(rows, a):
    n = len(rows)
    for i in range(n):
        a0, w0 = rows[i]
        a1, w1 = rows[(i + 1) % n]
        if i == n - 1: a1 += 360
        aa = a if a >= a0 else a + 360
        if a0 <= aa <= a1: return w0 + (w1 - w0) * (aa - a0) / max(a1 - a0, 1e-12)
    return rows[0][1]


GRID = [0.5 * k for k in range(720)]


def sample(rows):
    return [at(rows, a) for a in GRID]


def l2(a, b):
    """relative L2 difference of sampled profiles a (test) and b (reference)"""
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)) / sum(y * y for y in b))


def geometry(pts, fr):
    """number of points, equivalent radius sqrt(area/pi) of the section polygon, radius range about the
    common centre, mean |WSS| (over the common angles)"""
    c = fr[0]
    _, _, _, A = frame(pts, (c[0] + 1, c[1], c[2]))
    R = [math.hypot(p[0] - c[0], p[1] - c[1]) for p in pts]
    return len(pts), math.sqrt(A / math.pi), min(R), max(R)


def fourier(samples, modes=8):
    """the first modes of the Fourier series of a profile sampled on GRID (a smooth stand-in for it)"""
    n = len(samples)
    co = []
    for k in range(modes + 1):
        a = sum(w * math.cos(2 * math.pi * k * i / n) for i, w in enumerate(samples)) * 2 / n
        b = sum(w * math.sin(2 * math.pi * k * i / n) for i, w in enumerate(samples)) * 2 / n
        co.append((a / 2 if k == 0 else a, b))
    return lambda ang: sum(a * math.cos(math.radians(k * ang)) + b * math.sin(math.radians(k * ang)) for k, (a, b) in enumerate(co))


def sampler_floor(pts, fr, smooth):
    """the sampler's own error on this mesh: the smooth profile taken at this section's points and
    interpolated linearly in angle, as the measured one is, against the smooth profile itself"""
    rows = sorted((a, smooth(a)) for a, _ in profile(pts, fr))
    exact = [smooth(a) for a in GRID]
    return l2(sample(rows), exact)


def main():
    # adapt_profile.py REFX,REFY,REFZ FINE.csv A.csv [B.csv ...]: L2 of each vs FINE, and geometry
    refpoint = [float(v) for v in sys.argv[1].split(",")]
    fine = load(sys.argv[2])
    fr = frame(fine, refpoint)
    fs = sample(profile(fine, fr))
    smooth = fourier(fs)
    for p in sys.argv[2:]:
        pts = load(p)
        s = sample(profile(pts, fr))
        n, req, rmin, rmax = geometry(pts, fr)
        print("%-40s %4d points, R_eq %.3f mm, R %.3f..%.3f, mean |WSS| %.4f Pa, sampler floor %.2f%%, L2 vs %s %.2f%%"
              % (p, n, req, rmin, rmax, sum(s) / len(s), 100 * sampler_floor(pts, fr, smooth), sys.argv[2], 100 * l2(s, fs)))


if __name__ == "__main__":
    main()

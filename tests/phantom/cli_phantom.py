#!/usr/bin/env python3
"""`lumen phantom` end to end: each phantom is written as STL and checked by the independent checker
(/work/shared/tools/meshcheck.py, via ../shared/tools beside the source root): 0 non-manifold edges,
the expected number of boundary loops (Euler characteristic 2 - loops for a connected genus-0 surface),
slivers (kappa min small); the same seed gives the same bytes, another seed other bytes; bad input gives a
clear error, a non-zero exit and no output file.  Prints "N passed, N failed"."""
import json, os, subprocess, sys, tempfile

exe = os.environ.get("LUMEN_EXE", "build/lumen")
root = os.environ.get("LUMEN_SOURCE_ROOT", ".")
meshcheck = os.path.join(root, "..", "shared", "tools", "meshcheck.py")
passed = failed = 0


def expect(cond, msg):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print("FAIL:", msg, file=sys.stderr)


def run(args):
    return subprocess.run([exe] + args, capture_output=True, text=True)


def check(path):
    r = subprocess.run(["/usr/bin/python3", meshcheck, path, "--json"], capture_output=True, text=True)
    return json.loads(r.stdout) if r.returncode == 0 else None


tmp = tempfile.mkdtemp(prefix="lumen_phantom_")
cases = [("arch", ["-phantom_spacing", "1.5"], 5), ("pipe", ["-phantom_spacing", "0.8"], 2),
         ("bifurcation", ["-phantom_spacing", "0.5", "-phantom_crotch", "sharp", "-phantom_open", "0"], 0), ("pipe", ["-phantom_exact", "1"], 2)]
for name, opts, loops in cases:
    out = os.path.join(tmp, name + ".stl")
    r = run(["phantom", name, "-o", out] + opts)
    expect(r.returncode == 0 and os.path.exists(out), f"{name} {opts}: exit {r.returncode}: {r.stderr.strip()}")
    if r.returncode:
        continue
    m = check(out)
    expect(m is not None, f"{name}: meshcheck failed")
    if not m:
        continue
    s = m["surface"]
    expect(s["nonmanifold_edges"] == 0, f"{name} {opts}: {s['nonmanifold_edges']} non-manifold edges")
    expect(s["euler_characteristic"] == 2 - loops, f"{name} {opts}: Euler characteristic {s['euler_characteristic']}, expected {2 - loops}")
    expect((s["boundary_edges"] == 0) == (loops == 0), f"{name} {opts}: {s['boundary_edges']} boundary edges")
    if "-phantom_exact" in opts:
        expect(m["kappa"]["min"] > 0.9, f"exact pipe: kappa min {m['kappa']['min']}")
    else:
        expect(m["kappa"]["min"] < 0.02, f"{name}: kappa min {m['kappa']['min']} (expected marching-cubes slivers)")
    print(f"{name:12s} {' '.join(opts):50s} {m['triangles']:7d} triangles, kappa min {m['kappa']['min']:.2e}, Euler {s['euler_characteristic']}")

# determinism: same seed -> same bytes; other seed -> other bytes (and the open aneurysm passes meshcheck)
a, b, c = (os.path.join(tmp, f"det{k}.stl") for k in range(3))
for path, seed in ((a, "5"), (b, "5"), (c, "6")):
    r = run(["phantom", "aneurysm", "-phantom_spacing", "0.5", "-phantom_seed", seed, "-o", path])
    expect(r.returncode == 0, f"aneurysm seed {seed}: exit {r.returncode}")
m = check(a) if os.path.exists(a) else None
expect(m is not None and m["surface"]["nonmanifold_edges"] == 0 and m["surface"]["euler_characteristic"] == 0, f"open aneurysm: {m and m['surface']}")
if all(os.path.exists(p) for p in (a, b, c)):
    da, db, dc = (open(p, "rb").read() for p in (a, b, c))
    expect(da == db, "same seed: different bytes")
    expect(da != dc, "another seed: same bytes")

# errors: message naming the problem, non-zero exit, no output
bad = [(["phantom", "heart"], "unknown phantom"), (["phantom", "arch", "-phantom_spacing", "-2"], "-phantom_spacing"),
       (["phantom", "arch", "-phantom_noise", "nan"], "-phantom_noise")]
for args, word in bad:
    out = os.path.join(tmp, "bad.stl")
    r = run(args + ["-o", out])
    expect(r.returncode != 0 and word in r.stderr and not os.path.exists(out), f"{args}: exit {r.returncode}, stderr {r.stderr.strip()!r}")
r = run(["phantom", "pipe"])
expect(r.returncode != 0 and "-o" in r.stderr, f"no -o: exit {r.returncode}, {r.stderr.strip()!r}")
r = run(["phantom", "-h"])
expect(r.returncode == 0 and "-phantom_spacing" in r.stdout, "phantom -h lists the options")

for f in os.listdir(tmp):
    os.remove(os.path.join(tmp, f))
os.rmdir(tmp)
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)

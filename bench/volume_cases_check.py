#!/usr/bin/python3
"""Issue 4's acceptance checks of one volume mesh, outside lumen's own code (helper of bench/volume_cases.sh).

usage: volume_cases_check.py MESH.msh MESHCHECK.json QUALITY.json LUMEN.log
Reads the MSH 4.1 file with meshio (cells and their physical groups), takes validity and conformity counts
from ../shared/tools/meshcheck.py's JSON and the per-region dihedral angles from `lumen quality -json`,
the full-stack fraction from lumen's log, and checks:
  - every tetrahedron positive (meshcheck and its own signed volumes agree), every prism valid;
  - conforming: no face shared by more than two cells, every one-cell face is a boundary triangle of the
    file and every boundary triangle is a one-cell face (meshcheck's counts), and the boundary triangles
    are tagged only wall / inlet / outlet_k;
  - no overlap: the cells' volumes add up to the volume the boundary encloses (divergence theorem), to
    1e-9 relative (with positive cells and a conforming mesh, a fold or overlap would count twice);
  - caps planar: each cap's points within 1e-9 x the bounding-box diagonal of their least-squares plane;
  - >= 99 % of the wall vertices with the full stack; core (fluid_core) minimum dihedral >= 10 degrees.
Prints one JSON object (the figures and a list of failures).
"""
import json
import re
import sys

import meshio
import numpy as np


def main(argv):
    msh, mcj, qj, logf = argv[1:5]
    m = meshio.read(msh)
    p = np.asarray(m.points, dtype=float)[:, :3]
    mc = json.load(open(mcj))
    q = json.load(open(qj))
    log = open(logf, errors="replace").read()
    names = {int(v[0]): k for k, v in m.field_data.items() if len(v) < 2 or int(v[1]) == 2} if m.field_data else {}
    phys = m.cell_data.get("gmsh:physical")
    tets, prisms, tris, tri_tag = [], [], [], []
    for i, c in enumerate(m.cells):
        tag = phys[i] if phys is not None else np.zeros(len(c.data), dtype=int)
        if c.type == "tetra":
            tets.append(c.data)
        elif c.type == "wedge":
            prisms.append(c.data)
        elif c.type == "triangle":
            tris.append(c.data)
            tri_tag.append(tag)
    T = np.vstack(tets) if tets else np.zeros((0, 4), dtype=int)
    W = np.vstack(prisms) if prisms else np.zeros((0, 6), dtype=int)
    t = np.vstack(tris) if tris else np.zeros((0, 3), dtype=int)
    tt = np.concatenate(tri_tag) if tri_tag else np.zeros(0, dtype=int)
    fail = []
    out = {"tets": int(len(T)), "prisms": int(len(W))}
    # volumes
    vol6 = np.einsum("ij,ij->i", np.cross(p[T[:, 1]] - p[T[:, 0]], p[T[:, 2]] - p[T[:, 0]]), p[T[:, 3]] - p[T[:, 0]]) if len(T) else np.zeros(0)
    vol = float(vol6.sum() / 6)
    minv = float(vol6.min() / 6) if len(T) else float("inf")
    if len(W):
        fail.append("prisms in the file: this check expects the split mesh (prism validity is meshcheck's prism_invalid, tested in tests/volume)")
    ntn = mc.get("tet_nonpositive_volume", 0)
    npi = mc.get("prism_invalid", 0)
    out["min_volume"] = minv
    out["meshcheck_invalid"] = int(ntn + npi)
    if ntn or npi or q.get("tet_nonpositive_volume", 0) or (len(T) and minv <= 0):
        fail.append(f"non-positive cells: meshcheck {ntn} tets {npi} prisms, lumen quality {q.get('tet_nonpositive_volume')}, min volume {minv:.3g}")
    # conformity
    vf = mc.get("volume_faces", {})
    over = vf.get("tri_faces_overshared", 0) + vf.get("quad_faces_overshared", 0)
    notin = vf.get("boundary_faces_not_in_surface", 0)
    nb = vf.get("tri_faces_boundary", 0)
    conf = over == 0 and notin == 0 and nb == len(t) and vf.get("quad_faces_boundary", 0) == 0
    tagnames = sorted({names.get(int(x), str(int(x))) for x in np.unique(tt)})
    bad_tags = [n for n in tagnames if not (n in ("wall", "inlet") or re.fullmatch(r"outlet_\d+", n))]
    if bad_tags:
        conf = False
    out["conforming"] = bool(conf)
    out["boundary_tags"] = tagnames
    if not conf:
        fail.append(f"not conforming: {over} over-shared faces, {notin} one-cell faces not tagged, {nb} one-cell faces vs {len(t)} boundary triangles, quad boundary {vf.get('quad_faces_boundary', 0)}, tags {tagnames}")
    # overlap: enclosed volume
    encl = float(np.einsum("ij,ij->i", p[t[:, 0]], np.cross(p[t[:, 1]], p[t[:, 2]])).sum() / 6) if len(t) else 0.0
    out["volume_cells"], out["volume_enclosed"] = vol, encl
    rel = abs(vol - encl) / abs(encl) if encl else float("inf")
    out["volume_mismatch_rel"] = rel
    if not rel <= 1e-9:
        fail.append(f"cells' volume {vol:.12g} != enclosed {encl:.12g} (overlap or hole, {rel:.2e} relative)")
    # caps
    diag = float(np.linalg.norm(p.max(axis=0) - p.min(axis=0)))
    planar = 0.0
    for g in np.unique(tt):
        n = names.get(int(g), "")
        if n == "wall":
            continue
        ids = np.unique(t[tt == g])
        x = p[ids] - p[ids].mean(axis=0)
        nrm = np.linalg.svd(x, full_matrices=False)[2][-1]
        planar = max(planar, float(np.abs(x @ nrm).max() / diag))
    out["cap_planarity"] = planar
    out["ncaps"] = len([n for n in tagnames if n != "wall"])
    if planar > 1e-9:
        fail.append(f"caps planar to {planar:.2e} relative (> 1e-9)")
    # full stack, core dihedral
    mm = re.search(r"full stack on (\d+) of (\d+) wall vertices \(([0-9.]+) %\)", log)
    out["full_stack_pct"] = float(mm.group(3)) if mm else -1.0
    if not mm or float(mm.group(3)) < 99.0:
        fail.append(f"full stack on {out['full_stack_pct']} % of the wall (< 99 %)")
    rr = re.search(r"reduced stack on (\d+) vertices", log)
    out["reduced_vertices"] = int(rr.group(1)) if rr else 0
    core = [g for g in q.get("groups", []) if g.get("name") == "fluid_core"]
    out["core_min_dihedral"] = float(core[0]["dihedral_min_deg"]) if core else -1.0
    # meshcheck's dihedral figures pair faces of mixed orientation (some angles come out as 180 - angle):
    # the layer's extreme angles are taken from `lumen quality` (checked against numpy on ph_pipe)
    layer = [g for g in q.get("groups", []) if g.get("name") == "fluid_layer"]
    out["layer_min_dihedral"] = float(layer[0]["dihedral_min_deg"]) if layer else -1.0
    out["layer_max_dihedral"] = float(layer[0]["dihedral_max_deg"]) if layer else -1.0
    if not core or out["core_min_dihedral"] < 10:
        fail.append(f"core min dihedral {out['core_min_dihedral']:.2f} deg (< 10)")
    out["fail"] = fail
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv)

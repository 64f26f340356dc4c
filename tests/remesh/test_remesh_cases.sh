#!/bin/sh
# remesh on shared real anatomy through the CLI with both maps at 10k triangles, every issue-3 threshold
# checked by bench/remesh_cases.sh with the independent meshcheck.py: 2-manifold, boundary loops kept
# (closed stays closed), tags kept, kappa_min >= 0.5, kappa_mean >= 0.97, triangle count within 10 %,
# two-sided Hausdorff distance to the input <= 0.5 % of its bounding-box diagonal.
exe=${LUMEN_EXE:-build/lumen}
root=${LUMEN_SOURCE_ROOT:-.}
exec "$root/bench/remesh_cases.sh" "$exe" '^(aorta_closed|aorta_open|carotid|aneurysm)$'

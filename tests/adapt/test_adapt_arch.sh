#!/usr/bin/env bash
# Makes the coarse aortic-arch mesh for test_adapt_arch (lumen phantom arch -> lumen mesh, tetrahedra
# only, ~6000 wall triangles) and runs the test binary (argument 1) on it.
set -eu
exe=${LUMEN_EXE:?}
test_bin=${1:?usage: test_adapt_arch.sh TEST_BINARY}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$exe" phantom arch -o "$tmp/arch.stl" > "$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
"$exe" mesh "$tmp/arch.stl" -o "$tmp/arch.mesh" -remesh_map conformal -remesh_triangles 6000 -volume_no_layers >> "$tmp/log" 2>&1 || { cat "$tmp/log"; exit 1; }
"$test_bin" "$tmp/arch.mesh"

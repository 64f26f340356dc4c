#!/usr/bin/env bash
# Adaptation benchmark (issue 6): the planar tanh shock layer (aspect ratio 20) on the unit cube at
# about 1M output tetrahedra.  Writes the input mesh and metric as medit files (so the same case can be
# run through mmg3d or another adapter: `mmg3d_O3 in.mesh -sol in.sol`), adapts them with lumen,
# prints the throughput (output tets per second, one core) and the quality figures, and cross-checks
# the output with meshcheck.py.
#   bench/adapt_bench.sh [OUTDIR] [SCALE]   (SCALE multiplies all sizes; 1 -> ~1M tets)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-/tmp/lumen_adapt_bench}
scale=${2:-1}
lumen=${LUMEN_EXE:-$here/build/lumen}
mkdir -p "$out"
h0=$(/usr/bin/python3 -c "print(0.0014*$scale)")
ht=$(/usr/bin/python3 -c "print(0.028*$scale)")
/usr/bin/python3 "$here/bench/adapt_case.py" 20 shock "$out/shock_in" "$h0" "$ht" 0.05
start=$(date +%s.%N)
"$lumen" adapt "$out/shock_in.mesh" -adapt_metric "$out/shock_in.sol" -o "$out/shock_out.mesh" -adapt_metric_out "$out/shock_out.sol" "${@:3}" | tee "$out/report.txt"
end=$(date +%s.%N)
tets=$(grep -o 'wrote [^ ]* ([0-9]* points, [0-9]* tets' "$out/report.txt" | grep -o '[0-9]* tets' | grep -o '[0-9]*')
/usr/bin/python3 - "$start" "$end" "$tets" <<'PY'
import sys
s, e, n = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
print("adapt_bench: %d output tets in %.2f s wall (including I/O, on a shared machine): %.0f tets/s" % (n, e - s, n / (e - s)))
PY
grep -o '[0-9.]* s cpu ([0-9]* output tets per cpu second)' "$out/report.txt" | sed 's/^/adapt_bench: adaptation alone: /; s/$/ (target >= 100000 tets per second on one core)/' 
# the quality figures of the output (the adapter's own report, in the input metric interpolated)
awk '/^adapt: output/ {u = $0; sub(/.*max [0-9.e+-]*, /, "", u); sub(/ in .*/, "", u); getline; getline; q = $0; sub(/^ *metric radius ratio /, "", q); print "adapt_bench: quality: " u " unit edges; worst metric radius ratio " q}' "$out/report.txt"
if [ -f /work/shared/tools/meshcheck.py ]; then
  /usr/bin/python3 /work/shared/tools/meshcheck.py "$out/shock_out.mesh" --json > "$out/meshcheck.json" || true
  /usr/bin/python3 - "$out/meshcheck.json" <<'PY'
import json, sys
try:
    d = json.load(open(sys.argv[1]))
except Exception as ex:
    print("meshcheck: could not read its report (%s)" % ex); sys.exit(0)
def find(d, k):
    if isinstance(d, dict):
        for a, b in d.items():
            if a == k: return b
            r = find(b, k)
            if r is not None: return r
    return None
print("meshcheck: min dihedral %s deg, tets below 5 deg %s, overshared faces %s" % (find(d, "dihedral_min_deg"), find(d, "tets_dihedral_below_5deg"), find(d, "tri_faces_overshared")))
PY
fi

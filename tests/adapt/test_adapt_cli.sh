#!/usr/bin/env bash
# lumen adapt on the command line: medit .mesh/.sol in and out, checked by meshcheck.py; bad input
# (metric of the wrong size, no metric) fails with a message and writes nothing.
set -u
exe=${LUMEN_EXE:?}
root=${LUMEN_SOURCE_ROOT:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
check() { if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1"; fi; }

/usr/bin/python3 "$root/bench/adapt_case.py" 4 iso "$tmp/in" 0.08 0.25 > /dev/null
"$exe" adapt "$tmp/in.mesh" -adapt_metric "$tmp/in.sol" -o "$tmp/out.mesh" -adapt_metric_out "$tmp/out.sol" > "$tmp/log" 2>&1
rc=$?
check "adapt exits 0 (rc $rc)" "[ $rc -eq 0 ]"
check "output mesh and metric written" "[ -s '$tmp/out.mesh' ] && [ -s '$tmp/out.sol' ]"
frac=$(grep -o 'adapt: output.*' "$tmp/log" | grep -o '[0-9.]*% in' | grep -o '[0-9.]*')
check "output has >= 90% unit edges (got ${frac:-none}%)" "[ -n '$frac' ] && /usr/bin/python3 -c 'import sys; sys.exit(0 if float(\"$frac\") >= 90 else 1)'"
if [ -f "$root/../shared/tools/meshcheck.py" ]; then
  /usr/bin/python3 "$root/../shared/tools/meshcheck.py" "$tmp/out.mesh" --json > "$tmp/mc.json" 2>/dev/null
  check "meshcheck: no overshared faces, all boundary faces on the surface, positive volumes" "/usr/bin/python3 -c '
import json,sys
d=json.load(open(\"$tmp/mc.json\"))
def f(d,k):
    if isinstance(d,dict):
        for a,b in d.items():
            if a==k: return b
            r=f(b,k)
            if r is not None: return r
vf=f(d,\"volume_faces\") or {}
ok = vf.get(\"tri_faces_overshared\",1)==0 and vf.get(\"boundary_faces_not_in_surface\",1)==0
neg=f(d,\"inverted\") or f(d,\"n_inverted\") or 0
sys.exit(0 if ok and not neg else 1)'"
fi
# the output metric goes back in: a second pass keeps the mesh (nothing to do but polish)
"$exe" adapt "$tmp/out.mesh" -adapt_metric "$tmp/out.sol" -o "$tmp/out2.mesh" > "$tmp/log2" 2>&1
check "the output .mesh/.sol read back (rc $?)" "[ -s '$tmp/out2.mesh' ]"
# a metric with the wrong number of values
head -n 5 "$tmp/in.sol" | sed 's/^125$/124/' > "$tmp/bad.sol"
sed -n '6,129p' "$tmp/in.sol" >> "$tmp/bad.sol"
echo End >> "$tmp/bad.sol"
"$exe" adapt "$tmp/in.mesh" -adapt_metric "$tmp/bad.sol" -o "$tmp/bad.mesh" > "$tmp/log3" 2>&1
rc=$?
check "wrong metric size fails (rc $rc)" "[ $rc -ne 0 ]"
check "with a message naming the files" "grep -q 'bad.sol' '$tmp/log3' && grep -q 'vertices' '$tmp/log3'"
check "and no output" "[ ! -e '$tmp/bad.mesh' ]"
"$exe" adapt "$tmp/in.mesh" -o "$tmp/nometric.mesh" > "$tmp/log4" 2>&1
rc=$?
check "no metric: fails (rc $rc) with a hint" "[ $rc -ne 0 ] && grep -q 'adapt_metric' '$tmp/log4' && [ ! -e '$tmp/nometric.mesh' ]"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

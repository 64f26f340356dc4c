#!/bin/sh
# lumen repair from the command line: a real case with caps and tags written to MSH (physical groups)
# and STL, the report's figures, cap patches given as extra inputs, and bad input / absurd options that
# must fail with a clear message and leave no output file.
set -u
exe=${LUMEN_EXE:-build/lumen}
cases=${LUMEN_SOURCE_ROOT:-.}/../shared/cases
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
ko() { fail=$((fail + 1)); echo "FAIL: $*" >&2; }

# a case with three open ends, written as Gmsh MSH with physical groups
if "$exe" repair "$cases/aorta_vmtk_raw/aorta-surface-open-ends.stl" -o "$tmp/a.msh" > "$tmp/a.log" 2>&1; then ok; else ko "repair to msh: $(cat "$tmp/a.log")"; fi
grep -q "caps 3" "$tmp/a.log" && ok || ko "report names 3 caps: $(cat "$tmp/a.log")"
grep -q "inlet .*area" "$tmp/a.log" && grep -q "outlet_2 .*area" "$tmp/a.log" && ok || ko "report lists inlet and outlets"
grep -q "genus 0" "$tmp/a.log" && grep -q "self-intersections" "$tmp/a.log" && grep -q "welded points" "$tmp/a.log" && ok || ko "report has genus, self-intersections, welding"
for g in wall inlet outlet_1 outlet_2; do grep -q "\"$g\"" "$tmp/a.msh" && ok || ko "msh has physical group $g"; done
# capped coronary model with its cap patches as extra inputs
if "$exe" repair "$cases/coronary_tree/m1_fluid.stl" "$cases"/coronary_tree/BC?.stl -o "$tmp/c.stl" > "$tmp/c.log" 2>&1; then ok; else ko "coronary + patches: $(cat "$tmp/c.log")"; fi
grep -q "caps 7" "$tmp/c.log" && grep -q "154 duplicate" "$tmp/c.log" && ok || ko "coronary: 7 caps from the patches, 154 duplicates: $(cat "$tmp/c.log")"
"$exe" info "$tmp/c.stl" > "$tmp/ci.log" 2>&1
grep -q "boundary edges 0, non-manifold edges 0" "$tmp/ci.log" && ok || ko "coronary output closed: $(cat "$tmp/ci.log")"
# -repair_cap 0 leaves the ends open
"$exe" repair "$cases/aorta_vmtk_raw/aorta-surface-open-ends.stl" -o "$tmp/o.stl" -repair_cap 0 > "$tmp/o.log" 2>&1 && "$exe" info "$tmp/o.stl" > "$tmp/oi.log" 2>&1
grep -q "boundary loops 3" "$tmp/oi.log" && ok || ko "-repair_cap 0 keeps 3 loops: $(cat "$tmp/oi.log")"
# failures: message naming the problem, non-zero exit, no output
printf '' > "$tmp/empty.stl"
printf 'solid x\nendsolid x\n' > "$tmp/notri.stl"
check_fail() { # expected message fragment, then the command's arguments
  msg=$1
  shift
  rm -f "$tmp/bad.stl"
  if "$exe" repair "$@" -o "$tmp/bad.stl" > "$tmp/bad.log" 2>&1; then ko "should fail: $*"; return; fi
  [ -e "$tmp/bad.stl" ] && ko "output written on failure: $*" || ok
  grep -qi -- "$msg" "$tmp/bad.log" && ok || ko "message for $*: wanted '$msg', got: $(cat "$tmp/bad.log")"
}
a="$cases/aorta_vmtk_raw/aorta-surface-open-ends.stl"
check_fail "repair_weld_tol" "$a" -repair_weld_tol -1
check_fail "repair_min_component" "$a" -repair_min_component 1.5
check_fail "repair_max_hole" "$a" -repair_max_hole 7
check_fail "repair_max_handle" "$a" -repair_max_handle -2
check_fail "repair_inlet_point" "$a" -repair_inlet_point 1,2
check_fail "empty.stl" "$tmp/empty.stl"
check_fail "notri.stl" "$tmp/notri.stl"
check_fail "nonexistent" "$tmp/nonexistent.stl"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]

#!/usr/bin/env bash
# The default case: the aortic-arch phantom (made by lumen itself) through every stage that exists:
#   phantom -> repair (caps tagged inlet/outlet_k) -> remesh -> boundary layers + TetGen core -> quality
#   [-> with --solve: steady flow at Re = 450 and WSS (long on 2 cores: ~460k tetrahedra)]
# usage: cases/default/run.sh [LUMEN] [OUTDIR] [--solve]; stage options come from cases/default/options.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lumen=$(readlink -f "${1:-build/lumen}")
out=${2:-out/default}
mkdir -p "$out"
opts=(-options_file "$here/options")
report="$out/report.txt"
: > "$report"
step() { # name, command...
  local name=$1; shift
  local t0=$(date +%s.%N)
  echo "== $name: $*" | tee -a "$report"
  "$@" 2>&1 | tee -a "$report"
  local t1=$(date +%s.%N)
  printf '   (%s: %.1f s)\n' "$name" "$(echo "$t1 - $t0" | bc)" | tee -a "$report"
}
step phantom "$lumen" phantom arch -o "$out/arch_raw.stl" "${opts[@]}"
step repair  "$lumen" repair "$out/arch_raw.stl" -o "$out/arch_repaired.vtp" "${opts[@]}"
step remesh  "$lumen" remesh "$out/arch_repaired.vtp" -o "$out/arch_surface.vtp" "${opts[@]}"
step volume  "$lumen" volume "$out/arch_surface.vtp" -o "$out/arch_volume.msh" "${opts[@]}"
"$lumen" convert "$out/arch_volume.msh" -o "$out/arch_volume.vtu" > /dev/null
step quality "$lumen" quality "$out/arch_volume.msh"
if [ "${3:-}" = "--solve" ]; then
  step solve "$lumen" solve "$out/arch_volume.msh" -o "$out/flow" "${opts[@]}"
fi
echo "default case done: outputs in $out (open *.vtp / *.vtu in ParaView); report: $report" | tee -a "$report"

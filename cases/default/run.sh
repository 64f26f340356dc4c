#!/usr/bin/env bash
# The default case: the aortic-arch phantom through every stage that exists.
# usage: cases/default/run.sh LUMEN OUTDIR
set -euo pipefail
lumen=${1:-build/lumen}
out=${2:-out/default}
mkdir -p "$out"
echo "default case: stages not yet available beyond the mesh core; see docs/" | tee "$out/report.txt"

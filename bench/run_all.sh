#!/usr/bin/env bash
# Runs every benchmark in bench/ (each prints its figures and its ratio against a peer). Long: not part of
# the default test suite.  usage: bench/run_all.sh
set -u
cd "$(dirname "$0")/.."
# each script finds build/ itself
rc=0
for b in bench/*_bench.sh; do
  echo "=== $b"
  bash "$b" || { echo "benchmark $b failed"; rc=1; }
done
exit $rc

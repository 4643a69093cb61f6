#!/usr/bin/env bash
# Fluid benchmark, dfmdem vs YADE FlowEngine, run alternately, N runs each
# (shared/bench/PROTOCOL.md). One thread everywhere.
#   benchmarks/fluid/side_by_side.sh [N] [packing names...]
# Prints every RESULT line; take medians.
set -euo pipefail
cd "$(dirname "$0")/../.."
N=${1:-3}
shift || true
PACKINGS=${*:-"ch3 large"}
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
for p in $PACKINGS; do
  f=../shared/bench/packing-$p.txt
  for v in coarse all; do
    for i in $(seq "$N"); do
      echo "# $p $v run $i"
      ./build/dfmdem bench fluid --packing "$f" --vertices "$v" | grep -E '^(first|re-solve|RESULT)'
      if command -v yade > /dev/null; then
        yade -j1 -n -x benchmarks/fluid/yade_flow_bench.py "$f" "$v" 2>/dev/null | grep '^RESULT'
      fi
    done
  done
done

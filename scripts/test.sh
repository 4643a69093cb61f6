#!/usr/bin/env bash
# Builds dfmdem and runs the default test suite (everything but the "long" label).
# Long validations: ctest --test-dir build -L long --output-on-failure
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
# Tests run side by side and some use 2 OpenMP threads: passive waiting keeps
# an oversubscribed machine from spinning in barriers (results are unchanged).
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}  # CHOLMOD's BLAS, where OpenBLAS provides it
ctest --test-dir build -LE long --output-on-failure --timeout 1500 -j "$(nproc)"

#!/usr/bin/env bash
# Builds dfmdem and runs the default test suite (everything but the "long" label).
# Long validations: ctest --test-dir build -L long --output-on-failure
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build -LE long --output-on-failure --timeout 1500 -j "$(nproc)"

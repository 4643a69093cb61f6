#!/usr/bin/env bash
# Installs, builds and runs the main job on the embedded default scenario.
# Results, ParaView files and plots go to runs/demo (or the folder given).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out="${1:-runs/demo}"
./build/dfmdem run --out "$out" --overwrite   # repeatable: clears its own earlier demo run
echo "results in $(cd "$out" && pwd)"

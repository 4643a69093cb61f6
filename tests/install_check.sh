#!/bin/sh
# `cmake --install` into a scratch prefix, then the installed CLI (a short
# DEM run that draws its plots from PREFIX/share/dfmdem) and the installed
# Python package, each from another directory than the build's.
# Usage: install_check.sh BUILD_DIR SCRATCH_DIR PYTHON EXAMPLE_SCENARIO
set -eu
build=$1 scratch=$2 python=$3 scenario=$4
rm -rf "$scratch"
mkdir -p "$scratch"
cmake --install "$build" --prefix "$scratch/prefix" > "$scratch/install.log"
cd "$scratch"
"$scratch/prefix/bin/dfmdem" run "$scenario" --set 'run.duration="1 ms"' --out "$scratch/run" > "$scratch/run.log" 2>&1
test -f "$scratch/run/plots/timeseries.png" || { echo "installed CLI wrote no plots"; cat "$scratch/run.log"; exit 1; }
PYTHONPATH="$scratch/prefix/lib/python3/dist-packages" "$python" -c \
  'import dfmdem, sys; assert dfmdem.__file__.startswith(sys.argv[1]), dfmdem.__file__; print("installed dfmdem", dfmdem.__version__, "at", dfmdem.__file__)' \
  "$scratch/prefix"

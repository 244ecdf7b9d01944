#!/usr/bin/env bash
# The main job on the bundled data, from a fresh Debian 12 machine: installs the packages, builds
# redmill, and runs the gamma optimizer on the bundled SYNTHETIC paper-like cell
# (datasets/paper_cell: the oriented triaxial campaign processed on the fly -> posture map of
# modes with shapes -> gamma* along the APT slots of slots.apt, at the 15 points they cut).
# Usage: bash scripts/demo.sh [OUTPUT_DIR]      (default: out/)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j "$(nproc)" --target redmill
out=${1:-out}
# The campaign first, on the terminal: optimize replaces its output folder whole and refuses one
# that holds files of anything else, so nothing but optimize writes into it (a second run of this
# script then replaces the first's results).
echo "== redmill campaign summary datasets/paper_cell/campaign.h5"
./build/tools/redmill campaign summary datasets/paper_cell/campaign.h5
echo "== redmill optimize --out $out"
./build/tools/redmill optimize --out "$out"
echo "== results in $out/: plan.csv, gamma_sweep.csv, summary.json, result.h5 and plots"

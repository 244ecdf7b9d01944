#!/usr/bin/env bash
# The main job on the bundled data, from a fresh Debian 12 machine: installs the packages, builds
# redmill, and runs it. Usage: bash scripts/demo.sh [OUTPUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j "$(nproc)" --target redmill
out=${1:-out}
mkdir -p "$out"
for campaign in datasets/*/campaign.h5; do
  [ -f "$campaign" ] || continue
  echo "== redmill campaign summary $campaign"
  ./build/tools/redmill campaign summary "$campaign"
done

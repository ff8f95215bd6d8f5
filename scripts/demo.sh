#!/usr/bin/env bash
# From a fresh clone: install what is missing, build in Release, and render the
# default scene to out/default.exr and out/default.png, printing the ledger.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build --target frustra-render
mkdir -p out
./build/apps/frustra-render data/scenes/default.gltf -o out/default.exr --png out/default.png \
  --ledger-json out/default_ledger.json "$@"
echo "wrote out/default.exr, out/default.png and out/default_ledger.json"

#!/usr/bin/env bash
# frustra against Mitsuba 3's particle tracer on the shared reference scenes
# (glass_sphere, mirror_shadow) and on the glass sphere as a smooth 1,280-face
# mesh: same scene, machine and threads; prints both times to the same error
# and their ratio (see bench/vs_mitsuba.py).
#
#   bench/vs_mitsuba.sh [--threads N] [--max-seconds S] [--scene NAME ...]
#
# Installs what it needs: the build's packages, python3-venv and libllvm19
# (Dr.Jit's LLVM back end) with apt-get, and Mitsuba 3.9.1 from PyPI into a venv
# (FRUSTRA_MITSUBA_VENV, default build/mitsuba-venv). The shared directory is
# FRUSTRA_SHARED (default ../shared, beside the checkout). Takes about 45
# minutes on 2 cores: Mitsuba's part is the long one (the smooth mesh's
# reference, 20,096 spp, is rendered first and kept in out/vs_mitsuba).
set -euo pipefail
cd "$(dirname "$0")/.."
shared=${FRUSTRA_SHARED:-../shared}
venv=${FRUSTRA_MITSUBA_VENV:-build/mitsuba-venv}
[ -d "$shared/refs" ] && [ -d "$shared/tools" ] || { echo "vs_mitsuba.sh: error: $shared has no refs/ and tools/ (set FRUSTRA_SHARED)" >&2; exit 2; }
bash scripts/deps.sh
bash scripts/deps.sh python3-venv libllvm19
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target frustra-render
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -c "import mitsuba, drjit, numpy, OpenEXR" 2>/dev/null ||
  "$venv/bin/pip" install -q mitsuba==3.9.1 drjit==1.5.0 numpy OpenEXR
exec "$venv/bin/python" bench/vs_mitsuba.py --frustra build/apps/frustra-render --shared "$shared" "$@"

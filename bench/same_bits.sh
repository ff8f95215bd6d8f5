#!/usr/bin/env bash
# Renders every shipped and reference scene with one build of frustra and
# writes, per scene, the EXR's checksum and the ledger JSON without timings;
# run it for two builds and diff the two outputs to show a change keeps the bits.
#
#   bench/same_bits.sh BUILD_DIR OUT_DIR [SHARED_DIR]
#   diff -r OUT_A OUT_B && echo same bits
#
# Small images (64 px, 4 spp) on 2 threads: the light pass is the whole pass at
# any resolution, and the camera pass's bits do not depend on the thread count
# (tests/render_test.cpp checks that).
set -euo pipefail
build=$(realpath "$1")
out=$2
here=$(cd "$(dirname "$0")/.." && pwd)
shared=${3:-$here/../shared}
mkdir -p "$out"
render=$build/apps/frustra-render
debug=$build/apps/frustra-debug

scenes=("$here"/data/scenes/*.gltf "$here"/data/refs/*.gltf "$here"/data/debug/*.gltf
        "$here"/data/loader/*.gltf "$here"/data/loader/*.glb "$here"/data/assets/*/*.gltf)
if [[ -d $shared/refs ]]; then scenes+=("$shared"/refs/*.gltf); fi
if [[ -d $shared/repro ]]; then scenes+=("$shared"/repro/*/*.gltf); fi

strip_timings() {  # the ledger and statistics, without the seconds
  python3 -c 'import json,sys
d = json.load(open(sys.argv[1]))
d.get("beams", {}).pop("seconds", None)
print(json.dumps(d, indent=1, sort_keys=True))' "$1"
}

# The candle holder's smooth thick glass grows a tree of millions of beams (each
# curved facet spreads its reflections over the others): it runs on a budget.
budget() { case $1 in *GlassHurricaneCandleHolder*) echo --max-beams 2000000;; esac; }

for scene in "${scenes[@]}"; do
  name=$(realpath --relative-to="$here/.." "$scene" | tr '/' '_')
  log=$out/$name.log
  # shellcheck disable=SC2046
  if "$render" -q -w 64 -s 4 -t 2 $(budget "$scene") -o "$out/$name.exr" --ledger-json "$out/$name.json" \
       "$scene" >"$log" 2>&1; then
    sha256sum <"$out/$name.exr" >"$out/$name.sha256"
    strip_timings "$out/$name.json" >"$out/$name.ledger"
    rm "$out/$name.exr" "$out/$name.json"
    echo "$name: $(cut -c1-16 "$out/$name.sha256")"
  else
    echo "$name: exit $?"
    echo "exit $?" >"$out/$name.failed"
  fi
  rm -f "$log"
done

# The debug app's tree of the debug scene (OBJ and every beam's numbers).
"$debug" --obj "$out/debug_tree.obj" --json "$out/debug_tree.json" \
  "$here/data/debug/mirror_floor.gltf" >/dev/null 2>&1
for f in "$out"/debug_tree.{obj,mtl,json}; do sha256sum <"$f" >"$f.sha256"; rm "$f"; done
echo "debug tree: $(cut -c1-16 "$out/debug_tree.obj.sha256")"

#!/usr/bin/env bash
# check.sh BUILD_DIR WORK_DIR SCENE: installs frustra from BUILD_DIR into a
# prefix under WORK_DIR, builds the consumer against it with find_package, runs it.
set -euo pipefail
build=$1 work=$2 scene=$3
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
# The installed headers are the public API alone: they include one another
# and system headers, never the library's internal ones.
if grep -n '#include "' "$work/prefix/include/frustra/"*.h | grep -v '#include "frustra/'; then
  echo "installed headers include internal ones" >&2
  exit 1
fi
cmake -S "$here" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
LD_LIBRARY_PATH="$work/prefix/lib:${LD_LIBRARY_PATH:-}" "$work/build/consumer" "$scene" "$work/consumer.exr"

#!/usr/bin/env bash
# Runs every libFuzzer target for SECONDS (default 60) on a copy of its seed
# corpus (fuzz/corpus/<target>/, left untouched), with a fixed seed. Fails on
# any finding; the reproducer is kept and its path printed. Builds the targets
# first (build-fuzz/, clang, FRUSTRA_FUZZ=ON) unless FRUSTRA_FUZZ_BUILD=0.
#
# `fuzz/run.sh SECONDS fixed` runs a fixed number of inputs per target instead,
# about SECONDS on this project's 2-core machines: with the fixed seed the run
# is then the same on every machine, so CI cannot pass or fail by its speed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
mode=${2:-time}
# Inputs per second per target, measured (ASan + UBSan build, one core).
rate() {
  case "$1" in
    fuzz_loader) echo 10000 ;;
    fuzz_splitter) echo 240 ;;
    *) echo 2 ;;
  esac
}
if [ "${FRUSTRA_FUZZ_BUILD:-1}" != 0 ]; then
  cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFRUSTRA_FUZZ=ON \
    -DFRUSTRA_BUILD_TESTS=OFF -DFRUSTRA_BUILD_BENCH=OFF -DCMAKE_CXX_COMPILER=clang++ >/dev/null
  cmake --build build-fuzz -j "$(nproc)"
fi
work=$(mktemp -d)
status=0
for corpus in fuzz/corpus/*/; do
  target=$(basename "$corpus")
  mkdir -p "$work/$target" "$work/$target.artifacts"
  cp -r "$corpus". "$work/$target/"
  if [ "$mode" = fixed ]; then
    budget="-runs=$(( $(rate "$target") * seconds ))"
  else
    budget="-max_total_time=$seconds"
  fi
  echo "fuzz: $target ($budget)"
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
      "build-fuzz/fuzz/$target" "$work/$target" "$budget" -seed=1 \
      -rss_limit_mb=2048 -timeout=30 -print_final_stats=1 \
      -artifact_prefix="$work/$target.artifacts/" >"$work/$target.log" 2>&1; then
    tail -n 40 "$work/$target.log"
    echo "fuzz: $target FAILED; reproducer in $work/$target.artifacts/" >&2
    status=1
  else
    grep -E "^Done|stat::number_of_executed_units" "$work/$target.log" | head -2
  fi
done
[ "$status" = 0 ] && rm -rf "$work"
exit "$status"

#!/usr/bin/env bash
# From a fresh clone: install what is missing, build, and run the whole suite
# with ctest; then build it again with clang under AddressSanitizer and
# UndefinedBehaviorSanitizer and run it there too (any report fails the run);
# then run every libFuzzer target for about 60 s (a fixed number of inputs and
# a fixed seed, so the run is the same on any machine) on its seed corpus.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
jobs=$(nproc)

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$jobs"
ctest --test-dir build -j "$jobs" --output-on-failure

if [ "${FRUSTRA_SKIP_SANITIZERS:-0}" != 1 ]; then
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFRUSTRA_SANITIZE=ON \
    -DFRUSTRA_BUILD_BENCH=OFF -DCMAKE_CXX_COMPILER=clang++
  cmake --build build-asan -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --test-dir build-asan -j "$jobs" --output-on-failure -E '^package\.'
fi

if [ "${FRUSTRA_SKIP_FUZZ:-0}" != 1 ]; then
  bash fuzz/run.sh "${FRUSTRA_FUZZ_SECONDS:-60}" fixed
fi

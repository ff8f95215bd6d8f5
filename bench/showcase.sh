#!/usr/bin/env bash
# The showcase scenes (data/scenes and the shared glass_sphere and
# mirror_shadow) rendered as frustra-render renders them, 320 wide: each under
# the double and the filtered kernel on 1 and 2 threads, 3 repetitions in one
# run, interleaved (Google Benchmark, wall time; each light pass is repeated
# for half a second and its median taken). Prints medians, the speed-up from 1
# to 2 threads and the filtered kernel's cost against the double kernel's.
#
#   bench/showcase.sh [--repetitions N] [--filter REGEX]
set -euo pipefail
cd "$(dirname "$0")/.."
reps=3 filter=.
while [ $# -gt 0 ]; do
  case "$1" in
    --repetitions) reps=$2; shift 2 ;;
    --filter) filter=$2; shift 2 ;;
    *) echo "showcase.sh: error: unknown option $1" >&2; exit 2 ;;
  esac
done
bash scripts/deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target frustra_bench
mkdir -p out
json=out/showcase.json
./build/bench/frustra_bench --benchmark_filter="Showcase/.*$filter" --benchmark_repetitions="$reps" \
  --benchmark_report_aggregates_only=true --benchmark_enable_random_interleaving=true --benchmark_format=json --benchmark_out="$json" \
  --benchmark_out_format=json >/dev/null
python3 - "$json" <<'PY'
import json, re, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
med, family = {}, {}
for b in runs:
    if b.get("aggregate_name") != "median":
        continue
    m = re.match(r"Showcase/(\w+)/kernel:(\d)/threads:(\d+)", b["run_name"])
    if m:
        # A render's time: one light pass (the median of its repetitions) and the camera pass.
        med[(m[1], int(m[2]), int(m[3]))] = (b["light_s"] + b["camera_s"], b["light_s"], b["camera_s"], b["fragments"])
        family[m[1]] = b["family_index"]  # frustra_bench's order, which interleaving shuffles in the file
def light(x):  # passes of a few milliseconds need the fourth digit
    return "%.3f" % x if x >= 0.01 else "%.4f" % x
print("| scene | fragments | filtered, 1 thread | filtered, 2 threads | speed-up 1 -> 2 | double, 1 thread "
      "| double, 2 threads | filtered / double, light pass (1, 2 threads) | filtered / double, whole (1, 2 threads) |")
print("|---|---|---|---|---|---|---|---|---|")
for scene in sorted(family, key=family.get):
    f1, f2, d1, d2 = (med.get((scene, k, t)) for k, t in ((1, 1), (1, 2), (0, 1), (0, 2)))
    if not (f1 and f2 and d1 and d2):
        continue
    # A pass under a millisecond is mostly fixed costs and the exact stage's share of a few thousand calls.
    short = " (a pass under 1 ms)" if d1[1] < 1e-3 else ""
    print("| %s | %d | %.2f s (light %s) | %.2f s (light %s) | %.2fx (light %.2fx) | %.2f s (light %s) "
          "| %.2f s (light %s) | %.2fx, %.2fx%s | %.2fx, %.2fx |"
          % (scene, f2[3], f1[0], light(f1[1]), f2[0], light(f2[1]), f1[0] / f2[0], f1[1] / f2[1], d1[0],
             light(d1[1]), d2[0], light(d2[1]), f1[1] / d1[1], f2[1] / d2[1], short, f1[0] / d1[0], f2[0] / d2[0]))
PY

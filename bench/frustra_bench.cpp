// frustra's Google Benchmarks: light-pass throughput against scene size, the
// default scene's render, and the showcase scenes under each kernel on 1 and 2
// threads (bench/showcase.sh turns those into speed-ups and kernel ratios).
//
//   sphere/N: a faceted sphere of N triangles over a floor under a point light:
//             about half the sphere is lit, so the visible fragments grow with N.
//   room/N:   a room whose clutter (small boxes) grows to N triangles, lit by
//             a narrow spot that sees a fixed corner: the visible fragments stay
//             the same, so the cost must stay nearly flat as N grows.
#include "frustra/gltf_loader.h"
#include "frustra/renderer.h"
#include "frustra/tracer.h"
#include "support/scene_builder.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

namespace frustra {
namespace {

using testing::add_material;
using testing::add_point_light;
using testing::add_quad;

void add_box(Scene& s, Vec3 lo, Vec3 hi, int m) {
  const Vec3 c[8] = {{lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {lo.x, hi.y, lo.z}, {lo.x, hi.y, hi.z},
                     {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}};
  const int f[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& q : f) add_quad(s, c[q[0]], c[q[1]], c[q[2]], c[q[3]], m);
}

// A UV sphere with about n triangles.
Scene sphere_scene(int n) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  add_quad(s, {-5, 0, -5}, {-5, 0, 5}, {5, 0, 5}, {5, 0, -5}, white);
  const int stacks = std::max(2, int(std::sqrt(n / 4.0))), slices = std::max(3, n / (2 * stacks));
  auto p = [&](int i, int j) {
    const double th = kPi * i / stacks, ph = 2 * kPi * j / slices;
    return Vec3(std::sin(th) * std::cos(ph), 1.5 + std::cos(th), std::sin(th) * std::sin(ph));
  };
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const Vec3 a = p(i, j), b = p(i + 1, j), c = p(i + 1, j + 1), d = p(i, j + 1);
      if (i > 0) s.triangles.push_back({{a, d, b}, white});
      if (i + 1 < stacks) s.triangles.push_back({{b, d, c}, white});
    }
  add_point_light(s, {1.5, 4.0, 1.0}, Spectrum(10.0));
  s.finalise();
  return s;
}

Scene room_scene(int n) {
  Scene s;
  const int white = add_material(s, Spectrum(0.8));
  add_quad(s, {-20, 0, -20}, {-20, 0, 20}, {20, 0, 20}, {20, 0, -20}, white);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-19.5, 19.5), h(0.1, 1.0);
  // A fixed group of boxes in the lit corner, then clutter everywhere else.
  for (int i = 0; i < 4; ++i)
    add_box(s, {-18.0 + i, 0, -18.0}, {-17.6 + i, 0.3 + 0.2 * i, -17.6}, white);
  while (int(s.triangles.size()) + 12 <= n) {
    const double x = u(rng), z = u(rng);
    if (x < -14 && z < -14) continue;
    add_box(s, {x, 0, z}, {x + 0.3, h(rng), z + 0.3}, white);
  }
  Light spot;
  spot.kind = LightKind::Spot;
  spot.position = {-16.0, 3.0, -16.0};
  spot.direction = glm::normalize(Vec3(-0.3, -1.0, -0.3));
  spot.outer_cone = 0.45;
  spot.inner_cone = 0.35;
  spot.intensity = Spectrum(20.0);
  s.lights.push_back(spot);
  s.finalise();
  return s;
}

void report(benchmark::State& state, const Scene& scene, const LightTransport& t) {
  state.counters["triangles"] = double(scene.triangles.size());
  state.counters["beams"] = double(t.stats.beams);
  state.counters["fragments"] = double(t.stats.fragments);
  state.counters["beam_splits_per_s"] =
      benchmark::Counter(double(t.stats.beams), benchmark::Counter::kIsIterationInvariantRate);
}

void light_pass(benchmark::State& state, const Scene& scene) {
  TraceOptions opt;
  opt.threads = 1;
  LightTransport t;
  for (auto _ : state) benchmark::DoNotOptimize(t = trace_lights(scene, opt));
  report(state, scene, t);
}

void BM_LightPassSphere(benchmark::State& state) { light_pass(state, sphere_scene(int(state.range(0)))); }
BENCHMARK(BM_LightPassSphere)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_LightPassRoom(benchmark::State& state) { light_pass(state, room_scene(int(state.range(0)))); }
BENCHMARK(BM_LightPassRoom)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

// The light pass through the faceted glass sphere of data/refs (1,282 triangles).
void BM_LightPassGlassSphere(benchmark::State& state) {
  light_pass(state, load_gltf(std::string(FRUSTRA_DATA_DIR) + "/refs/s2_glass_sphere.gltf"));
}
BENCHMARK(BM_LightPassGlassSphere)->Unit(benchmark::kMillisecond);

// The whole default render as the demo runs it (640 wide, 16 spp, all threads).
void BM_RenderDefaultScene(benchmark::State& state) {
  const Scene scene = load_gltf(std::string(FRUSTRA_DATA_DIR) + "/scenes/default.gltf");
  for (auto _ : state) {
    const LightTransport t = trace_lights(scene);
    const FootprintIndex index(t.footprints, scene.triangles);
    RenderOptions ro;
    benchmark::DoNotOptimize(render_camera(scene, index, ro));
  }
}
BENCHMARK(BM_RenderDefaultScene)->Unit(benchmark::kMillisecond)->Iterations(3);

// The showcase scenes rendered as frustra-render renders them (320 wide, 16
// spp, edge sampling at 64), under a kernel (0 double, 1 filtered, 2 exact)
// on some threads: the light and camera passes as counters (the light pass's
// median over its repetitions) and the wall time of the whole, with them.
// bench/showcase.sh runs these and prints the speed-ups and kernel ratios.
void showcase(benchmark::State& state, const std::string& path) {
  const Scene scene = load_gltf(std::string(FRUSTRA_DATA_DIR) + "/" + path);
  TraceOptions trace;
  trace.kernel = Kernel(state.range(0));
  trace.threads = int(state.range(1));
  trace.bands = default_bands(scene);
  RenderOptions ro;
  ro.width = 320;
  ro.kernel = trace.kernel;
  ro.threads = trace.threads;
  double light = 0.0, camera = 0.0;
  LightTransport t;
  for (auto _ : state) {
    // A light pass of a tenth of a second is at the mercy of the machine's
    // other work: it is repeated for half a second (at most 15 times) and its
    // median counted.
    std::vector<double> lights;
    for (double spent = 0.0; spent < 0.5 && lights.size() < 15;) {
      const auto t0 = std::chrono::steady_clock::now();
      t = trace_lights(scene, trace);
      lights.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      spent += lights.back();
    }
    std::sort(lights.begin(), lights.end());
    const auto t1 = std::chrono::steady_clock::now();
    const FootprintIndex index(t.footprints, scene.triangles);
    benchmark::DoNotOptimize(render_camera(scene, index, ro));
    light += lights[lights.size() / 2];
    camera += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  }
  report(state, scene, t);
  state.counters["light_s"] = light / double(state.iterations());
  state.counters["camera_s"] = camera / double(state.iterations());
}

const int kShowcaseRegistered = [] {
  const std::pair<const char*, const char*> scenes[] = {
      {"default", "scenes/default.gltf"},           {"pool_caustics", "scenes/pool_caustics.gltf"},
      {"prism_spectrum", "scenes/prism_spectrum.gltf"}, {"mirror_corridor", "scenes/mirror_corridor.gltf"},
      {"shadows_room", "scenes/shadows_room.gltf"}, {"glass_sphere", "refs/s2_glass_sphere.gltf"},
      {"mirror_shadow", "refs/s3_mirror_shadow.gltf"}};
  for (const auto& [name, path] : scenes)
    benchmark::RegisterBenchmark((std::string("Showcase/") + name).c_str(), showcase, std::string(path))
        ->ArgsProduct({{int(Kernel::Double), int(Kernel::Filtered)}, {1, 2}})
        ->ArgNames({"kernel", "threads"})
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  return 0;
}();

}  // namespace
}  // namespace frustra

BENCHMARK_MAIN();

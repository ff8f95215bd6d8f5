// frustra-scale: the same view at growing scene sizes, and the memory it takes.
//
// The scene is a pool under the sun whose water surface is a height field of
// n x n quads (2 n^2 triangles, n chosen for each size asked): every water
// triangle refracts sunlight onto the floor, so the tree's width (beams,
// fragments, footprints) grows with the size. Each size runs in a child
// process of its own, so that its peak resident memory (VmHWM) is its own.
//
// Printed per size: triangles, beams split, fragments, footprints, light and
// camera pass wall times, the time per fragment, peak RSS, and how that peak
// divides into the program's own (before the scene), the scene (its live
// bytes: triangles and BVH), the output (the footprints and the camera's
// index over them, by their buffers' sizes) and the rest (the camera pass's working memory, the allocator's free memory,
// the program); and the peak when the light pass has ended, with its rest
// (beyond the scene and the footprints) and what the allocator has handed out
// for it and not had back then (the footprints, if nothing else is left).
// Growth columns compare each row with the first. The cost follows the
// fragments when the time per fragment stays flat; the light pass's memory is
// bounded by the tree's depth, not its width, when its rest stays flat while
// the output grows.
#include "frustra/renderer.h"
#include "frustra/tracer.h"
#include "support/scene_builder.h"

#include <CLI/CLI.hpp>

#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace frustra;
using testing::add_material;
using testing::add_quad;

// The pool of data/scenes/pool_caustics.gltf (make_scenes.py), untextured and
// with clear water, whose surface is an n x n height field.
Scene pool(int n) {
  Scene s;
  const double half = 1.5, depth = 0.6, rim = 0.85, big = 4.0;
  const int tiles = add_material(s, Spectrum(0.9));
  const int wall = add_material(s, Spectrum(0.55, 0.75, 0.85));
  const int stone = add_material(s, Spectrum(0.7, 0.66, 0.6));
  const int water = add_material(s, Spectrum(1.0), MaterialKind::Glass);
  s.materials[water].ior = 1.33;
  s.materials[water].thin_walled = false;  // clear: no transmittance to subdivide for
  auto height = [&](double x, double z) {
    return depth + 0.008 * std::sin(9.1 * x + 3.3 * z) + 0.006 * std::sin(-5.2 * x + 11.7 * z + 0.5) +
           0.005 * std::sin(13.9 * x - 6.1 * z + 2.0) + 0.004 * std::sin(4.0 * x + 15.0 * z + 1.0);
  };
  auto grid = [&](int i) { return -half + 2.0 * half * i / n; };
  s.triangles.reserve(std::size_t(2) * n * n + 32);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      const double x0 = grid(i), x1 = grid(i + 1), z0 = grid(k), z1 = grid(k + 1);
      // Counter-clockwise seen from above: the front faces the air.
      add_quad(s, {x0, height(x0, z0), z0}, {x0, height(x0, z1), z1}, {x1, height(x1, z1), z1},
               {x1, height(x1, z0), z0}, water);
    }
  add_quad(s, {-half, 0, -half}, {-half, 0, half}, {half, 0, half}, {half, 0, -half}, tiles);
  const double corners[5][2] = {{-half, -half}, {half, -half}, {half, half}, {-half, half}, {-half, -half}};
  for (int w = 0; w < 4; ++w) {  // facing into the pool
    const Vec3 a(corners[w][0], 0, corners[w][1]), b(corners[w + 1][0], 0, corners[w + 1][1]);
    add_quad(s, a, {a.x, rim, a.z}, {b.x, rim, b.z}, b, wall);
  }
  add_quad(s, {-big, rim, -big}, {-big, rim, -half}, {big, rim, -half}, {big, rim, -big}, stone);
  add_quad(s, {-big, rim, half}, {-big, rim, big}, {big, rim, big}, {big, rim, half}, stone);
  add_quad(s, {-big, rim, -half}, {-big, rim, half}, {-half, rim, half}, {-half, rim, -half}, stone);
  add_quad(s, {half, rim, -half}, {half, rim, half}, {big, rim, half}, {big, rim, -half}, stone);
  testing::add_directional_light(s, {0.3, -1.0, 0.2}, Spectrum(8.0));
  testing::add_camera(s, {0.2, 2.3, 2.6}, {-0.1, 0.0, -0.2}, 0.8, 1.5);
  s.finalise();
  return s;
}

long peak_rss_kib() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

double mib(double b) { return b / (1024.0 * 1024.0); }

// Bytes the allocator has handed out and not had back, its headers included.
double allocated_bytes() {
  const struct mallinfo2 m = mallinfo2();
  return double(m.uordblks + m.hblkhd);
}

struct Row {
  double triangles = 0, beams = 0, fragments = 0, footprints = 0, light_s = 0, camera_s = 0;
  double peak_mib = 0, program_mib = 0, scene_mib = 0, output_mib = 0;
  double light_peak_mib = 0, footprints_mib = 0;  // after the light pass, and what it output
  double light_allocated_mib = 0;  // allocated when it has ended, beyond the scene
};

// In the child: one size, one line of numbers on `fd`.
void run(int n, int width, int spp, int edge_spp, int threads, int fd) {
  using clock = std::chrono::steady_clock;
  // The program's own memory (code, libraries, TBB) before the scene; the
  // scene's live bytes (its build's temporaries are freed, and reused).
  const double program_mib = peak_rss_kib() / 1024.0;
  const double before = allocated_bytes();
  const Scene scene = pool(n);
  const double scene_bytes = allocated_bytes() - before;
  TraceOptions trace;
  trace.threads = threads;
  const double scene_allocated = allocated_bytes();
  auto t0 = clock::now();
  const LightTransport t = trace_lights(scene, trace);
  const double light_s = std::chrono::duration<double>(clock::now() - t0).count();
  const double light_peak_mib = peak_rss_kib() / 1024.0;
  const double light_allocated = allocated_bytes() - scene_allocated;
  t0 = clock::now();
  const FootprintIndex index(t.footprints, scene.triangles);
  RenderOptions render;
  render.width = width;
  render.spp = spp;
  render.edge_spp = edge_spp;
  render.threads = threads;
  const Film film = render_camera(scene, index, render);
  const double camera_s = std::chrono::duration<double>(clock::now() - t0).count();
  const double footprints = double(t.footprints.bytes());
  const Row r{double(scene.triangles.size()), double(t.stats.beams), double(t.stats.fragments),
              double(t.footprints.size()), light_s, camera_s, peak_rss_kib() / 1024.0, program_mib, mib(scene_bytes),
              mib(footprints + double(index.bytes())), light_peak_mib, mib(footprints),
              mib(light_allocated)};
  char line[512];
  const int len = std::snprintf(line, sizeof line,
                                "%.0f %.0f %.0f %.0f %.6f %.6f %.3f %.3f %.3f %.3f %.3f %.3f %.3f %.9g\n", r.triangles,
                                r.beams, r.fragments, r.footprints, r.light_s, r.camera_s, r.peak_mib, r.program_mib,
                                r.scene_mib, r.output_mib, r.light_peak_mib, r.footprints_mib, r.light_allocated_mib,
                                double(film.at(width / 2, film.height / 2).x));
  if (write(fd, line, std::size_t(len)) != len) _exit(3);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"frustra-scale: a pool whose water has the given numbers of triangles, traced and rendered;\n"
               "time, fragments and peak memory per size, each in a process of its own."};
  std::vector<int> sizes{10000, 100000, 1000000};
  int width = 320, spp = 16, edge_spp = 16, threads = 0;
  cli.add_option("--triangles", sizes, "scene sizes (water triangles, about)")->capture_default_str();
  cli.add_option("-w,--width", width, "image width")->check(CLI::Range(1, 65536))->capture_default_str();
  cli.add_option("-s,--spp", spp, "camera samples per pixel")->check(CLI::Range(1, 1 << 20))->capture_default_str();
  cli.add_option("--edge-spp", edge_spp, "samples per edge pixel (as frustra-render's; default: off, so that "
                                         "every size samples alike)")
      ->check(CLI::Range(1, 1 << 20))->capture_default_str();
  cli.add_option("-t,--threads", threads, "threads (0: all cores)")->check(CLI::Range(0, 4096))->capture_default_str();
  CLI11_PARSE(cli, argc, argv);

  std::vector<Row> rows;
  std::printf("| triangles | beams split | fragments | footprints | light pass | camera pass | per fragment | "
              "peak RSS | program | scene | output | rest | after the light pass: peak, its rest, allocated | "
              "growth: triangles, fragments, time |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const int size : sizes) {
    const int n = std::max(1, int(std::lround(std::sqrt(size / 2.0))));
    int fds[2];
    if (pipe(fds) != 0) return 1;
    const pid_t pid = fork();
    if (pid == 0) {
      close(fds[0]);
      run(n, width, spp, edge_spp, threads, fds[1]);
      _exit(0);
    }
    close(fds[1]);
    std::string text;
    char buf[512];
    for (ssize_t k; (k = read(fds[0], buf, sizeof buf)) > 0;) text.append(buf, std::size_t(k));
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    Row r;
    double centre = 0;
    std::istringstream in(text);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
        !(in >> r.triangles >> r.beams >> r.fragments >> r.footprints >> r.light_s >> r.camera_s >> r.peak_mib >>
          r.program_mib >> r.scene_mib >> r.output_mib >> r.light_peak_mib >> r.footprints_mib >>
          r.light_allocated_mib >> centre)) {
      std::fprintf(stderr, "frustra-scale: error: the run with %d triangles failed (status %d)\n", size, status);
      return 1;
    }
    rows.push_back(r);
    const Row& f = rows.front();
    const double total = r.light_s + r.camera_s;
    std::printf("| %.0f | %.0f | %.0f | %.0f | %.2f s | %.2f s | %.2f us | %.0f MiB | %.0f MiB | %.0f MiB | "
                "%.0f MiB | %.0f MiB | "
                "%.0f MiB, %.0f MiB, %.0f MiB | %.1fx, %.1fx, %.1fx |\n",
                r.triangles, r.beams, r.fragments, r.footprints, r.light_s, r.camera_s, 1e6 * total / r.fragments,
                r.peak_mib, r.program_mib, r.scene_mib, r.output_mib,
                r.peak_mib - r.program_mib - r.scene_mib - r.output_mib, r.light_peak_mib,
                r.light_peak_mib - r.program_mib - r.scene_mib - r.footprints_mib, r.light_allocated_mib,
                r.triangles / f.triangles, r.fragments / f.fragments, total / (f.light_s + f.camera_s));
    std::fflush(stdout);
  }
  return 0;
}

// frustra-render: load a glTF scene, trace its lights forward as exact beams,
// render the camera's view of the deposited light, write OpenEXR (and a PNG).
#include "frustra/camera.h"
#include "frustra/errors.h"
#include "frustra/gltf_loader.h"
#include "frustra/image_io.h"
#include "frustra/renderer.h"
#include "frustra/report.h"
#include "frustra/tracer.h"
#include "command_line.h"
#include "progress.h"

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"frustra-render: exact forward light tracing of a glTF 2.0 scene.\n"
               "Traces every light as triangular beams split exactly against the scene,\n"
               "then renders the camera's view to OpenEXR (linear sRGB radiance)."};
  std::string scene_path, exr_path, png_path, ledger_path, pixels = "exact", camera_paths = "all";
  int width = 640, spp = 16, edge_spp = 64;
  double exposure = 0.0;
  bool quiet = false;
  cli.add_option("scene", scene_path, "glTF 2.0 scene (.gltf or .glb)")->required();
  cli.add_option("-o,--output,--outfile", exr_path, "output image (OpenEXR, float RGB)")->required();
  cli.add_option("--png", png_path, "also write an 8-bit sRGB PNG preview here");
  cli.add_option("-w,--width", width, "image width in pixels; height = width / aspectRatio")
      ->check(CLI::Range(1, 65536))->capture_default_str();
  cli.add_option("-s,--spp", spp, "camera samples per pixel (a stratified grid)")
      ->check(CLI::Range(1, 1 << 20))->capture_default_str();
  auto* edge_option = cli.add_option("--edge-spp", edge_spp, "samples per pixel where a pixel's --spp samples did not all "
                                         "meet the same surfaces and light (edges); not above --spp: off")
      ->check(CLI::Range(1, 1 << 20))->capture_default_str();
  cli.add_option("--pixels", pixels, "exact: what the camera sees directly of diffuse surfaces without texture is "
                                     "integrated exactly over each pixel, samples only where it sees mirrors, glass or "
                                     "textures; sampled: every pixel by samples")
      ->check(CLI::IsMember({"exact", "sampled"}))->capture_default_str();
  cli.add_option("--camera-paths", camera_paths, "all: the camera sees diffuse surfaces directly and in mirrors and "
                                                 "glass; direct: only directly, mirrors and glass black (the light "
                                                 "paths L S* D E of a particle tracer's reference)")
      ->check(CLI::IsMember({"all", "direct"}))->capture_default_str();
  cli.add_option("--ledger-json", ledger_path, "write the light ledger and the pass's statistics as JSON here");
  cli.add_option("--exposure", exposure, "PNG exposure in stops (EXR is unaffected)")
      ->capture_default_str();
  frustra::app::TraceCommandLine command(0);
  command.add_to(cli);
  frustra::TraceOptions& sharding = command.options();
  std::string shard_text;
  cli.add_option("--shard", shard_text, "K/N: trace only the K-th (from 0) of N deterministic parts of the "
                                        "primary beams; frustra-merge sums the parts' images and ledgers (a part samples every pixel at --spp, "
                                        "so that the parts sum to a render with --edge-spp 1)")
      ->check(CLI::Validator(
          [&sharding](std::string& text) -> std::string {
            std::istringstream in(text);
            char slash = 0;
            if (!(in >> sharding.shard >> slash >> sharding.shards) || slash != '/' || !in.eof() ||
                sharding.shards < 1 || sharding.shard < 0 || sharding.shard >= sharding.shards)
              return "expected K/N with 0 <= K < N";
            return "";
          },
          "K/N"));
  cli.add_flag("-q,--quiet", quiet, "no progress bars");
  if (const auto status = frustra::app::parse_command_line(cli, argc, argv)) return *status;
  if (sharding.shards > 1) {
    // Which pixels are edges depends on all the light, which no part sees.
    if (edge_option->count() > 0 && edge_spp > spp) {
      std::cerr << "error: --edge-spp cannot be used with --shard: the parts must sample alike to sum to the whole\n";
      return 2;
    }
    edge_spp = 1;
  }

  try {
    const auto t_load = std::chrono::steady_clock::now();
    const frustra::Scene scene = command.load_scene(scene_path);
    (void)scene.camera(command.camera());  // fail before the light pass
    const double load_s = seconds_since(t_load);

    frustra::TraceOptions trace = command.trace_options(scene);
    frustra::app::ProgressBar light_bar("light pass", !quiet, "beams split");
    // A tree this large takes minutes: say so while there is time to choose.
    constexpr std::uint64_t kLargeTree = 2000000;
    std::atomic<bool> told_large{false};
    trace.progress = [&](double f, std::uint64_t beams) {
      light_bar.update(f, beams);
      if (beams >= kLargeTree && trace.max_beams == 0 && !told_large.exchange(true))
        light_bar.note("warning: the beam tree is large (" + std::to_string(kLargeTree) + " beams split with " +
                       std::to_string(int(100.0 * f)) + "% of the light's paths ended); --max-beams bounds it, "
                       "booking what it leaves untraced as truncated");
    };
    const frustra::LightTransport transport = frustra::trace_lights(scene, trace);
    light_bar.finish();
    if (transport.stats.over_budget > 0) {
      const frustra::LedgerEntry e = transport.ledger.total();
      std::fprintf(stderr,
                   "warning: the beam budget (--max-beams %llu) left %llu beams untraced, booked as truncated "
                   "(%.3g%% of the light emitted, with what the depth cap truncated); --max-beams 0 traces the "
                   "whole tree\n",
                   (unsigned long long)trace.max_beams, (unsigned long long)transport.stats.over_budget,
                   100.0 * frustra::sum(e.truncated) / frustra::sum(e.emitted));
    }

    frustra::RenderOptions render;
    render.width = width;
    render.spp = spp;
    render.edge_spp = edge_spp;
    render.exact_direct_view = pixels == "exact";
    render.specular_view = camera_paths == "all";
    render.camera = command.camera();
    render.threads = trace.threads;
    render.kernel = trace.kernel;
    render.bands = trace.bands;
    int nx, ny;
    frustra::sample_grid(spp, nx, ny);
    if (nx * ny != spp)
      std::cerr << "warning: --spp " << spp << " is rendered as a " << nx << "x" << ny << " grid ("
                << nx * ny << " samples per pixel)\n";
    frustra::app::ProgressBar camera_bar("camera pass", !quiet);
    render.progress = [&](double f) { camera_bar.update(f); };
    const auto t_cam = std::chrono::steady_clock::now();
    const frustra::FootprintIndex index(transport.footprints, scene.triangles);
    const frustra::ShaftIndex shafts(scene, transport.shafts);
    frustra::CameraStats camera_stats;
    const frustra::Film film = frustra::render_camera(scene, index, shafts, render, &camera_stats);
    camera_bar.finish();
    const double cam_s = seconds_since(t_cam);

    frustra::write_exr(exr_path, film);
    if (!png_path.empty()) frustra::write_png(png_path, film, exposure);
    if (!ledger_path.empty()) frustra::write_text_file(ledger_path, frustra::report_json(transport, trace) + "\n");

    const auto& st = transport.stats;
    const double pixel_count = double(film.width) * film.height;
    char edges[96] = "no edge sampling";
    if (camera_stats.edge_grid > 0)
      std::snprintf(edges, sizeof edges, "%.1f%% of pixels at %d",
                    100.0 * double(camera_stats.refined_pixels) / pixel_count, camera_stats.edge_grid);
    if (render.exact_direct_view)
      std::snprintf(edges + std::strlen(edges), sizeof edges - std::strlen(edges), ", %.1f%% exact",
                    100.0 * double(camera_stats.exact_pixels) / pixel_count);
    std::fprintf(stderr,
                 "frustra: %zu triangles, %llu beams split (%llu quartered, %llu reflected, %llu "
                 "refracted, depth %d), %llu fragments, %zu footprints; load %.2f s, light pass "
                 "%.2f s, camera pass %.2f s (%dx%d, %d spp, %s, %s)\n",
                 scene.triangles.size(), (unsigned long long)st.beams,
                 (unsigned long long)st.subdivided, (unsigned long long)st.reflected,
                 (unsigned long long)st.refracted, st.max_generation, (unsigned long long)st.fragments,
                 transport.footprints.size(), load_s, st.seconds, cam_s, film.width, film.height,
                 nx * ny, edges, command.bands_name(trace).c_str());
    if (!transport.shafts.empty()) {
      std::size_t shaft_bytes = shafts.bytes() + transport.shafts.capacity() * sizeof(frustra::Shaft);
      for (const frustra::Shaft& s : transport.shafts) shaft_bytes += s.section.capacity() * sizeof(frustra::Vec3);
      std::fprintf(stderr, "single scattering: %zu shafts lit in scattering media (%.1f MiB with their index)\n",
                   transport.shafts.size(), double(shaft_bytes) / (1024.0 * 1024.0));
    }
    std::fprintf(stderr,
                 "predicates (%s kernel): %llu calls, %llu past the float filter to exact "
                 "arithmetic, %llu exactly zero; largest partition correction %.1e\n",
                 frustra::to_string(trace.kernel), (unsigned long long)st.predicate_calls,
                 (unsigned long long)st.filter_failures, (unsigned long long)st.predicate_zeros,
                 st.max_partition_error);
    transport.ledger.print(std::cerr);
    return 0;
  } catch (const frustra::SceneError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const frustra::IoError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

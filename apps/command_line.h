// The command line, parsed the same way in every app: --help prints and exits
// 0, a bad option prints CLI11's message and exits 2 (the exit status the
// README promises for bad options); and the options of loading a scene,
// staging what it lacks and tracing its light, defined once for every app
// that traces light.
#pragma once

#include "frustra/gltf_loader.h"
#include "frustra/kernel.h"
#include "frustra/scene.h"
#include "frustra/spectrum.h"
#include "frustra/staging.h"
#include "frustra/tracer.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace frustra::app {

// The exit status to return now, or nothing when the options are good.
inline std::optional<int> parse_command_line(CLI::App& cli, int argc, char** argv) {
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    cli.exit(e);
    return 2;
  }
  return std::nullopt;
}

// The numbers of a comma-separated list "X,Y,Z[,W]", between `min` and `max`
// of them and each finite; nothing when the text is not such a list.
inline std::optional<std::vector<double>> number_list(const std::string& text, std::size_t min, std::size_t max) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    char* stop = nullptr;
    const double x = std::strtod(item.c_str(), &stop);
    if (item.empty() || *stop != '\0' || !std::isfinite(x)) return std::nullopt;
    out.push_back(x);
    start = end + 1;
  }
  if (out.size() < min || out.size() > max) return std::nullopt;
  return out;
}

// A CLI11 check that an option's value is such a list; `form` names it in the
// message ("X,Y,Z[,LUX]"). With `nonzero_xyz`, the first three are not all zero.
inline CLI::Validator number_list_check(std::size_t min, std::size_t max, const std::string& form,
                                        bool nonzero_xyz = false) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const auto v = number_list(text, min, max);
        if (!v) return "expected " + form + " (finite numbers, no spaces)";
        if (v->size() > 3 && (*v)[3] < 0.0) return "the light's strength must be >= 0";
        if (nonzero_xyz && (*v)[0] == 0.0 && (*v)[1] == 0.0 && (*v)[2] == 0.0)
          return "the direction must not be zero";
        return "";
      },
      form);
}

// How a scene is read, staged and its light traced: --light-units, --glass,
// the lights, camera and floor staging adds, the light pass's limits and
// tolerances, --spectral / --rgb, --kernel and --threads.
class TraceCommandLine {
 public:
  explicit TraceCommandLine(int default_threads) : threads_(default_threads) {}

  void add_to(CLI::App& cli) {
    cli.add_option("--sun", suns_, "add a sun shining from direction X,Y,Z (towards the sun; +Y is up) with "
                                   "illuminance LUX (W/m^2 with --light-units radiometric; default: a white "
                                   "surface facing it has radiance 1); repeatable")
        ->check(number_list_check(3, 4, "X,Y,Z[,LUX]", true))->type_name("X,Y,Z[,LUX]");
    cli.add_option("--point", points_, "add a point light at X,Y,Z of intensity CD (W/sr with --light-units "
                                       "radiometric; default: a white surface at the model's centre facing it "
                                       "has radiance 1); repeatable")
        ->check(number_list_check(3, 4, "X,Y,Z[,CD]"))->type_name("X,Y,Z[,CD]");
    cli.add_option("--env", environment_, "light the scene from an environment map (OpenEXR or Radiance HDR, "
                                          "equirectangular, +Y up, its centre looking along +Z) by median cut into "
                                          "--env-lights suns; the camera sees it behind the scene");
    cli.add_option("--env-lights", environment_lights_, "suns an environment map becomes (each one a light pass)")
        ->check(CLI::Range(1, 4096))->capture_default_str();
    cli.add_flag("--floor", floor_, "add a diffuse floor (albedo 0.8) under the model's lowest point");
    cli.add_option("--fog", fog_, "fill the air with a homogeneous medium: scattering and absorption "
                                  "coefficients SIGMA_S, SIGMA_A (1/m, default 0) and Henyey-Greenstein "
                                  "anisotropy G (default 0), in the box holding the model, its lights and "
                                  "cameras; light shafts by exact single scattering")
        ->check(number_list_check(1, 3, "SIGMA_S[,SIGMA_A[,G]]"))->type_name("SIGMA_S[,SIGMA_A[,G]]");
    auto* look_from = cli.add_option("--look-from", look_from_, "render from a camera at X,Y,Z (default: in front "
                                                                "of the model, above and to the right, framing it)")
                          ->check(number_list_check(3, 3, "X,Y,Z"))->type_name("X,Y,Z");
    auto* look_at = cli.add_option("--look-at", look_at_, "render from a camera aimed at X,Y,Z (default: the "
                                                          "model's centre)")
                        ->check(number_list_check(3, 3, "X,Y,Z"))->type_name("X,Y,Z");
    auto* fov = cli.add_option("--fov", fov_, "vertical field of view of the camera --look-from or --look-at "
                                              "stage, or of the one staged when the file has none, in degrees "
                                              "(default 34.4)")
                    ->check(CLI::Range(0.01, 179.0));
    cli.add_option("-c,--camera", camera_, "camera (glTF camera or node name); default: the first")
        ->excludes(look_from)->excludes(look_at)->excludes(fov);
    cli.add_option("--light-units", light_units_, "units of light intensities: photometric (glTF's cd "
                                                  "and lux, at 683 lm/W) or radiometric (W/sr, W/m^2)")
        ->check(CLI::IsMember({"photometric", "radiometric"}))->capture_default_str();
    cli.add_option("--glass", glass_, "auto: glass without KHR_materials_volume is a thin sheet; "
                                      "solid: every glass material is a solid")
        ->check(CLI::IsMember({"auto", "solid"}))->capture_default_str();
    cli.add_option("--max-depth", trace_.max_depth, "bounces after which a beam is truncated")
        ->check(CLI::Range(0, 100000))->capture_default_str();
    cli.add_option("--min-flux", trace_.min_flux, "fraction of its light's flux below which a beam is culled")
        ->check(CLI::Range(0.0, 1.0))->capture_default_str();
    cli.add_option("--max-beams", trace_.max_beams,
                   "beam budget: at most this many beams split per light (0: no limit); each beam may spend it "
                   "in proportion to its flux, and what is left untraced is booked as truncated")
        ->capture_default_str();
    cli.add_option("--tolerance", trace_.tolerance,
                   "refraction: largest angle (radians) by which a refracted beam's corner rays may miss "
                   "its fitted apex, and largest spread of its Fresnel factor or medium transmittance, "
                   "before its fragment is subdivided")
        ->check(CLI::PositiveNumber)->capture_default_str();
    cli.add_option("--max-fragment-subdivision", trace_.max_fragment_subdivision,
                   "levels a glass fragment may be subdivided to meet --tolerance (each level quarters it)")
        ->check(CLI::Range(0, 12))->capture_default_str();
    auto* spectral = cli.add_option("--spectral", spectral_,
                                    "wavelength bands over 380-780 nm for dispersive glass (CIE 1931 "
                                    "observer to linear sRGB); default 32 when the scene has dispersion")
                         ->check(CLI::Range(3, 4096));
    cli.add_flag("--rgb", rgb_, "three bands at 650, 550 and 450 nm, one per channel (the default "
                                "for scenes without dispersion)")
        ->excludes(spectral);
    cli.add_option("--kernel", kernel_,
                   "geometric kernel: filtered (exact predicates behind a float filter), exact (exact "
                   "constructions in the splitter too, slower) or double (naive doubles, for comparison "
                   "only: wrong on degenerate scenes)")
        ->check(CLI::IsMember({"double", "filtered", "exact"}))->capture_default_str();
    cli.add_option("-t,--threads,--nthreads", threads_, "worker threads (0: all cores)")
        ->check(CLI::Range(0, 4096))->capture_default_str();
  }

  LoadOptions load_options() const {
    return {light_units_ == "radiometric" ? LightUnits::Radiometric : LightUnits::Photometric, glass_ == "solid"};
  }

  // The scene at `path`, loaded and staged: its warnings and what staging
  // added go to stderr, a line each.
  Scene load_scene(const std::string& path) const {
    const LoadOptions load = load_options();
    Scene scene = load_gltf(path, load);
    for (const std::string& w : scene.warnings) std::cerr << "warning: " << w << "\n";
    StagingOptions staging;
    staging.light_units = load.light_units;
    // X,Y,Z[,STRENGTH], checked when parsed.
    auto light = [](const std::string& text) {
      const std::vector<double> v = *number_list(text, 3, 4);
      return std::pair{Vec3(v[0], v[1], v[2]), v.size() > 3 ? std::optional(v[3]) : std::nullopt};
    };
    for (const std::string& text : suns_) {
      const auto [towards, illuminance] = light(text);
      staging.suns.push_back({towards, illuminance});
    }
    for (const std::string& text : points_) {
      const auto [position, intensity] = light(text);
      staging.points.push_back({position, intensity});
    }
    staging.environment = environment_;
    staging.environment_lights = environment_lights_;
    staging.floor = floor_;
    if (!look_from_.empty()) staging.look_from = point(look_from_);
    if (!look_at_.empty()) staging.look_at = point(look_at_);
    if (fov_ > 0.0) staging.yfov = fov_ * kPi / 180.0;
    if (!fog_.empty()) {
      const std::vector<double> v = *number_list(fog_, 1, 3);
      Medium m;
      m.sigma_s = Spectrum(v[0]);
      if (v.size() > 1) m.sigma_a = Spectrum(v[1]);
      if (v.size() > 2) m.g = v[2];
      staging.fog = m;
    }
    const Staging staged = stage_scene(scene, staging);
    for (const std::string& n : staged.notes) std::cerr << "note: " << scene.source << ": " << n << "\n";
    if (staged.default_light_added)
      std::cerr << "note: choose the light with --sun X,Y,Z[,LUX], --point X,Y,Z[,CD] or --env FILE.exr, or put a "
                   "KHR_lights_punctual light in the file\n";
    if (staged.camera_added && look_from_.empty() && look_at_.empty())
      std::cerr << "note: choose the view with --look-from X,Y,Z and --look-at X,Y,Z\n";
    return scene;
  }

  // The camera --camera names ("" for the scene's first).
  const std::string& camera() const { return camera_; }

  // The light pass's options for `scene`: as given, with the scene's default
  // bands unless --spectral or --rgb chose them.
  TraceOptions trace_options(const Scene& scene) const {
    TraceOptions t = trace_;
    t.threads = threads_;
    t.kernel = *parse_kernel(kernel_);
    t.bands = spectral_ > 0 ? Bands::spectral(spectral_) : rgb_ ? Bands::rgb() : default_bands(scene);
    return t;
  }

  // The bands as the summary line names them: "rgb bands" or "N spectral bands".
  std::string bands_name(const TraceOptions& t) const {
    const bool rgb = rgb_ || (spectral_ == 0 && t.bands.size() == 3);
    return rgb ? "rgb bands" : std::to_string(t.bands.size()) + " spectral bands";
  }

  int threads() const { return threads_; }
  // The light pass's options as the command line sets them, for an app's own
  // options of the pass (sharding); trace_options starts from these.
  TraceOptions& options() { return trace_; }

 private:
  static Vec3 point(const std::string& text) {
    const std::vector<double> v = *number_list(text, 3, 3);
    return {v[0], v[1], v[2]};
  }

  std::string light_units_ = "photometric", glass_ = "auto", kernel_ = "filtered";
  std::vector<std::string> suns_, points_;
  std::string look_from_, look_at_, camera_, environment_, fog_;
  int environment_lights_ = kDefaultEnvironmentLights;
  double fov_ = 0.0;
  bool floor_ = false;
  int spectral_ = 0;
  bool rgb_ = false;
  int threads_;
  TraceOptions trace_;
};

}  // namespace frustra::app

// The command line, parsed the same way in every app: --help prints and exits
// 0, a bad option prints CLI11's message and exits 2 (the exit status the
// README promises for bad options); and the options of loading a scene and of
// its light pass, defined once for every app that traces light.
#pragma once

#include "frustra/gltf_loader.h"
#include "frustra/kernel.h"
#include "frustra/scene.h"
#include "frustra/spectrum.h"
#include "frustra/tracer.h"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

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

// How a scene is read and its light traced: --light-units, --glass, the light
// pass's limits and tolerances, --spectral / --rgb, --kernel and --threads.
class TraceCommandLine {
 public:
  explicit TraceCommandLine(int default_threads) : threads_(default_threads) {}

  void add_to(CLI::App& cli) {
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
  std::string light_units_ = "photometric", glass_ = "auto", kernel_ = "filtered";
  int spectral_ = 0;
  bool rgb_ = false;
  int threads_;
  TraceOptions trace_;
};

}  // namespace frustra::app

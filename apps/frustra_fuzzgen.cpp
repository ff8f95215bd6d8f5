// frustra-fuzzgen: write a degenerate glTF scene (see scene_generator.h), the
// same for the same seed and kind on every machine.
#include "frustra/errors.h"
#include "frustra/image_io.h"
#include "scene_generator.h"

#include "command_line.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  CLI::App cli{"frustra-fuzzgen: write a glTF 2.0 scene built to be degenerate (geometry on a coarse\n"
               "grid: coplanar and coincident triangles, shared edges, T-junctions, lights in the\n"
               "planes of walls, mirror boxes, glass resting on floors, smooth normals leaning into\n"
               "their triangles' planes). Its light intensities are radiometric: render it with\n"
               "--light-units radiometric."};
  std::uint64_t seed = 0;
  std::string kind_name = "soup", out;
  std::vector<std::string> kinds;
  for (const frustra::DegenerateKind k : frustra::kAllDegenerateKinds) kinds.push_back(frustra::to_string(k));
  cli.add_option("--seed", seed, "the scene's seed")->required();
  cli.add_option("--kind", kind_name, "the kind of degeneracy")->check(CLI::IsMember(kinds))->capture_default_str();
  cli.add_option("-o,--output", out, "the .gltf to write")->required();
  if (const auto status = frustra::app::parse_command_line(cli, argc, argv)) return *status;
  try {
    frustra::SeededChoices choices(seed);
    frustra::write_text_file(out, frustra::generate_degenerate_gltf(*frustra::parse_degenerate_kind(kind_name), choices));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

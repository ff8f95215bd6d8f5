// frustra-merge: sums the images (and ledgers) of the shards of a render
// (frustra-render --shard K/N) into the image of the whole.
#include "frustra/film.h"
#include "frustra/image_io.h"
#include "command_line.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iostream>

namespace {

using nlohmann::json;

// Adds the report `b` into `a`: every ledger term band by band, light by
// light (the lights must match), and the counts; rel_imbalance recomputed.
void add_report(json& a, const json& b, const std::string& name) {
  if (a.is_null()) {
    a = b;
    return;
  }
  if (a["lights"].size() != b["lights"].size()) throw std::runtime_error(name + ": its lights differ from the first ledger's");
  auto add_entry = [](json& x, const json& y) {
    for (const char* term : {"emitted", "deposited", "escaped", "absorbed", "scattered", "culled", "truncated"})
      for (const char* band : {"r", "g", "b", "sum"}) x[term][band] = x[term][band].get<double>() + y[term][band].get<double>();
    // Ledgers written before the shading gain was booked lack it: theirs is 0.
    if (!y.contains("shading_gain")) return;
    if (!x.contains("shading_gain")) x["shading_gain"] = {{"r", 0.0}, {"g", 0.0}, {"b", 0.0}, {"sum", 0.0}};
    for (const char* band : {"r", "g", "b", "sum"})
      x["shading_gain"][band] = x["shading_gain"][band].get<double>() + y["shading_gain"][band].get<double>();
  };
  for (std::size_t i = 0; i < a["lights"].size(); ++i) {
    if (a["lights"][i]["light"] != b["lights"][i]["light"])
      throw std::runtime_error(name + ": light " + std::to_string(i) + " is not the first ledger's");
    add_entry(a["lights"][i], b["lights"][i]);
  }
  add_entry(a["total"], b["total"]);
  for (const char* group : {"predicates", "beams"})
    if (a.contains(group) && b.contains(group))
      for (auto& [key, value] : a[group].items()) {
        if (!b[group].contains(key)) continue;
        if (key.rfind("max_", 0) == 0) value = std::max(value.get<double>(), b[group][key].get<double>());
        else if (value.is_number_integer()) value = value.get<std::uint64_t>() + b[group][key].get<std::uint64_t>();
        else value = value.get<double>() + b[group][key].get<double>();
      }
}

void rebalance(json& e) {
  double emitted = 0.0, gain = 0.0, rest = 0.0;
  for (const char* band : {"r", "g", "b"}) {
    emitted += e["emitted"][band].get<double>();
    if (e.contains("shading_gain")) gain += e["shading_gain"][band].get<double>();
    for (const char* term : {"deposited", "escaped", "absorbed", "scattered", "culled", "truncated"}) rest += e[term][band].get<double>();
  }
  e["rel_imbalance"] = emitted > 0.0 ? std::abs(emitted + gain - rest) / emitted : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"frustra-merge: sum the shards of a render (frustra-render --shard K/N) into the whole image\n"
               "(and their ledgers into the whole ledger)."};
  std::vector<std::string> inputs, ledgers;
  std::string out, png, ledger_out;
  double exposure = 0.0;
  cli.add_option("images", inputs, "the shards' OpenEXR images")->required();
  cli.add_option("-o,--output", out, "the merged OpenEXR image")->required();
  cli.add_option("--png", png, "also an 8-bit sRGB PNG preview");
  cli.add_option("--exposure", exposure, "PNG exposure in stops")->capture_default_str();
  cli.add_option("--ledgers", ledgers, "the shards' --ledger-json files, to sum");
  cli.add_option("--ledger-json", ledger_out, "the merged ledger (with --ledgers)");
  if (const auto status = frustra::app::parse_command_line(cli, argc, argv)) return *status;
  try {
    if (ledgers.empty() != ledger_out.empty())
      throw std::invalid_argument("--ledgers and --ledger-json go together");
    frustra::Film sum;
    for (const std::string& path : inputs) {
      const frustra::Film f = frustra::read_exr(path);
      if (sum.pixels.empty()) {
        sum = f;
        continue;
      }
      if (f.width != sum.width || f.height != sum.height)
        throw std::runtime_error(path + ": " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                                 ", not the first image's " + std::to_string(sum.width) + "x" + std::to_string(sum.height));
      for (std::size_t i = 0; i < sum.pixels.size(); ++i) sum.pixels[i] += f.pixels[i];
    }
    json report;
    for (const std::string& path : ledgers) {
      std::ifstream in(path);
      if (!in) throw std::runtime_error(path + ": cannot read");
      json j;
      try {
        j = json::parse(in);
      } catch (const json::exception& e) {
        throw std::runtime_error(path + ": not a frustra ledger (" + e.what() + ")");
      }
      if (!j.contains("lights") || !j.contains("total")) throw std::runtime_error(path + ": not a frustra ledger");
      add_report(report, j, path);
    }
    frustra::write_exr(out, sum);
    if (!png.empty()) frustra::write_png(png, sum, exposure);
    if (!ledger_out.empty()) {
      for (json& e : report["lights"]) rebalance(e);
      rebalance(report["total"]);
      frustra::write_text_file(ledger_out, report.dump(2) + "\n");
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

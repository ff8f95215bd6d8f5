// frustra-debug: the beam tree of a light pass as OBJ (each beam a closed
// polyhedron, footprints as polygons) and JSON (every number of every beam),
// streamed to disk as the pass runs. See README, "Debugging".
#include "frustra/beam_mesh.h"
#include "frustra/camera.h"
#include "frustra/gltf_loader.h"
#include "frustra/image_io.h"
#include "frustra/lights.h"
#include "frustra/tracer.h"
#include "command_line.h"
#include "progress.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>

namespace {

using namespace frustra;
using nlohmann::json;

const char* kind_name(BeamKind k) {
  switch (k) {
    case BeamKind::Primary: return "primary";
    case BeamKind::Reflected: return "reflected";
    case BeamKind::Refracted: return "refracted";
    case BeamKind::PastFocus: return "past_focus";
  }
  return "?";
}

// Whether `id` lies on the path from the root to `target` (an ancestor or the
// target itself); ids are paths "3.q1.0", so this is a prefix test.
bool on_path_to(const std::string& id, const std::string& target) {
  return target == id || (target.size() > id.size() && target.compare(0, id.size(), id) == 0 && target[id.size()] == '.');
}

json vec(const Vec3& v) { return json::array({v.x, v.y, v.z}); }
json spectrum(const Spectrum& s) { return {{"r", s.x}, {"g", s.y}, {"b", s.z}, {"sum", sum(s)}}; }

// A plane as its three stored points (the first may be a direction: an apex
// at infinity) and as a unit normal and offset, n . x = d on it.
json plane_json(const PointPlane& p) {
  const Vec3 n = glm::normalize(p.a.at_infinity ? glm::cross(p.a.p, p.c - p.b) : glm::cross(p.b - p.a.p, p.c - p.a.p));
  json j = {{"b", vec(p.b)}, {"c", vec(p.c)}, {"normal", vec(n)}, {"offset", glm::dot(n, p.b)}};
  j[p.a.at_infinity ? "direction" : "a"] = vec(p.a.p);
  return j;
}

// Colours of the kinds; deeper generations are darker shades of them.
struct Palette {
  const char* name;
  Vec3 colour;
};
constexpr Palette kPalette[] = {{"primary", {1.0, 0.85, 0.2}}, {"reflected", {0.25, 0.5, 1.0}},
                                {"refracted", {0.2, 0.9, 0.5}}, {"escaped", {0.6, 0.6, 0.6}}};
double shade(int generation) { return 1.0 / (1.0 + 0.25 * generation); }

// A file written beside its destination and renamed into place when complete,
// so that a failed run leaves nothing half-written.
class PendingFile {
 public:
  explicit PendingFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".partial") {
    out_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw std::runtime_error("cannot write " + path_);
    out_.precision(17);
  }
  ~PendingFile() {
    if (!done_) {
      out_.close();
      std::remove(tmp_.c_str());
    }
  }
  std::ostream& out() { return out_; }
  void commit() {
    out_.close();
    if (!out_ || std::rename(tmp_.c_str(), path_.c_str()) != 0) throw std::runtime_error("cannot write " + path_);
    done_ = true;
  }

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool done_ = false;
};

// A scratch file that is read back once and removed.
class ScratchFile {
 public:
  // `for_path`: the output it is scratch for, named in errors.
  ScratchFile(std::string path, const std::string& for_path) : path_(std::move(path)) {
    out_.open(path_, std::ios::binary | std::ios::trunc);
    if (!out_) throw std::runtime_error("cannot write " + for_path + " (its scratch file " + path_ + ")");
  }
  ~ScratchFile() { std::remove(path_.c_str()); }
  std::ostream& out() { return out_; }
  void copy_to(std::ostream& dest) {
    out_.close();
    std::ifstream in(path_, std::ios::binary);
    if (in.peek() != std::ifstream::traits_type::eof()) dest << in.rdbuf();
  }

 private:
  std::string path_;
  std::ofstream out_;
};

// Writes what the light pass reports, beam by beam as it comes, to scratch
// files (beams' OBJ, footprints' OBJ, beams' JSON) that finish() joins: memory
// stays bounded however large the tree. OBJ faces use relative (negative)
// indices, so each record stands alone.
class TreeWriter {
 public:
  struct Selection {
    std::set<std::string> kinds;            // beam kinds to write, and "escaped" for escaped parts
    std::optional<std::string> beam;        // --beam: its ancestors, itself and its descendants
    std::optional<std::set<std::string>> lit_by;  // --pixel: these beams and their ancestors
  };

  TreeWriter(const Scene& scene, const std::string& obj, const std::string& json_path, Selection sel,
             double escape_length)
      : scene_(scene),
        obj_path_(obj),
        json_path_(json_path),
        sel_(std::move(sel)),
        escape_length_(escape_length),
        beams_obj_(obj + ".beams.partial", obj),
        footprints_obj_(obj + ".footprints.partial", obj),
        beams_json_(obj + ".json.partial", obj) {}

  bool selected(const Beam& b) const {
    if (!sel_.kinds.count(kind_name(b.kind))) return false;
    if (sel_.beam && !on_path_to(b.id, *sel_.beam) && !on_path_to(*sel_.beam, b.id)) return false;
    if (sel_.lit_by) {
      bool any = false;
      for (const std::string& t : *sel_.lit_by) any = any || on_path_to(b.id, t);
      if (!any) return false;
    }
    return true;
  }

  void write(const SplitEvent& e) {
    if (!selected(e.beam)) return;
    std::ostringstream obj, fp;
    obj.precision(17);
    fp.precision(17);
    const Beam& b = e.beam;
    const std::string kind = kind_name(b.kind);
    std::size_t shells = 0;
    auto shell = [&](const ConvexPolygon& part, bool escaped, const std::string& material) {
      const std::optional<Shell> s = beam_shell(b, part, escaped, escape_length_);
      if (!s) return;
      obj << "usemtl " << material << "\n";
      for (const Vec3& v : s->vertices) obj << "v " << v.x << " " << v.y << " " << v.z << "\n";
      const long n = long(s->vertices.size());
      for (const auto& f : s->faces) {
        obj << "f";
        for (int i : f) obj << " " << (long(i) - n);
        obj << "\n";
      }
      ++shells;
    };
    const std::string shade_suffix = "_g" + std::to_string(b.generation);
    for (const Fragment& f : e.split.fragments) shell(f.polygon, false, kind + shade_suffix);
    if (sel_.kinds.count("escaped"))
      for (const ConvexPolygon& p : e.split.escaped) shell(p, true, "escaped" + shade_suffix);
    if (shells == 0) return;  // nothing with volume to show
    // Footprints: the fragments that deposited light (a diffuse surface's
    // scattering side).
    for (const Fragment& f : e.split.fragments) {
      const Material& m = scene_.materials[scene_.triangles[f.triangle].material];
      if (m.kind != MaterialKind::Diffuse || !(f.front || m.double_sided)) continue;
      fp << "g footprint_" << f.triangle << "\nusemtl footprint\n";
      for (const Vec3& v : f.polygon.v) fp << "v " << v.x << " " << v.y << " " << v.z << "\n";
      fp << "f";
      for (long i = -long(f.polygon.v.size()); i < 0; ++i) fp << " " << i;
      fp << "\n";
    }
    json j;
    j["id"] = b.id;
    j["parent"] = b.parent.empty() ? json(nullptr) : json(b.parent);
    j["generation"] = b.generation;
    j["kind"] = kind;
    j["light"] = b.light;
    j["band"] = b.band;
    j["medium"] = b.medium;
    j["apex"] = b.apex.at_infinity ? json{{"direction", vec(b.apex.p)}} : json{{"point", vec(b.apex.p)}};
    j["corners"] = json::array();
    j["side_planes"] = json::array();
    for (std::size_t i = 0; i < b.sides(); ++i) {
      j["corners"].push_back(vec(b.corners[i]));
      j["side_planes"].push_back(plane_json(b.side(i)));
    }
    j["near_plane"] = b.near ? plane_json(*b.near) : json(nullptr);
    j["intensity"] = spectrum(b.intensity);
    j["flux"] = spectrum(b.intensity * falloff_measure(scene_.lights[b.light], b.axis, b.base(), b.apex));
    j["ended"] = {{"fragments", e.split.fragments.size()},
                  {"escaped_pieces", e.split.escaped.size()},
                  {"deposited", spectrum(e.booked.deposited)},
                  {"escaped", spectrum(e.booked.escaped)},
                  {"absorbed", spectrum(e.booked.absorbed)},
                  {"scattered", spectrum(e.booked.scattered)},
                  {"culled", spectrum(e.booked.culled)},
                  {"truncated", spectrum(e.booked.truncated)},
                  {"shading_gain", spectrum(e.booked.shading_gain)},
                  {"children", json::array()}};
    for (const Beam& c : e.children) j["ended"]["children"].push_back(c.id);
    j["split"] = {{"candidates", e.candidates.size()},
                  {"predicate_calls", e.predicates.calls},
                  {"filter_failures", e.predicates.filter_failures},
                  {"exact_zeros", e.predicates.zero_results}};
    const std::lock_guard lock(mutex_);
    beams_obj_.out() << "g generation_" << b.generation << " " << kind << "\no beam_" << b.id << "\n" << obj.str();
    footprints_obj_.out() << fp.str();
    beams_json_.out() << (beams_ ? ",\n" : "\n") << j.dump();
    ++beams_;
    max_generation_ = std::max(max_generation_, b.generation);
  }

  // Joins the streams into the output files (each written to a temporary and
  // renamed, so a failed run leaves nothing half-written).
  void finish(const LightTransport& t, const TraceOptions& trace) {
    const std::string mtl = std::filesystem::path(obj_path_).replace_extension(".mtl").string();
    std::ostringstream m;
    for (int g = 0; g <= max_generation_; ++g)
      for (const Palette& p : kPalette) {
        const Vec3 c = p.colour * shade(g);
        m << "newmtl " << p.name << "_g" << g << "\nKd " << c.x << " " << c.y << " " << c.z << "\n";
        if (std::string(p.name) == "escaped") m << "d 0.3\n";  // escaped light: faint
        m << "\n";
      }
    m << "newmtl footprint\nKd 1 0.45 0.1\n";
    write_text_file(mtl, m.str());
    PendingFile obj(obj_path_);
    obj.out() << "# frustra-debug: " << beams_ << " beams\nmtllib " << std::filesystem::path(mtl).filename().string()
              << "\n";
    beams_obj_.copy_to(obj.out());
    obj.out() << "o footprints\n";
    footprints_obj_.copy_to(obj.out());
    obj.commit();
    if (!json_path_.empty()) {
      PendingFile js(json_path_);
      js.out() << "{\"kernel\": \"" << to_string(trace.kernel) << "\",\n\"ledger\": "
               << json::parse(t.ledger.to_json()).dump() << ",\n\"beams\": [";
      beams_json_.copy_to(js.out());
      js.out() << "\n]}\n";
      js.commit();
    }
  }

  std::size_t beams() const { return beams_; }

 private:
  const Scene& scene_;
  std::string obj_path_, json_path_;
  Selection sel_;
  double escape_length_;
  std::mutex mutex_;
  ScratchFile beams_obj_, footprints_obj_, beams_json_;
  std::size_t beams_ = 0;
  int max_generation_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"frustra-debug: the beam tree of a glTF scene's light pass as OBJ + MTL (each beam a closed\n"
               "polyhedron, grouped by generation and kind; footprints as polygons) and JSON (every beam's\n"
               "numbers, the ledger at the top). On one thread by default: with more, the beams come out in\n"
               "a different order each run."};
  std::string scene_path, obj_path, json_path, beam_id, pixel, kinds_text = "primary,reflected,refracted,escaped";
  int light = -1, width = 640;
  double escape_length = 0.0;
  bool quiet = false;
  cli.add_option("scene", scene_path, "glTF 2.0 scene (.gltf or .glb)")->required();
  cli.add_option("--obj", obj_path, "the OBJ to write (its MTL goes beside it)")->required();
  cli.add_option("--json", json_path, "also write every beam's numbers as JSON here");
  cli.add_option("--light", light, "trace only this light (index in the scene)")->check(CLI::NonNegativeNumber);
  cli.add_option("--kinds", kinds_text, "beam kinds to write: primary, reflected, refracted, and escaped for "
                                        "the parts that leave the scene")
      ->capture_default_str();
  cli.add_option("--beam", beam_id, "write only this beam (an id from the JSON, e.g. 3.q1.0), its ancestors "
                                    "and its descendants");
  cli.add_option("--pixel", pixel, "write only the beams that light the point the camera sees at pixel X,Y "
                                   "(of a --width wide image), and their ancestors");
  cli.add_option("-w,--width", width, "image width for --pixel")->check(CLI::Range(1, 65536))->capture_default_str();
  cli.add_option("--escape-length", escape_length, "how far escaped parts are drawn (default: the scene's diagonal)")
      ->check(CLI::PositiveNumber);
  app::TraceCommandLine command(1);
  command.add_to(cli);
  cli.add_flag("-q,--quiet", quiet, "no progress bar");
  if (const auto status = app::parse_command_line(cli, argc, argv)) return *status;

  try {
    TreeWriter::Selection sel;
    std::stringstream kinds(kinds_text);
    for (std::string k; std::getline(kinds, k, ',');) {
      if (k != "primary" && k != "reflected" && k != "refracted" && k != "escaped")
        throw std::invalid_argument("--kinds: unknown kind '" + k + "' (primary, reflected, refracted, escaped)");
      sel.kinds.insert(k);
    }
    if (!beam_id.empty()) sel.beam = beam_id;
    Scene scene = command.load_scene(scene_path);
    if (light >= 0) {
      if (std::size_t(light) >= scene.lights.size())
        throw std::invalid_argument("--light " + std::to_string(light) + ": the scene has " +
                                    std::to_string(scene.lights.size()) + " lights");
      scene.lights = {scene.lights[std::size_t(light)]};
    }
    TraceOptions trace = command.trace_options(scene);
    if (escape_length <= 0.0) {
      const Bounds3 b = scene.bounds();
      escape_length = b.empty() ? 1.0 : std::max(glm::length(b.hi - b.lo), 1e-9);
    }

    if (!pixel.empty()) {
      // A first pass finds the footprints at the pixel's point.
      int x = 0, y = 0;
      char comma = 0;
      std::istringstream in(pixel);
      if (!(in >> x >> comma >> y) || comma != ',' || !in.eof())
        throw std::invalid_argument("--pixel " + pixel + ": expected X,Y");
      const Camera& cam = scene.camera(command.camera());
      const int height = image_height(cam, width);
      if (x < 0 || y < 0 || x >= width || y >= height)
        throw std::invalid_argument("--pixel " + pixel + ": outside the " + std::to_string(width) + "x" +
                                    std::to_string(height) + " image");
      app::ProgressBar bar("light pass (finding the pixel's beams)", !quiet, "beams split");
      TraceOptions first = trace;
      first.progress = [&](double f, std::uint64_t beams) { bar.update(f, beams); };
      const LightTransport t = trace_lights(scene, first);
      bar.finish();
      const FootprintIndex index(t.footprints, scene.triangles);
      const Ray ray = camera_ray(cam, width, height, x + 0.5, y + 0.5);
      const RayHit hit = scene.bvh.intersect(scene.triangles, ray, 0.0, 1e300);
      std::set<std::string> ids;
      if (hit)
        for (std::uint32_t i : index.lighting(hit.triangle, ray.origin + ray.dir * hit.t, hit.front))
          ids.emplace(t.footprints[i].beam);
      std::cerr << "pixel " << x << "," << y << ": "
                << (hit ? "triangle " + std::to_string(hit.triangle) : std::string("no surface")) << ", lit by "
                << ids.size() << " beams\n";
      sel.lit_by = std::move(ids);
    }

    TreeWriter writer(scene, obj_path, json_path, sel, escape_length);
    app::ProgressBar bar("light pass", !quiet, "beams split");
    trace.progress = [&](double f, std::uint64_t beams) { bar.update(f, beams); };
    trace.on_split = [&](const SplitEvent& e) { writer.write(e); };
    const LightTransport t = trace_lights(scene, trace);
    bar.finish();
    writer.finish(t, trace);
    std::fprintf(stderr, "frustra-debug: %zu of %llu beams written to %s%s%s\n", writer.beams(),
                 (unsigned long long)t.stats.beams, obj_path.c_str(), json_path.empty() ? "" : " and ",
                 json_path.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

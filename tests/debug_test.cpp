// frustra-debug's output, read back with a real OBJ parser (tinyobjloader)
// and a JSON parser: one object per beam in the JSON; every beam's shells
// closed, consistently oriented, of positive volume; footprints on their
// receivers' planes; --beam and --pixel select exactly the right beams.
#include "frustra/gltf_loader.h"
#include "scene_generator.h"
#include "frustra/image_io.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiny_obj_loader.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <string>

namespace frustra {
namespace {

using nlohmann::json;

const std::string kData = FRUSTRA_DATA_DIR;

// Runs frustra-debug with `args`; its outputs go to base.obj / base.json.
json run_debug(const std::string& base, const std::string& args) {
  const std::string cmd = std::string(FRUSTRA_DEBUG_BIN) + " " + args + " --obj " + base + ".obj --json " + base +
                          ".json -q 2>/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(base + ".json");
  return json::parse(in);
}

std::string scratch(const std::string& name) { return ::testing::TempDir() + "frustra_debug_" + name; }

// Checks every beam_* object of the OBJ: its shells (connected by shared
// vertices) closed and consistently oriented, with positive volume; the
// footprints on their triangles' planes. Returns the number of beam objects.
std::size_t audit_obj(const std::string& path, const Scene& scene) {
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;
  tinyobj::ObjReader reader;
  EXPECT_TRUE(reader.ParseFromFile(path, config)) << reader.Error();
  const auto& pos = reader.GetAttrib().vertices;
  auto P = [&](int i) { return Vec3(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]); };
  std::size_t beams = 0;
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    const auto& mesh = shape.mesh;
    std::vector<std::vector<int>> faces;
    std::size_t at = 0;
    for (unsigned char n : mesh.num_face_vertices) {
      std::vector<int> f;
      for (unsigned k = 0; k < n; ++k) f.push_back(mesh.indices[at + k].vertex_index);
      at += n;
      faces.push_back(std::move(f));
    }
    if (shape.name.rfind("footprint_", 0) == 0) {
      const Triangle& t = scene.triangles[std::stoul(shape.name.substr(10))];
      const Vec3 n = glm::normalize(t.normal());
      const double size = glm::length(t.bounds().hi - t.bounds().lo);
      for (const auto& f : faces)
        for (int i : f) EXPECT_LE(std::abs(glm::dot(n, P(i) - t.v[0])), 1e-12 * (size + glm::length(t.v[0])));
      continue;
    }
    if (shape.name.rfind("beam_", 0) != 0) continue;
    ++beams;
    // Shells: faces connected through shared vertices.
    std::map<int, int> shell_of;
    std::vector<int> parent(faces.size());
    for (std::size_t i = 0; i < faces.size(); ++i) parent[i] = int(i);
    std::function<int(int)> root = [&](int i) { return parent[i] == i ? i : parent[i] = root(parent[i]); };
    for (std::size_t i = 0; i < faces.size(); ++i)
      for (int v : faces[i]) {
        auto [it, fresh] = shell_of.emplace(v, int(i));
        if (!fresh) parent[root(int(i))] = root(it->second);
      }
    std::map<int, std::map<std::pair<int, int>, int>> directed;  // shell -> edge -> uses
    std::map<int, double> volume;
    std::map<int, Vec3> origin;  // a vertex of each shell: volumes about it do not cancel
    for (std::size_t i = 0; i < faces.size(); ++i) origin.emplace(root(int(i)), P(faces[i][0]));
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const int s = root(int(i));
      const auto& f = faces[i];
      const Vec3 o = origin[s];
      for (std::size_t k = 0; k < f.size(); ++k) ++directed[s][{f[k], f[(k + 1) % f.size()]}];
      for (std::size_t k = 1; k + 1 < f.size(); ++k)
        volume[s] += glm::dot(P(f[0]) - o, glm::cross(P(f[k]) - o, P(f[k + 1]) - o)) / 6.0;
    }
    for (const auto& [s, edges] : directed) {
      for (const auto& [e, uses] : edges) {
        // Each edge once each way: closed (two faces) and consistently oriented.
        EXPECT_EQ(uses, 1) << shape.name << " edge " << e.first << "-" << e.second;
        EXPECT_EQ(edges.count({e.second, e.first}), 1u) << shape.name << " edge " << e.first << "-" << e.second;
      }
      EXPECT_GT(volume[s], 0.0) << shape.name;
    }
  }
  return beams;
}

TEST(Debug, EveryBeamIsAClosedOutwardPolyhedron) {
  // A mirror and a floor; and a generated scene of glass boxes on a floor.
  const std::string mirror = kData + "/debug/mirror_floor.gltf";
  json j = run_debug(scratch("mirror"), mirror);
  EXPECT_EQ(audit_obj(scratch("mirror") + ".obj", load_gltf(mirror)), j["beams"].size());
  EXPECT_GT(j["beams"].size(), 8u);

  SeededChoices choices(2);
  const std::string glass = scratch("glass.gltf");
  write_text_file(glass, generate_degenerate_gltf(DegenerateKind::Glass, choices));
  j = run_debug(scratch("glass"), glass + " --light-units radiometric --max-depth 3");
  const Scene scene = load_gltf(glass, {LightUnits::Radiometric});
  EXPECT_EQ(audit_obj(scratch("glass") + ".obj", scene), j["beams"].size());
  std::set<std::string> kinds;
  for (const json& b : j["beams"]) kinds.insert(b["kind"]);
  EXPECT_EQ(kinds, (std::set<std::string>{"primary", "reflected", "refracted"}));
  EXPECT_LE(j["ledger"]["total"]["rel_imbalance"].get<double>(), 1e-12);
}

// --beam ID: the beam, its ancestors (by parent links) and its descendants (by
// children links), compared with the full tree's JSON.
TEST(Debug, BeamSelectsItsAncestorsAndDescendants) {
  const std::string scene = kData + "/scenes/mirror_corridor.gltf";
  const json all = run_debug(scratch("corridor"), scene + " --max-depth 4");
  std::map<std::string, json> by_id;
  for (const json& b : all["beams"]) by_id[b["id"]] = b;
  // A beam of generation 2 with children.
  std::string target;
  for (const auto& [id, b] : by_id)
    if (b["generation"] == 2 && !b["ended"]["children"].empty()) {
      target = id;
      break;
    }
  ASSERT_FALSE(target.empty());
  std::set<std::string> want{target};
  for (json b = by_id[target]; !b["parent"].is_null();) {
    const std::string p = b["parent"];
    if (by_id.count(p)) want.insert(p);  // a quartered beam is split as its quarters
    b = by_id.count(p) ? by_id[p] : json{{"parent", nullptr}};
  }
  std::vector<std::string> stack{target};
  while (!stack.empty()) {
    const std::string id = stack.back();
    stack.pop_back();
    for (const json& c : by_id[id]["ended"]["children"]) {
      const std::string cid = c;
      // A child quartered before its split appears as its quarters.
      for (const auto& [other, b] : by_id)
        if (other == cid || other.rfind(cid + ".q", 0) == 0) {
          if (want.insert(other).second) stack.push_back(other);
        }
    }
  }
  const json some = run_debug(scratch("corridor_beam"), scene + " --max-depth 4 --beam " + target);
  std::set<std::string> got;
  for (const json& b : some["beams"]) got.insert(b["id"]);
  EXPECT_EQ(got, want);
}

// --pixel X,Y on a scene built so that the point the camera sees is lit by
// the lamp directly and by its image in the mirror: exactly two beams, one
// from the lamp (0, 1, 0) and one from its image (3, 1, 0), the second a child
// of the first's tree.
TEST(Debug, PixelSelectsTheBeamsThatLightItsPoint) {
  const std::string scene = kData + "/debug/mirror_floor.gltf";
  const json j = run_debug(scratch("pixel"), scene + " --pixel 320,213 --width 640");
  std::map<std::string, Vec3> apex;
  for (const json& b : j["beams"]) apex[b["id"]] = Vec3(b["apex"]["point"][0], b["apex"]["point"][1], b["apex"]["point"][2]);
  ASSERT_EQ(apex.size(), 2u);
  std::set<std::pair<double, double>> apexes;
  for (const auto& [id, p] : apex) apexes.insert({p.x, p.y});
  EXPECT_EQ(apexes, (std::set<std::pair<double, double>>{{0.0, 1.0}, {3.0, 1.0}}));
  const json reflected = j["beams"][0]["kind"] == "reflected" ? j["beams"][0] : j["beams"][1];
  EXPECT_EQ(reflected["kind"], "reflected");
  EXPECT_TRUE(apex.count(reflected["parent"].get<std::string>()));
}

}  // namespace
}  // namespace frustra

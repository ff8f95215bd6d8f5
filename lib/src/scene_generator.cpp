#include "scene_generator.h"

#include "frustra/math.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstring>

namespace frustra {

std::uint32_t SeededChoices::next() {
  // SplitMix64 (Steele, Lea and Flood 2014): tiny, and every seed is good.
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return std::uint32_t((z ^ (z >> 31)) >> 32);
}

const char* to_string(DegenerateKind kind) {
  switch (kind) {
    case DegenerateKind::Soup: return "soup";
    case DegenerateKind::Tiles: return "tiles";
    case DegenerateKind::Mirrors: return "mirrors";
    case DegenerateKind::Glass: return "glass";
    case DegenerateKind::Scales: return "scales";
    case DegenerateKind::Smooth: return "smooth";
  }
  return "?";
}

std::optional<DegenerateKind> parse_degenerate_kind(std::string_view name) {
  for (DegenerateKind k : kAllDegenerateKinds)
    if (name == to_string(k)) return k;
  return std::nullopt;
}

namespace {

using nlohmann::json;

// The palette every generator draws from, by index.
enum Mat { kDiffuse, kDiffuseTwoSided, kMirror, kMirrorTwoSided, kSolidGlass, kThinGlass, kRed, kMatCount };

json palette() {
  auto diffuse = [](const char* name, std::array<double, 3> c, bool two) {
    return json{{"name", name},
                {"doubleSided", two},
                {"pbrMetallicRoughness", {{"baseColorFactor", {c[0], c[1], c[2], 1.0}}, {"metallicFactor", 0.0}}}};
  };
  auto mirror = [](const char* name, bool two) {
    return json{{"name", name},
                {"doubleSided", two},
                {"pbrMetallicRoughness",
                 {{"baseColorFactor", {0.9, 0.9, 0.9, 1.0}}, {"metallicFactor", 1.0}, {"roughnessFactor", 0.0}}}};
  };
  auto glass = [](const char* name, bool solid) {
    json ext = {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                {"KHR_materials_ior", {{"ior", 1.5}}}};
    if (solid) ext["KHR_materials_volume"] = {{"thicknessFactor", 1.0}};
    return json{{"name", name},
                {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.0}}},
                {"extensions", ext}};
  };
  return json::array({diffuse("white", {0.8, 0.8, 0.8}, false), diffuse("white two-sided", {0.8, 0.8, 0.8}, true),
                      mirror("mirror", false), mirror("mirror two-sided", true), glass("solid glass", true),
                      glass("thin glass", false), diffuse("red", {0.8, 0.2, 0.1}, false)});
}

// Rotation (x, y, z, w) taking -Z to the unit vector d: how glTF aims lights and cameras.
std::array<double, 4> aim(Vec3 d) {
  d = glm::normalize(d);
  const Vec3 from(0.0, 0.0, -1.0);
  const double c = glm::dot(from, d);
  if (c < -1.0 + 1e-12) return {1.0, 0.0, 0.0, 0.0};  // half a turn about X
  const Vec3 axis = glm::cross(from, d);
  const double w = 1.0 + c;
  const double len = std::sqrt(w * w + glm::dot(axis, axis));
  return {axis.x / len, axis.y / len, axis.z / len, w / len};
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8 | (unsigned char)bytes[i + 2];
    for (int k = 18; k >= 0; k -= 6) out += table[(v >> k) & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = (unsigned char)bytes[i] << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

// Collects triangles per material and lights, and writes them as glTF: one
// non-indexed primitive per material, and one more per material for the
// triangles given vertex normals; float32 positions (the grids used here are
// exact in float).
class Builder {
 public:
  void tri(const Vec3& a, const Vec3& b, const Vec3& c, int mat) {
    for (const Vec3& p : {a, b, c}) positions_[mat].insert(positions_[mat].end(), {float(p.x), float(p.y), float(p.z)});
  }
  // A triangle with the normals na, nb, nc at its vertices (any length: written unit).
  void smooth_tri(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& na, const Vec3& nb, const Vec3& nc,
                  int mat) {
    for (const Vec3& p : {a, b, c}) smooth_[mat].insert(smooth_[mat].end(), {float(p.x), float(p.y), float(p.z)});
    for (Vec3 n : {na, nb, nc}) {
      n = glm::normalize(n);
      smooth_normals_[mat].insert(smooth_normals_[mat].end(), {float(n.x), float(n.y), float(n.z)});
    }
  }
  // a, b, c, d counter-clockwise seen from the front.
  void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int mat) {
    tri(a, b, c, mat);
    tri(a, c, d, mat);
  }
  // An axis-aligned box, faces outward (or inward: seen from inside).
  void box(const Vec3& lo, const Vec3& hi, int mat, bool inward = false) {
    auto P = [&](int i) { return Vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z); };
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
      if (inward) quad(P(f[3]), P(f[2]), P(f[1]), P(f[0]), mat);
      else quad(P(f[0]), P(f[1]), P(f[2]), P(f[3]), mat);
    }
  }
  void point_light(const Vec3& p, double intensity) {
    add_light({{"type", "point"}, {"intensity", intensity}}, p, Vec3(0.0, 0.0, -1.0));
  }
  void spot_light(const Vec3& p, const Vec3& dir, double outer, double intensity) {
    add_light({{"type", "spot"}, {"intensity", intensity}, {"spot", {{"innerConeAngle", outer * 0.5}, {"outerConeAngle", outer}}}},
              p, dir);
  }
  void directional_light(const Vec3& dir, double irradiance) {
    add_light({{"type", "directional"}, {"intensity", irradiance}}, Vec3(0.0), dir);
  }
  void camera(const Vec3& eye, const Vec3& target) {
    eye_ = eye;
    target_ = target;
  }

  std::string gltf(const std::string& title) const {
    json j;
    j["asset"] = {{"version", "2.0"}, {"generator", "frustra-fuzzgen: " + title}};
    j["extensionsUsed"] = {"KHR_lights_punctual", "KHR_materials_transmission", "KHR_materials_ior",
                           "KHR_materials_volume"};
    // Only the materials used, so that a loader's per-material warnings concern the scene.
    const json all = palette();
    json materials = json::array();
    std::string bin;
    json primitives = json::array(), accessors = json::array(), views = json::array();
    // A float VEC3 accessor of `p`, with its bounds (which POSITION needs).
    auto vec3s = [&](const std::vector<float>& p) {
      std::array<float, 3> lo{p[0], p[1], p[2]}, hi = lo;
      for (std::size_t i = 0; i < p.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3], p[i]);
        hi[i % 3] = std::max(hi[i % 3], p[i]);
      }
      views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", p.size() * 4}, {"target", 34962}});
      bin.append(reinterpret_cast<const char*>(p.data()), p.size() * 4);
      accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", p.size() / 3},
                           {"type", "VEC3"}, {"min", lo}, {"max", hi}});
      return accessors.size() - 1;
    };
    for (int m = 0; m < kMatCount; ++m) {
      if (positions_[m].empty() && smooth_[m].empty()) continue;
      materials.push_back(all[std::size_t(m)]);
      if (!positions_[m].empty())
        primitives.push_back(
            {{"attributes", {{"POSITION", vec3s(positions_[m])}}}, {"material", materials.size() - 1}, {"mode", 4}});
      if (!smooth_[m].empty())
        primitives.push_back({{"attributes", {{"POSITION", vec3s(smooth_[m])}, {"NORMAL", vec3s(smooth_normals_[m])}}},
                              {"material", materials.size() - 1},
                              {"mode", 4}});
    }
    json nodes = json::array();
    json scene_nodes = json::array();
    if (!primitives.empty()) {
      j["materials"] = materials;
      j["meshes"] = {{{"name", "degenerate"}, {"primitives", primitives}}};
      nodes.push_back({{"name", "geometry"}, {"mesh", 0}});
      scene_nodes.push_back(0);
      j["buffers"] = {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
      j["bufferViews"] = views;
      j["accessors"] = accessors;
    }
    json lights = json::array();
    for (std::size_t i = 0; i < lights_.size(); ++i) {
      lights.push_back(lights_[i].light);
      const auto q = aim(lights_[i].dir);
      nodes.push_back({{"name", "light " + std::to_string(i)},
                       {"translation", {lights_[i].at.x, lights_[i].at.y, lights_[i].at.z}},
                       {"rotation", {q[0], q[1], q[2], q[3]}},
                       {"extensions", {{"KHR_lights_punctual", {{"light", i}}}}}});
      scene_nodes.push_back(nodes.size() - 1);
    }
    j["extensions"] = {{"KHR_lights_punctual", {{"lights", lights}}}};
    j["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.9}, {"aspectRatio", 1.5}, {"znear", 0.01}}}}};
    const auto q = aim(target_ - eye_);
    nodes.push_back({{"name", "camera"},
                     {"camera", 0},
                     {"translation", {eye_.x, eye_.y, eye_.z}},
                     {"rotation", {q[0], q[1], q[2], q[3]}}});
    scene_nodes.push_back(nodes.size() - 1);
    j["nodes"] = nodes;
    j["scenes"] = {{{"nodes", scene_nodes}}};
    j["scene"] = 0;
    return j.dump(1);
  }

 private:
  struct LightNode {
    json light;
    Vec3 at, dir;
  };
  void add_light(json light, const Vec3& at, const Vec3& dir) { lights_.push_back({std::move(light), at, dir}); }

  std::array<std::vector<float>, kMatCount> positions_, smooth_, smooth_normals_;
  std::vector<LightNode> lights_;
  Vec3 eye_{0.0, 3.0, 7.0}, target_{0.0};
};

// A coordinate on the grid of half units in [-2, 2].
double grid(Choices& c) { return (c.below(9) - 4) * 0.5; }
Vec3 grid_point(Choices& c) { return {grid(c), grid(c), grid(c)}; }

// Aims that make beam edges graze: along the axes and the grid's diagonals.
Vec3 grid_direction(Choices& c) {
  for (;;) {
    const Vec3 d(c.below(3) - 1, c.below(3) - 1, c.below(3) - 1);
    if (d != Vec3(0.0)) return d;
  }
}

// One light: point, spot or directional, at a grid point (often on a surface
// or in its plane), aimed along the grid.
void grid_light(Builder& b, Choices& c, const Vec3& at) {
  switch (c.below(3)) {
    case 0: b.point_light(at, 1.0 + c.below(4)); break;
    case 1: b.spot_light(at, grid_direction(c), 0.25 + 0.25 * c.below(6), 2.0); break;
    default: b.directional_light(grid_direction(c), 1.0); break;
  }
}

int any_material(Choices& c) { return c.below(kMatCount); }

void soup(Builder& b, Choices& c) {
  const int n = 3 + c.below(10);
  std::vector<Vec3> used;
  for (int i = 0; i < n; ++i) {
    // Reusing earlier vertices makes shared edges and coincident triangles.
    auto vertex = [&] {
      if (!used.empty() && c.below(3) == 0) return used[std::size_t(c.below(int(used.size())))];
      used.push_back(grid_point(c));
      return used.back();
    };
    const Vec3 p = vertex(), q = vertex(), r = vertex();
    b.tri(p, q, r, any_material(c));
  }
  grid_light(b, c, used.empty() || c.coin() ? grid_point(c) : used[std::size_t(c.below(int(used.size())))]);
}

void tiles(Builder& b, Choices& c) {
  // A floor at y = 0 over [-2, 2]^2 in unit cells, some cut into four: their
  // new vertices sit on the edges of uncut neighbours (T-junctions).
  const int floor_mat = c.coin() ? kDiffuse : kDiffuseTwoSided;
  for (int i = -2; i < 2; ++i)
    for (int k = -2; k < 2; ++k) {
      const double x = i, z = k;
      if (c.below(3) == 0) {
        for (int s = 0; s < 4; ++s) {
          const double sx = x + 0.5 * (s & 1), sz = z + 0.5 * (s >> 1);
          b.quad({sx, 0, sz}, {sx, 0, sz + 0.5}, {sx + 0.5, 0, sz + 0.5}, {sx + 0.5, 0, sz}, floor_mat);
        }
      } else if (c.coin()) {
        b.quad({x, 0, z}, {x, 0, z + 1}, {x + 1, 0, z + 1}, {x + 1, 0, z}, floor_mat);
      } else {  // the other diagonal
        b.quad({x + 1, 0, z}, {x, 0, z}, {x, 0, z + 1}, {x + 1, 0, z + 1}, floor_mat);
      }
    }
  // Walls on the floor's edges at x = -2 and z = -2, sharing its edge lines.
  const int wall = c.below(3) == 0 ? kMirror : kRed;
  b.quad({-2, 0, -2}, {-2, 2, -2}, {-2, 2, 2}, {-2, 0, 2}, wall);
  b.quad({-2, 0, -2}, {2, 0, -2}, {2, 2, -2}, {-2, 2, -2}, kDiffuse);
  // A few blockers standing on the floor or lying on it (coplanar with it).
  for (int n = c.below(4); n > 0; --n) {
    const Vec3 p(grid(c), 0.0, grid(c));
    const Vec3 q = c.coin() ? Vec3(grid(c), 0.0, grid(c)) : Vec3(p.x, 0.5 * (1 + c.below(3)), p.z);
    const Vec3 r(grid(c), 0.5 * c.below(4), grid(c));
    b.tri(p, q, r, any_material(c));
  }
  // Lights in the floor's plane, in a wall's plane, on a tile corner, above.
  const Vec3 spots[] = {{0.5 * (c.below(9) - 4), 0.0, 0.5 * (c.below(9) - 4)},
                        {-2.0, 0.5 * c.below(5), grid(c)},
                        {double(c.below(5) - 2), 0.0, -2.0},
                        {grid(c), 0.5 * (1 + c.below(4)), grid(c)}};
  for (int n = 1 + c.below(2); n > 0; --n) grid_light(b, c, spots[c.below(4)]);
}

void mirrors(Builder& b, Choices& c) {
  // A room of mirrors, facing and at right angles (corner reflectors), some
  // walls diffuse so that light lands; the light inside or on a wall.
  const double h = 1.0 + 0.5 * c.below(3);
  const Vec3 lo(-h, 0.0, -h), hi(h, 2.0 * h, h);
  auto P = [&](int i) { return Vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z); };
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    const int m = c.below(3) == 0 ? kDiffuse : (c.coin() ? kMirror : kMirrorTwoSided);
    b.quad(P(f[3]), P(f[2]), P(f[1]), P(f[0]), m);  // facing in
  }
  // A mirror across a corner, and a mirror whose edge touches the floor.
  if (c.coin()) b.tri({lo.x, lo.y, lo.z + 1}, {lo.x + 1, lo.y, lo.z}, {lo.x, lo.y + 1, lo.z}, kMirrorTwoSided);
  if (c.coin()) b.quad({0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}, kMirrorTwoSided);
  const Vec3 at = c.coin() ? Vec3(0.5 * c.below(3), 0.5 * (1 + c.below(4)), 0.5 * c.below(3))
                           : Vec3(lo.x, 0.5 * (1 + c.below(3)), 0.0);  // on a wall
  grid_light(b, c, at);
}

void glass(Builder& b, Choices& c) {
  b.quad({-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}, kDiffuse);
  // Boxes resting on the floor (their bottom faces in its plane), some inside
  // others or sharing faces with them.
  for (int n = 1 + c.below(3); n > 0; --n) {
    const Vec3 lo(grid(c) * 0.5 - 0.5, 0.0, grid(c) * 0.5 - 0.5);
    const Vec3 hi = lo + Vec3(0.5 * (1 + c.below(3)), 0.5 * (1 + c.below(3)), 0.5 * (1 + c.below(3)));
    b.box(lo, hi, c.below(4) == 0 ? kThinGlass : kSolidGlass);
    if (c.coin()) b.box(lo + Vec3(0.25, 0.0, 0.25), hi - Vec3(0.25), kSolidGlass);  // nested, on the same floor
  }
  // A prism standing on the floor.
  if (c.coin()) {
    const Vec3 a(-1, 0, 1), d(1, 0, 1), e(0, 0, 2);
    const Vec3 up(0, 1, 0);
    b.tri(a, d, e, kSolidGlass);
    b.tri(a + up, e + up, d + up, kSolidGlass);
    b.quad(a, a + up, d + up, d, kSolidGlass);
    b.quad(d, d + up, e + up, e, kSolidGlass);
    b.quad(e, e + up, a + up, a, kSolidGlass);
  }
  grid_light(b, c, {grid(c), 0.5 * (2 + c.below(6)), grid(c)});
}

void scales(Builder& b, Choices& c) {
  // A floor a million metres across, tiles of a micrometre beside the light,
  // and ordinary objects in between.
  const double big = 1e6;
  b.quad({-big, 0, -big}, {-big, 0, big}, {big, 0, big}, {big, 0, -big}, kDiffuse);
  const Vec3 light(0.0, 1.0, 0.0);
  const double tiny = 1e-6;
  for (int n = 1 + c.below(4); n > 0; --n) {
    const Vec3 o = light + Vec3(grid(c), -0.5 - 0.5 * c.below(2), grid(c)) * tiny;
    b.tri(o, o + Vec3(tiny, 0, 0), o + Vec3(0, 0, tiny), any_material(c));
  }
  b.box({-0.5, 0.0, -0.5}, {0.5, 0.5 * (1 + c.below(2)), 0.5}, c.coin() ? kDiffuse : kMirror);
  b.quad({1, 0, -1}, {1, 0, 1}, {1, 1e3, 1}, {1, 1e3, -1}, kRed);  // a wall a kilometre high on the floor
  grid_light(b, c, light);
}

void smooth(Builder& b, Choices& c) {
  b.quad({-3, 0, -3}, {-3, 0, 3}, {3, 0, 3}, {3, 0, -3}, kDiffuse);
  const int specular[] = {kMirror, kMirrorTwoSided, kSolidGlass, kThinGlass};
  // A normal for a vertex of a triangle whose face normal is `face`: the
  // face's, a lean towards a grid direction, one all but in the triangle's
  // plane, or one in or past it (which the loader leaves flat, with a warning).
  auto lean = [&](const Vec3& face) {
    const double tilt[] = {0.0, 0.25, 1.0, 1e3, 1e7, -1.0};
    const Vec3 n = glm::normalize(face) + grid_direction(c) * tilt[c.below(6)];
    return glm::length(n) > 0.5 ? n : -face;  // the grid direction undid the face's: one facing away
  };
  // An octahedron on the grid (one solid, or a mirror), its vertex normals
  // the directions from its centre (a coarse smooth ball), or leaning.
  for (int n = 1 + c.below(2); n > 0; --n) {
    const Vec3 o(grid(c), 0.5 * (1 + c.below(3)), grid(c));
    const double r = 0.5 * (1 + c.below(2));
    const int mat = specular[c.below(4)];
    const bool round = c.coin();
    const Vec3 axes[6] = {{r, 0, 0}, {-r, 0, 0}, {0, r, 0}, {0, -r, 0}, {0, 0, r}, {0, 0, -r}};
    for (int x : {0, 1})
      for (int y : {2, 3})
        for (int z : {4, 5}) {
          Vec3 p = o + axes[x], q = o + axes[y], s = o + axes[z];
          if (glm::dot(glm::cross(q - p, s - p), p - o) < 0.0) std::swap(q, s);
          const Vec3 face = glm::cross(q - p, s - p);
          if (round) b.smooth_tri(p, q, s, p - o, q - o, s - o, mat);
          else b.smooth_tri(p, q, s, lean(face), lean(face), lean(face), mat);
        }
  }
  // A smooth square standing on the floor or lying in its plane.
  const Vec3 a(grid(c), 0.0, grid(c));
  const Vec3 u = c.coin() ? Vec3(1, 0, 0) : Vec3(0, 0, 1), v = c.coin() ? Vec3(0, 1, 0) : Vec3(0, 0, 1) - u;
  if (glm::length(glm::cross(u, v)) > 0.0) {
    const Vec3 face = glm::cross(u, v);
    const int mat = specular[c.below(4)];
    b.smooth_tri(a, a + u, a + u + v, lean(face), lean(face), lean(face), mat);
    b.smooth_tri(a, a + u + v, a + v, lean(face), lean(face), lean(face), mat);
  }
  // The light above, or in the square's plane.
  grid_light(b, c, c.coin() ? Vec3(grid(c), 0.5 * (2 + c.below(6)), grid(c)) : a + u * 0.5 * double(c.below(3)));
}

}  // namespace

std::string generate_degenerate_gltf(DegenerateKind kind, Choices& choices) {
  Builder b;
  b.camera({0.0, 3.0, 7.0}, {0.0, 0.5, 0.0});
  switch (kind) {
    case DegenerateKind::Soup: soup(b, choices); break;
    case DegenerateKind::Tiles: tiles(b, choices); break;
    case DegenerateKind::Mirrors: mirrors(b, choices); break;
    case DegenerateKind::Glass: glass(b, choices); break;
    case DegenerateKind::Scales: scales(b, choices); break;
    case DegenerateKind::Smooth: smooth(b, choices); break;
  }
  return b.gltf(std::string(to_string(kind)) + " scene");
}

}  // namespace frustra

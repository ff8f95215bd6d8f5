#include "frustra/beam_mesh.h"

#include "floating_point.h"

#include <algorithm>
#include <cmath>

namespace frustra {
namespace {

// A shell whose volume is below this fraction of its size cubed is flat (a
// fragment lying on the surface its beam left): there is nothing to draw, and
// its faces' orientation would be rounding noise to a reader.
constexpr double kFlatShell = 1e-9;
// And a shell no bigger than this many ulps of its coordinates is rounding
// noise (a sliver part), not geometry.
constexpr double kNoiseShell = 1024.0 * kDoubleEpsilon;

// Where the ray of the beam through x meets the plane through o with normal n.
Vec3 onto_plane(const Apex& apex, const Vec3& x, const Vec3& o, const Vec3& n) {
  const Vec3 d = apex.ray_to(x);
  const double along = glm::dot(n, d);
  if (along == 0.0) return x;
  return x + d * (glm::dot(n, o - x) / along);
}

}  // namespace

double Shell::volume() const {
  // About a vertex of the shell, not the origin: a small shell far out would
  // lose its volume to cancellation.
  if (vertices.empty()) return 0.0;
  const Vec3 o = vertices[0];
  double six_v = 0.0;
  for (const auto& f : faces)
    for (std::size_t i = 1; i + 1 < f.size(); ++i)
      six_v += glm::dot(vertices[std::size_t(f[0])] - o,
                        glm::cross(vertices[std::size_t(f[i])] - o, vertices[std::size_t(f[i + 1])] - o));
  return six_v / 6.0;
}

std::optional<Shell> beam_shell(const Beam& beam, const ConvexPolygon& part, bool escaped, double escape_length) {
  const std::size_t k = part.v.size();
  if (k < 3) return std::nullopt;
  // The start of each edge ray: the apex, the near plane, or the base's plane.
  std::vector<Vec3> start(k), end(k);
  const bool pyramid = !beam.apex.at_infinity && !beam.near;
  std::optional<std::pair<Vec3, Vec3>> plane;  // point, normal
  if (beam.near) {
    const Vec3 a = beam.near->a.p, b = beam.near->b, c = beam.near->c;
    plane = {b, beam.near->a.at_infinity ? glm::cross(a, c - b) : glm::cross(b - a, c - a)};
  } else if (beam.apex.at_infinity) {
    plane = {beam.corners[0], beam.apex.p};  // a prism starts across its rays
  }
  for (std::size_t i = 0; i < k; ++i) {
    start[i] = pyramid ? beam.apex.p : onto_plane(beam.apex, part.v[i], plane->first, plane->second);
    end[i] = part.v[i];
    if (escaped) end[i] = start[i] + glm::normalize(beam.apex.ray_to(part.v[i])) * escape_length;
  }
  Shell s;
  // Shared vertices: a start point equal to its end point (a part touching the
  // start) is one vertex, so the degenerate side faces fall away cleanly.
  auto index = [&](const Vec3& p) {
    for (std::size_t i = 0; i < s.vertices.size(); ++i)
      if (s.vertices[i] == p) return int(i);
    s.vertices.push_back(p);
    return int(s.vertices.size()) - 1;
  };
  std::vector<int> si(k), ei(k);
  for (std::size_t i = 0; i < k; ++i) {
    si[i] = index(start[i]);
    ei[i] = index(end[i]);
  }
  auto add = [&](std::vector<int> f) {
    f.erase(std::unique(f.begin(), f.end()), f.end());
    while (f.size() > 1 && f.front() == f.back()) f.pop_back();
    if (f.size() >= 3) s.faces.push_back(std::move(f));
  };
  add(ei);
  if (!pyramid) add(std::vector<int>(si.rbegin(), si.rend()));
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t j = (i + 1) % k;
    add({si[i], si[j], ei[j], ei[i]});
  }
  // The part is positively oriented from the apex (its vertices wind about
  // the beam's rays by the right-hand rule), so the end cap as it comes faces
  // away from the apex, the start cap reversed faces towards it, and the side
  // quads (start i, start i+1, end i+1, end i) face out of the cone. Built
  // so, not tested: a sliver's normals would be rounding noise.
  Bounds3 box;
  for (const Vec3& p : s.vertices) box.extend(p);
  const double size = glm::length(box.hi - box.lo);
  const double magnitude = std::max(glm::length(box.lo), glm::length(box.hi));
  if (!(size > kNoiseShell * magnitude) || !(s.volume() > kFlatShell * size * size * size)) return std::nullopt;
  return s;
}

}  // namespace frustra

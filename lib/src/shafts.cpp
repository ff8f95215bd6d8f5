#include "frustra/shafts.h"

#include "frustra/medium.h"
#include "frustra/scene.h"
#include "surface_optics.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

namespace frustra {
namespace {

constexpr std::uint32_t kLeafSize = 4;
// Split planes tried per axis when the tree is built.
constexpr int kSahBins = 16;
// The most slices a shaft's box is cut into (see slice_boxes).
constexpr int kMaxSlices = 16;
// Halvings of a shaft's interval before its quadrature is taken as it stands
// (2^12 pieces: far more than any smooth integrand needs).
constexpr int kMaxQuadratureDepth = 12;

// The 3-point Gauss and 7-point Kronrod rules on [-1, 1]: the Kronrod
// abscissae (the Gauss ones are the odd entries: +-sqrt(3/5) and 0), their
// weights, and the Gauss weights of the odd entries. Seven evaluations per
// piece: most shafts a ray crosses are thin, their integrands nearly linear.
constexpr std::array<double, 4> kKronrodX = {0.960491268708020283423507092629080, 0.774596669241483377035853079956480,
                                             0.434243749346802558002071502844628, 0.0};
constexpr std::array<double, 4> kKronrodW = {0.104656226026467265193823857192073, 0.268488089868333440728569280666710,
                                             0.401397414775962222905051818618432, 0.450916538658474142345110087045571};
constexpr std::array<double, 2> kGaussW = {0.555555555555555555555555555555556, 0.888888888888888888888888888888889};

double largest(const Spectrum& s) { return std::max({std::abs(s.x), std::abs(s.y), std::abs(s.z)}); }

// The integral of f over [a, b], halving each piece until its Gauss and
// Kronrod estimates agree to `tolerance` of the whole.
template <class F>
Spectrum adaptive_quadrature(F&& f, double a, double b, double tolerance) {
  struct Piece {
    double a, b;
    int depth;
  };
  auto rule = [&](double lo, double hi, Spectrum& error) {
    const double c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
    const Spectrum mid = f(c);
    Spectrum kronrod = mid * kKronrodW[3], gauss = mid * kGaussW[1];
    for (int i = 0; i < 3; ++i) {
      const Spectrum pair = f(c - h * kKronrodX[i]) + f(c + h * kKronrodX[i]);
      kronrod += pair * kKronrodW[i];
      if (i % 2 == 1) gauss += pair * kGaussW[i / 2];
    }
    error = (kronrod - gauss) * h;
    return kronrod * h;
  };
  Spectrum error;
  Spectrum whole = rule(a, b, error);
  if (largest(error) <= tolerance * largest(whole)) return whole;
  const double scale = largest(whole);
  Spectrum total(0.0);
  std::vector<Piece> stack{{a, 0.5 * (a + b), 1}, {0.5 * (a + b), b, 1}};
  while (!stack.empty()) {
    const Piece p = stack.back();
    stack.pop_back();
    const Spectrum v = rule(p.a, p.b, error);
    // Each piece is held to its share of the tolerance (by its length).
    if (p.depth >= kMaxQuadratureDepth || largest(error) <= tolerance * scale * (p.b - p.a) / (b - a)) {
      total += v;
      continue;
    }
    const double m = 0.5 * (p.a + p.b);
    stack.push_back({p.a, m, p.depth + 1});
    stack.push_back({m, p.b, p.depth + 1});
  }
  return total;
}

// The plane through a, b, c whose positive side orient3d calls positive, as
// n . x >= offset (an apex at infinity: the plane through b and c along it).
// The normal is (b - a) x (c - b): a short edge c - b (a sliver of a
// fragment seen from far away) is rounded once, where (c - a) would cancel
// against (b - a) and leave the normal noise.
void plane_of(const Apex& a, const Vec3& b, const Vec3& c, Vec3& n, double& offset) {
  n = glm::cross(a.at_infinity ? a.p : b - a.p, c - b);
  offset = glm::dot(n, b);
}

Vec3 vector_area_of(const std::vector<Vec3>& v) {
  Vec3 s(0.0);
  for (std::size_t i = 1; i + 1 < v.size(); ++i) s += glm::cross(v[i] - v[0], v[i + 1] - v[0]);
  return s;
}

// The ends of a shaft, far and near: each its section's image on the rays
// (as many points, in order) or a single point, the apex. A shaft is the
// convex hull of its ends; an end the shaft does not have (a light's beam has
// no near plane, an escaped piece no far one) is replaced by the section
// scaled from the apex (moved along the rays from one at infinity) until it
// lies past every corner of the medium's box, which then holds what the
// shaft has of the box.
void shaft_ends(const Shaft& s, const Bounds3* box, std::vector<Vec3>& far, std::vector<Vec3>& near) {
  const Vec3 area = vector_area_of(s.section);
  const Vec3& v0 = s.section[0];
  auto beyond_box = [&](double sign) {
    // The section's plane moved along the rays, `sign` +1 forwards, -1 back,
    // until no corner of the box is beyond it.
    if (s.apex.at_infinity) {
      const Vec3 d = s.apex.p;
      const Vec3 n = glm::dot(area, d) < 0.0 ? -area : area;
      double lambda = 0.0;
      for (int k = 0; k < 8; ++k) lambda = std::max(lambda, sign * glm::dot(n, box->corner(k) - v0) / glm::dot(n, d));
      for (const Vec3& v : s.section) (sign > 0.0 ? far : near).push_back(v + sign * lambda * d);
      return;
    }
    const Vec3 n = glm::dot(area, v0 - s.apex.p) < 0.0 ? -area : area;
    const double h0 = glm::dot(n, v0 - s.apex.p);
    double lambda = 1.0;
    for (int k = 0; k < 8; ++k) lambda = std::max(lambda, glm::dot(n, box->corner(k) - s.apex.p) / h0);
    for (const Vec3& v : s.section) far.push_back(s.apex.p + lambda * (v - s.apex.p));
  };
  if (s.triangle >= 0) far = s.section;
  else if (s.converging) far.push_back(s.apex.p);
  else beyond_box(1.0);
  // The near end.
  if (s.near) {
    Vec3 n;
    double offset;
    plane_of(s.near->a, s.near->b, s.near->c, n, offset);
    for (const Vec3& v : s.section) {
      const Vec3 u = s.apex.light_at(v, s.converging);
      near.push_back(v - u * ((glm::dot(n, v) - offset) / glm::dot(n, u)));
    }
  } else if (!s.apex.at_infinity) {
    near.push_back(s.apex.p);
  } else {
    beyond_box(-1.0);
  }
}

// The boxes of a shaft's slices: a long thin shaft (a cone from a light to a
// far wall) has a box most rays cross, so it is cut, across the line between
// its ends' centres, into slices about as long as it is wide, each boxed
// exactly: the hull's vertices in the slice and its edges' crossings of the
// slice's faces.
void slice_boxes(const std::vector<Vec3>& far, const std::vector<Vec3>& near, std::vector<Bounds3>& out) {
  auto centre = [](const std::vector<Vec3>& v) {
    Vec3 c(0.0);
    for (const Vec3& p : v) c += p;
    return c / double(v.size());
  };
  auto width = [](const std::vector<Vec3>& v) {
    Bounds3 b;
    for (const Vec3& p : v) b.extend(p);
    return glm::length(b.hi - b.lo);
  };
  Vec3 axis = centre(far) - centre(near);
  const double length = glm::length(axis);
  const double wide = std::max(width(far), width(near));
  const int slices = length > 0.0 && wide > 0.0 ? int(std::clamp(std::ceil(length / wide), 1.0, double(kMaxSlices))) : 1;
  std::vector<std::pair<Vec3, Vec3>> edges;
  auto ring = [&](const std::vector<Vec3>& v) {
    if (v.size() > 1)
      for (std::size_t i = 0; i < v.size(); ++i) edges.push_back({v[i], v[(i + 1) % v.size()]});
  };
  ring(far);
  ring(near);
  for (std::size_t i = 0; i < std::max(far.size(), near.size()); ++i)
    edges.push_back({far[far.size() > 1 ? i : 0], near[near.size() > 1 ? i : 0]});
  if (slices == 1) {
    Bounds3& b = out.emplace_back();
    for (const auto& [p, q] : edges) b.extend(p), b.extend(q);
    return;
  }
  axis /= length;
  double lo = 1e300, hi = -1e300;
  for (const auto& [p, q] : edges) {
    lo = std::min({lo, glm::dot(axis, p), glm::dot(axis, q)});
    hi = std::max({hi, glm::dot(axis, p), glm::dot(axis, q)});
  }
  for (int k = 0; k < slices; ++k) {
    const double a = k == 0 ? lo : lo + (hi - lo) * k / slices, b = k + 1 == slices ? hi : lo + (hi - lo) * (k + 1) / slices;
    Bounds3& box = out.emplace_back();
    for (const auto& [p, q] : edges) {
      const double sp = glm::dot(axis, p), sq = glm::dot(axis, q);
      if (sp >= a && sp <= b) box.extend(p);
      if (sq >= a && sq <= b) box.extend(q);
      for (double v : {a, b})
        if ((sp < v) != (sq < v)) box.extend(p + (q - p) * ((v - sp) / (sq - sp)));
    }
  }
}

// Whether the ray (its inverse direction `inv`, infinite along an axis it
// does not move on) meets box b for some t in [t0, t1].
bool overlaps(const Bounds3& b, const Ray& ray, const Vec3& inv, double t0, double t1) {
  for (int k = 0; k < 3; ++k) {
    double lo = (b.lo[k] - ray.origin[k]) * inv[k], hi = (b.hi[k] - ray.origin[k]) * inv[k];
    if (std::isnan(lo) || std::isnan(hi)) {  // not moving along k: inside the slab or not
      if (ray.origin[k] < b.lo[k] || ray.origin[k] > b.hi[k]) return false;
      continue;
    }
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
    if (t0 > t1) return false;
  }
  return true;
}

// The parameters t in (lo, hi) where the ray crosses the cone about `axis`
// (unit) from apex a of cosine c (the nappe where (x - a) . axis has the sign
// of c), appended to `out`.
void cone_crossings(const Ray& ray, const Vec3& a, const Vec3& axis, double c, double lo, double hi,
                    std::vector<double>& out) {
  const Vec3 m = ray.origin - a;
  const double da = glm::dot(ray.dir, axis), ma = glm::dot(m, axis), c2 = c * c;
  const double q2 = da * da - c2 * glm::dot(ray.dir, ray.dir);
  const double q1 = 2.0 * (ma * da - c2 * glm::dot(m, ray.dir));
  const double q0 = ma * ma - c2 * glm::dot(m, m);
  auto keep = [&](double t) {
    if (t > lo && t < hi && (c == 0.0 || (ma + t * da > 0.0) == (c > 0.0))) out.push_back(t);
  };
  if (q2 == 0.0) {
    if (q1 != 0.0) keep(-q0 / q1);
    return;
  }
  const double disc = q1 * q1 - 4.0 * q2 * q0;
  if (!(disc > 0.0)) return;
  // The root of the larger magnitude first, the other from their product.
  const double big = -0.5 * (q1 + std::copysign(std::sqrt(disc), q1));
  if (big != 0.0) {
    keep(big / q2);
    keep(q0 / big);
  }
}

// Whether two shafts carry the same light: the same function of the point.
bool same_light(const Shaft& a, const Shaft& b) {
  auto same_plane = [](const std::optional<PointPlane>& p, const std::optional<PointPlane>& q) {
    return p.has_value() == q.has_value() && (!p || (p->a == q->a && p->b == q->b && p->c == q->c));
  };
  return a.apex == b.apex && a.converging == b.converging && a.intensity == b.intensity && a.axis == b.axis &&
         a.light == b.light && a.medium == b.medium && same_plane(a.start, b.start);
}

std::uint64_t light_hash(const Shaft& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&](double v) { h = (h ^ std::bit_cast<std::uint64_t>(v)) * 0x100000001b3ull; };
  for (int k = 0; k < 3; ++k) mix(s.apex.p[k]), mix(s.intensity[k]);
  if (s.start) for (int k = 0; k < 3; ++k) mix(s.start->b[k]);
  mix(double(s.light)), mix(double(s.medium));
  return h;
}

}  // namespace

ShaftIndex::FloatBox::FloatBox(const Bounds3& b) {
  for (int k = 0; k < 3; ++k) {
    lo[k] = float(b.lo[k]);
    if (double(lo[k]) > b.lo[k]) lo[k] = std::nextafter(lo[k], -std::numeric_limits<float>::infinity());
    hi[k] = float(b.hi[k]);
    if (double(hi[k]) < b.hi[k]) hi[k] = std::nextafter(hi[k], std::numeric_limits<float>::infinity());
  }
}

ShaftIndex::ShaftIndex(const Scene& scene, std::span<const Shaft> shafts, double tolerance)
    : scene_(&scene), shafts_(shafts), tolerance_(tolerance) {
  prepared_.resize(shafts.size());
  std::vector<Vec3> far, near;
  std::vector<Bounds3> boxes;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> groups;  // by light_hash: a shaft of each group
  std::uint32_t group_count = 0;
  for (std::size_t i = 0; i < shafts.size(); ++i) {
    const Shaft& s = shafts[i];
    Prepared& p = prepared_[i];
    std::vector<std::uint32_t>& seen = groups[light_hash(s)];
    const auto same = std::find_if(seen.begin(), seen.end(), [&](std::uint32_t j) { return same_light(shafts[j], s); });
    if (same != seen.end()) {
      p.group = prepared_[*same].group;
    } else {
      p.group = group_count++;
      seen.push_back(std::uint32_t(i));
    }
    p.first_plane = std::uint32_t(planes_.size());
    const std::size_t m = s.section.size();
    for (std::size_t k = 0; k < m; ++k) {
      Plane& pl = planes_.emplace_back();
      plane_of(s.apex, s.section[k], s.section[(k + 1) % m], pl.n, pl.offset);
    }
    if (s.near) {
      Plane& pl = planes_.emplace_back();
      plane_of(s.near->a, s.near->b, s.near->c, pl.n, pl.offset);
    }
    if (s.triangle >= 0) {
      // The lit side of the fragment's plane: where the light comes from.
      const Triangle& tri = scene.triangles[s.triangle];
      Plane& pl = planes_.emplace_back();
      pl.n = tri.normal();
      if (glm::dot(pl.n, s.apex.light_at(PolygonView{s.section}.centroid(), s.converging)) > 0.0) pl.n = -pl.n;
      pl.offset = glm::dot(pl.n, tri.v[0]);
    }
    p.planes = std::uint32_t(planes_.size()) - p.first_plane;
    const Bounds3* box = scene.medium_box(s.medium);
    if (s.triangle < 0 && !s.converging && !box) continue;  // unbounded: left out (an open solid's interior)
    far.clear();
    near.clear();
    shaft_ends(s, box, far, near);
    boxes.clear();
    slice_boxes(far, near, boxes);
    for (Bounds3& b : boxes) {
      if (box) {
        b.lo = glm::max(b.lo, box->lo);
        b.hi = glm::min(b.hi, box->hi);
      }
      if (b.empty()) continue;
      // Padded by rounding: the box is a construction, and must hold the shaft.
      const Vec3 pad = (glm::abs(b.lo) + glm::abs(b.hi)) * 1e-12 + 1e-300;
      items_.push_back({FloatBox(Bounds3{b.lo - pad, b.hi + pad}), std::uint32_t(i)});
    }
  }
  // The tree: each node's boxes split along the axis and at the plane (of
  // kSahBins per axis, by their centres) that minimise the surface area
  // heuristic, the expected cost of a ray through the node; long thin shafts
  // overlap, and a median split leaves most rays in both children.
  order_.resize(items_.size());
  std::iota(order_.begin(), order_.end(), 0u);
  if (order_.empty()) return;
  struct Task {
    std::uint32_t node, first, count;
  };
  auto area = [](const Bounds3& b) {
    if (b.empty()) return 0.0;
    const Vec3 e = b.hi - b.lo;
    return e.x * e.y + e.y * e.z + e.z * e.x;
  };
  nodes_.push_back({});
  std::vector<Task> tasks{{0, 0, std::uint32_t(order_.size())}};
  while (!tasks.empty()) {
    const Task t = tasks.back();
    tasks.pop_back();
    Bounds3 box, centres;
    for (std::uint32_t i = t.first; i < t.first + t.count; ++i) {
      box.extend(items_[order_[i]].box.bounds());
      centres.extend(items_[order_[i]].box.bounds().centre());
    }
    nodes_[t.node].box = FloatBox(box);
    auto leaf = [&] {
      nodes_[t.node].first = t.first;
      nodes_[t.node].count = t.count;
    };
    if (t.count <= kLeafSize) {
      leaf();
      continue;
    }
    int best_axis = -1, best_bin = 0;
    double best_cost = double(t.count) * area(box);  // as a leaf
    for (int axis = 0; axis < 3; ++axis) {
      const double lo = centres.lo[axis], width = centres.hi[axis] - lo;
      if (!(width > 0.0)) continue;
      std::array<Bounds3, kSahBins> bins;
      std::array<std::uint32_t, kSahBins> counts{};
      for (std::uint32_t i = t.first; i < t.first + t.count; ++i) {
        const Bounds3 b = items_[order_[i]].box.bounds();
        const int k = std::min(kSahBins - 1, int((b.centre()[axis] - lo) / width * kSahBins));
        bins[k].extend(b);
        ++counts[k];
      }
      std::array<double, kSahBins> right_cost{};
      Bounds3 acc;
      std::uint32_t n = 0;
      for (int k = kSahBins - 1; k > 0; --k) {
        acc.extend(bins[k]);
        n += counts[k];
        right_cost[k] = n * area(acc);
      }
      acc = Bounds3{};
      n = 0;
      for (int k = 0; k + 1 < kSahBins; ++k) {
        acc.extend(bins[k]);
        n += counts[k];
        const double cost = n * area(acc) + right_cost[k + 1];
        if (n > 0 && n < t.count && cost < best_cost) best_cost = cost, best_axis = axis, best_bin = k;
      }
    }
    if (best_axis < 0) {
      leaf();
      continue;
    }
    const double lo = centres.lo[best_axis], width = centres.hi[best_axis] - lo;
    auto begin = order_.begin() + t.first;
    const auto middle = std::partition(begin, begin + t.count, [&](std::uint32_t i) {
      return std::min(kSahBins - 1, int((items_[i].box.bounds().centre()[best_axis] - lo) / width * kSahBins)) <=
             best_bin;
    });
    const std::uint32_t half = std::uint32_t(middle - begin);
    const std::uint32_t left = std::uint32_t(nodes_.size());
    nodes_.push_back({});
    nodes_.push_back({});
    nodes_[t.node].first = left;
    nodes_[t.node].right = left + 1;
    tasks.push_back({left, t.first, half});
    tasks.push_back({left + 1, t.first + half, t.count - half});
  }
}

template <class Visit>
void ShaftIndex::for_each_crossing(const Ray& ray, double t0, double t1, int medium, Visit&& visit) const {
  if (nodes_.empty() || !(t0 < t1)) return;
  if (const Bounds3* box = scene_->medium_box(medium)) {
    const Interval in = clip_to_box(*box, ray.origin, ray.dir, t0, t1);
    if (in.empty()) return;
    t0 = in.lo, t1 = in.hi;
  }
  const Vec3 inv = 1.0 / ray.dir;
  // Each shaft is clipped once, the first time the ray meets one of its
  // slices' boxes: a per-thread stamp marks the shafts seen by this query.
  thread_local std::vector<std::uint32_t> stamp, stack;
  thread_local std::uint32_t query = 0;
  if (stamp.size() < shafts_.size()) stamp.resize(shafts_.size(), query);
  if (++query == 0) std::fill(stamp.begin(), stamp.end(), query++);
  stack.assign(1, 0);
  while (!stack.empty()) {
    const Node& node = nodes_[stack.back()];
    stack.pop_back();
    if (!overlaps(node.box.bounds(), ray, inv, t0, t1)) continue;
    if (node.count == 0) {
      stack.push_back(node.first);
      stack.push_back(node.right);
      continue;
    }
    for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
      const Item& item = items_[order_[k]];
      if (stamp[item.shaft] == query || !overlaps(item.box.bounds(), ray, inv, t0, t1)) continue;
      stamp[item.shaft] = query;
      clip(item.shaft, ray, t0, t1, medium, visit);
    }
  }
}

template <class Visit>
void ShaftIndex::clip(std::uint32_t i, const Ray& ray, double t0, double t1, int medium, Visit&& visit) const {
  if (shafts_[i].medium != medium) return;
  const Prepared& p = prepared_[i];
  double lo = t0, hi = t1;
  for (std::uint32_t j = p.first_plane; j < p.first_plane + p.planes && lo < hi; ++j) {
    const Plane& pl = planes_[j];
    const double rate = glm::dot(pl.n, ray.dir), inside = glm::dot(pl.n, ray.origin) - pl.offset;
    if (rate == 0.0) {
      if (inside < 0.0) hi = lo;
      continue;
    }
    const double t = -inside / rate;
    if (rate > 0.0) lo = std::max(lo, t);
    else hi = std::min(hi, t);
  }
  if (lo < hi) visit(i, lo, hi);
}

std::vector<ShaftIndex::Crossing> ShaftIndex::crossings(const Ray& ray, double t0, double t1, int medium) const {
  std::vector<Crossing> out;
  for_each_crossing(ray, t0, t1, medium, [&](std::uint32_t i, double lo, double hi) { out.push_back({i, lo, hi}); });
  std::sort(out.begin(), out.end(), [](const Crossing& a, const Crossing& b) { return a.shaft < b.shaft; });
  return out;
}

Spectrum ShaftIndex::inscattered(const Ray& ray, double t0, double t1, int medium) const {
  if (shafts_.empty()) return Spectrum(0.0);
  const double unit = glm::length(ray.dir);
  struct Segment {
    std::uint32_t group, shaft;
    double lo, hi;
  };
  std::vector<Segment> segments;
  for_each_crossing(ray, t0, t1, medium, [&](std::uint32_t i, double lo, double hi) {
    segments.push_back({prepared_[i].group, i, lo, hi});
  });
  // Segments of one light that meet (neighbouring fragments share their side
  // planes) are one integral.
  std::sort(segments.begin(), segments.end(), [](const Segment& a, const Segment& b) {
    return a.group != b.group ? a.group < b.group : a.lo < b.lo;
  });
  Spectrum sum(0.0);
  for (std::size_t k = 0; k < segments.size();) {
    Segment run = segments[k];
    for (++k; k < segments.size() && segments[k].group == run.group && segments[k].lo <= run.hi; ++k)
      run.hi = std::max(run.hi, segments[k].hi);
    sum += integrate(shafts_[run.shaft], ray, run.lo, run.hi, unit);
  }
  return sum;
}

Spectrum ShaftIndex::integrate(const Shaft& s, const Ray& ray, double lo, double hi, double unit) const {
  const Medium m = scene_->medium(s.medium);
  const Bounds3* box = scene_->medium_box(s.medium);
  const Spectrum extinction = m.extinction();
  const LightPath path{s.apex, s.converging, s.start ? &*s.start : nullptr, box};
  const Light& light = scene_->lights[s.light];
  const Vec3 to_eye = -ray.dir / unit;
  // The transmittance back to the ray's origin, and to the light.
  // The ray inside the medium's box from t = 0 on.
  const Interval inside = box ? clip_to_box(*box, ray.origin, ray.dir, 0.0, std::numeric_limits<double>::infinity())
                              : Interval{0.0, std::numeric_limits<double>::infinity()};
  auto eye = [&](double t) {
    const double length = std::max(0.0, std::min(t, inside.hi) - inside.lo) * unit;
    return transmittance(extinction, length);
  };
  auto scattered = [&](const Vec3& x, const Vec3& travel) {
    return m.sigma_s * henyey_greenstein(glm::dot(travel, to_eye), m.g) * transmittance(extinction, path.length_to(x));
  };
  if (s.apex.at_infinity) {
    const Vec3 travel = glm::normalize(s.apex.p);
    return adaptive_quadrature(
        [&](double t) {
          const Vec3 x = ray.origin + ray.dir * t;
          return s.intensity * scattered(x, travel) * eye(t) * unit;
        },
        lo, hi, tolerance_);
  }
  // t = tc + h tan(xi) / unit: the ray's nearest point to the apex at tc, h away.
  const Vec3& a = s.apex.p;
  const double tc = glm::dot(a - ray.origin, ray.dir) / (unit * unit);
  const double h = glm::length(a - (ray.origin + ray.dir * tc));
  if (!(h > 0.0)) return Spectrum(0.0);  // the ray through the light itself: a set of measure zero
  // Split where the ray crosses the cones at which a spot's falloff bends:
  // smooth between them, the quadrature converges fast.
  std::vector<double> cuts{lo};
  if (s.axis && light.kind == LightKind::Spot)
    for (double c : light.falloff_bends()) cone_crossings(ray, a, *s.axis, c, lo, hi, cuts);
  cuts.push_back(hi);
  std::sort(cuts.begin(), cuts.end());
  Spectrum total(0.0);
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double xi0 = std::atan((cuts[k] - tc) * unit / h), xi1 = std::atan((cuts[k + 1] - tc) * unit / h);
    total += adaptive_quadrature(
      [&](double xi) {
        const double t = tc + h * std::tan(xi) / unit;
        const Vec3 x = ray.origin + ray.dir * t;
        const Vec3 w = x - a;
        const double r = glm::length(w);
        const Vec3 travel = s.converging ? -w / r : w / r;
        const double fall = s.axis ? light.falloff(w / r, *s.axis) : 1.0;
        return s.intensity * scattered(x, travel) * eye(t) * (fall / h);
      },
      xi0, xi1, tolerance_);
  }
  return total;
}

std::size_t ShaftIndex::bytes() const {
  return prepared_.capacity() * sizeof(Prepared) + planes_.capacity() * sizeof(Plane) +
         items_.capacity() * sizeof(Item) + nodes_.capacity() * sizeof(Node) +
         order_.capacity() * sizeof(std::uint32_t);
}

}  // namespace frustra

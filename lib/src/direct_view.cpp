#include "direct_view.h"

#include "frustra/camera.h"
#include "splitter.h"
#include "surface_optics.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace frustra {
namespace {

// A beam from the eye with more candidate triangles than this is cut into
// quarters before it is split, as light beams are (the splitter's work grows
// faster than its candidates), down to kMinTileSide pixels across.
constexpr std::size_t kMaxTileCandidates = 24;
constexpr double kMinTileSide = 1.0 / 8.0;

using Point2 = glm::dvec2;
using Polygon2 = std::vector<Point2>;

// Sutherland-Hodgman against one axis-aligned line: the part of `in` with
// coordinate k at least (above) or at most (!above) `bound`. A construction in
// doubles: it measures areas, it decides nothing about the scene.
void clip_axis(const Polygon2& in, int k, double bound, bool above, Polygon2& out) {
  out.clear();
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = in[i];
    const Point2& b = in[(i + 1) % n];
    const bool a_in = above ? a[k] >= bound : a[k] <= bound;
    const bool b_in = above ? b[k] >= bound : b[k] <= bound;
    if (a_in) out.push_back(a);
    if (a_in != b_in) {
      Point2 p = a + (b - a) * ((bound - a[k]) / (b[k] - a[k]));
      p[k] = bound;
      out.push_back(p);
    }
  }
}

// Area (unsigned) and centroid of a convex polygon.
double area_and_centroid(const Polygon2& p, Point2& centroid) {
  double twice = 0.0;
  Point2 sum(0.0);
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Point2 u = p[i] - p[0], v = p[i + 1] - p[0];
    const double cross = u.x * v.y - u.y * v.x;
    twice += cross;
    sum += (u + v) * cross;
  }
  if (twice == 0.0) return 0.0;
  centroid = p[0] + sum / (3.0 * twice);
  return std::abs(0.5 * twice);
}

// Dunavant's degree-5 rule on a triangle (seven points, positive weights):
// the integrand, smooth across a pixel, is integrated to the sixth power of
// the pixel's angular size, far below rounding for any sensible image.
struct QuadraturePoint {
  double a, b, c, weight;
};
constexpr double kA1 = 0.059715871789770, kB1 = 0.470142064105115, kW1 = 0.132394152788506;
constexpr double kA2 = 0.797426985353087, kB2 = 0.101286507323456, kW2 = 0.125939180544827;
constexpr QuadraturePoint kRule[7] = {
    {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 0.225},
    {kA1, kB1, kB1, kW1}, {kB1, kA1, kB1, kW1}, {kB1, kB1, kA1, kW1},
    {kA2, kB2, kB2, kW2}, {kB2, kA2, kB2, kW2}, {kB2, kB2, kA2, kW2}};

// The integral of f over a convex polygon, on the fan of its first vertex.
template <class F>
Spectrum integrate(const Polygon2& p, F&& f) {
  Spectrum sum(0.0);
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Point2 u = p[i] - p[0], v = p[i + 1] - p[0];
    const double a = 0.5 * std::abs(u.x * v.y - u.y * v.x);
    if (a == 0.0) continue;
    Spectrum t(0.0);
    for (const QuadraturePoint& q : kRule) t += f(p[0] * q.a + p[i] * q.b + p[i + 1] * q.c) * q.weight;
    sum += t * a;
  }
  return sum;
}

// One tile's work: its pixels' accumulators and the scratch the splits reuse.
class TileView {
 public:
  TileView(const Scene& scene, const FootprintIndex& footprints, const Camera& camera, int width,
           int height, int x0, int y0, int x1, std::span<DirectPixel> out)
      : scene_(scene), footprints_(footprints), camera_(camera), image_(camera, width, height), x0_(x0),
        y0_(y0), stride_(x1 - x0), out_(out) {}

  // The image-plane rectangle [x0, x1) x [y0, y1) of the tile (all of it or a
  // part), in pixel coordinates.
  void view(double x0, double y0, double x1, double y1) {
    Beam beam;
    beam.apex = image_.eye();
    const double xs[4] = {x0, x1, x1, x0}, ys[4] = {y0, y0, y1, y1};
    ConvexPolygon section;
    // A corner is computed alike by every part that has it, so neighbouring
    // beams share their sides bit for bit (and where a side meets two smaller
    // parts' sides, they differ by rounding: no area to speak of). An
    // orthographic camera's beam is a prism from its plane: only what lies
    // beyond that plane is seen.
    for (int k = 0; k < 4; ++k) {
      const Ray r = image_.ray(xs[k], ys[k]);
      section.v.push_back(camera_.orthographic ? r.origin : r.origin + r.dir);
    }
    orient_positive(section, beam.apex);
    beam.corners = section.v;
    if (camera_.orthographic) {
      PointPlane plane{Apex(section.v[0]), section.v[1], section.v[2]};
      if (plane.side(Apex(camera_.position + camera_.forward)) != Sign::Positive) plane = plane.flipped();
      beam.near = plane;
    }
    std::vector<int> candidates;
    beam_candidates(scene_.triangles, scene_.bvh, beam, candidates);
    if (candidates.size() > kMaxTileCandidates && x1 - x0 > kMinTileSide) {
      // Pixel boundaries while the part is more than a pixel wide, halves below.
      auto middle = [](double lo, double hi) {
        return hi - lo > 1.0 ? std::floor(0.5 * (lo + hi)) : 0.5 * (lo + hi);
      };
      const double xm = middle(x0, x1), ym = y1 - y0 > kMinTileSide ? middle(y0, y1) : y1;
      view(x0, y0, xm, ym);
      view(xm, y0, x1, ym);
      if (ym < y1) {
        view(x0, ym, xm, y1);
        view(xm, ym, x1, y1);
      }
      return;
    }
    px0_ = int(std::floor(x0)), py0_ = int(std::floor(y0));
    px1_ = int(std::ceil(x1)), py1_ = int(std::ceil(y1));
    const SplitResult split = split_beam(scene_.triangles, candidates, beam);
    for (const Fragment& f : split.fragments) add(f, beam.apex);
  }

 private:
  // The polygon in pixel coordinates; false when a vertex is not in front of
  // the eye: inside a beam from it, only the eye itself, on a surface seen
  // edge-on, which covers no area.
  bool project(const ConvexPolygon& poly, Polygon2& out) const {
    out.clear();
    for (const Vec3& v : poly.v) {
      if (!(image_.depth(v) > 0.0)) return false;
      out.push_back(image_.point(v));
      if (!std::isfinite(out.back().x) || !std::isfinite(out.back().y)) return false;
    }
    return out.size() >= 3;
  }

  // visit(pixel, part) for each pixel of the current part of the tile that
  // `poly` covers, with `poly` cut to the pixel's square.
  template <class Visit>
  void over_pixels(const Polygon2& poly, Visit&& visit) {
    double lo_x = poly[0].x, hi_x = lo_x, lo_y = poly[0].y, hi_y = lo_y;
    for (const Point2& p : poly) {
      lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
      lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
    }
    const int i0 = std::max(px0_, int(std::floor(lo_x))), i1 = std::min(px1_ - 1, int(std::floor(hi_x)));
    const int j0 = std::max(py0_, int(std::floor(lo_y))), j1 = std::min(py1_ - 1, int(std::floor(hi_y)));
    for (int j = j0; j <= j1; ++j) {
      clip_axis(poly, 1, j, true, scratch_);
      clip_axis(scratch_, 1, j + 1, false, strip_);
      if (strip_.size() < 3) continue;
      for (int i = i0; i <= i1; ++i) {
        clip_axis(strip_, 0, i, true, scratch_);
        clip_axis(scratch_, 0, i + 1, false, cell_);
        if (cell_.size() >= 3) visit(out_[std::size_t(j - y0_) * stride_ + (i - x0_)], cell_);
      }
    }
  }

  // A smooth triangle's shading cosine to footprint `fp`'s light is clamped
  // at 0 where the light arrives from behind the shading normal: a kink that
  // the quadrature, exact to high order on smooth integrands, would meet only
  // to second order. So a piece is cut at the terminator, where the
  // (unnormalised) interpolated normal is square to the light's travel: on
  // each edge that crosses it, at the root of that function (linear in the
  // edge's parameter under parallel light, quadratic from a point), and the
  // unlit part is dropped. Where the terminator curves (a point light) the
  // cut is its chord: the integrand is nearly zero beside it.
  void cut_at_terminator(int tri, const Footprint& fp, ConvexPolygon& part) const {
    const double side = fp.front ? -1.0 : 1.0;
    auto normal = [&](const Vec3& x) { return scene_.interpolated_normal(tri, x); };
    auto travel = [&](const Vec3& x) { return fp.apex.at_infinity ? fp.apex.p : x - fp.apex.p; };
    auto lit = [&](const Vec3& x) { return side * glm::dot(normal(x), travel(x)); };
    const std::size_t n = part.v.size();
    std::vector<double> g(n);
    bool any_lit = false, any_unlit = false;
    for (std::size_t i = 0; i < n; ++i) {
      g[i] = lit(part.v[i]);
      any_lit |= g[i] > 0.0;
      any_unlit |= !(g[i] > 0.0);
    }
    if (!any_unlit) return;
    if (!any_lit) {
      part.v.clear();
      return;
    }
    // Along an edge a -> b the function is a + t (b - a) for the point and
    // N(a) + t (N(b) - N(a)) for the normal: g(t) = c0 + c1 t + c2 t^2.
    auto crossing = [&](const Vec3& a, const Vec3& b, double ga) {
      const Vec3 na = normal(a), dn = normal(b) - na, ta = travel(a);
      const Vec3 dt = fp.apex.at_infinity ? Vec3(0.0) : b - a;
      const double c0 = ga, c1 = side * (glm::dot(na, dt) + glm::dot(dn, ta)), c2 = side * glm::dot(dn, dt);
      double t;
      if (c2 == 0.0) {
        t = -c0 / c1;
      } else {
        // The root in [0, 1], where g changes sign: the one nearer a's side.
        const double disc = std::sqrt(std::max(0.0, c1 * c1 - 4.0 * c2 * c0));
        const double q = -0.5 * (c1 + std::copysign(disc, c1));
        const double r1 = q / c2, r2 = q != 0.0 ? c0 / q : r1;
        t = (r1 >= 0.0 && r1 <= 1.0) ? r1 : r2;
      }
      return a + (b - a) * std::clamp(std::isfinite(t) ? t : 0.5, 0.0, 1.0);
    };
    std::vector<Vec3> kept;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      const bool in_i = g[i] > 0.0, in_j = g[j] > 0.0;
      if (in_i) kept.push_back(part.v[i]);
      if (in_i != in_j) kept.push_back(crossing(part.v[i], part.v[j], g[i]));
    }
    if (kept.size() < 3) kept.clear();
    part.v = std::move(kept);
  }

  // The point of triangle `tri`'s plane seen at pixel coordinates c.
  Vec3 on_plane(const Triangle& tri, const Point2& c) const {
    const Ray r = image_.ray(c.x, c.y);
    const Vec3 n = tri.normal();
    return r.origin + r.dir * (glm::dot(n, tri.v[0] - r.origin) / glm::dot(n, r.dir));
  }

  void add(const Fragment& f, const Apex& eye) {
    const Triangle& tri = scene_.triangles[f.triangle];
    const Material& m = scene_.materials[tri.material];
    if (!project(f.polygon, fragment_)) return;
    if (!integrated_exactly(m, f.front)) {
      over_pixels(fragment_, [](DirectPixel& p, const Polygon2& part) {
        Point2 c;
        const double a = area_and_centroid(part, c);
        p.rest += a;
        p.covered += a;
        if (a > p.rest_largest) p.rest_largest = a, p.rest_point = c;
      });
      return;
    }
    if (scene_.environment)
      over_pixels(fragment_, [](DirectPixel& p, const Polygon2& part) {
        Point2 c;
        p.covered += area_and_centroid(part, c);
      });
    if (surface_response(m, f.front) == SurfaceResponse::Absorbs) return;  // black
    if (m.emission != Spectrum(0.0))
      over_pixels(fragment_, [&](DirectPixel& p, const Polygon2& part) {
        Point2 c;
        p.exact += m.emission * area_and_centroid(part, c);
      });
    const Spectrum reflectance = m.base_color / kPi;
    const Vec3 n = glm::normalize(tri.normal());
    footprints_.pieces_near(f.triangle, f.front, f.polygon.bounds(), pieces_);
    for (const FootprintIndex::PieceRef& ref : pieces_) {
      const Footprint& fp = footprints_.footprints()[ref.footprint];
      // The piece cut to the fragment's cone: the part of it the eye sees here.
      const PolygonView piece = fp.pieces[ref.piece];
      ConvexPolygon part{{piece.v.begin(), piece.v.end()}};
      const std::size_t k_count = f.polygon.v.size();
      for (std::size_t k = 0; k < k_count && !part.empty(); ++k)
        part = clip(part, {eye, f.polygon.v[k], f.polygon.v[(k + 1) % k_count]});
      if (tri.shading >= 0) cut_at_terminator(f.triangle, fp, part);
      if (part.empty() || !project(part, piece_)) continue;
      over_pixels(piece_, [&](DirectPixel& p, const Polygon2& part) {
        p.exact += reflectance * integrate(part, [&](const Point2& c) {
          const Vec3 x = on_plane(tri, c);
          if (tri.shading < 0) return footprint_irradiance(scene_, fp, x, n);
          const Vec3 shading = scene_.shading_normal(f.triangle, x);
          return footprint_irradiance(scene_, fp, x, n, &shading);
        });
      });
    }
  }

  const Scene& scene_;
  const FootprintIndex& footprints_;
  const Camera& camera_;
  const ImagePlane image_;
  const int x0_, y0_, stride_;
  std::span<DirectPixel> out_;
  int px0_ = 0, py0_ = 0, px1_ = 0, py1_ = 0;  // the part of the tile being split
  std::vector<FootprintIndex::PieceRef> pieces_;
  Polygon2 fragment_, piece_, scratch_, strip_, cell_;
};

}  // namespace

bool integrated_exactly(const Material& material, bool front) {
  switch (surface_response(material, front)) {
    case SurfaceResponse::Absorbs: return !material.masked;  // black, unless seen through
    case SurfaceResponse::Diffuse:
      return !material.base_color_texture && !material.emissive_texture && !material.masked &&
             !material.vertex_colored;
    default: return false;
  }
}

void integrate_direct_view(const Scene& scene, const FootprintIndex& footprints, const Camera& camera,
                           int width, int height, int x0, int y0, int x1, int y1,
                           std::span<DirectPixel> out) {
  std::fill(out.begin(), out.end(), DirectPixel{});
  if (x1 <= x0 || y1 <= y0) return;
  TileView(scene, footprints, camera, width, height, x0, y0, x1, out).view(x0, y0, x1, y1);
}

}  // namespace frustra

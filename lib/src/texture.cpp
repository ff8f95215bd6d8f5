#include "frustra/texture.h"

#include <cmath>

namespace frustra {
namespace {

// The texel index for integer coordinate i under a wrap mode.
int wrap(int i, int n, Wrap mode) {
  switch (mode) {
    case Wrap::ClampToEdge:
      return i < 0 ? 0 : (i >= n ? n - 1 : i);
    case Wrap::MirroredRepeat: {
      const int period = 2 * n;
      int k = i % period;
      if (k < 0) k += period;
      return k < n ? k : period - 1 - k;
    }
    case Wrap::Repeat:
    default: {
      const int k = i % n;
      return k < 0 ? k + n : k;
    }
  }
}

// Texel coordinates are clamped to this before conversion to int, so huge or
// non-finite uvs cannot overflow; periodic wraps are unaffected as far as
// doubles resolve texels at all.
constexpr double kMaxTexelCoordinate = 1e9;

int texel_floor(double x) {
  if (!(x > -kMaxTexelCoordinate)) return -int(kMaxTexelCoordinate);
  if (!(x < kMaxTexelCoordinate)) return int(kMaxTexelCoordinate);
  return int(std::floor(x));
}

}  // namespace

double srgb_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

namespace {

// The value of `values` (one per texel) at uv, by the texture's wrap modes
// and filter.
template <typename T>
T filtered(const Texture& t, const std::vector<T>& values, const Vec2& uv) {
  auto at = [&](int x, int y) {
    return values[std::size_t(wrap(y, t.height, t.wrap_t)) * t.width + wrap(x, t.width, t.wrap_s)];
  };
  const double x = uv.x * t.width, y = uv.y * t.height;
  if (t.nearest) return at(texel_floor(x), texel_floor(y));
  // Bilinear between the four nearest texel centres ((i + 0.5) / width).
  const double fx = x - 0.5, fy = y - 0.5;
  const int x0 = texel_floor(fx), y0 = texel_floor(fy);
  const double tx = std::isfinite(fx) ? fx - std::floor(fx) : 0.0, ty = std::isfinite(fy) ? fy - std::floor(fy) : 0.0;
  return (at(x0, y0) * (1 - tx) + at(x0 + 1, y0) * tx) * (1 - ty) +
         (at(x0, y0 + 1) * (1 - tx) + at(x0 + 1, y0 + 1) * tx) * ty;
}

}  // namespace

Spectrum Texture::sample(const Vec2& uv) const {
  if (width <= 0 || height <= 0) return Spectrum(1.0);
  return filtered(*this, texels, uv);
}

double Texture::sample_alpha(const Vec2& uv) const {
  if (width <= 0 || height <= 0 || alpha.empty()) return 1.0;
  return filtered(*this, alpha, uv);
}

}  // namespace frustra

// Image textures on diffuse receivers (glTF's baseColorTexture): texels are
// sRGB-encoded in the file and decoded to linear here, once; sampling follows
// the glTF sampler's wrap modes and magnification filter.
#pragma once

#include "frustra/export.h"

#include "frustra/spectrum.h"

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace frustra {

using Vec2 = glm::dvec2;

enum class Wrap { Repeat, ClampToEdge, MirroredRepeat };

struct FRUSTRA_API Texture {
  std::string name;
  int width = 0, height = 0;
  std::vector<Spectrum> texels;  // linear, row 0 at the top (v = 0)
  std::vector<double> alpha;     // the alpha channel, where a material masks by it (else empty)
  Wrap wrap_s = Wrap::Repeat, wrap_t = Wrap::Repeat;
  // glTF's magFilter: NEAREST picks the texel under uv, otherwise bilinear.
  // There are no mipmaps: the camera pass's samples per pixel do the
  // minification (a box filter over the pixel, like everything it renders).
  bool nearest = false;

  // The linear colour at uv (u to the right, v down, [0, 1] across the image).
  Spectrum sample(const Vec2& uv) const;
  // The alpha at uv, filtered alike (1 without an alpha channel).
  double sample_alpha(const Vec2& uv) const;
};

// A material's use of a texture: which one, and KHR_texture_transform's
// affine map from a triangle's texture coordinates to the texture's
// (the identity without the extension).
struct FRUSTRA_API TextureRef {
  int texture = -1;  // index into Scene::textures; -1: none
  glm::dmat3 transform{1.0};
  explicit operator bool() const { return texture >= 0; }
  Vec2 map(const Vec2& uv) const { return Vec2(transform * glm::dvec3(uv, 1.0)); }
};

// sRGB transfer function, decoding (8-bit code / 255 to linear).
FRUSTRA_API double srgb_to_linear(double encoded);

}  // namespace frustra

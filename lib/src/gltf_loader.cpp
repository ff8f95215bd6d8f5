// glTF 2.0 to Scene. tinygltf parses the JSON and the GLB container; it is
// lenient, so every index, range, count and component type is checked here
// before it is used (shared/TOOLCHAIN.md: it accepted 289 of 372 broken files).
#include "frustra/gltf_loader.h"

#include "frustra/errors.h"
#include "frustra/image_io.h"
#include "frustra/predicates.h"
#include "text.h"

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <array>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace frustra {
namespace {

// Extensions frustra understands. Listed in extensionsRequired, anything else
// is an error; merely used, it is ignored with a warning.
const std::set<std::string> kSupportedExtensions = {
    "KHR_lights_punctual",      "KHR_materials_transmission", "KHR_materials_ior",
    "KHR_materials_volume",     "KHR_materials_dispersion",   "KHR_materials_emissive_strength",
    "KHR_mesh_quantization",    "KHR_texture_transform",      "KHR_materials_volume_scatter",
};
// Material extensions read by this loader (the others are ignored with a warning).
const std::set<std::string> kMaterialExtensions = {
    "KHR_materials_transmission", "KHR_materials_ior", "KHR_materials_volume",
    "KHR_materials_dispersion", "KHR_materials_emissive_strength", "KHR_materials_volume_scatter",
};
// Roughness up to which a mirror or glass is smooth (shared/SCENES.md), and
// up to which it is nearly so: frustra renders only perfectly smooth specular
// surfaces, so those between are rendered smooth with a warning naming them
// (their highlights and caustics come out sharper than authored) and rougher
// ones as diffuse.
constexpr double kSmoothRoughness = 0.01;
constexpr double kNearlySmoothRoughness = 0.1;
// A beam cannot be metal on some texels and not on others: where a texture
// sets metalness or transmission, the material is metal (or glass) when the
// texture's mean makes it so for at least this share of its light.
constexpr double kTexturedMajority = 0.5;

// Vertex normals within this angle (radians) of their triangle's face normal
// are that normal (a flat-shaded export, rounded to float): the triangle is
// flat and takes exactly the flat path. 1e-5 is a hundred times float32's
// rounding of a unit normal.
constexpr double kFlatNormalAngle = 1e-5;

// What a triangle's vertex normals make of it.
enum class Shading { Flat, Smooth, Unusable };

// `n`: unit world-space normals at the triangle's vertices, in its order (zero
// where the file's normal was not usable). Unusable when one is zero or faces
// away from the triangle's front (the shading would be black there).
Shading classify_normals(const Triangle& tri, const std::array<Vec3, 3>& n) {
  const Vec3 face = glm::normalize(tri.normal());
  const double flat_cos = std::cos(kFlatNormalAngle);
  bool flat = true;
  for (const Vec3& v : n) {
    const double c = glm::dot(v, face);
    if (!(c > 0.0)) return Shading::Unusable;
    flat = flat && c >= flat_cos;
  }
  return flat ? Shading::Flat : Shading::Smooth;
}

// Images are decoded as the file is parsed (tinygltf hands over the bytes);
// one that cannot be decoded fails the load only if a material uses it.
struct DecodedImages {
  std::map<int, Rgba8Image> images;
  std::map<int, std::string> errors;
};

class Loader {
 public:
  Loader(const std::string& name, const LoadOptions& options, const DecodedImages& images)
      : name_(name), options_(options), images_(images) {}

  // The scene of `model`; `reader_warnings` are tinygltf's, a line each.
  Scene load(const tinygltf::Model& model, const std::string& reader_warnings);

 private:
  [[noreturn]] void fail(const std::string& element, const std::string& what) const {
    throw SceneError(name_ + ": " + element + ": " + what);
  }
  void warn(const std::string& w) {
    if (warned_.insert(w).second) scene_.warnings.push_back(name_ + ": " + w);
  }

  std::vector<double> read_accessor(int index, const std::string& element, int& components,
                                    std::size_t& count, bool integral_only = false) const;
  void check_version();
  // An extension's colour `key` of `value` (three numbers in [0, 1]; `fallback`
  // when absent), `field` naming it in errors about `element`.
  Spectrum unit_colour(const tinygltf::Value& value, const char* key, const std::string& element,
                       const std::string& field, const Spectrum& fallback) const;
  void check_extensions();
  // Fails unless `accessor`'s components are of a type glTF allows for
  // `attribute` (its core types, and KHR_mesh_quantization's when the file
  // requires that extension).
  void check_attribute_type(int accessor, const std::string& attribute, const std::string& element) const;
  void load_materials();
  // Scene::textures index of glTF texture `index`, its texels decoded from
  // sRGB (colours) or read as they are (data).
  int texture(int index, const std::string& element, bool srgb);
  // A material's textureInfo: the texture, KHR_texture_transform's map, and
  // the TEXCOORD set it reads (one per material: another is warned of).
  TextureRef texture_ref(int index, int texcoord, const tinygltf::ExtensionMap& extensions,
                         const std::string& element, bool srgb, int material);
  // The mean of each channel of the image of glTF texture `index`, linear for
  // data textures (srgb false), as the light pass reads a texture it cannot
  // follow per texel.
  Spectrum texture_mean(int index, const std::string& element, bool srgb);
  const Rgba8Image& image_of(int index, const std::string& element, std::string* label = nullptr) const;
  void load_lights();
  void visit(int node, const Mat4& parent, std::vector<int>& path);
  void load_mesh(int mesh, const Mat4& world, int node);
  void load_camera(int camera, const Mat4& world, int node);
  void instance_light(int light, const Mat4& world, int node);
  Vec3 finite_point(const Vec3& p, const std::string& element) const;
  double mask_coverage(const Triangle& t, const Material& m) const;
  // The copy of material `material` for triangles with vertex colours.
  int vertex_colored(int material);

  const tinygltf::Model* m_ = nullptr;
  std::string name_;
  LoadOptions options_;
  const DecodedImages& images_;
  Scene scene_;
  std::set<std::string> warned_;
  std::vector<Light> light_defs_;
  int default_material_ = -1;
  bool quantized_ = false;  // KHR_mesh_quantization is required: integer attributes allowed
  std::size_t masked_out_ = 0;  // triangles wholly masked out, left out
  std::map<int, int> vertex_colored_;  // material -> its copy for vertex-coloured triangles
  std::map<std::pair<int, bool>, int> textures_;  // (glTF texture, sRGB) -> Scene::textures
  std::map<int, int> texcoord_;  // textured material -> the TEXCOORD set its textures use
};

bool decode_gltf_image(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                       const unsigned char* bytes, int size, void* user) {
  auto* decoded = static_cast<DecodedImages*>(user);
  std::string error;
  Rgba8Image out;
  if (size > 0 && decode_image(bytes, std::size_t(size), out, error)) {
    decoded->images[index] = std::move(out);
  } else {
    decoded->errors[index] = error.empty() ? "no image data" : error;
  }
  image->width = image->height = 0;  // the pixels live in DecodedImages
  return true;
}

Wrap wrap_mode(int gl, const std::string& field, const std::function<void(const std::string&)>& fail) {
  switch (gl) {
    case TINYGLTF_TEXTURE_WRAP_REPEAT: return Wrap::Repeat;
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return Wrap::ClampToEdge;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return Wrap::MirroredRepeat;
    default: fail(field + " " + std::to_string(gl) + " is not a glTF wrap mode");
  }
  return Wrap::Repeat;
}

std::string at(const char* array, std::size_t i) {
  return std::string(array) + "[" + std::to_string(i) + "]";
}

int component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

int type_components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

// One component as a double, with glTF's normalisation for integer types.
double decode(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const std::int8_t v = std::int8_t(*p);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0 : *p;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? v / 4294967295.0 : v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

// The bytes of a bufferView, checked against its buffer.
const unsigned char* view_bytes(const tinygltf::Model& m, int view, std::size_t& length,
                                std::size_t& stride, const std::string& element,
                                const std::function<void(const std::string&, const std::string&)>& fail) {
  if (view < 0 || std::size_t(view) >= m.bufferViews.size())
    fail(element, "bufferView " + std::to_string(view) + " does not exist (" +
                      std::to_string(m.bufferViews.size()) + " bufferViews)");
  const tinygltf::BufferView& bv = m.bufferViews[view];
  const std::string bv_name = at("bufferViews", view);
  if (bv.buffer < 0 || std::size_t(bv.buffer) >= m.buffers.size())
    fail(bv_name, "buffer " + std::to_string(bv.buffer) + " does not exist (" +
                      std::to_string(m.buffers.size()) + " buffers)");
  const std::size_t size = m.buffers[bv.buffer].data.size();
  if (bv.byteOffset > size || bv.byteLength > size - bv.byteOffset)
    fail(bv_name, "bytes [" + std::to_string(bv.byteOffset) + ", " +
                      std::to_string(bv.byteOffset + bv.byteLength) + ") lie outside buffer " +
                      std::to_string(bv.buffer) + " (" + std::to_string(size) + " bytes)");
  length = bv.byteLength;
  stride = bv.byteStride;
  return m.buffers[bv.buffer].data.data() + bv.byteOffset;
}

std::vector<double> Loader::read_accessor(int index, const std::string& element, int& components,
                                          std::size_t& count, bool integral_only) const {
  const tinygltf::Model& m = *m_;
  if (index < 0 || std::size_t(index) >= m.accessors.size())
    fail(element, "accessor " + std::to_string(index) + " does not exist (" +
                      std::to_string(m.accessors.size()) + " accessors)");
  const tinygltf::Accessor& acc = m.accessors[index];
  const std::string name = at("accessors", index);
  components = type_components(acc.type);
  const int csize = component_size(acc.componentType);
  if (components == 0) fail(name, "unknown type " + std::to_string(acc.type));
  if (csize == 0) fail(name, "unknown componentType " + std::to_string(acc.componentType));
  if (integral_only && acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
    fail(name, "indices must be unsigned integers, not floats");
  count = acc.count;
  const std::size_t elem = std::size_t(csize) * components;
  auto failer = [this](const std::string& e, const std::string& w) { fail(e, w); };
  std::vector<double> out;
  if (acc.bufferView >= 0) {
    std::size_t length, stride;
    const unsigned char* bytes = view_bytes(m, acc.bufferView, length, stride, name, failer);
    if (stride == 0) stride = elem;
    if (stride < elem) fail(name, "byteStride " + std::to_string(stride) +
                                      " is smaller than one element (" + std::to_string(elem) + " bytes)");
    if (count > 0) {
      // Overflow-safe: offset + stride * (count - 1) + elem <= length.
      if (acc.byteOffset > length || elem > length - acc.byteOffset ||
          (count - 1) > (length - acc.byteOffset - elem) / stride)
        fail(name, std::to_string(count) + " elements from byte " + std::to_string(acc.byteOffset) +
                       " do not fit in bufferView " + std::to_string(acc.bufferView) + " (" +
                       std::to_string(length) + " bytes)");
    }
    out.resize(count * components);
    for (std::size_t i = 0; i < count; ++i)
      for (int c = 0; c < components; ++c)
        out[i * components + c] =
            decode(bytes + acc.byteOffset + i * stride + std::size_t(c) * csize, acc.componentType,
                   acc.normalized);
  } else {
    // No bufferView: zeros, unless sparse values replace some (glTF 3.6.2.3).
    if (!acc.sparse.isSparse) fail(name, "has neither a bufferView nor sparse values");
    if (count > (std::size_t(1) << 28)) fail(name, "count " + std::to_string(count) + " is absurdly large");
    out.assign(count * components, 0.0);
  }
  if (acc.sparse.isSparse) {
    const std::string sname = name + ".sparse";
    if (acc.sparse.count < 0 || std::size_t(acc.sparse.count) > count)
      fail(sname, "count " + std::to_string(acc.sparse.count) + " exceeds the accessor's " +
                      std::to_string(count));
    const std::size_t n = std::size_t(acc.sparse.count);
    const int isize = component_size(acc.sparse.indices.componentType);
    if (isize == 0 || acc.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
        acc.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
        acc.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT)
      fail(sname, "indices have an invalid componentType");
    std::size_t ilen, vlen, unused;
    const unsigned char* ib = view_bytes(m, acc.sparse.indices.bufferView, ilen, unused, sname + ".indices", failer);
    const unsigned char* vb = view_bytes(m, acc.sparse.values.bufferView, vlen, unused, sname + ".values", failer);
    const std::size_t ioff = std::size_t(std::max(0, acc.sparse.indices.byteOffset));
    const std::size_t voff = std::size_t(std::max(0, acc.sparse.values.byteOffset));
    if (ioff > ilen || n > (ilen - ioff) / isize) fail(sname, "indices overrun their bufferView");
    if (voff > vlen || n > (vlen - voff) / elem) fail(sname, "values overrun their bufferView");
    for (std::size_t i = 0; i < n; ++i) {
      const double target = decode(ib + ioff + i * isize, acc.sparse.indices.componentType, false);
      if (target >= double(count))
        fail(sname, "index " + std::to_string(std::size_t(target)) + " out of range (" +
                        std::to_string(count) + " elements)");
      for (int c = 0; c < components; ++c)
        out[std::size_t(target) * components + c] =
            decode(vb + voff + i * elem + std::size_t(c) * csize, acc.componentType, acc.normalized);
    }
  }
  return out;
}

void Loader::check_attribute_type(int accessor, const std::string& attribute, const std::string& element) const {
  if (accessor < 0 || std::size_t(accessor) >= m_->accessors.size()) return;  // read_accessor names it
  const tinygltf::Accessor& a = m_->accessors[accessor];
  const int type = a.componentType;
  if (type == TINYGLTF_COMPONENT_TYPE_FLOAT) return;
  const bool texcoord = attribute.rfind("TEXCOORD_", 0) == 0;
  // Core glTF: texture coordinates and colours may be normalized unsigned
  // bytes or shorts.
  if ((texcoord || attribute.rfind("COLOR_", 0) == 0) && a.normalized &&
      (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT))
    return;
  const bool integer = type == TINYGLTF_COMPONENT_TYPE_BYTE || type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                       type == TINYGLTF_COMPONENT_TYPE_SHORT || type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  // KHR_mesh_quantization: positions and texture coordinates of any 8- or
  // 16-bit type; normals of normalized signed ones.
  if (quantized_ && integer &&
      (attribute != "NORMAL" ||
       (a.normalized && (type == TINYGLTF_COMPONENT_TYPE_BYTE || type == TINYGLTF_COMPONENT_TYPE_SHORT))))
    return;
  fail(element + "." + attribute,
       "componentType " + std::to_string(type) + (a.normalized ? " (normalized)" : "") + " is not allowed for " +
           attribute +
           (quantized_ ? " even with KHR_mesh_quantization"
                       : " (integer attributes need KHR_mesh_quantization in extensionsRequired)"));
}

double number(const tinygltf::Value& v, const char* key, double fallback) {
  if (!v.IsObject() || !v.Has(key)) return fallback;
  const tinygltf::Value& x = v.Get(key);
  return x.IsNumber() ? x.GetNumberAsDouble() : fallback;
}

Spectrum Loader::unit_colour(const tinygltf::Value& value, const char* key, const std::string& element,
                             const std::string& field, const Spectrum& fallback) const {
  if (!value.Has(key)) return fallback;
  const tinygltf::Value& c = value.Get(key);
  if (!c.IsArray() || c.ArrayLen() != 3) fail(element, field + " must be an array of 3 numbers");
  Spectrum out;
  for (int k = 0; k < 3; ++k) {
    const tinygltf::Value& x = c.Get(k);
    out[k] = x.IsNumber() ? x.GetNumberAsDouble() : -1.0;
    if (!(out[k] >= 0.0 && out[k] <= 1.0)) fail(element, field + " must be numbers in [0, 1]");
  }
  return out;
}

// glTF 2.x only: a file of another major version (or needing a later minor
// one) would be misread, not rejected, by a 2.0 reader.
void Loader::check_version() {
  auto parse = [this](const std::string& text, const char* field) {
    int major = -1, minor = -1;
    char dot = 0, rest = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &major, &dot, &minor, &rest) != 3 || dot != '.' || major < 0 ||
        minor < 0)
      fail(std::string("asset.") + field, "'" + text + "' is not a glTF version (\"2.0\")");
    return std::pair(major, minor);
  };
  const int major = parse(m_->asset.version, "version").first;
  if (major != 2)
    fail("asset.version", "glTF " + m_->asset.version + " is not supported: frustra reads glTF 2.x" +
                              (major == 1 ? " (convert the file, e.g. with the Khronos glTF 1.0 to 2.0 converter)" : ""));
  if (!m_->asset.minVersion.empty()) {
    const auto [min_major, min_minor] = parse(m_->asset.minVersion, "minVersion");
    if (min_major != 2 || min_minor > 0)
      fail("asset.minVersion", "the file needs glTF " + m_->asset.minVersion + "; frustra reads glTF 2.0");
  }
}

// A JSON number read as an index: -1 unless it is a non-negative integer in
// int's range (any double may come from a file; only those are cast).
int small_index(double x) {
  return x >= 0.0 && x <= double(std::numeric_limits<int>::max()) && x == std::floor(x) ? int(x) : -1;
}

void Loader::check_extensions() {
  for (const std::string& e : m_->extensionsRequired)
    if (!kSupportedExtensions.count(e))
      fail("extensionsRequired", "extension '" + e + "' is required by the file but not supported by frustra");
  for (const std::string& e : m_->extensionsUsed)
    if (!kSupportedExtensions.count(e)) warn("extension '" + e + "' is not supported and is ignored");
}

const Rgba8Image& Loader::image_of(int index, const std::string& element, std::string* label) const {
  if (index < 0 || std::size_t(index) >= m_->textures.size())
    fail(element, "texture " + std::to_string(index) + " does not exist (" + std::to_string(m_->textures.size()) +
                      " textures)");
  const tinygltf::Texture& src = m_->textures[index];
  if (src.source < 0 || std::size_t(src.source) >= m_->images.size())
    fail(at("textures", index), "has no image (source " + std::to_string(src.source) + ", " +
                                    std::to_string(m_->images.size()) + " images)");
  const std::string& uri = m_->images[src.source].uri;
  const std::string name =
      at("images", src.source) + (uri.empty() || uri.rfind("data:", 0) == 0 ? "" : " ('" + uri + "')");
  if (label) *label = name;
  if (auto err = images_.errors.find(src.source); err != images_.errors.end())
    fail(name, "cannot decode the image: " + err->second);
  auto decoded = images_.images.find(src.source);
  if (decoded == images_.images.end())
    fail(name, uri.empty() || uri.rfind("data:", 0) == 0 ? "image data missing"
                                                          : "its file was not found or could not be read");
  return decoded->second;
}

int Loader::texture(int index, const std::string& element, bool srgb) {
  if (auto it = textures_.find({index, srgb}); it != textures_.end()) return it->second;
  const Rgba8Image& image = image_of(index, element);
  const tinygltf::Texture& src = m_->textures[index];
  const std::string tex = at("textures", index);
  Texture t;
  t.name = src.name.empty() ? tex : src.name;
  t.width = image.width;
  t.height = image.height;
  // 8-bit codes decode through a table: 256 values, exact and fast.
  std::array<double, 256> linear;
  for (int c = 0; c < 256; ++c) linear[c] = srgb ? srgb_to_linear(c / 255.0) : c / 255.0;
  const std::vector<unsigned char>& px = image.rgba;
  t.texels.resize(std::size_t(t.width) * t.height);
  bool translucent = false;
  for (std::size_t i = 0; i < t.texels.size(); ++i) {
    t.texels[i] = {linear[px[4 * i]], linear[px[4 * i + 1]], linear[px[4 * i + 2]]};
    translucent |= px[4 * i + 3] != 255;
  }
  // Alpha is linear in glTF; kept only where it says something.
  if (translucent) {
    t.alpha.resize(t.texels.size());
    for (std::size_t i = 0; i < t.alpha.size(); ++i) t.alpha[i] = px[4 * i + 3] / 255.0;
  }
  if (src.sampler >= 0) {
    if (std::size_t(src.sampler) >= m_->samplers.size())
      fail(tex, "sampler " + std::to_string(src.sampler) + " does not exist");
    const tinygltf::Sampler& s = m_->samplers[src.sampler];
    const std::string sam = at("samplers", src.sampler);
    auto bad = [&](const std::string& what) { fail(sam, what); };
    t.wrap_s = wrap_mode(s.wrapS, "wrapS", bad);
    t.wrap_t = wrap_mode(s.wrapT, "wrapT", bad);
    t.nearest = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
  }
  const int id = int(scene_.textures.size());
  scene_.textures.push_back(std::move(t));
  textures_[{index, srgb}] = id;
  return id;
}

Spectrum Loader::texture_mean(int index, const std::string& element, bool srgb) {
  const Rgba8Image& image = image_of(index, element);
  const std::size_t n = std::size_t(image.width) * image.height;
  Spectrum total(0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      const double code = image.rgba[4 * i + c] / 255.0;
      total[c] += srgb ? srgb_to_linear(code) : code;
    }
  return n > 0 ? total / double(n) : Spectrum(1.0);
}

TextureRef Loader::texture_ref(int index, int texcoord, const tinygltf::ExtensionMap& extensions,
                               const std::string& element, bool srgb, int material) {
  TextureRef ref;
  if (auto it = extensions.find("KHR_texture_transform"); it != extensions.end()) {
    // uv' = T R S uv (the extension's order), with R turning by -rotation.
    const tinygltf::Value& v = it->second;
    auto pair = [&](const char* key, double fallback) -> glm::dvec2 {
      if (!v.Has(key)) return glm::dvec2(fallback);
      const tinygltf::Value& a = v.Get(key);
      if (!a.IsArray() || a.ArrayLen() != 2 || !a.Get(0).IsNumber() || !a.Get(1).IsNumber())
        fail(element + ".KHR_texture_transform", std::string(key) + " must be an array of 2 numbers");
      return {a.Get(0).GetNumberAsDouble(), a.Get(1).GetNumberAsDouble()};
    };
    const glm::dvec2 offset = pair("offset", 0.0), scale = pair("scale", 1.0);
    const double rotation = number(v, "rotation", 0.0);
    if (!std::isfinite(offset.x + offset.y + scale.x + scale.y + rotation))
      fail(element + ".KHR_texture_transform", "offset, rotation and scale must be finite");
    const double c = std::cos(rotation), s = std::sin(rotation);
    ref.transform = glm::dmat3(c * scale.x, -s * scale.x, 0.0, s * scale.y, c * scale.y, 0.0, offset.x, offset.y, 1.0);
    if (v.Has("texCoord")) texcoord = small_index(number(v, "texCoord", -1.0));
  }
  if (texcoord < 0 || texcoord > 15) fail(element, "texCoord " + std::to_string(texcoord) + " is not a TEXCOORD set");
  const auto [set, inserted] = texcoord_.emplace(material, texcoord);
  if (!inserted && set->second != texcoord)
    warn(element + ": reads TEXCOORD_" + std::to_string(texcoord) + " where the material's other textures read "
         "TEXCOORD_" + std::to_string(set->second) + "; frustra reads one set per material, TEXCOORD_" +
         std::to_string(set->second));
  ref.texture = texture(index, element, srgb);
  return ref;
}

void Loader::load_materials() {
  for (std::size_t i = 0; i < m_->materials.size(); ++i) {
    const tinygltf::Material& src = m_->materials[i];
    const std::string element = at("materials", i);
    Material mat;
    mat.name = src.name.empty() ? element : src.name;
    const auto& pbr = src.pbrMetallicRoughness;
    const std::vector<double>& bc = pbr.baseColorFactor;
    if (bc.size() >= 3) mat.base_color = {bc[0], bc[1], bc[2]};
    for (int c = 0; c < 3; ++c)
      if (!(mat.base_color[c] >= 0.0 && mat.base_color[c] <= 1.0))
        fail(element, "baseColorFactor must be numbers in [0, 1]");
    mat.double_sided = src.doubleSided;
    double emissive_strength = 1.0;
    double transmission = 0.0;
    int transmission_texture = -1;
    bool volume = false, scatter = false;
    for (const auto& [ext, value] : src.extensions) {
      if (!kMaterialExtensions.count(ext)) {
        warn(element + " ('" + mat.name + "'): extension '" + ext + "' is ignored");
        continue;
      }
      if (ext == "KHR_materials_transmission") {
        transmission = number(value, "transmissionFactor", 0.0);
        if (value.Has("transmissionTexture")) {
          const tinygltf::Value& t = value.Get("transmissionTexture");
          transmission_texture = t.IsObject() ? small_index(number(t, "index", -1.0)) : -1;
          if (transmission_texture < 0)
            fail(element, "KHR_materials_transmission.transmissionTexture has no texture index");
        }
      }
      if (ext == "KHR_materials_ior") mat.ior = number(value, "ior", 1.5);
      if (ext == "KHR_materials_volume") {
        volume = number(value, "thicknessFactor", 0.0) > 0.0;
        mat.attenuation_distance =
            number(value, "attenuationDistance", std::numeric_limits<double>::infinity());
        mat.attenuation_color = unit_colour(value, "attenuationColor", element, "KHR_materials_volume.attenuationColor",
                                            mat.attenuation_color);
        if (!(mat.attenuation_distance > 0.0))
          fail(element, "KHR_materials_volume.attenuationDistance must be a positive number");
      }
      if (ext == "KHR_materials_volume_scatter") {
        // A draft (KhronosGroup/glTF#2453): its multiple-scattering albedo is
        // read as the single-scattering one, and light scatters once.
        scatter = true;
        mat.scatter_albedo = unit_colour(value, "multiscatterColor", element,
                                         "KHR_materials_volume_scatter.multiscatterColor", mat.scatter_albedo);
        mat.scatter_anisotropy = number(value, "scatterAnisotropy", 0.0);
        if (!(std::abs(mat.scatter_anisotropy) < 1.0))
          fail(element, "KHR_materials_volume_scatter.scatterAnisotropy must be a number in (-1, 1)");
      }
      if (ext == "KHR_materials_dispersion") mat.dispersion = number(value, "dispersion", 0.0);
      if (ext == "KHR_materials_emissive_strength")
        emissive_strength = number(value, "emissiveStrength", 1.0);
    }
    if (!std::isfinite(mat.ior) || mat.ior < 1.0) fail(element, "ior must be a finite number >= 1");
    if (!std::isfinite(mat.dispersion) || mat.dispersion < 0.0)
      fail(element, "KHR_materials_dispersion.dispersion must be a finite number >= 0");
    const int index = int(scene_.materials.size());
    const std::string named = element + " ('" + mat.name + "')";
    const std::vector<double>& em = src.emissiveFactor;
    if (em.size() >= 3) mat.emission = Spectrum(em[0], em[1], em[2]) * emissive_strength;
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(mat.emission[c]) || mat.emission[c] < 0.0)
        fail(element, "emissiveFactor times emissiveStrength must be finite and non-negative");
    if (src.emissiveTexture.index >= 0 && mat.emission != Spectrum(0.0))
      mat.emissive_texture = texture_ref(src.emissiveTexture.index, src.emissiveTexture.texCoord,
                                         src.emissiveTexture.extensions, element + ".emissiveTexture", true, index);

    // Metalness, roughness and transmission: the factors, times the means of
    // their textures where they have them (kTexturedMajority).
    double metallic = pbr.metallicFactor, roughness = pbr.roughnessFactor;
    if (pbr.metallicRoughnessTexture.index >= 0) {
      const Spectrum mean = texture_mean(pbr.metallicRoughnessTexture.index,
                                         element + ".metallicRoughnessTexture", false);
      roughness *= mean[1];
      metallic *= mean[2];
      if (metallic >= kTexturedMajority) metallic = 1.0;
      warn(named + ": metallicRoughnessTexture is read by its mean (metalness " + short_number(mean[2]) +
           ", roughness " + short_number(mean[1]) + "): the material is " +
           (metallic >= 1.0 ? "metal" : "not metal") + " everywhere, a beam cannot change material per texel");
    }
    if (transmission_texture >= 0) {
      const double mean = texture_mean(transmission_texture, element + ".transmissionTexture", false)[0];
      transmission *= mean;
      if (transmission >= kTexturedMajority) transmission = 1.0;
      warn(named + ": transmissionTexture is read by its mean (" + short_number(mean) + "): the material is " +
           (transmission >= 1.0 ? "glass" : "not glass") + " everywhere");
    }
    const bool smooth = roughness <= kNearlySmoothRoughness;
    if (transmission >= 1.0 && smooth) {
      mat.kind = MaterialKind::Glass;
      mat.thin_walled = !volume && !options_.solid_glass;
      if (mat.thin_walled)
        warn(named + ": glass without KHR_materials_volume is a thin sheet "
             "(light passes undeviated); give the material a thickness (KHR_materials_volume "
             "thicknessFactor > 0) or run with --glass solid to make it a refracting solid");
    } else if (metallic >= 1.0 && transmission == 0.0 && smooth) {
      mat.kind = MaterialKind::Mirror;
    } else if ((metallic >= 1.0 && roughness < 1.0) || transmission > 0.0) {
      // glTF's default material is a fully rough metal: plain diffuse, no warning.
      // A metal made smoother than that, or any transmission, was meant to be
      // specular and cannot be rendered so.
      warn(named + ": rough or partial metal/glass (roughness " + short_number(roughness) + ", metalness " +
           short_number(metallic) + ", transmission " + short_number(transmission) +
           ") is rendered as diffuse");
    }
    if (scatter) {
      if (mat.kind != MaterialKind::Glass || mat.thin_walled || !mat.attenuates()) {
        warn(named + ": KHR_materials_volume_scatter is ignored: it scatters inside a glass solid with an "
             "attenuation (KHR_materials_transmission, KHR_materials_volume with thicknessFactor > 0 and "
             "an attenuationDistance)");
        mat.scatter_albedo = Spectrum(0.0);
      } else {
        warn(named + ": KHR_materials_volume_scatter is a draft: multiscatterColor is read as the "
             "single-scattering albedo, and light is scattered once (single scattering)");
      }
    }
    if (mat.kind != MaterialKind::Diffuse && roughness > kSmoothRoughness)
      warn(named + ": roughness " + short_number(roughness) + " is rendered perfectly smooth (frustra's " +
           (mat.kind == MaterialKind::Glass ? "glass" : "mirrors") + " are smooth; up to " +
           short_number(kNearlySmoothRoughness) + " counts as smooth)");
    if (pbr.baseColorTexture.index >= 0) {
      if (mat.kind == MaterialKind::Diffuse) {
        mat.base_color_texture = texture_ref(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                             pbr.baseColorTexture.extensions, element + ".baseColorTexture", true,
                                             index);
      } else {
        // A mirror's reflectance or a glass's tint is one colour per beam.
        const Spectrum mean = texture_mean(pbr.baseColorTexture.index, element + ".baseColorTexture", true);
        mat.base_color *= mean;
        warn(named + ": baseColorTexture on a mirror or glass is read by its mean colour");
      }
    }
    if (src.normalTexture.index >= 0)
      warn(named + ": normalTexture is ignored (frustra follows the vertex normals, not a normal map)");
    if (src.occlusionTexture.index >= 0)
      warn(named + ": occlusionTexture is ignored (frustra's shadows are exact; baked occlusion would darken them twice)");
    if (src.alphaMode == "MASK" || src.alphaMode == "BLEND") {
      mat.alpha = bc.size() >= 4 ? bc[3] : 1.0;
      if (!(mat.alpha >= 0.0 && mat.alpha <= 1.0)) fail(element, "baseColorFactor's alpha must be in [0, 1]");
      mat.alpha_cutoff = src.alphaMode == "MASK" ? src.alphaCutoff : 0.5;
      if (!(mat.alpha_cutoff >= 0.0) || !std::isfinite(mat.alpha_cutoff))
        fail(element, "alphaCutoff must be a finite number >= 0");
      if (src.alphaMode == "BLEND")
        warn(named + ": alphaMode BLEND is rendered as MASK at alpha 0.5 (a surface is there or not: frustra "
             "does not blend)");
      if (pbr.baseColorTexture.index >= 0) {
        mat.masked = true;
        mat.alpha_texture = texture_ref(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                        pbr.baseColorTexture.extensions, element + ".baseColorTexture", true, index);
      } else {
        // One alpha for the whole surface: there everywhere, or nowhere.
        mat.masked = mat.alpha < mat.alpha_cutoff;
      }
    } else if (src.alphaMode != "OPAQUE" && !src.alphaMode.empty()) {
      fail(element, "alphaMode '" + src.alphaMode + "' is not OPAQUE, MASK or BLEND");
    }

    scene_.materials.push_back(mat);
  }
}

void Loader::load_lights() {
  const double scale = options_.light_units == LightUnits::Photometric ? 1.0 / kLumensPerWatt : 1.0;
  for (std::size_t i = 0; i < m_->lights.size(); ++i) {
    const tinygltf::Light& src = m_->lights[i];
    const std::string element = "KHR_lights_punctual.lights[" + std::to_string(i) + "]";
    Light l;
    l.name = src.name.empty() ? element : src.name;
    if (src.type == "point") l.kind = LightKind::Point;
    else if (src.type == "spot") l.kind = LightKind::Spot;
    else if (src.type == "directional") l.kind = LightKind::Directional;
    else fail(element, "unknown light type '" + src.type + "'");
    if (!std::isfinite(src.intensity) || src.intensity < 0.0)
      fail(element, "intensity must be a finite, non-negative number (it is " + std::to_string(src.intensity) + ")");
    Spectrum color(1.0);
    if (src.color.size() >= 3) color = {src.color[0], src.color[1], src.color[2]};
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(color[c]) || color[c] < 0.0) fail(element, "color must be finite and non-negative");
    l.intensity = color * (src.intensity * scale);
    if (src.range > 0.0) warn(element + ": range is ignored (light falls off as 1/r^2)");
    if (l.kind == LightKind::Spot) {
      l.inner_cone = src.spot.innerConeAngle;
      l.outer_cone = src.spot.outerConeAngle;
      if (!(l.inner_cone >= 0.0 && l.inner_cone < l.outer_cone && l.outer_cone <= kPi / 2.0))
        fail(element, "spot cone angles must satisfy 0 <= innerConeAngle < outerConeAngle <= pi/2");
    }
    light_defs_.push_back(l);
  }
}

Mat4 local_transform(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) return glm::make_mat4(n.matrix.data());
  Mat4 t(1.0);
  if (n.translation.size() == 3) t = glm::translate(t, Vec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    t = t * glm::mat4_cast(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
  if (n.scale.size() == 3) t = glm::scale(t, Vec3(n.scale[0], n.scale[1], n.scale[2]));
  return t;
}

int Loader::vertex_colored(int material) {
  if (auto it = vertex_colored_.find(material); it != vertex_colored_.end()) return it->second;
  Material copy = scene_.materials[std::size_t(material)];
  copy.vertex_colored = true;
  const int id = int(scene_.materials.size());
  scene_.materials.push_back(copy);
  if (auto set = texcoord_.find(material); set != texcoord_.end()) texcoord_[id] = set->second;
  vertex_colored_[material] = id;
  return id;
}

// The share of triangle t that its material's alpha mask keeps: its mask at
// the centroids of the n^2 equal triangles of its regular subdivision, n
// about two per texel across (kMinMaskLattice to kMaxMaskLattice). An estimate, as the
// light pass needs one number per triangle; the camera reads the mask itself.
constexpr int kMinMaskLattice = 16, kMaxMaskLattice = 256;

double Loader::mask_coverage(const Triangle& t, const Material& m) const {
  if (!m.alpha_texture) return m.alpha >= m.alpha_cutoff ? 1.0 : 0.0;
  const Texture& tex = scene_.textures[std::size_t(m.alpha_texture.texture)];
  const glm::dvec2 a = m.alpha_texture.map(t.uv[0]), ab = m.alpha_texture.map(t.uv[1]) - a,
                   ac = m.alpha_texture.map(t.uv[2]) - a;
  const double texels = 0.5 * std::abs(ab.x * ac.y - ab.y * ac.x) * tex.width * tex.height;
  const int n = std::clamp(int(std::ceil(2.0 * std::sqrt(2.0 * texels))), kMinMaskLattice, kMaxMaskLattice);
  std::size_t kept = 0, total = 0;
  auto at = [&](double u, double v) {
    ++total;
    kept += m.alpha * tex.sample_alpha(a + ab * (u / n) + ac * (v / n)) >= m.alpha_cutoff;
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; i + j < n; ++j) {
      at(i + 1.0 / 3.0, j + 1.0 / 3.0);
      if (i + j < n - 1) at(i + 2.0 / 3.0, j + 2.0 / 3.0);
    }
  return double(kept) / double(total);
}

Vec3 Loader::finite_point(const Vec3& p, const std::string& element) const {
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(p[c])) fail(element, "a vertex coordinate is NaN or infinite");
    if (std::abs(p[c]) > kMaxCoordinate) {
      std::ostringstream os;
      os << "a vertex coordinate (" << p[c] << ") exceeds " << kMaxCoordinate << " in magnitude";
      fail(element, os.str());
    }
  }
  return p;
}

void Loader::visit(int node, const Mat4& parent, std::vector<int>& path) {
  if (node < 0 || std::size_t(node) >= m_->nodes.size())
    fail(path.empty() ? "scene" : at("nodes", path.back()), "node " + std::to_string(node) + " does not exist");
  for (int p : path)
    if (p == node) fail(at("nodes", node), "the node hierarchy has a cycle");
  const tinygltf::Node& n = m_->nodes[node];
  for (double x : n.matrix) if (!std::isfinite(x)) fail(at("nodes", node), "matrix is not finite");
  for (double x : n.translation) if (!std::isfinite(x)) fail(at("nodes", node), "translation is not finite");
  for (double x : n.rotation) if (!std::isfinite(x)) fail(at("nodes", node), "rotation is not finite");
  for (double x : n.scale) if (!std::isfinite(x)) fail(at("nodes", node), "scale is not finite");
  const Mat4 world = parent * local_transform(n);
  if (n.mesh >= 0 && n.skin >= 0)
    warn(at("nodes", node) + ": skinning is ignored: its mesh is rendered in its bind pose");
  if (n.mesh >= 0) load_mesh(n.mesh, world, node);
  if (n.camera >= 0) load_camera(n.camera, world, node);
  auto it = n.extensions.find("KHR_lights_punctual");
  if (it != n.extensions.end() && it->second.Has("light")) {
    const tinygltf::Value& v = it->second.Get("light");
    if (!v.IsNumber()) fail(at("nodes", node), "KHR_lights_punctual.light is not an index");
    // Any JSON number may come here: only an integer in int's range is cast.
    const double index = v.GetNumberAsDouble();
    if (!(index >= -1.0 && index <= double(std::numeric_limits<int>::max())) || index != std::floor(index))
      fail(at("nodes", node), "KHR_lights_punctual.light " + std::to_string(index) + " is not a light index");
    instance_light(int(index), world, node);
  }
  path.push_back(node);
  for (int child : n.children) visit(child, world, path);
  path.pop_back();
}

void Loader::instance_light(int light, const Mat4& world, int node) {
  if (light < 0 || std::size_t(light) >= light_defs_.size())
    fail(at("nodes", node), "light " + std::to_string(light) + " does not exist (" +
                                std::to_string(light_defs_.size()) + " lights)");
  Light l = light_defs_[light];
  l.position = finite_point(Vec3(world * glm::dvec4(0, 0, 0, 1)), at("nodes", node));
  const Vec3 d = Vec3(world * glm::dvec4(0, 0, -1, 0));
  if (!(glm::length(d) > 0.0) || !std::isfinite(glm::length(d)))
    fail(at("nodes", node), "the light's transform is singular");
  l.direction = glm::normalize(d);
  scene_.lights.push_back(l);
}

void Loader::load_camera(int camera, const Mat4& world, int node) {
  if (camera < 0 || std::size_t(camera) >= m_->cameras.size())
    fail(at("nodes", node), "camera " + std::to_string(camera) + " does not exist");
  const tinygltf::Camera& src = m_->cameras[camera];
  const std::string element = at("cameras", camera);
  Camera c;
  c.node_name = m_->nodes[node].name;
  c.name = src.name.empty() ? c.node_name : src.name;
  if (src.type == "orthographic") {
    // glTF: xmag and ymag must not be zero (a negative one is a mirror image,
    // which frustra does not make).
    c.orthographic = true;
    c.xmag = std::abs(src.orthographic.xmag);
    c.ymag = std::abs(src.orthographic.ymag);
    if (!(c.xmag > 0.0 && c.ymag > 0.0) || !std::isfinite(c.xmag / c.ymag) || !std::isfinite(c.xmag + c.ymag))
      fail(element, "orthographic xmag and ymag must be finite and not zero");
    c.aspect = c.xmag / c.ymag;
  } else if (src.type == "perspective") {
    c.yfov = src.perspective.yfov;
    if (!(c.yfov > 0.0 && c.yfov < kPi)) fail(element, "yfov must lie in (0, pi)");
    c.aspect = src.perspective.aspectRatio;
    if (c.aspect == 0.0) {
      warn(element + ": no aspectRatio; 4:3 is assumed");
      c.aspect = 4.0 / 3.0;
    }
    if (!(c.aspect > 0.0) || !std::isfinite(c.aspect)) fail(element, "aspectRatio must be positive");
  } else {
    fail(element, "type '" + src.type + "' is not perspective or orthographic");
  }
  c.position = finite_point(Vec3(world * glm::dvec4(0, 0, 0, 1)), at("nodes", node));
  // Orthonormalise: a scaled or sheared camera node keeps its view direction.
  const Vec3 f = -Vec3(world * glm::dvec4(0, 0, 1, 0));
  const Vec3 u = Vec3(world * glm::dvec4(0, 1, 0, 0));
  if (!(glm::length(glm::cross(f, u)) > 0.0)) fail(at("nodes", node), "the camera's transform is singular");
  c.forward = glm::normalize(f);
  c.right = glm::normalize(glm::cross(c.forward, u));
  c.up = glm::cross(c.right, c.forward);
  scene_.cameras.push_back(c);
}

void Loader::load_mesh(int mesh, const Mat4& world, int node) {
  if (mesh < 0 || std::size_t(mesh) >= m_->meshes.size())
    fail(at("nodes", node), "mesh " + std::to_string(mesh) + " does not exist (" +
                                std::to_string(m_->meshes.size()) + " meshes)");
  const bool flip = glm::determinant(world) < 0.0;  // mirrored instance: winding reverses
  const tinygltf::Mesh& src = m_->meshes[mesh];
  bool normals_warned = false;
  for (std::size_t pi = 0; pi < src.primitives.size(); ++pi) {
    const tinygltf::Primitive& prim = src.primitives[pi];
    const std::string element = at("meshes", mesh) + "." + at("primitives", pi);
    if (prim.mode == TINYGLTF_MODE_POINTS || prim.mode == TINYGLTF_MODE_LINE ||
        prim.mode == TINYGLTF_MODE_LINE_LOOP || prim.mode == TINYGLTF_MODE_LINE_STRIP) {
      warn(element + ": points and lines are skipped");
      continue;
    }
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        prim.mode != TINYGLTF_MODE_TRIANGLE_FAN)
      fail(element, "unknown mode " + std::to_string(prim.mode));
    auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) fail(element, "has no POSITION attribute");
    if (!prim.targets.empty()) warn(element + ": morph targets are ignored: the base mesh is rendered");
    int comps;
    std::size_t nverts;
    check_attribute_type(pos_it->second, "POSITION", element);
    const std::vector<double> pos = read_accessor(pos_it->second, element + ".POSITION", comps, nverts);
    if (comps != 3) fail(element + ".POSITION", "must be VEC3");
    std::vector<Vec3> verts(nverts);
    for (std::size_t i = 0; i < nverts; ++i) {
      const Vec3 local(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
      if (!std::isfinite(local.x) || !std::isfinite(local.y) || !std::isfinite(local.z))
        fail(element + ".POSITION", "vertex " + std::to_string(i) + " is NaN or infinite");
      verts[i] = finite_point(Vec3(world * glm::dvec4(local, 1.0)),
                              element + ".POSITION vertex " + std::to_string(i));
    }
    std::vector<std::size_t> idx;
    if (prim.indices >= 0) {
      std::size_t n;
      const std::vector<double> raw = read_accessor(prim.indices, element + ".indices", comps, n, true);
      if (comps != 1) fail(element + ".indices", "must be SCALAR");
      idx.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        // Signed component types can hold negative values (glTF forbids them for indices).
        if (raw[i] < 0.0) fail(element, "index " + std::to_string(std::int64_t(raw[i])) + " is negative");
        if (raw[i] >= double(nverts))
          fail(element, "index " + std::to_string(std::size_t(raw[i])) + " out of range (" +
                            std::to_string(nverts) + " vertices)");
        idx[i] = std::size_t(raw[i]);
      }
    } else {
      idx.resize(nverts);
      for (std::size_t i = 0; i < nverts; ++i) idx[i] = i;
    }
    std::vector<std::array<std::size_t, 3>> tris;
    if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
      if (idx.size() % 3 != 0)
        fail(element, std::to_string(idx.size()) + " indices do not make whole triangles");
      for (std::size_t i = 0; i + 2 < idx.size(); i += 3) tris.push_back({idx[i], idx[i + 1], idx[i + 2]});
    } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (std::size_t i = 0; i + 2 < idx.size(); ++i)
        tris.push_back({idx[i], idx[i + 1 + i % 2], idx[i + 2 - i % 2]});
    } else {
      for (std::size_t i = 1; i + 1 < idx.size(); ++i) tris.push_back({idx[i], idx[i + 1], idx[0]});
    }
    int material = prim.material;
    if (material >= int(scene_.materials.size()))
      fail(element, "material " + std::to_string(material) + " does not exist (" +
                        std::to_string(scene_.materials.size()) + " materials)");
    if (material < 0) {
      if (default_material_ < 0) {
        default_material_ = int(scene_.materials.size());
        Material fallback;
        fallback.name = "default";
        scene_.materials.push_back(fallback);
      }
      material = default_material_;
    }
    // Texture coordinates, where the material's texture needs them.
    std::vector<double> uvs;
    if (auto tc = texcoord_.find(material); tc != texcoord_.end()) {
      const std::string set = "TEXCOORD_" + std::to_string(tc->second);
      auto uit = prim.attributes.find(set);
      if (uit == prim.attributes.end())
        fail(element, "its material's textures use " + set + ", which the primitive does not have");
      std::size_t nuv;
      check_attribute_type(uit->second, set, element);
      uvs = read_accessor(uit->second, element + "." + set, comps, nuv);
      if (comps != 2 || nuv != nverts) fail(element + "." + set, "must be VEC2 with one per vertex");
      for (double u : uvs)
        if (!std::isfinite(u)) fail(element + "." + set, "has a NaN or infinite coordinate");
    }
    // Vertex colours (COLOR_0, linear RGB or RGBA) multiply a diffuse base
    // colour; triangles that have them get a copy of their material that
    // says so, so that the camera knows their albedo varies.
    std::vector<double> colors;
    int color_components = 0;
    if (auto cit = prim.attributes.find("COLOR_0"); cit != prim.attributes.end()) {
      if (scene_.materials[material].kind != MaterialKind::Diffuse) {
        warn(element + ": COLOR_0 is honoured on diffuse surfaces only; this mirror or glass ignores it");
      } else {
        std::size_t ncol;
        check_attribute_type(cit->second, "COLOR_0", element);
        colors = read_accessor(cit->second, element + ".COLOR_0", color_components, ncol);
        if ((color_components != 3 && color_components != 4) || ncol != nverts)
          fail(element + ".COLOR_0", "must be VEC3 or VEC4 with one per vertex");
        for (double c : colors)
          if (!(c >= 0.0 && c <= 1.0)) fail(element + ".COLOR_0", "has a component outside [0, 1]");
        if (color_components == 4 && scene_.materials[material].masked)
          warn(element + ".COLOR_0: its alpha is not part of the alpha mask");
        material = vertex_colored(material);
      }
    }
    // Vertex normals, in world space (by the inverse transpose), unit; a
    // normal that is not finite or has no length is none.
    std::vector<Vec3> normals;
    auto nit = prim.attributes.find("NORMAL");
    if (nit != prim.attributes.end()) {
      std::size_t nn;
      check_attribute_type(nit->second, "NORMAL", element);
      const std::vector<double> raw = read_accessor(nit->second, element + ".NORMAL", comps, nn);
      if (comps != 3 || nn != nverts) fail(element + ".NORMAL", "must be VEC3 with one normal per vertex");
      const glm::dmat4 to_world = glm::transpose(glm::inverse(world));
      normals.resize(nverts);
      for (std::size_t i = 0; i < nverts; ++i) {
        const Vec3 w = Vec3(to_world * glm::dvec4(raw[3 * i], raw[3 * i + 1], raw[3 * i + 2], 0.0));
        const double length = glm::length(w);
        normals[i] = std::isfinite(length) && length > 0.0 ? w / length : Vec3(0.0);
      }
    }
    for (const auto& t : tris) {
      Triangle tri;
      for (int k = 0; k < 3; ++k) tri.v[k] = verts[t[k]];
      if (!uvs.empty())
        for (int k = 0; k < 3; ++k) tri.uv[k] = {uvs[2 * t[k]], uvs[2 * t[k] + 1]};
      if (flip) {
        std::swap(tri.v[1], tri.v[2]);
        std::swap(tri.uv[1], tri.uv[2]);
      }
      if (!colors.empty()) {
        std::array<Spectrum, 3> c;
        for (int k = 0; k < 3; ++k) {
          const std::size_t at = t[k] * std::size_t(color_components);
          c[k] = {colors[at], colors[at + 1], colors[at + 2]};
        }
        if (flip) std::swap(c[1], c[2]);
        tri.colors = int(scene_.vertex_colors.size());
        scene_.vertex_colors.push_back(c);
      }
      tri.material = material;
      tri.mesh = mesh;
      tri.primitive = int(pi);
      if (collinear(tri.v[0], tri.v[1], tri.v[2])) {
        ++scene_.degenerate_triangles;
        continue;
      }
      if (scene_.materials[material].masked) {
        tri.coverage = mask_coverage(tri, scene_.materials[material]);
        if (tri.coverage == 0.0) {
          ++masked_out_;
          continue;
        }
      }
      if (!normals.empty()) {
        const std::array<Vec3, 3> n = {normals[t[0]], normals[t[1]], normals[t[2]]};
        switch (classify_normals(tri, flip ? std::array<Vec3, 3>{n[0], n[2], n[1]} : n)) {
          case Shading::Flat:
            break;
          case Shading::Smooth:
            tri.shading = int(scene_.vertex_normals.size());
            scene_.vertex_normals.push_back(flip ? std::array<Vec3, 3>{n[0], n[2], n[1]} : n);
            break;
          case Shading::Unusable:
            if (!normals_warned)
              warn(element + ".NORMAL: vertex normals that are zero, not finite, or face away from their "
                   "triangle; those triangles are flat");
            normals_warned = true;
            break;
        }
      }
      scene_.triangles.push_back(tri);
    }
  }
}

Scene Loader::load(const tinygltf::Model& model, const std::string& reader_warnings) {
  m_ = &model;
  scene_.source = name_;
  // What tinygltf's reader noticed (an external file it could not read, ...),
  // a line each.
  std::istringstream lines(reader_warnings);
  for (std::string line; std::getline(lines, line);) {
    while (!line.empty() && line.back() == ' ') line.pop_back();
    if (!line.empty()) warn("glTF reader: " + line);
  }
  check_version();
  check_extensions();
  if (!model.animations.empty())
    warn(std::to_string(model.animations.size()) + " animations are ignored: the scene is rendered as its nodes pose it");
  quantized_ = std::find(model.extensionsRequired.begin(), model.extensionsRequired.end(),
                         "KHR_mesh_quantization") != model.extensionsRequired.end();
  load_materials();
  load_lights();
  std::vector<int> roots;
  if (model.defaultScene >= 0 && std::size_t(model.defaultScene) < model.scenes.size()) {
    roots = model.scenes[model.defaultScene].nodes;
  } else if (model.defaultScene >= 0) {
    fail("scene", "scene " + std::to_string(model.defaultScene) + " does not exist");
  } else if (!model.scenes.empty()) {
    roots = model.scenes[0].nodes;
  } else {
    // No scene: every node that is nobody's child is a root.
    std::vector<bool> child(model.nodes.size(), false);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && std::size_t(c) < child.size()) child[c] = true;
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
      if (!child[i]) roots.push_back(int(i));
  }
  std::vector<int> path;
  for (int r : roots) visit(r, Mat4(1.0), path);
  if (scene_.degenerate_triangles > 0)
    warn(std::to_string(scene_.degenerate_triangles) + " zero-area triangles are left out of the light pass");
  if (masked_out_ > 0)
    warn(std::to_string(masked_out_) + " triangles wholly masked out (alpha below their material's alphaCutoff) "
         "are left out");
  scene_.finalise();
  return std::move(scene_);
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw SceneError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw SceneError(path + ": is a directory, not a glTF file");
  std::ifstream is(path, std::ios::binary);
  if (!is) throw SceneError(path + ": cannot open for reading");
  std::ostringstream os;
  os << is.rdbuf();
  if (is.bad()) throw SceneError(path + ": read error");
  return os.str();
}

// File access for external buffers and images, instead of tinygltf's own: its
// path expansion runs wordexp on names from the file, and its reader trusts
// the size a stream reports (a directory or a device reads as 2^63 bytes).
// Only regular files are read, up to kMaxExternalFileBytes.
constexpr std::uintmax_t kMaxExternalFileBytes = std::uintmax_t(4) << 30;

bool regular_file(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

std::string same_path(const std::string& path, void*) { return path; }

bool read_regular_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || !std::filesystem::is_regular_file(path, ec) || size > kMaxExternalFileBytes) {
    if (err) *err += "cannot read '" + path + "' (not a regular file, or larger than 4 GiB)\n";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->resize(std::size_t(size));
  if (!in || !in.read(reinterpret_cast<char*>(out->data()), std::streamsize(size))) {
    if (err) *err += "cannot read '" + path + "'\n";
    return false;
  }
  return true;
}

bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "frustra does not write glTF files\n";
  return false;
}

// A URI's path with its %XX escapes decoded (glTF URIs are RFC 3986).
std::string decoded_uri(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit((unsigned char)uri[i + 1]) &&
        std::isxdigit((unsigned char)uri[i + 2])) {
      out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// When tinygltf refuses a file, its message names a missing file but not the
// element that refers to it: this finds the first buffer or image whose
// external file does not exist and throws naming both.
void name_missing_file(const std::string& bytes, const std::string& name, const std::string& base_dir) {
  std::string text = bytes;
  if (bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0) {
    std::uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    text = bytes.substr(20, std::min<std::size_t>(length, bytes.size() - 20));
  }
  const nlohmann::json doc = nlohmann::json::parse(text, nullptr, false);
  if (!doc.is_object()) return;
  for (const char* array : {"buffers", "images"}) {
    const auto it = doc.find(array);
    if (it == doc.end() || !it->is_array()) continue;
    for (std::size_t i = 0; i < it->size(); ++i) {
      const nlohmann::json& item = (*it)[i];
      if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
      const std::string uri = item["uri"].get<std::string>();
      if (uri.rfind("data:", 0) == 0) continue;
      const std::filesystem::path file = std::filesystem::path(base_dir) / decoded_uri(uri);
      std::error_code ec;
      if (!std::filesystem::is_regular_file(file, ec))
        throw SceneError(name + ": " + at(array, i) + ": its file '" + uri + "' was not found (looked for " +
                         file.string() + ")");
    }
  }
}

// A GLB file's layout, checked before tinygltf reads it (2.7 trusts the
// chunk lengths and copies past the end of a file whose BIN chunk claims more
// bytes than it holds): a 12-byte header whose length fits the file, a JSON
// chunk, then chunks whose 8-byte headers and contents fit the header's
// length. Returns that length (tinygltf reads no further).
std::size_t checked_glb_length(const std::string& bytes, const std::string& name) {
  auto word = [&](std::size_t at) {
    std::uint32_t w = 0;
    std::memcpy(&w, bytes.data() + at, 4);
    return std::size_t(w);
  };
  const std::string what = name + ": not a valid glTF file: GLB ";
  if (bytes.size() < 20) throw SceneError(what + "header: " + std::to_string(bytes.size()) + " bytes, less than the 20 of its header and first chunk's");
  const std::size_t length = word(8);
  if (length > bytes.size() || length < 20)
    throw SceneError(what + "header: its length is " + std::to_string(length) + " bytes, the file " +
                     std::to_string(bytes.size()));
  if (word(16) != 0x4E4F534Au) throw SceneError(what + "chunk 0: not a JSON chunk");
  std::size_t at = 12;
  for (int chunk = 0; at < length; ++chunk) {
    if (length - at < 8)
      throw SceneError(what + "chunk " + std::to_string(chunk) + ": its header runs past the file's end");
    const std::size_t size = word(at);
    if (size > length - at - 8)
      throw SceneError(what + "chunk " + std::to_string(chunk) + ": it claims " + std::to_string(size) +
                       " bytes, " + std::to_string(length - at - 8) + " remain");
    at += 8 + size;
  }
  return length;
}

}  // namespace

Scene load_gltf_from_memory(const std::string& bytes, const std::string& name,
                            const std::string& base_dir, const LoadOptions& options) {
  tinygltf::TinyGLTF parser;
  DecodedImages images;
  parser.SetImageLoader(decode_gltf_image, &images);
  parser.SetFsCallbacks({regular_file, same_path, read_regular_file, refuse_write, nullptr});
  tinygltf::Model model;
  std::string err, warn;
  bool ok;
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) throw SceneError(name + ": file too large");
  if (bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0) {
    const std::size_t length = checked_glb_length(bytes, name);
    ok = parser.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                     unsigned(length), base_dir);
  } else {
    ok = parser.LoadASCIIFromString(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base_dir);
  }
  if (!ok) {
    name_missing_file(bytes, name, base_dir);
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw SceneError(name + ": not a valid glTF file: " + (err.empty() ? "parse error" : err));
  }
  Loader loader(name, options, images);
  return loader.load(model, warn);
}

Scene load_gltf(const std::string& path, const LoadOptions& options) {
  const std::string bytes = read_file(path);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return load_gltf_from_memory(bytes, path, dir.empty() ? "." : dir, options);
}

}  // namespace frustra

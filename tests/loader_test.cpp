#include "frustra/errors.h"
#include "frustra/gltf_loader.h"
#include "support/scene_builder.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>

namespace frustra {
namespace {

using testing::data_dir;

double total_area(const Scene& s) {
  double a = 0.0;
  for (const Triangle& t : s.triangles) a += 0.5 * glm::length(t.normal());
  return a;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool any_warning(const Scene& s, const std::string& text) {
  return std::any_of(s.warnings.begin(), s.warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

void expect_error(const std::string& file, const std::string& text) {
  try {
    load_gltf(data_dir() + "/bad/" + file);
    ADD_FAILURE() << file << " loaded";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file), std::string::npos) << msg;  // names the file
    EXPECT_NE(msg.find(text), std::string::npos) << msg;
  }
}

TEST(Loader, MinimalSceneInPhotometricAndRadiometricUnits) {
  const Scene s = load_gltf(data_dir() + "/bad/valid_minimal.gltf");
  ASSERT_EQ(s.triangles.size(), 2u);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_DOUBLE_EQ(s.lights[0].intensity.x, 100.0 / 683.0);
  EXPECT_EQ(s.lights[0].position, Vec3(0, 1, 0));
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_DOUBLE_EQ(s.cameras[0].aspect, 1.5);
  EXPECT_EQ(s.cameras[0].forward, Vec3(0, 0, -1));
  // Front side up: counter-clockwise seen from +y.
  EXPECT_GT(s.triangles[0].normal().y, 0.0);
  const Scene r = load_gltf(data_dir() + "/bad/valid_minimal.gltf", {LightUnits::Radiometric});
  EXPECT_DOUBLE_EQ(r.lights[0].intensity.x, 100.0);
}

TEST(Loader, GlbMatchesGltf) {
  const Scene s = load_gltf(data_dir() + "/loader/floor.glb");
  ASSERT_EQ(s.triangles.size(), 2u);
  EXPECT_DOUBLE_EQ(total_area(s), 4.0);
  EXPECT_DOUBLE_EQ(s.lights[0].intensity.x, 1.0);
}

TEST(Loader, StripsAndFans) {
  const Scene s = load_gltf(data_dir() + "/loader/strip_fan.gltf");
  EXPECT_EQ(s.triangles.size(), 2u + 4u);
  EXPECT_DOUBLE_EQ(total_area(s), 4.0);
  for (const Triangle& t : s.triangles) EXPECT_GT(t.normal().y, 0.0) << "winding of mesh " << t.mesh;
}

TEST(Loader, NodeHierarchyAndMirroredInstances) {
  const Scene s = load_gltf(data_dir() + "/loader/hierarchy.gltf");
  ASSERT_EQ(s.triangles.size(), 4u);
  // Parent: translate (10, 0, 0), rotate 90 degrees about y, scale 2; child
  // raised 0.5: the floor lands at y = 1 with area 16.
  Bounds3 b;
  for (int i = 0; i < 2; ++i)
    for (const Vec3& v : s.triangles[i].v) b.extend(v);
  EXPECT_NEAR(b.lo.y, 1.0, 1e-12);
  EXPECT_NEAR(b.hi.y, 1.0, 1e-12);
  EXPECT_NEAR(b.centre().x, 10.0, 1e-12);
  EXPECT_NEAR(total_area(s), 32.0, 1e-9);
  for (const Triangle& t : s.triangles) EXPECT_GT(t.normal().y, 0.0);  // mirrored keeps its front up
  // The mirrored instance, translated 3 along the parent's z, rotated onto +x by the parent.
  Bounds3 m;
  for (int i = 2; i < 4; ++i)
    for (const Vec3& v : s.triangles[i].v) m.extend(v);
  EXPECT_NEAR(m.centre().x, 16.0, 1e-12);
}

TEST(Loader, BlenderStyleFileLoads) {
  const Scene s = load_gltf(data_dir() + "/loader/blender_like.gltf");
  ASSERT_EQ(s.triangles.size(), 2u);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].kind, LightKind::Spot);
  EXPECT_NEAR(s.lights[0].direction.y, -1.0, 1e-12);  // rotated -90 degrees about x: -z becomes -y
  EXPECT_DOUBLE_EQ(s.lights[0].outer_cone, 0.7);
  EXPECT_TRUE(s.materials[0].double_sided);
  EXPECT_FALSE(any_warning(s, "vertex normals"));  // flat normals agree with the faces
}

TEST(Loader, MaterialKindsAndDefaults) {
  const Scene s = load_gltf(data_dir() + "/loader/materials.gltf");
  ASSERT_EQ(s.materials.size(), 6u);
  EXPECT_EQ(s.materials[0].kind, MaterialKind::Diffuse);
  EXPECT_EQ(s.materials[0].base_color, Spectrum(1.0));
  EXPECT_EQ(s.materials[1].kind, MaterialKind::Mirror);
  EXPECT_EQ(s.materials[1].base_color, Spectrum(0.9, 0.8, 0.7));
  EXPECT_EQ(s.materials[2].kind, MaterialKind::Glass);
  EXPECT_DOUBLE_EQ(s.materials[2].ior, 2.0);
  EXPECT_FALSE(s.materials[2].thin_walled);
  EXPECT_EQ(s.materials[3].kind, MaterialKind::Glass);
  EXPECT_TRUE(s.materials[3].thin_walled);
  EXPECT_DOUBLE_EQ(s.materials[3].ior, 1.5);
  EXPECT_EQ(s.materials[4].kind, MaterialKind::Diffuse);
  EXPECT_TRUE(any_warning(s, "materials[4] ('rough_metal')"));
  EXPECT_FALSE(any_warning(s, "materials[0]"));  // glTF's default material is plain diffuse
  EXPECT_EQ(s.materials[5].emission, Spectrum(4.0, 2.0, 1.0));
  EXPECT_TRUE(any_warning(s, "'KHR_materials_sheen' is ignored"));
}

TEST(Loader, DegenerateTrianglesAreCountedNotTraced) {
  const std::string gltf = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],
    "nodes":[{"mesh":0},{"translation":[0,1,0],"extensions":{"KHR_lights_punctual":{"light":0}}}],
    "extensionsUsed":["KHR_lights_punctual"],
    "extensions":{"KHR_lights_punctual":{"lights":[{"type":"point","intensity":1}]}},
    "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":6,"type":"VEC3"}],
    "bufferViews":[{"buffer":0,"byteLength":72}],
    "buffers":[{"byteLength":72,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAAAAAAAAAAAAAIA/AACAPwAAAAAAAAAAAAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAQAAAAAAAAAAA"}]})";
  const Scene s = load_gltf_from_memory(gltf, "degenerate.gltf", ".");
  EXPECT_EQ(s.triangles.size(), 1u);
  EXPECT_EQ(s.degenerate_triangles, 1u);
  EXPECT_TRUE(any_warning(s, "1 zero-area triangles"));
}

TEST(Loader, BadInputNamesFileAndElement) {
  expect_error("does_not_exist.gltf", "no such file");
  expect_error("not_json.gltf", "not a valid glTF file");
  expect_error("truncated.glb", "not a valid glTF file: GLB header: its length is 1024 bytes, the file 512");
  // fuzz_loader's finding: tinygltf 2.7 copied past the end of a GLB whose BIN chunk claims more bytes than it holds.
  expect_error("bin_chunk_overrun.glb", "not a valid glTF file: GLB chunk 1: it claims 80 bytes, 72 remain");
  expect_error("buffer_out_of_range.gltf", "bufferViews[0]: bytes [0, 48) lie outside buffer 0 (40 bytes)");
  expect_error("accessor_out_of_range.gltf", "accessors[0]: 4 elements from byte 0 do not fit in bufferView 0 (36 bytes)");
  expect_error("index_out_of_range.gltf", "meshes[0].primitives[0]: index 7 out of range (4 vertices)");
  expect_error("nan_coordinate.gltf", "meshes[0].primitives[0].POSITION: vertex 2 is NaN or infinite");
  expect_error("huge_coordinate.gltf", "exceeds 1e+15 in magnitude");
  expect_error("required_extension.gltf", "'KHR_draco_mesh_compression' is required");
  expect_error("negative_light.gltf", "lights[0]: intensity must be a finite, non-negative number");
  expect_error("node_cycle.gltf", "nodes[0]: the node hierarchy has a cycle");
  expect_error("version_1.gltf", "asset.version: glTF 1.0 is not supported: frustra reads glTF 2.x");
  expect_error("min_version.gltf", "asset.minVersion: the file needs glTF 2.1");
  expect_error("quantized_without_extension.gltf",
               "meshes[0].primitives[0].POSITION: componentType 5122 (normalized) is not allowed for POSITION "
               "(integer attributes need KHR_mesh_quantization in extensionsRequired)");
  expect_error("missing_buffer.gltf", "buffers[0]: its file 'missing%20buffer.bin' was not found (looked for ");
  // Without a light or a camera a file loads (staging.h adds them); the
  // scene has none until then.
  const Scene no_light = load_gltf(data_dir() + "/loader/no_light.gltf");
  EXPECT_TRUE(no_light.lights.empty());
  const Scene no_cam = load_gltf(data_dir() + "/loader/no_camera.gltf");
  EXPECT_THROW(no_cam.camera(), SceneError);
}

// KHR_mesh_quantization: normalized shorts are positions in [-1, 1], here
// scaled by 2 in their node (a 4 x 4 square).
TEST(Loader, QuantizedPositionsAreReadWhenTheExtensionIsRequired) {
  const Scene s = load_gltf(data_dir() + "/loader/quantized.gltf");
  ASSERT_EQ(s.triangles.size(), 2u);
  EXPECT_DOUBLE_EQ(total_area(s), 16.0);
  Bounds3 b;
  for (const Triangle& t : s.triangles) b.extend(t.bounds());
  EXPECT_EQ(b.lo, Vec3(-2, 0, -2));
  EXPECT_EQ(b.hi, Vec3(2, 0, 2));
}

// Arbitrary bytes never crash the loader: they load or throw SceneError.
// A valid file with a few bytes changed either loads (a scene with finalised,
// finite triangles) or throws a SceneError that names the file;
// nothing else escapes, and nothing crashes.
TEST(Loader, GarbageIsAnErrorNamingTheFileOrAScene) {
  const std::string base = file_text(data_dir() + "/bad/valid_minimal.gltf");
  ASSERT_NO_THROW(load_gltf_from_memory(base, "garbage.gltf", data_dir() + "/bad"));
  std::vector<std::size_t> digits;  // where a change keeps the JSON valid and alters a value
  for (std::size_t i = 0; i < base.size(); ++i)
    if (std::isdigit(static_cast<unsigned char>(base[i]))) digits.push_back(i);
  std::mt19937_64 rng(5);
  int loaded = 0, refused = 0;
  for (int k = 0; k < 600; ++k) {
    std::string bytes = base;
    for (int m = 0; m < 3; ++m) {
      if (k % 2) bytes[digits[rng() % digits.size()]] = "0123456789"[rng() % 10];  // values
      else bytes[rng() % bytes.size()] = char(rng() % 128);                         // syntax
    }
    try {
      const Scene s = load_gltf_from_memory(bytes, "garbage.gltf", data_dir() + "/bad");
      ++loaded;
      EXPECT_TRUE(s.finalised()) << k;
      for (const Triangle& t : s.triangles)
        for (const Vec3& v : t.v) EXPECT_TRUE(std::isfinite(v.x + v.y + v.z)) << k;
    } catch (const SceneError& e) {
      ++refused;
      EXPECT_EQ(std::string(e.what()).rfind("garbage.gltf: ", 0), 0u) << k << ": " << e.what();
    }
  }
  // Both outcomes occur: the changes hit the JSON's syntax and its values.
  EXPECT_GT(loaded, 10);
  EXPECT_GT(refused, 10);
}

// What frustra renders as posed and without deformation is said: skins, morph
// targets, animations.
TEST(Loader, SkinsMorphTargetsAndAnimationsAreWarnedOf) {
  std::string bytes = file_text(data_dir() + "/bad/valid_minimal.gltf");
  auto insert_after = [&](const std::string& at, const std::string& text) {
    const std::size_t i = bytes.find(at);
    ASSERT_NE(i, std::string::npos) << at;
    bytes.insert(i + at.size(), text);
  };
  insert_after("\"mesh\": 0", ", \"skin\": 0");
  insert_after("\"indices\": 1", ", \"targets\": [{\"POSITION\": 0}]");
  bytes.insert(bytes.rfind('}'), R"(, "skins": [{"joints": [0]}], "animations": [{"channels": [{"sampler": 0,
    "target": {"node": 1, "path": "translation"}}], "samplers": [{"input": 1, "output": 0}]}])");
  const Scene s = load_gltf_from_memory(bytes, "posed.gltf", data_dir() + "/bad");
  EXPECT_TRUE(any_warning(s, "posed.gltf: nodes[0]: skinning is ignored: its mesh is rendered in its bind pose"));
  EXPECT_TRUE(any_warning(s, "meshes[0].primitives[0]: morph targets are ignored"));
  EXPECT_TRUE(any_warning(s, "1 animations are ignored"));
}

// A texture whose image file is missing names the image and its file.
TEST(Loader, AMissingTextureFileNamesItsImage) {
  std::string bytes = file_text(data_dir() + "/loader/emissive_texture.gltf");
  const std::size_t from = bytes.find("data:image/png;base64,");
  ASSERT_NE(from, std::string::npos);
  bytes.replace(from, bytes.find('"', from) - from, "no_such_texture.png");
  try {
    load_gltf_from_memory(bytes, "missing_texture.gltf", data_dir() + "/loader");
    ADD_FAILURE() << "loaded";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "missing_texture.gltf: images[0] ('no_such_texture.png'): its file was not found or could not be read"),
              std::string::npos)
        << e.what();
  }
}

// What tinygltf's reader warns of reaches the scene's warnings, naming the file.
TEST(Loader, ReaderWarningsAreShown) {
  std::string bytes = file_text(data_dir() + "/bad/valid_minimal.gltf");
  const std::size_t at = bytes.rfind('}');
  ASSERT_NE(at, std::string::npos);
  bytes.insert(at, R"(, "images": [{"uri": "no_such_image.png"}])");
  const Scene s = load_gltf_from_memory(bytes, "missing_image.gltf", data_dir() + "/bad");
  bool shown = false;
  for (const std::string& w : s.warnings)
    shown |= w.rfind("missing_image.gltf: glTF reader: ", 0) == 0 && w.find("image[0]") != std::string::npos;
  EXPECT_TRUE(shown);
}

// Found by the loader fuzzer: a light index far outside int's range, and an
// external URI naming a directory (tinygltf's reader asked for 2^63 bytes).
TEST(Loader, FuzzerFindingsAreErrors) {
  const std::string good = file_text(data_dir() + "/bad/valid_minimal.gltf");
  std::string huge = good;
  const std::size_t at = huge.find("\"light\": 0");
  ASSERT_NE(at, std::string::npos);
  huge.replace(at, 10, "\"light\": 8.9e56");
  EXPECT_THROW(load_gltf_from_memory(huge, "huge_light.gltf", "."), SceneError);
  std::string dir = good;
  const std::size_t uri = dir.find("\"uri\": \"");
  ASSERT_NE(uri, std::string::npos);
  dir.replace(uri, 8, "\"uri\": \"./\", \"x\": \"");
  EXPECT_THROW(load_gltf_from_memory(dir, "directory_uri.gltf", data_dir()), SceneError);
}

// The volume's attenuation, the tiles' texture and the sun of the pool scene
// are read as written (data/make_scenes.py), and --glass solid reaches the
// materials themselves.
TEST(Loader, VolumeTextureAndDirectionalLight) {
  const Scene s = load_gltf(data_dir() + "/scenes/pool_caustics.gltf");
  const Material* water = nullptr;
  for (const Material& m : s.materials)
    if (m.name == "water") water = &m;
  ASSERT_NE(water, nullptr);
  EXPECT_EQ(water->kind, MaterialKind::Glass);
  EXPECT_FALSE(water->thin_walled);
  EXPECT_EQ(water->attenuation_color, Spectrum(0.7, 0.9, 0.93));
  EXPECT_EQ(water->attenuation_distance, 1.5);
  EXPECT_NEAR(water->ior, 1.33, 1e-15);
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_TRUE(s.textures[0].nearest);
  EXPECT_EQ(s.textures[0].width, 2);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].kind, LightKind::Directional);
  EXPECT_NEAR(glm::length(s.lights[0].direction - glm::normalize(Vec3(0.3, -1.0, 0.2))), 0.0, 1e-7);
  const Scene thin = load_gltf(data_dir() + "/loader/materials.gltf");
  LoadOptions solid;
  solid.solid_glass = true;
  const Scene made_solid = load_gltf(data_dir() + "/loader/materials.gltf", solid);
  int thin_sheets = 0, thin_after = 0;
  for (const Material& m : thin.materials) thin_sheets += m.kind == MaterialKind::Glass && m.thin_walled;
  for (const Material& m : made_solid.materials) thin_after += m.kind == MaterialKind::Glass && m.thin_walled;
  EXPECT_GT(thin_sheets, 0);
  EXPECT_EQ(thin_after, 0);
}

}  // namespace
}  // namespace frustra

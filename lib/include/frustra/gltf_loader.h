// Loading glTF 2.0 (.gltf with embedded or external buffers, and .glb) into a
// Scene, by the conventions of shared/SCENES.md (README.md, "Scene conventions").
// Every malformed element is a SceneError naming the file and the element; what
// frustra ignores (unused extensions, vertex normals, points and lines, light
// ranges) is a warning in Scene::warnings.
#pragma once

#include "frustra/export.h"

#include "frustra/scene.h"

#include <string>

namespace frustra {

enum class LightUnits {
  Photometric,  // glTF's own: candela and lux, converted at 683 lm/W
  Radiometric,  // the numbers are W/sr and W/m^2 already
};

struct FRUSTRA_API LoadOptions {
  LightUnits light_units = LightUnits::Photometric;
  // Every glass material is a refracting solid, even without
  // KHR_materials_volume (which glTF reads as a thin sheet). Applied here so
  // that the light pass and the camera pass see the same glass.
  bool solid_glass = false;
};

// Coordinates beyond this magnitude (metres) are refused: they leave too few
// bits for the geometry of ordinary-sized objects.
inline constexpr double kMaxCoordinate = 1e15;
// Luminous efficacy used by glTF exporters (Blender's) to convert light units.
inline constexpr double kLumensPerWatt = 683.0;

FRUSTRA_API Scene load_gltf(const std::string& path, const LoadOptions& options = {});

// The same from bytes in memory (a .glb if they start with "glTF", JSON
// otherwise); `name` is used in messages and `base_dir` to resolve external URIs.
FRUSTRA_API Scene load_gltf_from_memory(const std::string& bytes, const std::string& name,
                            const std::string& base_dir, const LoadOptions& options = {});

}  // namespace frustra

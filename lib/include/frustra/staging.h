// Staging: what a scene file lacks to be rendered, added by documented rules
// or as the user asks. Real glTF assets come without lights, without cameras
// and floating in space; frustra renders them anyway. Every addition is named
// and announced in one line (Staging::notes), so that nothing is assumed
// silently.
//
// The rules (glTF: +Y is up, an asset's front faces +Z):
//  - an environment map asked for: its median-cut suns (environment.h), and
//    the map behind the scene for the camera;
//  - no light in the file and none asked for: one sun shining from
//    kDefaultSunTowards with kDefaultIrradiance;
//  - no camera in the file, or a look-from or look-at point asked for: a
//    camera at the look-from point (default: along kDefaultViewTowards from the
//    look-at point, far enough that the model's bounding sphere fills the
//    view's height), aimed at the look-at point (default: the model's centre);
//  - a floor when asked for: a diffuse square, its front up, at the model's
//    lowest point, kFloorHalfSize bounding radii to each side;
//  - fog when asked for: the medium filling the smallest box that holds the
//    model (and the floor), its point and spot lights and its cameras, grown
//    by kFogMargin of its diagonal on every side, so that light shafts reach
//    from the lights to the camera and neither lies on the fog's edge.
#pragma once

#include "frustra/export.h"

#include "frustra/gltf_loader.h"
#include "frustra/math.h"
#include "frustra/scene.h"

#include <optional>
#include <string>
#include <vector>

namespace frustra {

// The direction towards the default sun (up, to the front and the right of
// the asset, so that shadows fall behind it onto a floor), unit.
inline const Vec3 kDefaultSunTowards{0.36, 0.8, 0.48};
// The default view direction from the look-at point towards the camera
// (above and in front, a little to the right), unit.
inline const Vec3 kDefaultViewTowards = glm::normalize(Vec3(0.30, 0.39, 0.87));
// Irradiance (W/m^2 per band) of the default sun, and at the model's centre of
// a point light given without an intensity: pi, so that a white diffuse
// surface facing the light has radiance 1 (an image exposed at 0 stops).
inline constexpr double kDefaultIrradiance = kPi;
// The default camera's vertical field of view (radians) and aspect ratio.
inline constexpr double kDefaultYfov = 0.6;
inline constexpr double kDefaultAspect = 4.0 / 3.0;
// The floor's half side in bounding radii of the model: the whole shadow
// falls on it for suns at least 27 degrees above the horizon.
inline constexpr double kFloorHalfSize = 5.0;
// The floor's diffuse albedo.
inline constexpr double kFloorAlbedo = 0.8;
// The margin of the fog's box, in its diagonals.
inline constexpr double kFogMargin = 0.01;

// A sun asked for: the direction towards it (any length but zero) and its
// illuminance (lux, or W/m^2 with radiometric light units; default
// kDefaultIrradiance).
struct FRUSTRA_API SunRequest {
  Vec3 towards{0.0, 1.0, 0.0};
  std::optional<double> illuminance;
};

// A point light asked for: its position and intensity (cd, or W/sr with
// radiometric light units; default: kDefaultIrradiance at the model's centre).
struct FRUSTRA_API PointRequest {
  Vec3 position{0.0};
  std::optional<double> intensity;
};

// The number of directional lights an environment map becomes by default.
inline constexpr int kDefaultEnvironmentLights = 64;

struct FRUSTRA_API StagingOptions {
  std::vector<SunRequest> suns;
  std::vector<PointRequest> points;
  // An environment map (OpenEXR or Radiance HDR, environment.h) to light the
  // scene by median cut into this many suns, and to be seen behind it.
  std::string environment;
  int environment_lights = kDefaultEnvironmentLights;
  LightUnits light_units = LightUnits::Photometric;  // how the requests' numbers are read
  bool floor = false;
  std::optional<Vec3> look_from, look_at;
  std::optional<double> yfov;  // radians, for the staged camera
  // A medium to fill the air with (sigma_s, sigma_a >= 0 and finite, |g| < 1).
  std::optional<Medium> fog;
};

struct FRUSTRA_API Staging {
  std::vector<std::string> notes;    // what was added and why, one line each
  bool default_light_added = false;  // the file had no light and none was asked for
  bool camera_added = false;         // the staged camera is the scene's first
};

// Adds to `scene` (a loaded scene) what `options` ask for and what it lacks by
// the rules above, and finalises it. Throws SceneError for a request that
// cannot be met (a zero sun direction, a look-from point equal to the look-at
// point, a number that is not finite, a black environment map, fog with a
// negative coefficient or |g| >= 1) and IoError
// for an environment map that cannot be read.
FRUSTRA_API Staging stage_scene(Scene& scene, const StagingOptions& options);

// The model's bounds: every triangle's vertices (empty for a scene without
// triangles).
FRUSTRA_API Bounds3 model_bounds(const Scene& scene);

}  // namespace frustra

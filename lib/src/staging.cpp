#include "frustra/staging.h"

#include "frustra/environment.h"
#include "frustra/errors.h"
#include "frustra/image_io.h"
#include "text.h"

#include <cmath>
#include <sstream>

namespace frustra {
namespace {

std::string point_text(const Vec3& p) {
  std::ostringstream os;
  os.precision(4);
  os << "(" << p.x << ", " << p.y << ", " << p.z << ")";
  return os.str();
}

bool finite(const Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// The scene's model as staging sees it: a bounding sphere (a unit one at the
// origin for a scene without triangles).
struct Model {
  Bounds3 bounds;
  Vec3 centre{0.0};
  double radius = 1.0;
};

class Stager {
 public:
  Stager(Scene& scene, const StagingOptions& options) : scene_(scene), options_(options) {
    model_.bounds = model_bounds(scene);
    if (!model_.bounds.empty()) {
      model_.centre = model_.bounds.centre();
      model_.radius = 0.5 * glm::length(model_.bounds.hi - model_.bounds.lo);
    } else {
      out_.notes.push_back("the scene has no triangles: it is staged as if it held a unit sphere at the origin");
    }
    // Light numbers as the file's are read: photometric ones at glTF's 683 lm/W.
    to_watts_ = options.light_units == LightUnits::Photometric ? 1.0 / kLumensPerWatt : 1.0;
  }

  Staging run() {
    file_lights_ = scene_.lights.size();
    const bool had_lights = file_lights_ > 0;
    for (std::size_t i = 0; i < options_.suns.size(); ++i)
      add_sun(options_.suns[i], "sun " + std::to_string(i + 1), "added");
    for (std::size_t i = 0; i < options_.points.size(); ++i) add_point(options_.points[i], i + 1);
    if (!options_.environment.empty()) add_environment();
    if (scene_.lights.empty()) {
      out_.default_light_added = true;
      add_sun({kDefaultSunTowards, std::nullopt}, "default sun", "the scene has no light: added");
    } else if (had_lights && scene_.lights.size() > file_lights_) {
      out_.notes.push_back("the lights asked for shine beside the file's own " + std::to_string(file_lights_));
    }
    if (scene_.cameras.empty() || options_.look_from || options_.look_at) add_camera();
    if (options_.floor) add_floor();
    if (options_.fog) add_fog(*options_.fog);
    scene_.finalise();
    return std::move(out_);
  }

 private:
  void add_fog(const Medium& m) {
    for (int c = 0; c < 3; ++c)
      if (!(m.sigma_s[c] >= 0.0 && std::isfinite(m.sigma_s[c]) && m.sigma_a[c] >= 0.0 && std::isfinite(m.sigma_a[c])))
        throw SceneError(scene_.source + ": fog: the scattering and absorption coefficients must be finite numbers "
                                         ">= 0 (1/m)");
    if (!(std::abs(m.g) < 1.0)) throw SceneError(scene_.source + ": fog: the anisotropy g must lie in (-1, 1)");
    Bounds3 box = model_bounds(scene_);
    if (box.empty()) box.extend(model_.centre);
    for (const Light& l : scene_.lights)
      if (l.kind != LightKind::Directional) box.extend(l.position);
    for (const Camera& c : scene_.cameras) box.extend(c.position);
    // A margin, so that a camera or light at the box's edge is inside it.
    const Vec3 margin = Vec3(kFogMargin * glm::length(box.hi - box.lo));
    box.lo -= margin;
    box.hi += margin;
    scene_.fog = Fog{m, box};
    out_.notes.push_back("fog (scattering " + short_number(m.sigma_s.x) + "/m, absorption " +
                         short_number(m.sigma_a.x) + "/m, g " + short_number(m.g) + ") fills the box from " +
                         point_text(box.lo) + " to " + point_text(box.hi) +
                         ": the model, its point and spot lights and its cameras");
  }

  std::string light_units(bool intensity) const {
    if (options_.light_units == LightUnits::Photometric) return intensity ? " cd" : " lux";
    return intensity ? " W/sr" : " W/m^2";
  }

  void add_sun(const SunRequest& r, const std::string& name, const std::string& verb) {
    const double length = glm::length(r.towards);
    if (!finite(r.towards) || !(length > 0.0) || !std::isfinite(length))
      throw SceneError(name + ": the direction towards the sun must be finite and not zero (it is " +
                       point_text(r.towards) + ")");
    const double watts = r.illuminance ? *r.illuminance * to_watts_ : kDefaultIrradiance;
    if (!(watts >= 0.0) || !std::isfinite(watts))
      throw SceneError(name + ": the illuminance must be a finite number >= 0");
    Light l;
    l.name = name;
    l.kind = LightKind::Directional;
    l.direction = -r.towards / length;
    l.intensity = Spectrum(watts);
    scene_.lights.push_back(l);
    out_.notes.push_back(verb + " '" + name + "', a sun shining from " + point_text(-l.direction) + " at " +
                         short_number(watts / to_watts_) + light_units(false) +
                         (r.illuminance ? "" : " (a white surface facing it has radiance 1)"));
  }

  void add_point(const PointRequest& r, std::size_t index) {
    const std::string name = "point " + std::to_string(index);
    if (!finite(r.position)) throw SceneError(name + ": its position must be finite");
    double watts;
    if (r.intensity) {
      watts = *r.intensity * to_watts_;
      if (!(watts >= 0.0) || !std::isfinite(watts))
        throw SceneError(name + ": the intensity must be a finite number >= 0");
    } else {
      // E = I / d^2 at the model's centre (or at one bounding radius, from the centre).
      const double d = glm::length(r.position - model_.centre);
      const double distance = d > 0.0 ? d : model_.radius;
      watts = kDefaultIrradiance * distance * distance;
    }
    Light l;
    l.name = name;
    l.kind = LightKind::Point;
    l.position = r.position;
    l.intensity = Spectrum(watts);
    scene_.lights.push_back(l);
    out_.notes.push_back("added '" + name + "', a point light at " + point_text(r.position) + " of " +
                         short_number(watts / to_watts_) + light_units(true) +
                         (r.intensity ? "" : " (a white surface at the model's centre facing it has radiance 1)"));
  }

  void add_environment() {
    if (options_.environment_lights < 1) throw SceneError("the number of environment lights must be at least 1");
    auto map = std::make_shared<const EnvironmentMap>(read_hdr_image(options_.environment), options_.environment);
    const std::vector<Light> lights = map->median_cut(options_.environment_lights);
    if (lights.empty()) throw SceneError(options_.environment + ": the environment map is black: it lights nothing");
    Spectrum total(0.0);
    for (const Light& l : lights) total += l.intensity;
    scene_.lights.insert(scene_.lights.end(), lights.begin(), lights.end());
    scene_.environment = map;
    out_.notes.push_back("added " + std::to_string(lights.size()) + " suns ('env 1' to 'env " +
                         std::to_string(lights.size()) + "') cut from the environment map " + options_.environment +
                         " (" + std::to_string(map->width()) + "x" + std::to_string(map->height()) +
                         "), carrying " + short_number(sum(total) / 3.0) +
                         " W/m^2 per band in all; the camera sees the map behind the scene");
  }

  void add_camera() {
    const double yfov = options_.yfov.value_or(kDefaultYfov);
    if (!(yfov > 0.0 && yfov < kPi)) throw SceneError("the camera's field of view must lie in (0, 180) degrees");
    const Vec3 target = options_.look_at.value_or(model_.centre);
    if (!finite(target)) throw SceneError("the look-at point must be finite");
    Vec3 eye;
    if (options_.look_from) {
      eye = *options_.look_from;
      if (!finite(eye)) throw SceneError("the look-from point must be finite");
    } else {
      // Far enough that the bounding sphere, seen from the target's side,
      // fills the view's height with a margin of a tenth.
      const double distance = glm::length(target - model_.centre) + 1.1 * model_.radius / std::sin(0.5 * yfov);
      eye = target + kDefaultViewTowards * distance;
    }
    if (eye == target) throw SceneError("the look-from point " + point_text(eye) + " is the look-at point");
    const std::string reason = scene_.cameras.empty() ? "the scene has no camera: added" : "added";
    scene_.cameras.insert(scene_.cameras.begin(),
                          Camera::looking_at("staged camera", eye, target, yfov, kDefaultAspect));
    out_.camera_added = true;
    out_.notes.push_back(reason + " 'staged camera' at " + point_text(eye) + " aimed at " + point_text(target) +
                         ", vertical field of view " + short_number(yfov * 180.0 / kPi) + " degrees");
  }

  void add_floor() {
    const double y = model_.bounds.empty() ? 0.0 : model_.bounds.lo.y;
    // Within the coordinates the loader accepts.
    const double reach = std::max(std::abs(model_.centre.x), std::abs(model_.centre.z));
    const double half = std::min(kFloorHalfSize * model_.radius, std::max(kMaxCoordinate - reach, 0.0));
    Material m;
    m.name = "floor";
    m.base_color = Spectrum(kFloorAlbedo);
    const int material = int(scene_.materials.size());
    scene_.materials.push_back(m);
    const double x0 = model_.centre.x - half, x1 = model_.centre.x + half;
    const double z0 = model_.centre.z - half, z1 = model_.centre.z + half;
    // Counter-clockwise seen from above: the front faces +Y.
    const Vec3 a(x0, y, z0), b(x0, y, z1), c(x1, y, z1), d(x1, y, z0);
    scene_.triangles.push_back({{a, b, c}, material});
    scene_.triangles.push_back({{a, c, d}, material});
    out_.notes.push_back("added a floor: a diffuse square (albedo " + short_number(kFloorAlbedo) + ") of side " +
                         short_number(2.0 * half) + " at y = " + short_number(y) + ", the model's lowest point");
  }

  Scene& scene_;
  const StagingOptions& options_;
  Model model_;
  double to_watts_ = 1.0;
  std::size_t file_lights_ = 0;
  Staging out_;
};

}  // namespace

Bounds3 model_bounds(const Scene& scene) {
  Bounds3 b;
  for (const Triangle& t : scene.triangles) b.extend(t.bounds());
  return b;
}

Staging stage_scene(Scene& scene, const StagingOptions& options) { return Stager(scene, options).run(); }

}  // namespace frustra

// libFuzzer target: the whole light pass on a small scene the bytes build on a
// coarse grid: up to ten triangles that are diffuse, mirror, solid glass or
// thin glass (one-sided or not), and a point, spot or directional light that
// may sit on a surface. Checks: the ledger balances to 1e-9 and no number in
// it or in any footprint is NaN or infinite.
#include "frustra/tracer.h"
#include "grid_bytes.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>

namespace {

using namespace frustra;

bool finite(const Spectrum& s) { return std::isfinite(s.x + s.y + s.z); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::GridBytes in{data, size};
  Scene scene;
  const MaterialKind kinds[4] = {MaterialKind::Diffuse, MaterialKind::Mirror, MaterialKind::Glass, MaterialKind::Glass};
  for (int k = 0; k < 8; ++k) {
    Material m;
    m.kind = kinds[k % 4];
    m.thin_walled = k % 4 == 3;
    m.double_sided = k >= 4;
    m.base_color = Spectrum(0.9, 0.5, 0.2);
    m.ior = 1.5;
    scene.materials.push_back(m);
  }
  Light light;
  const int kind = in.next() % 3;
  light.kind = kind == 0 ? LightKind::Point : kind == 1 ? LightKind::Spot : LightKind::Directional;
  light.position = in.point();
  const Vec3 d(in.coord(), in.coord() - 0.25, in.coord());
  light.direction = glm::normalize(d);
  light.intensity = Spectrum(1.0, 2.0, 3.0);
  light.outer_cone = 0.2 + (in.next() % 6) * 0.25;
  light.inner_cone = light.outer_cone * 0.5;
  scene.lights.push_back(light);
  while (scene.triangles.size() < 10 && in.i + 10 <= in.n) {
    Triangle t{{in.point(), in.point(), in.point()}, in.next() % 8};
    if (!collinear(t.v[0], t.v[1], t.v[2])) scene.triangles.push_back(t);
  }
  scene.finalise();
  TraceOptions options;
  options.threads = 1;
  options.max_depth = 12;
  const LightTransport t = trace_lights(scene, options);
  const LedgerEntry e = t.ledger.total();
  for (const Spectrum& s : {e.emitted, e.deposited, e.escaped, e.absorbed, e.culled, e.truncated})
    if (!finite(s)) std::abort();
  if (!(e.rel_imbalance() <= 1e-9)) std::abort();
  for (const Footprint& f : t.footprints)
    if (!finite(f.intensity)) std::abort();
  return 0;
}

// Loads a scene through the installed library and checks its ledger balances.
#include <frustra/gltf_loader.h>
#include <frustra/tracer.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const frustra::Scene scene = frustra::load_gltf(argv[1]);
  const frustra::LightTransport t = frustra::trace_lights(scene);
  const double imbalance = t.ledger.total().rel_imbalance();
  std::printf("consumer: %zu triangles, %zu footprints, imbalance %.3g\n", scene.triangles.size(),
              t.footprints.size(), imbalance);
  return imbalance < 1e-12 && !t.footprints.empty() ? 0 : 1;
}

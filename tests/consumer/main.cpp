// A program of a library user's: loads a scene through the installed library,
// traces its light, renders a small image and writes it, with the public
// headers alone; checks the ledger balances and the image is lit and finite.
#include <frustra/gltf_loader.h>
#include <frustra/image_io.h>
#include <frustra/renderer.h>
#include <frustra/tracer.h>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  const frustra::Scene scene = frustra::load_gltf(argv[1]);
  const frustra::LightTransport t = frustra::trace_lights(scene);
  const double imbalance = t.ledger.total().rel_imbalance();
  const frustra::FootprintIndex index(t.footprints, scene.triangles);
  frustra::RenderOptions options;
  options.width = 32;
  options.spp = 4;
  const frustra::Film film = frustra::render_camera(scene, index, options);
  frustra::write_exr(argv[2], film);
  int lit = 0, finite = 0;
  for (const frustra::Spectrum& p : film.pixels) {
    finite += std::isfinite(p.x + p.y + p.z);
    lit += p.x + p.y + p.z > 0.0;
  }
  std::printf("consumer: %zu triangles, %zu footprints, imbalance %.3g, %d of %zu pixels lit\n",
              scene.triangles.size(), t.footprints.size(), imbalance, lit, film.pixels.size());
  return imbalance < 1e-12 && !t.footprints.empty() && finite == int(film.pixels.size()) && lit > 0 ? 0 : 1;
}

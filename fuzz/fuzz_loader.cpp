// libFuzzer target: the glTF/GLB loader on arbitrary bytes. A malformed file
// must end in a SceneError with a message, never a crash, a hang, a leak or
// another exception (those abort, so libFuzzer reports them).
#include "frustra/errors.h"
#include "frustra/gltf_loader.h"

#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    // External URIs resolve against a directory that does not exist: the
    // target reads no files.
    (void)frustra::load_gltf_from_memory(bytes, "fuzz.gltf", "/nonexistent-frustra-fuzz-dir");
  } catch (const frustra::SceneError& e) {
    if (std::string(e.what()).empty()) std::abort();
  }
  return 0;
}

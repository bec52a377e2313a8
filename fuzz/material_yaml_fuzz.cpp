// Fuzzes the material and garment YAML reader (sim/cloth_material.h; garment presets are
// material YAMLs with a `pattern` key, scenes/garments/). The input is written as
// material.yaml beside a small valid pattern, pattern.obj, so that `pattern: pattern.obj`
// loads a mesh. Only cb::Error may leave LoadMaterialYaml; CheckMaterialYamlText, as the
// snapshot reader calls it, must not throw at all.
//
// Loading a pattern costs tens of ms (assimp fills a 16 MB buffer per OBJ), the YAML alone well
// under 1 ms: inputs that name a pattern go through LoadMaterialYaml only when their hash picks
// them (1 in 16, the same input always the same way), all inputs through CheckMaterialYamlText
// without loading.

#include <cstdint>
#include <functional>
#include <string>

#include "cell/error.h"
#include "fuzz/fuzz_support.h"
#include "sim/cloth_material.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // a 0.2 x 0.1 m strip of two counter-clockwise triangles
  static const std::string kPattern = cb::fuzz::WriteTemp(
      "pattern.obj", "v 0 0 0\nv 0.2 0 0\nv 0.2 0.1 0\nv 0 0.1 0\nf 1 2 3\nf 1 3 4\n");
  (void)kPattern;
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (text.find("pattern") == std::string::npos || std::hash<std::string>{}(text) % 16 == 0) {
    const std::string path = cb::fuzz::WriteTemp("material.yaml", data, size);
    try {
      cb::sim::LoadMaterialYaml(path);
    } catch (const cb::Error&) {
    }
  }
  cb::sim::MaterialYamlOptions o;
  o.load_pattern = false;
  cb::sim::ClothMaterial m;
  cb::sim::CheckMaterialYamlText(text, "fuzz.snap (embedded material)", &m, o);
  return 0;
}

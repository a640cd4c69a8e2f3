// Fuzz target: any bytes handed to the appearance parser (the value a
// receiver will get from a peer) are either refused with a Status or yield
// an appearance whose texture decodes within its limits and whose
// per-vertex texturing is finite and in range; what parses must serialise
// and parse again.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "common/appearance/appearance.h"
#include "common/face/face_geometry.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const mimic::FaceGeometry rest = mimic::BuildFaceGeometry({});
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  auto a = mimic::ParseAppearance(bytes);
  if (!a.ok()) return 0;
  if (!mimic::ValidateAppearance(*a).ok()) std::abort();  // parsed means valid
  if (!mimic::ParseAppearance(mimic::SerializeAppearance(*a)).ok()) std::abort();
  auto t = mimic::MakeFaceTexture(*a, rest.mesh);
  if (!t.ok()) return 0;
  if (t->image.width != a->texture_width || t->image.height != a->texture_height) std::abort();
  if (t->uvw.size() != rest.mesh.vertex_count() || t->offset.size() != t->uvw.size()) std::abort();
  for (size_t i = 0; i < t->uvw.size(); ++i) {
    const float w = t->uvw[i].z();
    if (!t->uvw[i].allFinite() || !t->offset[i].allFinite() || !(w >= 0 && w <= 1)) std::abort();
  }
  return 0;
}

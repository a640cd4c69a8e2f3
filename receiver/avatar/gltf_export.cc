#include "receiver/avatar/gltf_export.h"

#include <cstring>

#include <nlohmann/json.hpp>

#include "common/base/status.h"

namespace mimic {
namespace {

constexpr float kMetresPerMm = 1e-3f;
constexpr int kFloat = 5126, kUint32 = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

Eigen::Vector3f MaterialColour(Material m) {
  switch (m) {
    case Material::kLip: return {0.72f, 0.38f, 0.38f};
    case Material::kBrow: return {0.28f, 0.2f, 0.15f};
    case Material::kSclera: return {0.95f, 0.94f, 0.92f};
    case Material::kIris: return {0.3f, 0.42f, 0.55f};
    case Material::kPupil: return {0.03f, 0.03f, 0.03f};
    case Material::kTeeth: return {0.93f, 0.91f, 0.86f};
    case Material::kMouthInterior: return {0.3f, 0.08f, 0.08f};
    case Material::kHair: return {0.2f, 0.14f, 0.1f};
    default: return {0.87f, 0.7f, 0.6f};  // skin, eyelid
  }
}

class Bin {
 public:
  // Appends vec3 data as a buffer view and accessor; returns the accessor.
  int Vec3(const std::vector<Eigen::Vector3f>& v, float scale, bool bounds, nlohmann::json* doc) {
    const size_t offset = bytes_.size();
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
    for (const auto& p : v) {
      const Eigen::Vector3f q = p * scale;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
      Append(q.data(), 12);
    }
    nlohmann::json acc = {{"bufferView", View(offset, kArrayBuffer, doc)},
                          {"componentType", kFloat},
                          {"count", v.size()},
                          {"type", "VEC3"}};
    if (bounds) {
      acc["min"] = {lo.x(), lo.y(), lo.z()};
      acc["max"] = {hi.x(), hi.y(), hi.z()};
    }
    (*doc)["accessors"].push_back(acc);
    return static_cast<int>((*doc)["accessors"].size()) - 1;
  }
  int Indices(const std::vector<std::array<uint32_t, 3>>& t, nlohmann::json* doc) {
    const size_t offset = bytes_.size();
    for (const auto& tri : t) Append(tri.data(), 12);
    (*doc)["accessors"].push_back({{"bufferView", View(offset, kElementArrayBuffer, doc)},
                                   {"componentType", kUint32},
                                   {"count", 3 * t.size()},
                                   {"type", "SCALAR"}});
    return static_cast<int>((*doc)["accessors"].size()) - 1;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void Append(const void* p, size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  int View(size_t offset, int target, nlohmann::json* doc) {
    (*doc)["bufferViews"].push_back({{"buffer", 0},
                                     {"byteOffset", offset},
                                     {"byteLength", bytes_.size() - offset},
                                     {"target", target}});
    return static_cast<int>((*doc)["bufferViews"].size()) - 1;
  }
  std::string bytes_;
};

void PutU32(std::string* out, uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);  // GLB is little-endian, as this machine
  out->append(b, 4);
}

}  // namespace

std::string HeadGlb(const FaceMesh& rest, const std::vector<DisplacementField>& targets,
                    const std::vector<std::string_view>& names) {
  MIMIC_CHECK(targets.size() == names.size());
  nlohmann::json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "mimic-blendshapes"}};
  Bin bin;
  std::vector<Eigen::Vector3f> colours(rest.vertex_count());
  for (size_t v = 0; v < colours.size(); ++v) colours[v] = MaterialColour(rest.materials[v]);
  nlohmann::json prim;
  prim["attributes"] = {{"POSITION", bin.Vec3(rest.positions, kMetresPerMm, true, &doc)},
                        {"NORMAL", bin.Vec3(rest.normals, 1.f, false, &doc)},
                        {"COLOR_0", bin.Vec3(colours, 1.f, false, &doc)}};
  prim["indices"] = bin.Indices(rest.triangles, &doc);
  prim["material"] = 0;
  prim["targets"] = nlohmann::json::array();
  for (const auto& t : targets) {
    MIMIC_CHECK(t.size() == rest.vertex_count());
    prim["targets"].push_back({{"POSITION", bin.Vec3(t, kMetresPerMm, true, &doc)}});
  }
  std::vector<std::string> target_names(names.begin(), names.end());
  doc["meshes"] = {{{"name", "MimicHead"},
                    {"primitives", {prim}},
                    {"weights", std::vector<float>(targets.size(), 0.f)},
                    {"extras", {{"targetNames", target_names}}}}};
  doc["materials"] = {{{"name", "skin"},
                       {"pbrMetallicRoughness",
                        {{"baseColorFactor", {1, 1, 1, 1}},
                         {"metallicFactor", 0},
                         {"roughnessFactor", 0.8}}}}};
  doc["nodes"] = {{{"name", "MimicHead"}, {"mesh", 0}}};
  doc["scenes"] = {{{"nodes", {0}}}};
  doc["scene"] = 0;
  std::string payload = bin.bytes();
  while (payload.size() % 4) payload.push_back('\0');
  doc["buffers"] = {{{"byteLength", payload.size()}}};
  std::string json = doc.dump();
  while (json.size() % 4) json.push_back(' ');

  std::string out;
  PutU32(&out, 0x46546C67);  // "glTF"
  PutU32(&out, 2);
  PutU32(&out, static_cast<uint32_t>(12 + 8 + json.size() + 8 + payload.size()));
  PutU32(&out, static_cast<uint32_t>(json.size()));
  PutU32(&out, 0x4E4F534A);  // "JSON"
  out += json;
  PutU32(&out, static_cast<uint32_t>(payload.size()));
  PutU32(&out, 0x004E4942);  // "BIN\0"
  out += payload;
  return out;
}

}  // namespace mimic

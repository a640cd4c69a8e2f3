#include "common/render/materials.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <unordered_map>
#include <utility>

namespace mimic {
namespace {

bool IsEyeSurface(Material m) {
  return m == Material::kSclera || m == Material::kIris || m == Material::kPupil;
}

// An undirected edge as one map key.
uint64_t EdgeKey(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) | b;
}

// Breadth-first from `seeds` (hop 0, in the order given) over `neighbours`,
// up to `rows` rows (hops 0 .. rows - 1): each vertex's hop count, -1 where
// not reached, and in `source` (if not null) the seed it was reached from. The bands are
// counted in grid rows so that their width does not depend on the shape the
// mesh happens to be in.
std::vector<int> RowsFrom(const std::vector<std::vector<uint32_t>>& neighbours,
                          const std::vector<uint32_t>& seeds, size_t rows,
                          std::vector<uint32_t>* source) {
  std::vector<int> hops(neighbours.size(), -1);
  std::vector<uint32_t> from(neighbours.size(), 0);
  std::deque<uint32_t> queue;
  for (uint32_t v : seeds) {
    if (hops[v] == 0) continue;
    hops[v] = 0;
    from[v] = v;
    queue.push_back(v);
  }
  while (!queue.empty()) {
    const uint32_t v = queue.front();
    queue.pop_front();
    if (static_cast<size_t>(hops[v]) + 1 >= rows) continue;
    for (uint32_t u : neighbours[v]) {
      if (hops[u] >= 0) continue;
      hops[u] = hops[v] + 1;
      from[u] = from[v];
      queue.push_back(u);
    }
  }
  if (source != nullptr) *source = std::move(from);
  return hops;
}

}  // namespace

const std::array<MaterialLook, static_cast<int>(Material::kCount)>& MaterialLooks() {
  // Skin and lid share a warm medium tone; lips are redder and a little
  // glossier; the mouth interior is nearly black so an open mouth reads as a
  // hole; teeth are off-white, not paper-white.
  static const std::array<MaterialLook, static_cast<int>(Material::kCount)> kLooks = {{
      /*kSkin*/ {{224, 172, 142}, 0.12f, 12.0f},
      /*kLip*/ {{184, 92, 92}, 0.15f, 16.0f},
      /*kBrow*/ {{70, 48, 36}, 0.03f, 6.0f},
      /*kSclera*/ {{236, 232, 226}, 0.60f, 60.0f},
      /*kIris*/ {{78, 112, 150}, 0.60f, 60.0f},
      /*kPupil*/ {{12, 12, 14}, 0.70f, 80.0f},
      /*kTeeth*/ {{238, 232, 212}, 0.35f, 30.0f},
      /*kMouthInterior*/ {{62, 22, 26}, 0.05f, 8.0f},
      /*kEyelid*/ {{214, 162, 134}, 0.10f, 12.0f},
      /*kHair*/ {{58, 40, 30}, 0.08f, 10.0f},
  }};
  return kLooks;
}

Eigen::Vector3f SrgbToLinear(Rgb c) {
  auto channel = [](uint8_t v) {
    const float s = static_cast<float>(v) / 255.0f;
    return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
  };
  return {channel(c.r), channel(c.g), channel(c.b)};
}

std::vector<float> LashLineWeights(const FaceMesh& mesh) {
  const size_t n = mesh.vertex_count();
  std::vector<float> weight(n, 0.0f);
  auto is_lid = [&](uint32_t v) { return mesh.materials[v] == Material::kEyelid; };
  // Count how many triangles use each undirected edge that touches a lid
  // vertex; an edge used once is on the lid's free margin.
  std::unordered_map<uint64_t, int> edge_uses;
  for (const auto& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[e], b = t[(e + 1) % 3];
      if (!is_lid(a) && !is_lid(b)) continue;
      ++edge_uses[EdgeKey(a, b)];
      // A lid vertex sharing a triangle with the eye's surface is at the margin.
      if (is_lid(a) && IsEyeSurface(mesh.materials[b])) weight[a] = 1.0f;
      if (is_lid(b) && IsEyeSurface(mesh.materials[a])) weight[b] = 1.0f;
    }
  }
  for (const auto& [k, uses] : edge_uses) {
    if (uses != 1) continue;
    const uint32_t a = static_cast<uint32_t>(k >> 32), b = static_cast<uint32_t>(k);
    if (is_lid(a)) weight[a] = 1.0f;
    if (is_lid(b)) weight[b] = 1.0f;
  }
  return weight;
}

std::vector<float> LashBandWeights(const FaceMesh& mesh) {
  const size_t n = mesh.vertex_count();
  const std::vector<float> margin = LashLineWeights(mesh);
  auto is_lid = [&](uint32_t v) { return mesh.materials[v] == Material::kEyelid; };
  std::vector<std::vector<uint32_t>> lid_neighbours(n);
  for (const auto& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[e], b = t[(e + 1) % 3];
      if (is_lid(a) && is_lid(b)) {
        lid_neighbours[a].push_back(b);
        lid_neighbours[b].push_back(a);
      }
    }
  }
  // A margin vertex is on the upper lid when its lid neighbours off the
  // margin lie above it (+y up in the head frame; a closed upper lid has
  // turned, but its skin still lies above its margin). Lid skin behind the
  // margin belongs to the lid its nearest margin vertex is on.
  std::vector<bool> upper(n, false);
  std::vector<uint32_t> seeds;
  for (uint32_t v = 0; v < n; ++v) {
    if (margin[v] == 0.0f) continue;
    float above = 0.0f;
    for (uint32_t u : lid_neighbours[v]) {
      if (margin[u] == 0.0f) above += mesh.positions[u].y() - mesh.positions[v].y();
    }
    upper[v] = above > 0.0f;
    seeds.push_back(v);
  }
  std::vector<uint32_t> source;
  const std::vector<int> hops = RowsFrom(
      lid_neighbours, seeds, std::max(kUpperLashProfile.size(), kLowerLashProfile.size()), &source);
  std::vector<float> weight(n, 0.0f);
  for (size_t v = 0; v < n; ++v) {
    if (hops[v] < 0) continue;
    const size_t h = static_cast<size_t>(hops[v]);
    const bool on_upper = upper[source[v]];
    if (on_upper && h < kUpperLashProfile.size()) weight[v] = kUpperLashProfile[h];
    if (!on_upper && h < kLowerLashProfile.size()) weight[v] = kLowerLashProfile[h];
  }
  return weight;
}

std::vector<float> FissureBandWeights(const FaceMesh& mesh) {
  const size_t n = mesh.vertex_count();
  std::vector<float> weight(n, 0.0f);
  if (mesh.paint.size() != n) return weight;
  // Only head-grid vertices carry real paint fields; the teeth, eyes and
  // mouth bag are "outside everything" (-100), far beyond the reach, so
  // their own edges never count.
  auto near_lips = [&](uint32_t v) {
    return mesh.paint[v].y() > -kFissureReachMm && mesh.materials[v] != Material::kEyelid;
  };
  std::unordered_map<uint64_t, int> edge_uses;
  std::vector<std::vector<uint32_t>> neighbours(n);
  for (const auto& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[e], b = t[(e + 1) % 3];
      if (!near_lips(a) || !near_lips(b)) continue;
      if (++edge_uses[EdgeKey(a, b)] == 1) {
        neighbours[a].push_back(b);
        neighbours[b].push_back(a);
      }
    }
  }
  std::vector<uint32_t> seeds;
  for (const auto& [k, uses] : edge_uses) {
    if (uses != 1) continue;
    seeds.push_back(static_cast<uint32_t>(k >> 32));
    seeds.push_back(static_cast<uint32_t>(k));
  }
  const std::vector<int> hops = RowsFrom(neighbours, seeds, kFissureProfile.size(), nullptr);
  for (size_t v = 0; v < n; ++v) {
    if (hops[v] >= 0) weight[v] = kFissureProfile[static_cast<size_t>(hops[v])];
  }
  return weight;
}

std::vector<SurfaceAttributes> MakeSurfaceAttributes(const FaceMesh& mesh) {
  const std::vector<float> lash = LashBandWeights(mesh);
  const std::vector<float> fissure = FissureBandWeights(mesh);
  const Eigen::Vector3f lash_linear = SrgbToLinear(kLashColour);
  std::vector<SurfaceAttributes> out(mesh.vertex_count());
  const bool painted = mesh.paint.size() == mesh.vertex_count();
  for (size_t i = 0; i < out.size(); ++i) {
    Material m = mesh.materials[i];
    Eigen::Vector4f paint(-100.f, -100.f, -100.f, 0.f);
    if (painted) {
      paint = mesh.paint[i];
      // The shader paints these in from the fields.
      if (m == Material::kBrow || m == Material::kHair ||
          (m == Material::kLip && paint.y() > -100.f)) {
        m = Material::kSkin;
      }
    }
    const MaterialLook& look = static_cast<int>(m) < static_cast<int>(Material::kCount)
                                   ? LookOf(m)
                                   : LookOf(Material::kSkin);
    Eigen::Vector3f albedo = SrgbToLinear(look.albedo);
    const float w = lash[i];
    albedo = (1 - w) * albedo + w * lash_linear;
    out[i] = {{albedo.x(), albedo.y(), albedo.z()},
              look.specular,
              look.shininess,
              {paint.x(), paint.y(), paint.z(), paint.w()},
              fissure[i]};
  }
  return out;
}

}  // namespace mimic

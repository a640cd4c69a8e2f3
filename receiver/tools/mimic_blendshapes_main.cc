// mimic-blendshapes: fits the motor -> blendshape map (ARKit 52 or VRM
// presets) on the face model and prints it: the weight table, each
// control's residual in mm and how much of each shape Mimic can make, as
// markdown (docs/avatars.md is its output) or JSON; or writes the head and
// its ARKit shapes as glTF for the browser viewer (--gltf).
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "common/base/flags.h"
#include "common/base/file.h"
#include "receiver/avatar/blendshape_map.h"
#include "receiver/avatar/gltf_export.h"

namespace mimic {
namespace {

constexpr float kShown = 0.01f;  // weights below this are left out of the table

void PrintMarkdown(const BlendshapeMap& m) {
  std::printf("| control | blendshape weights at full activation | field max (mm) | "
              "residual mean (mm) | residual max (mm) | explained |\n|---|---|---|---|---|---|\n");
  for (int c = 0; c < kNumMuscles; ++c) {
    std::string cell;
    for (int k = 0; k < m.size(); ++k) {
      const float w = m.weights()(k, c);
      if (w < kShown) continue;
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s%s %.2f", cell.empty() ? "" : ", ", m.names()[k].c_str(), w);
      cell += buf;
    }
    const ControlResidual& r = m.residuals()[c];
    std::printf("| %.*s | %s | %.1f | %.2f | %.2f | %.0f %% |\n",
                static_cast<int>(Info(c).name.size()), Info(c).name.data(),
                cell.empty() ? "–" : cell.c_str(), r.field_max_mm, r.mean_mm, r.max_mm,
                100 * r.explained);
  }
  std::printf("\n| shape | shape max (mm) | explained by Mimic's controls |\n|---|---|---|\n");
  for (int k = 0; k < m.size(); ++k) {
    const ShapeReach& r = m.reach()[k];
    std::printf("| %s | %.1f | %.0f %% |\n", m.names()[k].c_str(), r.shape_max_mm,
                100 * r.explained);
  }
}

nlohmann::json ToJson(const BlendshapeMap& m) {
  nlohmann::json j;
  j["names"] = m.names();
  for (int c = 0; c < kNumMuscles; ++c) {
    nlohmann::json row;
    row["control"] = std::string(Info(c).name);
    std::vector<float> w(m.size());
    for (int k = 0; k < m.size(); ++k) w[k] = m.weights()(k, c);
    row["weights"] = w;
    const ControlResidual& r = m.residuals()[c];
    row["field_max_mm"] = r.field_max_mm;
    row["residual_mean_mm"] = r.mean_mm;
    row["residual_max_mm"] = r.max_mm;
    row["explained"] = r.explained;
    j["controls"].push_back(row);
  }
  for (int k = 0; k < m.size(); ++k) {
    j["reach"].push_back({{"shape", m.names()[k]},
                          {"shape_max_mm", m.reach()[k].shape_max_mm},
                          {"explained", m.reach()[k].explained}});
  }
  return j;
}

}  // namespace
}  // namespace mimic

int main(int argc, char** argv) {
  std::string names = "arkit";
  bool json = false;
  std::string gltf;
  mimic::Flags flags("mimic-blendshapes", "[--names arkit|vrm] [--json]",
                     "Fits Mimic's motor vector to a blendshape set on the face model's own\n"
                     "mesh (each control's settled geometry explained by the shapes) and\n"
                     "prints the table, the residuals in mm and each shape's reach.");
  flags.AddString("names", &names, "arkit (the 52 ARKit shapes) or vrm (VRM 0.x presets)", "SET");
  flags.AddBool("json", &json, "print JSON instead of markdown tables");
  flags.AddString("gltf", &gltf,
                  "write the head with the 52 ARKit shapes as morph targets (glTF 2.0 binary) "
                  "instead of printing",
                  "FILE.glb");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    using namespace mimic;
    if (names != "arkit" && names != "vrm") {
      return InvalidArgument("--names must be arkit or vrm, got '" + names + "'");
    }
    const FaceModel model;
    if (!gltf.empty()) {
      const auto& n = ArkitShapeNames();
      MIMIC_RETURN_IF_ERROR(WriteFileAtomic(
          gltf, HeadGlb(model.rest_mesh(), BuildArkitBasis(model.geometry()), {n.begin(), n.end()})));
      return kExitOk;
    }
    const BlendshapeMap m = FitBlendshapeMap(
        model, names == "arkit" ? BlendshapeNames::kArkit : BlendshapeNames::kVrm);
    if (json) {
      std::printf("%s\n", ToJson(m).dump(1).c_str());
    } else {
      PrintMarkdown(m);
    }
    return kExitOk;
  });
}

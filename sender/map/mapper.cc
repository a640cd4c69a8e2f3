#include "sender/map/mapper.h"

#include <algorithm>

namespace mimic {

StatusOr<FaceRegion> ParseFaceRegion(const std::string& name) {
  for (int r = 0; r < kNumFaceRegions; ++r) {
    if (name == FaceRegionName(static_cast<FaceRegion>(r))) return static_cast<FaceRegion>(r);
  }
  return InvalidArgument("unknown face region '" + name +
                         "' (face, left_eye, right_eye, left_brow, right_brow, mouth)");
}

const char* CouplingName(Coupling coupling) {
  return coupling == Coupling::kDecoupled ? "decoupled" : "full_face";
}

std::vector<int> RegionOutputs(FaceRegion region, Coupling coupling) {
  std::vector<int> out;
  if (coupling == Coupling::kFullFace) {
    if (region == FaceRegion::kFace) {
      for (int i = 0; i < kNumMuscles; ++i) out.push_back(i);
    }
    return out;
  }
  Region want;
  Side side = Side::kMidline;
  switch (region) {
    case FaceRegion::kFace: return out;
    case FaceRegion::kLeftEye: want = Region::kEyes; side = Side::kLeft; break;
    case FaceRegion::kRightEye: want = Region::kEyes; side = Side::kRight; break;
    case FaceRegion::kLeftBrow: want = Region::kBrows; side = Side::kLeft; break;
    case FaceRegion::kRightBrow: want = Region::kBrows; side = Side::kRight; break;
    case FaceRegion::kMouth: want = Region::kMouth; break;
    default: return out;
  }
  for (int i = 0; i < kNumMuscles; ++i) {
    const ControlInfo& c = Info(i);
    if (c.region != want) continue;
    // The mouth is one region spanning both sides; eyes and brows split.
    if (want != Region::kMouth && c.side != side) continue;
    out.push_back(i);
  }
  return out;
}

bool IsInterpolatedControl(int control) {
  return (control >= 0 && control < kNumMuscles) || control == kHeadYaw || control == kHeadPitch;
}

StatusOr<Mapper> Mapper::Create(Coupling coupling, std::vector<RegionInterpolator> regions) {
  std::array<bool, kNumControls> driven{};
  std::array<bool, kNumFaceRegions> seen{};
  for (const auto& r : regions) {
    const int ri = static_cast<int>(r.region);
    const std::string name = FaceRegionName(r.region);
    if (ri < 0 || ri >= kNumFaceRegions) return InvalidArgument("mapper: bad region id");
    if (seen[ri]) return InvalidArgument("mapper: two interpolators for region " + name);
    seen[ri] = true;
    if (coupling == Coupling::kFullFace && r.region != FaceRegion::kFace) {
      return InvalidArgument("mapper: full-face coupling takes only the full_face region, got " +
                             name);
    }
    if (!r.rbf.fitted()) return InvalidArgument("mapper: interpolator of " + name + " not fitted");
    if (static_cast<int>(r.outputs.size()) != r.rbf.output_dim()) {
      return InvalidArgument("mapper: " + name + " names " + std::to_string(r.outputs.size()) +
                             " outputs but its interpolator has " +
                             std::to_string(r.rbf.output_dim()));
    }
    for (int o : r.outputs) {
      if (!IsInterpolatedControl(o)) {
        return InvalidArgument("mapper: output index " + std::to_string(o) + " of " + name +
                               " is not a face control (0.." + std::to_string(kNumMuscles - 1) +
                               ") or head yaw/pitch");
      }
      if (driven[o]) {
        return InvalidArgument("mapper: control " + std::string(Info(o).name) +
                               " is driven by two interpolators");
      }
      driven[o] = true;
    }
  }
  Mapper m;
  m.coupling_ = coupling;
  m.regions_ = std::move(regions);
  return m;
}

const RegionInterpolator* Mapper::Find(FaceRegion region) const {
  for (const auto& r : regions_) {
    if (r.region == region) return &r;
  }
  return nullptr;
}

void PoseFromState(const PerceptualState& state, MotorVector* y) {
  const RegionTransform& f = state.face;
  (*y)[kHeadTx] = state.image_width > 0 ? (f.tx - 0.5f * state.image_width) / state.image_width : 0;
  (*y)[kHeadTy] =
      state.image_height > 0 ? (f.ty - 0.5f * state.image_height) / state.image_height : 0;
  (*y)[kHeadScale] = f.scale;
  (*y)[kHeadRoll] = f.roll;
}

Status Mapper::Map(const PerceptualState& state, MotorVector* y) const {
  if (!state.face_found) return Unavailable("mapper: face not found in this frame");
  MotorVector out;
  MIMIC_RETURN_IF_ERROR(MapScores(state.x, &out));
  PoseFromState(state, &out);
  *y = ClampToRange(out);
  return Status::Ok();
}

Status Mapper::MapScores(const std::array<Eigen::VectorXf, kNumFaceRegions>& scores,
                         MotorVector* y) const {
  MotorVector out = NeutralMotorVector();
  std::array<float, kNumControls> buf;
  for (const auto& r : regions_) {
    const Eigen::VectorXf& x = scores[static_cast<int>(r.region)];
    if (x.size() == 0) continue;
    if (x.size() != r.rbf.input_dim()) {
      return InvalidArgument(std::string("mapper: region ") + FaceRegionName(r.region) + " has " +
                             std::to_string(x.size()) + " view scores, profile expects " +
                             std::to_string(r.rbf.input_dim()));
    }
    if (!x.allFinite()) continue;  // a broken measurement leaves the region neutral
    r.rbf.EvaluateUnchecked(x.data(), buf.data());
    for (size_t k = 0; k < r.outputs.size(); ++k) out[r.outputs[k]] = buf[k];
  }
  *y = ClampToRange(out);
  return Status::Ok();
}

}  // namespace mimic

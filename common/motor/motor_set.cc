#include "common/motor/motor_set.h"

#include <cmath>
#include <cstdio>

namespace mimic {
namespace {

constexpr float kPi = 3.14159265358979f;

constexpr std::array<ControlInfo, kNumControls> kTable = {{
    {"jaw_open", kJawOpen, 0, 1, 0, Region::kMouth, Side::kMidline, kJawOpen,
     "rotates the jaw open about the condyle axis"},
    {"zygomatic_major_l", kZygomaticMajorL, 0, 1, 0, Region::kMouth, Side::kLeft,
     kZygomaticMajorR, "pulls the left mouth corner up and back (smile)"},
    {"zygomatic_major_r", kZygomaticMajorR, 0, 1, 0, Region::kMouth, Side::kRight,
     kZygomaticMajorL, "pulls the right mouth corner up and back (smile)"},
    {"depressor_anguli_oris_l", kDepressorAnguliOrisL, 0, 1, 0, Region::kMouth, Side::kLeft,
     kDepressorAnguliOrisR, "pulls the left mouth corner down (frown)"},
    {"depressor_anguli_oris_r", kDepressorAnguliOrisR, 0, 1, 0, Region::kMouth, Side::kRight,
     kDepressorAnguliOrisL, "pulls the right mouth corner down (frown)"},
    {"frontalis_inner_l", kFrontalisInnerL, 0, 1, 0, Region::kBrows, Side::kLeft,
     kFrontalisInnerR, "raises the inner left brow"},
    {"frontalis_inner_r", kFrontalisInnerR, 0, 1, 0, Region::kBrows, Side::kRight,
     kFrontalisInnerL, "raises the inner right brow"},
    {"frontalis_outer_l", kFrontalisOuterL, 0, 1, 0, Region::kBrows, Side::kLeft,
     kFrontalisOuterR, "raises the outer left brow"},
    {"frontalis_outer_r", kFrontalisOuterR, 0, 1, 0, Region::kBrows, Side::kRight,
     kFrontalisOuterL, "raises the outer right brow"},
    {"corrugator_l", kCorrugatorL, 0, 1, 0, Region::kBrows, Side::kLeft, kCorrugatorR,
     "draws the left brow down and in"},
    {"corrugator_r", kCorrugatorR, 0, 1, 0, Region::kBrows, Side::kRight, kCorrugatorL,
     "draws the right brow down and in"},
    {"levator_labii_superioris_l", kLevatorLabiiSuperiorisL, 0, 1, 0, Region::kMouth,
     Side::kLeft, kLevatorLabiiSuperiorisR, "raises the left upper lip"},
    {"levator_labii_superioris_r", kLevatorLabiiSuperiorisR, 0, 1, 0, Region::kMouth,
     Side::kRight, kLevatorLabiiSuperiorisL, "raises the right upper lip"},
    {"levator_labii_alaeque_nasi_l", kLevatorLabiiAlaequeNasiL, 0, 1, 0, Region::kMouth,
     Side::kLeft, kLevatorLabiiAlaequeNasiR, "wrinkles the nose, raising the left upper lip"},
    {"levator_labii_alaeque_nasi_r", kLevatorLabiiAlaequeNasiR, 0, 1, 0, Region::kMouth,
     Side::kRight, kLevatorLabiiAlaequeNasiL, "wrinkles the nose, raising the right upper lip"},
    {"risorius_l", kRisoriusL, 0, 1, 0, Region::kMouth, Side::kLeft, kRisoriusR,
     "stretches the left mouth corner sideways"},
    {"risorius_r", kRisoriusR, 0, 1, 0, Region::kMouth, Side::kRight, kRisoriusL,
     "stretches the right mouth corner sideways"},
    {"orbicularis_oris", kOrbicularisOris, 0, 1, 0, Region::kMouth, Side::kMidline,
     kOrbicularisOris, "sphincter: purses and narrows the lips"},
    {"mentalis", kMentalis, 0, 1, 0, Region::kMouth, Side::kMidline, kMentalis,
     "raises the chin and pushes the lower lip up"},
    {"depressor_labii_inferioris", kDepressorLabiiInferioris, 0, 1, 0, Region::kMouth,
     Side::kMidline, kDepressorLabiiInferioris, "pulls the lower lip down"},
    {"orbicularis_oculi_l", kOrbicularisOculiL, 0, 1, 0, Region::kEyes, Side::kLeft,
     kOrbicularisOculiR, "sphincter: squints the left eye"},
    {"orbicularis_oculi_r", kOrbicularisOculiR, 0, 1, 0, Region::kEyes, Side::kRight,
     kOrbicularisOculiL, "sphincter: squints the right eye"},
    {"upper_eyelid_l", kUpperEyelidL, 0, 1, 0, Region::kEyes, Side::kLeft, kUpperEyelidR,
     "closes the left upper lid (1 = closed)"},
    {"upper_eyelid_r", kUpperEyelidR, 0, 1, 0, Region::kEyes, Side::kRight, kUpperEyelidL,
     "closes the right upper lid (1 = closed)"},
    {"head_tx", kHeadTx, -0.5f, 0.5f, 0, Region::kHead, Side::kMidline, kHeadTx,
     "face centre offset from image centre, fraction of image width"},
    {"head_ty", kHeadTy, -0.5f, 0.5f, 0, Region::kHead, Side::kMidline, kHeadTy,
     "face centre offset from image centre, fraction of image height"},
    {"head_scale", kHeadScale, 0.5f, 2.0f, 1, Region::kHead, Side::kMidline, kHeadScale,
     "face size relative to the calibrated size"},
    {"head_roll", kHeadRoll, -kPi / 4, kPi / 4, 0, Region::kHead, Side::kMidline, kHeadRoll,
     "in-plane rotation, radians, clockwise in the image"},
    {"head_yaw", kHeadYaw, -kPi / 4, kPi / 4, 0, Region::kHead, Side::kMidline, kHeadYaw,
     "turn about the vertical axis, radians, +ve to the subject's left"},
    {"head_pitch", kHeadPitch, -kPi / 4, kPi / 4, 0, Region::kHead, Side::kMidline, kHeadPitch,
     "nod about the ear-to-ear axis, radians, +ve chin down"},
}};

}  // namespace

const char* RegionName(Region region) {
  switch (region) {
    case Region::kBrows: return "brows";
    case Region::kEyes: return "eyes";
    case Region::kMouth: return "mouth";
    case Region::kHead: return "head";
  }
  return "?";
}

const char* SideName(Side side) {
  switch (side) {
    case Side::kMidline: return "midline";
    case Side::kLeft: return "left";
    case Side::kRight: return "right";
  }
  return "?";
}

const std::array<ControlInfo, kNumControls>& Controls() { return kTable; }

std::string MotorSetCanonicalText() {
  std::string text = "mimic-motor-set v" + std::to_string(kMotorSetVersion) + "\n";
  char line[256];
  for (const auto& c : kTable) {
    std::snprintf(line, sizeof(line), "%d %.*s %.6f %.6f %.6f %s %s %d\n", c.index,
                  static_cast<int>(c.name.size()), c.name.data(), c.min, c.max, c.neutral,
                  RegionName(c.region), SideName(c.side), c.mirror);
    text += line;
  }
  return text;
}

uint32_t MotorSetId() {
  static const uint32_t id = [] {
    uint32_t h = 2166136261u;  // FNV-1a, 32 bit
    for (unsigned char ch : MotorSetCanonicalText()) {
      h ^= ch;
      h *= 16777619u;
    }
    return h;
  }();
  return id;
}

std::optional<int> FindControl(std::string_view name) {
  for (const auto& c : kTable) {
    if (c.name == name) return c.index;
  }
  return std::nullopt;
}

MotorVector NeutralMotorVector() {
  MotorVector v;
  for (const auto& c : kTable) v[c.index] = c.neutral;
  return v;
}

MotorVector ClampToRange(const MotorVector& v) {
  MotorVector out;
  for (const auto& c : kTable) {
    const float x = v[c.index];
    out[c.index] = std::isfinite(x) ? std::fmin(std::fmax(x, c.min), c.max) : c.neutral;
  }
  return out;
}

bool IsInRange(const MotorVector& v) {
  for (const auto& c : kTable) {
    const float x = v[c.index];
    if (!std::isfinite(x) || x < c.min || x > c.max) return false;
  }
  return true;
}

MotorVector Mirror(const MotorVector& v) {
  MotorVector out;
  for (const auto& c : kTable) out[c.index] = v[c.mirror];
  out[kHeadTx] = -v[kHeadTx];
  out[kHeadRoll] = -v[kHeadRoll];
  out[kHeadYaw] = -v[kHeadYaw];
  return out;
}

}  // namespace mimic

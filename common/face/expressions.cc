#include "common/face/expressions.h"

#include <initializer_list>
#include <utility>

namespace mimic {
namespace {

MotorVector Make(std::initializer_list<std::pair<int, float>> values) {
  MotorVector y = NeutralMotorVector();
  for (const auto& [index, value] : values) y[index] = value;
  return y;
}

std::vector<Expression> MakeAll() {
  return {
      {"neutral", "relaxed face", NeutralMotorVector()},
      // A broad (Duchenne) smile, FACS AU6+12+10+25: corners up and back,
      // cheeks raised and eyes narrowed by orbicularis oculi, the upper
      // lip lifted and the lips parted so the upper teeth show (jaw 0.35:
      // with 0.25 the user-driven calibration read the smile's lip gap as
      // part of the jaw, docs/face-model.md).
      {"smile", "corners up and back, cheeks raised, eyes narrowed, upper teeth showing",
       Make({{kZygomaticMajorL, 1.f},
             {kZygomaticMajorR, 1.f},
             {kRisoriusL, 0.35f},
             {kRisoriusR, 0.35f},
             {kOrbicularisOculiL, 1.f},
             {kOrbicularisOculiR, 1.f},
             {kLevatorLabiiSuperiorisL, 0.6f},
             {kLevatorLabiiSuperiorisR, 0.6f},
             {kJawOpen, 0.35f}})},
      // FACS AU1+2+26/27: brows raised about 13.6 mm (which wrinkles the
      // forehead), jaw dropped. Frontalis at 0.8 leaves headroom above a
      // surprise (a full lift is 17 mm); the closed-loop calibration's error
      // grows with the true activation (docs/face-model.md, margins). The
      // motor set has no upper-lid raiser (AU5).
      {"surprise", "brows up, forehead wrinkled, jaw dropped",
       Make({{kFrontalisInnerL, 0.8f},
             {kFrontalisInnerR, 0.8f},
             {kFrontalisOuterL, 0.8f},
             {kFrontalisOuterR, 0.8f},
             {kJawOpen, 0.9f}})},
      {"frown", "brows drawn down and together, corners down",
       Make({{kCorrugatorL, 1.f},
             {kCorrugatorR, 1.f},
             {kDepressorAnguliOrisL, 0.6f},
             {kDepressorAnguliOrisR, 0.6f},
             {kOrbicularisOculiL, 0.25f},
             {kOrbicularisOculiR, 0.25f}})},
      {"jaw_open", "mouth open, jaw dropped", Make({{kJawOpen, 1.f}})},
      {"blink_left", "left upper lid closed", Make({{kUpperEyelidL, 1.f}})},
      {"blink_right", "right upper lid closed", Make({{kUpperEyelidR, 1.f}})},
      {"wink", "left eye shut with a one-sided smile",
       Make({{kUpperEyelidL, 1.f},
             {kOrbicularisOculiL, 0.8f},
             {kZygomaticMajorL, 0.7f},
             {kRisoriusL, 0.2f}})},
      {"sad", "inner brows up, corners down, lower lip pushed up",
       Make({{kFrontalisInnerL, 0.9f},
             {kFrontalisInnerR, 0.9f},
             {kCorrugatorL, 0.35f},
             {kCorrugatorR, 0.35f},
             {kDepressorAnguliOrisL, 0.9f},
             {kDepressorAnguliOrisR, 0.9f},
             {kMentalis, 0.5f},
             {kUpperEyelidL, 0.2f},
             {kUpperEyelidR, 0.2f}})},
      {"angry", "brows down and in, eyes narrowed, lips pressed",
       Make({{kCorrugatorL, 1.f},
             {kCorrugatorR, 1.f},
             {kOrbicularisOculiL, 0.6f},
             {kOrbicularisOculiR, 0.6f},
             {kOrbicularisOris, 0.35f},
             {kMentalis, 0.4f},
             {kLevatorLabiiSuperiorisL, 0.2f},
             {kLevatorLabiiSuperiorisR, 0.2f}})},
      {"disgust", "nose wrinkled, upper lip raised",
       Make({{kLevatorLabiiAlaequeNasiL, 1.f},
             {kLevatorLabiiAlaequeNasiR, 1.f},
             {kLevatorLabiiSuperiorisL, 0.7f},
             {kLevatorLabiiSuperiorisR, 0.7f},
             {kCorrugatorL, 0.5f},
             {kCorrugatorR, 0.5f},
             {kOrbicularisOculiL, 0.4f},
             {kOrbicularisOculiR, 0.4f},
             {kDepressorLabiiInferioris, 0.4f}})},
      {"pucker", "lips pursed and pushed forward",
       Make({{kOrbicularisOris, 1.f}, {kMentalis, 0.2f}})},
  };
}

}  // namespace

const std::vector<Expression>& Expressions() {
  static const std::vector<Expression> all = MakeAll();
  return all;
}

std::optional<MotorVector> FindExpression(std::string_view name) {
  for (const auto& e : Expressions()) {
    if (e.name == name) return e.y;
  }
  return std::nullopt;
}

}  // namespace mimic

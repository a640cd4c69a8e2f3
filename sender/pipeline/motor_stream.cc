#include "sender/pipeline/motor_stream.h"

#include <utility>

#include "common/base/status.h"

namespace mimic {

MotorStream::MotorStream(std::unique_ptr<FrameEncoder> encoder, uint32_t frame_interval_us,
                         FaceLossEasingOptions easing)
    : encoder_(std::move(encoder)), frame_interval_us_(frame_interval_us), easing_(easing) {
  MIMIC_CHECK(encoder_ != nullptr);
  MIMIC_CHECK(frame_interval_us_ > 0);
}

MotorStreamStep MotorStream::Push(uint32_t frame_number, Micros capture_time_us,
                                  const std::optional<MotorVector>& mapped,
                                  uint64_t session_generation) {
  MotorStreamStep step;
  const MotorVector y =
      easing_.Next(mapped, static_cast<Micros>(frame_number) * frame_interval_us_);
  if (easing_.lost() != face_lost_) {
    face_lost_ = easing_.lost();
    step.face_change = face_lost_ ? FaceChange::kLost : FaceChange::kFoundAgain;
  }
  step.frame = MotorFrame{frame_number, capture_time_us, y};
  for (FrameStage* stage : stages_) stage->BeforeEncode(&step.frame);
  if (session_generation != session_generation_) {
    session_generation_ = session_generation;
    encoder_->ForceIntra();
    step.forced_intra = true;
  }
  step.bundles = encoder_->Push(step.frame);
  return step;
}

}  // namespace mimic

// TeacherBlendStage: mimic-send --teacher-blend W as a pipeline stage — the
// landmark teacher's per-frame fit blended into the mapper's activations
// (sender/calib/teacher_blend.h has the blend and its cost), on frames with
// a usable face only, before the face-lost easing. A separate target
// (mimic_teacher_blend_stage) so the pipeline itself links no dlib.
//
// Thread-safety: as FrameStage; the observer runs on the blend's own worker
// thread (teacher_blend.h).
#pragma once

#include <memory>
#include <optional>
#include <utility>

#include "common/base/log.h"

#include "sender/calib/teacher_blend.h"
#include "sender/pipeline/frame_stage.h"

namespace mimic {

class TeacherBlendStage final : public FrameStage {
 public:
  // `teacher`: the landmark-taught calibration's (kInvalidArgument without
  // one). Loads the landmark observer (TeacherBlend::Create's errors) and
  // logs that every frame is blended.
  static StatusOr<std::unique_ptr<TeacherBlendStage>> Create(std::optional<LandmarkTeacher> teacher,
                                                             double weight) {
    if (!teacher) {
      return InvalidArgument(
          "--teacher-blend needs the landmark-taught calibration on the input "
          "(no --profile, --segment or --teacher flow)");
    }
    MIMIC_ASSIGN_OR_RETURN(auto blend, TeacherBlend::Create(std::move(*teacher), weight));
    MIMIC_LOG_INFO("blending the landmark teacher's fit into every frame (weight %.2f)", weight);
    return std::make_unique<TeacherBlendStage>(std::move(blend));
  }
  explicit TeacherBlendStage(std::unique_ptr<TeacherBlend> blend) : blend_(std::move(blend)) {}
  void OnMapped(const Frame& frame, const PerceptualState& state, MotorVector* y) override {
    (void)state;
    *y = blend_->Blend(frame.grey, *y);
  }

 private:
  std::unique_ptr<TeacherBlend> blend_;
};

}  // namespace mimic

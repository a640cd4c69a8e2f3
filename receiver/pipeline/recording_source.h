// RecordingSource: a motor recording (common/codec/motor_recording.h)
// replayed as if it arrived live at `speed` times real time, interpolated
// between its frames at their own capture times, as a BundleSource.
//
// Units: times in microseconds; speed in (0, 100].
// Thread-safety: not thread-safe; one owner (the render thread).
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/codec/motor_recording.h"
#include "receiver/pipeline/bundle_source.h"

namespace mimic {

class RecordingSource final : public BundleSource {
 public:
  // The replay's first frame is shown at the first Render, whenever the
  // receiver gets to it. kInvalidArgument for an empty recording or a
  // speed out of range.
  static StatusOr<std::unique_ptr<RecordingSource>> Create(MotorRecording recording, double speed);
  // Reads the recording at `path` (errors name it) and logs what it replays.
  static StatusOr<std::unique_ptr<RecordingSource>> Open(const std::string& path, double speed);

  RenderedFrame Render(Micros now) override;
  bool Finished() const override { return done_; }
  void WaitForData(Micros deadline, const Clock& clock) override;
  Counters counters() const override;
  std::string StatusLine() const override;

  size_t frame_count() const { return rec_.frames.size(); }
  // The person to draw (a serialised appearance, common/appearance), as if
  // it had come with the session at the replay's start (mimic-recv
  // --replay R --profile P).
  void SetAppearance(std::vector<uint8_t> bytes);
  std::optional<ReceivedAppearance> TakeAppearance() override;

 private:
  RecordingSource() = default;

  MotorRecording rec_;
  double speed_ = 1.0;
  Micros start_ = -1;  // the first Render's time
  size_t next_ = 0;
  bool done_ = false;
  std::optional<ReceivedAppearance> appearance_;
};

}  // namespace mimic

#include "receiver/output/fixed_rate_video.h"

#include <utility>

namespace mimic {

FrameSlots::FrameSlots(Micros period_us) : period_(period_us > 0 ? period_us : 1) {}

int64_t FrameSlots::Hold(Micros t) {
  if (!t0_) {
    t0_ = t;
    held_slot_ = 0;
    return 0;
  }
  // Nearest slot, so a render a little before or after its tick (timer
  // jitter) lands in that tick's slot.
  const Micros since = t - *t0_;
  const int64_t slot = since <= 0 ? 0 : (since + period_ / 2) / period_;
  if (slot <= held_slot_) return 0;
  const int64_t fills = slot - held_slot_;
  held_slot_ = slot;
  emitted_ += fills;
  return fills;
}

int64_t FrameSlots::Finish() {
  if (held_slot_ < 0) return 0;
  held_slot_ = -1;
  t0_.reset();
  ++emitted_;
  return 1;
}

StatusOr<std::unique_ptr<FixedRateVideo>> FixedRateVideo::Open(const std::string& path,
                                                               const VideoWriterOptions& options,
                                                               WhenBehind when_behind) {
  MIMIC_ASSIGN_OR_RETURN(std::unique_ptr<VideoWriter> writer, VideoWriter::Open(path, options));
  const Micros period = static_cast<Micros>(1e6 / options.fps + 0.5);
  return std::unique_ptr<FixedRateVideo>(
      new FixedRateVideo(std::move(writer), period, when_behind, path));
}

std::unique_ptr<FixedRateVideo> FixedRateVideo::Create(std::unique_ptr<FrameWriter> writer,
                                                       Micros period_us, WhenBehind when_behind) {
  return std::unique_ptr<FixedRateVideo>(
      new FixedRateVideo(std::move(writer), period_us, when_behind, ""));
}

int64_t FixedRateVideo::frames_repeated() const {
  const FrameWriterThread::Counts c = writer_.counts();
  return c.frames_written - c.images_written;
}

Status FixedRateVideo::Add(RgbImage frame, Micros t) {
  const int64_t fills = slots_.Hold(t);
  if (fills > 0) MIMIC_RETURN_IF_ERROR(writer_.Push({std::move(held_), fills}));
  held_ = std::move(frame);
  return Status::Ok();
}

Status FixedRateVideo::Close() { return writer_.Close({std::move(held_), slots_.Finish()}); }

}  // namespace mimic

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
                                                               const VideoWriterOptions& options) {
  MIMIC_ASSIGN_OR_RETURN(std::unique_ptr<VideoWriter> writer, VideoWriter::Open(path, options));
  const Micros period = static_cast<Micros>(1e6 / options.fps + 0.5);
  return std::unique_ptr<FixedRateVideo>(new FixedRateVideo(std::move(writer), period));
}

Status FixedRateVideo::WriteHeld(int64_t times) {
  for (int64_t i = 0; i < times; ++i) MIMIC_RETURN_IF_ERROR(writer_->Write(held_));
  if (times > 1) repeated_ += times - 1;
  return Status::Ok();
}

Status FixedRateVideo::Add(const RgbImage& frame, Micros t) {
  MIMIC_RETURN_IF_ERROR(WriteHeld(slots_.Hold(t)));
  held_ = frame;
  return Status::Ok();
}

Status FixedRateVideo::Close() {
  MIMIC_RETURN_IF_ERROR(WriteHeld(slots_.Finish()));
  return writer_->Close();
}

}  // namespace mimic

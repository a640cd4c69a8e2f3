#include "receiver/playout/playout_pipeline.h"

#include <algorithm>

namespace mimic {

PlayoutPipeline::PlayoutPipeline(std::unique_ptr<BundleDecoder> decoder, JitterBufferConfig jitter,
                                 PlayoutConfig playout)
    : decoder_(std::move(decoder)), jitter_(jitter), playout_(playout) {
  MIMIC_CHECK(decoder_ != nullptr);
}

bool PlayoutPipeline::PushBundle(EncodedBundle bundle, Micros arrival_us) {
  std::lock_guard<std::mutex> lock(mu_);
  // The trial decode runs only for a bundle far outside the window, so a
  // flood of them costs one decode each, never more.
  const bool far =
      jitter_.OutsideWindow(bundle.first_frame, bundle.frame_count, bundle.frame_interval_us);
  const bool decodes_alone = far && decoder_->DecodesAlone(bundle);
  jitter_.Push(std::move(bundle), arrival_us, decodes_alone);
  return DrainLocked(arrival_us);
}

bool PlayoutPipeline::DrainLocked(Micros now) {
  bool played = false;
  released_.clear();
  jitter_.PopReady(now, &released_);
  for (ReleasedBundle& r : released_) {
    if (r.after_gap) need_intra_ = true;
    if (need_intra_) {
      if (!r.bundle.starts_with_intra) {
        undecodable_ += r.bundle.frame_count;
        continue;
      }
      decoder_->Reset();
    }
    frames_.clear();
    if (!decoder_->Decode(r.bundle, &frames_).ok()) {
      undecodable_ += r.bundle.frame_count;
      need_intra_ = true;
      continue;
    }
    need_intra_ = false;
    for (const MotorFrame& f : frames_) playout_.Push(f);
    played = played || !frames_.empty();
  }
  return played;
}

void PlayoutPipeline::OnSessionEvent(const SessionEvent& event, Micros now) {
  std::lock_guard<std::mutex> lock(mu_);
  switch (event.kind) {
    case SessionEventKind::kConnected:
    case SessionEventKind::kPeerRestarted:
      jitter_.Reset();
      playout_.NewSession();
      decoder_->Reset();
      need_intra_ = true;
      break;
    case SessionEventKind::kPeerLost:
    case SessionEventKind::kClosedByPeer:
      jitter_.Reset();
      playout_.EndSession(now);
      decoder_->Reset();
      need_intra_ = true;
      break;
    default:
      break;
  }
}

RenderedFrame PlayoutPipeline::Render(Micros now) {
  std::lock_guard<std::mutex> lock(mu_);
  DrainLocked(now);
  // kLatest shows each frame on arrival: only the transit base, no allowance.
  // A frame as late as the jitter buffer still takes one (its allowance,
  // and a frame for the wait on the one before) is shown, not concealed.
  if (playout_.mode() == PlayoutMode::kLatest)
    return playout_.Render(now, std::max(jitter_.base_us(), min_offset_),
                           jitter_.delay_us() + jitter_.frame_interval_us());
  // kSmooth interpolates towards the frame after the cursor, due up to one
  // frame interval after the cursor's own (jitter_buffer.h).
  return playout_.Render(now,
                         std::max(jitter_.offset_us() + jitter_.frame_interval_us(), min_offset_));
}

void PlayoutPipeline::set_min_offset_us(Micros offset) {
  std::lock_guard<std::mutex> lock(mu_);
  min_offset_ = offset;
}

Counters PlayoutPipeline::counters() const {
  std::lock_guard<std::mutex> lock(mu_);
  Counters c = jitter_.counters();
  c.frames_undecodable = undecodable_;
  return c;
}

Micros PlayoutPipeline::playout_delay_us() const {
  std::lock_guard<std::mutex> lock(mu_);
  return playout_.mode() == PlayoutMode::kLatest ? 0 : jitter_.delay_us();
}

Micros PlayoutPipeline::transit_base_us() const {
  std::lock_guard<std::mutex> lock(mu_);
  return jitter_.base_us();
}

size_t PlayoutPipeline::buffered_bundles() const {
  std::lock_guard<std::mutex> lock(mu_);
  return jitter_.size();
}

size_t PlayoutPipeline::buffered_frames() const {
  std::lock_guard<std::mutex> lock(mu_);
  return playout_.size();
}

}  // namespace mimic

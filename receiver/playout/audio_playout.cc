#include "receiver/playout/audio_playout.h"

#include <algorithm>

namespace mimic {

StatusOr<std::unique_ptr<AudioPlayout>> AudioPlayout::Create(AudioMode mode,
                                                              AudioPlayoutConfig config) {
  MIMIC_ASSIGN_OR_RETURN(auto decoder, CreateSpeechDecoder(mode));
  return std::unique_ptr<AudioPlayout>(new AudioPlayout(mode, config, std::move(decoder)));
}

AudioPlayout::AudioPlayout(AudioMode mode, AudioPlayoutConfig config,
                           std::unique_ptr<SpeechDecoder> decoder)
    : mode_(mode),
      config_(config),
      decoder_(std::move(decoder)),
      frame_us_(GetAudioModeInfo(mode).frame_us()) {}

void AudioPlayout::Reset() {
  have_base_ = false;
  frames_.clear();
  playing_ = false;
  transits_.clear();
  offset_ = 0;
  auto fresh = CreateSpeechDecoder(mode_);
  if (fresh.ok()) decoder_ = std::move(*fresh);
}

Micros AudioPlayout::CaptureOf(uint64_t frame) const {
  return base_capture_ + static_cast<Micros>(frame - base_frame_) * frame_us_;
}

void AudioPlayout::Push(const EncodedAudio& block, Micros arrival_us) {
  auto frames = UnpackAudioFrames(mode_, block.payload, block.frame_count);
  if (!frames.ok()) {
    ++counters_.audio_blocks_refused;
    return;
  }
  // Unwrap the 32-bit frame number against the last one seen; the base
  // sits 2^32 up so a stream may also step back a little.
  uint64_t first;
  if (!have_base_) {
    first = uint64_t{1} << 32;
    have_base_ = true;
    base_frame_ = first;
    base_capture_ = block.capture_time_us;
  } else {
    const int32_t step = static_cast<int32_t>(block.first_frame - last_wire_frame_);
    first = last_unwrapped_ + step;
  }
  last_wire_frame_ = block.first_frame;
  last_unwrapped_ = first;
  // Far from where the timeline says (a sender that restarted its
  // numbering within the session): start the timeline again there.
  const Micros expected = CaptureOf(first);
  if (std::abs(expected - block.capture_time_us) > 10 * frame_us_) {
    base_frame_ = first;
    base_capture_ = block.capture_time_us;
    frames_.clear();
    playing_ = false;
  }
  transits_.push_back(arrival_us - CaptureOf(first));
  while (transits_.size() > kTransitWindow) transits_.pop_front();
  std::vector<Micros> sorted(transits_.begin(), transits_.end());
  std::sort(sorted.begin(), sorted.end());
  const Micros spread95 = sorted[sorted.size() * 95 / 100] - sorted.front();
  offset_ = sorted.front() + std::max(config_.jitter_us, spread95);
  for (size_t i = 0; i < frames->size(); ++i) {
    const uint64_t n = first + i;
    if (playing_ && n < next_) {
      ++counters_.audio_frames_late;
      continue;
    }
    frames_.emplace(n, std::move((*frames)[i]));
    newest_ = std::max(newest_, n);
  }
  while (frames_.size() > kMaxFrames) frames_.erase(frames_.begin());
  if (!playing_ && !frames_.empty()) {
    playing_ = true;
    next_ = frames_.begin()->first;
  }
}

std::vector<int16_t> AudioPlayout::Pull(Micros now, Micros* first_play_us) {
  std::vector<int16_t> out;
  while (playing_ && CaptureOf(next_) + offset_ <= now) {
    if (out.empty() && first_play_us) *first_play_us = CaptureOf(next_) + offset_;
    auto it = frames_.find(next_);
    std::vector<int16_t> pcm;
    if (it != frames_.end()) {
      auto decoded = decoder_->Decode(it->second);
      if (decoded.ok()) {
        pcm = std::move(*decoded);
        ++counters_.audio_frames_played;
      }
      frames_.erase(it);
    } else if (next_ > newest_ &&
               CaptureOf(next_) - CaptureOf(newest_) > config_.max_conceal_us) {
      playing_ = false;  // the stream stopped: idle until the next block
      frames_.clear();
      break;
    }
    if (pcm.empty()) {
      auto after = frames_.find(next_ + 1);
      pcm = decoder_->Conceal(after != frames_.end() ? std::string_view(after->second)
                                                     : std::string_view());
      ++counters_.audio_frames_concealed;
    }
    out.insert(out.end(), pcm.begin(), pcm.end());
    ++next_;
    // Frames before the one playing are never played.
    while (!frames_.empty() && frames_.begin()->first < next_) frames_.erase(frames_.begin());
  }
  return out;
}

}  // namespace mimic

#include "common/transport/av_mux.h"

#include <algorithm>
#include <cstdint>

namespace mimic {

AvMuxer::AvMuxer(AudioMode mode, Micros audio_packet_us)
    : mode_(mode), packet_us_(std::max<Micros>(audio_packet_us, 1)) {}

Micros AvMuxer::pending_audio_us() const {
  return audio_ ? int64_t{audio_->frame_count} * GetAudioModeInfo(mode_).frame_us() : 0;
}

void AvMuxer::Emit(std::vector<MuxedPacket>* out) {
  if (!face_ && !audio_) return;
  out->push_back({std::move(face_), std::move(audio_)});
  face_.reset();
  audio_.reset();
}

void AvMuxer::AddFace(EncodedBundle bundle, Micros now, std::vector<MuxedPacket>* out) {
  if (face_) Emit(out);
  face_ = std::move(bundle);
  face_since_ = now;
}

void AvMuxer::AddAudio(const EncodedAudio& a, Micros now, std::vector<MuxedPacket>* out) {
  if (audio_) {
    const bool follows = a.first_frame == audio_->first_frame + audio_->frame_count;
    const bool fits = audio_->payload.size() + a.payload.size() <= kMaxAudioBlockBytes &&
                      audio_->frame_count + a.frame_count <= kMaxAudioFramesPerBlock;
    if (follows && fits) {
      audio_->frame_count += a.frame_count;
      audio_->payload += a.payload;  // both packings concatenate (speech_codec.h)
    } else {
      Emit(out);
    }
  }
  if (!audio_) {
    audio_ = a;
    audio_since_ = now;
  }
  if (pending_audio_us() >= packet_us_) Emit(out);
}

void AvMuxer::Poll(Micros now, std::vector<MuxedPacket>* out) {
  if ((face_ && now - face_since_ >= packet_us_ + kFaceSlackUs) ||
      (audio_ && now - audio_since_ >= 2 * packet_us_))
    Emit(out);
}

void AvMuxer::Flush(std::vector<MuxedPacket>* out) { Emit(out); }

void AvMuxer::Reset() {
  face_.reset();
  audio_.reset();
}

Micros AvMuxer::next_deadline() const {
  Micros d = INT64_MAX;
  if (face_) d = std::min(d, face_since_ + packet_us_ + kFaceSlackUs);
  if (audio_) d = std::min(d, audio_since_ + 2 * packet_us_);
  return d;
}

}  // namespace mimic

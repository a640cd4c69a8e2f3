#include "receiver/pipeline/far_appearance.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include "common/appearance/appearance.h"
#include "common/base/log.h"

namespace mimic {

FarAppearance::~FarAppearance() {
  if (pending_.valid()) pending_.wait();
}

FarAppearance::Built FarAppearance::Build(ReceivedAppearance a) {
  const Micros start = SteadyClock::Get().NowMicros();
  Built b;
  StatusOr<Appearance> parsed = ParseAppearance(std::string(a.bytes.begin(), a.bytes.end()));
  if (!parsed.ok()) {
    b.status = parsed.status();
  } else {
    b.face.emplace(parsed->conformation);
    StatusOr<FaceTexture> texture = MakeFaceTexture(*parsed, b.face->rest_mesh());
    if (texture.ok()) {
      b.texture = std::move(*texture);
    } else {
      b.status = texture.status();
      b.face.reset();
    }
  }
  b.source = std::move(a);
  b.build_ms = (SteadyClock::Get().NowMicros() - start) / 1000.0;
  return b;
}

void FarAppearance::WaitForBuild() const {
  if (pending_.valid()) pending_.wait();
}

void FarAppearance::Begin(ReceivedAppearance a) {
  if (pending_.valid()) {
    queued_ = std::move(a);  // after the one being built
    return;
  }
  if (a.bytes.empty() || (showing_ && a.hash == hash_)) {
    // Nothing to build: handled by the next Poll.
    queued_ = std::move(a);
    return;
  }
  pending_ = std::async(std::launch::async, &FarAppearance::Build, std::move(a));
}

StatusOr<std::optional<ReceivedAppearance>> FarAppearance::Poll(Micros now,
                                                                const MotorVector& current,
                                                                FaceModel* face, FrameSink* sink) {
  if (!pending_.valid()) {
    if (!queued_) return std::optional<ReceivedAppearance>();
    ReceivedAppearance next = std::move(*queued_);
    queued_.reset();
    if (next.bytes.empty()) {
      if (showing_) {
        MIMIC_RETURN_IF_ERROR(sink->SetAppearance(FaceTexture{}));
        *face = FaceModel();
        face->Settle(current);
        showing_ = false;
        state_ = "none";
        MIMIC_LOG_INFO("appearance: this sender sends none; the generic face");
      }
      return std::optional<ReceivedAppearance>();
    }
    if (showing_ && next.hash == hash_) return std::optional<ReceivedAppearance>();
    Begin(std::move(next));
    return std::optional<ReceivedAppearance>();
  }
  if (pending_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
    return std::optional<ReceivedAppearance>();
  }
  Built b = pending_.get();
  if (!b.status.ok()) {
    state_ = "refused";
    ++refused_;
    MIMIC_LOG_WARN("appearance: refused the sender's (%zu bytes): %s; the generic face stays",
                   b.source.bytes.size(), b.status.message().c_str());
    return std::optional<ReceivedAppearance>();
  }
  MIMIC_RETURN_IF_ERROR(sink->SetAppearance(b.texture));
  *face = std::move(*b.face);
  face->Settle(current);  // no snap to the rest pose mid-expression
  showing_ = true;
  hash_ = b.source.hash;
  state_ = "receiving";
  bytes_ = b.source.bytes.size();
  from_cache_ = b.source.from_cache;
  session_open_us_ = b.source.session_open_us;
  fade_start_us_ = now;
  ready_ms_ = -1;
  MIMIC_LOG_INFO(
      "appearance: %zu bytes %s %.0f ms after the session opened, their head built in %.0f ms; "
      "showing their face",
      b.source.bytes.size(), b.source.from_cache ? "from the cache" : "received",
      (b.source.complete_us - b.source.session_open_us) / 1000.0, b.build_ms);
  return std::optional<ReceivedAppearance>(std::move(b.source));
}

float FarAppearance::Weight(Micros now) const {
  if (!showing_) return 0;
  return static_cast<float>(
      std::clamp(static_cast<double>(now - fade_start_us_) / kFadeUs, 0.0, 1.0));
}

void FarAppearance::Shown(Micros now) {
  if (!showing_ || ready_ms_ >= 0) return;
  ready_ms_ = (now - session_open_us_) / 1000.0;
  state_ = "shown";
}

void FarAppearance::Fill(ReceiverStats* s) const {
  s->appearance = state_;
  s->appearance_bytes = bytes_;
  s->appearance_from_cache = from_cache_;
  s->appearance_ready_ms = ready_ms_;
  s->appearances_refused = refused_;
}

}  // namespace mimic

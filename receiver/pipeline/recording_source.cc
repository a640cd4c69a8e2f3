#include "receiver/pipeline/recording_source.h"

#include <chrono>
#include <cstdio>
#include <thread>
#include <utility>

#include "common/base/log.h"

namespace mimic {

StatusOr<std::unique_ptr<RecordingSource>> RecordingSource::Create(MotorRecording recording,
                                                                   double speed) {
  if (recording.frames.empty()) return InvalidArgument("recording has no frames");
  if (!(speed > 0 && speed <= 100)) return InvalidArgument("--speed must be in (0, 100]");
  std::unique_ptr<RecordingSource> s(new RecordingSource());
  s->rec_ = std::move(recording);
  s->speed_ = speed;
  return s;
}

StatusOr<std::unique_ptr<RecordingSource>> RecordingSource::Open(const std::string& path,
                                                                 double speed) {
  if (!(speed > 0 && speed <= 100)) return InvalidArgument("--speed must be in (0, 100]");
  MIMIC_ASSIGN_OR_RETURN(MotorRecording rec, ReadMotorRecording(path));
  const double fps = rec.frame_rate_millihz / 1000.0;
  const size_t frames = rec.frames.size();
  auto source = Create(std::move(rec), speed);
  if (!source.ok()) return source.status().WithContext(path);
  MIMIC_LOG_INFO("replaying %s: %zu frames at %.3g fps, speed %.3gx", path.c_str(), frames, fps,
                 speed);
  return source;
}

RenderedFrame RecordingSource::Render(Micros now) {
  // Recording time shown at `now`: frames are at their own capture times.
  if (start_ < 0) start_ = now;
  const Micros t0 = rec_.frames.front().capture_time_us;
  const Micros cursor = t0 + static_cast<Micros>((now - start_) * speed_);
  while (next_ < rec_.frames.size() && rec_.frames[next_].capture_time_us <= cursor) ++next_;
  RenderedFrame f;
  f.state = PlayoutState::kPlaying;
  f.cursor_us = cursor;
  if (next_ == 0) {
    f.motor = rec_.frames.front().motor;
  } else if (next_ >= rec_.frames.size()) {
    f.motor = rec_.frames.back().motor;
    done_ = true;
  } else {
    const MotorFrame& a = rec_.frames[next_ - 1];
    const MotorFrame& b = rec_.frames[next_];
    const double span = static_cast<double>(b.capture_time_us - a.capture_time_us);
    const float w = span > 0 ? static_cast<float>((cursor - a.capture_time_us) / span) : 1.0f;
    f.motor = a.motor + w * (b.motor - a.motor);
    f.frame_a = a.frame_number;
    f.frame_b = b.frame_number;
    f.alpha = w;
  }
  return f;
}

void RecordingSource::WaitForData(Micros deadline, const Clock& clock) {
  const Micros now = clock.NowMicros();
  if (deadline > now) std::this_thread::sleep_for(std::chrono::microseconds(deadline - now));
}

Counters RecordingSource::counters() const {
  Counters c;
  c.frames_received = next_;
  return c;
}

std::string RecordingSource::StatusLine() const {
  char line[128];
  std::snprintf(line, sizeof(line), "replay: frame %zu of %zu", next_, rec_.frames.size());
  return line;
}

void RecordingSource::SetAppearance(std::vector<uint8_t> bytes) {
  ReceivedAppearance a;
  a.hash = HashBlob(bytes);
  a.from_cache = true;
  a.bytes = std::move(bytes);
  appearance_ = std::move(a);
}

std::optional<ReceivedAppearance> RecordingSource::TakeAppearance() {
  std::optional<ReceivedAppearance> out;
  out.swap(appearance_);
  // As if a cache had it when the replay's session opened, now.
  if (out) out->session_open_us = out->complete_us = SteadyClock::Get().NowMicros();
  return out;
}

}  // namespace mimic

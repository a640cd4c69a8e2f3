#include "receiver/pipeline/receiver.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>
#include <utility>

#include "common/base/log.h"
#include "common/face/face_model.h"
#include "receiver/pipeline/far_appearance.h"
#include "receiver/pipeline/render_clock.h"
#include "receiver/pipeline/video_axis.h"
#include "receiver/playout/latency_stats.h"

namespace mimic {
namespace {

// What the far face did: how far the played activations moved, and the
// longest wait for a new frame once playing. A wait counts while it lasts
// (holding or easing in a live session), not only once frames play again:
// a face frozen until the session ends is a gap as long as the freeze. It
// stops counting when the session ends (kIdle, kEnded): no frame is due.
class MotionStats {
 public:
  void Add(const RenderedFrame& f, Micros now) {
    if (f.state == PlayoutState::kIdle || f.state == PlayoutState::kEnded) {
      last_new_ = -1;
      return;
    }
    if (f.state != PlayoutState::kPlaying) {
      if (last_new_ >= 0 && now - last_new_ > max_gap_) {
        max_gap_ = now - last_new_;
        max_gap_at_ = now;
      }
      return;
    }
    if (!any_) {
      lo_ = hi_ = f.motor;
      any_ = true;
    } else {
      lo_ = lo_.cwiseMin(f.motor);
      hi_ = hi_.cwiseMax(f.motor);
    }
    if (f.frame_b != last_frame_ || last_new_ < 0) {
      if (last_new_ >= 0 && now - last_new_ > max_gap_) {
        max_gap_ = now - last_new_;
        max_gap_at_ = now;
      }
      last_new_ = now;
      last_frame_ = f.frame_b;
    }
  }
  // Largest (max − min) of any muscle control over the played frames (head
  // pose left out: a face that only drifts has not moved its muscles).
  double range() const { return any_ ? (hi_ - lo_).head<kNumMuscles>().maxCoeff() : 0.0; }
  Micros max_gap_us() const { return max_gap_; }
  Micros max_gap_at() const { return max_gap_at_; }

 private:
  bool any_ = false;
  MotorVector lo_, hi_;
  uint32_t last_frame_ = 0;
  Micros last_new_ = -1;
  Micros max_gap_ = 0;
  Micros max_gap_at_ = 0;
};

void SleepUntil(Micros deadline, const Clock& clock) {
  const Micros now = clock.NowMicros();
  if (deadline > now) std::this_thread::sleep_for(std::chrono::microseconds(deadline - now));
}

}  // namespace

struct Receiver::Impl {
  BundleSource& source;
  FrameSink& sink;
  const Clock& clock;
  ReceiverOptions options;
  FaceModel face;
  FarAppearance appearance;
  LatencyStats latency;
  LatencyStats render_time;
  MotionStats motion;
  Micros start = 0;
  int64_t rendered = 0;
  uint64_t frames_not_shown = 0;
  double video_start_frame = -1;
  Micros video_start_us = 0;

  Impl(BundleSource& s, FrameSink& k, const Clock& c, ReceiverOptions o)
      : source(s), sink(k), clock(c), options(std::move(o)) {}

  ReceiverStats Stats(Micros now, bool final) const {
    const Counters c = source.counters();
    const LatencyStats transit = source.transit();
    ReceiverStats s;
    s.final = final;
    s.frames_rendered = rendered;
    s.seconds = (now - start) / 1e6;
    s.bytes_received = c.bytes_received;
    s.payload_bytes_received = c.payload_bytes_received;
    s.datagrams_received = c.datagrams_received;
    s.bundles_received = c.bundles_received;
    s.frames_received = c.frames_received;
    s.frames_lost = c.frames_lost;
    s.frames_late = c.frames_late;
    s.frames_duplicate = c.frames_duplicate;
    s.frames_undecodable = c.frames_undecodable;
    s.rejected = c.rejected_total();
    s.sessions_opened = c.sessions_opened;
    s.latency_samples = latency.count();
    s.latency_p50_ms = latency.PercentileMs(50);
    s.latency_p95_ms = latency.PercentileMs(95);
    s.latency_max_ms = latency.PercentileMs(100);
    s.playout = options.playout_name;
    s.transit_base_ms = source.transit_base_us() / 1000.0;
    s.playout_delay_ms = source.playout_delay_us() / 1000.0;
    s.transit_p50_ms = transit.PercentileMs(50);
    s.transit_p95_ms = transit.PercentileMs(95);
    s.render_p50_ms = render_time.PercentileMs(50);
    s.render_p95_ms = render_time.PercentileMs(95);
    s.muscle_range = motion.range();
    s.max_frame_gap_ms = motion.max_gap_us() / 1000.0;
    s.max_frame_gap_at_s = motion.max_gap_us() > 0 ? (motion.max_gap_at() - start) / 1e6 : 0.0;
    s.frames_not_shown = frames_not_shown;
    s.bundles_out_of_window = c.bundles_out_of_window;
    s.hellos_challenged = c.hellos_challenged;
    s.video_start_frame = video_start_frame;
    s.video_start_us = video_start_us;
    appearance.Fill(&s);
    s.appearance_chunks_received = c.appearance_chunks_received;
    s.appearance_transfer_bytes = c.appearance_bytes_received;
    s.appearance_chunks_refused = c.appearance_chunks_refused;
    return s;
  }

  StatusOr<ReceiverStats> Run(const std::atomic<bool>& stop) {
    const ReceiverOptions& o = options;
    start = clock.NowMicros();
    RenderClock pacing(
        o.render_on_arrival ? RenderClock::Mode::kOnArrival : RenderClock::Mode::kFixedRate, start,
        o.fps);
    Micros last_sampled = -1;
    uint32_t last_frame_shown = 0;
    VideoAxis video_axis;
    Micros last_status = start;
    Micros last_stats = start;
    while (!stop.load() && !source.Finished() && !sink.ShouldClose()) {
      Micros now = clock.NowMicros();
      if (o.duration_s > 0 && now - start >= static_cast<Micros>(o.duration_s * 1e6)) break;
      if (now < pacing.NotBefore()) {
        if (o.offline_clock != nullptr) {
          o.offline_clock->Set(pacing.NotBefore());
        } else {
          SleepUntil(pacing.NotBefore(), clock);
        }
        continue;
      }
      if (const auto deadline = pacing.DataDeadline()) {
        source.WaitForData(*deadline, clock);
        now = clock.NowMicros();
      }
      if (std::optional<ReceivedAppearance> a = source.TakeAppearance()) {
        appearance.Begin(std::move(*a));
        if (o.offline_clock != nullptr) appearance.WaitForBuild();
      }
      MIMIC_ASSIGN_OR_RETURN(const std::optional<ReceivedAppearance> shown_first,
                             appearance.Poll(now, face.activations(), &face, &sink));
      if (shown_first && !shown_first->from_cache && o.on_appearance) o.on_appearance(*shown_first);
      const RenderClock::Tick tick = pacing.Begin(now);
      // A replay is sampled at the tick the render stands for, not at the
      // wall clock's now: a video of it is then the same every run,
      // whatever the render's start jitter (a live source plays out now).
      const RenderedFrame frame = source.Render(source.live() ? now : tick.slot_us);
      face.SetActivations(frame.motor);
      face.Step(tick.step_s);
      if (frame.state == PlayoutState::kPlaying && video_start_frame < 0) {
        const double span = static_cast<double>(frame.frame_b) - frame.frame_a;
        video_start_frame = frame.frame_a + double{frame.alpha} * span;
        video_start_us = tick.slot_us;
      }
      CallStatus call = source.call_status();
      std::string call_state = call.text;
      MIMIC_RETURN_IF_ERROR(
          sink.Show({face.mesh(), frame.motor, frame.state, tick.slot_us,
                     video_axis.Place(frame.state, frame.cursor_us, tick.slot_us).value_or(-1),
                     std::move(call_state), std::move(call), appearance.Weight(now)}));
      const Micros shown = clock.NowMicros();
      appearance.Shown(shown);
      motion.Add(frame, shown);
      // One sample per capture time shown: every render in smooth playout
      // (each shows a new interpolated instant), the first render of each
      // frame in latest playout (a repeat shows no new activations).
      if (frame.state == PlayoutState::kPlaying && source.live() &&
          (!o.latest_playout || rendered == 0 || frame.cursor_us != last_sampled)) {
        latency.Add(shown - frame.cursor_us);
        render_time.Add(shown - now);
        // Frames that arrived and were replaced before a render ever showed
        // them have no latency sample; count them so the figure is honest.
        if (o.latest_playout && last_sampled >= 0 && frame.frame_b > last_frame_shown + 1) {
          frames_not_shown += frame.frame_b - last_frame_shown - 1;
        }
        last_sampled = frame.cursor_us;
        last_frame_shown = frame.frame_b;
      }
      if (o.on_frame) o.on_frame(frame, now - start);
      ++rendered;
      if (o.on_stats && shown - last_stats >= o.stats_every_us) {
        last_stats = shown;
        o.on_stats(Stats(shown, false));
      }
      if (shown - last_status >= o.status_every_us) {
        last_status = shown;
        char text[64];
        std::snprintf(text, sizeof(text), " | latency p95 %.1f ms", latency.PercentileMs(95));
        if (o.on_status) o.on_status(source.StatusLine() + text);
      }
    }
    const Micros end = clock.NowMicros();
    ReceiverStats final_stats = Stats(end, true);
    MIMIC_LOG_INFO("rendered %lld frames in %.1f s | %s | latency p50 %.1f ms p95 %.1f ms",
                   static_cast<long long>(rendered), final_stats.seconds,
                   source.counters().Summary().c_str(), latency.PercentileMs(50),
                   latency.PercentileMs(95));
    MIMIC_RETURN_IF_ERROR(source.failure());
    return final_stats;
  }
};

Status Receiver::Validate(const ReceiverOptions& o) {
  if (!(o.fps > 0 && o.fps <= 240)) return InvalidArgument("--fps must be in (0, 240]");
  if (o.render_on_arrival && !o.latest_playout) {
    return InvalidArgument("rendering on arrival needs latest playout");
  }
  if (o.offline_clock != nullptr && o.render_on_arrival) {
    return InvalidArgument("an offline replay renders at a fixed rate, not on arrival");
  }
  return Status::Ok();
}

Receiver::Receiver(BundleSource& source, FrameSink& sink, const Clock& clock,
                   ReceiverOptions options)
    : impl_(std::make_unique<Impl>(source, sink, clock, std::move(options))) {}

Receiver::~Receiver() = default;

StatusOr<ReceiverStats> Receiver::Run(const std::atomic<bool>& stop) { return impl_->Run(stop); }

}  // namespace mimic

// mimic-recv: the receiver. Listens for a sender's activation stream (or
// replays a recording), runs the physically based face and renders it to a
// window, a video file and/or PNG frames. Prints status lines, and on
// request the nearest calibrated expression as JSON lines.
//
// Threads: main (render loop; GLFW wants it) and one Asio io thread that
// owns the socket and pushes bundles into the playout pipeline.
#include <atomic>
#include <chrono>
#include <algorithm>
#include <condition_variable>
#include <csignal>
#include <malloc.h>
#include <cstdio>
#include <mutex>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio/io_context.hpp>

#include "common/base/clock.h"
#include "common/base/file.h"
#include "common/base/flags.h"
#include "common/base/log.h"
#include "common/codec/motor_recording.h"
#include "common/face/face_model.h"
#include "common/render/face_renderer.h"
#include "common/render/png.h"
#include "common/transport/crypto.h"
#include "common/transport/links.h"
#include "receiver/apps/expression_readout.h"
#include "receiver/apps/latency_stats.h"
#include "receiver/output/fixed_rate_video.h"
#include "receiver/playout/motor_bundle_decoder.h"
#include "receiver/playout/playout_pipeline.h"

namespace mimic {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

struct Options {
  std::string listen = "0.0.0.0:5004";
  std::string key;
  std::string replay;
  double speed = 1.0;
  bool window = false;
  std::string out_video;
  std::string out_frames;
  std::string stats_json;
  bool expressions = false;
  double fps = 30.0;
  double duration_s = 0.0;
  bool exit_on_bye = false;
  int64_t width = 640;
  int64_t height = 480;
  // 1: llvmpipe spends about twice as long on a 4x multisampled frame, and
  // a live face at 30 fps needs the time more than the smoother edges.
  int64_t samples = 1;
  std::string name = "mimic-recv";
  std::string playout = "smooth";
};

// Splits "[host:]port" (host may be "[v6]" or a bare v6 literal with ':').
StatusOr<std::pair<std::string, uint16_t>> ParseListen(const std::string& text) {
  std::string host = "0.0.0.0", port = text;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
      host = host.substr(1, host.size() - 2);
    }
  }
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || p < 0 || p > 65535) {
    return InvalidArgument("--listen expects [HOST:]PORT, got '" + text + "'");
  }
  return std::make_pair(host, static_cast<uint16_t>(p));
}

// The frame source the render loop pulls motor vectors from: the network
// playout pipeline, or a recording played on the same playout.
class MotorFeed {
 public:
  virtual ~MotorFeed() = default;
  virtual RenderedFrame Render(Micros now) = 0;
  virtual bool Finished() const = 0;
  virtual std::string StatusLine() const = 0;
  virtual Counters counters() const = 0;
  // Sleeps until new data may change the picture or until `deadline`.
  virtual void WaitForData(Micros deadline, const Clock& clock) = 0;
  // The fastest recent capture → arrival transit and the jitter allowance
  // (0 when not applicable), for the latency breakdown.
  virtual Micros transit_base_us() const { return 0; }
  // Capture → arrival of every bundle's first frame (empty for a replay).
  virtual LatencyStats transit() const { return {}; }
  virtual Micros playout_delay_us() const { return 0; }
};

// Sleeps until `deadline` on `clock` (SteadyClock: steady_clock microseconds).
void SleepUntil(Micros deadline, const Clock& clock) {
  const Micros now = clock.NowMicros();
  if (deadline > now) std::this_thread::sleep_for(std::chrono::microseconds(deadline - now));
}

class NetworkFeed final : public MotorFeed {
 public:
  static StatusOr<std::unique_ptr<NetworkFeed>> Create(const Options& o, const Clock& clock) {
    MIMIC_ASSIGN_OR_RETURN(auto hp, ParseListen(o.listen));
    PlayoutConfig pc;
    pc.mode = o.playout == "latest" ? PlayoutMode::kLatest : PlayoutMode::kSmooth;
    std::unique_ptr<NetworkFeed> f(new NetworkFeed(clock, pc));
    ReceiverLinkOptions lo;
    lo.bind_host = hp.first;
    lo.bind_port = hp.second;
    lo.session.peer_name = o.name;
    if (!o.key.empty()) {
      MIMIC_ASSIGN_OR_RETURN(SessionKey key, DeriveSessionKey(o.key));
      lo.session.key = key;
    }
    MIMIC_ASSIGN_OR_RETURN(f->link_, ReceiverLink::Create(f->io_, lo, clock));
    f->exit_on_bye_ = o.exit_on_bye;
    f->link_->set_bundle_handler([p = f.get()](EncodedBundle&& b, Micros t) {
      const Micros transit = t - b.capture_time_us;
      p->pipeline_.PushBundle(std::move(b), t);
      {
        std::lock_guard<std::mutex> lock(p->wake_mu_);
        p->arrived_ = true;
        p->transit_.Add(transit);
        p->transit_base_ = p->pipeline_.transit_base_us();
        p->playout_delay_ = p->pipeline_.playout_delay_us();
      }
      p->wake_.notify_one();
    });
    f->link_->set_event_handler([p = f.get()](const SessionEvent& e, Micros t) {
      p->pipeline_.OnSessionEvent(e, t);
      MIMIC_LOG_INFO("%s%s%s", SessionEventName(e.kind), e.detail.empty() ? "" : ": ",
                     e.detail.c_str());
      if (e.kind == SessionEventKind::kClosedByPeer) p->peer_left_ = true;
    });
    f->link_->Start();
    const auto snap = f->link_->snapshot();
    MIMIC_LOG_INFO("listening on %s%s", snap.local.ToString().c_str(),
                   o.key.empty() ? "" : " (authenticated, encrypted)");
    f->io_thread_ = std::thread([p = f.get()] { p->io_.run(); });
    return f;
  }

  ~NetworkFeed() override {
    if (!link_) return;  // Create failed before the link existed (e.g. busy port)
    link_->Stop("receiver shutting down");
    // Give the Bye a moment to leave before the loop stops.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    io_.stop();
    if (io_thread_.joinable()) io_thread_.join();
  }

  RenderedFrame Render(Micros now) override {
    link_->SetPlayoutCounters(pipeline_.counters());
    return pipeline_.Render(now);
  }
  bool Finished() const override { return exit_on_bye_ && peer_left_; }
  Counters counters() const override {
    return CombineCounters(link_->snapshot().counters, pipeline_.counters());
  }
  // Render on arrival: the io thread's bundle handler wakes the render loop.
  void WaitForData(Micros deadline, const Clock& clock) override {
    const Micros now = clock.NowMicros();
    std::unique_lock<std::mutex> lock(wake_mu_);
    if (deadline > now) {
      wake_.wait_for(lock, std::chrono::microseconds(deadline - now), [this] { return arrived_; });
    }
    arrived_ = false;
  }
  // As last seen while streaming: a session's end resets the pipeline's.
  Micros transit_base_us() const override {
    std::lock_guard<std::mutex> lock(wake_mu_);
    return transit_base_;
  }
  LatencyStats transit() const override {
    std::lock_guard<std::mutex> lock(wake_mu_);
    return transit_;
  }
  Micros playout_delay_us() const override {
    std::lock_guard<std::mutex> lock(wake_mu_);
    return playout_delay_;
  }
  std::string StatusLine() const override {
    const auto snap = link_->snapshot();
    char line[512];
    std::snprintf(line, sizeof(line), "%s peer %s | %s | playout delay %.0f ms",
                  snap.state == ReceiverSession::State::kOpen ? "connected to" : "waiting;",
                  snap.state == ReceiverSession::State::kOpen ? snap.peer.ToString().c_str() : "-",
                  counters().Summary().c_str(), pipeline_.playout_delay_us() / 1000.0);
    return line;
  }

 private:
  NetworkFeed(const Clock& clock, PlayoutConfig playout)
      : clock_(clock), pipeline_(std::make_unique<MotorBundleDecoder>(), {}, playout) {}

  const Clock& clock_;
  boost::asio::io_context io_;
  std::unique_ptr<ReceiverLink> link_;
  PlayoutPipeline pipeline_;
  std::thread io_thread_;
  bool exit_on_bye_ = false;
  std::atomic<bool> peer_left_{false};
  mutable std::mutex wake_mu_;  // guards the five below
  std::condition_variable wake_;
  bool arrived_ = false;
  LatencyStats transit_;
  Micros transit_base_ = 0;
  Micros playout_delay_ = 0;
};

// A recording replayed through the same playout, as if it arrived live at
// `speed` times real time.
class ReplayFeed final : public MotorFeed {
 public:
  static StatusOr<std::unique_ptr<ReplayFeed>> Create(const Options& o, Micros start) {
    MIMIC_ASSIGN_OR_RETURN(MotorRecording rec, ReadMotorRecording(o.replay));
    if (rec.frames.empty()) return InvalidArgument(o.replay + ": recording has no frames");
    if (!(o.speed > 0 && o.speed <= 100)) return InvalidArgument("--speed must be in (0, 100]");
    std::unique_ptr<ReplayFeed> f(new ReplayFeed());
    f->rec_ = std::move(rec);
    f->speed_ = o.speed;
    f->start_ = start;
    MIMIC_LOG_INFO("replaying %s: %zu frames at %.3g fps, speed %.3gx", o.replay.c_str(),
                   f->rec_.frames.size(), f->rec_.frame_rate_millihz / 1000.0, o.speed);
    return f;
  }
  RenderedFrame Render(Micros now) override {
    // Recording time shown at `now`: frames are at their own capture times.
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
      const auto& a = rec_.frames[next_ - 1];
      const auto& b = rec_.frames[next_];
      const double span = static_cast<double>(b.capture_time_us - a.capture_time_us);
      const float w = span > 0 ? static_cast<float>((cursor - a.capture_time_us) / span) : 1.0f;
      f.motor = a.motor + w * (b.motor - a.motor);
      f.frame_a = a.frame_number;
      f.frame_b = b.frame_number;
      f.alpha = w;
    }
    return f;
  }
  bool Finished() const override { return done_; }
  Counters counters() const override {
    Counters c;
    c.frames_received = next_;
    return c;
  }
  void WaitForData(Micros deadline, const Clock& clock) override { SleepUntil(deadline, clock); }
  std::string StatusLine() const override {
    char line[128];
    std::snprintf(line, sizeof(line), "replay: frame %zu of %zu", next_, rec_.frames.size());
    return line;
  }

 private:
  MotorRecording rec_;
  double speed_ = 1.0;
  Micros start_ = 0;
  size_t next_ = 0;
  bool done_ = false;
};

// Where the end-to-end latency goes, for the stats file.
struct LatencyBreakdown {
  std::string playout;
  Micros transit_base_us = 0;    // fastest capture → arrival (analysis + encode + UDP)
  LatencyStats transit;          // every bundle's capture → arrival
  Micros playout_delay_us = 0;   // jitter allowance added on top (smooth mode)
  const LatencyStats* render = nullptr;  // playout pull → frame presented
  uint64_t frames_not_shown = 0;  // latest playout: replaced before any render
  // The sender's frame number (fractional: interpolated) that the first
  // frame of --out-video shows, to line the video up with the sender's
  // input; -1 without a video.
  double video_start_frame = -1;
};

// What the far face did, for tests and the stats file: how far the played
// activations moved, and the longest wait for a new frame once playing.
class MotionStats {
 public:
  void Add(const RenderedFrame& f, Micros now) {
    if (f.state != PlayoutState::kPlaying) return;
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
  double range() const {
    return any_ ? (hi_ - lo_).head<kNumMuscles>().maxCoeff() : 0.0;
  }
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

// The stats file: rewritten (atomically) once a second while running, with
// "final": false, and once more at exit with "final": true, so a live reader
// (mimic-bitrate --counters FILE --follow) always sees a whole file.
std::string FormatStats(const Counters& c, const LatencyStats& latency,
                        const LatencyBreakdown& parts, const MotionStats& motion,
                        int64_t frames_rendered, double seconds, Micros start, bool final) {
  char buf[3072];
  std::snprintf(buf, sizeof(buf),
                "{\n  \"final\": %s,\n  \"frames_rendered\": %lld,\n  \"seconds\": %.3f,\n"
                "  \"bytes_received\": %llu,\n  \"payload_bytes_received\": %llu,\n"
                "  \"datagrams_received\": %llu,\n  \"bundles_received\": %llu,\n"
                "  \"frames_received\": %llu,\n  \"frames_lost\": %llu,\n"
                "  \"frames_late\": %llu,\n  \"frames_duplicate\": %llu,\n"
                "  \"frames_undecodable\": %llu,\n  \"rejected\": %llu,\n"
                "  \"sessions_opened\": %llu,\n"
                "  \"latency_samples\": %zu,\n  \"latency_p50_ms\": %.3f,\n"
                "  \"latency_p95_ms\": %.3f,\n  \"latency_max_ms\": %.3f,\n"
                "  \"playout\": \"%s\",\n  \"transit_base_ms\": %.3f,\n"
                "  \"playout_delay_ms\": %.3f,\n  \"transit_p50_ms\": %.3f,\n"
                "  \"transit_p95_ms\": %.3f,\n  \"render_p50_ms\": %.3f,\n"
                "  \"render_p95_ms\": %.3f,\n  \"muscle_range\": %.4f,\n"
                "  \"max_frame_gap_ms\": %.3f,\n  \"max_frame_gap_at_s\": %.3f,\n"
                "  \"frames_not_shown\": %llu,\n  \"video_start_frame\": %.3f\n}\n",
                final ? "true" : "false", static_cast<long long>(frames_rendered), seconds,
                static_cast<unsigned long long>(c.bytes_received),
                static_cast<unsigned long long>(c.payload_bytes_received),
                static_cast<unsigned long long>(c.datagrams_received),
                static_cast<unsigned long long>(c.bundles_received),
                static_cast<unsigned long long>(c.frames_received),
                static_cast<unsigned long long>(c.frames_lost),
                static_cast<unsigned long long>(c.frames_late),
                static_cast<unsigned long long>(c.frames_duplicate),
                static_cast<unsigned long long>(c.frames_undecodable),
                static_cast<unsigned long long>(c.rejected_total()),
                static_cast<unsigned long long>(c.sessions_opened), latency.count(),
                latency.PercentileMs(50), latency.PercentileMs(95), latency.PercentileMs(100),
                parts.playout.c_str(), parts.transit_base_us / 1000.0,
                parts.playout_delay_us / 1000.0, parts.transit.PercentileMs(50),
                parts.transit.PercentileMs(95), parts.render->PercentileMs(50),
                parts.render->PercentileMs(95), motion.range(), motion.max_gap_us() / 1000.0,
                motion.max_gap_us() > 0 ? (motion.max_gap_at() - start) / 1e6 : 0.0,
                static_cast<unsigned long long>(parts.frames_not_shown), parts.video_start_frame);
  return buf;
}

// Writes the running stats off the render thread: WriteFileAtomic fsyncs,
// which on a busy disk takes up to seconds, and the face must keep moving
// (a render loop that wrote itself waited 1-2 s for frames in the call
// test). Only the newest text is kept; a failure is logged once.
class StatsWriter {
 public:
  explicit StatsWriter(std::string path) : path_(std::move(path)), thread_([this] { Run(); }) {}
  // Finishes the write in progress (a pending newer text is written too).
  ~StatsWriter() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    cv_.notify_one();
    thread_.join();
  }
  void Post(std::string text) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      pending_ = std::move(text);
      has_pending_ = true;
    }
    cv_.notify_one();
  }

 private:
  void Run() {
    bool warned = false;
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      cv_.wait(lock, [this] { return stop_ || has_pending_; });
      if (!has_pending_) return;
      std::string text = std::move(pending_);
      has_pending_ = false;
      lock.unlock();
      const Status s = WriteFileAtomic(path_, text);
      if (!s.ok() && !warned) {
        MIMIC_LOG_WARN("stats file: %s", s.ToString().c_str());
        warned = true;
      }
      lock.lock();
    }
  }

  const std::string path_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::string pending_;       // guarded by mu_
  bool has_pending_ = false;  // guarded by mu_
  bool stop_ = false;         // guarded by mu_
  std::thread thread_;        // last: starts after the members above exist
};

StatusOr<int> Run(const Options& o) {
  if (!(o.fps > 0 && o.fps <= 240)) return InvalidArgument("--fps must be in (0, 240]");
  if (o.width < 64 || o.height < 64 || o.width > 4096 || o.height > 4096) {
    return InvalidArgument("--size must be between 64x64 and 4096x4096");
  }
  if (o.samples < 1 || o.samples > 16) return InvalidArgument("--samples must be in 1..16");
  if (o.playout != "smooth" && o.playout != "latest") {
    return InvalidArgument("--playout must be smooth or latest, got '" + o.playout + "'");
  }
  if (!o.out_frames.empty()) MIMIC_RETURN_IF_ERROR(MakeDirs(o.out_frames));

  const Clock& clock = SteadyClock::Get();
  RenderOptions ro;
  ro.width = static_cast<int>(o.width);
  ro.height = static_cast<int>(o.height);
  ro.mode = o.window ? DisplayMode::kWindow : DisplayMode::kHeadless;
  ro.title = "Mimic — far face";
  ro.samples = static_cast<int>(o.samples);
  MIMIC_ASSIGN_OR_RETURN(auto renderer, FaceRenderer::Create(ro));

  // The video's time axis is the render clock at --fps: a slot rendering
  // missed repeats the frame before it, so the file lasts as long as the
  // face was shown and stays in step with the sender's input.
  std::unique_ptr<FixedRateVideo> video;
  if (!o.out_video.empty()) {
    MIMIC_ASSIGN_OR_RETURN(video, FixedRateVideo::Open(o.out_video, {.width = ro.width,
                                                                      .height = ro.height,
                                                                      .fps = o.fps}));
  }

  std::unique_ptr<MotorFeed> feed;
  if (!o.replay.empty()) {
    MIMIC_ASSIGN_OR_RETURN(feed, ReplayFeed::Create(o, clock.NowMicros()));
  } else {
    MIMIC_ASSIGN_OR_RETURN(feed, NetworkFeed::Create(o, clock));
  }

  FaceModel face;
  const ExpressionReadout readout;
  LatencyStats latency;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  const Micros period = static_cast<Micros>(1e6 / o.fps);
  // Latest-frame playout renders when a bundle arrives instead of on a
  // fixed tick, so a frame does not wait up to a period for its slot. Files
  // keep the fixed tick: each render fills its tick's slot of the video.
  const bool latest = o.playout == "latest";
  const bool on_arrival = latest && o.replay.empty() && !video && o.out_frames.empty();
  Micros last_sampled = -1;
  uint32_t last_frame_shown = 0;
  uint64_t frames_not_shown = 0;
  double video_start_frame = -1;
  const Micros start = clock.NowMicros();
  Micros next = start;
  Micros last_render = start;
  Micros tick = start;       // the fixed tick the current render stands for
  Micros last_tick = start;
  Micros last_status = start;
  Micros last_stats = start;
  std::optional<StatsWriter> stats_writer;
  if (!o.stats_json.empty()) stats_writer.emplace(o.stats_json);
  int64_t rendered = 0;
  bool started = false;
  int64_t written = 0;
  LatencyStats render_time;
  MotionStats motion;
  while (!g_stop && !feed->Finished() && !renderer->ShouldClose()) {
    Micros now = clock.NowMicros();
    if (o.duration_s > 0 && now - start >= static_cast<Micros>(o.duration_s * 1e6)) break;
    if (on_arrival) {
      // At most four renders a period, so a flood of packets cannot spin
      // the loop; without packets one every two periods keeps concealment
      // and the skin's settling moving. (A tick every period would often
      // fall just before an arrival and make that frame wait.)
      if (rendered > 0 && now < last_render + period / 4) {
        SleepUntil(last_render + period / 4, clock);
        continue;
      }
      if (rendered > 0) feed->WaitForData(last_render + 2 * period, clock);
      now = clock.NowMicros();
    } else {
      if (now < next) {
        SleepUntil(next, clock);
        continue;
      }
      // Fixed rate: a late frame is rendered now for its tick; ticks that
      // passed meanwhile are skipped (the video repeats the frame before),
      // and the schedule keeps its phase.
      tick = next;
      next += period;
      if (next <= now) next += ((now - next) / period + 1) * period;
    }

    const RenderedFrame frame = feed->Render(now);
    face.SetActivations(frame.motor);
    // The physics advances by the time that really passed: since the last
    // render when renders follow arrivals, since the last tick on the fixed
    // tick (one period, or more when ticks were skipped).
    if (on_arrival) {
      face.Step(rendered > 0 ? std::clamp((now - last_render) / 1e6, 0.0, 2.0 / o.fps)
                             : 1.0 / o.fps);
    } else {
      // Whole periods, so an on-time render steps exactly 1 / fps.
      const int64_t ticks = rendered > 0 ? std::max<int64_t>(1, (tick - last_tick) / period) : 1;
      face.Step(static_cast<double>(ticks) / o.fps);
    }
    last_render = now;
    last_tick = tick;
    MIMIC_RETURN_IF_ERROR(renderer->Render(face.mesh(), frame.motor));
    // Files start with the first played frame, so they line up with the
    // sender's input instead of opening with seconds of waiting.
    if (frame.state == PlayoutState::kPlaying && !started) {
      started = true;
      if (video) {
        const double span = static_cast<double>(frame.frame_b) - frame.frame_a;
        video_start_frame = frame.frame_a + double{frame.alpha} * span;
      }
    }
    if (started && (video || !o.out_frames.empty())) {
      MIMIC_ASSIGN_OR_RETURN(RgbImage image, renderer->ReadImage());
      if (video) MIMIC_RETURN_IF_ERROR(video->Add(image, tick));
      if (!o.out_frames.empty()) {
        char name[64];
        std::snprintf(name, sizeof(name), "/face_%06lld.png", static_cast<long long>(written));
        MIMIC_RETURN_IF_ERROR(WritePng(o.out_frames + name, image));
      }
      ++written;
    }
    renderer->Present();
    const Micros shown = clock.NowMicros();
    motion.Add(frame, shown);
    // One sample per capture time shown: every render in smooth playout
    // (each shows a new interpolated instant), the first render of each
    // frame in latest playout (a repeat shows no new activations).
    if (frame.state == PlayoutState::kPlaying && o.replay.empty() &&
        (!latest || rendered == 0 || frame.cursor_us != last_sampled)) {
      latency.Add(shown - frame.cursor_us);
      render_time.Add(shown - now);
      // Frames that arrived and were replaced before a render ever showed
      // them have no latency sample; count them so the figure is honest.
      if (latest && last_sampled >= 0 && frame.frame_b > last_frame_shown + 1) {
        frames_not_shown += frame.frame_b - last_frame_shown - 1;
      }
      last_sampled = frame.cursor_us;
      last_frame_shown = frame.frame_b;
    }
    if (o.expressions) {
      const ExpressionReading r = readout.Read(frame.motor);
      std::printf("{\"t_ms\": %.1f, \"expression\": \"%s\", \"confidence\": %.3f, "
                  "\"state\": \"%s\"}\n",
                  (now - start) / 1000.0, r.name.c_str(), r.confidence,
                  PlayoutStateName(frame.state));
      std::fflush(stdout);
    }
    ++rendered;
    if (stats_writer && shown - last_stats >= 1'000'000) {
      last_stats = shown;
      const LatencyBreakdown now_parts{o.playout, feed->transit_base_us(), feed->transit(),
                                       feed->playout_delay_us(), &render_time, frames_not_shown,
                                       video_start_frame};
      stats_writer->Post(FormatStats(feed->counters(), latency, now_parts, motion, rendered,
                                     (shown - start) / 1e6, start, false));
    }
    if (shown - last_status >= 5'000'000) {
      last_status = shown;
      MIMIC_LOG_INFO("%s | latency p95 %.1f ms", feed->StatusLine().c_str(),
                     latency.PercentileMs(95));
    }
  }
  const double seconds = (clock.NowMicros() - start) / 1e6;
  const Counters final_counters = feed->counters();
  const LatencyBreakdown parts{o.playout, feed->transit_base_us(), feed->transit(),
                               feed->playout_delay_us(), &render_time, frames_not_shown,
                                       video_start_frame};
  feed.reset();  // sends Bye, stops the io thread
  if (video) {
    MIMIC_RETURN_IF_ERROR(video->Close());
    MIMIC_LOG_INFO("wrote %s (%lld frames at %.3g fps, %lld of them repeats of a late render)",
                   o.out_video.c_str(), static_cast<long long>(video->frames_written()), o.fps,
                   static_cast<long long>(video->frames_repeated()));
  }
  MIMIC_LOG_INFO("rendered %lld frames in %.1f s | %s | latency p50 %.1f ms p95 %.1f ms",
                 static_cast<long long>(rendered), seconds, final_counters.Summary().c_str(),
                 latency.PercentileMs(50), latency.PercentileMs(95));
  stats_writer.reset();  // its last running write lands before the final one
  if (!o.stats_json.empty()) {
    MIMIC_RETURN_IF_ERROR(WriteFileAtomic(
        o.stats_json,
        FormatStats(final_counters, latency, parts, motion, rendered, seconds, start, true)));
  }
  return g_stop ? kExitInterrupted : kExitOk;
}

}  // namespace
}  // namespace mimic

int main(int argc, char** argv) {
  // glibc's dynamic mmap threshold lets the renderer's large, short-lived
  // buffers (Mesa/LLVM shader compiles, frame read-back, >= 64 KiB) settle in
  // the main heap, where fragmentation kept ~110 MB resident that was not in
  // use (docs/robustness.md, "Soak"). A fixed threshold returns them to the OS.
  mallopt(M_MMAP_THRESHOLD, 64 << 10);
  mimic::Options o;
  std::string size = "640x480";
  mimic::Flags flags(
      "mimic-recv", "[--listen [HOST:]PORT | --replay FILE] [--window] [--out-video FILE]",
      "The Mimic receiver: takes a sender's stream of muscle activations (or a\n"
      "recording), drives the physically based face and renders it to a window,\n"
      "a video file and/or PNG frames. Ctrl-C stops it cleanly.");
  flags.AddString("listen", &o.listen, "UDP address to listen on ([::]:PORT for IPv6)",
                  "[HOST:]PORT");
  flags.AddString("key", &o.key, "pre-shared passphrase: authenticate and encrypt", "PASS");
  flags.AddString("replay", &o.replay, "play a motor recording instead of listening", "FILE");
  flags.AddDouble("speed", &o.speed, "replay speed, times real time");
  flags.AddBool("window", &o.window, "show the face in a window (needs a display)");
  flags.AddString("out-video", &o.out_video, "write the rendered face to a video at --fps, timed by the render clock (a late "
                  "render repeats the frame before it)",
                  "FILE");
  flags.AddString("out-frames", &o.out_frames, "write every rendered frame as PNG", "DIR");
  flags.AddString("stats-json", &o.stats_json,
                  "write counters and latency to FILE every second and at exit", "FILE");
  flags.AddBool("expressions", &o.expressions,
                "print the nearest expression and confidence as JSON lines");
  flags.AddDouble("fps", &o.fps, "render rate");
  flags.AddString("size", &size, "render size", "WxH");
  // Software GL (llvmpipe) pays about twice the CPU for 4x multisampling,
  // so the live receiver defaults to none; stills (mimic-face) keep 4.
  flags.AddInt("samples", &o.samples, "multisample anti-aliasing samples (1 = off)", "N");
  flags.AddDouble("duration", &o.duration_s, "stop after this many seconds (0 = run until stopped)",
                  "S");
  flags.AddBool("exit-on-bye", &o.exit_on_bye, "exit when the sender ends the session");
  flags.AddString("playout", &o.playout,
                  "smooth (jitter allowance, interpolated at --fps) or latest (each frame shown "
                  "on arrival: lowest latency, for calls)",
                  "MODE");
  flags.AddString("name", &o.name, "name shown to the sender");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    if (std::sscanf(size.c_str(), "%ldx%ld", &o.width, &o.height) != 2) {
      return mimic::InvalidArgument("--size expects WxH, got '" + size + "'");
    }
    return mimic::Run(o);
  });
}

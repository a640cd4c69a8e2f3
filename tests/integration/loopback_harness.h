// Test harness for loopback tests: a sender and a receiver, each on its own
// io thread (as the apps run them), and a capture thread producing a known
// motor trajectory. The receiver is the library's NetworkSource; the
// sender's frames go through the library's MotorStream (the new-session
// intra rule, the encoder) into a SenderLink, as mimic-send's do.
#pragma once

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>
#include <vector>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>

#include "common/base/clock.h"
#include "common/codec/motor_codec.h"
#include "common/transport/links.h"
#include "receiver/pipeline/network_source.h"
#include "receiver/playout/motor_bundle_decoder.h"
#include "sender/pipeline/motor_stream.h"
#include "tests/receiver/playout/raw_test_codec.h"
#include "tests/tools/impairment_relay.h"
#include "tests/tools/raw_frame_encoder.h"

namespace mimic::testing {

inline constexpr uint32_t kFrameIntervalUs = 33'333;
inline constexpr uint32_t kIntraPeriodFrames = 30;  // one intra frame a second
inline constexpr Micros kIntraPeriodUs = kIntraPeriodFrames * kFrameIntervalUs;

// The scripted performance every frame number maps to.
inline MotorVector Truth(uint32_t n) {
  const double t = n * 1e-6 * kFrameIntervalUs;
  MotorVector v = NeutralMotorVector();
  v[kJawOpen] = static_cast<float>(0.5 + 0.4 * std::sin(2 * M_PI * 1.1 * t));
  v[kZygomaticMajorL] = static_cast<float>(0.5 + 0.3 * std::sin(2 * M_PI * 0.7 * t + 1.0));
  v[kUpperEyelidR] = static_cast<float>(0.5 + 0.5 * std::sin(2 * M_PI * 0.4 * t));
  v[kHeadRoll] = static_cast<float>(0.1 * std::sin(2 * M_PI * 0.3 * t));
  return v;
}

class IoThread {
 public:
  IoThread() : work_(boost::asio::make_work_guard(io_)), thread_([this] { io_.run(); }) {}
  ~IoThread() { Stop(); }
  void Stop() {
    if (!thread_.joinable()) return;
    work_.reset();
    io_.stop();
    thread_.join();
  }
  boost::asio::io_context& io() { return io_; }

 private:
  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_;
  std::thread thread_;
};

// An impairment relay on its own io thread, which the test owns as an app
// would; the thread stops before the relay is destroyed.
struct RelayNode {
  IoThread io;
  ImpairmentRelay relay;
  RelayNode(const PeerAddress& receiver, uint64_t seed) : relay(io.io(), receiver, seed) {}
  ~RelayNode() { io.Stop(); }
};

// The receiver's network input as mimic-recv builds it (NetworkSource: the
// link feeding the playout pipeline) on the node's own io thread; `pipe`
// and `link` are the source's, for the tests to render and inspect.
struct ReceiverNode {
  IoThread io;
  std::unique_ptr<NetworkSource> source;
  PlayoutPipeline* pipe = nullptr;
  ReceiverLink* link = nullptr;
  std::vector<SessionEvent> events;  // guarded by events_mu
  std::mutex events_mu;

  // `codec`: decode with the motor codec (else the raw test payload).
  static StatusOr<std::unique_ptr<ReceiverNode>> Start(const std::string& host, uint16_t port,
                                                       SessionConfig config = {},
                                                       bool codec = false,
                                                       PlayoutConfig playout = {}) {
    auto node = std::make_unique<ReceiverNode>();
    NetworkSourceOptions o;
    o.link.bind_host = host;
    o.link.bind_port = port;
    o.link.session = std::move(config);
    o.playout = playout;
    ReceiverNode* n = node.get();
    o.on_event = [n](const SessionEvent& e) {
      std::lock_guard<std::mutex> lock(n->events_mu);
      n->events.push_back(e);
    };
    std::unique_ptr<BundleDecoder> decoder;
    if (codec) {
      decoder = std::make_unique<MotorBundleDecoder>();
    } else {
      decoder = std::make_unique<RawDecoder>();
    }
    MIMIC_ASSIGN_OR_RETURN(node->source, NetworkSource::Create(node->io.io(), std::move(o),
                                                               std::move(decoder),
                                                               SteadyClock::Get()));
    node->pipe = &node->source->pipeline();
    node->link = &node->source->link();
    return node;
  }
  ~ReceiverNode() { io.Stop(); }
  PeerAddress address() const { return link->snapshot().local; }
};

struct SenderNode {
  IoThread io;
  std::unique_ptr<SenderLink> link;
  std::thread capture;
  std::atomic<bool> producing{true};
  std::atomic<bool> running{true};
  std::atomic<uint32_t> frames_made{0};
  // Wall time (SteadyClock) of the last capture tick that woke > 30 ms
  // late: this shared machine stalled the capture thread.
  std::atomic<Micros> last_capture_stall_us{INT64_MIN / 2};
  uint32_t frames_per_bundle = 3;
  std::unique_ptr<MotorStream> stream;  // used by the capture thread only

  static StatusOr<std::unique_ptr<SenderNode>> Start(const PeerAddress& to,
                                                     SessionConfig config = {},
                                                     const std::string& bind = "",
                                                     uint32_t frames_per_bundle = 3,
                                                     bool codec = false) {
    auto node = std::make_unique<SenderNode>();
    node->frames_per_bundle = frames_per_bundle;
    std::unique_ptr<FrameEncoder> encoder;
    if (codec) {
      MotorCodecConfig cc;
      cc.frames_per_bundle = static_cast<int>(frames_per_bundle);
      cc.intra_period_frames = static_cast<int>(kIntraPeriodFrames);
      cc.frame_interval_us = kFrameIntervalUs;
      encoder = std::make_unique<MotorFrameEncoder>(cc);
    } else {
      encoder = std::make_unique<RawFrameEncoder>(frames_per_bundle, kIntraPeriodFrames,
                                                  kFrameIntervalUs);
    }
    node->stream = std::make_unique<MotorStream>(std::move(encoder), kFrameIntervalUs);
    SenderLinkOptions o;
    o.bind_host = !bind.empty() ? bind : (to.is_v6 ? "::" : "0.0.0.0");
    o.receiver = to;
    o.session = std::move(config);
    MIMIC_ASSIGN_OR_RETURN(node->link, SenderLink::Create(node->io.io(), o, SteadyClock::Get()));
    node->link->Start();
    SenderNode* n = node.get();
    n->capture = std::thread([n] { n->CaptureLoop(); });
    return node;
  }
  ~SenderNode() {
    running = false;
    capture.join();
    io.Stop();
  }

  // 30 fps capture, every frame through the MotorStream: bundles of
  // frames_per_bundle frames, an intra frame a second and after a new
  // session. While not producing, frames are made but not sent.
  void CaptureLoop() {
    auto next = std::chrono::steady_clock::now();
    uint32_t n = 0;
    while (running) {
      next += std::chrono::microseconds(kFrameIntervalUs);
      std::this_thread::sleep_until(next);
      if (std::chrono::steady_clock::now() - next > std::chrono::milliseconds(30)) {
        last_capture_stall_us = SteadyClock::Get().NowMicros();
      }
      const uint32_t frame_number = n++;
      frames_made = n;
      if (!producing) continue;
      const MotorStreamStep step =
          stream->Push(frame_number, SteadyClock::Get().NowMicros(), Truth(frame_number),
                       link->snapshot().session_generation);
      for (const EncodedBundle& b : step.bundles) link->PushBundle(b);
    }
  }
};

// Waits up to `timeout` for `pred`, polling every 10 ms.
template <typename Pred>
bool WaitFor(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pred();
}

}  // namespace mimic::testing

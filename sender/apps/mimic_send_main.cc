// mimic-send: the sender. Frames from a camera, a video file or an image
// sequence go through the correlation networks (tracker) and the RBF
// mapper; the resulting muscle activations are encoded and streamed to a
// receiver over UDP. Optionally records the stream, writes an annotated
// video (tracked regions and view scores) and a per-frame CSV of X and Y.
//
// Calibration: with --profile the views and interpolators come from a
// saved profile; otherwise the first --calibrate-seconds of the input with
// the face in view are used to calibrate (user-driven, paper §5; it waits
// for the face, sender_setup.h) before streaming starts, and
// --save-profile keeps the result. --calibrate calibrates live instead
// (model-driven: a window shows each expression to copy with a countdown,
// live_calibration.h); with no --peer/--record/--csv it only writes the
// profile.
//
// Status lines: the session's events as they happen (connected, peer lost,
// closed), "face lost" / "face found again" when tracking changes (while
// it is lost the far face eases to neutral, face_loss_easing.h), and every
// 5 s the frame count, analysis time, bitrate and counters.
//
// Threads: main (capture, analysis, encoding, the --preview window) and one
// Asio io thread that owns the socket; during --calibrate also a capture
// thread.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "common/base/clock.h"
#include "common/base/file.h"
#include "common/base/flags.h"
#include "common/base/log.h"
#include "common/base/progress.h"
#include "common/codec/motor_codec.h"
#include "common/codec/motor_recording.h"
#include "common/transport/crypto.h"
#include "common/transport/links.h"
#include "sender/apps/annotate.h"
#include "sender/apps/peer_spec.h"
#include "sender/apps/sender_setup.h"
#include "sender/calib/teacher_blend.h"
#include "sender/capture/source.h"
#include "sender/map/face_loss_easing.h"

namespace mimic {
namespace {

volatile std::sig_atomic_t g_stop = 0;
// The same request for the live calibration, which polls an atomic
// (lock-free, so safe to store from a signal handler).
std::atomic<bool> g_stop_calibration{false};
void OnSignal(int) {
  g_stop = 1;
  g_stop_calibration.store(true);
}

struct Options {
  SetupOptions setup;
  std::string peer;
  std::string bind = "0.0.0.0:0";
  std::string key;
  int64_t bundle = 1;
  int64_t intra_period = 30;
  std::string record;
  std::string annotated_video;
  std::string csv;
  std::string stats_json;
  bool realtime = true;
  bool loop = false;
  bool preview = false;
  double duration_s = 0;
  int64_t max_frames = 0;
  double linger_s = 0.5;
  double teacher_blend = 0;
  std::string name = "mimic-send";
};

// Writes one CSV row per frame: time, face found, X of every region, Y.
class CsvLog {
 public:
  Status Open(const std::string& path) {
    path_ = path;
    tmp_ = path + ".tmp";
    out_.open(tmp_);
    if (!out_) return IoError(path + ": cannot create");
    out_ << "frame,time_s,face_found,confidence";
    for (int r = 0; r < kNumFaceRegions; ++r) {
      out_ << ",x_" << FaceRegionName(static_cast<FaceRegion>(r));
    }
    for (const auto& c : Controls()) out_ << "," << c.name;
    out_ << "\n";
    return Status::Ok();
  }
  // `media_s`: the frame's time in the input (video time, not processing time).
  void Add(const PerceptualState& s, const MotorVector& y, double media_s) {
    if (!out_.is_open()) return;
    out_ << s.frame_index << "," << media_s << "," << (s.face_found ? 1 : 0) << ","
         << s.confidence;
    for (int r = 0; r < kNumFaceRegions; ++r) {
      out_ << ",";
      for (int i = 0; i < s.x[r].size(); ++i) out_ << (i ? ";" : "") << s.x[r](i);
    }
    for (int i = 0; i < kNumControls; ++i) out_ << "," << y[i];
    out_ << "\n";
  }
  Status Close() {
    if (!out_.is_open()) return Status::Ok();
    out_.close();
    if (!out_) return IoError(path_ + ": write failed");
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) return IoError(path_ + ": rename failed");
    return Status::Ok();
  }

 private:
  std::string path_, tmp_;
  std::ofstream out_;
};

StatusOr<int> Run(const Options& options) {
  Options o = options;
  MIMIC_RETURN_IF_ERROR(ResolveInput(&o.setup));
  const bool calibrate_only = o.setup.live_calibration && o.peer.empty() && o.record.empty() &&
                              o.csv.empty() && o.annotated_video.empty();
  if (calibrate_only && o.setup.save_profile.empty()) {
    return InvalidArgument("--calibrate needs --save-profile FILE (or --peer to stream with it)");
  }
  if (o.setup.live_calibration && std::getenv("DISPLAY") == nullptr) {
    return Unavailable("--calibrate shows the expressions in a window and needs a display "
                       "(DISPLAY is not set)");
  }
  if (o.bundle < 1 || o.bundle > 30) return InvalidArgument("--bundle must be 1..30");
  if (o.intra_period < 1 || o.intra_period > 3600) {
    return InvalidArgument("--intra-period must be 1..3600 frames");
  }
  if (o.peer.empty() && o.record.empty() && o.csv.empty() && o.annotated_video.empty() &&
      o.setup.save_profile.empty()) {
    return InvalidArgument("nothing to do: give --peer, --record, --csv, --annotated-video or "
                           "--save-profile");
  }
  // Qt's window backend aborts the process without a display; say so first.
  if (o.preview && std::getenv("DISPLAY") == nullptr && std::getenv("WAYLAND_DISPLAY") == nullptr) {
    return Unavailable("--preview needs a display (DISPLAY is not set)");
  }
  const Clock& clock = SteadyClock::Get();

  // The network side comes up first so a bad peer or a busy port fails
  // before minutes of calibration.
  boost::asio::io_context io;
  std::unique_ptr<SenderLink> link;
  if (!o.peer.empty()) {
    MIMIC_ASSIGN_OR_RETURN(PeerAddress peer, ResolvePeer(o.peer));
    SenderLinkOptions lo;
    lo.receiver = peer;
    lo.bind_host = peer.is_v6 ? "::" : "0.0.0.0";
    lo.session.peer_name = o.name;
    if (!o.key.empty()) {
      MIMIC_ASSIGN_OR_RETURN(SessionKey key, DeriveSessionKey(o.key));
      lo.session.key = key;
    }
    MIMIC_ASSIGN_OR_RETURN(link, SenderLink::Create(io, lo, clock));
    link->set_event_handler([](const SessionEvent& e) {
      MIMIC_LOG_INFO("%s%s%s", SessionEventName(e.kind), e.detail.empty() ? "" : ": ",
                     e.detail.c_str());
    });
  }

  if (o.setup.live_calibration) {
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
  }
  StatusOr<SenderSetup> prepared = PrepareSender(o.setup, &g_stop_calibration);
  if (!prepared.ok() && g_stop_calibration.load()) {
    // Ctrl-C during --calibrate: the usual error line, the interrupted code.
    std::fprintf(stderr, "mimic-send: error: %s\n", prepared.status().message().c_str());
    return kExitInterrupted;
  }
  if (!prepared.ok()) return prepared.status();
  SenderSetup setup = std::move(*prepared);
  if (calibrate_only) return kExitOk;
  std::unique_ptr<TeacherBlend> blend;
  if (o.teacher_blend > 0) {
    if (!setup.teacher) {
      return InvalidArgument("--teacher-blend needs the landmark-taught calibration on the input "
                             "(no --profile, --segment or --teacher flow)");
    }
    MIMIC_ASSIGN_OR_RETURN(blend, TeacherBlend::Create(std::move(*setup.teacher), o.teacher_blend));
    MIMIC_LOG_INFO("blending the landmark teacher's fit into every frame (weight %.2f)",
                   o.teacher_blend);
  }
  const double fps = setup.source->info().fps > 0 ? setup.source->info().fps : 30.0;

  MotorCodecConfig codec;
  codec.frames_per_bundle = static_cast<int>(o.bundle);
  codec.intra_period_frames = static_cast<int>(o.intra_period);
  codec.frame_interval_us = static_cast<uint32_t>(1e6 / fps);
  MIMIC_RETURN_IF_ERROR(ValidateConfig(codec));
  MotorEncoder encoder(codec);

  std::thread io_thread;
  if (link) {
    link->Start();
    io_thread = std::thread([&io] { io.run(); });
    MIMIC_LOG_INFO("streaming to %s (%lld frame%s a packet%s)", o.peer.c_str(),
                   static_cast<long long>(o.bundle), o.bundle == 1 ? "" : "s",
                   o.key.empty() ? "" : ", authenticated and encrypted");
  }
  auto stop_link = [&] {
    if (!link) return;
    link->Stop("sender finished");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    io.stop();
    if (io_thread.joinable()) io_thread.join();
    link.reset();
  };

  cv::VideoWriter annotated;
  CsvLog csv;
  if (!o.csv.empty()) MIMIC_RETURN_IF_ERROR(csv.Open(o.csv));
  MotorRecording recording;
  recording.frame_rate_millihz = static_cast<uint32_t>(fps * 1000);

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const int64_t total = o.max_frames > 0 ? o.max_frames : setup.source->info().frame_count;
  std::unique_ptr<ProgressBar> progress;
  if (!o.realtime && total > 0) progress = std::make_unique<ProgressBar>("stream", total);

  // Frames are replayed from their file timestamps against the wall clock,
  // so a video behaves like a camera; capture time = when a frame is taken.
  const Micros wall0 = clock.NowMicros();
  Micros media0 = -1;
  Micros wall0_loop = wall0;
  int64_t frames = 0, found = 0;
  double analysis_us_total = 0;
  uint32_t frame_number = 0;
  Micros last_status = wall0;
  int64_t last_status_bytes = 0, last_status_packets = 0;
  // A frame without a usable face holds the last expression; after 5 in a
  // row the face is lost (announced once, so one missed frame does not
  // flood the log) and the far face eases to neutral (face_loss_easing.h).
  FaceLossEasing easing(FaceLossEasingOptions{5, 500'000});
  uint64_t session_generation = 0;
  bool face_lost = false;
  const std::string preview_title = "Mimic - you (" + o.name + ")";
  while (!g_stop) {
    if (o.max_frames > 0 && frames >= o.max_frames) break;
    if (o.duration_s > 0 && clock.NowMicros() - wall0 >= static_cast<Micros>(o.duration_s * 1e6)) {
      break;
    }
    if (setup.source->AtEnd()) {
      if (!o.loop) break;
      // A clip played on repeat: reopen it and keep the media clock going.
      MIMIC_ASSIGN_OR_RETURN(setup.source, OpenSource(o.setup.input));
      media0 = -1;
      wall0_loop = clock.NowMicros();
      continue;
    }
    auto next = setup.source->Next();
    if (!next.ok()) {
      stop_link();
      return next.status();
    }
    Frame frame = std::move(*next);
    if (o.realtime) {
      if (media0 < 0) media0 = frame.capture_time;
      const Micros due = wall0_loop + (frame.capture_time - media0);
      const Micros now = clock.NowMicros();
      if (due > now) std::this_thread::sleep_for(std::chrono::microseconds(due - now));
    }
    frame.capture_time = clock.NowMicros();

    const Micros t_analyse = clock.NowMicros();
    auto state = setup.tracker->Process(frame);
    if (!state.ok()) {
      stop_link();
      return state.status();
    }
    // The tracker still reports the face for a few frames after it has gone
    // (with its score under the lost threshold): those are not mapped.
    std::optional<MotorVector> mapped;
    if (state->confidence >= setup.tracker->options().lost_threshold) {
      MotorVector m;
      if (setup.mapper.Map(*state, &m).ok()) mapped = blend ? blend->Blend(frame.grey, m) : m;
    }
    if (mapped) ++found;
    const MotorVector y =
        easing.Next(mapped, static_cast<Micros>(frame_number) * codec.frame_interval_us);
    analysis_us_total += clock.NowMicros() - t_analyse;

    if (easing.lost() != face_lost) {
      face_lost = easing.lost();
      if (face_lost) {
        MIMIC_LOG_WARN("face lost: look at the camera (the far side eases to a calm face)");
      } else {
        MIMIC_LOG_INFO("face found again");
      }
    }

    MotorFrame mf{frame_number++, frame.capture_time, y};
    // A new session (the receiver joined, restarted, or came back after a
    // timeout) starts afresh: its first bundle must be intra, or the far
    // side skips up to a second of frames as undecodable.
    if (link) {
      const uint64_t generation = link->snapshot().session_generation;
      if (generation != session_generation) {
        session_generation = generation;
        encoder.ForceIntra();
      }
    }
    for (EncodedBundle& b : encoder.Push(mf)) {
      if (link) link->PushBundle(std::move(b));
    }
    if (!o.record.empty()) recording.frames.push_back(mf);
    csv.Add(*state, y, frames / fps);
    cv::Mat bgr;
    if (!o.annotated_video.empty() || o.preview) {
      bgr = DrawAnnotations(frame.grey, *state, *setup.tracker, y);
    }
    if (o.preview) {
      cv::imshow(preview_title, bgr);
      // Also runs the window's event loop; the key is not used.
      cv::waitKey(1);
    }
    if (!o.annotated_video.empty()) {
      if (!annotated.isOpened()) {
        annotated.open(o.annotated_video + ".tmp.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                       fps, bgr.size());
        if (!annotated.isOpened()) {
          stop_link();
          return IoError(o.annotated_video + ": cannot open video writer");
        }
      }
      annotated.write(bgr);
    }
    ++frames;
    if (progress) progress->Update(frames);
    const Micros now = clock.NowMicros();
    if (now - last_status >= 5'000'000) {
      const double span_s = (now - last_status) / 1e6;
      last_status = now;
      const auto es = encoder.stats();
      const double kbps = (es.payload_bytes - last_status_bytes) * 8 / span_s / 1000;
      // IPv4 + UDP headers: 28 bytes a packet on the wire (DESIGN.md).
      const double wire_kbps =
          kbps + (es.bundles - last_status_packets) * 28 * 8 / span_s / 1000;
      last_status_bytes = es.payload_bytes;
      last_status_packets = es.bundles;
      std::string net = "not streaming";
      if (link) {
        const auto snap = link->snapshot();
        net = std::string(snap.state == SenderSession::State::kOpen ? "connected" : "connecting") +
              ", " + snap.counters.Summary();
      }
      MIMIC_LOG_INFO("frame %lld | face %s | analysis %.2f ms/frame | %.2f kbit/s payload, "
                     "%.2f on the wire | %s",
                     static_cast<long long>(frames), state->face_found ? "found" : "LOST",
                     analysis_us_total / 1000.0 / frames, kbps, wire_kbps, net.c_str());
    }
  }
  if (auto last = encoder.Flush(); last && link) link->PushBundle(std::move(*last));
  if (progress) progress->Done();
  if (link && o.linger_s > 0) {
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<Micros>(o.linger_s * 1e6)));
  }
  const auto stats = encoder.stats();
  stop_link();

  if (annotated.isOpened()) {
    annotated.release();
    if (std::rename((o.annotated_video + ".tmp.avi").c_str(), o.annotated_video.c_str()) != 0) {
      return IoError(o.annotated_video + ": rename failed");
    }
  }
  MIMIC_RETURN_IF_ERROR(csv.Close());
  if (!o.record.empty()) MIMIC_RETURN_IF_ERROR(WriteMotorRecording(o.record, recording));
  const double seconds = frames / fps;
  const double payload_kbps = seconds > 0 ? stats.payload_bytes * 8 / seconds / 1000 : 0;
  MIMIC_LOG_INFO("sent %lld frames (%.1f s of video), face found in %.1f %%, analysis %.2f ms/frame, "
                 "payload %.2f kbit/s in %lld packets",
                 static_cast<long long>(frames), seconds, frames ? 100.0 * found / frames : 0.0,
                 frames ? analysis_us_total / 1000.0 / frames : 0.0, payload_kbps,
                 static_cast<long long>(stats.bundles));
  if (!o.stats_json.empty()) {
    char buf[512];
    std::snprintf(buf, sizeof(buf),
                  "{\n  \"frames\": %lld,\n  \"seconds\": %.3f,\n  \"face_found_fraction\": %.4f,\n"
                  "  \"analysis_ms_per_frame\": %.4f,\n  \"payload_bytes\": %lld,\n"
                  "  \"packets\": %lld,\n  \"payload_kbps\": %.4f\n}\n",
                  static_cast<long long>(frames), seconds,
                  frames ? static_cast<double>(found) / frames : 0.0,
                  frames ? analysis_us_total / 1000.0 / frames : 0.0,
                  static_cast<long long>(stats.payload_bytes),
                  static_cast<long long>(stats.bundles), payload_kbps);
    MIMIC_RETURN_IF_ERROR(WriteFileAtomic(o.stats_json, buf));
  }
  return g_stop ? kExitInterrupted : kExitOk;
}

}  // namespace
}  // namespace mimic

int main(int argc, char** argv) {
  mimic::Options o;
  mimic::Flags flags(
      "mimic-send", "--input SPEC (--peer HOST:PORT | --record FILE) [--profile FILE] [options]",
      "The Mimic sender: tracks a face with view-based correlation networks, maps\n"
      "the view scores to muscle activations by RBF interpolation and streams\n"
      "only those activations to a receiver (mimic-recv) over UDP.\n"
      "Without --profile, the first --calibrate-seconds of the input calibrate the\n"
      "mapping automatically (user-driven: muscle activations fitted to the optical\n"
      "flow between a neutral view and each clustered view).\n"
      "Live calibration in front of a camera: mimic-send --calibrate --camera 0\n"
      "--save-profile me.profile shows each expression to copy on the face model with\n"
      "a countdown, fits the mapping and writes the profile (Esc cancels).");
  AddSetupFlags(flags, &o.setup);
  flags.AddString("peer", &o.peer, "receiver to stream to", "HOST:PORT");
  flags.AddString("key", &o.key, "pre-shared passphrase: authenticate and encrypt", "PASS");
  flags.AddInt("bundle", &o.bundle, "frames per packet (1 = lowest latency, 10 = lowest bitrate)");
  flags.AddInt("intra-period", &o.intra_period, "frames between intra frames");
  flags.AddString("record", &o.record, "also write the activation stream to a recording", "FILE");
  flags.AddString("annotated-video", &o.annotated_video,
                  "write the input with tracked regions and view scores drawn (.avi)", "FILE");
  flags.AddString("csv", &o.csv, "write per-frame view scores X and activations Y", "FILE");
  flags.AddString("stats-json", &o.stats_json, "write frame, analysis and bitrate totals at exit",
                  "FILE");
  flags.AddBool("realtime", &o.realtime, "pace a video file at its frame rate, like a camera");
  flags.AddInt("max-frames", &o.max_frames, "stop after this many frames (0 = all)");
  flags.AddBool("loop", &o.loop, "play a video file on repeat");
  flags.AddBool("preview", &o.preview,
                "show your own face with the tracked regions in a window (needs a display)");
  flags.AddDouble("duration", &o.duration_s, "stop after this many seconds (0 = at the end)", "S");
  flags.AddDouble("linger", &o.linger_s, "seconds to keep the session open after the last frame");
  flags.AddString("name", &o.name, "name shown to the receiver");
  flags.AddDouble("teacher-blend", &o.teacher_blend,
                  "blend the landmark teacher's per-frame fit into the view path's activations "
                  "with this weight (0 = the view path alone; costs the landmark observer's "
                  "time on every frame)", "W");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    return mimic::Run(o);
  });
}

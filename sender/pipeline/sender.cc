#include "sender/pipeline/sender.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <utility>

#include "common/base/log.h"
#include "common/base/progress.h"
#include "common/codec/motor_recording.h"
#include "sender/pipeline/frame_csv.h"

namespace mimic {
namespace {

// IPv4 and UDP headers: what a packet adds on the wire (docs/bitstream.md).
constexpr int kIpv4UdpHeaderBytes = 28;

void SleepFor(Micros us) {
  if (us > 0) std::this_thread::sleep_for(std::chrono::microseconds(us));
}

}  // namespace

Status Sender::Validate(const SenderOptions& o) {
  if (o.loop && !o.reopen) return InvalidArgument("--loop needs an input that can be reopened");
  if (o.duration_s < 0) return InvalidArgument("--duration must be 0 or more seconds");
  if (o.max_frames < 0) return InvalidArgument("--max-frames must be 0 or more");
  return Status::Ok();
}

Sender::Sender(std::unique_ptr<Source> source, SenderPipeline& pipeline, SenderLink* link,
               const Clock& clock, SenderOptions options)
    : source_(std::move(source)),
      pipeline_(pipeline),
      link_(link),
      clock_(clock),
      options_(std::move(options)) {}

std::string Sender::StatusLine(const SenderFrameReport& report, Micros now) {
  const double span_s = (now - last_status_) / 1e6;
  last_status_ = now;
  const SenderStats s = pipeline_.stats();
  const double kbps = (s.payload_bytes - last_status_bytes_) * 8 / span_s / 1000;
  const double wire_kbps =
      kbps + (s.packets - last_status_packets_) * kIpv4UdpHeaderBytes * 8 / span_s / 1000;
  last_status_bytes_ = s.payload_bytes;
  last_status_packets_ = s.packets;
  std::string net = "not streaming";
  if (link_) {
    const auto snap = link_->snapshot();
    // What the receiver reported (its keepalives), not this side's own
    // playout counters, which a sender never fills.
    const auto& peer = snap.peer_report;
    char counts[200];
    std::snprintf(counts, sizeof counts,
                  "peer got %llu frames, lost %llu, late %llu | rejected here %llu",
                  static_cast<unsigned long long>(peer.frames_received()),
                  static_cast<unsigned long long>(peer.frames_lost()),
                  static_cast<unsigned long long>(peer.frames_late()),
                  static_cast<unsigned long long>(snap.counters.rejected_total()));
    net = snap.state == SenderSession::State::kOpen
              ? "connected to " + snap.receiver.ToString() + " | " + counts
              : "connecting to " + snap.receiver.ToString();
  }
  char line[512];
  std::snprintf(line, sizeof line,
                "frame %lld | face %s | analysis %.2f ms/frame | %.2f kbit/s payload, %.2f on "
                "the wire | %s",
                static_cast<long long>(s.frames), report.state.face_found ? "found" : "LOST",
                s.analysis_ms_per_frame(), kbps, wire_kbps, net.c_str());
  return line;
}

StatusOr<SenderStats> Sender::Run(const std::atomic<bool>& stop) {
  MIMIC_RETURN_IF_ERROR(Validate(options_));
  const SenderOptions& o = options_;
  FrameCsv csv;
  if (!o.csv.empty()) MIMIC_RETURN_IF_ERROR(csv.Open(o.csv));
  MotorRecording recording;
  recording.frame_rate_millihz = static_cast<uint32_t>(pipeline_.options().fps * 1000);
  const int64_t total = o.max_frames > 0 ? o.max_frames : source_->info().frame_count;
  std::unique_ptr<ProgressBar> progress;
  if (!o.realtime && total > 0) progress = std::make_unique<ProgressBar>("stream", total);

  const Micros wall0 = clock_.NowMicros();
  const Micros frame_us = static_cast<Micros>(std::llround(1e6 / pipeline_.options().fps));
  Micros media0 = -1;  // the source's time of its first frame since (re)opened
  Micros wall0_loop = wall0;
  // Not realtime: the stream's time of that first frame. A session's times
  // are on our clock (the Hello's send time is the receiver's reference for
  // them), a recording alone starts at 0 like its video.
  Micros stream0 = link_ ? wall0 : 0;
  Micros last_time = stream0 - frame_us;
  int64_t frames = 0;
  last_status_ = wall0;
  while (!stop.load()) {
    if (o.max_frames > 0 && frames >= o.max_frames) break;
    if (o.duration_s > 0 && clock_.NowMicros() - wall0 >= static_cast<Micros>(o.duration_s * 1e6)) {
      break;
    }
    if (source_->AtEnd()) {
      if (!o.loop) break;
      MIMIC_ASSIGN_OR_RETURN(source_, o.reopen());
      media0 = -1;
      wall0_loop = clock_.NowMicros();
      stream0 = last_time + frame_us;
      continue;
    }
    MIMIC_ASSIGN_OR_RETURN(Frame frame, source_->Next());
    if (media0 < 0) media0 = frame.capture_time;
    if (o.realtime) {
      const Micros due = wall0_loop + (frame.capture_time - media0);
      SleepFor(due - clock_.NowMicros());
      frame.capture_time = std::max(due, clock_.NowMicros() - kMaxLagUs);
    } else {
      // The source's own spacing (a file's index / fps), however fast the
      // frames are decoded: the smoothing filter works in time, and the
      // codec and a recording carry the times.
      frame.capture_time = stream0 + (frame.capture_time - media0);
    }
    last_time = frame.capture_time;
    uint64_t generation = 0;
    if (link_) {
      const SenderLink::Snapshot snap = link_->snapshot();
      // The receiver could not open our Hello (KeyMismatch echoing it): no
      // frame of ours can ever get through, so say so and stop rather than
      // "connecting" forever.
      if (snap.counters.key_mismatches > 0) {
        return Unavailable("key mismatch with " + snap.receiver.ToString() + ": " +
                           snap.key_mismatch);
      }
      generation = snap.session_generation;
    }
    MIMIC_ASSIGN_OR_RETURN(SenderFrameReport report, pipeline_.Process(frame, generation));
    // Announced once a change, so a face that flickers does not flood the log.
    if (report.step.face_change == FaceChange::kLost) {
      MIMIC_LOG_WARN("face lost: look at the camera (the far side eases to a calm face)");
    } else if (report.step.face_change == FaceChange::kFoundAgain) {
      MIMIC_LOG_INFO("face found again");
    }
    for (EncodedBundle& b : report.step.bundles) {
      if (link_) link_->PushBundle(std::move(b));
    }
    if (!o.record.empty()) recording.frames.push_back(report.step.frame);
    csv.Add(report.state, report.step.frame.motor, report.media_s);
    if (o.on_frame) MIMIC_RETURN_IF_ERROR(o.on_frame(frame, report));
    ++frames;
    if (progress) progress->Update(frames);
    const Micros now = clock_.NowMicros();
    if (now - last_status_ >= o.status_every_us && o.on_status) {
      o.on_status(StatusLine(report, now));
    }
  }
  if (auto last = pipeline_.Flush(); last && link_) link_->PushBundle(std::move(*last));
  if (progress) progress->Done();
  if (link_ && o.linger_s > 0) SleepFor(static_cast<Micros>(o.linger_s * 1e6));
  MIMIC_RETURN_IF_ERROR(csv.Close());
  if (!o.record.empty()) MIMIC_RETURN_IF_ERROR(WriteMotorRecording(o.record, recording));
  return pipeline_.stats();
}

}  // namespace mimic

// mimic-send: the sender — flags → calibration or profile (sender_setup.h)
// → one Sender::Run (sender/pipeline/sender.h) streaming to the peer, with
// the recording, CSV, annotated video and stats file on request.
// Threads: main (capture, analysis, encoding, the --preview window), the
// io thread of the socket (uplink.h); during --calibrate a capture thread.
#include <malloc.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>

#include "common/base/file.h"
#include "common/base/log.h"
#include "common/transport/key_source.h"
#include "sender/apps/annotated_output.h"
#include "sender/apps/uplink.h"
#include "sender/pipeline/observed_face_stage.h"
#include "sender/pipeline/online_views_stage.h"
#include "sender/pipeline/sender.h"
#include "sender/setup/sender_setup.h"

namespace mimic {
namespace {

std::atomic<bool> g_stop{false};  // lock-free: safe to store from a signal handler
void OnSignal(int) { g_stop.store(true); }
void CatchSignals() { std::signal(SIGINT, OnSignal), std::signal(SIGTERM, OnSignal); }
bool NoDisplay() { return !std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY"); }

struct Options {
  SetupOptions setup;
  UplinkOptions uplink{.name = "mimic-send"};
  KeyFlags key_flags;  // resolved into uplink.key
  SenderPipelineOptions pipeline;
  SenderOptions run;
  std::string annotated_video, stats_json;
  bool preview = false;
  double teacher_blend = 0;  // 0: the view path alone
};

StatusOr<int> Run(Options o) {
  MIMIC_RETURN_IF_ERROR(ResolveInput(&o.setup));
  const bool outputs = !(o.uplink.peer + o.run.record + o.run.csv + o.annotated_video).empty();
  const bool calibrate_only = o.setup.calibration.live && !outputs;
  MIMIC_RETURN_IF_ERROR(CheckSetupOutputs(o.setup, outputs));
  MIMIC_RETURN_IF_ERROR(SenderPipeline::Validate(o.pipeline));
  // Said before minutes of calibration, not after.
  if (o.preview && NoDisplay()) return Unavailable("--preview needs a display (DISPLAY not set)");
  const Clock& clock = SteadyClock::Get();
  std::unique_ptr<Uplink> uplink;
  if (!o.uplink.peer.empty()) {
    o.uplink.loop = o.run.loop;
    MIMIC_ASSIGN_OR_RETURN(uplink, Uplink::Create(o.uplink, clock));
  }
  const std::string title = o.preview ? "Mimic - you (" + o.uplink.name + ")" : "";
  AnnotatedOutput annotated(o.annotated_video, title, o.uplink.name,
                            uplink ? &uplink->link() : nullptr, &o.setup);
  // Only a live calibration polls `g_stop`; the label-free one ends on Ctrl-C.
  if (o.setup.calibration.live) CatchSignals();
  StatusOr<SenderSetup> prepared = PrepareSender(o.setup, &g_stop);
  if (!prepared.ok() && g_stop.load()) {
    // Ctrl-C during --calibrate: the usual error line, the interrupted code.
    std::fprintf(stderr, "mimic-send: error: %s\n", prepared.status().message().c_str());
    return kExitInterrupted;
  }
  if (!prepared.ok()) return prepared.status();
  if (calibrate_only) return kExitOk;
  SenderSetup setup = std::move(*prepared);
  o.pipeline.fps = setup.source->info().fps > 0 ? setup.source->info().fps : 30.0;
  MIMIC_ASSIGN_OR_RETURN(
      auto pipeline,
      SenderPipeline::Create(std::move(setup.tracker), std::move(setup.mapper), o.pipeline, clock));
  // A file not paced like a camera has no clock to keep (a camera, or a
  // source of unknown length, has).
  const bool off_the_clock = !o.run.realtime && setup.source->info().frame_count >= 0;
  MIMIC_ASSIGN_OR_RETURN(const AddedStages added,
                         AddStages(&setup, o.teacher_blend, *pipeline, off_the_clock));
  annotated.Start(o.pipeline.fps, *pipeline, o.setup.input, &o.run);
  o.run.on_status = [](const std::string& line) { MIMIC_LOG_INFO("%s", line.c_str()); };
  if (uplink && setup.profile.has_appearance()) {
    MIMIC_RETURN_IF_ERROR(uplink->OfferAppearance(setup.profile.appearance()));
  }
  if (uplink) uplink->Start(o.pipeline.frames_per_bundle);
  CatchSignals();
  Sender sender(annotated.Prepare(std::move(setup.source)).value(), *pipeline,
                uplink ? &uplink->link() : nullptr, clock, o.run);
  const StatusOr<SenderStats> stats = sender.Run(g_stop);
  uplink.reset();  // Bye to the peer
  if (!stats.ok()) return stats.status();
  MIMIC_RETURN_IF_ERROR(annotated.Close());
  if (added.observed) added.observed->LogSummary();
  if (added.learned)
    MIMIC_RETURN_IF_ERROR(
        added.learned->Finish(*pipeline, setup.profile, o.setup.calibration.save_profile));
  MIMIC_LOG_INFO("%s", SenderStatsSummary(*stats).c_str());
  if (!o.stats_json.empty()) {
    MIMIC_RETURN_IF_ERROR(WriteFileAtomic(o.stats_json, SenderStatsToJson(*stats)));
  }
  return g_stop ? kExitInterrupted : kExitOk;
}

}  // namespace
}  // namespace mimic

int main(int argc, char** argv) {
  // A fixed mmap threshold returns large blocks (the decoder's buffers,
  // calibration's) to the OS when freed; glibc's sliding one moved them
  // into the heap, where calibration's left it 6-15 MB larger for good
  // (README's RSS row; the receiver does the same, docs/robustness.md).
  // 1 MiB, not 64 KiB: a frame's images and pyramid levels (120-480 kB at
  // 400x300) then stay in the heap instead of an mmap and page faults
  // every frame; cap13 live, two runs each: analysis median 0.79 / 0.88
  // -> 0.63 / 0.73 ms, peak RSS 241 -> 244 MB.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  mimic::Options o;
  mimic::Flags flags(
      "mimic-send", "--input SPEC (--peer HOST:PORT | --record FILE) [--profile FILE] [options]",
      "The Mimic sender: tracks a face with view-based correlation networks, maps\n"
      "the view scores to muscle activations by RBF interpolation and streams\n"
      "only those activations to a receiver (mimic-recv) over UDP.\n"
      "Without --profile, the first --calibrate-seconds of the input calibrate the\n"
      "mapping automatically, taught by the landmark observer (the face model fitted\n"
      "to the observed landmarks; --teacher flow fits it to the optical flow).\n"
      "Live calibration in front of a camera: mimic-send --calibrate --camera 0\n"
      "--save-profile me.mimicprof shows each expression to copy on the face model with\n"
      "a countdown, fits the mapping and writes the profile (Esc cancels).");
  AddSetupFlags(flags, &o.setup);
  flags.AddString("peer", &o.uplink.peer, "receiver to stream to", "HOST:PORT");
  mimic::AddKeyFlags(&flags, &o.key_flags);
  flags.AddInt("bundle", &o.pipeline.frames_per_bundle,
               "frames per packet (1 = lowest latency, 10 = lowest bitrate)");
  flags.AddInt("intra-period", &o.pipeline.intra_period, "frames between intra frames");
  flags.AddDouble("smoothing", &o.pipeline.smoothing.strength,
                  "smooth each activation before coding (One Euro filter): 0 = off .. 1 = "
                  "strongest; calms tracker jitter on a still face, follows fast movements",
                  "S");
  flags.AddString("record", &o.run.record, "also write the activation stream to a recording",
                  "FILE");
  flags.AddString("annotated-video", &o.annotated_video,
                  "write the input with tracked regions and view scores drawn (.avi)", "FILE");
  flags.AddString("csv", &o.run.csv, "write per-frame view scores X and activations Y", "FILE");
  flags.AddString("stats-json", &o.stats_json, "write frame, analysis and bitrate totals at exit",
                  "FILE");
  flags.AddBool("realtime", &o.run.realtime, "pace a video file at its frame rate, like a camera");
  flags.AddInt("max-frames", &o.run.max_frames, "stop after this many frames (0 = all)");
  flags.AddBool("loop", &o.run.loop, "play a video file on repeat");
  flags.AddBool("preview", &o.preview,
                "show your own face with the tracked regions in a window (needs a display)");
  flags.AddDouble("duration", &o.run.duration_s, "stop after this many seconds (0 = at the end)",
                  "S");
  flags.AddDouble("linger", &o.run.linger_s,
                  "seconds to keep the session open after the last frame");
  flags.AddString("name", &o.uplink.name, "name shown to the receiver");
  mimic::AddVoiceFlags(&flags, &o.uplink.voice);
  flags.AddDouble("teacher-blend", &o.teacher_blend,
                  "blend the landmark teacher's per-frame fit into the view path's activations "
                  "with this weight (0 = the view path alone; costs the landmark observer's "
                  "time on every frame)",
                  "W");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    MIMIC_RETURN_IF_ERROR(mimic::ResolveKey(flags, o.key_flags, &o.uplink.key));
    return mimic::Run(o);
  });
}

// mimic-recv: the receiver. Listens for a sender's activation stream (or
// replays a recording), runs the physically based face and renders it to a
// window, a video file and/or PNG frames, and/or drives avatars over VMC
// (receiver/pipeline/receiver.h, receiver/output/output_sinks.h).
// Prints status lines, and on request the nearest calibrated expression as
// JSON lines.
//
// Threads: main (the render loop; GLFW wants it), the Asio io thread that
// owns the socket, the voice output's (voice_output.h), the stats writer,
// the video's writer (receiver/output/frame_writer_thread.h).
#include <malloc.h>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "common/base/file.h"
#include "common/base/flags.h"
#include "common/base/log.h"
#include "common/transport/blob_transfer.h"
#include "common/transport/key_source.h"
#include "receiver/apps/appearance_cache.h"
#include "receiver/apps/listener.h"
#include "receiver/apps/stats_writer.h"
#include "receiver/output/output_sinks.h"
#include "receiver/pipeline/expression_readout.h"
#include "receiver/pipeline/receiver.h"
#include "receiver/pipeline/recording_source.h"

namespace mimic {
namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

struct Options {
  std::string listen = "0.0.0.0:5004", key, replay, out_video, out_frames, stats_json;
  KeyFlags key_flags;  // resolved into key
  std::string name = "mimic-recv", playout = "smooth", size = "640x480";
  double speed = 1.0, fps = 30.0, duration_s = 0.0;
  bool window = false, expressions = false, exit_on_bye = false, offline = false;
  int64_t samples = 1;
  AvatarOutputOptions outputs;
  VoiceOutputFlags voice;  // --audio-out: the sender's voice
  AppearanceFlags appearance;
  std::string appearance_file;  // --replay: the person to draw
};

StatusOr<int> Run(const Options& o) {
  if (o.playout != "smooth" && o.playout != "latest") {
    return InvalidArgument("--playout must be smooth or latest, got '" + o.playout + "'");
  }
  const bool latest = o.playout == "latest";
  // Latest-frame playout renders on arrival (no wait for a slot); files keep the tick.
  const bool files = !o.out_video.empty() || !o.out_frames.empty();
  ReceiverOptions ro{.fps = o.fps,
                     .latest_playout = latest,
                     .render_on_arrival = latest && o.replay.empty() && !files,
                     .duration_s = o.duration_s,
                     .playout_name = o.playout};
  // --offline: the replay's own clock, set to each tick in turn.
  ManualClock offline_clock(SteadyClock::Get().NowMicros());
  if (o.offline) {
    if (o.replay.empty() || !files || o.window) {
      return InvalidArgument("--offline is for --replay to --out-video or --out-frames, no window");
    }
    ro.offline_clock = &offline_clock;
  }
  MIMIC_RETURN_IF_ERROR(Receiver::Validate(ro));
  RendererSinkOptions so{.render = RenderOptions(),
                         .video_path = o.out_video,
                         .video_fps = o.fps,
                         .video_keeps_every_render = o.offline,
                         .frames_dir = o.out_frames};
  if (std::sscanf(o.size.c_str(), "%dx%d", &so.render.width, &so.render.height) != 2) {
    return InvalidArgument("--size expects WxH, got '" + o.size + "'");
  }
  so.render.mode = o.window ? DisplayMode::kWindow : DisplayMode::kHeadless;
  so.render.title = "Mimic — far face";
  so.render.samples = static_cast<int>(o.samples);
  MIMIC_ASSIGN_OR_RETURN(auto sink, OutputSinks::Open(so, o.outputs));

  const Clock& clock = o.offline ? static_cast<const Clock&>(offline_clock) : SteadyClock::Get();
  std::unique_ptr<Listener> network;
  std::unique_ptr<BundleSource> source;
  if (!o.appearance_file.empty() && o.replay.empty()) {
    return InvalidArgument("--appearance-file is for --replay (a call brings the sender's own)");
  }
  if (!o.replay.empty()) {
    MIMIC_ASSIGN_OR_RETURN(auto replay, RecordingSource::Open(o.replay, o.speed));
    if (!o.appearance_file.empty()) {
      MIMIC_ASSIGN_OR_RETURN(const std::string bytes, ReadFile(o.appearance_file, kMaxBlobBytes));
      replay->SetAppearance(std::vector<uint8_t>(bytes.begin(), bytes.end()));
    }
    source = std::move(replay);
  } else {
    MIMIC_ASSIGN_OR_RETURN(NetworkSourceOptions no, ListenOptions(o.listen, o.key, o.name));
    no.playout.mode = latest ? PlayoutMode::kLatest : PlayoutMode::kSmooth;
    no.finish_on_bye = o.exit_on_bye;
    ApplyAppearanceFlags(o.appearance, &no, &ro);
    MIMIC_ASSIGN_OR_RETURN(network, Listener::Start(std::move(no), clock, o.voice));
  }
  BundleSource& feed = network ? network->source() : *source;

  std::optional<StatsWriter> stats_writer;
  if (!o.stats_json.empty()) {
    stats_writer.emplace(o.stats_json);
    ro.on_stats = [&](const ReceiverStats& s) { stats_writer->Post(ReceiverStatsToJson(s)); };
  }
  ro.on_status = [](const std::string& line) { MIMIC_LOG_INFO("%s", line.c_str()); };
  const ExpressionReadout readout;
  if (o.expressions) ro.on_frame = [&](const RenderedFrame& f, Micros t) { readout.Print(f, t); };
  std::signal(SIGINT, OnSignal), std::signal(SIGTERM, OnSignal);
  Receiver receiver(feed, *sink, clock, ro);
  const StatusOr<ReceiverStats> stats = receiver.Run(g_stop);
  const Status closed = network ? network->Close() : Status::Ok();  // Bye to the peer
  MIMIC_RETURN_IF_ERROR(stats.ok() ? closed : stats.status());
  MIMIC_RETURN_IF_ERROR(sink->Close());
  if (network) MIMIC_RETURN_IF_ERROR(network->MuxVoiceInto(o.out_video, stats->video_start_us));
  if (stats_writer) MIMIC_RETURN_IF_ERROR(stats_writer->Finish(ReceiverStatsToJson(*stats)));
  return g_stop ? kExitInterrupted : kExitOk;
}

}  // namespace
}  // namespace mimic

int main(int argc, char** argv) {
  // A fixed mmap threshold returns the renderer's large, short-lived buffers
  // (shader compiles, read-back) to the OS instead of a fragmented heap
  // that kept ~110 MB resident unused (docs/robustness.md, "Soak").
  mallopt(M_MMAP_THRESHOLD, 64 << 10);
  mimic::Options o;
  mimic::Flags flags("mimic-recv",
                     "[--listen [HOST:]PORT | --replay FILE] [--window] [--out-video FILE]",
                     "The Mimic receiver: takes a sender's stream of muscle activations (or a\n"
                     "recording), drives the physically based face and renders it to a window,\n"
                     "a video file and/or PNG frames. Ctrl-C stops it cleanly.");
  flags.AddString("listen", &o.listen, "UDP address to listen on ([::]:PORT for IPv6)",
                  "[HOST:]PORT");
  mimic::AddKeyFlags(&flags, &o.key_flags);
  flags.AddString("replay", &o.replay, "play a motor recording instead of listening", "FILE");
  flags.AddDouble("speed", &o.speed, "replay speed, times real time");
  flags.AddBool("offline", &o.offline,
                "--replay to files: render every tick once, as fast as the machine can, on a "
                "clock of the replay's own (the same video on every run, whatever the load)");
  flags.AddString("appearance-file", &o.appearance_file,
                  "--replay: draw the person in FILE (a serialised appearance, as "
                  "--appearance-cache keeps them) instead of the generic face",
                  "FILE");
  flags.AddBool("window", &o.window, "show the face in a window (needs a display)");
  flags.AddString("out-video", &o.out_video,
                  "write the rendered face to a video at --fps, timed by the render clock (a late "
                  "render repeats the frame before it)",
                  "FILE");
  flags.AddString("out-frames", &o.out_frames, "write every rendered frame as PNG", "DIR");
  flags.AddString("stats-json", &o.stats_json,
                  "write counters and latency to FILE every second and at exit", "FILE");
  flags.AddBool("expressions", &o.expressions,
                "print the nearest expression and confidence as JSON lines");
  flags.AddDouble("fps", &o.fps, "render rate");
  flags.AddString("size", &o.size, "render size", "WxH");
  // Software GL (llvmpipe) pays about twice the CPU for 4x multisampling,
  // so the live receiver defaults to none; stills (mimic-face) keep 4.
  flags.AddInt("samples", &o.samples, "multisample anti-aliasing samples (1 = off)", "N");
  flags.AddDouble("duration", &o.duration_s, "stop after this many seconds (0 = run until stopped)",
                  "S");
  flags.AddBool("exit-on-bye", &o.exit_on_bye, "end with the call: Bye (exit 0), a wrong key (1)");
  flags.AddString("playout", &o.playout,
                  "smooth (jitter allowance, interpolated at --fps) or latest (each frame shown "
                  "on arrival: lowest latency, for calls)",
                  "MODE");
  flags.AddString("name", &o.name, "name shown to the sender");
  AddAvatarOutputFlags(flags, &o.outputs);
  mimic::AddVoiceOutputFlags(&flags, &o.voice);
  mimic::AddAppearanceFlags(flags, &o.appearance);
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    MIMIC_RETURN_IF_ERROR(mimic::ResolveKey(flags, o.key_flags, &o.key));
    return mimic::Run(o);
  });
}

// mimic-bitrate: what the activation stream costs — the motor codec over
// a recording or the scripted performance, or a live receiver's counters
// (sender/bitrate/bitrate_tool.h).
#include "common/base/flags.h"
#include "sender/bitrate/bitrate_tool.h"

int main(int argc, char** argv) {
  using namespace mimic;
  BitrateToolOptions o;
  Flags flags("mimic-bitrate", "(--recording FILE | --synthetic) [options]",
              "Runs Mimic's motor codec over an activation recording or the scripted\n"
              "performance and reports payload kbit/s, packets/s, wire kbit/s for IPv4\n"
              "and IPv6 (28/48 bytes of headers a packet, real protobuf FramePacket\n"
              "framing; also with --key sealing: +16 byte tag and Sealed framing), bits\n"
              "per frame and per control, the intra-frame share and the reconstruction\n"
              "error. With --h264 VIDEO it also encodes VIDEO with libx264 (ffmpeg) at\n"
              "--crf and reports that bitrate and the ratio.");
  flags.AddString("recording", &o.recording, "a motor recording (.mimicrec) to encode", "FILE");
  flags.AddBool("synthetic", &o.synthetic, "encode the scripted performance instead");
  flags.AddString("video", &o.video, "a video through the sender pipeline (not yet available)",
                  "FILE");
  flags.AddInt("seed", &o.seed, "scripted performance: random seed");
  flags.AddDouble("duration", &o.duration, "scripted performance: length in seconds", "S");
  flags.AddDouble("jitter-sigma", &o.jitter_sigma,
                  "scripted performance: tracker jitter deviation, in units of a control's range");
  flags.AddDouble("jitter-correlation", &o.jitter_correlation,
                  "scripted performance: frame-to-frame correlation of the tracker jitter");
  flags.AddString("save-recording", &o.save_recording, "also write the input as a recording",
                  "FILE");
  flags.AddInt("frames-per-bundle", &o.frames_per_bundle,
               "frames a packet (10 low-bitrate, 1 low-latency)");
  flags.AddInt("intra-period", &o.intra_period, "intra frames at most this many frames apart");
  flags.AddString("quantiser", &o.quantiser,
                  "perceptual (the face model's steps and dead zones, as mimic-send) or uniform "
                  "(--levels steps across every control's range, no dead zone)",
                  "NAME");
  flags.AddInt("levels", &o.levels, "--quantiser uniform: steps across every control's range");
  flags.AddDouble("step-mm", &o.step_mm,
                  "perceptual: measure other steps, mm of surface a step (the table is then "
                  "sent with each intra bundle; 0 = the committed table's)",
                  "MM");
  flags.AddDouble("dead-zone-mm", &o.dead_zone_mm, "perceptual: measure another dead zone, mm",
                  "MM");
  flags.AddBool("surface-budget", &o.surface_budget,
                "perceptual: hold the face controls within --bound-mm of the input jointly, on the "
                "face model's surface, as mimic-send does (off: each control's dead zone alone)");
  flags.AddBool("exact-check", &o.exact_check,
                "perceptual: also check every frame on the settled face (not as mimic-send)");
  flags.AddDouble("bound-mm", &o.bound_mm, "perceptual: the surface bound the encoder keeps, mm",
                  "MM");
  flags.AddInt("pose-levels", &o.pose_levels,
               "perceptual: measure other steps for head pose (0 = 128)");
  flags.AddDouble("pose-dead-zone", &o.pose_dead_zone,
                  "perceptual: measure a head-pose dead zone, fraction of each range", "F");
  flags.AddString("predictor", &o.predictor, "previous, linear or none", "NAME");
  flags.AddDouble("smoothing", &o.smoothing,
                  "smooth the activations first, as mimic-send --smoothing does (0 = off .. 1); "
                  "errors are then measured against the smoothed activations",
                  "S");
  flags.AddString("filter", &o.filter, "the smoothing filter: one-euro or kalman", "NAME");
  flags.AddBool("surface-error", &o.surface,
                "measure the error on the face model's surface, mm (two static solves a frame)");
  flags.AddBool("alternatives", &o.alternatives,
                "also measure alternative codings of the same values");
  flags.AddString("audio", &o.audio,
                  "also cost a whole call: this speech WAV (at the mode's rate) with the face, "
                  "face, voice and framing reported apart",
                  "FILE");
  flags.AddString("audio-mode", &o.audio_mode,
                  "--audio: speech codec (3200, 1600, 1300, 700C, opus)", "MODE");
  flags.AddInt("opus-bitrate", &o.opus_bps, "--audio-mode opus: target bit/s (6000..16000)");
  flags.AddInt("audio-packet-ms", &o.audio_packet_ms, "--audio: audio gathered per packet, ms");
  flags.AddString("profile", &o.appearance_profile,
                  "also report the one-time cost of this profile's appearance (the sender's own "
                  "face), apart from the stream's rates",
                  "FILE");
  flags.AddString("json", &o.json, "write the report as JSON", "FILE");
  flags.AddString("plot", &o.plot, "write a PNG plot of bitrate over time", "FILE");
  flags.AddString("h264", &o.h264_video, "encode this video with libx264 for comparison", "VIDEO");
  flags.AddInt("crf", &o.crf, "libx264 constant rate factor for --h264");
  flags.AddString("counters", &o.counters,
                  "report a running receiver's counters and bitrate from its stats file "
                  "(mimic-recv --stats-json FILE)",
                  "FILE");
  flags.AddBool("follow", &o.follow, "with --counters: a line a second until the receiver ends");
  flags.AddInt("lines", &o.follow_lines,
               "with --follow: stop after this many lines (0 = no limit)");
  flags.AddBool("progress", &o.progress, "show a progress bar");
  return RunMain(flags, argc, argv, [&]() -> StatusOr<int> {
    o.levels_given = flags.Given("levels");
    return RunBitrateTool(o);
  });
}

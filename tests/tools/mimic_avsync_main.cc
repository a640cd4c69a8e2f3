// mimic-avsync (bench helper): the lip-sync probe (av_sync_probe.h) — a
// scripted speaker through the real sessions on loopback — printing the
// offsets of the rendered jaw onsets from the played audio onsets, and
// with --json a report for deploy/bench.d/voice.sh.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "common/base/file.h"
#include "common/base/flags.h"
#include "tests/tools/av_sync_probe.h"

int main(int argc, char** argv) {
  std::string mode = "1300", json, wav;
  int64_t pulses = 20, jitter_ms = 40, net_jitter_ms = 0;
  double loss = 0;
  bool continuous = false, no_audio = false;
  mimic::Flags flags("mimic-avsync", "[--audio-mode MODE] [--pulses N] [--json FILE]",
                     "Lip sync measured: a scripted speaker whose jaw opens as each voiced burst\n"
                     "starts, through the real sender and receiver sessions on UDP loopback; prints\n"
                     "the rendered jaw onsets' offsets from the played audio onsets.");
  flags.AddString("audio-mode", &mode, "speech codec: 3200, 1600, 1300, 700C or opus", "MODE");
  flags.AddInt("pulses", &pulses, "jaw openings (700 ms apart)");
  flags.AddInt("audio-jitter-ms", &jitter_ms, "the receiver's voice playout allowance");
  flags.AddDouble("loss", &loss, "impairment relay: drop this fraction of datagrams", "P");
  flags.AddInt("net-jitter-ms", &net_jitter_ms, "impairment relay: uniform extra delay 0..this");
  flags.AddBool("continuous", &continuous, "voice all the time (gaps become measurable)");
  flags.AddBool("no-audio", &no_audio, "the face alone, for its figures");
  flags.AddString("json", &json, "write the report as JSON", "FILE");
  flags.AddString("wav", &wav, "write the played audio", "FILE");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    using namespace mimic;
    const std::optional<AudioMode> m = ParseAudioMode(mode);
    if (!m || *m == AudioMode::kNone) return InvalidArgument("--audio-mode: " + AudioModeList());
    if (pulses < 1 || pulses > 1000) return InvalidArgument("--pulses must be 1..1000");
    MIMIC_ASSIGN_OR_RETURN(AvSyncReport r, RunAvSyncProbe({.mode = *m,
                                                           .pulses = static_cast<int>(pulses),
                                                           .audio_jitter_us = jitter_ms * 1000,
                                                           .wav_out = wav,
                                                           .loss = loss,
                                                           .jitter_us = net_jitter_ms * 1000,
                                                           .continuous = continuous,
                                                           .voice = !no_audio}));
    std::printf("audio onsets %d, paired with a jaw onset %d\n", r.audio_onsets, r.paired);
    std::printf("offset (jaw - audio): median |.| %.1f ms, p95 |.| %.1f ms, mean %.1f ms\n",
                r.median_abs_ms, r.p95_abs_ms, r.mean_ms);
    std::printf("mouth to ear: p50 %.1f ms, p95 %.1f ms\n", r.mouth_to_ear_p50_ms,
                r.mouth_to_ear_p95_ms);
    std::printf("face: %s; voice: %s; longest silence %.0f ms; relay dropped %llu\n",
                r.face.Summary().c_str(), r.audio.Summary().c_str(), r.longest_silence_ms,
                static_cast<unsigned long long>(r.datagrams_dropped));
    if (!json.empty()) {
      nlohmann::ordered_json j = {{"mode", AudioModeName(*m)},
                                  {"audio_onsets", r.audio_onsets},
                                  {"paired", r.paired},
                                  {"median_abs_ms", r.median_abs_ms},
                                  {"p95_abs_ms", r.p95_abs_ms},
                                  {"mean_ms", r.mean_ms},
                                  {"offsets_ms", r.offsets_ms},
                                  {"mouth_to_ear_p50_ms", r.mouth_to_ear_p50_ms},
                                  {"mouth_to_ear_p95_ms", r.mouth_to_ear_p95_ms},
                                  {"longest_silence_ms", r.longest_silence_ms},
                                  {"face_frames_received", r.face.frames_received},
                                  {"face_frames_lost", r.face.frames_lost},
                                  {"face_frames_late", r.face.frames_late},
                                  {"face_frames_undecodable", r.face.frames_undecodable},
                                  {"audio_frames_played", r.audio.audio_frames_played},
                                  {"audio_frames_concealed", r.audio.audio_frames_concealed},
                                  {"audio_frames_late", r.audio.audio_frames_late},
                                  {"datagrams_dropped", r.datagrams_dropped}};
      MIMIC_RETURN_IF_ERROR(WriteFileAtomic(json, j.dump(2) + "\n"));
    }
    // Voicing all the time there is one onset at most, and pairing it is
    // not the point (the gaps are): played speech is the run's success.
    if (no_audio) return kExitOk;
    if (continuous) return r.audio.audio_frames_played > 0 ? kExitOk : kExitFailure;
    return r.paired > 0 ? kExitOk : kExitFailure;
  });
}

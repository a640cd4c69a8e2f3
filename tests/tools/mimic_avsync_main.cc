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
  int64_t pulses = 20, jitter_ms = 40;
  mimic::Flags flags("mimic-avsync", "[--audio-mode MODE] [--pulses N] [--json FILE]",
                     "Lip sync measured: a scripted speaker whose jaw opens as each voiced burst\n"
                     "starts, through the real sender and receiver sessions on UDP loopback; prints\n"
                     "the rendered jaw onsets' offsets from the played audio onsets.");
  flags.AddString("audio-mode", &mode, "speech codec: 3200, 1600, 1300, 700C or opus", "MODE");
  flags.AddInt("pulses", &pulses, "jaw openings (700 ms apart)");
  flags.AddInt("audio-jitter-ms", &jitter_ms, "the receiver's voice playout allowance");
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
                                                           .wav_out = wav}));
    std::printf("audio onsets %d, paired with a jaw onset %d\n", r.audio_onsets, r.paired);
    std::printf("offset (jaw - audio): median |.| %.1f ms, p95 |.| %.1f ms, mean %.1f ms\n",
                r.median_abs_ms, r.p95_abs_ms, r.mean_ms);
    std::printf("mouth to ear: p50 %.1f ms, p95 %.1f ms\n", r.mouth_to_ear_p50_ms,
                r.mouth_to_ear_p95_ms);
    if (!json.empty()) {
      nlohmann::ordered_json j = {{"mode", AudioModeName(*m)},
                                  {"audio_onsets", r.audio_onsets},
                                  {"paired", r.paired},
                                  {"median_abs_ms", r.median_abs_ms},
                                  {"p95_abs_ms", r.p95_abs_ms},
                                  {"mean_ms", r.mean_ms},
                                  {"offsets_ms", r.offsets_ms},
                                  {"mouth_to_ear_p50_ms", r.mouth_to_ear_p50_ms},
                                  {"mouth_to_ear_p95_ms", r.mouth_to_ear_p95_ms}};
      MIMIC_RETURN_IF_ERROR(WriteFileAtomic(json, j.dump(2) + "\n"));
    }
    return r.paired > 0 ? kExitOk : kExitFailure;
  });
}

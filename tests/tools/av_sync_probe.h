// AvSyncProbe: lip sync measured, not assumed (issue 19). A scripted
// speaker whose jaw opens (jaw_open 0 → 0.8 for 250 ms) exactly when a
// voiced burst starts in its audio, at frame boundaries every 700 ms,
// goes through the real sender and receiver sessions on UDP loopback (a
// SenderLink and a ReceiverLink with their io threads), the motor codec
// (one frame a packet, as a call sends) and the speech codec. The
// receiver side is the call's: PlayoutPipeline in latest-frame mode held
// back to the AudioPlayout's offset. Every 5 ms the probe takes the face's
// jaw_open as the renderer would be given it and the samples the audio
// output would play, then finds the onsets of both (jaw crossing 0.4;
// 5 ms RMS rising past a quarter of its peak after 150 ms of quiet) and
// pairs each audio onset with the nearest jaw onset within 300 ms:
//   offset = jaw onset (render time) − audio onset (play time);
// positive = the face lags its sound. Pixels are not looked at: the
// renderer draws what it is given in the next frame.
//
// Impaired (loss, jitter_us > 0): an ImpairmentRelay (loss, uniform extra
// delay 0..jitter) sits between the two. `continuous` makes the speaker
// voice all the time from the first onset on, so any silence in what is
// played is a gap: longest_silence_ms is the longest run of 5 ms windows
// below 2 % of the peak level, between the first onset and the last
// second. `voice = false` sends the face alone, for its figures.
//
// Thread-safety: Run blocks; one at a time.
#pragma once

#include <string>
#include <vector>

#include "common/audio/audio_mode.h"
#include "common/base/status.h"
#include "common/transport/counters.h"

namespace mimic {

struct AvSyncOptions {
  AudioMode mode = AudioMode::kCodec2_1300;
  int pulses = 20;
  Micros audio_jitter_us = 40'000;  // mimic-recv --audio-jitter-ms
  std::string wav_out;              // the played audio, for listening ("" = none)
  double loss = 0;
  Micros jitter_us = 0;
  bool continuous = false;
  bool voice = true;
};

struct AvSyncReport {
  int audio_onsets = 0, paired = 0;
  std::vector<double> offsets_ms;  // jaw − audio, per pair
  double median_abs_ms = 0, p95_abs_ms = 0, mean_ms = 0;
  // Capture → play of the audio (the playout offset), per played frame.
  double mouth_to_ear_p50_ms = 0, mouth_to_ear_p95_ms = 0;
  double longest_silence_ms = 0;
  Counters face;   // frames received / lost / late / undecodable
  Counters audio;  // audio frames played / concealed / late
  uint64_t datagrams_dropped = 0;
};

StatusOr<AvSyncReport> RunAvSyncProbe(const AvSyncOptions& options);

}  // namespace mimic

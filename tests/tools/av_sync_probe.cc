#include "tests/tools/av_sync_probe.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <thread>

#include <boost/asio/io_context.hpp>

#include "common/audio/voice_encoder.h"
#include "common/audio/wav_file.h"
#include "common/codec/motor_codec.h"
#include "common/transport/links.h"
#include "receiver/playout/audio_playout.h"
#include "receiver/playout/motor_bundle_decoder.h"
#include "receiver/playout/playout_pipeline.h"
#include "tests/tools/impairment_relay.h"

namespace mimic {
namespace {

constexpr Micros kFrameUs = 33'333;      // 30 fps
constexpr int kLeadFrames = 45;          // 1.5 s before the first pulse
constexpr int kPulseEveryFrames = 21;    // 700 ms
constexpr Micros kPulseUs = 250'000;
constexpr Micros kStepUs = 5'000;

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * v.size()))];
}

// The scripted speaker at time t (µs from the start): the jaw open, and
// the voice (the same, or from the first onset on when continuous).
bool Speaking(Micros t, int pulses) {
  const Micros first = kLeadFrames * kFrameUs, period = kPulseEveryFrames * kFrameUs;
  if (t < first) return false;
  const int64_t k = (t - first) / period;
  return k < pulses && (t - first) - k * period < kPulseUs;
}
bool Voiced(Micros t, int pulses, bool continuous) {
  if (!continuous) return Speaking(t, pulses);
  return t >= kLeadFrames * kFrameUs && t < (kLeadFrames + pulses * kPulseEveryFrames) * kFrameUs;
}

}  // namespace

StatusOr<AvSyncReport> RunAvSyncProbe(const AvSyncOptions& o) {
  const Clock& clock = SteadyClock::Get();
  const AudioModeInfo& info = GetAudioModeInfo(o.mode);
  MIMIC_ASSIGN_OR_RETURN(auto voice, VoiceEncoder::Create(o.mode));
  MIMIC_ASSIGN_OR_RETURN(auto audio_playout,
                         AudioPlayout::Create(o.mode, {.jitter_us = o.audio_jitter_us}));
  PlayoutConfig pc;
  pc.mode = PlayoutMode::kLatest;
  PlayoutPipeline face(std::make_unique<MotorBundleDecoder>(), {}, pc);
  std::mutex audio_mu;

  boost::asio::io_context rx_io, tx_io;
  ReceiverLinkOptions ro;
  ro.bind_host = "127.0.0.1";
  ro.bind_port = 0;
  MIMIC_ASSIGN_OR_RETURN(auto rx, ReceiverLink::Create(rx_io, ro, clock));
  rx->set_bundle_handler([&](EncodedBundle&& b, Micros t) { face.PushBundle(std::move(b), t); });
  rx->set_event_handler([&](const SessionEvent& e, Micros t) { face.OnSessionEvent(e, t); });
  rx->set_audio_handler([&](EncodedAudio&& a, AudioMode, Micros t) {
    std::lock_guard<std::mutex> lock(audio_mu);
    audio_playout->Push(a, t);
    face.set_min_offset_us(audio_playout->face_offset_us());
  });
  SenderLinkOptions so;
  so.bind_host = "127.0.0.1";
  so.receiver = rx->snapshot().local;
  std::unique_ptr<ImpairmentRelay> relay;
  if (o.loss > 0 || o.jitter_us > 0) {
    relay = std::make_unique<ImpairmentRelay>(rx_io, so.receiver, 7);
    Impairment imp;
    imp.loss = o.loss;
    imp.max_delay_us = o.jitter_us;
    relay->SetImpairment(imp);
    so.receiver = relay->address();
  }
  if (o.voice) so.session.audio_mode = o.mode;
  MIMIC_ASSIGN_OR_RETURN(auto tx, SenderLink::Create(tx_io, so, clock));
  rx->Start();
  tx->Start();
  std::thread rx_thread([&] { rx_io.run(); }), tx_thread([&] { tx_io.run(); });
  for (int i = 0; i < 200 && (o.voice ? tx->snapshot().audio_mode != o.mode
                                       : tx->snapshot().state != SenderSession::State::kOpen);
       ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));

  MotorCodecConfig cc;
  cc.frames_per_bundle = 1;
  MotorEncoder encoder(cc);
  uint64_t generation = tx->snapshot().session_generation;
  const Micros t0 = clock.NowMicros();
  const Micros end = (kLeadFrames + o.pulses * kPulseEveryFrames + 45) * kFrameUs;
  int64_t next_frame = 0, next_audio = 0;
  std::vector<int16_t> pcm(info.frame_samples);
  std::vector<std::pair<Micros, float>> jaw;          // render time − t0, jaw_open
  PcmAudio played{.sample_rate = info.sample_rate};   // timeline from t0 + played_at
  Micros played_at = -1;
  std::vector<double> mouth_to_ear;
  for (Micros now = clock.NowMicros(); now - t0 < end + 500'000; now = clock.NowMicros()) {
    const Micros t = now - t0;
    // The loss protection's refresh requests, as the sender's MotorStream
    // answers them: the next bundle starts with an intra frame.
    if (const uint64_t g = tx->snapshot().session_generation; g != generation) {
      generation = g;
      encoder.ForceIntra();
    }
    for (; next_frame * kFrameUs <= t && next_frame * kFrameUs < end; ++next_frame) {
      MotorFrame f;
      f.frame_number = static_cast<uint32_t>(next_frame);
      f.capture_time_us = t0 + next_frame * kFrameUs;
      f.motor[kJawOpen] = Speaking(next_frame * kFrameUs, o.pulses) ? 0.8f : 0.f;
      for (EncodedBundle& b : encoder.Push(f)) tx->PushBundle(std::move(b));
    }
    // A frame of speech is ready once its last sample is spoken.
    for (; o.voice && (next_audio + 1) * info.frame_us() <= t && next_audio * info.frame_us() < end;
         ++next_audio) {
      for (int i = 0; i < info.frame_samples; ++i) {
        const Micros ts = next_audio * info.frame_us() + int64_t{i} * 1'000'000 / info.sample_rate;
        double v = 0;
        for (int h = 1; h * 120 < info.sample_rate / 2.2; ++h)
          v += std::sin(2 * 3.14159265358979 * 120 * h * ts / 1e6) / h;
        pcm[i] = Voiced(ts, o.pulses, o.continuous) ? static_cast<int16_t>(7000 * v) : 0;
      }
      for (EncodedAudio& a : voice->Push(pcm.data(), pcm.size(), t0 + next_audio * info.frame_us()))
        tx->PushAudio(std::move(a));
    }
    rx->SetPlayoutCounters(face.counters());  // the loss reports, as NetworkSource sends them
    jaw.emplace_back(t, face.Render(now).motor[kJawOpen]);
    {
      std::lock_guard<std::mutex> lock(audio_mu);
      Micros first = 0;
      const std::vector<int16_t> out = audio_playout->Pull(now, &first);
      if (!out.empty()) {
        if (played_at < 0) played_at = first - t0;
        const int64_t at = (first - t0 - played_at) * info.sample_rate / 1'000'000;
        if (at > static_cast<int64_t>(played.samples.size())) played.samples.resize(at, 0);
        played.samples.insert(played.samples.end(), out.begin(), out.end());
        for (size_t i = 0; i < out.size() / info.frame_samples; ++i)
          mouth_to_ear.push_back(audio_playout->offset_us() / 1000.0);
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(kStepUs));
  }
  AvSyncReport r;
  r.face = face.counters();
  r.audio = audio_playout->counters();
  if (relay) r.datagrams_dropped = relay->stats().dropped;
  tx->Stop("probe done");
  rx->Stop("probe done");
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  tx_io.stop(), rx_io.stop();
  tx_thread.join(), rx_thread.join();
  if (!o.wav_out.empty()) MIMIC_RETURN_IF_ERROR(WriteWav(o.wav_out, played));

  std::vector<double> jaw_onsets;
  for (size_t i = 1; i < jaw.size(); ++i)
    if (jaw[i - 1].second < 0.4f && jaw[i].second >= 0.4f) jaw_onsets.push_back(jaw[i].first / 1e3);
  const size_t win = info.sample_rate / 200;  // 5 ms
  std::vector<double> rms;
  for (size_t at = 0; at + win <= played.samples.size(); at += win) {
    double s = 0;
    for (size_t i = at; i < at + win; ++i) s += double(played.samples[i]) * played.samples[i];
    rms.push_back(std::sqrt(s / win));
  }
  const double peak = rms.empty() ? 0 : *std::max_element(rms.begin(), rms.end());
  int quiet = 30;
  for (size_t i = 0; i < rms.size(); ++i) {
    if (rms[i] > 0.25 * peak && quiet >= 30) {
      ++r.audio_onsets;
      const double t_ms = played_at / 1e3 + i * 5.0;
      double best = 1e9;
      for (double j : jaw_onsets)
        if (std::fabs(j - t_ms) < std::fabs(best)) best = j - t_ms;
      if (std::fabs(best) <= 300) r.offsets_ms.push_back(best);
    }
    quiet = rms[i] > 0.25 * peak ? 0 : quiet + 1;
  }
  r.paired = static_cast<int>(r.offsets_ms.size());
  std::vector<double> abs_off;
  double sum = 0;
  for (double v : r.offsets_ms) abs_off.push_back(std::fabs(v)), sum += v;
  r.median_abs_ms = Percentile(abs_off, 0.5);
  r.p95_abs_ms = Percentile(abs_off, 0.95);
  r.mean_ms = r.paired ? sum / r.paired : 0;
  r.mouth_to_ear_p50_ms = Percentile(mouth_to_ear, 0.5);
  r.mouth_to_ear_p95_ms = Percentile(mouth_to_ear, 0.95);
  if (o.continuous && !rms.empty()) {
    // From the first onset to a second before the speaker stops.
    size_t first = 0;
    while (first < rms.size() && rms[first] <= 0.25 * peak) ++first;
    const double stop_ms = (kLeadFrames + o.pulses * kPulseEveryFrames) * kFrameUs / 1e3 +
                           r.mouth_to_ear_p50_ms - 1000;
    int run = 0, longest = 0;
    for (size_t i = first; i < rms.size() && played_at / 1e3 + i * 5.0 < stop_ms; ++i) {
      run = rms[i] < 0.02 * peak ? run + 1 : 0;
      longest = std::max(longest, run);
    }
    r.longest_silence_ms = longest * 5.0;
  }
  return r;
}

}  // namespace mimic

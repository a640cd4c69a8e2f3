#include "sender/bitrate/voice_call_report.h"

#include <algorithm>

#include "common/audio/voice_encoder.h"
#include "common/transport/datagram.h"
#include "common/transport/receiver_session.h"
#include "common/transport/sender_session.h"

namespace mimic {
namespace {

constexpr int kIpv4UdpBytes = 28, kIpv6UdpBytes = 48;

struct Tally {
  int64_t datagrams = 0, shared = 0;
  double face = 0, voice = 0, wire = 0;  // bytes; wire = UDP payloads
  VoiceFramingParts parts;               // bytes, summed over the datagrams
  bool parts_match = true;               // re-encoding gave every datagram's size
};

// One run of the call through real sessions; `key` null = plain.
StatusOr<Tally> Run(const std::vector<EncodedBundle>& bundles,
                    const std::vector<EncodedAudio>& audio, uint32_t frame_rate_millihz,
                    const VoiceCallOptions& o, const SessionKey* key) {
  SessionConfig sc;
  sc.frame_rate_millihz = frame_rate_millihz;
  sc.audio_mode = o.mode;
  sc.audio_packet_us = o.audio_packet_us;
  sc.seed = 1;
  SessionConfig rc;
  if (key) sc.key = *key, rc.key = *key;
  const PeerAddress tx_addr = *ParsePeerAddress("10.0.0.1", 4000);
  const PeerAddress rx_addr = *ParsePeerAddress("10.0.0.2", 5004);
  SenderSession sender(sc, rx_addr);
  ReceiverSession receiver(rc);
  Micros now = 1'000'000;
  Outbox to_rx, to_tx;
  std::vector<EncodedBundle> got;
  std::vector<EncodedAudio> got_audio;
  sender.Start(now, &to_rx);
  for (int leg = 0; leg < 3 && !to_rx.empty(); ++leg) {
    for (auto& d : to_rx) receiver.OnDatagram(tx_addr, d.bytes, now, &to_tx, &got, &got_audio);
    to_rx.clear();
    for (auto& d : to_tx) sender.OnDatagram(rx_addr, d.bytes, now, &to_rx);
    to_tx.clear();
  }
  if (sender.state() != SenderSession::State::kOpen || sender.audio_mode() != o.mode)
    return Internal("the in-memory session did not open with voice");
  to_rx.clear();

  // Every push at its time, the 20 ms timer between; the sessions' clock
  // starts at the first capture.
  const Micros t0 = bundles.empty() ? 0 : bundles.front().capture_time_us;
  const Micros base = now + 1'000'000 - t0;
  const Micros frame_us = GetAudioModeInfo(o.mode).frame_us();
  Tally t;
  // What the receiver knows of the session, to read the compact packets
  // (both sessions run on the one clock here).
  CompactContext ctx;
  ctx.session_id = sender.session_id();
  ctx.audio_mode = o.mode;
  auto count = [&](Outbox& out) {
    for (auto& d : out) {
      DecodedDatagram dd;
      ctx.expected_sender_time_us = now;
      if (DecodeDatagram(d.bytes, key, Direction::kSenderToReceiver, &dd, &ctx)) continue;
      if (!dd.message.has_frames()) continue;  // keepalives are not the call's
      ++t.datagrams;
      t.wire += d.bytes.size();
      t.face += dd.message.frames().payload().size();
      if (dd.message.frames().has_audio()) t.voice += dd.message.frames().audio().payload().size();
      if (dd.message.frames().has_audio() && dd.message.frames().frame_count() > 0) ++t.shared;
      CompactParts c;
      const size_t again = EncodeFramePacket(dd.message.frames(), key, ctx.session_id,
                                             dd.seal_sequence, &c).size();
      if (again != d.bytes.size()) t.parts_match = false;
      t.parts.kind += c.kind;
      t.parts.session += c.session;
      t.parts.seal_tag += c.seal_tag;
      t.parts.time += c.time;
      t.parts.face_header += c.face_header;
      t.parts.audio_header += c.audio_header;
      t.parts.redundant_payload += c.redundant_payload;
      // The receiver's keepalives carry its reports; answer them as live.
      receiver.OnDatagram(tx_addr, d.bytes, now, &to_tx, &got, &got_audio);
    }
    out.clear();
    for (auto& d : to_tx) sender.OnDatagram(rx_addr, d.bytes, now, &out);
    to_tx.clear();
  };
  size_t bi = 0, ai = 0;
  Micros next_tick = base + t0;
  while (bi < bundles.size() || ai < audio.size()) {
    const Micros face_at =
        bi < bundles.size()
            ? base + bundles[bi].capture_time_us +
                  Micros{bundles[bi].frame_count} * bundles[bi].frame_interval_us
            : INT64_MAX;
    const Micros audio_at = ai < audio.size() ? base + audio[ai].capture_time_us + frame_us
                                              : INT64_MAX;
    const Micros at = std::min({face_at, audio_at, next_tick});
    now = at;
    if (at == next_tick) {
      sender.OnTimer(now, &to_rx);
      receiver.OnTimer(now, &to_tx);
      next_tick += 20'000;
    } else if (at == face_at) {
      EncodedBundle b = bundles[bi++];
      b.capture_time_us += base;  // the face and the voice on one clock
      (void)sender.SendBundle(b, now, &to_rx);
    } else {
      EncodedAudio a = audio[ai++];
      a.capture_time_us += base;
      (void)sender.SendAudio(a, now, &to_rx);
    }
    count(to_rx);
  }
  sender.Close("done", now, &to_rx);
  count(to_rx);
  return t;
}

double Kbps(double bytes, double s) { return s > 0 ? bytes * 8 / s / 1000 : 0; }

}  // namespace

StatusOr<VoiceCallReport> MeasureVoiceCall(const MotorRecording& recording,
                                           const MotorCodecConfig& config, const PcmAudio& speech,
                                           const VoiceCallOptions& o) {
  const AudioModeInfo& info = GetAudioModeInfo(o.mode);
  if (o.mode == AudioMode::kNone) return InvalidArgument("no audio mode");
  if (speech.sample_rate != info.sample_rate)
    return InvalidArgument("speech WAV is " + std::to_string(speech.sample_rate) + " Hz; mode " +
                           info.name + " codes " + std::to_string(info.sample_rate) + " Hz");
  if (speech.samples.size() < static_cast<size_t>(info.frame_samples))
    return InvalidArgument("speech WAV shorter than one codec frame");
  if (recording.frames.empty()) return InvalidArgument("empty recording");
  MIMIC_RETURN_IF_ERROR(ValidateConfig(config));
  MotorEncoder encoder(config);
  std::vector<EncodedBundle> bundles;
  // Frames at the recording's nominal rate, as a camera delivers them (a
  // recording's own times may come from a run faster than real time).
  const double frame_us = 1e9 / static_cast<double>(recording.frame_rate_millihz);
  for (size_t i = 0; i < recording.frames.size(); ++i) {
    MotorFrame f = recording.frames[i];
    f.capture_time_us = static_cast<Micros>(static_cast<double>(i) * frame_us);
    for (auto& b : encoder.Push(f)) bundles.push_back(std::move(b));
  }
  if (auto last = encoder.Flush()) bundles.push_back(std::move(*last));

  VoiceCallReport r;
  r.mode = o.mode;
  r.duration_s = static_cast<double>(recording.frames.size()) * 1000.0 /
                 static_cast<double>(recording.frame_rate_millihz);
  // Speech for the whole recording, the WAV on repeat, timed from its
  // first frame.
  MIMIC_ASSIGN_OR_RETURN(auto voice, VoiceEncoder::Create(o.mode, o.opus_bps));
  const Micros t0 = 0;
  const size_t total = static_cast<size_t>(r.duration_s * info.sample_rate);
  std::vector<EncodedAudio> audio;
  for (size_t at = 0; at + info.frame_samples <= total; at += info.frame_samples) {
    const size_t from = at % (speech.samples.size() - speech.samples.size() % info.frame_samples);
    auto frames = voice->Push(speech.samples.data() + from, info.frame_samples,
                              t0 + static_cast<Micros>(at) * 1'000'000 / info.sample_rate);
    audio.insert(audio.end(), frames.begin(), frames.end());
  }
  const uint32_t rate = recording.frame_rate_millihz;
  MIMIC_ASSIGN_OR_RETURN(Tally plain, Run(bundles, audio, rate, o, nullptr));
  SessionKey key;  // any key: sealing adds the same bytes for every key
  MIMIC_ASSIGN_OR_RETURN(Tally sealed, Run(bundles, audio, rate, o, &key));
  r.datagrams = plain.datagrams;
  r.shared_fraction = plain.datagrams > 0 ? static_cast<double>(plain.shared) / plain.datagrams : 0;
  r.packets_per_s = r.duration_s > 0 ? plain.datagrams / r.duration_s : 0;
  r.face_kbps = Kbps(plain.face, r.duration_s);
  r.voice_kbps = Kbps(plain.voice, r.duration_s);
  const double n = static_cast<double>(plain.datagrams);
  r.wire_kbps_ipv4 = Kbps(plain.wire + n * kIpv4UdpBytes, r.duration_s);
  r.wire_kbps_ipv6 = Kbps(plain.wire + n * kIpv6UdpBytes, r.duration_s);
  r.sealed_wire_kbps_ipv4 =
      Kbps(sealed.wire + static_cast<double>(sealed.datagrams) * kIpv4UdpBytes, r.duration_s);
  r.framing_kbps_ipv4 = r.wire_kbps_ipv4 - r.face_kbps - r.voice_kbps;
  r.framing_kbps_ipv6 = r.wire_kbps_ipv6 - r.face_kbps - r.voice_kbps;
  r.sealed_framing_kbps_ipv4 = r.sealed_wire_kbps_ipv4 - r.face_kbps - r.voice_kbps;
  if (!plain.parts_match || !sealed.parts_match)
    return Internal("the framing parts do not add up to the datagrams sent");
  auto per = [](VoiceFramingParts p, int64_t n) {
    const double k = n > 0 ? 1.0 / static_cast<double>(n) : 0;
    for (double* v : {&p.kind, &p.session, &p.seal_tag, &p.time, &p.face_header, &p.audio_header,
                      &p.redundant_payload})
      *v *= k;
    return p;
  };
  r.parts = per(plain.parts, plain.datagrams);
  r.sealed_parts = per(sealed.parts, sealed.datagrams);
  return r;
}

}  // namespace mimic

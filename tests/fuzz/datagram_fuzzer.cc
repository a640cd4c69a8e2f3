// Fuzz target: arbitrary datagrams against validation, both session state
// machines (with an open session, so deep paths are reachable) and the
// playout behind them.
//
// Input: byte 0 selects the mode, the rest is the datagram.
//   bit 0  both sides use a (fixed) key
//   bit 1  the harness treats the rest as an inner Datagram: if it parses,
//          its session id is set to the live one, and (with a key) it is
//          sealed under the live session with the sequence from bytes 1-2
//   bit 2  delivered from a third address instead of the bound peer
//   bit 3  voice: the session carries Codec2 1300 audio, whose blocks are
//          unpacked and decoded
//   bit 4  (wire v5) the rest is a compact FramePacket: unkeyed, bytes 1-8
//          (after its kind byte) are replaced by the live session id;
//          keyed, everything after the kind byte is the plaintext, sealed
//          under the live session (sequence from its first two bytes).
//          With bit 1, an inner FramePacket goes out compact, as a v5
//          sender sends it (else as a v4 protobuf Datagram).
// Invariants checked: nothing crashes, every rejected datagram is counted
// once, the playout output is always finite and in range.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "common/audio/speech_codec.h"
#include "common/transport/datagram.h"
#include "common/transport/receiver_session.h"
#include "common/transport/sender_session.h"
#include "common/transport/wire_limits.h"
#include "receiver/playout/playout_pipeline.h"

#include <google/protobuf/stubs/logging.h>

namespace {

using namespace mimic;

// Frames straight from the payload bytes (float32 each), so hostile values
// (NaN, huge) reach the playout.
class BytesDecoder final : public BundleDecoder {
 public:
  Status Decode(const EncodedBundle& b, std::vector<MotorFrame>* frames) override {
    for (uint32_t k = 0; k < b.frame_count; ++k) {
      MotorFrame f;
      f.frame_number = b.first_frame + k;
      f.capture_time_us = b.capture_time_us + static_cast<Micros>(k) * b.frame_interval_us;
      for (int i = 0; i < kNumControls; ++i) {
        const size_t at = (k * kNumControls + i) * 4;
        if (at + 4 > b.payload.size()) break;
        float v;
        std::memcpy(&v, b.payload.data() + at, 4);
        f.motor[i] = v;
      }
      frames->push_back(f);
    }
    return Status::Ok();
  }
  void Reset() override {}
  bool DecodesAlone(const EncodedBundle& b) const override { return b.starts_with_intra; }
};

void Check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t mode = data[0];
  std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);

  SessionConfig config;
  if (mode & 1) {
    SessionKey key;
    for (size_t i = 0; i < key.bytes.size(); ++i) key.bytes[i] = static_cast<uint8_t>(i * 7 + 1);
    config.key = key;
  }
  if (mode & 8) config.audio_mode = AudioMode::kCodec2_1300;
  const PeerAddress sender_addr = *ParsePeerAddress("10.0.0.1", 4000);
  const PeerAddress receiver_addr = *ParsePeerAddress("10.0.0.2", 5004);
  const PeerAddress third = *ParsePeerAddress("10.0.0.3", 4000);
  SenderSession sender(config, receiver_addr);
  ReceiverSession receiver(config);
  Outbox to_rx, to_tx;
  std::vector<EncodedBundle> bundles;
  std::vector<EncodedAudio> audio;
  Micros now = 1'000'000;
  sender.Start(now, &to_rx);
  // Hello → Challenge → Hello with the cookie → Accept.
  for (int leg = 0; leg < 2; ++leg) {
    for (auto& o : to_rx) receiver.OnDatagram(sender_addr, o.bytes, now, &to_tx, &bundles);
    to_rx.clear();
    for (auto& o : to_tx) sender.OnDatagram(receiver_addr, o.bytes, now, &to_rx);
    to_tx.clear();
  }
  Check(sender.state() == SenderSession::State::kOpen);
  const uint64_t sid = receiver.session_id();

  if (mode & 2) {
    google::protobuf::LogSilencer silence;
    wire::Datagram inner;
    if (inner.ParseFromString(bytes)) {
      if (inner.has_frames()) inner.mutable_frames()->set_session_id(sid);
      if (inner.has_keepalive()) inner.mutable_keepalive()->set_session_id(sid);
      if (inner.has_bye()) inner.mutable_bye()->set_session_id(sid);
      const uint64_t seq = size >= 3 ? (uint64_t{data[1]} << 8 | data[2]) : 1;
      const SessionKey* key = config.key ? &*config.key : nullptr;
      const bool handshake =
          inner.has_hello() || inner.has_accept() || inner.has_reject() || inner.has_challenge();
      if ((mode & 16) && inner.has_frames() && !ValidateMessage(inner)) {
        bytes = EncodeFramePacket(inner.frames(), key, sid, seq);
      } else {
        bytes = EncodeDatagram(inner, key, Direction::kSenderToReceiver, handshake ? 0 : sid, seq);
      }
    }
  } else if ((mode & 16) && !bytes.empty()) {
    if (!(mode & 1)) {
      if (bytes.size() < 9) bytes.resize(9, '\0');
      for (int i = 0; i < 8; ++i) bytes[1 + i] = static_cast<char>(sid >> (8 * i));
    } else {
      const uint64_t seq = size >= 3 ? (uint64_t{data[1]} << 8 | data[2]) + 1 : 1;
      std::string plain = bytes;  // kind byte and body
      std::string sealed(1, '\x07');
      for (uint64_t v = seq; ; v >>= 7) {
        if (v < 0x80) { sealed.push_back(static_cast<char>(v)); break; }
        sealed.push_back(static_cast<char>((v & 0x7f) | 0x80));
      }
      sealed += SealBytes(*config.key, Direction::kSenderToReceiver, sid, seq, plain);
      bytes = std::move(sealed);
    }
  }

  const PeerAddress from = (mode & 4) ? third : sender_addr;
  PlayoutPipeline pipe(std::make_unique<BytesDecoder>());
  for (int round = 0; round < 2; ++round) {  // twice: the second is a replay
    const uint64_t rejected_before = receiver.counters().rejected_total();
    const uint64_t received_before = receiver.counters().datagrams_received;
    receiver.OnDatagram(from, bytes, now, &to_tx, &bundles, &audio);
    const uint64_t dr = receiver.counters().rejected_total() - rejected_before;
    const uint64_t da = receiver.counters().datagrams_received - received_before;
    Check(dr + da == 1);  // every datagram is either used or counted, once
    sender.OnDatagram(receiver_addr, bytes, now, &to_rx);
    for (auto& b : bundles) pipe.PushBundle(std::move(b), now);
    bundles.clear();
    for (const EncodedAudio& a : audio) {
      Check(receiver.audio_mode() == AudioMode::kCodec2_1300);
      auto frames = UnpackAudioFrames(receiver.audio_mode(), a.payload, a.frame_count);
      if (!frames.ok()) continue;
      auto decoder = CreateSpeechDecoder(receiver.audio_mode());
      for (const std::string& f : *frames) {
        auto pcm = (*decoder)->Decode(f);
        Check(!pcm.ok() || pcm->size() == 320);
      }
    }
    audio.clear();
    now += 20'000;
    const RenderedFrame r = pipe.Render(now);
    Check(IsInRange(r.motor));
    receiver.OnTimer(now, &to_tx);
    sender.OnTimer(now, &to_rx);
  }
  for (const auto& o : to_tx) Check(o.bytes.size() <= kMaxDatagramBytes);
  for (const auto& o : to_rx) Check(o.bytes.size() <= kMaxDatagramBytes);
  Check(pipe.buffered_frames() <= Playout::kMaxFrames);
  return 0;
}

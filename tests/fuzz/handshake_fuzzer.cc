// Fuzz target: the handshake. A genuine Hello is mutated by the input and
// given to a listening receiver; its genuine replies (Challenge, Accept or Reject) are
// mutated by the rest of the input and given to the sender. The input is
// also fed raw to both as a datagram. With bit 0 of byte 0 set, both sides
// use a key; bit 1 gives the receiver a different muscle set so the Reject
// path is taken.
//
// Input: [mode][n][n bytes XORed over the Hello][rest XORed over replies].
// Invariants: no crash; an open sender has a non-zero session id equal to
// the receiver's; every reply fits kMaxDatagramBytes.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "common/transport/datagram.h"
#include "common/transport/receiver_session.h"
#include "common/transport/sender_session.h"
#include "common/transport/wire_limits.h"

namespace {

using namespace mimic;

void Check(bool ok) {
  if (!ok) std::abort();
}

std::string XorOver(std::string bytes, const uint8_t* mask, size_t n) {
  for (size_t i = 0; i < n && i < bytes.size(); ++i) bytes[i] ^= static_cast<char>(mask[i]);
  // Mask bytes beyond the message extend it (truncation comes from 0xff
  // patterns failing to parse, extension from here).
  for (size_t i = bytes.size(); i < n; ++i) bytes.push_back(static_cast<char>(mask[i]));
  return bytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const uint8_t mode = data[0];
  const size_t n = std::min<size_t>(data[1], size - 2);
  const uint8_t* hello_mask = data + 2;
  const uint8_t* reply_mask = data + 2 + n;
  const size_t reply_n = size - 2 - n;

  SessionConfig sc;
  if (mode & 1) {
    SessionKey key;
    key.bytes.fill(0x5a);
    sc.key = key;
  }
  SessionConfig rc = sc;
  if (mode & 2) rc.muscle_set_id ^= 1;
  const PeerAddress sender_addr = *ParsePeerAddress("10.0.0.1", 4000);
  const PeerAddress receiver_addr = *ParsePeerAddress("::1", 5004);
  SenderSession sender(sc, receiver_addr);
  ReceiverSession receiver(rc);
  Outbox to_rx, to_tx;
  std::vector<EncodedBundle> bundles;
  Micros now = 5'000'000;

  sender.Start(now, &to_rx);
  Check(to_rx.size() == 1);
  const std::string hello = XorOver(to_rx[0].bytes, hello_mask, n);
  to_rx.clear();
  receiver.OnDatagram(sender_addr, hello, now, &to_tx, &bundles);
  for (const auto& o : to_tx) {
    Check(o.bytes.size() <= kMaxDatagramBytes);
    sender.OnDatagram(receiver_addr, XorOver(o.bytes, reply_mask, reply_n), now, &to_rx);
  }
  to_tx.clear();
  // Raw input as a datagram to both sides.
  const std::string raw(reinterpret_cast<const char*>(data), size);
  receiver.OnDatagram(sender_addr, raw, now, &to_tx, &bundles);
  sender.OnDatagram(receiver_addr, raw, now, &to_rx);
  // Let the timers run a few seconds: retries, keepalives, timeouts.
  for (int i = 0; i < 200; ++i) {
    now += 20'000;
    sender.OnTimer(now, &to_rx);
    receiver.OnTimer(now, &to_tx);
    for (const auto& o : to_rx) {
      Check(o.bytes.size() <= kMaxDatagramBytes);
      receiver.OnDatagram(sender_addr, o.bytes, now, &to_tx, &bundles);
    }
    to_rx.clear();
    for (const auto& o : to_tx) {
      Check(o.bytes.size() <= kMaxDatagramBytes);
      sender.OnDatagram(receiver_addr, o.bytes, now, &to_rx);
    }
    to_tx.clear();
  }
  if (sender.state() == SenderSession::State::kOpen) {
    Check(sender.session_id() != 0);
    Check(receiver.state() == ReceiverSession::State::kOpen);
    Check(sender.session_id() == receiver.session_id());
  }
  // Unmutated, compatible peers must have connected by now.
  if (n == 0 && reply_n == 0 && !(mode & 2)) Check(sender.state() == SenderSession::State::kOpen);
  if (mode & 2) Check(sender.state() != SenderSession::State::kOpen);
  return 0;
}

// Sessions over real UDP sockets on loopback: connecting in any start
// order, restarts, IPv6, who gets in, and hostile datagrams.
#include <gtest/gtest.h>

#include <boost/asio/ip/udp.hpp>

#include "common/transport/datagram.h"
#include "tests/tools/impairment_relay.h"
#include "tests/integration/loopback_harness.h"

namespace mimic::testing {
namespace {

using namespace std::chrono_literals;
namespace asio = boost::asio;

bool Open(ReceiverNode& rx) { return rx.link->snapshot().state == ReceiverSession::State::kOpen; }
bool Open(SenderNode& tx) { return tx.link->snapshot().state == SenderSession::State::kOpen; }

// A port that was free a moment ago (bound and released).
uint16_t FreePort() {
  asio::io_context io;
  asio::ip::udp::socket s(io, asio::ip::udp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  return s.local_endpoint().port();
}

// Sends raw bytes from a fresh socket (a third address).
void SendFromThirdAddress(const PeerAddress& to, const std::string& bytes) {
  asio::io_context io;
  asio::ip::udp::socket s(io, asio::ip::udp::endpoint(to.is_v6 ? asio::ip::udp::v6()
                                                               : asio::ip::udp::v4(), 0));
  s.send_to(asio::buffer(bytes), ToAsio(to));
}

// Renders for `d` and returns the largest distance from neutral seen.
float MaxDeviationFromNeutral(ReceiverNode& rx, std::chrono::milliseconds d) {
  float worst = 0.f;
  const auto end = std::chrono::steady_clock::now() + d;
  while (std::chrono::steady_clock::now() < end) {
    const RenderedFrame r = rx.pipe->Render(SteadyClock::Get().NowMicros());
    worst = std::max(worst, (r.motor - NeutralMotorVector()).cwiseAbs().maxCoeff());
    std::this_thread::sleep_for(10ms);
  }
  return worst;
}

TEST(LoopbackTest, FramesFlowAndThePlayoutFollowsTheStream) {
  auto rx = ReceiverNode::Start("127.0.0.1", 0);
  ASSERT_TRUE(rx.ok());
  auto tx = SenderNode::Start((*rx)->address());
  ASSERT_TRUE(tx.ok());
  ASSERT_TRUE(WaitFor([&] { return Open(**rx) && Open(**tx); }, 3s));
  ASSERT_TRUE(WaitFor([&] { return (*rx)->pipe->counters().frames_received >= 30; }, 3s));
  EXPECT_GT(MaxDeviationFromNeutral(**rx, 300ms), 0.1f);
  // The receiver's counters reach the sender in keepalives.
  EXPECT_TRUE(WaitFor([&] {
    (*rx)->link->SetPlayoutCounters((*rx)->pipe->counters());
    return (*tx)->link->snapshot().peer_report.frames_received() > 0;
  }, 3s));
}

TEST(LoopbackTest, SenderStartedBeforeTheReceiverConnectsByItself) {
  const uint16_t port = FreePort();
  auto tx = SenderNode::Start(*ParsePeerAddress("127.0.0.1", port));
  ASSERT_TRUE(tx.ok());
  std::this_thread::sleep_for(1500ms);  // hellos go nowhere (ICMP unreachable)
  EXPECT_FALSE(Open(**tx));
  auto rx = ReceiverNode::Start("127.0.0.1", port);
  ASSERT_TRUE(rx.ok()) << rx.status().ToString();
  // The back-off is capped at 2 s × 1.25.
  EXPECT_TRUE(WaitFor([&] { return Open(**tx) && Open(**rx); }, 4s));
  EXPECT_TRUE(WaitFor([&] { return (*rx)->pipe->counters().frames_received > 0; }, 2s));
}

TEST(LoopbackTest, ReceiverRestartIsRecoveredWithNoUserAction) {
  const uint16_t port = FreePort();
  auto rx = ReceiverNode::Start("127.0.0.1", port);
  ASSERT_TRUE(rx.ok());
  auto tx = SenderNode::Start((*rx)->address());
  ASSERT_TRUE(tx.ok());
  ASSERT_TRUE(WaitFor([&] { return Open(**tx); }, 3s));
  const uint64_t first = (*tx)->link->snapshot().session_id;
  rx->reset();  // receiver process gone
  std::this_thread::sleep_for(300ms);
  auto rx2 = ReceiverNode::Start("127.0.0.1", port);
  ASSERT_TRUE(rx2.ok()) << rx2.status().ToString();
  // Its first unknown-session frame gets a Bye; the sender re-hellos at once
  // (well before the 3 s peer timeout).
  EXPECT_TRUE(WaitFor([&] {
    const auto s = (*tx)->link->snapshot();
    return s.state == SenderSession::State::kOpen && s.session_id != first && Open(**rx2);
  }, 2500ms));
  EXPECT_TRUE(WaitFor([&] { return (*rx2)->pipe->counters().frames_received > 0; }, 2s));
}

TEST(LoopbackTest, SenderRestartIsRecoveredWithNoUserAction) {
  auto rx = ReceiverNode::Start("127.0.0.1", 0);
  ASSERT_TRUE(rx.ok());
  auto tx = SenderNode::Start((*rx)->address());
  ASSERT_TRUE(tx.ok());
  ASSERT_TRUE(WaitFor([&] { return Open(**tx); }, 3s));
  const uint64_t first = (*rx)->link->snapshot().session_id;
  tx->reset();  // no Bye: the process died
  // A new sender, from a new ephemeral port: the receiver is bound to the
  // old one until the peer timeout, then accepts the new sender.
  auto tx2 = SenderNode::Start((*rx)->address());
  ASSERT_TRUE(tx2.ok());
  EXPECT_TRUE(WaitFor([&] {
    const auto s = (*rx)->link->snapshot();
    return Open(**tx2) && s.session_id != first && s.session_id == (*tx2)->link->snapshot().session_id;
  }, 6s));
  EXPECT_GT((*rx)->link->snapshot().counters.rejected_for(RejectReason::kWrongPeer), 0u);
}

TEST(LoopbackTest, PeerLossEasesTheFaceToNeutral) {
  auto rx = ReceiverNode::Start("127.0.0.1", 0);
  ASSERT_TRUE(rx.ok());
  auto tx = SenderNode::Start((*rx)->address());
  ASSERT_TRUE(tx.ok());
  ASSERT_TRUE(WaitFor([&] { return (*rx)->pipe->counters().frames_received > 30; }, 3s));
  tx->reset();
  ASSERT_TRUE(WaitFor([&] { return !Open(**rx); }, 4s));
  EXPECT_LT(MaxDeviationFromNeutral(**rx, 200ms) , 1.f);  // still easing is fine
  std::this_thread::sleep_for(600ms);
  EXPECT_LT(MaxDeviationFromNeutral(**rx, 100ms), 1e-6f);
}

// What the far-face window's title and the status lines say (issue 18:
// the window showed the same face whether a peer was there or not).
TEST(LoopbackTest, TheCallStateSaysWaitingThenConnectedThenPeerLost) {
  auto rx = ReceiverNode::Start("127.0.0.1", 0);
  ASSERT_TRUE(rx.ok());
  auto state = [&] { return (*rx)->source->call_state(); };
  auto phase = [&] { return (*rx)->source->call_status().phase; };
  EXPECT_EQ(state().rfind("waiting for the peer on 127.0.0.1:", 0), 0u) << state();
  EXPECT_EQ(phase(), CallPhase::kWaiting);
  EXPECT_EQ((*rx)->source->call_status().address, (*rx)->address().ToString());
  auto tx = SenderNode::Start((*rx)->address());
  ASSERT_TRUE(tx.ok());
  EXPECT_TRUE(WaitFor([&] { return state().rfind("connected: ", 0) == 0; }, 3s)) << state();
  // What the window draws: the phase and who (the far-face card).
  const CallStatus connected = (*rx)->source->call_status();
  EXPECT_EQ(connected.phase, CallPhase::kConnected);
  EXPECT_FALSE(connected.peer.empty());
  EXPECT_EQ(connected.text, state());
  tx->reset();
  EXPECT_TRUE(WaitFor([&] { return state().rfind("peer lost: ", 0) == 0; }, 5s)) << state();
  EXPECT_EQ(phase(), CallPhase::kPeerLost);
  EXPECT_EQ((*rx)->source->call_status().peer, connected.peer);
}

TEST(LoopbackTest, Ipv6LoopbackWorks) {
  auto rx = ReceiverNode::Start("::1", 0);
  if (!rx.ok()) GTEST_SKIP() << "::1 unavailable: " << rx.status().ToString();
  EXPECT_TRUE((*rx)->address().is_v6);
  auto tx = SenderNode::Start((*rx)->address());
  ASSERT_TRUE(tx.ok()) << tx.status().ToString();
  EXPECT_TRUE(WaitFor([&] { return Open(**tx) && Open(**rx); }, 3s));
  EXPECT_TRUE(WaitFor([&] { return (*rx)->pipe->counters().frames_received >= 10; }, 3s));
  EXPECT_TRUE((*rx)->link->snapshot().peer.is_v6);
}

TEST(LoopbackTest, BusyPortIsAClearError) {
  auto rx = ReceiverNode::Start("127.0.0.1", 0);
  ASSERT_TRUE(rx.ok());
  auto again = ReceiverNode::Start("127.0.0.1", (*rx)->address().port);
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(again.status().message().find("cannot bind UDP 127.0.0.1:"), std::string::npos)
      << again.status().message();
  EXPECT_FALSE(ReceiverNode::Start("not-an-address", 0).ok());
}

TEST(LoopbackTest, PacketFromAThirdAddressIsIgnoredAndCounted) {
  auto rx = ReceiverNode::Start("127.0.0.1", 0);
  ASSERT_TRUE(rx.ok());
  RelayNode relay_node((*rx)->address(), 1);
  ImpairmentRelay& relay = relay_node.relay;
  auto tx = SenderNode::Start(relay.address());
  ASSERT_TRUE(tx.ok());
  ASSERT_TRUE(WaitFor([&] { return (*rx)->pipe->counters().frames_received > 10; }, 3s));
  // A real frame packet of this session, sent from elsewhere.
  const std::string real = relay.RecentToReceiver().back();
  const uint64_t before = (*rx)->pipe->counters().frames_received +
                          (*rx)->pipe->counters().frames_duplicate;
  for (int i = 0; i < 5; ++i) SendFromThirdAddress((*rx)->address(), real);
  EXPECT_TRUE(WaitFor([&] {
    return (*rx)->link->snapshot().counters.rejected_for(RejectReason::kWrongPeer) == 5;
  }, 2s));
  const Counters c = (*rx)->pipe->counters();
  // None of the five reached the jitter buffer (not even as duplicates).
  EXPECT_EQ(c.frames_duplicate, 0u);
  EXPECT_GE(c.frames_received + c.frames_duplicate, before);
  EXPECT_TRUE(Open(**tx));
}

TEST(LoopbackTest, TruncatedOversizedAndGarbageDatagramsAreDroppedAndCounted) {
  auto rx = ReceiverNode::Start("127.0.0.1", 0);
  ASSERT_TRUE(rx.ok());
  RelayNode relay_node((*rx)->address(), 2);
  ImpairmentRelay& relay = relay_node.relay;
  auto tx = SenderNode::Start(relay.address());
  ASSERT_TRUE(tx.ok());
  ASSERT_TRUE(WaitFor([&] { return (*rx)->pipe->counters().frames_received > 10; }, 3s));
  const std::string real = relay.RecentToReceiver().back();
  // From the bound peer's own address, so only validation can stop them.
  // Truncated inside its bundle's header (a cut inside the payload, which
  // runs to the end of a face-only packet since v7, is the codec's to
  // refuse: CompactFramingTest.EveryTruncationAndAnyTrailingByteIsRefused).
  relay.InjectToReceiver(real.substr(0, 12));                       // truncated
  relay.InjectToReceiver(std::string(kMaxDatagramBytes + 300, 'A'));  // oversized
  relay.InjectToReceiver(std::string(1500, '\0'));                  // oversized zeros
  std::mt19937 rng(5);
  for (int i = 0; i < 20; ++i) {
    std::string junk(1 + rng() % 200, '\0');
    for (char& ch : junk) ch = static_cast<char>(rng());
    junk[0] = static_cast<char>(0xfe);  // wire type 6: no protobuf tag, no compact kind (111)
    relay.InjectToReceiver(junk);
  }
  EXPECT_TRUE(WaitFor([&] {
    const Counters c = (*rx)->link->snapshot().counters;
    return c.rejected_for(RejectReason::kOversized) == 2 &&
           c.rejected_for(RejectReason::kMalformed) == 21;
  }, 2s)) << (*rx)->link->snapshot().counters.Summary();
  // The session carries on.
  const uint64_t n = (*rx)->pipe->counters().frames_received;
  EXPECT_TRUE(WaitFor([&] { return (*rx)->pipe->counters().frames_received > n + 10; }, 2s));
}

class KeyedLoopbackTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    key_ = new SessionKey(*DeriveSessionKey("shared secret for the test"));
    wrong_ = new SessionKey(*DeriveSessionKey("not the shared secret"));
  }
  static SessionConfig With(const SessionKey* k) {
    SessionConfig c;
    c.key = *k;
    return c;
  }
  static inline SessionKey* key_ = nullptr;
  static inline SessionKey* wrong_ = nullptr;
};

TEST_F(KeyedLoopbackTest, SenderWithoutTheKeyNeverGetsIn) {
  auto rx = ReceiverNode::Start("127.0.0.1", 0, With(key_));
  ASSERT_TRUE(rx.ok());
  auto plain = SenderNode::Start((*rx)->address());
  auto wrong = SenderNode::Start((*rx)->address(), With(wrong_));
  ASSERT_TRUE(plain.ok() && wrong.ok());
  std::this_thread::sleep_for(1500ms);
  EXPECT_FALSE(Open(**rx));
  EXPECT_FALSE(Open(**plain));
  EXPECT_FALSE(Open(**wrong));
  EXPECT_GE((*rx)->link->snapshot().counters.rejected_for(RejectReason::kAuthFailed), 4u);
}

TEST_F(KeyedLoopbackTest, ForgedAlteredAndReplayedPacketsAreRejectedAndNeverMoveTheFace) {
  auto rx = ReceiverNode::Start("127.0.0.1", 0, With(key_));
  ASSERT_TRUE(rx.ok());
  RelayNode relay_node((*rx)->address(), 3);
  ImpairmentRelay& relay = relay_node.relay;
  auto tx = SenderNode::Start(relay.address(), With(key_));
  ASSERT_TRUE(tx.ok());
  ASSERT_TRUE(WaitFor([&] { return (*rx)->pipe->counters().frames_received > 20; }, 4s));
  // Capture real sealed frame packets, then stop the stream: the session
  // stays open on keepalives and the face settles at neutral.
  const auto captured = relay.RecentToReceiver();
  (*tx)->producing = false;
  std::this_thread::sleep_for(1000ms);
  ASSERT_TRUE(Open(**rx));
  ASSERT_LT(MaxDeviationFromNeutral(**rx, 100ms), 1e-6f);
  const uint64_t sid = (*rx)->link->snapshot().session_id;
  const Counters before = (*rx)->link->snapshot().counters;
  const uint64_t frames_before = (*rx)->pipe->counters().frames_received;

  int replayed = 0, altered = 0;
  for (const std::string& p : captured) {
    relay.InjectToReceiver(p);  // replayed verbatim
    // A replayed handshake (session 0) from the bound peer is answered as a
    // retransmitted Hello; every session packet (the frame packets are
    // compact, v5) must hit the replay window.
    if (IsCompactFramePacket(p)) {
      ++replayed;
    } else {
      wire::Datagram outer;
      ASSERT_TRUE(outer.ParseFromString(p));
      ASSERT_TRUE(outer.has_sealed());
      if (outer.sealed().session_id() != 0) ++replayed;
    }
    std::string bad = p;
    bad[bad.size() - 5] ^= 0x20;  // altered ciphertext/tag
    relay.InjectToReceiver(bad);
    ++altered;
  }
  ASSERT_GE(replayed, 5);
  // Forged: a frame packet moving the jaw wide open, with the live session
  // id, as plaintext and sealed under the wrong key.
  std::vector<MotorFrame> frames(3);
  for (uint32_t k = 0; k < 3; ++k) {
    frames[k].frame_number = (*tx)->frames_made + 30 + k;
    frames[k].capture_time_us = SteadyClock::Get().NowMicros();
    frames[k].motor[kJawOpen] = 1.f;
  }
  wire::Datagram forged;
  forged.mutable_frames()->set_session_id(sid);
  FillPacketFromBundle(RawEncode(frames, kFrameIntervalUs, true), forged.mutable_frames());
  relay.InjectToReceiver(forged.SerializeAsString());
  relay.InjectToReceiver(
      EncodeDatagram(forged, wrong_, Direction::kSenderToReceiver, sid, 1u << 30));
  relay.InjectToReceiver(EncodeFramePacket(forged.frames(), wrong_, sid, 1u << 30));
  const int forged_count = 3;

  EXPECT_TRUE(WaitFor([&] {
    const Counters c = (*rx)->link->snapshot().counters;
    return c.rejected_for(RejectReason::kAuthFailed) -
                   before.rejected_for(RejectReason::kAuthFailed) ==
               static_cast<uint64_t>(altered + forged_count);
  }, 2s)) << (*rx)->link->snapshot().counters.Summary();
  const Counters after = (*rx)->link->snapshot().counters;
  EXPECT_EQ(after.rejected_for(RejectReason::kReplay) - before.rejected_for(RejectReason::kReplay),
            static_cast<uint64_t>(replayed));
  EXPECT_EQ(after.bundles_received, before.bundles_received);
  EXPECT_LT(MaxDeviationFromNeutral(**rx, 300ms), 1e-6f);
  EXPECT_EQ((*rx)->pipe->counters().frames_received, frames_before);
  EXPECT_EQ((*rx)->link->snapshot().session_id, sid);
}

}  // namespace
}  // namespace mimic::testing

// The session state machines driven by hand-set times, with datagrams passed
// between them in memory (no sockets, no sleeping).
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "common/transport/datagram.h"
#include "common/transport/receiver_session.h"
#include "common/transport/sender_session.h"

namespace mimic {
namespace {

PeerAddress Addr(const char* host, uint16_t port) { return *ParsePeerAddress(host, port); }

EncodedBundle Bundle(uint32_t first) {
  EncodedBundle b;
  b.first_frame = first;
  b.frame_count = 2;
  b.capture_time_us = 1000 + first * 33333;
  b.frame_interval_us = 33333;
  b.starts_with_intra = true;
  b.payload = "xyz";
  return b;
}

// Two sessions and an in-memory network between them.
struct Pair {
  explicit Pair(SessionConfig sc = {}, SessionConfig rc = {})
      : sender(sc, kReceiverAddr), receiver(std::make_unique<ReceiverSession>(rc)) {}

  static inline const PeerAddress kSenderAddr = Addr("10.0.0.1", 4000);
  static inline const PeerAddress kReceiverAddr = Addr("10.0.0.2", 5004);

  // Delivers everything queued, both ways, until quiet. `drop` may discard.
  void Pump(std::function<bool(const Outgoing&)> drop = nullptr) {
    for (int round = 0; round < 10 && (!to_receiver.empty() || !to_sender.empty()); ++round) {
      Outbox a;
      a.swap(to_receiver);
      for (auto& o : a) {
        last_to_receiver.push_back(o.bytes);
        if (drop && drop(o)) continue;
        receiver->OnDatagram(kSenderAddr, o.bytes, now, &to_sender, &bundles, &audio);
      }
      Outbox b;
      b.swap(to_sender);
      for (auto& o : b) {
        if (drop && drop(o)) continue;
        EXPECT_EQ(o.to, kSenderAddr);
        sender.OnDatagram(kReceiverAddr, o.bytes, now, &to_receiver);
      }
    }
  }
  void Advance(Micros dt, std::function<bool(const Outgoing&)> drop = nullptr) {
    // Step in 20 ms ticks like the links do.
    for (Micros t = 0; t < dt; t += 20'000) {
      now += 20'000;
      sender.OnTimer(now, &to_receiver);
      receiver->OnTimer(now, &to_sender);
      Pump(drop);
    }
  }

  Micros now = 1'000'000;
  SenderSession sender;
  std::unique_ptr<ReceiverSession> receiver;
  Outbox to_receiver, to_sender;
  std::vector<EncodedBundle> bundles;
  std::vector<EncodedAudio> audio;
  std::vector<std::string> last_to_receiver;
};

// Decodes a FramePacket datagram `sender` queued as its receiver would (v5
// compact framing: the receiver knows the session id, audio mode and
// clock).
std::optional<RejectReason> DecodeSent(const std::string& bytes, const SenderSession& sender,
                                       Micros now, DecodedDatagram* out,
                                       const SessionKey* key = nullptr) {
  CompactContext c;
  c.session_id = sender.session_id();
  c.audio_mode = sender.audio_mode();
  c.expected_sender_time_us = now;
  return DecodeDatagram(bytes, key, Direction::kSenderToReceiver, out, &c);
}

// Events of one kind taken from a session so far.
template <typename Session>
std::vector<SessionEvent> EventsOf(Session& s, SessionEventKind kind) {
  std::vector<SessionEvent> out;
  for (auto& e : s.TakeEvents()) {
    if (e.kind == kind) out.push_back(e);
  }
  return out;
}

TEST(SessionTest, HandshakeOpensBothSidesWithTheSameSessionId) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  EXPECT_EQ(p.sender.state(), SenderSession::State::kHelloSent);
  p.Pump();
  ASSERT_EQ(p.sender.state(), SenderSession::State::kOpen);
  ASSERT_EQ(p.receiver->state(), ReceiverSession::State::kOpen);
  EXPECT_NE(p.sender.session_id(), 0u);
  EXPECT_EQ(p.sender.session_id(), p.receiver->session_id());
  EXPECT_EQ(p.receiver->peer(), Pair::kSenderAddr);
  auto events = p.sender.TakeEvents();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SessionEventKind::kConnected);
}

TEST(SessionTest, BundlesFlowOnceOpenAndAreDroppedBefore) {
  Pair p;
  EXPECT_FALSE(p.sender.SendBundle(Bundle(0), p.now, &p.to_receiver));
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_TRUE(p.sender.SendBundle(Bundle(10), p.now, &p.to_receiver));
  p.Pump();
  ASSERT_EQ(p.bundles.size(), 1u);
  EXPECT_EQ(p.bundles[0].first_frame, 10u);
  EXPECT_EQ(p.bundles[0].payload, "xyz");
  EXPECT_TRUE(p.bundles[0].starts_with_intra);
}

TEST(SessionTest, HelloRetriesBackOffExponentiallyWithJitterUpToTheCap) {
  SessionConfig c;
  c.seed = 42;
  SenderSession s(c, Pair::kReceiverAddr);
  Outbox out;
  Micros now = 0;
  s.Start(now, &out);
  std::vector<Micros> sent_at = {0};
  for (now = 0; now < 20'000'000; now += 10'000) {
    const size_t before = out.size();
    s.OnTimer(now, &out);
    if (out.size() > before) sent_at.push_back(now);
  }
  ASSERT_GE(sent_at.size(), 8u);
  // 200 ms × 2^k, ±25 %, capped at 2 s (+25 %).
  for (size_t k = 1; k < sent_at.size(); ++k) {
    const double gap = static_cast<double>(sent_at[k] - sent_at[k - 1]);
    const double base = std::min(2e6, 2e5 * static_cast<double>(1 << std::min<size_t>(k - 1, 16)));
    EXPECT_GE(gap, 0.75 * base - 10'000) << k;
    EXPECT_LE(gap, 1.25 * base + 10'000) << k;
  }
  // Not lock-step: two senders with different seeds retry at different times.
  c.seed = 43;
  SenderSession s2(c, Pair::kReceiverAddr);
  Outbox out2;
  s2.Start(0, &out2);
  EXPECT_NE(s.next_deadline(), s2.next_deadline());
}

TEST(SessionTest, MismatchedMuscleSetIsRejectedWithAReasonAndTheSenderKeepsTrying) {
  SessionConfig sc;
  sc.muscle_set_id = 12345;
  Pair p(sc);
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  EXPECT_EQ(p.receiver->state(), ReceiverSession::State::kListening);
  EXPECT_EQ(p.receiver->counters().rejected_for(RejectReason::kIncompatible), 1u);
  auto events = p.sender.TakeEvents();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SessionEventKind::kRejectedByPeer);
  EXPECT_NE(events[0].detail.find("muscle set 12345"), std::string::npos) << events[0].detail;
  EXPECT_EQ(p.sender.state(), SenderSession::State::kHelloSent);
  p.Advance(3'000'000);
  EXPECT_GT(p.receiver->counters().rejected_for(RejectReason::kIncompatible), 1u);
}

TEST(SessionTest, WrongVersionAndControlCountAreRefused) {
  for (int which = 0; which < 2; ++which) {
    SessionConfig sc;
    if (which == 0) sc.protocol_version = wire::PROTOCOL_VERSION_2;  // before v3's cookie
    if (which == 1) sc.control_count = 29;
    Pair p(sc);
    p.sender.Start(p.now, &p.to_receiver);
    p.Pump();
    EXPECT_EQ(p.receiver->state(), ReceiverSession::State::kListening) << which;
    EXPECT_EQ(p.sender.state(), SenderSession::State::kHelloSent) << which;
  }
}

// Wire v5 (the compact FramePacket) against v4 either way: one clear
// reason, naming both versions, and no session.
TEST(SessionTest, AVersion4PeerAndAVersion5PeerRefuseEachOther) {
  for (const bool old_sender : {true, false}) {
    SessionConfig old;
    old.protocol_version = wire::PROTOCOL_VERSION_4;
    SessionConfig v5;
    v5.protocol_version = wire::PROTOCOL_VERSION_5;
    Pair p(old_sender ? old : v5, old_sender ? v5 : old);
    p.sender.Start(p.now, &p.to_receiver);
    p.Pump();
    EXPECT_EQ(p.receiver->state(), ReceiverSession::State::kListening);
    auto events = EventsOf(p.sender, SessionEventKind::kRejectedByPeer);
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].detail,
              old_sender ? "protocol version 4, want 5" : "protocol version 5, want 4");
  }
}

// Wire v7 is bitstream 4 (as v6 was bitstream 3): a v6 build's bundles
// would open a session and then each be refused by the decoder (and a v6
// decoder refuses ours), so
// the handshake refuses the other version instead, with one line naming
// both, either way round; the receiver stays listening and counts it.
TEST(SessionTest, AVersion6HelloIsRefusedAtTheHandshakeByAVersion7Receiver) {
  for (const bool old_sender : {true, false}) {
    SessionConfig v6;
    v6.protocol_version = wire::PROTOCOL_VERSION_6;
    Pair p(old_sender ? v6 : SessionConfig{}, old_sender ? SessionConfig{} : v6);
    p.sender.Start(p.now, &p.to_receiver);
    p.Pump();
    EXPECT_EQ(p.receiver->state(), ReceiverSession::State::kListening);
    EXPECT_EQ(p.sender.state(), SenderSession::State::kHelloSent);
    EXPECT_EQ(p.receiver->counters().rejected_for(RejectReason::kIncompatible), 1u);
    auto events = EventsOf(p.sender, SessionEventKind::kRejectedByPeer);
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].detail,
              old_sender ? "protocol version 6, want 7" : "protocol version 7, want 6");
    const std::string line = EventLine(events[0]);  // what mimic-send prints
    EXPECT_EQ(line.substr(0, 18), "rejected by peer (") << line;
    EXPECT_EQ(line.substr(line.size() - events[0].detail.size() - 2), ": " + events[0].detail)
        << line;
    const auto refused = EventsOf(*p.receiver, SessionEventKind::kHelloRefused);
    ASSERT_EQ(refused.size(), 1u);
    EXPECT_EQ(refused[0].detail, events[0].detail);
  }
}

// The compact packets' 16-bit frame numbers and times are extended by the
// receiver: numbers that cross 2^16 and a call that runs past 65.5 s of
// milliseconds arrive as they were sent.
TEST(SessionTest, FrameNumbersAndTimesPastSixteenBitsArriveAsSent) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.sender.state(), SenderSession::State::kOpen);
  uint32_t first = 65'000;
  for (int i = 0; i < 400; ++i, first += 2) {
    EncodedBundle b = Bundle(first);
    b.starts_with_intra = i == 0;
    b.capture_time_us = p.now - 30'000;
    ASSERT_TRUE(p.sender.SendBundle(b, p.now, &p.to_receiver));
    p.Advance(200'000);  // 80 s in all
    ASSERT_EQ(p.bundles.size(), 1u) << i;
    EXPECT_EQ(p.bundles[0].first_frame, first);
    EXPECT_EQ(p.bundles[0].capture_time_us, b.capture_time_us / 1000 * 1000) << "to the ms";
    p.bundles.clear();
  }
  EXPECT_EQ(p.receiver->state(), ReceiverSession::State::kOpen);
}

TEST(SessionTest, PacketsFromAThirdAddressAreDroppedAndCounted) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_TRUE(p.sender.SendBundle(Bundle(1), p.now, &p.to_receiver));
  const std::string frame = p.to_receiver.back().bytes;
  Outbox out;
  p.receiver->OnDatagram(Addr("10.0.0.99", 4000), frame, p.now, &out, &p.bundles);
  p.receiver->OnDatagram(Addr("10.0.0.1", 4001), frame, p.now, &out, &p.bundles);
  EXPECT_TRUE(p.bundles.empty());
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(p.receiver->counters().rejected_for(RejectReason::kWrongPeer), 2u);
  // The user is told which address was refused, once, not per packet.
  const auto refused = EventsOf(*p.receiver, SessionEventKind::kWrongPeer);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].peer, Addr("10.0.0.99", 4000));
  EXPECT_NE(refused[0].detail.find("10.0.0.1:4000"), std::string::npos) << refused[0].detail;
  // And towards the sender.
  p.sender.OnDatagram(Addr("10.0.0.99", 5004), "junk", p.now, &out);
  EXPECT_EQ(p.sender.counters().rejected_for(RejectReason::kWrongPeer), 1u);
}

TEST(SessionTest, AnotherSessionIdIsDroppedAndCounted) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  wire::Datagram d;
  auto* f = d.mutable_frames();
  FillPacketFromBundle(Bundle(3), f);
  f->set_session_id(p.receiver->session_id() ^ 1);
  Outbox out;
  p.receiver->OnDatagram(Pair::kSenderAddr, d.SerializeAsString(), p.now, &out, &p.bundles);
  EXPECT_TRUE(p.bundles.empty());
  EXPECT_EQ(p.receiver->counters().rejected_for(RejectReason::kWrongSession), 1u);
}

TEST(SessionTest, KeepalivesHoldTheSessionOpen) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  const uint64_t sid = p.sender.session_id();
  p.Advance(10'000'000);
  EXPECT_EQ(p.sender.state(), SenderSession::State::kOpen);
  EXPECT_EQ(p.receiver->state(), ReceiverSession::State::kOpen);
  EXPECT_EQ(p.sender.session_id(), sid);
  EXPECT_GE(p.sender.rtt_us(), 0);
}

TEST(SessionTest, SilenceForThreeSecondsLosesThePeerAndTheSenderRehellos) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  p.sender.TakeEvents();
  p.receiver->TakeEvents();
  p.Advance(2'800'000, [](const Outgoing&) { return true; });
  EXPECT_EQ(p.sender.state(), SenderSession::State::kOpen);
  p.Advance(400'000, [](const Outgoing&) { return true; });
  EXPECT_EQ(p.sender.state(), SenderSession::State::kHelloSent);
  EXPECT_EQ(p.receiver->state(), ReceiverSession::State::kListening);
  EXPECT_EQ(p.receiver->TakeEvents().at(0).kind, SessionEventKind::kPeerLost);
  // The network heals: the next hello retry reconnects with a new session.
  p.Advance(3'000'000);
  EXPECT_EQ(p.sender.state(), SenderSession::State::kOpen);
  EXPECT_EQ(p.sender.session_id(), p.receiver->session_id());
}

TEST(SessionTest, ReceiverRestartIsRecoveredWithoutWaitingForTheTimeout) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  const uint64_t old_sid = p.sender.session_id();
  p.receiver = std::make_unique<ReceiverSession>(SessionConfig{});  // restarted, no state
  ASSERT_TRUE(p.sender.SendBundle(Bundle(5), p.now, &p.to_receiver));
  p.Pump();  // frame → unknown session → Bye → Hello → Accept
  EXPECT_EQ(p.sender.state(), SenderSession::State::kOpen);
  EXPECT_NE(p.sender.session_id(), old_sid);
  EXPECT_EQ(p.sender.session_id(), p.receiver->session_id());
}

TEST(SessionTest, SenderRestartWithANewNonceOpensANewSession) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  const uint64_t old_sid = p.receiver->session_id();
  p.receiver->TakeEvents();
  SenderSession restarted(SessionConfig{}, Pair::kReceiverAddr);
  Outbox out;
  restarted.Start(p.now, &out);
  // Hello → Challenge → Hello with the cookie → Accept.
  for (int round = 0; round < 2; ++round) {
    Outbox replies;
    p.receiver->OnDatagram(Pair::kSenderAddr, out.back().bytes, p.now, &replies, &p.bundles);
    for (auto& r : replies) restarted.OnDatagram(Pair::kReceiverAddr, r.bytes, p.now, &out);
  }
  EXPECT_NE(p.receiver->session_id(), old_sid);
  EXPECT_EQ(p.receiver->TakeEvents().at(0).kind, SessionEventKind::kPeerRestarted);
  EXPECT_EQ(restarted.state(), SenderSession::State::kOpen);
  EXPECT_EQ(restarted.session_id(), p.receiver->session_id());
}

TEST(SessionTest, LostAcceptIsResentForTheRetriedHello) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  int dropped = 0;
  p.Pump([&](const Outgoing& o) {
    DecodedDatagram dd;
    const bool accept = o.to == Pair::kSenderAddr &&
                        !DecodeDatagram(o.bytes, nullptr, Direction::kReceiverToSender, &dd) &&
                        dd.message.has_accept();
    return accept && dropped++ == 0;
  });
  ASSERT_EQ(dropped, 1);
  EXPECT_EQ(p.sender.state(), SenderSession::State::kHelloSent);
  EXPECT_EQ(p.receiver->state(), ReceiverSession::State::kOpen);
  const uint64_t sid = p.receiver->session_id();
  p.Advance(400'000);
  EXPECT_EQ(p.sender.state(), SenderSession::State::kOpen);
  EXPECT_EQ(p.sender.session_id(), sid);
}

TEST(SessionTest, ByeClosesAndTheSenderReconnects) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  p.receiver->Close("shutting down", &p.to_sender);
  p.Pump();
  // The sender saw Bye and immediately re-helloed; the receiver accepted.
  EXPECT_EQ(p.sender.state(), SenderSession::State::kOpen);
  EXPECT_EQ(p.receiver->state(), ReceiverSession::State::kOpen);
}

TEST(SessionTest, ReplayedHelloAfterTheSessionEndedIsRefused) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  const std::string hello = p.to_receiver[0].bytes;
  p.Pump();
  p.sender.Close("done", p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.receiver->state(), ReceiverSession::State::kListening);
  Outbox out;
  p.receiver->OnDatagram(Addr("10.0.0.66", 1), hello, p.now, &out, &p.bundles);
  EXPECT_EQ(p.receiver->state(), ReceiverSession::State::kListening);
  EXPECT_EQ(p.receiver->counters().rejected_for(RejectReason::kReplay), 1u);
}

TEST(SessionTest, AHelloWithoutTheReceiversCookieGetsAChallengeAndOpensNothing) {
  SenderSession s(SessionConfig{}, Pair::kReceiverAddr);
  ReceiverSession r(SessionConfig{});
  Outbox hello, replies;
  std::vector<EncodedBundle> bundles;
  s.Start(0, &hello);
  r.OnDatagram(Pair::kSenderAddr, hello[0].bytes, 0, &replies, &bundles);
  EXPECT_EQ(r.state(), ReceiverSession::State::kListening);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_LE(replies[0].bytes.size(), hello[0].bytes.size());  // no amplification
  DecodedDatagram dd;
  ASSERT_FALSE(DecodeDatagram(replies[0].bytes, nullptr, Direction::kReceiverToSender, &dd));
  ASSERT_TRUE(dd.message.has_challenge());
  // The cookie is bound to the address: from elsewhere it is challenged again.
  Outbox again;
  s.OnDatagram(Pair::kReceiverAddr, replies[0].bytes, 0, &again);
  ASSERT_EQ(again.size(), 1u);
  Outbox elsewhere;
  r.OnDatagram(Addr("10.0.0.66", 4000), again[0].bytes, 0, &elsewhere, &bundles);
  EXPECT_EQ(r.state(), ReceiverSession::State::kListening);
  r.OnDatagram(Pair::kSenderAddr, again[0].bytes, 0, &replies, &bundles);
  EXPECT_EQ(r.state(), ReceiverSession::State::kOpen);
  EXPECT_EQ(r.counters().hellos_challenged, 2u);
}

TEST(SessionTest, ACookieExpiresAfterTwoEpochs) {
  SenderSession s(SessionConfig{}, Pair::kReceiverAddr);
  ReceiverSession r(SessionConfig{});
  Outbox hello, challenge, answer, late;
  std::vector<EncodedBundle> bundles;
  s.Start(0, &hello);
  r.OnDatagram(Pair::kSenderAddr, hello[0].bytes, 0, &challenge, &bundles);
  s.OnDatagram(Pair::kReceiverAddr, challenge[0].bytes, 0, &answer);
  r.OnDatagram(Pair::kSenderAddr, answer[0].bytes, 25'000'000, &late, &bundles);
  EXPECT_EQ(r.state(), ReceiverSession::State::kListening);
  ASSERT_EQ(late.size(), 1u);  // challenged afresh
}

// A receiver Keepalive with these playout counters, as the session sends it.
std::string Report(uint64_t sid, uint64_t received, uint64_t lost, uint64_t undecodable,
                   uint64_t seq) {
  (void)seq;
  wire::Datagram d;
  auto* k = d.mutable_keepalive();
  k->set_session_id(sid);
  k->set_frames_received(received);
  k->set_frames_lost(lost);
  k->set_frames_undecodable(undecodable);
  return d.SerializeAsString();
}

// Issue 16: without loss the stream carries no protection; when the
// receiver reports loss, each packet repeats the bundles before it (the
// receiver gets every frame of a lost packet from the next one) and intra
// frames come often; undecodable frames ask for an intra frame at once.
TEST(SessionTest, LossReportsTurnOnRedundancyAndIntraRequestsAndNoLossCostsNothing) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.sender.state(), SenderSession::State::kOpen);
  const uint64_t sid = p.sender.session_id();
  Outbox out;
  auto send = [&](uint32_t first, bool intra) {
    EncodedBundle b = Bundle(first);
    b.frame_count = 1;
    b.starts_with_intra = intra;
    out.clear();
    EXPECT_TRUE(p.sender.SendBundle(b, p.now, &out));
    DecodedDatagram dd;
    EXPECT_FALSE(DecodeSent(out.at(0).bytes, p.sender, p.now, &dd));
    return dd.message.frames().redundant_size();
  };
  uint64_t received = 0;
  for (uint32_t f = 0; f < 30; ++f) {
    EXPECT_EQ(send(f, f == 0), 0) << "no loss, no copies";
    if (f % 10 == 9) {
      received += 10;
      p.sender.OnDatagram(Pair::kReceiverAddr, Report(sid, received, 0, 0, f), p.now, &out);
    }
  }
  EXPECT_EQ(p.sender.redundancy(), 0);
  const uint64_t gen = p.sender.session_generation();
  // 30 % of the next frames lost.
  received += 7;
  p.sender.OnDatagram(Pair::kReceiverAddr, Report(sid, received, 3, 0, 40), p.now, &out);
  EXPECT_GE(p.sender.redundancy(), 2);
  EXPECT_EQ(p.sender.repeats(), 0) << "a receiver without channel counters cannot read repeats";
  EXPECT_EQ(send(30, false), p.sender.redundancy());
  // Undecodable frames: a refresh request.
  p.sender.OnDatagram(Pair::kReceiverAddr, Report(sid, received + 5, 4, 3, 41), p.now, &out);
  EXPECT_GT(p.sender.session_generation(), gen);
  // And copies reach the receiver's playout as bundles of their own.
  p.bundles.clear();
  p.to_receiver.clear();
  ASSERT_TRUE(p.sender.SendBundle(Bundle(40), p.now, &p.to_receiver));
  p.Pump();
  EXPECT_GE(p.bundles.size(), 2u);
  // Ten quiet seconds later the protection is off again.
  p.now += SenderSession::kProtectionHoldUs + 1;
  p.sender.OnDatagram(Pair::kReceiverAddr, Report(sid, received + 50, 4, 3, 42), p.now, &out);
  EXPECT_EQ(p.sender.redundancy(), 0);
}

class KeyedSessionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    key_ = new SessionKey(*DeriveSessionKey("correct horse battery staple"));
    other_ = new SessionKey(*DeriveSessionKey("wrong passphrase"));
  }
  static SessionConfig Keyed(const SessionKey* k) {
    SessionConfig c;
    c.key = *k;
    return c;
  }
  static inline SessionKey* key_ = nullptr;
  static inline SessionKey* other_ = nullptr;
};

TEST_F(KeyedSessionTest, SameKeyConnectsAndDeliversBundles) {
  Pair p(Keyed(key_), Keyed(key_));
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.sender.state(), SenderSession::State::kOpen);
  ASSERT_TRUE(p.sender.SendBundle(Bundle(7), p.now, &p.to_receiver));
  p.Pump();
  ASSERT_EQ(p.bundles.size(), 1u);
  EXPECT_EQ(p.bundles[0].first_frame, 7u);
}

// Issue 16: a Hello captured from a keyed session and replayed once a second
// after the receiver restarted used to bind a session to the replayer and
// keep the real sender out for as long as the replays went on. Its cookie
// was made by the old run: now it only ever gets a Challenge, which cannot
// be answered without the key, and the real sender gets straight in.
TEST_F(KeyedSessionTest, AHelloReplayedAfterAReceiverRestartNeverBindsASession) {
  Pair p(Keyed(key_), Keyed(key_));
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.sender.state(), SenderSession::State::kOpen);
  const std::vector<std::string> captured = p.last_to_receiver;  // both Hellos
  ASSERT_GE(captured.size(), 2u);
  p.receiver = std::make_unique<ReceiverSession>(Keyed(key_));
  const PeerAddress attacker = Addr("10.0.0.66", 4000);
  for (int second = 0; second < 5; ++second) {
    for (const std::string& bytes : captured) {
      Outbox out;
      p.receiver->OnDatagram(attacker, bytes, p.now, &out, &p.bundles);
    }
    EXPECT_EQ(p.receiver->state(), ReceiverSession::State::kListening) << second;
    p.now += 1'000'000;
  }
  EXPECT_GE(p.receiver->counters().hellos_challenged, 5u);
  // The real sender, re-helloing after its session ended, is let in.
  p.sender.Close("restart", p.now, &p.to_receiver);
  p.to_receiver.clear();
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  EXPECT_EQ(p.sender.state(), SenderSession::State::kOpen);
  EXPECT_EQ(p.receiver->peer(), Pair::kSenderAddr);
}

// v5 framing: a sealed FramePacket carries no session id at all (the
// receiver opens it under its open session's id); v3's envelope carried it
// once, in clear. A receiver in another session cannot open it.
TEST_F(KeyedSessionTest, SealedFramePacketsCarryNoSessionId) {
  Pair p(Keyed(key_), Keyed(key_));
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_TRUE(p.sender.SendBundle(Bundle(7), p.now, &p.to_receiver));
  const std::string sealed = p.to_receiver.back().bytes;
  ASSERT_TRUE(IsCompactFramePacket(sealed));
  EXPECT_EQ(static_cast<uint8_t>(sealed[0]), 0x07) << "the clear kind byte says nothing";
  std::string sid(8, '\0');
  for (int i = 0; i < 8; ++i) sid[i] = static_cast<char>(p.sender.session_id() >> (8 * i));
  EXPECT_EQ(sealed.find(sid), std::string::npos);
  EXPECT_EQ(sealed.find("xyz"), std::string::npos) << "the payload is encrypted";
  DecodedDatagram dd;
  EXPECT_EQ(DecodeDatagram(sealed, key_, Direction::kSenderToReceiver, &dd),
            RejectReason::kWrongSession)
      << "no open session, nothing to open it with";
  CompactContext other;
  other.session_id = p.sender.session_id() ^ 1;
  EXPECT_EQ(DecodeDatagram(sealed, key_, Direction::kSenderToReceiver, &dd, &other),
            RejectReason::kAuthFailed);
  p.Pump();
  ASSERT_EQ(p.bundles.size(), 1u);
  EXPECT_EQ(p.bundles[0].first_frame, 7u);
}

TEST_F(KeyedSessionTest, PeerWithoutTheKeyCannotOpenASession) {
  for (int variant = 0; variant < 2; ++variant) {
    Pair p(variant == 0 ? SessionConfig{} : Keyed(other_), Keyed(key_));
    p.sender.Start(p.now, &p.to_receiver);
    p.Advance(2'000'000);
    EXPECT_EQ(p.receiver->state(), ReceiverSession::State::kListening);
    EXPECT_NE(p.sender.state(), SenderSession::State::kOpen);
    EXPECT_GE(p.receiver->counters().rejected_for(RejectReason::kAuthFailed), 2u);
  }
}

// Issue 18: with different passphrases the sender said "connecting" forever
// and the receiver only counted auth_failed. Both now say so, within the
// first Hello's round trip, and still never open a session.
TEST_F(KeyedSessionTest, DifferentPassphrasesAreReportedOnBothSidesAtTheFirstHello) {
  Pair p(Keyed(other_), Keyed(key_));
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  const auto at_sender = EventsOf(p.sender, SessionEventKind::kKeyMismatch);
  ASSERT_EQ(at_sender.size(), 1u);
  EXPECT_NE(at_sender[0].detail.find("passphrases differ"), std::string::npos);
  EXPECT_EQ(at_sender[0].peer, Pair::kReceiverAddr);
  const auto at_receiver = EventsOf(*p.receiver, SessionEventKind::kKeyMismatch);
  ASSERT_EQ(at_receiver.size(), 1u);
  EXPECT_EQ(at_receiver[0].peer, Pair::kSenderAddr);
  EXPECT_EQ(p.sender.counters().key_mismatches, 1u);
  EXPECT_EQ(p.receiver->counters().key_mismatches, 1u);
  EXPECT_EQ(p.receiver->counters().rejected_for(RejectReason::kAuthFailed), 1u);
  // Retries go on (the receiver may be restarted with our key); the event
  // is not repeated for every retry.
  p.Advance(3'000'000);
  EXPECT_NE(p.sender.state(), SenderSession::State::kOpen);
  EXPECT_EQ(p.receiver->state(), ReceiverSession::State::kListening);
  EXPECT_GE(p.sender.counters().key_mismatches, 3u);
  EXPECT_TRUE(EventsOf(p.sender, SessionEventKind::kKeyMismatch).empty());
}

TEST_F(KeyedSessionTest, AKeyOnOneSideOnlyIsReportedWithWhichSideHasIt) {
  {
    Pair p(SessionConfig{}, Keyed(key_));
    p.sender.Start(p.now, &p.to_receiver);
    p.Pump();
    const auto e = EventsOf(p.sender, SessionEventKind::kKeyMismatch);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_NE(e[0].detail.find("requires a passphrase and we have none"), std::string::npos);
  }
  {
    Pair p(Keyed(key_), SessionConfig{});
    p.sender.Start(p.now, &p.to_receiver);
    p.Pump();
    const auto e = EventsOf(p.sender, SessionEventKind::kKeyMismatch);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_NE(e[0].detail.find("has no passphrase"), std::string::npos);
    EXPECT_EQ(EventsOf(*p.receiver, SessionEventKind::kKeyMismatch).size(), 1u);
  }
}

// A KeyMismatch says nothing the sender did not send, and is believed only
// when it echoes one of the sender's own Hellos: an off-path forger, who
// cannot see them, cannot make a sender report a wrong key.
TEST_F(KeyedSessionTest, AKeyMismatchThatEchoesNoHelloOfOursIsIgnored) {
  Pair p(Keyed(key_), Keyed(key_));
  p.sender.Start(p.now, &p.to_receiver);
  wire::Datagram d;
  d.mutable_key_mismatch()->set_echo(0x1234567890abcdefULL);
  d.mutable_key_mismatch()->set_receiver_keyed(true);
  Outbox out;
  p.sender.OnDatagram(Pair::kReceiverAddr, d.SerializeAsString(), p.now, &out);
  EXPECT_EQ(p.sender.counters().key_mismatches, 0u);
  EXPECT_EQ(p.sender.counters().rejected_for(RejectReason::kWrongSession), 1u);
  EXPECT_TRUE(EventsOf(p.sender, SessionEventKind::kKeyMismatch).empty());
  p.Pump();
  EXPECT_EQ(p.sender.state(), SenderSession::State::kOpen);
}

// Spoofed Hellos under a wrong key cannot make the receiver an amplifier or
// a flood source: its replies are rate-limited and never longer.
TEST_F(KeyedSessionTest, KeyMismatchRepliesAreRateLimitedAndNoLongerThanTheHello) {
  Pair p(Keyed(other_), Keyed(key_));
  p.sender.Start(p.now, &p.to_receiver);
  const std::string hello = p.to_receiver.back().bytes;
  Outbox out;
  for (int i = 0; i < 100; ++i) {
    p.receiver->OnDatagram(Addr("10.0.0.77", 4000 + i), hello, p.now + i * 1000, &out, &p.bundles);
  }
  ASSERT_EQ(out.size(), 1u);  // 100 Hellos in 0.1 s
  EXPECT_LE(out[0].bytes.size(), hello.size());
  EXPECT_EQ(p.receiver->counters().key_mismatches, 100u);
  EXPECT_EQ(EventsOf(*p.receiver, SessionEventKind::kKeyMismatch).size(), 1u);
}

TEST_F(KeyedSessionTest, ForgedAlteredAndReplayedPacketsAreRejectedAndCounted) {
  Pair p(Keyed(key_), Keyed(key_));
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_TRUE(p.sender.SendBundle(Bundle(20), p.now, &p.to_receiver));
  const std::string good = p.to_receiver.back().bytes;
  p.Pump();
  ASSERT_EQ(p.bundles.size(), 1u);
  Outbox out;
  // Replayed.
  p.receiver->OnDatagram(Pair::kSenderAddr, good, p.now, &out, &p.bundles);
  EXPECT_EQ(p.receiver->counters().rejected_for(RejectReason::kReplay), 1u);
  // Altered: each byte of the ciphertext region flipped in turn.
  int auth_failures = 0;
  for (size_t i = good.size() - 20; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] ^= 0x01;
    p.receiver->OnDatagram(Pair::kSenderAddr, bad, p.now, &out, &p.bundles);
    ++auth_failures;
  }
  EXPECT_EQ(p.receiver->counters().rejected_for(RejectReason::kAuthFailed),
            static_cast<uint64_t>(auth_failures));
  // Forged plaintext frame with the right session id.
  wire::Datagram d;
  FillPacketFromBundle(Bundle(21), d.mutable_frames());
  d.mutable_frames()->set_session_id(p.receiver->session_id());
  p.receiver->OnDatagram(Pair::kSenderAddr, d.SerializeAsString(), p.now, &out, &p.bundles);
  // Forged sealed frame under another key.
  p.receiver->OnDatagram(
      Pair::kSenderAddr,
      EncodeDatagram(d, other_, Direction::kSenderToReceiver, p.receiver->session_id(), 999), p.now,
      &out, &p.bundles);
  EXPECT_EQ(p.receiver->counters().rejected_for(RejectReason::kAuthFailed),
            static_cast<uint64_t>(auth_failures + 2));
  EXPECT_EQ(p.bundles.size(), 1u);
}

TEST(SessionTest, ANewSessionSendsNoPBundleBeforeItsFirstIntra) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.sender.state(), SenderSession::State::kOpen);
  EncodedBundle pb = Bundle(10);
  pb.starts_with_intra = false;
  // The receiver starts every session afresh: it could not decode this.
  EXPECT_FALSE(p.sender.SendBundle(pb, p.now, &p.to_receiver));
  EXPECT_TRUE(p.sender.SendBundle(Bundle(12), p.now, &p.to_receiver));
  pb.first_frame = 14;
  EXPECT_TRUE(p.sender.SendBundle(pb, p.now, &p.to_receiver));
  p.Pump();
  ASSERT_EQ(p.bundles.size(), 2u);
  // The receiver restarts: the next session again waits for an intra bundle.
  p.receiver = std::make_unique<ReceiverSession>(SessionConfig{});
  pb.first_frame = 16;
  EXPECT_TRUE(p.sender.SendBundle(pb, p.now, &p.to_receiver));  // still the old session
  p.Pump();  // unknown session -> Bye -> Hello -> Accept
  ASSERT_EQ(p.sender.state(), SenderSession::State::kOpen);
  ASSERT_EQ(p.sender.session_generation(), 2u);
  pb.first_frame = 18;
  EXPECT_FALSE(p.sender.SendBundle(pb, p.now, &p.to_receiver));
  EXPECT_TRUE(p.sender.SendBundle(Bundle(20), p.now, &p.to_receiver));
}

// ---- Voice (issue 19) ----

EncodedAudio Speech(uint32_t first, uint32_t count, Micros t) {
  EncodedAudio a;
  a.first_frame = first;
  a.frame_count = count;
  a.capture_time_us = t;
  a.payload = std::string(7 * count, 'a');  // Codec2 1300: 7 bytes a frame
  return a;
}

SessionConfig Voice(AudioMode mode = AudioMode::kCodec2_1300) {
  SessionConfig c;
  c.audio_mode = mode;
  return c;
}

TEST(VoiceSessionTest, TheModeIsGrantedAndAudioSharesTheFacesDatagram) {
  Pair p(Voice());
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.sender.audio_mode(), AudioMode::kCodec2_1300);
  EXPECT_EQ(p.receiver->audio_mode(), AudioMode::kCodec2_1300);
  const uint64_t sent_before = p.sender.counters().datagrams_sent;
  ASSERT_TRUE(p.sender.SendBundle(Bundle(0), p.now, &p.to_receiver));
  EXPECT_TRUE(p.to_receiver.empty()) << "the face waits for audio to ride with";
  ASSERT_TRUE(p.sender.SendAudio(Speech(0, 1, 1000), p.now, &p.to_receiver));
  EXPECT_TRUE(p.to_receiver.empty()) << "40 ms of audio is half a packet";
  ASSERT_TRUE(p.sender.SendAudio(Speech(1, 1, 41000), p.now, &p.to_receiver));
  ASSERT_EQ(p.to_receiver.size(), 1u) << "80 ms of audio: one datagram with the face";
  EXPECT_EQ(p.sender.counters().datagrams_sent, sent_before + 1);
  p.Pump();
  ASSERT_EQ(p.bundles.size(), 1u);
  ASSERT_EQ(p.audio.size(), 1u);
  EXPECT_EQ(p.audio[0].first_frame, 0u);
  EXPECT_EQ(p.audio[0].frame_count, 2u);
  EXPECT_EQ(p.audio[0].capture_time_us, 1000);
  EXPECT_EQ(p.audio[0].payload, std::string(14, 'a'));
  EXPECT_EQ(p.receiver->counters().audio_blocks_received, 1u);
  EXPECT_EQ(p.receiver->counters().audio_payload_bytes_received, 14u);
  EXPECT_EQ(p.receiver->counters().payload_bytes_received, 3u) << "face bytes counted apart";
  EXPECT_EQ(p.sender.counters().audio_payload_bytes_sent, 14u);
}

TEST(VoiceSessionTest, AudioAloneTravelsWithoutFaceFrames) {
  Pair p(Voice());
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_TRUE(p.sender.SendAudio(Speech(5, 2, 777'000), p.now, &p.to_receiver));
  p.Pump();
  EXPECT_TRUE(p.bundles.empty());
  ASSERT_EQ(p.audio.size(), 1u);
  EXPECT_EQ(p.audio[0].capture_time_us, 777'000);
  EXPECT_EQ(p.receiver->counters().bundles_received, 0u);
}

TEST(VoiceSessionTest, AHeldFaceBundleGoesOutAloneWhenNoAudioComes) {
  Pair p(Voice());
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_TRUE(p.sender.SendBundle(Bundle(0), p.now, &p.to_receiver));
  p.Advance(80'000);
  EXPECT_TRUE(p.bundles.empty());
  p.Advance(40'000);
  ASSERT_EQ(p.bundles.size(), 1u) << "at most one audio packet time (and a tick) late";
  // A second bundle pushes the first out at once.
  ASSERT_TRUE(p.sender.SendBundle(Bundle(2), p.now, &p.to_receiver));
  ASSERT_TRUE(p.sender.SendBundle(Bundle(4), p.now, &p.to_receiver));
  p.Pump();
  EXPECT_EQ(p.bundles.size(), 2u);
}

TEST(VoiceSessionTest, AReceiverWithoutAudioGrantsNoneAndNoAudioBytesAreSent) {
  SessionConfig rc;
  rc.accept_audio = false;
  Pair p(Voice(), rc);
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.sender.state(), SenderSession::State::kOpen);
  EXPECT_EQ(p.sender.audio_mode(), AudioMode::kNone);
  EXPECT_FALSE(p.sender.SendAudio(Speech(0, 2, 1000), p.now, &p.to_receiver));
  ASSERT_TRUE(p.sender.SendBundle(Bundle(0), p.now, &p.to_receiver));
  EXPECT_EQ(p.to_receiver.size(), 1u) << "no audio: the face goes at once, as before";
  p.Pump();
  EXPECT_EQ(p.bundles.size(), 1u);
  EXPECT_TRUE(p.audio.empty());
  EXPECT_EQ(p.sender.counters().audio_payload_bytes_sent, 0u);
  for (const std::string& bytes : p.last_to_receiver) {
    DecodedDatagram d;
    ASSERT_FALSE(DecodeSent(bytes, p.sender, p.now, &d).has_value());
    EXPECT_FALSE(d.message.has_frames() && d.message.frames().has_audio());
    // The compact kind byte's audio bit (docs/wire-format.md).
    if (IsCompactFramePacket(bytes)) {
      EXPECT_FALSE(static_cast<uint8_t>(bytes[0]) & 0x10);
    }
  }
}

TEST(VoiceSessionTest, AudioInASessionGrantedNoneIsRefusedAndTheFaceStillUsed) {
  SessionConfig rc;
  rc.accept_audio = false;
  Pair p({}, rc);
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  wire::Datagram d = FramePacketDatagram(Bundle(0), p.sender.session_id(), 0);
  AttachAudio(Speech(0, 2, 1000), d.mutable_frames());
  std::vector<EncodedBundle> bundles;
  std::vector<EncodedAudio> audio;
  p.receiver->OnDatagram(Pair::kSenderAddr, d.SerializeAsString(), p.now, &p.to_sender, &bundles,
                         &audio);
  EXPECT_EQ(bundles.size(), 1u);
  EXPECT_TRUE(audio.empty());
  EXPECT_EQ(p.receiver->counters().audio_blocks_refused, 1u);
}

TEST_F(KeyedSessionTest, AudioIsSealedWithTheFace) {
  SessionConfig sc = Keyed(key_);
  sc.audio_mode = AudioMode::kOpus;
  Pair p(sc, Keyed(key_));
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.sender.audio_mode(), AudioMode::kOpus);
  EncodedAudio a = Speech(0, 4, 5000);  // 4 × 20 ms Opus frames, each after its length
  a.payload = std::string("\x06secret\x01-\x05words\x01!");
  ASSERT_TRUE(p.sender.SendAudio(a, p.now, &p.to_receiver));
  ASSERT_EQ(p.to_receiver.size(), 1u);
  EXPECT_EQ(p.to_receiver[0].bytes.find("secret"), std::string::npos) << "sealed";
  p.Pump();
  ASSERT_EQ(p.audio.size(), 1u);
  EXPECT_EQ(p.audio[0].payload, a.payload);
}

// Issue 16, the 883 ms wait: protection sized on the playout's losses hid
// them, switched itself off after 10 s and let 30 % loss through again.
// The receiver reports the channel's own loss (first copies only), so the
// protection holds while the path loses, repeats each packet between
// frames at heavy loss, and with no loss sends exactly one plain datagram
// a frame.
TEST(SessionTest, ChannelLossKeepsProtectionOnAndRepeatsPacketsWhileThePathLoses) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.sender.state(), SenderSession::State::kOpen);
  std::mt19937 rng(16);
  std::bernoulli_distribution lose(0.3);
  bool lossy = false;
  int face_datagrams = 0, repeats = 0, reports = 0;
  // Only face packets to the receiver are lost; the reports get through.
  auto drop = [&](const Outgoing& o) {
    if (o.to != Pair::kReceiverAddr) {
      ++reports;
      return false;
    }
    DecodedDatagram dd;
    if (DecodeSent(o.bytes, p.sender, p.now, &dd) || !dd.message.has_frames()) return false;
    ++face_datagrams;
    if (dd.message.frames().repeat()) ++repeats;
    return lossy && lose(rng);
  };
  uint32_t frame = 0;
  auto stream = [&](Micros duration) {
    for (Micros t = 0; t < duration; t += 40'000, ++frame) {
      EncodedBundle b = Bundle(frame);
      b.frame_count = 1;
      b.frame_interval_us = 40'000;
      b.starts_with_intra = frame % 30 == 0;
      ASSERT_TRUE(p.sender.SendBundle(b, p.now, &p.to_receiver));
      p.Pump(drop);
      p.Advance(40'000, drop);
    }
  };
  stream(3'000'000);
  EXPECT_EQ(p.sender.redundancy(), 0);
  EXPECT_EQ(p.sender.repeats(), 0);
  EXPECT_EQ(repeats, 0);
  EXPECT_EQ(face_datagrams, static_cast<int>(frame)) << "no loss: one datagram a frame";
  lossy = true;
  stream(1'000'000);
  EXPECT_EQ(p.sender.repeats(), 2) << "loss " << p.sender.reported_loss();
  EXPECT_GE(p.sender.redundancy(), 2);
  // Well past the hold, with the playout counters (never set here) at 0.
  face_datagrams = repeats = reports = 0;
  const uint32_t from = frame;
  stream(SenderSession::kProtectionHoldUs + 2'000'000);
  EXPECT_EQ(p.sender.repeats(), 2);
  EXPECT_EQ(repeats, 2 * static_cast<int>(frame - from));
  // Reports every 250 ms while protected, so the sender's 3 s peer
  // timeout has twelve chances on a lossy path.
  EXPECT_GE(reports, 40) << "24 at the unprotected 500 ms";
  // The receiver measured the path, not the repaired stream: ~30 %.
  const ChannelLossMeter& c = p.receiver->channel();
  EXPECT_NEAR(static_cast<double>(c.frames_lost()) / c.frames(), 0.3 * 13 / 16, 0.06);
  // The path heals: after the hold, no copies and no repeats.
  lossy = false;
  stream(SenderSession::kProtectionHoldUs + 2'000'000);
  EXPECT_EQ(p.sender.redundancy(), 0);
  EXPECT_EQ(p.sender.repeats(), 0);
}

// The first loss of an unprotected stream is reported at once, not with
// the next 500 ms keepalive: the sender protects within a round trip.
TEST(SessionTest, TheFirstLossOfAnUnprotectedStreamIsReportedWithinATick) {
  Pair p;
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.sender.state(), SenderSession::State::kOpen);
  const Micros opened = p.now;
  uint32_t lost_frame = 5;
  auto drop = [&](const Outgoing& o) {
    DecodedDatagram dd;
    return o.to == Pair::kReceiverAddr && !DecodeSent(o.bytes, p.sender, p.now, &dd) &&
           dd.message.has_frames() && dd.message.frames().first_frame() == lost_frame;
  };
  Micros protected_at = -1;
  for (uint32_t f = 0; f < 10 && protected_at < 0; ++f) {
    EncodedBundle b = Bundle(f);
    b.frame_count = 1;
    b.frame_interval_us = 40'000;
    b.starts_with_intra = f == 0;
    ASSERT_TRUE(p.sender.SendBundle(b, p.now, &p.to_receiver));
    p.Pump(drop);
    for (int tick = 0; tick < 2 && protected_at < 0; ++tick) {
      p.Advance(20'000, drop);
      if (p.sender.redundancy() > 0) protected_at = p.now;
    }
  }
  ASSERT_GT(protected_at, 0);
  // Frame 6 showed the hole at opened + 240 ms; protected by the next tick
  // or two, long before the regular report at opened + 500 ms.
  EXPECT_LE(protected_at - opened, 6 * 40'000 + 2 * 20'000 + 20'000);
  EXPECT_GT(p.sender.reported_loss(), 0.0);
}

// ---- The appearance (issue 14) ----

std::vector<uint8_t> Picture(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> bytes(n);
  for (auto& b : bytes) b = static_cast<uint8_t>(rng());
  return bytes;
}

// The chunk a datagram for the receiver carries, if it is one.
std::optional<wire::AppearanceChunk> ChunkIn(const Outgoing& o, const SenderSession& sender,
                                             Micros now, const SessionKey* key = nullptr) {
  DecodedDatagram dd;
  if (!(o.to == Pair::kReceiverAddr) || DecodeSent(o.bytes, sender, now, &dd, key) ||
      !dd.message.has_appearance_chunk()) {
    return std::nullopt;
  }
  return dd.message.appearance_chunk();
}

TEST(AppearanceSessionTest, TheAppearanceArrivesOnceBesideAStreamThatNeverWaits) {
  const std::vector<uint8_t> picture = Picture(8843, 1);
  Pair p;
  ASSERT_TRUE(p.sender.SetAppearance(picture).ok());
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.sender.state(), SenderSession::State::kOpen);
  EXPECT_EQ(p.sender.appearance_state(), SenderSession::AppearanceState::kSending);
  // The stream goes at once, chunks or not.
  ASSERT_TRUE(p.sender.SendBundle(Bundle(0), p.now, &p.to_receiver));
  p.Pump();
  EXPECT_EQ(p.bundles.size(), 1u);
  const Micros opened = p.now;
  std::optional<ReceivedAppearance> got;
  while (!got && p.now - opened < 2'000'000) {
    p.Advance(20'000);
    got = p.receiver->TakeAppearance();
  }
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->bytes, picture);
  EXPECT_FALSE(got->from_cache);
  EXPECT_EQ(got->session_open_us, opened);
  // Nine chunks, one every 20 ms.
  EXPECT_LE(got->complete_us - opened, 9 * 20'000 + 20'000);
  p.Advance(200'000);
  EXPECT_EQ(p.sender.appearance_state(), SenderSession::AppearanceState::kDelivered);
  EXPECT_EQ(p.sender.counters().appearance_chunks_sent, 9u);
  EXPECT_EQ(p.receiver->counters().appearance_chunks_received, 9u);
  EXPECT_GT(p.sender.counters().appearance_bytes_sent, picture.size());
  // Counted apart: the stream's bytes are the stream's.
  EXPECT_LT(p.receiver->counters().bytes_received, 1000u);
  EXPECT_FALSE(p.receiver->TakeAppearance().has_value());
  // Settled: later reports carry no transfer state.
  p.Advance(2'000'000);
  EXPECT_EQ(p.sender.counters().appearance_chunks_sent, 9u);
  EXPECT_FALSE(p.sender.peer_report().has_appearance());
}

TEST(AppearanceSessionTest, AnInterruptedTransferResumesWithTheChunksTheReceiverKept) {
  const std::vector<uint8_t> picture = Picture(8843, 2);
  Pair p;
  ASSERT_TRUE(p.sender.SetAppearance(picture).ok());
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  // Four chunks get through, then the sender dies.
  while (p.receiver->counters().appearance_chunks_received < 4) p.Advance(20'000);
  // The restarted sender (a new nonce, the same picture): the receiver's
  // Accept says which chunks it kept, and only the rest are sent.
  p.sender = SenderSession(SessionConfig{}, Pair::kReceiverAddr);
  ASSERT_TRUE(p.sender.SetAppearance(picture).ok());
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.sender.state(), SenderSession::State::kOpen);
  std::optional<ReceivedAppearance> got;
  for (int i = 0; i < 100 && !got; ++i) {
    p.Advance(20'000);
    got = p.receiver->TakeAppearance();
  }
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->bytes, picture);
  EXPECT_EQ(p.sender.counters().appearance_chunks_sent, 5u);
}

TEST(AppearanceSessionTest, AReceiverThatHoldsTheAppearanceAsksForNothing) {
  const std::vector<uint8_t> picture = Picture(5000, 3);
  SessionConfig rc;
  int lookups = 0;
  rc.appearance_lookup = [&](const BlobHash& hash) -> std::optional<std::vector<uint8_t>> {
    ++lookups;
    if (hash == HashBlob(picture)) return picture;
    return std::nullopt;
  };
  Pair p({}, rc);
  ASSERT_TRUE(p.sender.SetAppearance(picture).ok());
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  EXPECT_EQ(lookups, 1);
  EXPECT_EQ(p.sender.appearance_state(), SenderSession::AppearanceState::kDelivered);
  const auto got = p.receiver->TakeAppearance();
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(got->from_cache);
  EXPECT_EQ(got->bytes, picture);
  p.Advance(1'000'000);
  EXPECT_EQ(p.sender.counters().appearance_chunks_sent, 0u);
}

TEST(AppearanceSessionTest, AReceiverThatTakesNoneDeclinesAndNoChunkIsSent) {
  SessionConfig rc;
  rc.accept_appearance = false;
  Pair p({}, rc);
  ASSERT_TRUE(p.sender.SetAppearance(Picture(3000, 4)).ok());
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  p.Advance(1'000'000);
  EXPECT_EQ(p.sender.appearance_state(), SenderSession::AppearanceState::kDelivered);
  EXPECT_EQ(p.sender.counters().appearance_chunks_sent, 0u);
  EXPECT_FALSE(p.receiver->TakeAppearance().has_value());
}

TEST(AppearanceSessionTest, ANothingOrOversizedAppearanceIsNotOffered) {
  SenderSession s({}, Pair::kReceiverAddr);
  EXPECT_FALSE(s.SetAppearance({}).ok());
  EXPECT_FALSE(s.SetAppearance(std::vector<uint8_t>(kMaxBlobBytes + 1)).ok());
  EXPECT_EQ(s.appearance_state(), SenderSession::AppearanceState::kNone);
}

// Unkeyed, a forged chunk (the right length, other bytes) from the
// sender's address gets in, but the whole then fails its hash: refused,
// counted, asked for again, and the real picture still arrives.
TEST(AppearanceSessionTest, AForgedChunkFailsTheHashAndTheTransferStartsOver) {
  const std::vector<uint8_t> picture = Picture(2500, 5);
  Pair p;
  ASSERT_TRUE(p.sender.SetAppearance(picture).ok());
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  bool forged = false;
  auto forge = [&](const Outgoing& o) {
    const auto c = ChunkIn(o, p.sender, p.now);
    if (!c || c->index() != 1 || forged) return false;
    forged = true;
    wire::Datagram d;
    *d.mutable_appearance_chunk() = *c;
    std::string data = c->data();
    data[0] = static_cast<char>(data[0] ^ 0x5a);
    d.mutable_appearance_chunk()->set_data(data);
    p.receiver->OnDatagram(Pair::kSenderAddr, d.SerializeAsString(), p.now, &p.to_sender,
                           &p.bundles);
    return true;  // the forgery replaces the real one
  };
  std::optional<ReceivedAppearance> got;
  for (int i = 0; i < 200 && !got; ++i) {
    p.Advance(20'000, forge);
    got = p.receiver->TakeAppearance();
  }
  ASSERT_TRUE(forged);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->bytes, picture);
  EXPECT_EQ(p.receiver->counters().appearance_chunks_refused, 1u);
  EXPECT_GT(p.sender.counters().appearance_chunks_sent, 3u);
}

TEST_F(KeyedSessionTest, ATamperedSealedChunkIsRejectedAndTheTransferStillCompletes) {
  const std::vector<uint8_t> picture = Picture(2500, 6);
  Pair p(Keyed(key_), Keyed(key_));
  ASSERT_TRUE(p.sender.SetAppearance(picture).ok());
  p.sender.Start(p.now, &p.to_receiver);
  p.Pump();
  ASSERT_EQ(p.sender.state(), SenderSession::State::kOpen);
  int tampered = 0;
  auto tamper = [&](const Outgoing& o) {
    if (tampered > 0 || !ChunkIn(o, p.sender, p.now, key_)) return false;
    ++tampered;
    std::string bytes = o.bytes;
    bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 1);
    p.receiver->OnDatagram(Pair::kSenderAddr, bytes, p.now, &p.to_sender, &p.bundles);
    return true;
  };
  std::optional<ReceivedAppearance> got;
  for (int i = 0; i < 200 && !got; ++i) {
    p.Advance(20'000, tamper);
    got = p.receiver->TakeAppearance();
  }
  ASSERT_EQ(tampered, 1);
  EXPECT_EQ(p.receiver->counters().rejected_for(RejectReason::kAuthFailed), 1u);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->bytes, picture);
}

}  // namespace
}  // namespace mimic

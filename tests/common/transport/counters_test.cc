#include "common/transport/counters.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

TEST(CountersTest, SummaryNamesEveryNonZeroRejectReason) {
  Counters c;
  c.frames_received = 120;
  c.frames_lost = 3;
  c.Reject(RejectReason::kMalformed);
  c.Reject(RejectReason::kMalformed);
  c.Reject(RejectReason::kWrongPeer);
  EXPECT_EQ(c.rejected_total(), 3u);
  EXPECT_EQ(c.Summary(),
            "rx 120 lost 3 late 0 dup 0 skipped 0 rejected 3 (malformed 2, wrong_peer 1)");
}

TEST(CountersTest, CombineTakesFramesFromPlayoutAndTheRestFromTransport) {
  Counters t, p;
  t.datagrams_received = 10;
  t.Reject(RejectReason::kReplay);
  t.frames_received = 999;  // the transport does not count frames
  p.frames_received = 30;
  p.frames_late = 2;
  const Counters c = CombineCounters(t, p);
  EXPECT_EQ(c.datagrams_received, 10u);
  EXPECT_EQ(c.rejected_for(RejectReason::kReplay), 1u);
  EXPECT_EQ(c.frames_received, 30u);
  EXPECT_EQ(c.frames_late, 2u);
}

}  // namespace
}  // namespace mimic

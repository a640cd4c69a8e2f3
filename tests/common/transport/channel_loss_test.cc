#include "common/transport/channel_loss.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

TEST(ChannelLossMeterTest, CountsTheFramesWhosePacketNeverCame) {
  ChannelLossMeter m;
  for (uint32_t f : {10u, 11u, 14u, 15u}) m.OnFirstCopy(f, 1);
  EXPECT_EQ(m.frames(), 6u);
  EXPECT_EQ(m.frames_lost(), 2u);
}

TEST(ChannelLossMeterTest, AReorderedPacketGivesItsFramesBackAndACopyCountsOnce) {
  ChannelLossMeter m;
  m.OnFirstCopy(0, 10);
  m.OnFirstCopy(20, 10);
  EXPECT_EQ(m.frames_lost(), 10u);
  m.OnFirstCopy(10, 10);  // late, not lost
  EXPECT_EQ(m.frames_lost(), 0u);
  m.OnFirstCopy(20, 10);  // a duplicate
  m.OnFirstCopy(10, 10);
  EXPECT_EQ(m.frames(), 30u);
  EXPECT_EQ(m.frames_lost(), 0u);
}

TEST(ChannelLossMeterTest, NoSinglePacketFarOffReportsABurstOfLoss) {
  ChannelLossMeter m;
  m.OnFirstCopy(100, 1);
  m.OnFirstCopy(100'000, 1);  // forged, or a sender that jumped
  m.OnFirstCopy(101, 1);      // and back
  EXPECT_EQ(m.frames_lost(), 0u);
}

TEST(ChannelLossMeterTest, FrameNumbersWrap) {
  ChannelLossMeter m;
  m.OnFirstCopy(0xFFFFFFFEu, 1);
  m.OnFirstCopy(0xFFFFFFFFu, 1);
  m.OnFirstCopy(1, 1);  // 0 lost
  EXPECT_EQ(m.frames(), 4u);
  EXPECT_EQ(m.frames_lost(), 1u);
}

}  // namespace
}  // namespace mimic

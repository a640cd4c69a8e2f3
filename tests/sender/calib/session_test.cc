#include "sender/calib/session.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

TEST(SegmentTest, ParsesSecondsAndMilliseconds) {
  auto a = ParseSegment("0-2s=neutral");
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->start_s, 0);
  EXPECT_EQ(a->end_s, 2);
  EXPECT_EQ(a->label, "neutral");
  auto b = ParseSegment("3.5-5=smile");
  ASSERT_TRUE(b.ok());
  EXPECT_DOUBLE_EQ(b->start_s, 3.5);
  auto c = ParseSegment("1500-2250ms=blink_l");
  ASSERT_TRUE(c.ok());
  EXPECT_DOUBLE_EQ(c->start_s, 1.5);
  EXPECT_DOUBLE_EQ(c->end_s, 2.25);
}

TEST(SegmentTest, MalformedSegmentsNameTheProblem) {
  for (const char* bad : {"0-2s", "2-1s=x", "a-2s=x", "0-2s=", "0-2s=no spaces", "-1-2s=x",
                          "02s=x", "0-2h=x"}) {
    auto s = ParseSegment(bad);
    EXPECT_FALSE(s.ok()) << bad;
    if (!s.ok()) {
      EXPECT_NE(s.status().message().find(bad), std::string::npos);
    }
  }
}

TEST(SegmentTest, OverlapsAreRefusedAndOrderIsRestored) {
  auto ok = CheckSegments({*ParseSegment("3-5s=smile"), *ParseSegment("0-2s=neutral")});
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ((*ok)[0].label, "neutral");
  EXPECT_EQ(SegmentAt(*ok, 4.0), 1);
  EXPECT_EQ(SegmentAt(*ok, 2.5), -1);
  EXPECT_EQ(SegmentAt(*ok, 2.0), -1);  // end is exclusive
  EXPECT_FALSE(CheckSegments({*ParseSegment("0-3s=a"), *ParseSegment("2-4s=b")}).ok());
}

TEST(ModelDrivenSessionTest, WalksCountdownHoldPerTarget) {
  SessionOptions o;
  o.countdown_s = 3;
  o.hold_s = 2;
  o.settle_s = 0.5;
  auto s = ModelDrivenSession::Create({{"neutral", NeutralMotorVector()}, {"smile", NeutralMotorVector()}}, o);
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(s->duration_s(), 10);
  auto st = s->At(1.0);
  EXPECT_EQ(st.phase, ModelDrivenSession::Phase::kCountdown);
  EXPECT_EQ(st.target, 0);
  EXPECT_DOUBLE_EQ(st.remaining_s, 2.0);
  st = s->At(3.2);
  EXPECT_EQ(st.phase, ModelDrivenSession::Phase::kHold);
  EXPECT_EQ(s->LabelFor(3.2), -1);  // still settling
  EXPECT_EQ(s->LabelFor(3.6), 0);
  EXPECT_EQ(s->LabelFor(6.0), -1);  // countdown of target 1
  EXPECT_EQ(s->LabelFor(9.9), 1);
  st = s->At(10.0);
  EXPECT_EQ(st.phase, ModelDrivenSession::Phase::kDone);
  EXPECT_EQ(s->LabelFor(10.5), -1);
  EXPECT_NEAR(s->At(5.0).progress, 0.5, 1e-12);
  const auto segs = s->Segments();
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_DOUBLE_EQ(segs[1].start_s, 8.5);
  EXPECT_DOUBLE_EQ(segs[1].end_s, 10);
  // Segments and LabelFor agree.
  for (double t = 0; t < 10; t += 0.05) {
    const int seg = SegmentAt(segs, t);
    EXPECT_EQ(s->LabelFor(t), seg) << t;
  }
}

TEST(ModelDrivenSessionTest, BadOptionsAreRefused) {
  SessionOptions o;
  o.settle_s = 5;
  o.hold_s = 2;
  EXPECT_FALSE(ModelDrivenSession::Create({{"neutral", NeutralMotorVector()}}, o).ok());
  EXPECT_FALSE(ModelDrivenSession::Create({}).ok());
}

}  // namespace
}  // namespace mimic

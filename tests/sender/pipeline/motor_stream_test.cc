// MotorStream: the sender's policy between the mapper and the encoder —
// face-lost hysteresis and easing, the new-session intra, the stages in
// front of the encoder — on the real motor codec.
#include "sender/pipeline/motor_stream.h"

#include <gtest/gtest.h>

#include "common/codec/motor_codec.h"

namespace mimic {
namespace {

constexpr uint32_t kInterval = 33'333;

MotorVector Smile() {
  MotorVector y = NeutralMotorVector();
  y[kZygomaticMajorL] = y[kZygomaticMajorR] = 0.8f;
  return y;
}

MotorStream LowLatencyStream() {
  return MotorStream(std::make_unique<MotorFrameEncoder>(MotorCodecConfig::LowLatency()),
                     kInterval);
}

TEST(MotorStreamTest, AFaceMissingForFiveFramesIsLostOnceThenEasesToNeutral) {
  MotorStream stream = LowLatencyStream();
  for (uint32_t n = 0; n < 10; ++n) stream.Push(n, n * kInterval, Smile(), 0);
  int lost = 0;
  MotorStreamStep step;
  for (uint32_t n = 10; n < 60; ++n) {
    step = stream.Push(n, n * kInterval, std::nullopt, 0);
    if (n < 14) {
      EXPECT_EQ(step.frame.motor[kZygomaticMajorL], 0.8f) << "held at frame " << n;
    }
    if (step.face_change == FaceChange::kLost) ++lost;
  }
  EXPECT_EQ(lost, 1);
  EXPECT_TRUE(stream.face_lost());
  // 46 frames (1.5 s) after the loss, the 0.5 s ease is over.
  EXPECT_NEAR(step.frame.motor[kZygomaticMajorL], NeutralMotorVector()[kZygomaticMajorL], 1e-6);
  step = stream.Push(60, 60 * kInterval, Smile(), 0);
  EXPECT_EQ(step.face_change, FaceChange::kFoundAgain);
  EXPECT_EQ(step.frame.motor[kZygomaticMajorL], 0.8f);
}

TEST(MotorStreamTest, ANewSessionMakesTheNextBundleIntra) {
  MotorStream stream = LowLatencyStream();  // one frame a bundle, intra every 30
  int intra = 0;
  for (uint32_t n = 0; n < 20; ++n) {
    const MotorStreamStep step = stream.Push(n, n * kInterval, Smile(), n < 12 ? 1 : 2);
    ASSERT_EQ(step.bundles.size(), 1u);
    EXPECT_EQ(step.forced_intra, n == 0 || n == 12) << "frame " << n;
    if (step.bundles[0].starts_with_intra) {
      ++intra;
      EXPECT_TRUE(n == 0 || n == 12) << "frame " << n;
    }
  }
  EXPECT_EQ(intra, 2);
}

TEST(MotorStreamTest, TheSameSessionGetsIntraFramesOnlyOnItsPeriod) {
  MotorStream stream = LowLatencyStream();
  std::vector<uint32_t> intra;
  for (uint32_t n = 0; n < 90; ++n) {
    for (const EncodedBundle& b : stream.Push(n, n * kInterval, Smile(), 7).bundles) {
      if (b.starts_with_intra) intra.push_back(b.first_frame);
    }
  }
  EXPECT_EQ(intra, (std::vector<uint32_t>{0, 30, 60}));
}

// A per-control filter in front of the encoder sees every frame, the eased
// ones too, and what it writes is what is encoded.
class HalveJaw final : public FrameStage {
 public:
  void BeforeEncode(MotorFrame* frame) override {
    frame->motor[kJawOpen] *= 0.5f;
    ++seen;
  }
  int seen = 0;
};

TEST(MotorStreamTest, BeforeEncodeStagesSeeEveryFrameAndTheirOutputIsEncoded) {
  MotorCodecConfig config = MotorCodecConfig::LowLatency();
  MotorStream stream(std::make_unique<MotorFrameEncoder>(config), kInterval);
  HalveJaw stage;
  stream.AddStage(&stage);
  MotorDecoder decoder;
  MotorVector open = NeutralMotorVector();
  open[kJawOpen] = 0.8f;
  std::vector<MotorFrame> decoded;
  for (uint32_t n = 0; n < 20; ++n) {
    const auto mapped = n < 10 ? std::optional<MotorVector>(open) : std::nullopt;
    const MotorStreamStep step = stream.Push(n, n * kInterval, mapped, 0);
    // Mapped, then held for four frames: halved.
    if (n < 14) {
      EXPECT_NEAR(step.frame.motor[kJawOpen], 0.4f, 1e-6) << "frame " << n;
    }
    for (const EncodedBundle& b : step.bundles) {
      auto d = decoder.Decode(b);
      ASSERT_TRUE(d.ok()) << d.status().ToString();
      decoded.insert(decoded.end(), d->frames.begin(), d->frames.end());
    }
  }
  EXPECT_EQ(stage.seen, 20);
  ASSERT_EQ(decoded.size(), 20u);
  EXPECT_NEAR(decoded[5].motor[kJawOpen], 0.4f, 1.0f / 128);
}

}  // namespace
}  // namespace mimic

// The targets on the committed benchmark trajectory
// (tests/data/performance_60s.mimicrec: 60 s at 30 fps of the scripted
// performance, see sender/bitrate/scripted_performance.h), at the default
// quantisation and in the low-bitrate bundling mode.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "common/codec/motor_codec.h"
#include "common/codec/motor_recording.h"

namespace mimic {
namespace {

std::string TrajectoryPath() {
  const char* src = std::getenv("MIMIC_SOURCE_DIR");
  return std::string(src ? src : ".") + "/tests/data/performance_60s.mimicrec";
}

struct Result {
  double payload_kbps = 0;
  double max_abs_error = 0;  // of range
  size_t frames = 0;
};

Result EncodeAndDecode(const MotorRecording& rec) {
  MotorEncoder enc(MotorCodecConfig::LowBitrate());
  MotorDecoder dec;
  Result r;
  size_t bytes = 0, i = 0;
  auto take = [&](const EncodedBundle& b) {
    bytes += b.payload.size();
    auto out = dec.Decode(b);
    EXPECT_TRUE(out.ok()) << out.status().ToString();
    if (!out.ok()) return;
    for (const auto& f : out->frames) {
      for (int c = 0; c < kNumControls; ++c) {
        const double range = double{Info(c).max} - Info(c).min;
        r.max_abs_error = std::max(r.max_abs_error,
                                   std::abs(double{f.motor[c]} - rec.frames[i].motor[c]) / range);
      }
      ++i;
    }
  };
  for (const auto& f : rec.frames)
    for (const auto& b : enc.Push(f)) take(b);
  if (auto b = enc.Flush()) take(*b);
  r.frames = i;
  r.payload_kbps = bytes * 8.0 / (rec.frames.size() / (rec.frame_rate_millihz / 1000.0)) / 1000;
  return r;
}

TEST(CommittedTrajectoryTest, IsSixtySecondsAtThirtyFps) {
  auto rec = ReadMotorRecording(TrajectoryPath());
  ASSERT_TRUE(rec.ok()) << rec.status().ToString();
  EXPECT_EQ(rec->frame_rate_millihz, 30000u);
  EXPECT_EQ(rec->frames.size(), 1800u);
}

TEST(CommittedTrajectoryTest, MaxAbsErrorIsAtMostOne256thOfRange) {
  auto rec = ReadMotorRecording(TrajectoryPath());
  ASSERT_TRUE(rec.ok()) << rec.status().ToString();
  const Result r = EncodeAndDecode(*rec);
  EXPECT_EQ(r.frames, rec->frames.size());
  EXPECT_LE(r.max_abs_error, 1.0 / 256);
}

// The payload target (<= 1.0 kbit/s on this trajectory) is a size
// target, so deploy/bench.sh reports it as codec.payload_kbps against 1.0;
// it is not met (2.6 kbit/s): the trajectory's white tracker jitter alone
// carries 1.65 kbit/s at a 1/128 step with a 1/256 error bound
// (docs/bitstream.md, BENCHMARKS.md).

}  // namespace
}  // namespace mimic

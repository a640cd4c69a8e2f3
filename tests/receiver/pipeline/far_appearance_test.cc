// The far face becoming the person: a valid appearance is built off the
// render loop and fades in; a corrupt one is refused and counted with the
// generic face kept; a sender without one brings the generic face back.
#include "receiver/pipeline/far_appearance.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "common/appearance/appearance.h"
#include "common/transport/blob_transfer.h"

namespace mimic {
namespace {

// A plain 64x80 picture whose face fills it.
ReceivedAppearance Valid(Micros opened) {
  Appearance a;
  cv::Mat picture(80, 64, CV_8UC3, cv::Scalar(60, 90, 170));
  cv::imencode(".jpg", picture, a.jpeg);
  a.texture_width = 64;
  a.texture_height = 80;
  a.conformation.mouth_width = 1.1f;
  a.projection.scale_px_per_mm = 0.6f;
  a.projection.offset_px = {32, 30};
  const std::string bytes = SerializeAppearance(a);
  ReceivedAppearance r;
  r.bytes.assign(bytes.begin(), bytes.end());
  r.hash = HashBlob(r.bytes);
  r.session_open_us = opened;
  r.complete_us = opened + 100'000;
  return r;
}

class TextureSink final : public FrameSink {
 public:
  Status Show(const FaceFrame&) override { return Status::Ok(); }
  Status SetAppearance(const FaceTexture& t) override {
    ++calls;
    vertices = t.uvw.size();
    return Status::Ok();
  }
  int calls = 0;
  size_t vertices = 0;
};

// Polls until a build is applied (or 5 s pass).
std::optional<ReceivedAppearance> PollUntilApplied(FarAppearance& far, Micros now, FaceModel* face,
                                                   FrameSink* sink, bool expect_refusal = false) {
  ReceiverStats before;
  far.Fill(&before);
  for (int i = 0; i < 500; ++i) {
    StatusOr<std::optional<ReceivedAppearance>> got =
        far.Poll(now, NeutralMotorVector(), face, sink);
    EXPECT_TRUE(got.ok());
    if (got.ok() && got->has_value()) return **got;
    ReceiverStats s;
    far.Fill(&s);
    if (expect_refusal && s.appearances_refused > before.appearances_refused) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ADD_FAILURE() << "nothing applied in 5 s";
  return std::nullopt;
}

TEST(FarAppearanceTest, TheSendersFaceIsBuiltAsideAndFadesInOverSixHundredMs) {
  FarAppearance far;
  FaceModel face;
  TextureSink sink;
  far.Begin(Valid(1'000'000));
  // Nothing is drawn until the build is applied.
  EXPECT_EQ(far.Weight(1'000'000), 0.0f);
  const Micros applied = 1'500'000;
  ASSERT_TRUE(PollUntilApplied(far, applied, &face, &sink).has_value());
  EXPECT_TRUE(far.showing());
  EXPECT_EQ(sink.calls, 1);
  // The texture is the conformed head's, and the face is that head now.
  EXPECT_EQ(sink.vertices, face.rest_mesh().vertex_count());
  EXPECT_FLOAT_EQ(far.Weight(applied), 0.0f);
  EXPECT_NEAR(far.Weight(applied + FarAppearance::kFadeUs / 2), 0.5f, 1e-3f);
  EXPECT_FLOAT_EQ(far.Weight(applied + FarAppearance::kFadeUs), 1.0f);
  far.Shown(applied + 20'000);
  far.Shown(applied + 60'000);  // only the first counts
  ReceiverStats s;
  far.Fill(&s);
  EXPECT_EQ(s.appearance, "shown");
  EXPECT_NEAR(s.appearance_ready_ms, 520.0, 1e-6);
  EXPECT_GT(s.appearance_bytes, 0u);
  // The same person again (a reconnect) changes nothing.
  far.Begin(Valid(9'000'000));
  StatusOr<std::optional<ReceivedAppearance>> again =
      far.Poll(9'100'000, NeutralMotorVector(), &face, &sink);
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again->has_value());
  EXPECT_EQ(sink.calls, 1);
}

TEST(FarAppearanceTest, ACorruptAppearanceIsRefusedAndTheGenericFaceStays) {
  FarAppearance far;
  FaceModel face;
  TextureSink sink;
  ReceivedAppearance bad = Valid(0);
  bad.bytes.resize(bad.bytes.size() / 2);  // truncated: no valid JPEG
  for (size_t i = 0; i < bad.bytes.size(); i += 7) bad.bytes[i] ^= 0xa5;
  far.Begin(bad);
  EXPECT_FALSE(PollUntilApplied(far, 100'000, &face, &sink, true).has_value());
  ReceiverStats s;
  far.Fill(&s);
  EXPECT_EQ(s.appearances_refused, 1u);
  EXPECT_EQ(s.appearance, "refused");
  EXPECT_FALSE(far.showing());
  EXPECT_EQ(sink.calls, 0);
  EXPECT_EQ(far.Weight(1'000'000), 0.0f);
}

TEST(FarAppearanceTest, ASenderWithoutOneBringsTheGenericFaceBack) {
  FarAppearance far;
  FaceModel face;
  TextureSink sink;
  const size_t generic_vertices = face.rest_mesh().vertex_count();
  far.Begin(Valid(0));
  ASSERT_TRUE(PollUntilApplied(far, 0, &face, &sink).has_value());
  far.Begin(ReceivedAppearance{});
  StatusOr<std::optional<ReceivedAppearance>> got =
      far.Poll(10, NeutralMotorVector(), &face, &sink);
  ASSERT_TRUE(got.ok());
  EXPECT_FALSE(far.showing());
  EXPECT_EQ(sink.calls, 2);
  EXPECT_EQ(sink.vertices, 0u);  // an empty texture: the generic look
  EXPECT_EQ(face.rest_mesh().vertex_count(), generic_vertices);
  EXPECT_EQ(far.Weight(1'000'000), 0.0f);
}

}  // namespace
}  // namespace mimic

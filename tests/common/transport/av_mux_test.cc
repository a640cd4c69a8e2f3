#include "common/transport/av_mux.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

constexpr Micros kPacketUs = 80'000;

EncodedBundle Face(uint32_t first) {
  EncodedBundle b;
  b.first_frame = first;
  b.frame_count = 2;
  b.frame_interval_us = 33333;
  b.payload = "f";
  return b;
}

EncodedAudio Frame(uint32_t n) {
  EncodedAudio a;
  a.first_frame = n;
  a.frame_count = 1;
  a.capture_time_us = n * 40'000;
  a.payload = std::string(7, static_cast<char>('a' + n % 26));
  return a;
}

TEST(AvMuxer, TwoCodec2FramesAndTheHeldFaceMakeOnePacket) {
  AvMuxer mux(AudioMode::kCodec2_1300, kPacketUs);
  std::vector<MuxedPacket> out;
  mux.AddFace(Face(0), 0, &out);
  mux.AddAudio(Frame(0), 0, &out);
  EXPECT_TRUE(out.empty());
  mux.AddAudio(Frame(1), 40'000, &out);
  ASSERT_EQ(out.size(), 1u);
  ASSERT_TRUE(out[0].face && out[0].audio);
  EXPECT_EQ(out[0].audio->frame_count, 2u);
  EXPECT_EQ(out[0].audio->payload, std::string(7, 'a') + std::string(7, 'b'));
  EXPECT_EQ(out[0].audio->capture_time_us, 0);
}

TEST(AvMuxer, TheFaceNeverWaitsMoreThanOnePacketTimeAndATick) {
  AvMuxer mux(AudioMode::kCodec2_1300, kPacketUs);
  std::vector<MuxedPacket> out;
  const Micros wait = kPacketUs + AvMuxer::kFaceSlackUs;
  mux.AddFace(Face(0), 1000, &out);
  EXPECT_EQ(mux.next_deadline(), 1000 + wait);
  mux.Poll(1000 + wait - 1, &out);
  EXPECT_TRUE(out.empty());
  mux.Poll(1000 + wait, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].audio.has_value());
  EXPECT_EQ(mux.next_deadline(), INT64_MAX);
}

TEST(AvMuxer, ANewerFacePushesTheHeldOneOutWithThePendingAudio) {
  AvMuxer mux(AudioMode::kCodec2_1300, kPacketUs);
  std::vector<MuxedPacket> out;
  mux.AddFace(Face(0), 0, &out);
  mux.AddAudio(Frame(0), 0, &out);
  mux.AddFace(Face(2), 10, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].face->first_frame, 0u);
  ASSERT_TRUE(out[0].audio.has_value());
  EXPECT_EQ(out[0].audio->frame_count, 1u);
}

TEST(AvMuxer, AGapInAudioFrameNumbersStartsANewBlock) {
  AvMuxer mux(AudioMode::kCodec2_1300, kPacketUs);
  std::vector<MuxedPacket> out;
  mux.AddAudio(Frame(0), 0, &out);
  mux.AddAudio(Frame(5), 1, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].audio->first_frame, 0u);
  EXPECT_EQ(out[0].audio->frame_count, 1u);
}

TEST(AvMuxer, PausedAudioIsSentAloneAfterTwoPacketTimes) {
  AvMuxer mux(AudioMode::kCodec2_1300, kPacketUs);
  std::vector<MuxedPacket> out;
  mux.AddAudio(Frame(0), 0, &out);
  mux.Poll(2 * kPacketUs - 1, &out);
  EXPECT_TRUE(out.empty());
  mux.Poll(2 * kPacketUs, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].face.has_value());
}

TEST(AvMuxer, ABlockNeverExceedsTheFrameLimit) {
  AvMuxer mux(AudioMode::kCodec2_3200, 10'000'000);  // a packet time no block reaches
  std::vector<MuxedPacket> out;
  for (uint32_t i = 0; i < 2 * kMaxAudioFramesPerBlock; ++i) mux.AddAudio(Frame(i), 0, &out);
  ASSERT_FALSE(out.empty());
  for (const MuxedPacket& p : out) EXPECT_LE(p.audio->frame_count, kMaxAudioFramesPerBlock);
}

}  // namespace
}  // namespace mimic

#include "common/codec/motor_recording.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "common/base/file.h"

namespace mimic {
namespace {

MotorRecording Sample(int frames) {
  MotorRecording rec;
  rec.frame_rate_millihz = 30000;
  for (int i = 0; i < frames; ++i) {
    MotorFrame f;
    f.frame_number = 1000 + static_cast<uint32_t>(i);
    f.capture_time_us = 77'000'000 + i * 33333;
    f.motor[kJawOpen] = 0.01f * static_cast<float>(i % 100);
    f.motor[kHeadRoll] = -0.3f + 0.001f * static_cast<float>(i);
    rec.frames.push_back(f);
  }
  return rec;
}

// Rewrites the trailing checksum so a test can corrupt a field on purpose
// and reach the validation behind the checksum.
void FixCrc(std::string& bytes) {
  const uint32_t crc = Crc32(std::string_view(bytes).substr(0, bytes.size() - 4));
  for (int i = 0; i < 4; ++i)
    bytes[bytes.size() - 4 + i] = static_cast<char>((crc >> (8 * i)) & 0xFF);
}

void PutU32At(std::string& bytes, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

constexpr size_t kRecord = 12 + 4 * kNumControls;

TEST(MotorRecordingTest, RoundTripsEveryFieldExactly) {
  const MotorRecording rec = Sample(50);
  auto back = ParseMotorRecording(SerializeMotorRecording(rec));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->frame_rate_millihz, 30000u);
  ASSERT_EQ(back->frames.size(), 50u);
  for (size_t i = 0; i < 50; ++i) {
    EXPECT_EQ(back->frames[i].frame_number, rec.frames[i].frame_number);
    EXPECT_EQ(back->frames[i].capture_time_us, rec.frames[i].capture_time_us);
    EXPECT_EQ(0, std::memcmp(back->frames[i].motor.data(), rec.frames[i].motor.data(),
                             sizeof(float) * kNumControls));
  }
}

TEST(MotorRecordingTest, KnownCrcOfTheStandardCheckString) {
  EXPECT_EQ(Crc32("123456789"), 0xCBF43926u);
}

TEST(MotorRecordingTest, EveryTruncationIsRejected) {
  const std::string bytes = SerializeMotorRecording(Sample(3));
  for (size_t len = 0; len < bytes.size(); ++len) {
    auto r = ParseMotorRecording(std::string_view(bytes).substr(0, len));
    ASSERT_FALSE(r.ok()) << len;
    EXPECT_EQ(r.status().code(), StatusCode::kCorrupt) << len << ": " << r.status().ToString();
  }
}

TEST(MotorRecordingTest, AnyFlippedBitIsRejected) {
  const std::string bytes = SerializeMotorRecording(Sample(2));
  for (size_t i = 0; i < bytes.size(); ++i) {
    std::string bad = bytes;
    bad[i] ^= 0x10;
    EXPECT_FALSE(ParseMotorRecording(bad).ok()) << "byte " << i;
  }
}

TEST(MotorRecordingTest, TrailingBytesAreRejected) {
  std::string bytes = SerializeMotorRecording(Sample(2)) + "x";
  auto r = ParseMotorRecording(bytes);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("trailing"), std::string::npos);
}

TEST(MotorRecordingTest, OtherMuscleSetIsRefusedByName) {
  std::string bytes = SerializeMotorRecording(Sample(2));
  PutU32At(bytes, 12, MotorSetId() ^ 1);
  FixCrc(bytes);
  auto r = ParseMotorRecording(bytes);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kUnsupported);
  EXPECT_NE(r.status().message().find("muscle set"), std::string::npos);
}

TEST(MotorRecordingTest, WrongVersionOrMagicIsRefused) {
  std::string bytes = SerializeMotorRecording(Sample(1));
  std::string v = bytes;
  PutU32At(v, 8, 2);
  FixCrc(v);
  EXPECT_EQ(ParseMotorRecording(v).status().code(), StatusCode::kUnsupported);
  std::string m = bytes;
  m[0] = 'X';
  EXPECT_NE(ParseMotorRecording(m).status().message().find("magic"), std::string::npos);
}

TEST(MotorRecordingTest, OutOfRangeOrNonFiniteValuesAreRejected) {
  for (float bad : {2.0f, -0.5f, std::nanf(""), std::numeric_limits<float>::infinity()}) {
    std::string bytes = SerializeMotorRecording(Sample(2));
    uint32_t bits;
    std::memcpy(&bits, &bad, 4);
    PutU32At(bytes, 28 + kRecord + 12 + 4 * kJawOpen, bits);
    FixCrc(bytes);
    auto r = ParseMotorRecording(bytes);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.status().message().find("frame 1"), std::string::npos) << r.status().ToString();
  }
}

TEST(MotorRecordingTest, FrameNumbersMustIncreaseAndTimesMustNotGoBack) {
  std::string bytes = SerializeMotorRecording(Sample(3));
  std::string n = bytes;
  PutU32At(n, 28 + 2 * kRecord, 1000);  // frame 2 repeats frame 0's number
  FixCrc(n);
  EXPECT_FALSE(ParseMotorRecording(n).ok());
  std::string t = bytes;
  PutU32At(t, 28 + 2 * kRecord + 4, 5);  // frame 2's time far in the past
  PutU32At(t, 28 + 2 * kRecord + 8, 0);
  FixCrc(t);
  auto r = ParseMotorRecording(t);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("backwards"), std::string::npos);
}

TEST(MotorRecordingTest, HugeFrameCountIsRejectedWithoutAllocating) {
  std::string bytes = SerializeMotorRecording(Sample(1));
  PutU32At(bytes, 24, 0xFFFFFFFFu);
  FixCrc(bytes);
  EXPECT_EQ(ParseMotorRecording(bytes).status().code(), StatusCode::kCorrupt);
}

TEST(MotorRecordingTest, FileRoundTripAndClearErrorsForMissingFiles) {
  const std::string dir = ::testing::TempDir() + "/mimic_recording_test";
  ASSERT_TRUE(MakeDirs(dir).ok());
  const std::string path = dir + "/a.mimicrec";
  ASSERT_TRUE(WriteMotorRecording(path, Sample(10)).ok());
  auto r = ReadMotorRecording(path);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->frames.size(), 10u);
  auto missing = ReadMotorRecording(dir + "/missing.mimicrec");
  EXPECT_FALSE(missing.ok());
  ASSERT_TRUE(WriteFileAtomic(dir + "/junk.mimicrec", "MIMICREC junk").ok());
  auto junk = ReadMotorRecording(dir + "/junk.mimicrec");
  ASSERT_FALSE(junk.ok());
  EXPECT_NE(junk.status().message().find("junk.mimicrec"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mimic

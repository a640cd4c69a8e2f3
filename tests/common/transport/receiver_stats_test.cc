#include "common/transport/receiver_stats.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

ReceiverStats Sample() {
  ReceiverStats s;
  s.final = true;
  s.frames_rendered = 626;
  s.seconds = 29.798;
  s.bytes_received = 23021;
  s.payload_bytes_received = 3159;
  s.datagrams_received = 714;
  s.bundles_received = 706;
  s.frames_received = 706;
  s.frames_lost = 1;
  s.frames_late = 2;
  s.frames_duplicate = 3;
  s.frames_undecodable = 4;
  s.rejected = 5;
  s.sessions_opened = 1;
  s.latency_samples = 194;
  s.latency_p50_ms = 75.074;
  s.latency_p95_ms = 112.912;
  s.latency_max_ms = 364.673;
  s.playout = "smooth";
  s.transit_base_ms = 1.073;
  s.playout_delay_ms = 20;
  s.transit_p50_ms = 2.429;
  s.transit_p95_ms = 6.832;
  s.render_p50_ms = 46.968;
  s.render_p95_ms = 81.318;
  s.muscle_range = 0.9595;
  s.max_frame_gap_ms = 1104.118;
  s.max_frame_gap_at_s = 18.077;
  s.frames_not_shown = 7;
  s.video_start_frame = 13.5;
  return s;
}

TEST(ReceiverStatsTest, WhatIsWrittenReadsBackTheSame) {
  const ReceiverStats a = Sample();
  auto b = ParseReceiverStats(ReceiverStatsToJson(a));
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_EQ(b->final, a.final);
  EXPECT_EQ(b->frames_rendered, a.frames_rendered);
  EXPECT_DOUBLE_EQ(b->seconds, a.seconds);
  EXPECT_EQ(b->bytes_received, a.bytes_received);
  EXPECT_EQ(b->frames_undecodable, a.frames_undecodable);
  EXPECT_EQ(b->rejected, a.rejected);
  EXPECT_EQ(b->latency_samples, a.latency_samples);
  EXPECT_DOUBLE_EQ(b->latency_p95_ms, a.latency_p95_ms);
  EXPECT_EQ(b->playout, "smooth");
  EXPECT_DOUBLE_EQ(b->muscle_range, a.muscle_range);
  EXPECT_DOUBLE_EQ(b->max_frame_gap_at_s, a.max_frame_gap_at_s);
  EXPECT_EQ(b->frames_not_shown, a.frames_not_shown);
  EXPECT_DOUBLE_EQ(b->video_start_frame, a.video_start_frame);
}

TEST(ReceiverStatsTest, TheFileKeepsItsKeysInOrderWithFiguresRounded) {
  ReceiverStats s = Sample();
  s.seconds = 1.0 / 3.0;
  const std::string json = ReceiverStatsToJson(s);
  EXPECT_EQ(json.rfind("{\n  \"final\": true,\n  \"frames_rendered\": 626,\n", 0), 0u) << json;
  EXPECT_NE(json.find("\"seconds\": 0.333,"), std::string::npos) << json;
  EXPECT_LT(json.find("\"latency_p95_ms\""), json.find("\"playout\""));
  EXPECT_EQ(json.back(), '\n');
}

TEST(ReceiverStatsTest, OnlyTheCountersAreRequired) {
  auto s = ParseReceiverStats(
      "{\"final\": false, \"seconds\": 2.5, \"bytes_received\": 10, "
      "\"payload_bytes_received\": 4, \"datagrams_received\": 2, \"frames_received\": 3, "
      "\"frames_lost\": 0, \"frames_late\": 0, \"frames_duplicate\": 0, "
      "\"frames_undecodable\": 0, \"rejected\": 0}");
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_EQ(s->frames_received, 3u);
  EXPECT_EQ(s->frames_rendered, 0);
  EXPECT_DOUBLE_EQ(s->video_start_frame, -1);
}

TEST(ReceiverStatsTest, BrokenOrIncompleteFilesAreCorruptNamingTheField) {
  EXPECT_EQ(ParseReceiverStats("").status().code(), StatusCode::kCorrupt);
  EXPECT_EQ(ParseReceiverStats("[1, 2]").status().code(), StatusCode::kCorrupt);
  std::string json = ReceiverStatsToJson(Sample());
  const std::string truncated = json.substr(0, json.size() / 2);
  EXPECT_EQ(ParseReceiverStats(truncated).status().code(), StatusCode::kCorrupt);
  std::string missing = json;
  missing.replace(missing.find("\"frames_lost\""), 13, "\"frames_gone\"");
  const auto m = ParseReceiverStats(missing);
  EXPECT_EQ(m.status().code(), StatusCode::kCorrupt);
  EXPECT_NE(m.status().message().find("frames_lost"), std::string::npos);
  std::string fraction = json;
  fraction.replace(fraction.find("\"rejected\": 5"), 13, "\"rejected\": 5.5");
  EXPECT_EQ(ParseReceiverStats(fraction).status().code(), StatusCode::kCorrupt);
  EXPECT_EQ(ReadReceiverStats("/nonexistent/receiver.json").status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace mimic

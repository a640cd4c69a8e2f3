#include "sender/bitrate/live_counters.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

std::string Stats(bool final, double seconds, int datagrams, int bytes, int payload, int rx) {
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "{\n  \"final\": %s,\n  \"frames_rendered\": 10,\n  \"seconds\": %.3f,\n"
                "  \"bytes_received\": %d,\n  \"payload_bytes_received\": %d,\n"
                "  \"datagrams_received\": %d,\n  \"bundles_received\": 3,\n"
                "  \"frames_received\": %d,\n  \"frames_lost\": 1,\n  \"frames_late\": 2,\n"
                "  \"frames_duplicate\": 3,\n  \"frames_undecodable\": 4,\n  \"rejected\": 5\n}\n",
                final ? "true" : "false", seconds, bytes, payload, datagrams, rx);
  return buf;
}

TEST(LiveCountersTest, ReadsWhatTheReceiverWrites) {
  auto c = ParseLiveCounters(Stats(false, 12.5, 40, 5000, 3000, 330));
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_FALSE(c->final);
  EXPECT_DOUBLE_EQ(c->seconds, 12.5);
  EXPECT_EQ(c->frames_received, 330u);
  EXPECT_EQ(c->frames_lost, 1u);
  EXPECT_EQ(c->frames_late, 2u);
  EXPECT_EQ(c->frames_duplicate, 3u);
  EXPECT_EQ(c->frames_undecodable, 4u);
  EXPECT_EQ(c->rejected, 5u);
  EXPECT_TRUE(ParseLiveCounters(Stats(true, 1, 1, 1, 1, 1))->final);
}

TEST(LiveCountersTest, RateIsTheBytesBetweenTwoReadsWithHeaders) {
  const LiveCounters a = *ParseLiveCounters(Stats(false, 10, 30, 4000, 3000, 300));
  const LiveCounters b = *ParseLiveCounters(Stats(false, 12, 36, 4600, 3400, 360));
  const LiveRates r = RatesBetween(b, &a);
  EXPECT_DOUBLE_EQ(r.seconds, 2);
  EXPECT_DOUBLE_EQ(r.payload_kbps, 400.0 * 8 / 2 / 1000);
  EXPECT_DOUBLE_EQ(r.wire_kbps_ipv4, (600.0 + 6 * 28) * 8 / 2 / 1000);
  EXPECT_DOUBLE_EQ(r.datagrams_per_s, 3);
  // Over the whole run without an earlier read; none across a restart.
  EXPECT_DOUBLE_EQ(RatesBetween(b, nullptr).payload_kbps, 3400.0 * 8 / 12 / 1000);
  EXPECT_DOUBLE_EQ(RatesBetween(a, &b).seconds, 0);
  EXPECT_NE(DescribeLive(b, r).find("rx 360 lost 1 late 2 dup 3 undecodable 4 rejected 5"),
            std::string::npos);
}

TEST(LiveCountersTest, MissingOrBadFieldsAreCorrupt) {
  EXPECT_EQ(ParseLiveCounters("{}").status().code(), StatusCode::kCorrupt);
  std::string s = Stats(false, 1, 1, 1, 1, 1);
  s.replace(s.find("\"frames_lost\": 1"), 16, "\"frames_lost\": -1");
  EXPECT_EQ(ParseLiveCounters(s).status().code(), StatusCode::kCorrupt);
  std::string t = Stats(false, 1, 1, 1, 1, 1);
  t.replace(t.find("false"), 5, "maybe");
  EXPECT_EQ(ParseLiveCounters(t).status().code(), StatusCode::kCorrupt);
  EXPECT_EQ(ReadLiveCounters("/nonexistent/stats.json").status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace mimic

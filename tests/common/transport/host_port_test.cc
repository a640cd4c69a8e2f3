#include "common/transport/host_port.h"

#include <gtest/gtest.h>

namespace mimic {
namespace {

TEST(HostPortTest, SplitsHostAndPortInEverySpellingTheProgramsTake) {
  auto v4 = ParseHostPort("192.0.2.10:5004");
  ASSERT_TRUE(v4.ok());
  EXPECT_EQ(v4->host, "192.0.2.10");
  EXPECT_EQ(v4->port, 5004);
  auto v6 = ParseHostPort("[::1]:6000");
  ASSERT_TRUE(v6.ok());
  EXPECT_EQ(v6->host, "::1");
  EXPECT_EQ(v6->port, 6000);
  auto bare_v6 = ParseHostPort("::1:6000");
  ASSERT_TRUE(bare_v6.ok());
  EXPECT_EQ(bare_v6->host, "::1");
  auto name = ParseHostPort("localhost:7");
  ASSERT_TRUE(name.ok());
  EXPECT_EQ(name->host, "localhost");
}

TEST(HostPortTest, ABarePortNeedsADefaultHost) {
  EXPECT_EQ(ParseHostPort("5004").status().code(), StatusCode::kInvalidArgument);
  auto listen = ParseHostPort("5004", {.default_host = "0.0.0.0"});
  ASSERT_TRUE(listen.ok());
  EXPECT_EQ(listen->host, "0.0.0.0");
  EXPECT_EQ(listen->port, 5004);
}

TEST(HostPortTest, PortZeroOnlyWhereAnyFreePortMakesSense) {
  EXPECT_FALSE(ParseHostPort("127.0.0.1:0").ok());
  EXPECT_TRUE(ParseHostPort("127.0.0.1:0", {.allow_port_zero = true}).ok());
}

TEST(HostPortTest, MalformedTextIsRefusedWithTheTextInTheMessage) {
  for (const char* bad : {"127.0.0.1:", ":5004", "127.0.0.1:65536", "127.0.0.1:50x4", "[::1]5004",
                          "[::1", "host:123456", "127.0.0.1:-1"}) {
    const auto r = ParseHostPort(bad, {.default_host = "0.0.0.0"});
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << bad;
    EXPECT_NE(r.status().message().find(bad), std::string::npos) << r.status().message();
  }
}

TEST(HostPortTest, NumericParsingNeverResolvesNames) {
  auto a = ParseNumericHostPort("[::1]:5004");
  ASSERT_TRUE(a.ok());
  EXPECT_TRUE(a->is_v6);
  EXPECT_EQ(a->ToString(), "[::1]:5004");
  EXPECT_FALSE(ParseNumericHostPort("localhost:5004").ok());
  EXPECT_EQ(ParseNumericHostPort("9", {.default_host = "127.0.0.1"})->ToString(), "127.0.0.1:9");
}

TEST(HostPortTest, ResolvingTakesNumericHostsAsTheyAreAndRefusesWhatDoesNotParse) {
  EXPECT_EQ(ResolveHostPort("127.0.0.1:5004")->ToString(), "127.0.0.1:5004");
  EXPECT_EQ(ResolveHostPort("[::1]:5004")->ToString(), "[::1]:5004");
  EXPECT_EQ(ResolveHostPort("localhost").status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mimic

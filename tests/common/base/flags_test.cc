#include "common/base/flags.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace mimic {
namespace {

struct Parsed {
  std::string name = "default";
  int64_t port = 7000;
  double theta = 0.7;
  bool verbose = false;
  std::vector<std::string> segments;
};

Status ParseInto(Parsed& p, std::vector<const char*> args, Flags** out = nullptr) {
  static Flags* flags = nullptr;
  delete flags;
  flags = new Flags("prog", "[options]", "summary");
  flags->AddString("name", &p.name, "a name");
  flags->AddInt("port", &p.port, "a port");
  flags->AddDouble("theta", &p.theta, "a threshold");
  flags->AddBool("verbose", &p.verbose, "talk more");
  flags->AddList("segment", &p.segments, "a segment");
  args.insert(args.begin(), "prog");
  if (out) *out = flags;
  return flags->Parse(static_cast<int>(args.size()), args.data());
}

TEST(FlagsTest, ParsesBothValueForms) {
  Parsed p;
  ASSERT_TRUE(ParseInto(p, {"--name", "alice", "--port=9000", "--theta", "0.5"}).ok());
  EXPECT_EQ(p.name, "alice");
  EXPECT_EQ(p.port, 9000);
  EXPECT_DOUBLE_EQ(p.theta, 0.5);
}

TEST(FlagsTest, BooleansHaveNegatedForm) {
  Parsed p;
  ASSERT_TRUE(ParseInto(p, {"--verbose"}).ok());
  EXPECT_TRUE(p.verbose);
  ASSERT_TRUE(ParseInto(p, {"--no-verbose"}).ok());
  EXPECT_FALSE(p.verbose);
}

TEST(FlagsTest, RepeatableFlagCollectsEveryUse) {
  Parsed p;
  ASSERT_TRUE(ParseInto(p, {"--segment", "0-2s=neutral", "--segment", "3-5s=smile"}).ok());
  EXPECT_EQ(p.segments, (std::vector<std::string>{"0-2s=neutral", "3-5s=smile"}));
}

TEST(FlagsTest, UnknownFlagIsAnErrorNamingIt) {
  Parsed p;
  Status s = ParseInto(p, {"--bogus"});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("--bogus"), std::string::npos);
}

TEST(FlagsTest, MalformedNumbersAndMissingValuesAreErrors) {
  Parsed p;
  EXPECT_FALSE(ParseInto(p, {"--port", "12x"}).ok());
  EXPECT_FALSE(ParseInto(p, {"--port", "99999999999999999999999"}).ok());
  EXPECT_FALSE(ParseInto(p, {"--theta", "nan"}).ok());
  EXPECT_FALSE(ParseInto(p, {"--name"}).ok());
  EXPECT_FALSE(ParseInto(p, {"stray"}).ok());
  EXPECT_FALSE(ParseInto(p, {"--verbose=maybe"}).ok());
}

TEST(FlagsTest, HelpStopsParsingAndUsageListsEveryFlagWithDefaults) {
  Parsed p;
  Flags* flags = nullptr;
  ASSERT_TRUE(ParseInto(p, {"--help", "--bogus"}, &flags).ok());
  EXPECT_TRUE(flags->help_requested());
  const std::string usage = flags->Usage();
  for (const char* name : {"--name", "--port", "--theta", "--verbose", "--segment", "--help"}) {
    EXPECT_NE(usage.find(name), std::string::npos) << name;
  }
  EXPECT_NE(usage.find("[default: 7000]"), std::string::npos);
  EXPECT_EQ(usage.rfind("Usage: prog", 0), 0u);
}

TEST(RunMainTest, ExitCodesFollowTheConvention) {
  auto run = [](std::vector<const char*> args, StatusOr<int> result) {
    Flags flags("prog", "", "summary");
    args.insert(args.begin(), "prog");
    return RunMain(flags, static_cast<int>(args.size()), args.data(),
                   [&]() { return result; });
  };
  EXPECT_EQ(run({}, 0), kExitOk);
  EXPECT_EQ(run({"--help"}, IoError("not reached")), kExitOk);
  EXPECT_EQ(run({"--nope"}, 0), kExitUsage);
  EXPECT_EQ(run({}, IoError("disk")), kExitFailure);
  EXPECT_EQ(run({}, InvalidArgument("bad value")), kExitUsage);
  EXPECT_EQ(run({}, 7), 7);
}

}  // namespace
}  // namespace mimic

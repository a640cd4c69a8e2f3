#include "common/base/flags.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/base/log.h"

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

TEST(FlagsTest, GivenTellsASetFlagFromOneLeftAtItsDefault) {
  Parsed p;
  Flags* flags = nullptr;
  // --theta is given its default value: still given.
  ASSERT_TRUE(ParseInto(p, {"--theta", "0.7", "--no-verbose", "--port=7000"}, &flags).ok());
  EXPECT_TRUE(flags->Given("theta"));
  EXPECT_TRUE(flags->Given("verbose"));
  EXPECT_TRUE(flags->Given("port"));
  EXPECT_FALSE(flags->Given("name"));
  EXPECT_FALSE(flags->Given("segment"));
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

// A scratch config directory standing in for ~/.config, so a developer's
// own saved settings never leak into the tests.
class ConfigFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mimic_flags_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_ / "mimic");
    setenv("XDG_CONFIG_HOME", dir_.c_str(), 1);
  }
  void TearDown() override {
    unsetenv("XDG_CONFIG_HOME");
    std::filesystem::remove_all(dir_);
    SetLogLevel(LogLevel::kInfo);
  }
  std::string Write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  std::filesystem::path dir_;
};

TEST_F(ConfigFileTest, DefaultFileSetsFlagsAndTheCommandLineOverridesIt) {
  Write("mimic/prog.conf",
        "# saved settings\n"
        "name = from-file   # trailing comment\n"
        "port=8000\n"
        "\n"
        "verbose = yes\n"
        "segment = 1-2s=smile\n");
  Parsed p;
  Flags* flags = nullptr;
  ASSERT_TRUE(ParseInto(p, {"--port", "9000", "--segment", "3-4s=neutral"}, &flags).ok());
  EXPECT_EQ(p.name, "from-file");
  EXPECT_EQ(p.port, 9000);
  EXPECT_TRUE(p.verbose);
  EXPECT_EQ(p.segments, (std::vector<std::string>{"1-2s=smile", "3-4s=neutral"}));
  EXPECT_EQ(flags->config_path(), (dir_ / "mimic/prog.conf").string());
  // A setting from the file counts as given, like one from the command line.
  EXPECT_TRUE(flags->Given("name"));
  EXPECT_TRUE(flags->Given("port"));
  EXPECT_FALSE(flags->Given("theta"));
}

TEST_F(ConfigFileTest, ExplicitConfigFileAndNoneReplaceTheDefault) {
  Write("mimic/prog.conf", "name = default-file\n");
  const std::string other = Write("other.conf", "name = other-file\n");
  Parsed p;
  ASSERT_TRUE(ParseInto(p, {"--config", other.c_str()}).ok());
  EXPECT_EQ(p.name, "other-file");
  Parsed q;
  ASSERT_TRUE(ParseInto(q, {"--config=none"}).ok());
  EXPECT_EQ(q.name, "default");
}

TEST_F(ConfigFileTest, BadLinesAreUsageErrorsNamingFileAndLine) {
  Parsed p;
  const std::string bogus = Write("bogus.conf", "name = ok\nbogus = 1\n");
  Status s = ParseInto(p, {"--config", bogus.c_str()});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("bogus.conf:2: unknown setting 'bogus'"), std::string::npos)
      << s.message();
  for (const char* text : {"just words\n", "port = 12x\n", "verbose = maybe\n",
                           "config = x.conf\n"}) {
    const std::string path = Write("bad.conf", text);
    EXPECT_EQ(ParseInto(p, {"--config", path.c_str()}).code(), StatusCode::kInvalidArgument) << text;
  }
  EXPECT_EQ(ParseInto(p, {"--config", (dir_ / "missing.conf").string().c_str()}).code(),
            StatusCode::kInvalidArgument);
}

TEST_F(ConfigFileTest, HelpWorksEvenWithABrokenDefaultFile) {
  Write("mimic/prog.conf", "bogus\n");
  Parsed p;
  Flags* flags = nullptr;
  ASSERT_TRUE(ParseInto(p, {"--help"}, &flags).ok());
  EXPECT_TRUE(flags->help_requested());
  EXPECT_FALSE(ParseInto(p, {}).ok());
}

TEST_F(ConfigFileTest, LogLevelIsBuiltInFromTheCommandLineOrTheFile) {
  Parsed p;
  Flags* flags = nullptr;
  ASSERT_TRUE(ParseInto(p, {"--log-level", "warn"}, &flags).ok());
  EXPECT_EQ(GetLogLevel(), LogLevel::kWarn);
  EXPECT_EQ(flags->log_level(), "warn");
  Write("mimic/prog.conf", "log-level = error\n");
  ASSERT_TRUE(ParseInto(p, {}).ok());
  EXPECT_EQ(GetLogLevel(), LogLevel::kError);
  EXPECT_EQ(ParseInto(p, {"--log-level", "loud"}).code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(ParseInto(p, {"--help"}, &flags).ok());
  EXPECT_NE(flags->Usage().find("--log-level"), std::string::npos);
  EXPECT_NE(flags->Usage().find("--config"), std::string::npos);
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
  EXPECT_EQ(run({}, UnusableInput("no face in the video")), kExitFailure);
  EXPECT_EQ(run({}, 7), 7);
}

}  // namespace
}  // namespace mimic

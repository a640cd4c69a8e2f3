#include "common/transport/key_source.h"

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace mimic {
namespace {

class KeySourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("key_source_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    ::unsetenv("MIMIC_KEY");
  }
  void TearDown() override {
    std::filesystem::remove_all(dir_);
    ::unsetenv("MIMIC_KEY");
  }
  std::string Write(const std::string& name, const std::string& text, mode_t mode) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    ::chmod(path.c_str(), mode);
    return path;
  }
  // Parses `args` (no config file) and resolves the key.
  // The passphrase, "" when unkeyed.
  StatusOr<std::string> Resolve(std::vector<std::string> args) {
    Flags flags("key_source_test", "", "");
    KeyFlags k;
    AddKeyFlags(&flags, &k);
    std::vector<const char*> argv = {"key_source_test", "--config", "none"};
    for (const auto& a : args) argv.push_back(a.c_str());
    Status parsed = flags.Parse(static_cast<int>(argv.size()), argv.data());
    if (!parsed.ok()) return parsed;
    std::string passphrase = "unset";
    MIMIC_RETURN_IF_ERROR(ResolveKey(flags, k, &passphrase));
    return passphrase;
  }
  std::filesystem::path dir_;
};

TEST_F(KeySourceTest, OwnerOnlyFileGivesItsFirstLine) {
  const std::string path = Write("k", "correct horse battery\nsecond line\n", 0600);
  auto key = Resolve({"--key-file", path});
  ASSERT_TRUE(key.ok()) << key.status().message();
  EXPECT_EQ(*key, "correct horse battery");
}

TEST_F(KeySourceTest, FileReadableByOthersIsRefusedNamingItsMode) {
  const std::string path = Write("k", "secret\n", 0644);
  auto key = Resolve({"--key-file", path});
  ASSERT_FALSE(key.ok());
  EXPECT_EQ(key.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(key.status().message().find("mode 0644"), std::string::npos)
      << key.status().message();
  EXPECT_NE(key.status().message().find("chmod 600"), std::string::npos);
}

TEST_F(KeySourceTest, FileWritableByGroupIsRefused) {
  const std::string path = Write("k", "secret\n", 0620);
  EXPECT_FALSE(Resolve({"--key-file", path}).ok());
}

TEST_F(KeySourceTest, EmptyFirstLineIsRefused) {
  const std::string path = Write("k", "\nsecret\n", 0600);
  auto key = Resolve({"--key-file", path});
  ASSERT_FALSE(key.ok());
  EXPECT_EQ(key.status().code(), StatusCode::kInvalidArgument);
}

TEST_F(KeySourceTest, MissingFileIsNotFound) {
  auto key = Resolve({"--key-file", (dir_ / "absent").string()});
  ASSERT_FALSE(key.ok());
  EXPECT_EQ(key.status().code(), StatusCode::kNotFound);
}

TEST_F(KeySourceTest, DirectoryIsNotAKeyFile) {
  auto key = Resolve({"--key-file", dir_.string()});
  ASSERT_FALSE(key.ok());
  EXPECT_EQ(key.status().code(), StatusCode::kInvalidArgument);
}

TEST_F(KeySourceTest, KeyAndKeyFileTogetherAreAUsageError) {
  const std::string path = Write("k", "secret\n", 0600);
  auto key = Resolve({"--key", "other", "--key-file", path});
  ASSERT_FALSE(key.ok());
  EXPECT_EQ(key.status().code(), StatusCode::kInvalidArgument);
}

TEST_F(KeySourceTest, EnvironmentIsUsedWhenNoFlagIsGiven) {
  ::setenv("MIMIC_KEY", "from the environment", 1);
  auto key = Resolve({});
  ASSERT_TRUE(key.ok());
  EXPECT_EQ(*key, "from the environment");
}

TEST_F(KeySourceTest, KeyFileWinsOverEnvironment) {
  ::setenv("MIMIC_KEY", "from the environment", 1);
  const std::string path = Write("k", "from the file", 0400);
  auto key = Resolve({"--key-file", path});
  ASSERT_TRUE(key.ok());
  EXPECT_EQ(*key, "from the file");
}

TEST_F(KeySourceTest, NoSourceMeansUnkeyed) {
  auto key = Resolve({});
  ASSERT_TRUE(key.ok());
  EXPECT_EQ(*key, "");
}

TEST(EnvironmentWithKeyTest, ReplacesAnInheritedKeyAndKeepsTheRest) {
  const char* env[] = {"HOME=/root", "MIMIC_KEY=old", "MIMIC_KEYS=unrelated", nullptr};
  const auto out = EnvironmentWithKey(env, "new one");
  EXPECT_EQ(out, (std::vector<std::string>{"HOME=/root", "MIMIC_KEYS=unrelated",
                                           "MIMIC_KEY=new one"}));
}

TEST(EnvironmentWithKeyTest, UnkeyedChildGetsNoKey) {
  const char* env[] = {"MIMIC_KEY=inherited", "PATH=/bin", nullptr};
  EXPECT_EQ(EnvironmentWithKey(env, ""), (std::vector<std::string>{"PATH=/bin"}));
}

}  // namespace
}  // namespace mimic

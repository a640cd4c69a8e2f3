#include "common/base/file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace mimic {
namespace {

class FileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mimic_file_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

TEST_F(FileTest, WriteThenReadRoundTripsBinaryBytes) {
  std::string bytes("a\0b\xff\n", 5);
  ASSERT_TRUE(WriteFileAtomic(Path("x.bin"), bytes).ok());
  auto read = ReadFile(Path("x.bin"));
  ASSERT_TRUE(read.ok()) << read.status().ToString();
  EXPECT_EQ(*read, bytes);
}

TEST_F(FileTest, OverwriteReplacesWholeFileAndLeavesNoTemporaries) {
  ASSERT_TRUE(WriteFileAtomic(Path("p"), std::string(10000, 'a')).ok());
  ASSERT_TRUE(WriteFileAtomic(Path("p"), "short").ok());
  EXPECT_EQ(*ReadFile(Path("p")), "short");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST_F(FileTest, MissingFileIsNotFound) {
  auto read = ReadFile(Path("nope"));
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.status().code(), StatusCode::kNotFound);
  EXPECT_NE(read.status().message().find("nope"), std::string::npos);
}

TEST_F(FileTest, FileOverTheLimitIsRefusedAsCorrupt) {
  ASSERT_TRUE(WriteFileAtomic(Path("big"), std::string(2048, 'x')).ok());
  auto read = ReadFile(Path("big"), 1024);
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.status().code(), StatusCode::kCorrupt);
}

TEST_F(FileTest, WriteIntoMissingDirectoryFailsCleanly) {
  Status s = WriteFileAtomic(Path("no/such/dir/file"), "x");
  EXPECT_EQ(s.code(), StatusCode::kIoError);
}

TEST_F(FileTest, DirectoryIsNotReadAsAFile) {
  auto read = ReadFile(dir_.string());
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace mimic

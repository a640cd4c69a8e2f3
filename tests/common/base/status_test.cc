#include "common/base/status.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace mimic {
namespace {

TEST(StatusTest, DefaultIsOk) {
  Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kOk);
  EXPECT_EQ(s.ToString(), "ok");
}

TEST(StatusTest, ErrorCarriesCodeAndMessageInOneLine) {
  Status s = Corrupt("profile.bin: truncated view 2");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kCorrupt);
  EXPECT_EQ(s.ToString(), "corrupt: profile.bin: truncated view 2");
  EXPECT_EQ(s.ToString().find('\n'), std::string::npos);
}

TEST(StatusTest, WithContextPrefixesMessageAndKeepsCode) {
  Status s = NotFound("no such file").WithContext("/tmp/x.profile");
  EXPECT_EQ(s.code(), StatusCode::kNotFound);
  EXPECT_EQ(s.message(), "/tmp/x.profile: no such file");
  EXPECT_TRUE(Status::Ok().WithContext("ignored").ok());
}

TEST(StatusTest, EveryCodeHasADistinctName) {
  const StatusCode codes[] = {StatusCode::kOk,         StatusCode::kInvalidArgument,
                              StatusCode::kNotFound,   StatusCode::kCorrupt,
                              StatusCode::kUnsupported, StatusCode::kUnavailable,
                              StatusCode::kIoError,    StatusCode::kInternal,
                              StatusCode::kUnusableInput};
  for (auto a : codes) {
    for (auto b : codes) {
      if (a != b) {
        EXPECT_STRNE(StatusCodeName(a), StatusCodeName(b));
      }
    }
  }
}

// A calibration stage refusing what the video gave it is the input's
// failure once the command line has been checked; other codes are kept.
TEST(StatusTest, AsInputFailureRelabelsOnlyInvalidArgument) {
  const Status refused = AsInputFailure(InvalidArgument("fit: only 3 model points"));
  EXPECT_EQ(refused.code(), StatusCode::kUnusableInput);
  EXPECT_EQ(refused.message(), "fit: only 3 model points");
  EXPECT_EQ(AsInputFailure(IoError("disk")), IoError("disk"));
  EXPECT_TRUE(AsInputFailure(Status::Ok()).ok());
}

StatusOr<int> ParsePositive(int x) {
  if (x <= 0) return InvalidArgument("must be positive, got " + std::to_string(x));
  return x;
}

StatusOr<int> Doubled(int x) {
  MIMIC_ASSIGN_OR_RETURN(int v, ParsePositive(x));
  return 2 * v;
}

Status CheckBoth(int a, int b) {
  MIMIC_RETURN_IF_ERROR(ParsePositive(a).status());
  MIMIC_RETURN_IF_ERROR(ParsePositive(b).status());
  return Status::Ok();
}

TEST(StatusOrTest, HoldsValueOrError) {
  auto good = ParsePositive(3);
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 3);
  auto bad = ParsePositive(-1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(bad.status().message(), "must be positive, got -1");
}

TEST(StatusOrTest, AssignOrReturnPropagatesFirstError) {
  EXPECT_EQ(*Doubled(4), 8);
  EXPECT_EQ(Doubled(0).status().message(), "must be positive, got 0");
  EXPECT_TRUE(CheckBoth(1, 2).ok());
  EXPECT_EQ(CheckBoth(1, -2).message(), "must be positive, got -2");
}

TEST(StatusOrTest, HoldsMoveOnlyValues) {
  StatusOr<std::unique_ptr<int>> p(std::make_unique<int>(7));
  ASSERT_TRUE(p.ok());
  std::unique_ptr<int> taken = std::move(p).value();
  EXPECT_EQ(*taken, 7);
}

TEST(StatusOrDeathTest, ValueOfErrorIsAProgrammerError) {
  StatusOr<int> bad = IoError("disk gone");
  EXPECT_DEATH((void)bad.value(), "MIMIC_CHECK failed");
}

}  // namespace
}  // namespace mimic

#include "core/common/status.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

Status FailsWith(StatusCode code) { return Status(code, "inner"); }

Status Chain(StatusCode code) {
  FLEETSLAM_RETURN_IF_ERROR(FailsWith(code));
  return InvalidArgument("not reached unless OK");
}

TEST(StatusTest, OkByDefaultAndToString) {
  EXPECT_TRUE(Status().ok());
  EXPECT_EQ(Status().ToString(), "OK");
  EXPECT_EQ(NotFound("vehicle x").ToString(), "NOT_FOUND: vehicle x");
}

TEST(StatusTest, CodesMatchGrpcNumbering) {
  EXPECT_EQ(static_cast<int>(StatusCode::kInvalidArgument), 3);
  EXPECT_EQ(static_cast<int>(StatusCode::kResourceExhausted), 8);
  EXPECT_EQ(static_cast<int>(StatusCode::kUnimplemented), 12);
}

TEST(StatusTest, ReturnIfErrorPropagatesFirstError) {
  EXPECT_EQ(Chain(StatusCode::kOutOfRange).code(), StatusCode::kOutOfRange);
  EXPECT_EQ(Chain(StatusCode::kOk).code(), StatusCode::kInvalidArgument);
}

TEST(StatusTest, WithContextPrefixesOnlyErrors) {
  EXPECT_EQ(InvalidArgument("range_m").WithContext("seq 4").message(), "seq 4: range_m");
  EXPECT_TRUE(Status::Ok().WithContext("seq 4").ok());
}

TEST(StatusOrTest, HoldsValueOrStatus) {
  StatusOr<int> v = 7;
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(*v, 7);
  StatusOr<int> e = NotFound("gone");
  EXPECT_FALSE(e.ok());
  EXPECT_EQ(e.status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace fleetslam

#include "core/security/principal_limits.h"

#include <gtest/gtest.h>

#include <optional>
#include <vector>

namespace fleetslam {
namespace {

using namespace std::chrono_literals;

TEST(PrincipalLimitsTest, StreamsAreCountedPerPrincipalAndInTotalAndGivenBack) {
  PrincipalLimitOptions o;
  o.max_streams = 3;
  o.max_streams_per_principal = 2;
  PrincipalLimits limits(o);
  std::vector<PrincipalLimits::StreamSlot> open;
  for (int k = 0; k < 2; ++k) {
    auto s = limits.OpenStream("gateway-1");
    ASSERT_TRUE(s.ok());
    open.push_back(std::move(*s));
  }
  const auto third = limits.OpenStream("gateway-1");
  ASSERT_EQ(third.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(third.status().message().find("server.limits.max_streams_per_principal: principal \"gateway-1\""),
            std::string::npos)
      << third.status().message();
  auto other = limits.OpenStream("gateway-2");
  ASSERT_TRUE(other.ok()) << "another principal has its own budget";
  const auto full = limits.OpenStream("gateway-3");
  ASSERT_EQ(full.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(full.status().message().find("server.limits.max_streams:"), std::string::npos) << full.status().message();
  EXPECT_EQ(limits.open_streams(), 3);
  EXPECT_EQ(limits.refusals(), 2u);
  open.pop_back();  // a stream ends: its place is free again
  EXPECT_EQ(limits.open_streams(), 2);
  EXPECT_TRUE(limits.OpenStream("gateway-1").ok());
  EXPECT_EQ(limits.open_streams(), 2) << "the slot of the line above was given back at once";
}

TEST(PrincipalLimitsTest, AFloodingPrincipalIsCutAtItsRateAndTheOthersAreNot) {
  PrincipalLimitOptions o;
  o.max_messages_per_s_per_principal = 100.0;
  PrincipalLimits limits(o);
  const auto t0 = PrincipalLimits::Clock::now();
  // One second's worth in hand, then nothing until time passes.
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(limits.AdmitMessage("flood", t0).ok()) << k;
  const Status refused = limits.AdmitMessage("flood", t0);
  ASSERT_EQ(refused.code(), StatusCode::kResourceExhausted);
  EXPECT_NE(refused.message().find("server.limits.max_messages_per_s_per_principal: principal \"flood\" sends more "
                                   "than 100 messages/s"),
            std::string::npos)
      << refused.message();
  EXPECT_TRUE(limits.AdmitMessage("car-7", t0).ok()) << "the others keep their own budget";
  // 50 ms later 5 more are due, and no more.
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(limits.AdmitMessage("flood", t0 + 50ms).ok()) << k;
  EXPECT_FALSE(limits.AdmitMessage("flood", t0 + 50ms).ok());
  // A long pause refills to one second's worth, not more.
  int admitted = 0;
  while (limits.AdmitMessage("flood", t0 + 10s).ok()) ++admitted;
  EXPECT_EQ(admitted, 100);
}

TEST(PrincipalLimitsTest, NoRateLimitAtZeroAndOptionsAreChecked) {
  PrincipalLimitOptions o;
  o.max_messages_per_s_per_principal = 0.0;
  PrincipalLimits limits(o);
  const auto t0 = PrincipalLimits::Clock::now();
  for (int k = 0; k < 100000; ++k) ASSERT_TRUE(limits.AdmitMessage("replay", t0).ok());
  std::string error;
  o.max_streams = 10;
  o.max_streams_per_principal = 20;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "max_streams_per_principal: must be <= max_streams (10), got 20");
}

}  // namespace
}  // namespace fleetslam

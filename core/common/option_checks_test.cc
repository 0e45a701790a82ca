#include "core/common/option_checks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <string>

#include "core/common/testing/invalid_options.h"

namespace fleetslam {
namespace {

// The first failed check's message, or "" when all pass.
template <typename Checks>
std::string FirstError(Checks checks) {
  std::string error;
  OptionChecks c(&error);
  checks(c);
  EXPECT_EQ(c.ok(), error.empty());
  return error;
}

TEST(OptionChecksTest, MessagesNameTheOptionTheRangeAndTheValue) {
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.Positive("challenge_after_m", -1.0); }),
            "challenge_after_m: must be > 0, got -1");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.NonNegative("a_m", -0.5); }), "a_m: must be >= 0, got -0.5");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.Below("l", 0.0, 0.0); }), "l: must be < 0, got 0");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.AtMost("l", 2.0, 1.0); }), "l: must be <= 1, got 2");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.InClosed("p", 1.5, 0.0, 1.0); }), "p: must be in [0, 1], got 1.5");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.InOpen("p", 0.5, 0.5, 1.0); }), "p: must be in (0.5, 1), got 0.5");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.InLeftOpen("p", 0.0, 0.0, 1.0); }), "p: must be in (0, 1], got 0");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.Finite("x", INFINITY); }), "x: must be finite, got inf");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.Above("roi_outer_m", 0.5, "roi_inner_m", 1.8); }),
            "roi_outer_m: must be > roi_inner_m (1.8), got 0.5");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.AtLeast("b", 1.0, "a", 2.0); }), "b: must be >= a (2), got 1");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.AtMost("b", 3.0, "2 * a", 2.0); }), "b: must be <= 2 * a (2), got 3");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.Require(false, "k", "must be even"); }), "k: must be even");
  // A value just inside a bound does not print as the bound.
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.InOpen("p", 0.9999999, 0.0, 0.5); }), "p: must be in (0, 0.5), got 0.9999999");
}

TEST(OptionChecksTest, NotANumberIsOutsideEveryRange) {
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.NonNegative("x", std::nan("")); }), "x: must be >= 0, got nan");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.AtMost("x", std::nan(""), 1.0); }), "x: must be <= 1, got nan");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.Positive("x", INFINITY); }), "x: must be > 0, got inf");
}

TEST(OptionChecksTest, IntegersOfEitherSignedness) {
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.AtLeast("n", 0, 1); }), "n: must be >= 1, got 0");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.AtLeast("n", std::size_t{0}, 1); }), "n: must be >= 1, got 0");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.AtLeast("n", std::size_t{0}, -1); }), "");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.AtLeast("ms", -5, 0); }), "ms: must be >= 0, got -5");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.InClosed("cells", 5000, 1, 4096); }), "cells: must be in [1, 4096], got 5000");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.InClosed("cells", std::size_t{4096}, 1, 4096); }), "");
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.InClosed("u", 7u, 0, 7); }), "");
}

TEST(OptionChecksTest, TheFirstFailureWinsAndNullErrorIsAllowed) {
  EXPECT_EQ(FirstError([](OptionChecks& c) { c.Positive("a", 1.0).Positive("b", 0.0).Positive("c", -1.0); }),
            "b: must be > 0, got 0");
  EXPECT_FALSE(OptionChecks(nullptr).Positive("a", 0.0).ok());
  EXPECT_TRUE(OptionChecks(nullptr).Positive("a", 1.0).ok());
}

struct Inner {
  double size_m = 1.0;
  bool IsValid(std::string* error) const { return OptionChecks(error).Positive("size_m", size_m).ok(); }
};
struct Outer {
  int count = 1;
  Inner inner;
  bool IsValid(std::string* error) const {
    return OptionChecks(error).AtLeast("count", count, 1).Member("inner", inner).ok();
  }
};

TEST(OptionChecksTest, MembersArePrefixedWithTheirName) {
  testing::ExpectErrorsNameTheirKeys<Outer>({
      FLEETSLAM_SPOIL(count, 0),
      FLEETSLAM_SPOIL(inner.size_m, 0.0),
  });
  Outer o;
  o.inner.size_m = -2.0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "inner.size_m: must be > 0, got -2");
}

}  // namespace
}  // namespace fleetslam

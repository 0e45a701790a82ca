#include "core/common/identifier.h"

#include <gtest/gtest.h>

namespace fleetslam {
namespace {

TEST(IdentifierTest, AcceptsTheDocumentedCharacterSet) {
  EXPECT_TRUE(ValidateIdentifier("id", "truck-07_front.radar").ok());
  EXPECT_TRUE(ValidateIdentifier("id", std::string(64, 'a')).ok());
}

TEST(IdentifierTest, RejectsEmptyLongAndOddCharactersNamingTheField) {
  const Status empty = ValidateIdentifier("vehicle.vehicle_id", "");
  EXPECT_EQ(empty.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(empty.message().find("vehicle.vehicle_id"), std::string::npos);
  EXPECT_FALSE(ValidateIdentifier("id", std::string(65, 'a')).ok());
  EXPECT_FALSE(ValidateIdentifier("id", "a b").ok());
  EXPECT_FALSE(ValidateIdentifier("id", "../etc").ok());
}

}  // namespace
}  // namespace fleetslam

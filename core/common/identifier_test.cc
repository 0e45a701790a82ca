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

TEST(IdentifierTest, SanitizeReplacesOddCharactersAndCutsToTheMaximumLength) {
  EXPECT_EQ(SanitizeIdentifier("nuscenes-scene-0061"), "nuscenes-scene-0061");
  EXPECT_EQ(SanitizeIdentifier("carmen-intel lab/2003 ü"), "carmen-intel-lab-2003---");  // ü is two bytes
  EXPECT_EQ(SanitizeIdentifier(std::string(70, 'a')), std::string(64, 'a'));
  EXPECT_TRUE(ValidateIdentifier("id", SanitizeIdentifier("any name: \t\n?*")).ok());
  EXPECT_EQ(SanitizeIdentifier(""), "");
}

}  // namespace
}  // namespace fleetslam

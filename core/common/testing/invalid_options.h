// Test support (header-only, tests only): table-driven tests of an options struct's IsValid. Each case spoils
// one option of a valid struct; the error must then name that option first ("<key>: must be ...").
//
//   ExpectErrorsNameTheirKeys<FooOptions>({
//       FLEETSLAM_SPOIL(length_m, 0.0),                       // key "length_m"
//       {"inner.size", [](FooOptions* o) { o->inner.n = 0; }},  // key and spoiling given separately
//   });
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

namespace fleetslam {
namespace testing {

template <typename Options>
struct InvalidOption {
  std::string key;  // the option the error must name
  std::function<void(Options*)> spoil;
};

// A case whose key is the field's path in the struct.
#define FLEETSLAM_SPOIL(field, value) {#field, [](auto* o) { o->field = value; }}

template <typename Options>
void ExpectErrorsNameTheirKeys(const std::vector<InvalidOption<Options>>& cases, const Options& valid = Options{}) {
  std::string error;
  ASSERT_TRUE(valid.IsValid(&error)) << error;
  for (const InvalidOption<Options>& c : cases) {
    Options o = valid;
    c.spoil(&o);
    error.clear();
    EXPECT_FALSE(o.IsValid(&error)) << c.key << " spoiled, still valid";
    EXPECT_EQ(error.rfind(c.key + ": ", 0), 0u) << "spoiled " << c.key << ", error \"" << error << "\"";
  }
}

}  // namespace testing
}  // namespace fleetslam

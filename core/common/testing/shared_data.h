// Test support (header-only, tests only): where the real data sets of ../shared/data are, and what a test does
// when one is absent. CI always has them (it runs with CI=true), so there a missing path is a failure; elsewhere
// the test is skipped and says which path was missing.
//
//   TEST(X, Y) {
//     const std::string scene = testing::SharedDataPath("nuscenes-radar/scene-0523");
//     FLEETSLAM_REQUIRE_SHARED_DATA(scene);  // in the test body, SetUp() or another void function
//     ...
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace fleetslam {
namespace testing {

// `override_root` is $FLEETSLAM_SHARED_DATA: when set and not empty it is the data root, else ../shared/data
// (tests run from the repository root; see ../shared/data/MANIFEST.md).
inline std::string SharedDataRootFrom(const char* override_root) {
  return override_root != nullptr && *override_root != '\0' ? std::string(override_root) : "../shared/data";
}

inline std::string SharedDataRoot() { return SharedDataRootFrom(std::getenv("FLEETSLAM_SHARED_DATA")); }

// `relative` (e.g. "posegraphs/intel.g2o") under the data root.
inline std::string SharedDataPath(const std::string& relative) { return SharedDataRoot() + "/" + relative; }

enum class SharedDataDecision { kRun, kSkip, kFail };

// `ci` is $CI (nullptr when unset): "true" or "1" means a CI run, where the data must be there.
inline SharedDataDecision DecideSharedData(const char* ci, bool exists) {
  if (exists) return SharedDataDecision::kRun;
  const std::string value = ci != nullptr ? ci : "";
  return value == "true" || value == "1" ? SharedDataDecision::kFail : SharedDataDecision::kSkip;
}

// The message of a skip or a failure: the path as given and as resolved from the working directory.
inline std::string SharedDataMissingMessage(const std::string& path, SharedDataDecision decision) {
  std::error_code ignored;
  const std::string absolute = std::filesystem::absolute(path, ignored).lexically_normal().string();
  std::string message = path + " not found (" + absolute + "): ";
  if (decision == SharedDataDecision::kFail) {
    return message + "CI=true, where the shared data must be present";
  }
  return message + "skipped; run from the repository root with ../shared/data beside it, or set " +
         "FLEETSLAM_SHARED_DATA to the data root (see its MANIFEST.md)";
}

inline SharedDataDecision CheckSharedData(const std::string& path) {
  return DecideSharedData(std::getenv("CI"), std::filesystem::exists(path));
}

}  // namespace testing
}  // namespace fleetslam

// Skips the test (fails it under CI=true) when `path` does not exist. A macro because GTEST_SKIP() and FAIL()
// return from the function they are written in: use it in the test body, SetUp() or another void function.
#define FLEETSLAM_REQUIRE_SHARED_DATA(path)                                                    \
  do {                                                                                         \
    const std::string fleetslam_data_path = (path);                                            \
    const auto fleetslam_data = ::fleetslam::testing::CheckSharedData(fleetslam_data_path);    \
    if (fleetslam_data != ::fleetslam::testing::SharedDataDecision::kRun) {                    \
      const std::string fleetslam_data_why =                                                   \
          ::fleetslam::testing::SharedDataMissingMessage(fleetslam_data_path, fleetslam_data); \
      if (fleetslam_data == ::fleetslam::testing::SharedDataDecision::kFail) {                 \
        FAIL() << fleetslam_data_why;                                                          \
      }                                                                                        \
      GTEST_SKIP() << fleetslam_data_why;                                                      \
    }                                                                                          \
  } while (false)

// The CLI prints API messages with protobuf's JSON printer (docs/api.md, "JSON output"). Tests read such
// output back into the message, so every field has its type (64-bit integers are JSON strings) and a key the
// message does not have fails.
#pragma once

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <initializer_list>
#include <nlohmann/json.hpp>

namespace fleetslam::testing {

// `json` as `Message`, after removing `cli_keys` (what the CLI adds to the message, e.g. "vehicle_id",
// "wall_s"), which must be there. A parse error fails the test and answers an empty message.
template <typename Message>
Message ParseMessageJson(nlohmann::json json, std::initializer_list<const char*> cli_keys = {}) {
  for (const char* key : cli_keys) {
    EXPECT_TRUE(json.contains(key)) << key << " missing in " << json.dump();
    json.erase(key);
  }
  Message message;
  const auto parsed = google::protobuf::util::JsonStringToMessage(json.dump(), &message);
  EXPECT_TRUE(parsed.ok()) << parsed.ToString() << " in " << json.dump();
  return message;
}

}  // namespace fleetslam::testing

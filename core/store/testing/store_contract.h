// Test support (tests only): the contract every DurableStore backend keeps, as a value-parameterized GoogleTest
// suite. The tests are defined in store_contract.cc; a backend's test binary compiles that file and instantiates
// the suite once with a factory:
//
//   using testing::DurableStoreContractTest;  // the macro wants the suite's name unqualified
//   INSTANTIATE_TEST_SUITE_P(Sqlite, DurableStoreContractTest,
//                            ::testing::Values(testing::StoreBackend{"sqlite", [](const std::string& dir) {
//                              return OpenMyStoreIn(dir);
//                            }}),
//                            testing::StoreBackendName);
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/store/durable_store.h"

namespace fleetslam {
namespace testing {

struct StoreBackend {
  std::string name;  // the instantiation's name, e.g. "sqlite"
  // Opens the store kept in `dir`: a new, empty store for a new (empty) directory, and the same store again when
  // called again with the same `dir` after the previous instance was destroyed. A backend without files (a
  // database server) derives its database or schema name from `dir`. Returns null, after reporting the failure
  // with ADD_FAILURE, when it cannot open.
  std::function<std::unique_ptr<DurableStore>(const std::string& dir)> open;
};

std::string StoreBackendName(const ::testing::TestParamInfo<StoreBackend>& info);

// A directory for the running test alone, emptied first (and removed by the fixtures that use it).
std::string FreshTestDir();

// Every record ReadLog visits after `after_lsn`; records failing their check go to `corruption` (when given).
std::vector<LogRecord> ReadAll(const DurableStore& store, uint64_t after_lsn = 0,
                               std::vector<StoreCorruption>* corruption = nullptr);
LogRecord Record(LogRecordKind kind, std::string map_id, std::string vehicle_id, uint64_t seq, std::string payload);
LogRecord Message(std::string map_id, std::string vehicle_id, uint64_t seq, std::string payload);

class DurableStoreContractTest : public ::testing::TestWithParam<StoreBackend> {
 protected:
  void SetUp() override;
  void TearDown() override;
  // Destroys the store and opens it again from the same directory.
  void Reopen();
  // Appends the records and returns them with their lsn.
  std::vector<LogRecord> AppendOk(std::vector<LogRecord> records);

  std::string dir_;
  std::unique_ptr<DurableStore> store_;
};

}  // namespace testing
}  // namespace fleetslam

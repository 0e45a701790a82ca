// The durable store behind the server's acknowledgements (issue "durable ingest"): a write-ahead log of what
// the server accepted, and per-map checkpoints that let the log be truncated. It knows nothing of sensors or
// protobuf: payloads are opaque bytes (the API layer serializes them), so a second backend (PostgreSQL, for
// scale-out) is one more implementation of this interface, run through the same contract test suite
// (core/store/testing/store_contract.h).
//
// Promise: when Append returns OK, its records survive a crash of the process and of the machine, as far as
// the disk honours a flush (SQLite: WAL journal, synchronous=FULL). Every record carries a CRC-32 of its
// fields; a record whose CRC does not match is reported, never returned as data.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace fleetslam {

enum class LogRecordKind : uint8_t {
  kRegistration = 1,  // a vehicle registered (payload: its registration)
  kMessage = 2,       // one accepted sensor message (seq: the vehicle's sequence number)
  kFinish = 3,        // a vehicle's trajectory finished
  kMapEvent = 4,      // an operation on a whole map (e.g. a final optimisation); vehicle_id empty
};

struct LogRecord {
  uint64_t lsn = 0;  // log sequence number: assigned by Append, increasing over the whole store, never reused
  LogRecordKind kind = LogRecordKind::kMessage;
  std::string map_id;      // the map the record belongs to (checkpoints truncate by map)
  std::string vehicle_id;  // empty for kMapEvent
  uint64_t seq = 0;        // the vehicle's message seq for kMessage, else 0
  std::string payload;     // opaque
};

// A record that failed its integrity check, or a part of the file that could not be read.
struct StoreCorruption {
  uint64_t lsn = 0;        // 0 when the damage is not in one record (e.g. a damaged page)
  std::string vehicle_id;  // when known
  std::string reason;      // e.g. "CRC mismatch (stored 0x1234abcd, computed 0x...)"
};

// One map's settled state: the state of the map and its vehicles as of log position `lsn`.
struct StoreCheckpoint {
  std::string map_id;
  uint64_t lsn = 0;             // every record of the map with lsn <= this is reflected in the payload
  int64_t created_unix_ms = 0;
  std::string payload;          // opaque (a serialized saved state of the one map)
};

struct StoreStats {
  uint64_t log_records = 0;
  uint64_t log_bytes = 0;   // payload bytes of the log records
  uint64_t checkpoints = 0;
  uint64_t checkpoint_bytes = 0;
  uint64_t last_lsn = 0;    // the highest lsn ever assigned (0 for an empty store)
  uint64_t file_bytes = 0;  // the store's size on disk (database and its journal)
};

class DurableStore {
 public:
  virtual ~DurableStore() = default;

  // Appends `records` in one transaction and assigns their lsn (in order; written back into `records`).
  // Durable when OK returns; on failure none of them is stored. RESOURCE_EXHAUSTED when the store is full
  // (the disk, or the configured size limit), UNAVAILABLE for a read-only or unwritable store, each naming
  // the file and the reason.
  virtual Status Append(std::vector<LogRecord>* records) = 0;

  // Calls `visit` for every record with lsn > `after_lsn`, in lsn order, until `visit` answers non-OK (that
  // status is returned). Records that fail their integrity check are not visited: they are appended to
  // `corruption` (when given) and reading goes on with the next record.
  virtual Status ReadLog(uint64_t after_lsn, const std::function<Status(const LogRecord&)>& visit,
                         std::vector<StoreCorruption>* corruption = nullptr) const = 0;

  // Replaces `checkpoint.map_id`'s checkpoint and deletes that map's log records with lsn <= checkpoint.lsn.
  // Atomic as readers see it: once the new checkpoint is stored, ReadLog never visits the records it absorbed,
  // even if a crash interrupted their deletion (a backend may delete them in small steps, so that appends are
  // not held up); a crash before that leaves the old checkpoint and its log.
  virtual Status WriteCheckpoint(const StoreCheckpoint& checkpoint) = 0;
  // Every map's checkpoint, by map id. A checkpoint that fails its integrity check is reported in
  // `corruption` and not visited (its map's log records after the previous checkpoint are still there, but
  // the ones it truncated are not: the caller reports the map as damaged).
  virtual Status ReadCheckpoints(const std::function<Status(const StoreCheckpoint&)>& visit,
                                 std::vector<StoreCorruption>* corruption = nullptr) const = 0;

  virtual StatusOr<StoreStats> Stats() const = 0;
  // Where the store lives, for messages ("sqlite:/var/lib/fleetslam/fleetslam.db").
  virtual std::string Describe() const = 0;
};

}  // namespace fleetslam

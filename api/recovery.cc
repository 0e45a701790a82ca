#include "api/recovery.h"

#include <spdlog/spdlog.h>

#include <set>

#include "api/durable_ingest.h"
#include "api/state_file.h"
#include "api/translate.h"

namespace fleetslam {
namespace {

const char* KindName(LogRecordKind kind) {
  switch (kind) {
    case LogRecordKind::kRegistration: return "registration";
    case LogRecordKind::kMessage: return "message";
    case LogRecordKind::kFinish: return "finish";
    case LogRecordKind::kMapEvent: return "map event";
  }
  return "record";
}

std::string Describe(const StoreCorruption& c) {
  std::string s = c.lsn > 0 ? "log record " + std::to_string(c.lsn) : std::string("the store");
  if (!c.vehicle_id.empty()) s += " (vehicle \"" + c.vehicle_id + "\")";
  return s + ": " + c.reason;
}

class Replayer {
 public:
  Replayer(EngineInterface* engine, std::chrono::milliseconds timeout, RecoveryResult* result)
      : engine_(engine), timeout_(timeout), result_(result) {}

  void RestoreCheckpoint(const StoreCheckpoint& checkpoint) {
    v1::StateFile file;
    if (!file.ParseFromString(checkpoint.payload)) {
      Problem("checkpoint of map \"" + checkpoint.map_id + "\" is not a state file: skipped");
      return;
    }
    auto state = FromProto(file);
    Status restored = state.ok() ? Status::Ok() : state.status();
    std::vector<std::string> vehicles;
    if (state.ok()) {
      for (const SavedVehicle& v : state->vehicles) vehicles.push_back(v.vehicle.vehicle_id);
      restored = engine_->RestoreState(std::move(*state));
    }
    if (!restored.ok()) {
      Problem("checkpoint of map \"" + checkpoint.map_id + "\" not restored: " + restored.ToString());
      return;
    }
    for (const std::string& id : vehicles) {
      checkpointed_.insert(id);
      if (const auto c = engine_->GetCounters(id); c.ok()) result_->stored_seq[id] = c->last_accepted_seq;
    }
    result_->report.set_maps_restored(result_->report.maps_restored() + 1);
    result_->maps_checkpoint_current.insert(checkpoint.map_id);
  }

  Status Apply(const LogRecord& record) {
    result_->maps_checkpoint_current.erase(record.map_id);  // the next checkpoint absorbs this record
    // A checkpointed vehicle is finished and complete in its checkpoint: records after the checkpoint's
    // position (a finish logged while the capture ran) add nothing.
    if (checkpointed_.count(record.vehicle_id) > 0 || damaged_.count(record.vehicle_id) > 0) return Status::Ok();
    const Status applied = ApplyOne(record);
    if (!applied.ok()) {
      Problem("log record " + std::to_string(record.lsn) + " (" + KindName(record.kind) + ", vehicle \"" +
              record.vehicle_id + "\", map \"" + record.map_id + "\") not applied: " + applied.ToString() +
              (record.vehicle_id.empty() ? "" : "; the vehicle's later records are skipped"));
      if (!record.vehicle_id.empty()) damaged_.insert(record.vehicle_id);
    }
    result_->report.set_records_replayed(result_->report.records_replayed() + 1);
    return Status::Ok();
  }

  // A damaged record's vehicle takes no later record (its trajectory would have a hole).
  void MarkDamaged(const StoreCorruption& c) {
    Problem(Describe(c) + (c.vehicle_id.empty() ? "" : "; the vehicle's later records are skipped"));
    if (!c.vehicle_id.empty()) damaged_.insert(c.vehicle_id);
  }

  void Problem(const std::string& what) {
    spdlog::error("recovery: {}", what);
    result_->report.add_problems(what);
  }

 private:
  Status ApplyOne(const LogRecord& record) {
    switch (record.kind) {
      case LogRecordKind::kRegistration: {
        v1::RegisterVehicleRequest request;
        if (!request.ParseFromString(record.payload)) return DataLoss("the payload is not a RegisterVehicleRequest");
        FLEETSLAM_ASSIGN_OR_RETURN(VehicleRegistration registration, FromProto(request));
        return engine_->RegisterVehicle(registration.vehicle, registration.map_origin).status();
      }
      case LogRecordKind::kMessage: {
        v1::SensorMessage proto;
        if (!proto.ParseFromString(record.payload)) return DataLoss("the payload is not a SensorMessage");
        FLEETSLAM_ASSIGN_OR_RETURN(SensorMessage message, FromProto(proto));
        const AcceptOutcome outcome = engine_->Accept(record.vehicle_id, std::move(message), Backpressure::kWait);
        if (outcome.kind != AcceptOutcome::Kind::kAccepted) {
          return outcome.status.ok() ? FailedPrecondition("seq " + std::to_string(record.seq) + " is a duplicate")
                                     : outcome.status;
        }
        result_->stored_seq[record.vehicle_id] = record.seq;
        result_->report.set_messages_replayed(result_->report.messages_replayed() + 1);
        return Status::Ok();
      }
      case LogRecordKind::kFinish:
        return engine_->FinishTrajectory(record.vehicle_id, timeout_).status();
      case LogRecordKind::kMapEvent:
        if (record.payload == kFinalOptimizationEvent) return engine_->RunFinalOptimization(record.map_id, timeout_);
        return DataLoss("unknown map event \"" + record.payload + "\"");
    }
    return DataLoss("unknown record kind " + std::to_string(static_cast<int>(record.kind)));
  }

  EngineInterface* const engine_;
  const std::chrono::milliseconds timeout_;
  RecoveryResult* const result_;
  std::set<std::string> checkpointed_;
  std::set<std::string> damaged_;
};

}  // namespace

RecoveryResult Recover(const DurableStore& store, EngineInterface* engine, std::chrono::milliseconds timeout,
                       const std::vector<StoreCorruption>& damage_at_open) {
  const auto start = std::chrono::steady_clock::now();
  RecoveryResult result;
  Replayer replayer(engine, timeout, &result);
  for (const StoreCorruption& c : damage_at_open) replayer.Problem("opening the store: " + Describe(c));

  std::vector<StoreCorruption> damage;
  Status read = store.ReadCheckpoints(
      [&](const StoreCheckpoint& c) {
        replayer.RestoreCheckpoint(c);
        return Status::Ok();
      },
      &damage);
  for (const StoreCorruption& c : damage) replayer.Problem("checkpoint: " + Describe(c));
  if (!read.ok()) replayer.Problem("reading the checkpoints: " + read.ToString());

  damage.clear();
  std::size_t reported = 0;
  read = store.ReadLog(
      0,
      [&](const LogRecord& record) {
        // The store reports a damaged record before it visits the next one: mark its vehicle first.
        for (; reported < damage.size(); ++reported) replayer.MarkDamaged(damage[reported]);
        return replayer.Apply(record);
      },
      &damage);
  for (; reported < damage.size(); ++reported) replayer.MarkDamaged(damage[reported]);
  if (!read.ok()) replayer.Problem("reading the log: " + read.ToString());

  // Recovery is done when what was replayed is processed (queries then answer as before the crash).
  for (const VehicleDescription& v : engine->ListVehicles("")) {
    const auto processed = engine->WaitProcessed(v.vehicle_id, timeout);
    if (!processed.ok() && processed.status().code() != StatusCode::kFailedPrecondition) {
      replayer.Problem("vehicle \"" + v.vehicle_id + "\": " + processed.status().ToString());
    }
  }
  result.report.set_vehicles_recovered(engine->ListVehicles("").size());
  result.report.set_duration_s(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return result;
}

}  // namespace fleetslam

#include "api/durable_ingest.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "api/recovery.h"
#include "api/translate.h"
#include "core/common/time.h"
#include "core/engine/fleet_engine.h"
#include "core/sensor/test_rigs.h"
#include "core/store/sqlite_store.h"

namespace fleetslam {
namespace {

using std::chrono::seconds;

EngineOptions Options() {
  EngineOptions o;
  o.worker_threads = 2;
  return o;
}

std::string TempStorePath() {
  char tmpl[] = "/tmp/fleetslam_durable_XXXXXX";
  const char* dir = mkdtemp(tmpl);
  return std::string(dir ? dir : "/tmp") + "/store.db";
}

std::unique_ptr<SqliteStore> OpenStore(const std::string& path) {
  std::vector<StoreCorruption> damage;
  auto store = SqliteStore::Open({path, 0}, &damage);
  EXPECT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_TRUE(damage.empty());
  return store.ok() ? std::move(*store) : nullptr;
}

// What the service does for a registration and for each message: the engine first, then the log.
void Register(FleetEngine* engine, DurableIngest* log, const VehicleDescription& vehicle) {
  ASSERT_TRUE(engine->RegisterVehicle(vehicle, std::nullopt).ok());
  v1::RegisterVehicleRequest request;
  *request.mutable_vehicle() = ToProto(vehicle);
  log->LogRegistration(request, vehicle.map_id);
}

// `seconds_driven` of a car at 5 m/s from `start_s` on, a wheel speed and a one-detection radar scan per 0.1 s
// (seqs continue from 20 per second already driven).
void Drive(FleetEngine* engine, DurableIngest* log, const VehicleDescription& vehicle, double start_s,
           double seconds_driven) {
  uint64_t seq = 2 * static_cast<uint64_t>(std::lround(start_s * 10.0));
  for (int k = 0; k < static_cast<int>(std::lround(seconds_driven * 10.0)); ++k) {
    const double t = 1.0 + start_s + 0.1 * k;
    RadarDetection d;
    d.range_m = 10.0 + 0.1 * (k % 7);
    d.azimuth_rad = 0.05 * (k % 5);
    const SensorMessage wheel{++seq, SecondsToNanos(t), WheelSpeed{5.0}};
    const SensorMessage scan{++seq, SecondsToNanos(t), RadarScan{"front", {d}}};
    for (const SensorMessage* m : {&wheel, &scan}) {
      ASSERT_EQ(engine->Accept(vehicle.vehicle_id, *m, Backpressure::kWait).kind, AcceptOutcome::Kind::kAccepted);
      log->LogMessage(vehicle.vehicle_id, vehicle.map_id, ToProto(*m));
    }
  }
}

void ExpectSameTrajectory(const EngineInterface& a, const EngineInterface& b, const std::string& vehicle_id) {
  const auto ta = a.GetTrajectory(vehicle_id);
  const auto tb = b.GetTrajectory(vehicle_id);
  ASSERT_TRUE(ta.ok() && tb.ok()) << vehicle_id << ": " << tb.status().ToString();
  ASSERT_EQ(ta->size(), tb->size()) << vehicle_id;
  ASSERT_FALSE(ta->empty());
  for (std::size_t k = 0; k < ta->size(); ++k) {
    EXPECT_EQ((*ta)[k].stamp_ns, (*tb)[k].stamp_ns);
    EXPECT_LT(((*ta)[k].T_world_vehicle.translation() - (*tb)[k].T_world_vehicle.translation()).norm(), 1e-9)
        << vehicle_id << " node " << k;
  }
}

TEST(DurableIngestTest, ALiveTrajectoryIsReplayedFromTheLogAndContinuesWhereItStopped) {
  const std::string path = TempStorePath();
  FleetEngine original(Options());
  {
    auto store = OpenStore(path);
    DurableIngest log(store.get(), Status::Ok(), {});
    Register(&original, &log, testing::TestVehicle("car-1"));
    Drive(&original, &log, testing::TestVehicle("car-1"), 0.0, 3.0);
    ASSERT_TRUE(log.Flush(seconds(10)).ok());
    EXPECT_EQ(log.stored_seq("car-1"), 60u);
    ASSERT_TRUE(original.WaitProcessed("car-1", seconds(10)).ok());
  }  // the "crash": nothing but the store is left

  auto store = OpenStore(path);
  FleetEngine recovered(Options());
  const RecoveryResult result = Recover(*store, &recovered, std::chrono::milliseconds(10000));
  EXPECT_EQ(result.report.problems_size(), 0) << result.report.problems(0);
  EXPECT_EQ(result.report.messages_replayed(), 60u);
  EXPECT_EQ(result.report.records_replayed(), 61u);  // and the registration
  EXPECT_EQ(result.report.vehicles_recovered(), 1u);
  EXPECT_EQ(result.stored_seq.at("car-1"), 60u);
  ExpectSameTrajectory(original, recovered, "car-1");
  const auto counters = recovered.GetCounters("car-1");
  ASSERT_TRUE(counters.ok());
  EXPECT_EQ(counters->last_accepted_seq, 60u);
  EXPECT_EQ(counters->messages_accepted, 60u);

  // The vehicle is live: it resumes after seq 60, and both engines end in the same place.
  DurableIngest log(store.get(), Status::Ok(), {});
  DurableIngest original_log(nullptr, Unavailable("not logged"), {});
  Drive(&recovered, &log, testing::TestVehicle("car-1"), 3.0, 1.0);
  Drive(&original, &original_log, testing::TestVehicle("car-1"), 3.0, 1.0);
  ASSERT_TRUE(recovered.FinishTrajectory("car-1", seconds(10)).ok());
  ASSERT_TRUE(original.FinishTrajectory("car-1", seconds(10)).ok());
  ExpectSameTrajectory(original, recovered, "car-1");
}

TEST(DurableIngestTest, ASettledMapIsCheckpointedItsLogCutAndRestoredBesideALiveOne) {
  const std::string path = TempStorePath();
  auto depot_car = testing::TestVehicle("car-2");
  depot_car.map_id = "depot";
  FleetEngine original(Options());
  {
    auto store = OpenStore(path);
    DurableIngest log(store.get(), Status::Ok(), {});
    Register(&original, &log, testing::TestVehicle("car-1"));
    Register(&original, &log, depot_car);
    Drive(&original, &log, testing::TestVehicle("car-1"), 0.0, 2.0);
    Drive(&original, &log, depot_car, 0.0, 2.0);
    ASSERT_TRUE(original.FinishTrajectory("car-2", seconds(10)).ok());
    log.LogFinish("car-2", "depot");
    ASSERT_TRUE(log.Flush(seconds(10)).ok());
    const uint64_t before = store->Stats()->log_records;
    EXPECT_EQ(before, 2u + 80u + 1u);

    const auto round = log.CheckpointSettledMaps(original);
    ASSERT_TRUE(round.ok()) << round.status().ToString();
    EXPECT_EQ(round->maps_written, 1);       // the depot: its only vehicle finished
    EXPECT_EQ(round->maps_skipped_live, 1);  // the default map: car-1 still drives
    const StoreStats after = *store->Stats();
    EXPECT_EQ(after.checkpoints, 1u);
    EXPECT_EQ(after.log_records, 1u + 40u);  // car-1's registration and messages stay
    // Nothing new in the depot: the next round writes nothing.
    EXPECT_EQ(log.CheckpointSettledMaps(original)->maps_written, 0);
  }

  auto store = OpenStore(path);
  FleetEngine recovered(Options());
  const RecoveryResult result = Recover(*store, &recovered, std::chrono::milliseconds(10000));
  EXPECT_EQ(result.report.problems_size(), 0) << result.report.problems(0);
  EXPECT_EQ(result.report.maps_restored(), 1u);
  EXPECT_EQ(result.report.messages_replayed(), 40u);
  EXPECT_EQ(result.report.vehicles_recovered(), 2u);
  EXPECT_EQ(result.stored_seq.at("car-2"), 40u);
  EXPECT_EQ(result.maps_checkpoint_current, (std::set<std::string>{"depot"}));  // car-1's records touch default
  ExpectSameTrajectory(original, recovered, "car-1");
  ExpectSameTrajectory(original, recovered, "car-2");
  const auto status = recovered.GetVehicleStatus();
  ASSERT_EQ(status.size(), 2u);
  EXPECT_FALSE(status[0].finished);  // car-1 continues
  EXPECT_TRUE(status[1].finished && status[1].restored);
}

TEST(DurableIngestTest, WithoutAStoreEveryWriteAnswersWhy) {
  DurableIngest log(nullptr, Unavailable("store sqlite:/nowhere/x.db: cannot open"), {});
  EXPECT_EQ(log.health().code(), StatusCode::kUnavailable);
  EXPECT_EQ(log.LogFinish("car-1", "default"), 0u);
  EXPECT_EQ(log.WaitDurable(0, seconds(1)).code(), StatusCode::kUnavailable);
  const v1::DurabilityStatus status = log.ToStatusProto();
  EXPECT_FALSE(status.healthy());
  EXPECT_NE(status.error().find("cannot open"), std::string::npos);
}

TEST(DurableIngestTest, ARecordThatFailsToApplyStopsOnlyItsVehicle) {
  const std::string path = TempStorePath();
  FleetEngine original(Options());
  {
    auto store = OpenStore(path);
    DurableIngest log(store.get(), Status::Ok(), {});
    Register(&original, &log, testing::TestVehicle("car-1"));
    Register(&original, &log, testing::TestVehicle("car-3"));
    Drive(&original, &log, testing::TestVehicle("car-3"), 0.0, 1.0);
    // A record no engine can apply (as if written by a damaged disk that kept its checksum right).
    LogRecord bad;
    bad.kind = LogRecordKind::kMessage;
    bad.map_id = "default";
    bad.vehicle_id = "car-1";
    bad.seq = 1;
    bad.payload = "not a sensor message";
    std::vector<LogRecord> records{bad};
    ASSERT_TRUE(store->Append(&records).ok());
    Drive(&original, &log, testing::TestVehicle("car-1"), 0.0, 1.0);
    ASSERT_TRUE(log.Flush(seconds(10)).ok());
  }
  auto store = OpenStore(path);
  FleetEngine recovered(Options());
  const RecoveryResult result = Recover(*store, &recovered, std::chrono::milliseconds(10000));
  ASSERT_EQ(result.report.problems_size(), 1);
  EXPECT_NE(result.report.problems(0).find("vehicle \"car-1\""), std::string::npos) << result.report.problems(0);
  EXPECT_NE(result.report.problems(0).find("later records are skipped"), std::string::npos);
  ExpectSameTrajectory(original, recovered, "car-3");  // the other vehicle recovers fully
  EXPECT_EQ(recovered.GetCounters("car-1")->messages_accepted, 0u);
}

}  // namespace
}  // namespace fleetslam

// A gmock EngineInterface: service tests set the engine's answers and check what the service asks it for,
// without a pipeline behind it.
#pragma once

#include <gmock/gmock.h>

#include "core/engine/engine_interface.h"

namespace fleetslam::testing {

class MockEngine : public EngineInterface {
 public:
  MOCK_METHOD(StatusOr<RegisterOutcome>, RegisterVehicle,
              (const VehicleDescription&, const std::optional<GeodeticOrigin>&), (override));
  MOCK_METHOD(std::vector<VehicleDescription>, ListVehicles, (const std::string&), (const, override));
  MOCK_METHOD(StatusOr<uint64_t>, OpenStream, (const std::string&), (override));
  MOCK_METHOD(void, CloseStream, (const std::string&), (override));
  MOCK_METHOD(AcceptOutcome, Accept, (const std::string&, SensorMessage, Backpressure), (override));
  MOCK_METHOD(void, CountRejected, (const std::string&), (override));
  MOCK_METHOD(StatusOr<SessionCounters>, GetCounters, (const std::string&), (const, override));
  MOCK_METHOD(StatusOr<SessionCounters>, WaitProcessed, (const std::string&, std::chrono::milliseconds), (override));
  MOCK_METHOD(StatusOr<StampedPose2d>, GetPose, (const std::string&, uint64_t*, bool*), (const, override));
  MOCK_METHOD(StatusOr<std::vector<StampedPose2d>>, GetTrajectory, (const std::string&, bool*), (const, override));
  MOCK_METHOD(StatusOr<std::vector<WorldObject>>, GetDynamicObjects, (const std::string&), (const, override));
  MOCK_METHOD(StatusOr<GridRaster>, GetMap, (const std::string&, const std::optional<WorldRegion>&, double),
              (const, override));
  MOCK_METHOD(StatusOr<GridRaster>, GetLiveMap, (const std::string&), (const, override));
  MOCK_METHOD(StatusOr<MergedView>, GetMergedView, (const std::string&, double), (const, override));
  MOCK_METHOD(StatusOr<BoundaryFrameResult>, GetRoadBoundaries, (const std::string&), (const, override));
  MOCK_METHOD(StatusOr<std::vector<FusedBoundary>>, GetMapBoundaries,
              (const std::string&, const std::optional<WorldRegion>&), (const, override));
  MOCK_METHOD(StatusOr<std::string>, ExportOctoMap, (const std::string&), (const, override));
  MOCK_METHOD(std::vector<VehicleStatusInfo>, GetVehicleStatus, (), (const, override));
  MOCK_METHOD(std::vector<MapStatusInfo>, GetMapStatus, (), (const, override));
  MOCK_METHOD(StatusOr<SessionCounters>, FinishTrajectory, (const std::string&, std::chrono::milliseconds), (override));
  MOCK_METHOD(Status, RunFinalOptimization, (const std::string&, std::chrono::milliseconds), (override));
  MOCK_METHOD(StatusOr<std::string>, ExportPoseGraph, (const std::string&), (const, override));
  MOCK_METHOD(EngineState, CaptureState, (), (const, override));
  MOCK_METHOD(StatusOr<EngineState>, CaptureMapState, (const std::string&), (const, override));
  MOCK_METHOD(Status, RestoreState, (EngineState), (override));
  MOCK_METHOD(void, BeginShutdown, (), (override));
  MOCK_METHOD(void, AddListener, (EngineListener*), (override));
  MOCK_METHOD(void, RemoveListener, (EngineListener*), (override));
  MOCK_METHOD(int, worker_threads, (), (const, override));
  MOCK_METHOD(const EngineOptions&, options, (), (const, override));
};

}  // namespace fleetslam::testing

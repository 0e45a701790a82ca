#include "core/engine/vehicle_registry.h"

#include <gtest/gtest.h>

#include "core/sensor/test_rigs.h"

namespace fleetslam {
namespace {

class VehicleRegistryTest : public ::testing::Test {
 protected:
  VehicleRegistry::SessionFactory Factory() {
    return [this](std::shared_ptr<FleetMap> map) -> StatusOr<std::shared_ptr<VehicleSession>> {
      ++made_;
      auto builder = TrajectoryBuilder::Create(vehicle_, options_.trajectory, map->origin(), options_.insertion);
      if (!builder.ok()) return builder.status();
      return std::make_shared<VehicleSession>(vehicle_, std::move(map), std::move(*builder), nullptr, options_);
    };
  }
  EngineOptions options_;
  VehicleRegistry registry_{options_};
  VehicleDescription vehicle_ = testing::TestVehicle();
  int made_ = 0;
};

TEST_F(VehicleRegistryTest, RegistrationIsIdempotentAndCreatesTheMapOnce) {
  GeodeticOrigin origin;
  origin.latitude_deg = 48.0;
  const auto first = registry_.Register(vehicle_, origin, Factory());
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  EXPECT_TRUE(first->created);
  const auto again = registry_.Register(vehicle_, GeodeticOrigin{}, Factory());
  ASSERT_TRUE(again.ok());
  EXPECT_FALSE(again->created);
  EXPECT_EQ(made_, 1) << "the factory is not called for a registered vehicle";
  ASSERT_NE(registry_.FindMap("default"), nullptr);
  EXPECT_EQ(registry_.FindMap("default")->origin().latitude_deg, 48.0);
  EXPECT_EQ(registry_.Sessions().size(), 1u);
  EXPECT_EQ(registry_.Sessions("elsewhere").size(), 0u);
}

TEST_F(VehicleRegistryTest, RegistrationsBeyondTheLimitsAreResourceExhaustedNamingThem) {
  EngineOptions options;
  options.max_vehicles = 3;
  options.max_maps = 2;
  VehicleRegistry registry(options);
  const auto reg = [&](const std::string& id, const std::string& map_id) {
    VehicleDescription v = testing::TestVehicle();
    v.vehicle_id = id;
    v.map_id = map_id;
    return registry.Register(v, GeodeticOrigin{}, [&](std::shared_ptr<FleetMap> map) -> StatusOr<std::shared_ptr<VehicleSession>> {
      auto builder = TrajectoryBuilder::Create(v, options.trajectory, map->origin(), options.insertion);
      if (!builder.ok()) return builder.status();
      return std::make_shared<VehicleSession>(v, std::move(map), std::move(*builder), nullptr, options);
    });
  };
  ASSERT_TRUE(reg("a", "city").ok());
  ASSERT_TRUE(reg("b", "port").ok());
  const auto third_map = reg("c", "airport");
  ASSERT_EQ(third_map.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(third_map.status().message().find("engine.limits.max_maps: this server already holds 2 maps; map "
                                              "\"airport\" is not created"),
            std::string::npos)
      << third_map.status().message();
  ASSERT_TRUE(reg("c", "city").ok()) << "an existing map takes more vehicles";
  const auto fourth = reg("d", "city");
  ASSERT_EQ(fourth.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(fourth.status().message().find("engine.limits.max_vehicles: this server already holds 3 vehicles"),
            std::string::npos)
      << fourth.status().message();
  EXPECT_TRUE(reg("a", "city").ok()) << "registering a registered vehicle again is no new vehicle";
  EXPECT_EQ(registry.Sessions().size(), 3u);
}

TEST_F(VehicleRegistryTest, ADifferentDescriptionUnderATakenIdIsAlreadyExists) {
  ASSERT_TRUE(registry_.Register(vehicle_, GeodeticOrigin{}, Factory()).ok());
  VehicleDescription changed = vehicle_;
  changed.rig.radars[0].max_range_m += 1.0;
  EXPECT_FALSE(SameDescription(vehicle_, changed));
  EXPECT_EQ(registry_.Register(changed, GeodeticOrigin{}, Factory()).status().code(), StatusCode::kAlreadyExists);
}

TEST_F(VehicleRegistryTest, AFailedFactoryLeavesNeitherVehicleNorMapAndShutdownRefuses) {
  const auto failing = [](std::shared_ptr<FleetMap>) -> StatusOr<std::shared_ptr<VehicleSession>> {
    return InvalidArgument("rig: unusable");
  };
  EXPECT_EQ(registry_.Register(vehicle_, GeodeticOrigin{}, failing).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(registry_.Find(vehicle_.vehicle_id), nullptr);
  EXPECT_EQ(registry_.FindMap("default"), nullptr);
  registry_.BeginShutdown();
  EXPECT_TRUE(registry_.shutting_down());
  EXPECT_EQ(registry_.Register(vehicle_, GeodeticOrigin{}, Factory()).status().code(), StatusCode::kUnavailable);
}

TEST_F(VehicleRegistryTest, RestoredItemsAreAddedAllOrNone) {
  ASSERT_TRUE(registry_.Register(vehicle_, GeodeticOrigin{}, Factory()).ok());
  std::map<std::string, std::shared_ptr<FleetMap>> maps{
      {"other", std::make_shared<FleetMap>("other", GeodeticOrigin{}, options_)}};
  std::map<std::string, std::shared_ptr<VehicleSession>> sessions{{vehicle_.vehicle_id, registry_.Find(vehicle_.vehicle_id)}};
  EXPECT_EQ(registry_.AddRestored(maps, sessions).code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(registry_.FindMap("other"), nullptr) << "nothing is added when one id is taken";
  EXPECT_TRUE(registry_.AddRestored(maps, {}).ok());
  EXPECT_NE(registry_.FindMap("other"), nullptr);
  EXPECT_EQ(registry_.AddRestored(maps, {}).code(), StatusCode::kAlreadyExists);
}

}  // namespace
}  // namespace fleetslam

#include "core/security/authorization.h"

#include <gtest/gtest.h>

#include <map>

namespace fleetslam {
namespace {

Principal Make(Role role, std::vector<std::string> scope) { return Principal{"p", role, std::move(scope), "token"}; }

const std::vector<Action> kAll = {Action::kRegisterVehicle,
                                  Action::kIngest,
                                  Action::kListVehicles,
                                  Action::kGetStatus,
                                  Action::kSubscribe,
                                  Action::kGetPose,
                                  Action::kGetTrajectory,
                                  Action::kGetDynamicObjects,
                                  Action::kGetMergedView,
                                  Action::kGetVehicleBoundaries,
                                  Action::kGetMap,
                                  Action::kGetLiveMap,
                                  Action::kGetMapBoundaries,
                                  Action::kExportOctoMap,
                                  Action::kExportPoseGraph,
                                  Action::kFinishTrajectory,
                                  Action::kRunFinalOptimization,
                                  Action::kSaveState,
                                  Action::kLoadState};

AccessTarget On(const std::string& vehicle, const std::string& map) {
  static const std::map<std::string, std::string> kMaps = {{"car-a-1", "city"}, {"car-b-1", "port"}};
  return AccessTarget{vehicle, map, [](const std::string& v) {
                        const auto it = kMaps.find(v);
                        return it == kMaps.end() ? std::string() : it->second;
                      }};
}

TEST(AuthorizationTest, AnOperatorMayDoEverything) {
  for (Action a : kAll) EXPECT_TRUE(Authorize(Make(Role::kOperator, {}), a, On("x", "y")).ok()) << ActionName(a);
}

TEST(AuthorizationTest, AVehicleStreamsAndReadsOnlyItsOwnIds) {
  const Principal car = Make(Role::kVehicle, {"car-a-"});
  for (Action a :
       {Action::kRegisterVehicle, Action::kIngest, Action::kGetPose, Action::kGetTrajectory, Action::kGetDynamicObjects,
        Action::kGetMergedView, Action::kGetVehicleBoundaries, Action::kGetLiveMap}) {
    EXPECT_TRUE(Authorize(car, a, On("car-a-1", "")).ok()) << ActionName(a);
    const Status other = Authorize(car, a, On("car-b-1", ""));
    EXPECT_EQ(other.code(), StatusCode::kPermissionDenied) << ActionName(a);
    EXPECT_NE(other.message().find("vehicle \"car-b-1\" is outside its scope"), std::string::npos) << other.message();
    EXPECT_EQ(Authorize(car, a, On("", "")).code(), StatusCode::kPermissionDenied) << ActionName(a);
  }
  for (Action a : {Action::kListVehicles, Action::kGetStatus, Action::kSubscribe, Action::kGetMap,
                   Action::kGetMapBoundaries, Action::kExportOctoMap, Action::kExportPoseGraph,
                   Action::kFinishTrajectory, Action::kRunFinalOptimization, Action::kSaveState, Action::kLoadState}) {
    const Status s = Authorize(car, a, On("car-a-1", "city"));
    EXPECT_EQ(s.code(), StatusCode::kPermissionDenied) << ActionName(a);
    EXPECT_NE(s.message().find(std::string("vehicle \"p\" (role vehicle, scope car-a-) may not call ") + ActionName(a)),
              std::string::npos)
        << s.message();
  }
}

TEST(AuthorizationTest, AViewerQueriesOnlyTheMapsOfItsScope) {
  const Principal city = Make(Role::kViewer, {"city"});
  EXPECT_TRUE(Authorize(city, Action::kGetMap, On("", "city")).ok());
  EXPECT_TRUE(Authorize(city, Action::kListVehicles, On("", "city")).ok());
  EXPECT_TRUE(Authorize(city, Action::kExportPoseGraph, On("", "city")).ok());
  EXPECT_NE(Authorize(city, Action::kGetMap, On("", "port")).message().find("map \"port\" is outside its scope"),
            std::string::npos);
  EXPECT_NE(Authorize(city, Action::kListVehicles, On("", "")).message().find("name a map of its scope"),
            std::string::npos);
  EXPECT_TRUE(Authorize(city, Action::kGetPose, On("car-a-1", "")).ok());  // car-a-1 drives in city
  EXPECT_EQ(Authorize(city, Action::kGetPose, On("car-b-1", "")).code(), StatusCode::kPermissionDenied);  // port
  EXPECT_EQ(Authorize(city, Action::kGetTrajectory, On("ghost", "")).code(), StatusCode::kPermissionDenied);
  EXPECT_EQ(Authorize(city, Action::kGetStatus, On("", "")).code(), StatusCode::kPermissionDenied);
  EXPECT_EQ(Authorize(city, Action::kSubscribe, On("", "")).code(), StatusCode::kPermissionDenied);

  const Principal all = Make(Role::kViewer, {"*"});
  for (Action a :
       {Action::kListVehicles, Action::kGetStatus, Action::kSubscribe, Action::kGetPose, Action::kGetTrajectory,
        Action::kGetDynamicObjects, Action::kGetMergedView, Action::kGetVehicleBoundaries, Action::kGetMap,
        Action::kGetLiveMap, Action::kGetMapBoundaries, Action::kExportOctoMap, Action::kExportPoseGraph}) {
    EXPECT_TRUE(Authorize(all, a, On("car-b-1", "port")).ok()) << ActionName(a);
  }
  for (Action a : {Action::kRegisterVehicle, Action::kIngest, Action::kFinishTrajectory, Action::kRunFinalOptimization,
                   Action::kSaveState, Action::kLoadState}) {
    const Status s = Authorize(all, a, On("car-b-1", "port"));
    EXPECT_EQ(s.code(), StatusCode::kPermissionDenied) << ActionName(a);
    EXPECT_NE(s.message().find(std::string("viewer \"p\" (role viewer, scope *) may not call ") + ActionName(a) +
                               ": a viewer only queries"),
              std::string::npos)
        << s.message();
  }
}

TEST(AuthorizationTest, AMapScopedViewerLooksUpTheVehiclesMapOnlyWhenItMust) {
  int lookups = 0;
  AccessTarget t{"car-a-1", "", [&](const std::string&) {
                   ++lookups;
                   return std::string("city");
                 }};
  EXPECT_TRUE(Authorize(Make(Role::kViewer, {"*"}), Action::kGetPose, t).ok());
  EXPECT_TRUE(Authorize(Make(Role::kOperator, {}), Action::kGetPose, t).ok());
  EXPECT_TRUE(Authorize(Make(Role::kVehicle, {"car-a"}), Action::kGetPose, t).ok());
  EXPECT_EQ(lookups, 0);
  EXPECT_TRUE(Authorize(Make(Role::kViewer, {"city"}), Action::kGetPose, t).ok());
  EXPECT_EQ(lookups, 1);
}

TEST(AuthorizationTest, ScopesArePrefixesForVehiclesAndExactForMaps) {
  const Principal car = Make(Role::kVehicle, {"truck-7"});
  EXPECT_TRUE(VehicleInScope(car, "truck-7"));
  EXPECT_TRUE(VehicleInScope(car, "truck-7b"));
  EXPECT_FALSE(VehicleInScope(car, "truck-"));
  EXPECT_FALSE(VehicleInScope(car, "TRUCK-7"));
  const Principal viewer = Make(Role::kViewer, {"city"});
  EXPECT_TRUE(MapInScope(viewer, "city"));
  EXPECT_FALSE(MapInScope(viewer, "city2"));
  EXPECT_FALSE(MapInScope(viewer, ""));
}

}  // namespace
}  // namespace fleetslam

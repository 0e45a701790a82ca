// The scenario factories (one file each) and the registry that names them (registry.cc).
#pragma once

#include "core/common/status.h"
#include "tools/sim/scenarios/scenario_params.h"
#include "tools/sim/simulator.h"

namespace fleetslam::sim::scenarios {

StatusOr<Scenario> DemoLoop(ScenarioParams* params);
StatusOr<Scenario> ParkingLot(ScenarioParams* params);
StatusOr<Scenario> UrbanLoop(ScenarioParams* params);
StatusOr<Scenario> Highway(ScenarioParams* params);
StatusOr<Scenario> RuralBends(ScenarioParams* params);
StatusOr<Scenario> Convoy(ScenarioParams* params);
StatusOr<Scenario> Crossing(ScenarioParams* params);
StatusOr<Scenario> Ccrb(ScenarioParams* params);

}  // namespace fleetslam::sim::scenarios

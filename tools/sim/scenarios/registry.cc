// The scenario registry: names, descriptions and parameters (`fleetslam sim --list`), and the common
// only=VEHICLE and lidar=1 parameters.
#include <functional>

#include "tools/sim/default_rig.h"
#include "tools/sim/scenarios/catalog.h"
#include "tools/sim/simulator.h"

namespace fleetslam::sim {
namespace {

struct Entry {
  ScenarioInfo info;
  std::function<StatusOr<Scenario>(ScenarioParams*)> make;
};

const std::vector<Entry>& Registry() {
  static const std::vector<Entry> entries = {
      {{"demo-loop", "a town block (buildings, light poles, parked cars) driven round by two cars for 50 s", ""},
       scenarios::DemoLoop},
      {{"parking-lot",
        "seed 003's test track: a truck with four side/rear SRRs laps rows of parked trucks, buses and trailers "
        "(area 1, revisited), explores a sparse service road (area 2) and returns; 320 s",
        ""},
       scenarios::ParkingLot},
      {{"urban-loop",
        "a town grid (blocks, a park, a roundabout, curbs, parked cars, poles, trees, traffic, pedestrians): "
        "a 2.1 km route lapped twice with loop closures; 480 s",
        "vehicles=N (1-64, default 2): cars spread evenly along the route"},
       scenarios::UrbanLoop},
      {{"highway",
        "a dual carriageway, 3 x 3.75 m lanes, guardrails on both sides and in the median, an overpass, traffic "
        "at 25-33 m/s both ways; two cars; 150 s",
        ""},
       scenarios::Highway},
      {{"rural-bends",
        "seed 000's failure case: a 6 m rural road without lane markings or curbs, bends of 50-300 m radius, "
        "sparse delineators, trees and bushes; 140 s",
        ""},
       scenarios::RuralBends},
      {{"convoy",
        "seed 001 section 5.5.1: three cars 15-30 m apart on a single-lane campus road (left-hand traffic); the "
        "front car brakes hard to a stop at 60 s; 150 s",
        ""},
       scenarios::Convoy},
      {{"crossing",
        "two cars without GNSS meet from opposite directions on an 800 m street and map each other's way; 80 s",
        ""},
       scenarios::Crossing},
      {{"ccrb",
        "Euro NCAP car-to-car rear braking with a third car between: the target brakes at brake_s, the middle car "
        "reaction_s later (hard enough to stop behind it), the ego does not react and the drive ends when it "
        "reaches the middle car; the target is hidden from the ego's radars",
        "decel_mps2=D (0.5-10, default 6): the target's deceleration; headway_m=H (4-200, default 12): the gap "
        "between consecutive cars' bumpers; speed_kmh=V (10-130, default 50); reaction_s=T (0-3, default 1): the "
        "middle driver's reaction; brake_s=B (10-120, default 20): when the target brakes"},
       scenarios::Ccrb},
  };
  return entries;
}

// Keeps only `which` (an id, or a 1-based index) as a simulated vehicle; the others drive on as road users.
Status KeepOnly(const std::string& which, Scenario* s) {
  std::size_t keep = s->vehicles.size();
  for (std::size_t i = 0; i < s->vehicles.size(); ++i) {
    if (s->vehicles[i].vehicle.vehicle_id == which || std::to_string(i + 1) == which) keep = i;
  }
  if (keep == s->vehicles.size()) {
    std::string known;
    for (const auto& v : s->vehicles) known += (known.empty() ? "" : ", ") + v.vehicle.vehicle_id;
    return InvalidArgument("scenario parameter only=" + which + ": no such vehicle (vehicles: " + known + ", or 1.." +
                           std::to_string(s->vehicles.size()) + ")");
  }
  std::vector<SimVehicle> kept{s->vehicles[keep]};
  for (std::size_t i = 0; i < s->vehicles.size(); ++i) {
    if (i == keep) continue;
    s->movers.push_back(AsMover(s->vehicles[i]));
  }
  s->vehicles = std::move(kept);
  return Status::Ok();
}

}  // namespace

std::vector<ScenarioInfo> ListScenarios() {
  std::vector<ScenarioInfo> out;
  for (const Entry& e : Registry()) out.push_back(e.info);
  return out;
}

StatusOr<Scenario> MakeScenario(const std::string& spec) {
  const std::size_t colon = spec.find(':');
  const std::string name = spec.substr(0, colon);
  auto params = ScenarioParams::Parse(colon == std::string::npos ? "" : spec.substr(colon + 1));
  if (!params.ok()) return params.status();
  for (const Entry& e : Registry()) {
    if (e.info.name != name) continue;
    const std::string only = params->String("only", "");
    // lidar=1: the first simulated vehicle also carries the tilted-down lidar (default_rig.h); its clouds
    // become synthetic scans unless synthetic_scan=0 (then they only feed the OctoMap).
    const auto lidar = params->Int("lidar", 0, 0, 1);
    if (!lidar.ok()) return lidar.status();
    const auto synthetic = params->Int("synthetic_scan", 1, 0, 1);
    if (!synthetic.ok()) return synthetic.status();
    if (params->Has("synthetic_scan") && *lidar == 0) {
      return InvalidArgument("scenario parameter synthetic_scan: needs lidar=1");
    }
    auto scenario = e.make(&*params);
    if (!scenario.ok()) return scenario.status();
    const std::string common = "only=VEHICLE; lidar=1 [synthetic_scan=0]";
    const std::string accepted = e.info.parameters.empty() ? common : e.info.parameters + "; " + common;
    FLEETSLAM_RETURN_IF_ERROR(params->CheckAllUsed(name, accepted));
    if (!only.empty()) FLEETSLAM_RETURN_IF_ERROR(KeepOnly(only, &*scenario));
    if (*lidar == 1 && !scenario->vehicles.empty()) AddTiltedLidar(*synthetic == 1, &scenario->vehicles[0].vehicle);
    return scenario;
  }
  std::string known;
  for (const auto& s : ListScenarios()) known += (known.empty() ? "" : ", ") + s.name;
  return NotFound("scenario \"" + name + "\" does not exist (available: " + known + ")");
}

}  // namespace fleetslam::sim

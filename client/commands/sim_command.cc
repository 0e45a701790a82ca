// `fleetslam sim`: writes a simulated drive as a log, and its ground truth.
#include <cstdio>

#include "api/translate.h"
#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/log_file.h"
#include "client/products.h"
#include "client/progress.h"
#include "tools/sim/simulator.h"
#include "tools/sim/truth.h"

namespace fleetslam::cli {

int Sim(const Global& g, const SimOptions& o) {
  if (o.list) {
    if (g.json) {
      nlohmann::json list = nlohmann::json::array();
      for (const auto& s : sim::ListScenarios()) {
        list.push_back({{"name", s.name}, {"description", s.description}, {"parameters", s.parameters}});
      }
      PrintJson(list);
      return 0;
    }
    for (const auto& s : sim::ListScenarios()) {
      std::printf("%-12s %s\n", s.name.c_str(), s.description.c_str());
      if (!s.parameters.empty()) std::printf("%-12s   parameters: %s\n", "", s.parameters.c_str());
    }
    std::printf("\nEvery scenario also takes only=VEHICLE (id or 1-based index): log only that vehicle, the others\n"
                "still drive as road users. Parameters follow the name: --scenario urban-loop:vehicles=4,only=2\n");
    return 0;
  }
  if (o.out.empty()) return Fail("sim", InvalidArgument("-o/--out LOG is required")) + 1;
  auto scenario = sim::MakeScenario(o.scenario);
  if (!scenario.ok()) return Fail("sim", scenario.status()) + 1;
  if (o.duration_s > 0.0) scenario->duration_s = o.duration_s;
  // The simulation is one call (its time only); then the records as they are written.
  ProgressLine progress("sim", "messages", ProgressLine::TerminalWanted(g.json));
  progress.SetPhase("simulating " + o.scenario);
  progress.Follow();
  const sim::SimOutput output = sim::Simulate(*scenario, o.seed);
  progress.SetPhase("writing " + o.out);

  v1::LogHeader header;
  header.set_created_by("fleetslam sim");
  header.set_description("scenario " + o.scenario + ", seed " + std::to_string(o.seed) + ": " + scenario->description);
  for (const auto& v : scenario->vehicles) *header.add_vehicles() = ToProto(v.vehicle);
  *header.mutable_geodetic_origin() = ToProto(scenario->origin);
  auto writer = LogWriter::Create(o.out, header);
  if (!writer.ok()) return Fail("sim", writer.status());
  v1::LogRecord record;
  const int64_t first_ns = output.records.empty() ? 0 : output.records.front().message.stamp_ns;
  uint64_t written = 0;
  for (const auto& r : output.records) {
    record.set_vehicle_id(r.vehicle_id);
    *record.mutable_message() = ToProto(r.message);
    if (const auto s = (*writer)->Append(record); !s.ok()) return Fail("sim", s);
    progress.Update({++written, output.records.size(), static_cast<double>(r.message.stamp_ns - first_ns) * 1e-9,
                     scenario->duration_s});
  }
  if (const auto s = (*writer)->Close(); !s.ok()) return Fail("sim", s);
  progress.Finish();

  if (!o.truth.empty()) {
    if (const auto s = sim::WriteTruth(o.truth, sim::MakeTruth(*scenario, output, o.seed)); !s.ok()) return Fail("sim", s);
  }
  if (g.json) {
    nlohmann::json ids = nlohmann::json::array(), distance = nlohmann::json::object();
    for (const auto& v : scenario->vehicles) ids.push_back(v.vehicle.vehicle_id);
    for (const auto& [id, poses] : output.truth) {  // true distance driven, metres
      double d = 0.0;
      for (std::size_t i = 1; i < poses.size(); ++i) d += (poses[i].T_world_vehicle.translation() - poses[i - 1].T_world_vehicle.translation()).norm();
      distance[id] = d;
    }
    PrintJson({{"log", o.out}, {"scenario", scenario->name}, {"spec", o.scenario}, {"seed", o.seed},
               {"messages", output.records.size()}, {"vehicles", scenario->vehicles.size()}, {"vehicle_ids", ids},
               {"duration_s", scenario->duration_s}, {"distance_m", distance}, {"truth", o.truth}});
  } else {
    std::printf("wrote %zu messages of %zu vehicles (%s, %.0f s, seed %llu) to %s\n", output.records.size(),
                scenario->vehicles.size(), scenario->name.c_str(), scenario->duration_s,
                static_cast<unsigned long long>(o.seed), o.out.c_str());
  }
  return 0;
}

}  // namespace fleetslam::cli

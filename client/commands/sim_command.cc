// `fleetslam sim`: writes a simulated drive as a log, and its ground truth.
#include <cstdio>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/log_file.h"
#include "client/products.h"
#include "server/translate.h"
#include "tools/sim/simulator.h"
#include "tools/sim/truth.h"

namespace fleetslam::cli {

int Sim(const Global& g, const SimOptions& o) {
  if (o.list) {
    for (const auto& s : sim::ListScenarios()) std::printf("%-12s %s\n", s.name.c_str(), s.description.c_str());
    return 0;
  }
  if (o.out.empty()) return Fail("sim", InvalidArgument("-o/--out LOG is required")) + 1;
  auto scenario = sim::MakeScenario(o.scenario);
  if (!scenario.ok()) return Fail("sim", scenario.status()) + 1;
  if (o.duration_s > 0.0) scenario->duration_s = o.duration_s;
  const sim::SimOutput output = sim::Simulate(*scenario, o.seed);

  v1::LogHeader header;
  header.set_created_by("fleetslam sim");
  header.set_description("scenario " + scenario->name + ", seed " + std::to_string(o.seed) + ": " + scenario->description);
  for (const auto& v : scenario->vehicles) *header.add_vehicles() = ToProto(v.vehicle);
  *header.mutable_geodetic_origin() = ToProto(scenario->origin);
  auto writer = LogWriter::Create(o.out, header);
  if (!writer.ok()) return Fail("sim", writer.status());
  v1::LogRecord record;
  for (const auto& r : output.records) {
    record.set_vehicle_id(r.vehicle_id);
    *record.mutable_message() = ToProto(r.message);
    if (const auto s = (*writer)->Append(record); !s.ok()) return Fail("sim", s);
  }
  if (const auto s = (*writer)->Close(); !s.ok()) return Fail("sim", s);

  if (!o.truth.empty()) {
    sim::Truth truth;
    truth.scenario = scenario->name;
    truth.seed = o.seed;
    truth.poses = output.truth;
    truth.world = scenario->world;
    if (const auto s = sim::WriteTruth(o.truth, truth); !s.ok()) return Fail("sim", s);
  }
  if (g.json) {
    PrintJson({{"log", o.out}, {"scenario", scenario->name}, {"seed", o.seed}, {"messages", output.records.size()},
               {"vehicles", scenario->vehicles.size()}, {"duration_s", scenario->duration_s}});
  } else {
    std::printf("wrote %zu messages of %zu vehicles (%s, %.0f s, seed %llu) to %s\n", output.records.size(),
                scenario->vehicles.size(), scenario->name.c_str(), scenario->duration_s,
                static_cast<unsigned long long>(o.seed), o.out.c_str());
  }
  return 0;
}

}  // namespace fleetslam::cli

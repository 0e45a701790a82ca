// `fleetslam warnings EGO [--follow] [--radius R] [--json]`: the ego's forward collision warnings (docs/fleet.md
// "Warnings as they arise"). Without --follow, the warnings of its merged view now (GetMergedView); with it, every
// change as the server assesses it (Subscribe, UPDATE_KIND_WARNINGS) until interrupted or the server ends.
#include <cstdio>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/commands/warning_text.h"
#include "core/common/time.h"

namespace fleetslam::cli {
namespace {

void PrintUpdate(const v1::WarningUpdate& u) {
  if (u.warnings_size() == 0) {
    std::printf("%.3f s  %s: all clear\n", NanosToSeconds(u.stamp_ns()), u.ego_vehicle_id().c_str());
  }
  for (const v1::CollisionWarning& w : u.warnings()) {
    std::printf("%.3f s  %s: %s\n", NanosToSeconds(u.stamp_ns()), u.ego_vehicle_id().c_str(), WarningLine(w).c_str());
  }
  std::fflush(stdout);
}

int Follow(const Global& g, const WarningsCommandOptions& o) {
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  // The ego must exist: a subscription to an unknown id would wait forever for nothing.
  auto vehicles = client->ListVehicles("");
  if (!vehicles.ok()) return Fail("warnings", vehicles.status());
  bool known = false;
  for (const auto& v : vehicles->vehicles()) known = known || v.vehicle_id() == o.ego_vehicle_id;
  if (!known) return Fail("warnings", NotFound("vehicle \"" + o.ego_vehicle_id + "\" is not registered"));
  v1::SubscribeRequest request;
  request.add_vehicle_ids(o.ego_vehicle_id);
  request.add_kinds(v1::UPDATE_KIND_WARNINGS);
  uint64_t updates = 0;
  const Status st = client->Subscribe(
      request,
      [&](const v1::Update& u) {
        if (!u.has_warnings()) return true;
        if (g.json) {
          std::printf("%s\n", MessageJson(u.warnings()).dump().c_str());
          std::fflush(stdout);
        } else {
          PrintUpdate(u.warnings());
        }
        return o.max_updates == 0 || ++updates < o.max_updates;
      },
      [&] {
        if (!g.json) std::fprintf(stderr, "following the warnings of %s (Ctrl-C to stop)\n", o.ego_vehicle_id.c_str());
      });
  if (!st.ok()) return Fail("warnings " + o.ego_vehicle_id, st);
  return 0;
}

}  // namespace

int Warnings(const Global& g, const WarningsCommandOptions& o) {
  if (o.follow) return Follow(g, o);
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  auto r = client->GetMergedView(o.ego_vehicle_id, o.radius_m);
  if (!r.ok()) return Fail("warnings " + o.ego_vehicle_id, r.status());
  if (g.json) {
    nlohmann::ordered_json j = {{"ego_vehicle_id", o.ego_vehicle_id}, {"stamp_ns", r->stamp_ns()}};
    j["warnings"] = nlohmann::ordered_json::array();
    for (const auto& w : r->warnings()) j["warnings"].push_back(MessageJson(w));
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("%s at %.3f s: %d ahead in the corridor\n", o.ego_vehicle_id.c_str(), NanosToSeconds(r->stamp_ns()),
              r->warnings_size());
  for (const v1::CollisionWarning& w : r->warnings()) std::printf("  %s\n", WarningLine(w).c_str());
  return 0;
}

}  // namespace fleetslam::cli

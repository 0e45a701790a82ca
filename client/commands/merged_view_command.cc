// `fleetslam merged-view EGO --radius R [--json] [--format png -o view.png]`: GetMergedView (docs/fleet.md
// "Merged views") as a table or JSON, and the picture of it (client/merged_view_image.h).
#include <cmath>
#include <cstdio>
#include <string>

#include "client/commands/cli_util.h"
#include "client/commands/commands.h"
#include "client/commands/warning_text.h"
#include "client/merged_view_image.h"
#include "core/common/time.h"
#include "core/io/map_image.h"

namespace fleetslam::cli {
namespace {

void PrintTable(const std::string& ego, const v1::GetMergedViewResponse& r) {
  std::printf("merged view of %s (map %s) at %.3f s, radius %.0f m: %d merged, %d left out\n", ego.c_str(),
              r.map_id().c_str(), NanosToSeconds(r.stamp_ns()), r.radius_m(), r.vehicles_size(), r.left_out_size());
  std::printf("  ego at (%.2f, %.2f) m, heading %.1f deg in the map's world frame, %.1f m/s, turning %.1f deg/s\n",
              r.t_world_ego().x_m(), r.t_world_ego().y_m(), r.t_world_ego().yaw_rad() * 57.29577951308232,
              std::hypot(r.ego_velocity_x_mps(), r.ego_velocity_y_mps()), r.ego_yaw_rate_radps() * 57.29577951308232);
  for (const v1::MergedVehicle& v : r.vehicles()) {
    std::printf("  vehicle %s: data %.2f s old, %u tracks%s\n", v.vehicle_id().c_str(), v.age_s(), v.objects(),
                v.grid_fused() ? ", live grid fused" : ", no live grid fused");
  }
  std::printf(
      "  objects (ego frame: x ahead, y left): %d%s\n", r.merged_objects_size(),
      r.stale_objects() > 0 ? (", " + std::to_string(r.stale_objects()) + " stale tracks left out").c_str() : "");
  for (const v1::MergedObject& o : r.merged_objects()) {
    std::string seen = o.seen_by_ego() ? "seen by the ego" : "hidden from the ego", also;
    for (const std::string& id : o.also_seen_by()) {
      if (id != ego) also += (also.empty() ? "" : ", ") + id;
    }
    if (!also.empty()) seen += " (also tracked by " + also + ")";
    std::printf("    %-16s %-7s x %7.1f m  y %6.1f m  v (%5.1f, %5.1f) m/s  %.1f x %.1f m  age %.2f s  %s\n",
                ObjectLabel(o.source_vehicle_id(), o.object_id()).c_str(), o.is_vehicle() ? "vehicle" : "track",
                o.t_ego_object().x_m(), o.t_ego_object().y_m(), o.velocity_x_mps(), o.velocity_y_mps(), o.length_m(),
                o.width_m(), o.age_s(), seen.c_str());
  }
  std::printf("  ahead in the corridor: %d\n", r.warnings_size());
  for (const v1::CollisionWarning& w : r.warnings()) std::printf("    %s\n", WarningLine(w).c_str());
  for (const v1::LeftOutVehicle& l : r.left_out()) {
    std::printf("  left out %s: %s\n", l.vehicle_id().c_str(), l.detail().c_str());
  }
}

}  // namespace

int ShowMergedView(const Global& g, const MergedViewCommandOptions& o) {
  if (o.format != "table" && o.format != "png") {
    return Fail("merged-view", InvalidArgument("--format: \"" + o.format + "\" is not one of table, png")) + 1;
  }
  if (o.format == "png" && o.out.empty()) {
    return Fail("merged-view", InvalidArgument("--format png needs -o/--out FILE.png")) + 1;
  }
  auto client = ConnectOrReport(g);
  if (!client) return 1;
  auto r = client->GetMergedView(o.ego_vehicle_id, o.radius_m);
  if (!r.ok()) return Fail("merged-view " + o.ego_vehicle_id, r.status());
  if (o.format == "png") {
    const auto png = EncodeRgbPng(DrawMergedView(*r));
    if (!png.ok()) return Fail("merged-view", png.status());
    if (Status w = WriteFile(o.out, *png); !w.ok()) return Fail("merged-view", w);
    std::string legend;
    for (int k = 0; k < r->vehicles_size(); ++k) {
      legend += (k ? ", " : "") + r->vehicles(k).vehicle_id() + " " + MergedViewColorName(static_cast<std::size_t>(k));
    }
    std::fprintf(stderr, "wrote the merged view of %s to %s (heading up; %s; red ring: warning, amber: caution)\n",
                 o.ego_vehicle_id.c_str(), o.out.c_str(), legend.c_str());
  }
  if (g.json) {
    // The grid's cells (up to 4 MB, base64 in JSON) are left out: the picture is --format png.
    r->mutable_grid()->clear_cells();
    PrintMessageJson(*r, {{"ego_vehicle_id", o.ego_vehicle_id}, {"grid_cells", "omitted (see --format png)"}});
    return 0;
  }
  PrintTable(o.ego_vehicle_id, *r);
  return 0;
}

}  // namespace fleetslam::cli

#include "core/engine/map_assembly.h"

#include <gtest/gtest.h>

#include "core/common/math.h"

namespace fleetslam {
namespace {

// Scans along x, each a ray 4 m to the left; nodes as local SLAM would give them (submaps of 4 scans).
std::vector<TrajectoryGraphNodeInput> Drive(int n, ActiveSubmaps2d* submaps) {
  std::vector<TrajectoryGraphNodeInput> out;
  for (int k = 0; k < n; ++k) {
    TrajectoryGraphNodeInput input;
    LocalSlamNode& node = input.node;
    node.index = k;
    node.T_local_node = Rigid2d({1.0 * k, 0.0}, 0.0);
    Ray r;
    r.origin_m = Eigen::Vector2d::Zero();
    r.hit_m = {0.0, 4.0};
    r.range_sigma_m = 0.1;
    node.rays_node = std::make_shared<const std::vector<Ray>>(std::vector<Ray>{r});
    Ray local = r;
    local.origin_m = node.T_local_node * r.origin_m;
    local.hit_m = node.T_local_node * r.hit_m;
    const auto insertion = submaps->InsertScan(node.T_local_node, {local}, {});
    for (const auto& s : insertion.inserted_into) {
      node.insertions.push_back({s->index(), s->T_local_submap().inverse() * node.T_local_node, std::nullopt});
    }
    if (insertion.started) node.started.push_back(insertion.started);
    node.finished = insertion.finished;
    out.push_back(std::move(input));
  }
  return out;
}

TEST(VehicleMapPartTest, FinishedEvenSubmapsReplaceTheirNodesAndEveryScanCountsOnce) {
  SubmapOptions options;
  options.scans_per_submap = 4;
  options.grid.resolution_m = 0.2;
  ActiveSubmaps2d submaps(options);
  VehicleMapPart part;
  part.AddNodes(Drive(10, &submaps));
  // Submaps 0 [0, 4), 1 [2, 6), 2 [4, 8), 3 [6, 10) are finished by scan 9 (0..3); the even ones hold scans
  // 0..7, so scans 8 and 9 stay recent.
  EXPECT_EQ(part.num_finished_submaps(), 2u);
  EXPECT_EQ(part.num_recent_nodes(), 2u);

  // Not started: nothing to add.
  ProbabilityGridOptions g;
  g.resolution_m = 0.2;
  ProbabilityGrid before(g);
  part.AddTo({}, &before);
  EXPECT_FALSE(before.KnownBounds());

  // At a solution that shifts everything by (100, 50): the same grid as inserting each scan once there.
  TrajectoryGraphSnapshot snapshot;
  snapshot.started = true;
  snapshot.T_world_local = Rigid2d({100.0, 50.0}, 0.0);
  part.SetSnapshot(snapshot);
  ProbabilityGrid assembled(g), direct(g);
  part.AddTo({}, &assembled);
  for (int k = 0; k < 10; ++k) {
    Ray r;
    r.origin_m = {100.0 + k, 50.0};
    r.hit_m = {100.0 + k, 54.0};
    r.range_sigma_m = 0.1;
    InsertRays({r}, {}, &direct);
  }
  int compared = 0;
  for (double x = 99.0; x <= 110.0; x += 0.2) {
    for (double y = 49.0; y <= 56.0; y += 0.2) {
      const CellIndex c = direct.CellOf({x + 0.1, y + 0.1});
      const auto a = assembled.LogOdds(c), d = direct.LogOdds(c);
      ASSERT_EQ(a.has_value(), d.has_value()) << x << ", " << y;
      if (a) {
        EXPECT_NEAR(*a, *d, 1e-5) << x << ", " << y;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 100);
}

}  // namespace
}  // namespace fleetslam

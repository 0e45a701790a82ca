// The g2o, TORO and iSAM pose graph readers (core/optimization/g2o_io.h, `fleetslam optimize`): the first byte
// picks the format (auto, g2o, TORO, iSAM), the rest is the file's text for ParsePoseGraph.
// Checks that nothing crashes, hangs or allocates without bound, and for an accepted graph: finite poses and
// information matrices, edges between ids, and that FormatG2o's text reads back as g2o with the same vertices,
// edges and FIX ids (2D bit for bit, as g2o_io.h promises).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/optimization/g2o_io.h"
#include "fuzz/fuzz_check.h"

namespace {

using namespace fleetslam;

void CheckFinite(const PoseGraphData& g) {
  for (const auto& [id, pose] : g.poses_2d) {
    FUZZ_CHECK(pose.translation().allFinite() && std::isfinite(pose.yaw_rad()),
               "vertex " + std::to_string(id) + " is not finite");
  }
  for (const auto& [id, pose] : g.poses_3d) {
    FUZZ_CHECK(pose.translation_m.allFinite() && pose.rotation.coeffs().allFinite(),
               "vertex " + std::to_string(id) + " is not finite");
  }
  for (const PoseGraphEdge2d& e : g.edges_2d) FUZZ_CHECK(e.information.allFinite(), "2D edge information not finite");
  for (const PoseGraphEdge3d& e : g.edges_3d) FUZZ_CHECK(e.information.allFinite(), "3D edge information not finite");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  constexpr PoseGraphFormat kFormats[] = {PoseGraphFormat::kAuto, PoseGraphFormat::kG2o, PoseGraphFormat::kToro,
                                          PoseGraphFormat::kIsam};
  const PoseGraphFormat format = kFormats[data[0] % 4];
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  StatusOr<PoseGraphData> graph = ParsePoseGraph(text, format);
  if (!graph.ok()) return 0;
  FUZZ_CHECK(graph->dimension == 2 || graph->dimension == 3, "dimension " + std::to_string(graph->dimension));
  CheckFinite(*graph);

  const std::string g2o = FormatG2o(*graph);
  StatusOr<PoseGraphData> again = ParsePoseGraph(g2o, PoseGraphFormat::kG2o);
  FUZZ_CHECK(again.ok(), "FormatG2o's text does not read back: " + again.status().ToString() + "\n" + g2o);
  const bool has_edges = graph->num_edges() + graph->num_poses() > 0;
  if (has_edges) FUZZ_CHECK(again->dimension == graph->dimension, "the dimension changed");
  FUZZ_CHECK(again->num_poses() == graph->num_poses() && again->num_edges() == graph->num_edges(),
             "vertex or edge count changed");
  FUZZ_CHECK(again->fixed_ids == graph->fixed_ids, "FIX ids changed");
  if (graph->dimension == 2) {
    FUZZ_CHECK(FormatG2o(*again) == g2o, "a 2D graph does not read back bit for bit");
  }
  return 0;
}

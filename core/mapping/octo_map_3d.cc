#include "core/mapping/octo_map_3d.h"

#include <octomap/OcTree.h>

#include <sstream>

#include "core/common/option_checks.h"

namespace fleetslam {
namespace {

octomap::point3d ToOcto(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

}  // namespace

// Below 1 mm OctoMap's float coordinates no longer resolve voxels; above 10 m a voxel is larger than a car.
bool OctoMap3dOptions::IsValid(std::string* error) const {
  return OptionChecks(error)
      .InClosed("resolution_m", resolution_m, 0.001, 10.0)
      .InLeftOpen("max_range_m", max_range_m, 0.0, 1000.0)
      .InOpen("p_hit", p_hit, 0.5, 1.0)
      .InOpen("p_miss", p_miss, 0.0, 0.5)
      .InOpen("clamp_min_probability", clamp_min_probability, 0.0, 0.5)
      .InOpen("clamp_max_probability", clamp_max_probability, 0.5, 1.0)
      .ok();
}

OctoMap3d::OctoMap3d(const OctoMap3dOptions& options)
    : options_(options), tree_(std::make_unique<octomap::OcTree>(options.resolution_m)) {
  tree_->setProbHit(options.p_hit);
  tree_->setProbMiss(options.p_miss);
  tree_->setClampingThresMin(options.clamp_min_probability);
  tree_->setClampingThresMax(options.clamp_max_probability);
}

OctoMap3d::~OctoMap3d() = default;
OctoMap3d::OctoMap3d(OctoMap3d&&) noexcept = default;
OctoMap3d& OctoMap3d::operator=(OctoMap3d&&) noexcept = default;

OctoInsertCounts OctoMap3d::InsertPointCloud(const Eigen::Vector3d& origin_world_m,
                                             const std::vector<Eigen::Vector3d>& points_world_m) {
  OctoInsertCounts counts;
  octomap::OcTreeKey key;
  if (!origin_world_m.allFinite() || !tree_->coordToKeyChecked(ToOcto(origin_world_m), key)) {
    counts.points_out_of_bounds = points_world_m.size();
    return counts;
  }
  // OctoMap warns on stderr for every ray leaving its cube; such rays are dropped here, counted, in silence.
  octomap::Pointcloud cloud;
  cloud.reserve(points_world_m.size());
  for (const Eigen::Vector3d& p : points_world_m) {
    Eigen::Vector3d end = p;
    const double range_m = (p - origin_world_m).norm();
    if (range_m > options_.max_range_m) end = origin_world_m + (p - origin_world_m) * (options_.max_range_m / range_m);
    if (!end.allFinite() || !tree_->coordToKeyChecked(ToOcto(end), key)) {
      ++counts.points_out_of_bounds;
      continue;
    }
    cloud.push_back(ToOcto(p));
  }
  counts.points_inserted = cloud.size();
  if (cloud.size() > 0) {
    tree_->insertPointCloud(cloud, ToOcto(origin_world_m), options_.max_range_m, /*lazy_eval=*/false,
                            /*discretize=*/false);
  }
  return counts;
}

std::optional<double> OctoMap3d::OccupancyProbability(const Eigen::Vector3d& p_world_m) const {
  octomap::OcTreeKey key;
  if (!p_world_m.allFinite() || !tree_->coordToKeyChecked(ToOcto(p_world_m), key)) return std::nullopt;
  const octomap::OcTreeNode* node = tree_->search(key);
  if (node == nullptr) return std::nullopt;
  return node->getOccupancy();
}

bool OctoMap3d::IsOccupied(const Eigen::Vector3d& p_world_m) const {
  octomap::OcTreeKey key;
  if (!p_world_m.allFinite() || !tree_->coordToKeyChecked(ToOcto(p_world_m), key)) return false;
  const octomap::OcTreeNode* node = tree_->search(key);
  return node != nullptr && tree_->isNodeOccupied(node);
}

std::string OctoMap3d::WriteBinary() const {
  std::ostringstream out(std::ios::binary);
  tree_->writeBinaryConst(out);
  return out.str();
}

std::string OctoMap3d::WriteTreeData() const {
  std::ostringstream out(std::ios::binary);
  tree_->writeData(out);
  return out.str();
}

Status OctoMap3d::Restore(const std::string& tree_data) {
  tree_->clear();
  if (tree_data.empty()) return Status::Ok();
  std::istringstream in(tree_data, std::ios::binary);
  tree_->readData(in);
  if (!in) {
    tree_->clear();
    return InvalidArgument("octomap: the saved tree data is truncated or not an OcTree");
  }
  return Status::Ok();
}

bool OctoMap3d::empty() const { return tree_->size() == 0; }
std::size_t OctoMap3d::node_count() const { return tree_->size(); }
std::size_t OctoMap3d::MemoryBytes() const { return tree_->memoryUsage(); }

}  // namespace fleetslam

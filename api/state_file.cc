#include "api/state_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>

#include "api/translate.h"
#include "core/common/identifier.h"

namespace fleetslam {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "SavedTile.log_odds is little-endian float32");

bool Finite(const v1::Pose2D& p) { return std::isfinite(p.x_m()) && std::isfinite(p.y_m()) && std::isfinite(p.yaw_rad()); }

StatusOr<Rigid2d> PoseFrom(const std::string& field, const v1::Pose2D& p) {
  if (!Finite(p)) return InvalidArgument(field + ": not finite");
  return FromProto(p);
}

void GridTo(const ProbabilityGrid& grid, v1::SavedGrid* out) {
  out->set_resolution_m(grid.resolution_m());
  out->set_tile_size_cells(grid.tile_size_cells());
  out->set_min_log_odds(grid.min_log_odds());
  out->set_max_log_odds(grid.max_log_odds());
  const std::size_t cells = static_cast<std::size_t>(grid.tile_size_cells()) * grid.tile_size_cells();
  grid.ForEachTile([&](const CellIndex& first, const float* log_odds) {
    v1::SavedTile* tile = out->add_tiles();
    tile->set_first_cell_x(first.x);
    tile->set_first_cell_y(first.y);
    std::string known((cells + 7) / 8, '\0');
    std::string values;
    for (std::size_t k = 0; k < cells; ++k) {
      if (std::isnan(log_odds[k])) continue;
      known[k / 8] = static_cast<char>(known[k / 8] | (1 << (k % 8)));
      values.append(reinterpret_cast<const char*>(&log_odds[k]), sizeof(float));
    }
    tile->set_known(std::move(known));
    tile->set_log_odds(std::move(values));
  });
}

StatusOr<ProbabilityGrid> GridFrom(const std::string& field, const v1::SavedGrid& in) {
  ProbabilityGridOptions options;
  options.resolution_m = in.resolution_m();
  options.tile_size_cells = in.tile_size_cells();
  options.min_log_odds = in.min_log_odds();
  options.max_log_odds = in.max_log_odds();
  if (!(options.resolution_m > 0.0) || !std::isfinite(options.resolution_m)) {
    return InvalidArgument(field + ".resolution_m: must be > 0");
  }
  if (options.tile_size_cells < 1 || options.tile_size_cells > 4096) {
    return InvalidArgument(field + ".tile_size_cells: must be in [1, 4096]");
  }
  if (!(options.min_log_odds < options.max_log_odds)) return InvalidArgument(field + ": min_log_odds must be < max_log_odds");
  ProbabilityGrid grid(options);
  const int64_t n = options.tile_size_cells;
  const std::size_t cells = static_cast<std::size_t>(n * n);
  for (int t = 0; t < in.tiles_size(); ++t) {
    const v1::SavedTile& tile = in.tiles(t);
    const std::string where = field + ".tiles[" + std::to_string(t) + "]";
    if (tile.known().size() != (cells + 7) / 8) {
      return InvalidArgument(where + ".known: " + std::to_string(tile.known().size()) + " bytes, expected " +
                             std::to_string((cells + 7) / 8));
    }
    std::size_t num_known = 0;
    for (const char byte : tile.known()) num_known += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned char>(byte)));
    if (tile.log_odds().size() != num_known * sizeof(float)) {
      return InvalidArgument(where + ".log_odds: " + std::to_string(tile.log_odds().size()) + " bytes for " +
                             std::to_string(num_known) + " known cells");
    }
    if (tile.first_cell_x() % n != 0 || tile.first_cell_y() % n != 0) {
      return InvalidArgument(where + ": first cell is not a multiple of tile_size_cells");
    }
    CellIndex first;
    float* log_odds = grid.MutableTile({tile.first_cell_x(), tile.first_cell_y()}, &first);
    const char* value = tile.log_odds().data();
    for (std::size_t k = 0; k < cells; ++k) {
      if ((static_cast<unsigned char>(tile.known()[k / 8]) & (1u << (k % 8))) == 0) continue;
      float v;
      std::memcpy(&v, value, sizeof(float));
      value += sizeof(float);
      if (!std::isfinite(v)) return InvalidArgument(where + ".log_odds: a known cell is not finite");
      log_odds[k] = std::clamp(v, options.min_log_odds, options.max_log_odds);
    }
  }
  return grid;
}

void PoseGraphTo(const PoseGraphData& data, v1::SavedPoseGraph* out) {
  for (const auto& [id, pose] : data.poses_2d) {
    auto* v = out->add_vertices();
    v->set_id(id);
    *v->mutable_pose() = ToProto(pose);
    v->set_fixed(data.fixed_ids.count(id) > 0);
  }
  for (const PoseGraphEdge2d& e : data.edges_2d) {
    auto* edge = out->add_edges();
    edge->set_from_id(e.from_id);
    edge->set_to_id(e.to_id);
    *edge->mutable_t_from_to() = ToProto(e.T_from_to);
    for (int r = 0; r < 3; ++r) {
      for (int c = r; c < 3; ++c) edge->add_information_upper(e.information(r, c));
    }
  }
}

StatusOr<PoseGraphData> PoseGraphFrom(const std::string& field, const v1::SavedPoseGraph& in) {
  PoseGraphData data;
  for (int k = 0; k < in.vertices_size(); ++k) {
    const auto& v = in.vertices(k);
    auto pose = PoseFrom(field + ".vertices[" + std::to_string(k) + "].pose", v.pose());
    FLEETSLAM_RETURN_IF_ERROR(pose.status());
    data.poses_2d[v.id()] = *pose;
    if (v.fixed()) data.fixed_ids.insert(v.id());
  }
  for (int k = 0; k < in.edges_size(); ++k) {
    const auto& e = in.edges(k);
    const std::string where = field + ".edges[" + std::to_string(k) + "]";
    if (e.information_upper_size() != 6) return InvalidArgument(where + ".information_upper: needs 6 values");
    PoseGraphEdge2d edge;
    edge.from_id = e.from_id();
    edge.to_id = e.to_id();
    auto T = PoseFrom(where + ".T_from_to", e.t_from_to());
    FLEETSLAM_RETURN_IF_ERROR(T.status());
    edge.T_from_to = *T;
    int i = 0;
    for (int r = 0; r < 3; ++r) {
      for (int c = r; c < 3; ++c) edge.information(r, c) = edge.information(c, r) = e.information_upper(i++);
    }
    data.edges_2d.push_back(edge);
  }
  return data;
}

std::string Errno() { return std::strerror(errno); }

}  // namespace

v1::StateFile ToProto(const EngineState& state, const std::string& server_version) {
  v1::StateFile file;
  file.set_format_version(kStateFormatVersion);
  file.set_server_version(server_version);
  file.set_saved_unix_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count());
  for (const SavedMap& m : state.maps) {
    v1::SavedMap* out = file.add_maps();
    out->set_map_id(m.map_id);
    *out->mutable_origin() = ToProto(m.origin);
    if (m.grid) GridTo(*m.grid, out->mutable_grid());
    for (const FusedBoundary& b : m.boundaries) {
      v1::SavedBoundary* sb = out->add_boundaries();
      sb->set_id(b.id);
      for (const Eigen::Vector2d& p : b.points_world) {
        sb->add_x_m(p.x());
        sb->add_y_m(p.y());
      }
      for (double w : b.weight) sb->add_weight(w);
      for (uint32_t o : b.observations) sb->add_observations(o);
      sb->set_mass_boundary(b.mass.boundary);
      sb->set_mass_not_boundary(b.mass.not_boundary);
      sb->set_mass_unknown(b.mass.unknown);
      for (const std::string& v : b.vehicles) sb->add_vehicles(v);
    }
    out->set_next_boundary_id(m.next_boundary_id);
    out->set_octomap_tree_data(m.octomap_tree_data);
    out->set_octomap_resolution_m(m.octomap_resolution_m);
  }
  for (const SavedVehicle& v : state.vehicles) {
    v1::SavedVehicle* out = file.add_vehicles();
    *out->mutable_vehicle() = ToProto(v.vehicle);
    out->set_finished(v.finished);
    out->set_messages_accepted(v.counters.messages_accepted);
    out->set_messages_rejected(v.counters.messages_rejected);
    out->set_messages_processed(v.counters.messages_processed);
    out->set_last_accepted_seq(v.counters.last_accepted_seq);
    out->set_last_processed_seq(v.counters.last_processed_seq);
    out->set_optimized(v.optimized);
    for (const StampedPose2d& p : v.trajectory) {
      v1::SavedPose* sp = out->add_trajectory();
      sp->set_stamp_ns(p.stamp_ns);
      *sp->mutable_t_world_vehicle() = ToProto(p.T_world_vehicle);
    }
    for (const WorldSubmap& w : v.submaps) {
      v1::SavedSubmap* ss = out->add_submaps();
      ss->set_index(w.submap->index());
      *ss->mutable_t_world_submap() = ToProto(w.T_world_submap);
      ss->set_num_scans(w.submap->num_scans());
      GridTo(w.submap->grid(), ss->mutable_grid());
    }
    for (const WorldNodeRays& n : v.recent_nodes) {
      v1::SavedNode* sn = out->add_recent_nodes();
      sn->set_index(n.index);
      *sn->mutable_t_world_node() = ToProto(n.T_world_node);
      for (const Ray& r : *n.rays_node) {
        v1::SavedRay* ray = sn->add_rays();
        ray->set_origin_x_m(r.origin_m.x());
        ray->set_origin_y_m(r.origin_m.y());
        ray->set_hit_x_m(r.hit_m.x());
        ray->set_hit_y_m(r.hit_m.y());
        ray->set_range_sigma_m(r.range_sigma_m);
      }
    }
    PoseGraphTo(v.pose_graph, out->mutable_pose_graph());
    out->set_scans_processed(v.scans_processed);
    out->set_detections_inserted(v.detections_inserted);
    out->set_distance_travelled_m(v.distance_travelled_m);
  }
  return file;
}

StatusOr<EngineState> FromProto(const v1::StateFile& file) {
  if (file.format_version() == 0 || file.format_version() > kStateFormatVersion) {
    return InvalidArgument("format_version: " + std::to_string(file.format_version()) + " (this server reads 1.." +
                           std::to_string(kStateFormatVersion) + "; written by server " + file.server_version() + ")");
  }
  EngineState state;
  for (int k = 0; k < file.maps_size(); ++k) {
    const v1::SavedMap& in = file.maps(k);
    const std::string where = "maps[" + std::to_string(k) + "] (\"" + in.map_id() + "\")";
    SavedMap m;
    m.map_id = in.map_id();
    m.origin = FromProto(in.origin());
    if (in.has_grid()) {
      auto grid = GridFrom(where + ".grid", in.grid());
      FLEETSLAM_RETURN_IF_ERROR(grid.status());
      m.grid = std::move(*grid);
    }
    for (int b = 0; b < in.boundaries_size(); ++b) {
      const v1::SavedBoundary& sb = in.boundaries(b);
      const int n = sb.x_m_size();
      if (sb.y_m_size() != n || sb.weight_size() != n || sb.observations_size() != n) {
        return InvalidArgument(where + ".boundaries[" + std::to_string(b) + "]: x_m, y_m, weight and observations "
                               "must have one value per vertex");
      }
      if (sb.id() >= in.next_boundary_id()) {
        return InvalidArgument(where + ".boundaries[" + std::to_string(b) + "].id: not below next_boundary_id");
      }
      FusedBoundary fb;
      fb.id = sb.id();
      for (int i = 0; i < n; ++i) {
        fb.points_world.emplace_back(sb.x_m(i), sb.y_m(i));
        fb.weight.push_back(sb.weight(i));
        fb.observations.push_back(sb.observations(i));
      }
      fb.mass = {sb.mass_boundary(), sb.mass_not_boundary(), sb.mass_unknown()};
      fb.vehicles.insert(sb.vehicles().begin(), sb.vehicles().end());
      m.boundaries.push_back(std::move(fb));
    }
    m.next_boundary_id = std::max<uint64_t>(in.next_boundary_id(), 1);
    m.octomap_tree_data = in.octomap_tree_data();
    m.octomap_resolution_m = in.octomap_resolution_m();
    state.maps.push_back(std::move(m));
  }
  for (int k = 0; k < file.vehicles_size(); ++k) {
    const v1::SavedVehicle& in = file.vehicles(k);
    const std::string where = "vehicles[" + std::to_string(k) + "] (\"" + in.vehicle().vehicle_id() + "\")";
    SavedVehicle v;
    auto vehicle = FromProto(in.vehicle());
    if (!vehicle.ok()) return vehicle.status().WithContext(where);
    v.vehicle = std::move(*vehicle);
    v.finished = in.finished();
    v.counters = {in.messages_accepted(), in.messages_rejected(), in.messages_processed(), in.last_accepted_seq(),
                  in.last_processed_seq()};
    v.optimized = in.optimized();
    for (int i = 0; i < in.trajectory_size(); ++i) {
      auto pose = PoseFrom(where + ".trajectory[" + std::to_string(i) + "]", in.trajectory(i).t_world_vehicle());
      FLEETSLAM_RETURN_IF_ERROR(pose.status());
      v.trajectory.push_back({in.trajectory(i).stamp_ns(), *pose});
    }
    for (int i = 0; i < in.submaps_size(); ++i) {
      const v1::SavedSubmap& ss = in.submaps(i);
      const std::string field = where + ".submaps[" + std::to_string(i) + "]";
      auto pose = PoseFrom(field + ".T_world_submap", ss.t_world_submap());
      FLEETSLAM_RETURN_IF_ERROR(pose.status());
      auto grid = GridFrom(field + ".grid", ss.grid());
      FLEETSLAM_RETURN_IF_ERROR(grid.status());
      // A restored trajectory's local frame is the world frame (map_assembly.h, VehicleMapPart::Frozen).
      v.submaps.push_back({std::make_shared<const Submap2d>(ss.index(), *pose, std::move(*grid), ss.num_scans()), *pose});
    }
    for (int i = 0; i < in.recent_nodes_size(); ++i) {
      const v1::SavedNode& sn = in.recent_nodes(i);
      const std::string field = where + ".recent_nodes[" + std::to_string(i) + "]";
      auto pose = PoseFrom(field + ".T_world_node", sn.t_world_node());
      FLEETSLAM_RETURN_IF_ERROR(pose.status());
      auto rays = std::make_shared<std::vector<Ray>>();
      for (const v1::SavedRay& r : sn.rays()) {
        Ray ray{{r.origin_x_m(), r.origin_y_m()}, {r.hit_x_m(), r.hit_y_m()}, r.range_sigma_m()};
        if (!ray.origin_m.allFinite() || !ray.hit_m.allFinite() || !(ray.range_sigma_m >= 0.0)) {
          return InvalidArgument(field + ".rays: a ray with non-finite values");
        }
        rays->push_back(ray);
      }
      v.recent_nodes.push_back({sn.index(), *pose, std::move(rays)});
    }
    auto graph = PoseGraphFrom(where + ".pose_graph", in.pose_graph());
    FLEETSLAM_RETURN_IF_ERROR(graph.status());
    v.pose_graph = std::move(*graph);
    v.scans_processed = in.scans_processed();
    v.detections_inserted = in.detections_inserted();
    v.distance_travelled_m = std::isfinite(in.distance_travelled_m()) ? in.distance_travelled_m() : 0.0;
    state.vehicles.push_back(std::move(v));
  }
  return state;
}

StatusOr<uint64_t> WriteStateFile(const std::string& path, const EngineState& state, const std::string& server_version) {
  const v1::StateFile file = ToProto(state, server_version);
  // A unique temporary name: concurrent saves to one path each write their own file; the last rename wins.
  std::string temporary = path + ".tmp-XXXXXX";
  const int fd = ::mkstemp(temporary.data());
  if (fd < 0) return Internal("cannot create a temporary file beside " + path + ": " + Errno());
  ::fchmod(fd, 0644);
  const bool written = file.SerializeToFileDescriptor(fd);
  const bool synced = written && ::fsync(fd) == 0;
  const std::string error = Errno();
  ::close(fd);
  if (!written || !synced) {
    ::unlink(temporary.c_str());
    return Internal("cannot write " + temporary + ": " + (written ? error : "serialization failed"));
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string e = Errno();
    ::unlink(temporary.c_str());
    return Internal("cannot rename " + temporary + " to " + path + ": " + e);
  }
  // The rename itself is durable once the directory is.
  const std::size_t slash = path.find_last_of('/');
  const std::string directory = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dir_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
  return static_cast<uint64_t>(file.ByteSizeLong());
}

namespace {

// ReadStateFile's and ParseStateFile's answer once protobuf has (or has not) parsed the bytes.
StatusOr<EngineState> StateFromParsedFile(bool parsed, const v1::StateFile& file, const std::string& name) {
  if (!parsed) return InvalidArgument(name + " is not a fleetslam state file (it does not parse as fleetslam.v1.StateFile)");
  auto state = FromProto(file);
  if (!state.ok()) return state.status().WithContext(name);
  return state;
}

}  // namespace

StatusOr<EngineState> ReadStateFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) return NotFound("state file " + path + " does not exist");
    return Internal("cannot open " + path + ": " + Errno());
  }
  v1::StateFile file;
  const bool parsed = file.ParseFromFileDescriptor(fd);
  ::close(fd);
  return StateFromParsedFile(parsed, file, path);
}

StatusOr<EngineState> ParseStateFile(std::string_view bytes, const std::string& name) {
  v1::StateFile file;
  const bool parsed = bytes.size() <= static_cast<std::size_t>(std::numeric_limits<int>::max()) &&
                      file.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()));
  return StateFromParsedFile(parsed, file, name);
}

StatusOr<v1::SaveStateResponse> SaveEngineState(const EngineState& state, const std::string& path,
                                               const std::string& server_version) {
  const std::filesystem::path directory = std::filesystem::path(path).parent_path();
  std::error_code error;
  if (!directory.empty()) std::filesystem::create_directories(directory, error);
  if (error) return Internal("cannot create the directory of " + path + ": " + error.message());
  const auto bytes = WriteStateFile(path, state, server_version);
  FLEETSLAM_RETURN_IF_ERROR(bytes.status());
  v1::SaveStateResponse saved;
  saved.set_path(path);
  saved.set_bytes(*bytes);
  for (const SavedMap& m : state.maps) saved.add_map_ids(m.map_id);
  for (const SavedVehicle& v : state.vehicles) saved.add_vehicle_ids(v.vehicle.vehicle_id);
  return saved;
}

StatusOr<std::string> ResolveStatePath(const std::string& state_dir, const std::string& relative) {
  if (relative.empty()) return InvalidArgument("path: empty (a file name inside server.state_dir)");
  if (relative.front() == '/') return InvalidArgument("path: \"" + relative + "\" is absolute; give it relative to server.state_dir");
  for (const char c : relative) {
    if (!IsIdentifierCharacter(c) && c != '/') return InvalidArgument("path: \"" + relative + "\" has a character outside [A-Za-z0-9._/-]");
  }
  std::size_t begin = 0;
  while (begin <= relative.size()) {
    const std::size_t end = std::min(relative.find('/', begin), relative.size());
    const std::string component = relative.substr(begin, end - begin);
    if (component == "..") return InvalidArgument("path: \"" + relative + "\" leaves server.state_dir (\"..\")");
    if (component.empty() || component == ".") {
      return InvalidArgument("path: \"" + relative + "\" has an empty or \".\" component");
    }
    begin = end + 1;
  }
  return state_dir + "/" + relative;
}

}  // namespace fleetslam

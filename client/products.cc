#include "client/products.h"

#include <filesystem>

#include "core/io/map_image.h"

namespace fleetslam {

Status WritePgmWithYaml(const std::string& pgm_path, const GridRaster& map) {
  const std::filesystem::path pgm(pgm_path);
  std::filesystem::path yaml = pgm;
  yaml.replace_extension(".yaml");
  FLEETSLAM_RETURN_IF_ERROR(WriteFile(pgm.string(), EncodePgm(map)));
  return WriteFile(yaml.string(), MapServerYaml(map, pgm.filename().string()));
}

Status WriteMapProducts(const std::string& dir, const GridRaster& map) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Unavailable("cannot create " + dir + ": " + ec.message());
  const auto png = EncodePng(map);
  if (!png.ok()) return png.status();
  FLEETSLAM_RETURN_IF_ERROR(WriteFile(dir + "/map.png", *png));
  return WritePgmWithYaml(dir + "/map.pgm", map);
}

Status WriteTrajectoryProducts(const std::string& dir, const Trajectories& trajectories) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Unavailable("cannot create " + dir + ": " + ec.message());
  for (const auto& [vehicle, poses] : trajectories) {
    FLEETSLAM_RETURN_IF_ERROR(WriteFile(dir + "/trajectory_" + vehicle + ".tum", FormatTum(poses)));
  }
  return Status::Ok();
}

Status WriteJson(const std::string& path, const nlohmann::json& json) { return WriteFile(path, json.dump(2) + "\n"); }

}  // namespace fleetslam

// Test support (header-only, tests only): nuScenes radar PCD bytes, a tiny scene folder on disk, and where the
// real scene of ../shared/data is.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/common/testing/shared_data.h"

namespace fleetslam {
namespace testing {

struct PcdPoint {
  float x = 0, y = 0, z = 0;
  int8_t dyn_prop = 1;
  int16_t id = 0;
  float rcs = 5, vx = 0, vy = 0, vx_comp = 0, vy_comp = 0;
  int8_t is_quality_valid = 1, ambig_state = 3, x_rms = 19, y_rms = 20, invalid_state = 0, pdh0 = 1,
         vx_rms = 16, vy_rms = 3;
};

// The byte layout of nuScenes radar files (`<fffbhfffffbbbbbbbb`, 43 bytes) plus `padding` zero bytes.
inline std::string MakeRadarPcd(const std::vector<PcdPoint>& points, size_t padding = 7) {
  std::string s =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
      "FIELDS x y z dyn_prop id rcs vx vy vx_comp vy_comp is_quality_valid ambig_state x_rms y_rms "
      "invalid_state pdh0 vx_rms vy_rms\nSIZE 4 4 4 1 2 4 4 4 4 4 1 1 1 1 1 1 1 1\n"
      "TYPE F F F I I F F F F F I I I I I I I I\nCOUNT 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1\n";
  s += "WIDTH " + std::to_string(points.size()) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
       std::to_string(points.size()) + "\nDATA binary\n";
  auto put = [&s](const void* p, size_t n) { s.append(static_cast<const char*>(p), n); };  // little-endian host
  for (const PcdPoint& p : points) {
    put(&p.x, 4); put(&p.y, 4); put(&p.z, 4); put(&p.dyn_prop, 1); put(&p.id, 2); put(&p.rcs, 4);
    put(&p.vx, 4); put(&p.vy, 4); put(&p.vx_comp, 4); put(&p.vy_comp, 4);
    for (const int8_t* b : {&p.is_quality_valid, &p.ambig_state, &p.x_rms, &p.y_rms, &p.invalid_state, &p.pdh0,
                            &p.vx_rms, &p.vy_rms}) {
      put(b, 1);
    }
  }
  s.append(padding, '\0');
  return s;
}

inline void WriteFile(const std::filesystem::path& path, const std::string& content) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << content;
}

// The real nuScenes extract (../shared/data/MANIFEST.md): scene-0523, 40 samples of five ARS 408 radars.
inline std::string RealScene0523Path() { return SharedDataPath("nuscenes-radar/scene-0523"); }

// A fresh empty folder under the system temp directory.
inline std::filesystem::path FreshTempDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace testing
}  // namespace fleetslam

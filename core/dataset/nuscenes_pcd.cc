#include "core/dataset/nuscenes_pcd.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include "core/radar/ars408.h"

namespace fleetslam {
namespace {

struct Field {
  size_t offset = 0;
  int size = 0;
  char type = 0;
};

constexpr std::array<const char*, 18> kFieldNames = {
    "x", "y", "z", "dyn_prop", "id", "rcs", "vx", "vy", "vx_comp", "vy_comp", "is_quality_valid",
    "ambig_state", "x_rms", "y_rms", "invalid_state", "pdh0", "vx_rms", "vy_rms"};

std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// Little-endian decoding independent of the host's byte order.
uint32_t LoadLe(const unsigned char* p, int size) {
  uint32_t v = 0;
  for (int i = size - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

double Decode(const unsigned char* record, const Field& f) {
  const uint32_t raw = LoadLe(record + f.offset, f.size);
  if (f.type == 'F') {
    float value;
    std::memcpy(&value, &raw, sizeof(value));
    return value;
  }
  if (f.type == 'U') return raw;
  const uint32_t sign_bit = uint32_t{1} << (8 * f.size - 1);  // two's complement of `size` bytes
  return (raw & sign_bit) ? static_cast<double>(static_cast<int64_t>(raw) - (int64_t{1} << (8 * f.size)))
                          : static_cast<double>(raw);
}

}  // namespace

StatusOr<RadarScan> ParseNuScenesRadarPcd(std::string_view bytes, const std::string& sensor_id,
                                          const std::string& what) {
  std::map<std::string, std::vector<std::string>> header;
  size_t pos = 0;
  bool data_binary = false;
  while (pos < bytes.size()) {
    const size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) break;
    const std::vector<std::string> words = Words(std::string(bytes.substr(pos, end - pos)));
    pos = end + 1;
    if (words.empty() || words[0][0] == '#') continue;
    if (words[0] == "DATA") {
      if (words.size() != 2 || words[1] != "binary") {
        return InvalidArgument(what + ": only 'DATA binary' PCD is supported");
      }
      data_binary = true;
      break;
    }
    header[words[0]] = std::vector<std::string>(words.begin() + 1, words.end());
  }
  if (!data_binary) return InvalidArgument(what + ": no 'DATA binary' line in the PCD header");
  const auto& names = header["FIELDS"];
  const auto& sizes = header["SIZE"];
  const auto& types = header["TYPE"];
  std::vector<std::string> counts = header["COUNT"];
  if (counts.empty()) counts.assign(names.size(), "1");
  if (names.empty() || sizes.size() != names.size() || types.size() != names.size() || counts.size() != names.size()) {
    return InvalidArgument(what + ": FIELDS, SIZE, TYPE and COUNT differ in length");
  }
  std::map<std::string, Field> fields;
  size_t record_size = 0;
  for (size_t i = 0; i < names.size(); ++i) {
    Field f;
    f.offset = record_size;
    f.size = std::atoi(sizes[i].c_str());
    f.type = types[i].empty() ? '?' : types[i][0];
    const int count = std::atoi(counts[i].c_str());
    if (f.size < 1 || f.size > 4 || count < 1 || (f.type != 'F' && f.type != 'I' && f.type != 'U') ||
        (f.type == 'F' && f.size != 4)) {
      return InvalidArgument(what + ": field '" + names[i] + "' has unsupported SIZE/TYPE/COUNT");
    }
    record_size += static_cast<size_t>(f.size) * static_cast<size_t>(count);  // size_t: no int overflow
    fields[names[i]] = f;
  }
  std::array<Field, kFieldNames.size()> layout;  // in kFieldNames order
  for (size_t i = 0; i < kFieldNames.size(); ++i) {
    const auto it = fields.find(kFieldNames[i]);
    if (it == fields.end()) return InvalidArgument(what + ": field '" + std::string(kFieldNames[i]) + "' missing");
    layout[i] = it->second;
  }
  if (header["POINTS"].size() != 1) return InvalidArgument(what + ": POINTS missing");
  const long long points = std::atoll(header["POINTS"][0].c_str());
  if (points < 0) return InvalidArgument(what + ": POINTS is negative");
  const size_t available = bytes.size() - pos;
  if (static_cast<unsigned long long>(points) > available / record_size) {  // no overflow for absurd POINTS
    return InvalidArgument(what + ": " + std::to_string(points) + " points of " + std::to_string(record_size) +
                           " bytes need more than the " + std::to_string(available) + " bytes of data in the file");
  }
  RadarScan scan;
  scan.sensor_id = sensor_id;
  scan.detections.reserve(static_cast<size_t>(points));
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data()) + pos;
  for (long long k = 0; k < points; ++k) {
    const unsigned char* rec = data + static_cast<size_t>(k) * record_size;
    auto get = [&](const char* name) {
      const size_t i = static_cast<size_t>(std::find(kFieldNames.begin(), kFieldNames.end(), std::string_view(name)) -
                                           kFieldNames.begin());
      return Decode(rec, layout[i]);
    };
    // Codes are unsigned integers: negative or NaN reads as 0, and beyond 2^32 - 1 (only a float field can hold
    // that) as 2^32 - 1, which is no valid code either; a plain cast of such a value is undefined behaviour.
    auto code = [&](const char* name) {
      const double v = get(name);
      if (!(v > 0.0)) return uint32_t{0};
      return v >= 4294967295.0 ? std::numeric_limits<uint32_t>::max() : static_cast<uint32_t>(v);
    };
    Ars408Cluster c;
    c.cluster_id = code("id");
    c.dyn_prop = code("dyn_prop");
    c.ambig_state = code("ambig_state");
    c.invalid_state = code("invalid_state");
    c.is_quality_valid = code("is_quality_valid");
    c.pdh0 = code("pdh0");
    c.x_rms_m = ars408::QualityRmsFromCode(code("x_rms"));
    c.y_rms_m = ars408::QualityRmsFromCode(code("y_rms"));
    c.vx_rms_mps = ars408::QualityRmsFromCode(code("vx_rms"));
    c.vy_rms_mps = ars408::QualityRmsFromCode(code("vy_rms"));
    c.vx_mps = get("vx");
    c.vy_mps = get("vy");
    c.vx_comp_mps = get("vx_comp");
    c.vy_comp_mps = get("vy_comp");
    const RadarDetection d = Ars408Detection(get("x"), get("y"), get("z"), get("rcs"), c);
    scan.detections.push_back(d);
  }
  return scan;
}

RadarDetection Ars408Detection(double x_m, double y_m, double z_m, double rcs_dbsm, const Ars408Cluster& cluster) {
  RadarDetection d;
  d.range_m = std::sqrt(x_m * x_m + y_m * y_m + z_m * z_m);
  d.azimuth_rad = std::atan2(y_m, x_m);
  if (z_m != 0.0) d.elevation_rad = std::atan2(z_m, std::hypot(x_m, y_m));
  d.rcs_dbsm = rcs_dbsm;
  const double ground_range_m = std::hypot(x_m, y_m);
  if (ground_range_m > 0.0) d.range_rate_mps = (cluster.vx_mps * x_m + cluster.vy_mps * y_m) / ground_range_m;
  d.ars408 = cluster;
  return d;
}

StatusOr<RadarScan> ReadNuScenesRadarPcd(const std::string& path, const std::string& sensor_id) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound("cannot open radar PCD '" + path + "'");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return ParseNuScenesRadarPcd(buffer.str(), sensor_id, path);
}

}  // namespace fleetslam

#include "core/dataset/carmen_reader.h"

#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/common/math.h"

namespace fleetslam {
namespace {

constexpr int kMaxBeams = 4096;
constexpr double kDefaultMaxRangeM = 50.0;

std::vector<std::string> Tokens(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

// A finite number taking the whole token.
bool ParseNumber(const std::string& token, double* value) {
  if (token.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && std::isfinite(*value);
}

std::string BaseName(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  for (const char* suffix : {".gz", ".log", "-corrected"}) {
    const std::string s(suffix);
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) {
      name.resize(name.size() - s.size());
    }
  }
  return name;
}

Status ParseFlaser(const std::vector<std::string>& t, int line, CarmenScan* scan) {
  double n_value = 0.0;
  if (t.size() < 2 || !ParseNumber(t[1], &n_value) || n_value != std::floor(n_value) || n_value < 2 ||
      n_value > kMaxBeams) {
    return InvalidArgument("FLASER: the beam count must be an integer in [2, " + std::to_string(kMaxBeams) + "]");
  }
  const size_t n = static_cast<size_t>(n_value);
  // n ranges, x y theta, odom x y theta, ipc_time; host and logger_time are optional in practice.
  if (t.size() < 2 + n + 7) {
    return InvalidArgument("FLASER: " + std::to_string(n) + " beams need at least " + std::to_string(2 + n + 7) +
                           " fields, got " + std::to_string(t.size()));
  }
  scan->line = line;
  scan->ranges_m.resize(n);
  for (size_t i = 0; i < n; ++i) {
    if (!ParseNumber(t[2 + i], &scan->ranges_m[i]) || scan->ranges_m[i] < 0.0) {
      return InvalidArgument("FLASER: range " + std::to_string(i + 1) + " \"" + t[2 + i] +
                             "\" is not a non-negative number");
    }
  }
  double* pose[3] = {&scan->x_m, &scan->y_m, &scan->theta_rad};
  static const char* kPoseNames[3] = {"x", "y", "theta"};
  for (int k = 0; k < 3; ++k) {
    if (!ParseNumber(t[2 + n + k], pose[k])) {
      return InvalidArgument(std::string("FLASER: ") + kPoseNames[k] + " \"" + t[2 + n + k] + "\" is not a number");
    }
  }
  if (!ParseNumber(t[2 + n + 6], &scan->stamp_s)) {
    return InvalidArgument("FLASER: ipc_time \"" + t[2 + n + 6] + "\" is not a number");
  }
  scan->theta_rad = NormalizeAngle(scan->theta_rad);
  // See the header: 180 deg over n (even) or n - 1 (odd) intervals, starting at -90 deg.
  scan->angle_min_rad = -0.5 * kPi;
  scan->angle_increment_rad = kPi / static_cast<double>(n % 2 == 0 ? n : n - 1);
  return Status::Ok();
}

}  // namespace

StatusOr<CarmenLog> ParseCarmenLog(const std::string& text, const std::string& source) {
  CarmenLog log;
  log.name = BaseName(source);
  std::istringstream in(text);
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const std::vector<std::string> t = Tokens(line);
    if (t.empty() || t[0][0] == '#') continue;
    const std::string where = source + ":" + std::to_string(line_number);
    if (t[0] == "PARAM") {
      if (t.size() < 3) return InvalidArgument(where + ": PARAM: expected a name and a value");
      log.params[t[1]] = t[2];
    } else if (t[0] == "FLASER") {
      CarmenScan scan;
      if (const Status s = ParseFlaser(t, line_number, &scan); !s.ok()) return s.WithContext(where);
      log.scans.push_back(std::move(scan));
    } else {
      ++log.skipped_lines;
    }
  }
  if (log.scans.empty()) return InvalidArgument(source + ": no FLASER lines");
  const double max_range_m = CarmenMaxRangeM(log);
  if (!(max_range_m > 0.0 && max_range_m <= 1000.0)) {
    return InvalidArgument(source + ": PARAM robot_front_laser_max must be a number in (0, 1000]");
  }
  if (!std::isfinite(CarmenFrontLaserOffsetM(log)) || std::abs(CarmenFrontLaserOffsetM(log)) > 10.0) {
    return InvalidArgument(source + ": PARAM robot_frontlaser_offset must be a number within 10 m");
  }
  return log;
}

StatusOr<CarmenLog> ReadCarmenLog(const std::string& path) {
  gzFile file = gzopen(path.c_str(), "rb");
  if (file == nullptr) return NotFound("cannot open " + path);
  std::string text;
  char buffer[1 << 16];
  int n = 0;
  while ((n = gzread(file, buffer, sizeof(buffer))) > 0) text.append(buffer, static_cast<size_t>(n));
  int error = Z_OK;
  const char* message = gzerror(file, &error);
  const bool failed = n < 0 || error != Z_OK;  // Z_BUF_ERROR: truncated file
  const std::string what = failed ? std::string(message) : std::string();
  gzclose(file);
  if (failed) return InvalidArgument(path + ": cannot decompress: " + what);
  return ParseCarmenLog(text, path);
}

double CarmenMaxRangeM(const CarmenLog& log) {
  const auto it = log.params.find("robot_front_laser_max");
  double v = kDefaultMaxRangeM;
  if (it != log.params.end() && !ParseNumber(it->second, &v)) return -1.0;
  return v;
}

double CarmenFrontLaserOffsetM(const CarmenLog& log) {
  const auto it = log.params.find("robot_frontlaser_offset");
  double v = 0.0;
  if (it != log.params.end() && !ParseNumber(it->second, &v)) return NAN;
  return v;
}

}  // namespace fleetslam

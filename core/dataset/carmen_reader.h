// CARMEN text logs (Radish "corrected" laser logs, gzip or plain): the front laser's scans with the pose
// each was taken at. Lines used:
//   FLASER n r_1 .. r_n x y theta odom_x odom_y odom_theta ipc_time host logger_time
//   PARAM name value [ipc_time host logger_time]   (robot_front_laser_max, robot_frontlaser_offset)
// Everything else (ODOM, NEFF, SYNC, RLASER, comments, ...) is skipped. In the corrected logs x y theta are
// the published SLAM-corrected poses (world frame of the log, metres, rad): they are the reference.
// Beam geometry (old FLASER messages carry none): 180 deg field of view, first beam at -90 deg, increment
// 180 deg / n for even n (180 beams: 1 deg) and 180 deg / (n - 1) for odd n (361 beams: 0.5 deg, -90..+90).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace fleetslam {

struct CarmenScan {
  int line = 0;                  // 1-based line in the log, for messages
  double stamp_s = 0.0;          // ipc_time, as written
  std::vector<double> ranges_m;  // every beam, including "no return" readings at the sensor's maximum
  double angle_min_rad = 0.0;    // first beam, laser frame (x forward, y left)
  double angle_increment_rad = 0.0;
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;  // reference pose of the robot, log world frame
};

struct CarmenLog {
  std::string name;                           // file name without directory and ".log[.gz]", "-corrected"
  std::map<std::string, std::string> params;  // PARAM name -> value
  std::vector<CarmenScan> scans;              // in file order
  int skipped_lines = 0;                      // lines of other message types
};

// Parses log text; `source` names it in errors ("intel.log:17: FLASER: expected 180 ranges, got 12").
StatusOr<CarmenLog> ParseCarmenLog(const std::string& text, const std::string& source);
// Reads a gzip-compressed or plain log file (zlib reads both) and parses it.
StatusOr<CarmenLog> ReadCarmenLog(const std::string& path);

// Readings at or above this are "no return": PARAM robot_front_laser_max when given, else 50 m (the
// clipping value of the Radish logs: aces reports 50 for no return, intel and csail 81.8-81.9).
double CarmenMaxRangeM(const CarmenLog& log);
// PARAM robot_frontlaser_offset (metres forward of the robot origin), else 0.
double CarmenFrontLaserOffsetM(const CarmenLog& log);

}  // namespace fleetslam

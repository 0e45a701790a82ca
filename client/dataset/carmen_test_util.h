// A synthetic CARMEN log for the converter's tests: `scans` FLASER scans of six beams, 3 s apart from 100 s, of a
// robot driving a gentle S (0.4 m per scan along x, y and heading swinging slowly).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "core/dataset/carmen_reader.h"

namespace fleetslam {

inline CarmenLog SyntheticCarmenLog(int scans, const std::string& name = "fleet-corrected.log.gz") {
  std::string text = "PARAM robot_frontlaser_offset 0.1 nohost 0\n";
  for (int i = 0; i < scans; ++i) {
    const double x = 0.4 * i, y = 0.5 * std::sin(0.2 * i), theta = 0.1 * std::cos(0.2 * i);
    const double stamp = 100.0 + 3.0 * i;
    char line[256];
    std::snprintf(line, sizeof(line), "FLASER 6 1 2 3 4 5 6 %.6f %.6f %.6f %.6f %.6f %.6f %.3f h %.3f\n", x, y, theta,
                  x, y, theta, stamp, stamp);
    text += line;
  }
  StatusOr<CarmenLog> log = ParseCarmenLog(text, name);
  EXPECT_TRUE(log.ok()) << log.status().message();
  return *log;
}

}  // namespace fleetslam

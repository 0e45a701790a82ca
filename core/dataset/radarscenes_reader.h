// A RadarScenes sequence (Schumann et al. 2021) in the CSV layout of the `radarscenes` extract
// (../shared/data/MANIFEST.md), as a RecordedDrive:
//
//   radarK/N.csv                    scan N of radar K (N = 1, 2, ...): range,azimuth,vr,rcs,vr_comp,x_cc,y_cc,
//                                   x_seq,y_seq,label_id
//   radarK/timestamp_and_odom.csv   row N: timestamp_rad,timestamp_odom,x_loc,y_loc,yaw_loc,vx_ego,yaw_rate_ego
//
// Radars 1-4 become sensors "radar1".."radar4", generic radars with range rate, mounted as RadarScenes
// publishes (kRadarScenesMounts; no height is given: z = 0). A scan's rows become detections from range,
// azimuth, vr (the range rate: positive receding, as the API's) and rcs; vr_comp and the positions (x_cc, x_seq:
// the latter computed with the reference pose) are not used. label_id is kept per detection as the truth of the
// static / dynamic split (0-10 moving road users, 11 static).
// Odometry inputs, from the car's own odometry (vx_ego, yaw_rate_ego) at its stamps (timestamp_odom, each
// stamp once): WheelSpeed{vx_ego}, and an Imu carrying yaw_rate_ego. The extract has no accelerometer, so the
// Imu's acceleration is the kinematic one the odometry implies: dv/dt (central difference over +-5 samples,
// about +-0.1 s) forward and v * yaw rate lateral, gravity-free (z = 0). The reference pose
// (x_loc, y_loc, yaw_loc at timestamp_odom) is ground truth, never a message.
#pragma once

#include <array>
#include <string>

#include "core/common/status.h"
#include "core/dataset/recorded_drive.h"

namespace fleetslam {

struct RadarScenesMount {
  double x_m, y_m, yaw_rad;  // in the car frame: rear axle centre, x forward, y left
};
inline constexpr std::array<RadarScenesMount, 4> kRadarScenesMounts = {
    {{3.663, -0.873, -1.48418552}, {3.86, -0.70, -0.436185662}, {3.86, 0.70, 0.436}, {3.663, 0.873, 1.484}}};
inline constexpr int32_t kRadarScenesStaticLabel = 11;

// Reads the sequence directory `sequence_dir` (its name is the sequence's). INVALID_ARGUMENT / NOT_FOUND naming
// the file, line and column of anything missing or malformed, or a scan count that does not match the stamps.
StatusOr<RecordedDrive> ReadRadarScenes(const std::string& sequence_dir);

}  // namespace fleetslam

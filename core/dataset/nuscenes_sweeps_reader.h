// nuScenes scenes with every radar sweep and the CAN bus expansion, in the CSV layout of the
// `nuscenes-radar-sweeps` extract (../shared/data/MANIFEST.md), as a RecordedDrive:
//
//   radar/<name>/N.csv             one sweep of radar <name> (N = 1, 2, ...): x,y,vx,vy,vx_comp,vy_comp,x_rms,
//                                  y_rms,vx_rms,vy_rms,rcs,pdh0,dyn_prop,ambig_state,valid_state
//   radar/<name>/time_stamps_sec.csv  the stamp of sweep N on row N (s from the scene start)
//   radar/<name>_calib_extrinsic.csv  Tx,Ty,Tz,q1..q4: the radar in the ego (rear-axle) frame, quaternion w,x,y,z
//   can/zoe_veh_signal.csv         wheel speeds (rpm) ...;  can/imu_signal.csv: ax,ay,az, rot_rate_x,y,z
//   can/gt_pose.csv                the localisation pose at 50 Hz: the reference, never a message
//
// Radars: front, left, right, rear_left, rear_right become the nuScenes channels RADAR_FRONT,
// RADAR_FRONT_LEFT, RADAR_FRONT_RIGHT, RADAR_BACK_LEFT, RADAR_BACK_RIGHT with NuScenesRadarMount's model
// settings. A sweep's rows become detections as the PCD reader makes them (nuscenes_pcd.h: range rate =
// (vx, vy) on the line of sight); the rms columns are already in metres and m/s, valid_state is the ARS 408
// invalid_state code, and the extract has no cluster id (the row index is used) and no is_quality_valid (0).
// Odometry inputs: WheelSpeed from the mean of the two rear wheels (the Zoe's rear wheels are not driven, and
// the rear axle is the vehicle frame's origin), rpm * 2 pi * 0.305 m / 60 (the wheel radius nuScenes' CAN bus
// documentation gives); Imu from imu_signal (acceleration and rates in the vehicle frame: the extract gives no
// IMU mounting). gt_pose's velocities and rates are ground truth and are not used.
#pragma once

#include <string>

#include "core/common/status.h"
#include "core/dataset/recorded_drive.h"

namespace fleetslam {

inline constexpr double kNuScenesWheelRadiusM = 0.305;

// Reads the scene directory `scene_dir` (its name is the scene's). INVALID_ARGUMENT / NOT_FOUND naming the
// file, line and column of anything missing or malformed, or a sweep count that does not match the stamps.
StatusOr<RecordedDrive> ReadNuScenesSweeps(const std::string& scene_dir);

}  // namespace fleetslam

// Test support (header-only, tests only): tiny nuScenes-sweeps and RadarScenes extracts written to disk in
// the layouts of ../shared/data/MANIFEST.md, for the readers' tests.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace fleetslam {
namespace testing {

inline void WriteText(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

// Five radars with two sweeps each (the front radar's first sweep holds two detections, every other one),
// wheel speeds of 300 rpm, an IMU turning at 0.1 rad/s, and three reference poses.
inline void WriteNuScenesSweepsScene(const std::filesystem::path& dir) {
  const char* radars[] = {"front", "left", "right", "rear_left", "rear_right"};
  const std::string header =
      "x,y,vx,vy,vx_comp,vy_comp,x_rms,y_rms,vx_rms,vy_rms,rcs,pdh0,dyn_prop,ambig_state,valid_state\n";
  for (int r = 0; r < 5; ++r) {
    const std::filesystem::path radar = dir / "radar" / radars[r];
    WriteText(radar / "time_stamps_sec.csv",
              "timestamp_sec\n" + std::to_string(0.02 + 0.01 * r) + "\n" + std::to_string(0.095 + 0.01 * r) + "\n");
    WriteText(dir / "radar" / (std::string(radars[r]) + "_calib_extrinsic.csv"),
              "Tx,Ty,Tz,q1,q2,q3,q4\n" + std::to_string(r) + ",0.5,0.5,1,0,0,0\n");
    std::string first = header + "10.0,0.0,-4.0,0.0,0.1,0.0,0.616,0.371,0.288,0.011,5.0,1.0,1.0,3.0,0.0\n";
    if (r == 0) first += "0.0,20.0,0.0,-2.0,0.0,0.0,0.616,0.616,0.288,0.011,-3.5,1.0,0.0,3.0,9.0\n";
    WriteText(radar / "1.csv", first);
    WriteText(radar / "2.csv", header + "5.0,5.0,-1.0,-1.0,0.0,0.0,0.616,0.616,0.288,0.011,0.0,1.0,1.0,3.0,0.0\n");
  }
  WriteText(dir / "can" / "zoe_veh_signal.csv",
            "timestamp_sec,FL_wheel_speed,FR_wheel_speed,RR_wheel_speed,RL_wheel_speed,steering_angle,odom_speed,"
            "odom,ax,ay\n0.01,310,310,300,300,2.7,32,124,0,0\n0.05,310,310,300,300,2.7,32,124,0,0\n");
  WriteText(dir / "can" / "imu_signal.csv",
            "timestamp_sec,ax,ay,az,rot_rate_x,rot_rate_y,rot_rate_z,q1,q2,q3,q4\n"
            "0.012,0.5,0.1,9.8,0.0,0.01,0.1,1,0,0,0\n");
  WriteText(dir / "can" / "gt_pose.csv",
            "timestamp_sec,px,py,pz,q1,q2,q3,q4,vx,vy,vz,ax,ay,az,rot_rate_x,rot_rate_y,rot_rate_z\n"
            "0.0,100,200,0,1,0,0,0,9,0,0,0,0,0,0,0,0\n0.1,101,200,0,1,0,0,0,9,0,0,0,0,0,0,0,0\n"
            "0.2,102,200,0,1,0,0,0,9,0,0,0,0,0,0,0,0\n");
}

// Four radars with two scans each; every scan has a static detection, radar 2's first a moving one (label 0);
// odometry at 0.0 and 0.08 s (20 m/s, 0.01 rad/s), the reference moving along +x.
inline void WriteRadarScenesSequence(const std::filesystem::path& dir) {
  const std::string header = "range,azimuth,vr,rcs,vr_comp,x_cc,y_cc,x_seq,y_seq,label_id\n";
  for (int k = 1; k <= 4; ++k) {
    const std::filesystem::path radar = dir / ("radar" + std::to_string(k));
    const std::string t0 = std::to_string(0.004 + 0.01 * k), t1 = std::to_string(0.079 + 0.01 * k);
    WriteText(radar / "timestamp_and_odom.csv",
              "timestamp_rad,timestamp_odom,x_loc,y_loc,yaw_loc,vx_ego,yaw_rate_ego\n" + t0 +
                  ",0.0,1555.0,540.9,-0.174,20.6,0.01\n" + t1 + ",0.08,1556.6,540.6,-0.173,20.65,0.01\n");
    std::string first = header + "14.68,-0.7956,13.398,-22.2,-0.075,-5.89,-12.02,1547.2,530.1,11.0\n";
    if (k == 2) first += "30.0,0.1,-3.0,5.0,2.5,30,0,1585,541,0.0\n";
    WriteText(radar / "1.csv", first);
    WriteText(radar / "2.csv", header + "7.5,-0.674,11.68,-21.7,0.2,-0.5,-7.1,1553.4,533.9,11.0\n");
  }
}

}  // namespace testing
}  // namespace fleetslam

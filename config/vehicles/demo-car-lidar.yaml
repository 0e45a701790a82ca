# The demo car (demo-car.yaml's radars) with seed 001 section 3.4's tilted-down planar lidar on a roof bar at
# the front, whose clouds become synthetic 2D scans (docs/synthetic-scans.md). The simulator's lidar=1 adds
# this sensor (tools/sim/default_rig.cc; a test keeps them equal).
vehicle_id: demo-car-lidar
map_id: default
gnss_antenna_vehicle_m: [1.2, 0.0, 1.6]
radars:
  - sensor_id: front
    model: continental_ars408
    T_vehicle_sensor: {x_m: 3.7, y_m: 0.0, z_m: 0.5, yaw_rad: 0.0}
    azimuth_fov_rad: 1.047     # +-30 deg (far scan)
    min_range_m: 0.2
    max_range_m: 120
    cycle_time_s: 0.072
    range_rms_m: 0.25
    azimuth_rms_rad: 0.005
    range_rate_rms_mps: 0.1
  - sensor_id: front_left
    model: delphi_srr
    T_vehicle_sensor: {x_m: 3.5, y_m: 0.8, z_m: 0.5, yaw_rad: 0.785}
    azimuth_fov_rad: 2.6
    min_range_m: 0.5
    max_range_m: 60
    cycle_time_s: 0.05
    range_rms_m: 0.2
    azimuth_rms_rad: 0.01
    range_rate_rms_mps: 0.15
  - sensor_id: front_right
    model: delphi_srr
    T_vehicle_sensor: {x_m: 3.5, y_m: -0.8, z_m: 0.5, yaw_rad: -0.785}
    azimuth_fov_rad: 2.6
    min_range_m: 0.5
    max_range_m: 60
    cycle_time_s: 0.05
    range_rms_m: 0.2
    azimuth_rms_rad: 0.01
    range_rate_rms_mps: 0.15
  - sensor_id: rear_left
    model: delphi_srr
    T_vehicle_sensor: {x_m: -0.8, y_m: 0.8, z_m: 0.5, yaw_rad: 2.356}
    azimuth_fov_rad: 2.6
    min_range_m: 0.5
    max_range_m: 60
    cycle_time_s: 0.05
    range_rms_m: 0.2
    azimuth_rms_rad: 0.01
    range_rate_rms_mps: 0.15
  - sensor_id: rear_right
    model: delphi_srr
    T_vehicle_sensor: {x_m: -0.8, y_m: -0.8, z_m: 0.5, yaw_rad: -2.356}
    azimuth_fov_rad: 2.6
    min_range_m: 0.5
    max_range_m: 60
    cycle_time_s: 0.05
    range_rms_m: 0.2
    azimuth_rms_rad: 0.01
    range_rate_rms_mps: 0.15
point_clouds:
  - sensor_id: tilted
    T_vehicle_sensor: {x_m: 3.4, y_m: 0.0, z_m: 1.9, roll_rad: 0.0, pitch_rad: 0.35, yaw_rad: 0.0}
    max_range_m: 40
    synthetic_scan:
      window_scans: 20         # w: about 8 m of road at 10 m/s and 25 Hz
      insert_distance_m: 0.1   # beta
      normal_radius_m: 0.6     # sweeps lie 0.4 m apart at 10 m/s: the radius reaches the next one
      max_abs_normal_z: 0.5    # seed 001 section 3.2.2
      min_height_m: 0.3
      max_height_m: 4.0
      max_range_m: 40
      angle_bins: 0            # 0: every vertical point; N: nearest point of N equal azimuth bins
      range_sigma_m: 0.1

# A passenger car with one long-range front radar (Continental ARS 408-21 like) and four short-range corner
# radars (Delphi SRR like), as in seed 003's rig. The simulator's demo drive uses this rig.
vehicle_id: demo-car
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

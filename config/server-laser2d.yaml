# fleetslam-server for 2D laser scanners instead of radar: RADAR_MODEL_GENERIC_RANGE mounts with centimetre
# range noise, such as the CARMEN logs of docs/datasets.md (`fleetslam run LOG --config config/server-laser2d.yaml`).
# Every key not given here keeps the default documented in config/server.yaml.
engine:
  local_slam:
    # Laser points are centimetre-accurate: a finer local map with less blur than radar's 0.2 m / 0.3 m ...
    resolution_m: 0.1
    smoothing_sigma_m: 0.1
    # ... and scan matches held closer to the EKF's guess (per m, per rad; radar: 0.1).
    translation_weight: 1.0
    rotation_weight: 1.0

# fleetslam-server configuration. Every key is optional: an absent key takes the default shown here.
# Unknown keys are errors (with file, key and line), so a typo never silently falls back to a default.
# Units are in the key names.

server:
  # HOST:PORT to listen on. Port 0 picks a free port; --listen on the command line overrides this, and
  # --ready-file reports the bound address.
  listen: 127.0.0.1:50051
  # Transport security (docs/security.md). The server starts only with TLS (cert_file and key_file, PEM) or
  # with insecure: true (plain text, logged as a warning); this file says neither, so give one on the command
  # line: --tls-cert F --tls-key F [--tls-client-ca F], or --insecure. client_ca_file: mutual TLS, every client
  # must present a certificate signed by that CA. scripts/dev-certs.sh DIR writes a CA and certificates for
  # 127.0.0.1 and localhost for tests and the demo.
  tls:
    cert_file: ""
    key_file: ""
    client_ca_file: ""
  insecure: false
  # Principals, roles, scopes and SHA-256 hashes of their bearer tokens (`fleetslam token add --file F ...`;
  # --tokens overrides it; SIGHUP reloads it). Required with TLS. Empty: every caller is the operator, which
  # only insecure: true allows.
  tokens_file: ""
  # The Ingest stream acknowledges at least every N accepted messages (and on every rejection).
  ack_every: 32
  # ... and, when a message arrives, if the oldest message not yet acknowledged was read this long ago
  # (milliseconds; 0: by count only). At real time a car sends a message every few ms, so its acks come about
  # this often instead of every 32 messages (~130 ms); at full speed ack_every comes first.
  ack_interval_ms: 10
  # Largest gRPC message the server accepts, bytes. Larger messages are answered RESOURCE_EXHAUSTED.
  max_message_bytes: 67108864
  # Upper bound on the number of unary RPCs served concurrently (gRPC sync server threads). The streams, Ingest
  # and Subscribe, hold no thread (callback API): server.limits bounds them.
  grpc_threads: 16
  # On SIGTERM / SIGINT: how long to wait for in-flight RPCs and queued processing before exiting.
  shutdown_grace_s: 30
  # How long the final Ingest ack and FinishTrajectory wait for a vehicle's queue to be processed.
  processing_timeout_ms: 120000
  # Updates buffered per Subscribe stream; a slower subscriber loses the oldest (and is told how many).
  subscriber_queue: 256
  # trace | debug | info | warn | error
  log_level: info
  # text: spdlog's lines ("[2026-12-22 10:44:24.123] [fleetslam-server] [info] ..."); json: one JSON object per
  # line, {"time": ISO 8601 UTC, "level", "logger", "message", "thread"}, for log shippers (docs/operations.md).
  log_format: text
  # Directory of saved states (SaveState / LoadState paths are relative to it; created on the first save).
  # Relative to the working directory: /var/lib/fleetslam/state in the container.
  state_dir: state
  # On SIGTERM / SIGINT, once every accepted message is processed, save the state to this file (relative to
  # state_dir; load it with --load-state at the next start). Empty: nothing is saved.
  save_state_on_shutdown: ""
  # Durable ingest (docs/durability.md). `log`: every accepted message, registration and finished trajectory
  # is committed to the store (SQLite, WAL, synchronous=FULL) before it is acknowledged
  # (IngestAck.last_stored_seq), and a restart recovers from it. `none`: acknowledged data lives in memory only
  # until a SaveState (GetStatus says so).
  durability: log
  # The store's file, relative to state_dir (a damaged file is moved aside as FILE.damaged-<unix ms>).
  store_file: fleetslam.db
  # Size limit of the store, MB (ingest answers RESOURCE_EXHAUSTED beyond it, before the disk fills); 0 = none.
  store_max_mb: 0
  # How often maps whose every vehicle has finished are checkpointed, which truncates their log.
  checkpoint_interval_s: 60
  # How long an acknowledgement waits for its commit before it is sent with what is durable so far.
  commit_wait_ms: 1000
  # Prometheus metrics (docs/operations.md lists them) on http://HOST:PORT/metrics; --metrics-listen overrides
  # this. Plain HTTP without authentication: bind it to loopback or a private network (docs/security.md).
  # Empty: no metrics endpoint.
  # metrics_listen: 127.0.0.1:9464
  # HTTP/2 keepalive: a connection silent for keepalive_time_s is pinged and dropped when no answer comes within
  # keepalive_timeout_s (a vanished vehicle's stream ends instead of holding its place); a connection with no
  # call for max_connection_idle_s is closed (clients reconnect by themselves); 0 = never.
  keepalive_time_s: 60
  keepalive_timeout_s: 20
  max_connection_idle_s: 600
  # What one caller may take (docs/security.md "Limits"). The caller is the principal of its token or
  # certificate; without a tokens file every caller is the one operator "anonymous". Exceeding a limit ends the
  # stream with RESOURCE_EXHAUSTED naming it; the client resumes after its last acknowledged seq.
  limits:
    # Ingest streams open at once, all callers together, and of one principal.
    max_streams: 1000
    max_streams_per_principal: 256
    # Sensor messages per second of one principal (a token bucket holding one second's worth); 0 = no limit.
    # An urban-loop car with four radars, IMU, wheel speed and GNSS sends about 245/s; a full-speed replay of one
    # car stayed under 2,000/s on 2 cores (docs/security.md "Limits").
    max_messages_per_s_per_principal: 50000

engine:
  # Worker threads processing vehicles' data; each vehicle is processed by one worker at a time, in order.
  worker_threads: 2
  # Accepted but unprocessed messages buffered per vehicle. When full, Ingest stops reading (gRPC flow
  # control slows the client) for up to enqueue_timeout_ms, then ends the stream with RESOURCE_EXHAUSTED.
  queue_capacity_per_vehicle: 2048
  enqueue_timeout_ms: 10000
  # Messages one worker task processes before letting other vehicles run.
  max_batch_per_task: 64

  limits:
    # Messages above these sizes are rejected with INVALID_ARGUMENT.
    max_detections_per_scan: 4096
    max_points_per_cloud: 2000000
    # Slack on the mount's field of view and range when validating detections.
    fov_tolerance_rad: 0.02
    range_tolerance_m: 0.5
    # How far a message's seq may jump ahead of the vehicle's last accepted seq (0 before its first message).
    # Further is rejected (INVALID_ARGUMENT naming this key) and the stream goes on: without it one message with
    # seq 2^64-1 would make every later message of the vehicle a duplicate. 0: no limit.
    max_seq_gap: 1000000
    # How far a message's stamp may lie ahead of the server's clock, seconds. Further is rejected: no sensor
    # measures the future, and one message stamped in 2262 would make every later message of its sensor go back
    # in time. Recorded logs are in the past and pass. 0: no limit.
    max_future_stamp_s: 3600
    # Registrations beyond these answer RESOURCE_EXHAUSTED naming the key (restored states are not refused).
    max_vehicles: 10000
    max_maps: 1000

  grid:
    # Occupancy grid cell size, metres, and tile edge in cells (memory is allocated per tile).
    resolution_m: 0.2
    tile_size_cells: 128
    # Log-odds clamping (seed 003 section 4.2.1: cells must stay able to change).
    min_log_odds: -4.0
    max_log_odds: 4.0

  insertion:
    # Ray-tracing sensor model with range uncertainty (seed 003 section 4.2.1).
    p_hit: 0.70          # peak occupancy probability at the detected range
    p_free: 0.45         # probability given to cells the ray passed through (< 0.5)
    min_range_sigma_m: 0.2
    max_free_ray_m: 80.0 # free space is traced at most this far back from a detection
    # A ray stops clearing at a cell already occupied with at least this probability (0 = never): what lies
    # behind a confident wall is not free because a ghost or a return through a gap was seen beyond it.
    stop_free_at_probability: 0.0

  map_query:
    # Largest map answer, in cells; larger requests get RESOURCE_EXHAUSTED (ask for a coarser resolution).
    max_cells: 67108864

  frontend:
    # Radar front end (core/radar/radar_frontend.h; seed 000 section 3.1, seed 003 sections 3.1 and 4.4).
    # Scans of different radars within this span of a cycle's first scan are one cycle (ARS 408: ~72 ms,
    # SRR: 50-75 ms); a second scan of a radar already in the cycle closes it as well.
    max_cycle_span_s: 0.08
    # Fuse the Doppler yaw rate beside a gyro only on rigs whose radars spread at least this far along the
    # car (max - min mount x): the fit sees yaw rate through the radars' velocity differences, so a few cm/s
    # of calibration error become e / spread of yaw-rate bias, which the EKF would learn as gyro bias.
    doppler_yaw_rate_min_radar_spread_m: 1.0
    # doppler: static = inliers of the cycle's Doppler ego-velocity fit; odometry: seed 000 eq. 1 with the
    # EKF's velocity and yaw rate and odometry_dynamic_threshold_mps.
    static_dynamic_split: doppler
    odometry_dynamic_threshold_mps: 0.5
    # While wheel speed is fused, a Doppler fit further than these from the EKF's motion is refused (a large
    # mover won the consensus in a sparse scene) and the cycle is labelled with the EKF's motion instead.
    max_prior_velocity_error_mps: 1.5
    max_prior_yaw_rate_error_radps: 0.15
    # Map the detections that cannot be labelled (no range rate, or no ego motion in that cycle).
    insert_unclassified: true
    # Fuse each cycle's Doppler ego-velocity (with its covariance) into the EKF.
    fuse_radar_ego_velocity: true
    # Range-rate sigma when neither the detection nor its mount gives one.
    default_range_rate_stddev_mps: 0.1
    # Move every detection to the cycle time with the cycle's ego motion (radars are not synchronous).
    compensate_scan_times: true
    filter:
      # ARS 408: highest false-alarm probability code (pdh0) kept; 7 keeps all. The ambiguity and invalid
      # states kept are seed 000's (core/radar/ars408.h lists the codes).
      ars408_max_pdh0: 7
      # Double bounces (seed 003 section 3.1.1): a ghost at n x a true range (n = 2..max), same bearing.
      double_bounce_max_multiple: 3
      double_bounce_range_tolerance_m: 0.4
      double_bounce_azimuth_tolerance_rad: 0.03
      double_bounce_range_rate_tolerance_mps: 0.4
      # Plausibility: |range rate| above max_ego + max_target is impossible; after the ego-velocity fit a
      # range rate further than max_target from the static prediction is interference.
      max_ego_speed_mps: 70.0
      max_target_speed_mps: 50.0
    ego_velocity:
      # Consensus scoring: msac | ransac, then least squares on the inliers.
      scoring: msac
      # With one radar (or when the full model is not observable) assume no side slip at the rear axle.
      fall_back_to_no_side_slip: true
      # Residual up to which a detection supports a hypothesis; floor of the static threshold.
      inlier_threshold_mps: 0.3
      # Static threshold = clamp(sigmas x robust residual scale, inlier_threshold, max_static_threshold).
      static_threshold_sigmas: 3.0
      max_static_threshold_mps: 1.0
      max_iterations: 200
      confidence: 0.999
      min_inliers: 8
      min_inlier_fraction: 0.25
      refinement_passes: 2
      # Added to the covariance: mount calibration, radar time offsets, constant velocity over the cycle.
      systematic_velocity_stddev_mps: 0.05
      systematic_yaw_rate_stddev_radps: 0.01
      # Estimates less certain than this are reported as not observable.
      max_velocity_stddev_mps: 0.5
      max_yaw_rate_stddev_radps: 0.05
    dbscan:
      # Seed 000 Algorithm 1 on a KD-tree: neighbourhood radius and neighbours needed (without the point).
      epsilon_m: 2.0
      min_neighbours: 1
    tracker:
      # Constant-velocity tracks of the clusters (stable object ids).
      initial_velocity_stddev_mps: 10.0
      acceleration_stddev_mps2: 3.0
      position_stddev_m: 0.8
      gate_chi2: 9.21
      max_coast_s: 1.5
      # Static-looking detections inside the box of a track moving faster than track_min_speed_mps (largest
      # measured extent + margins) are labelled dynamic: a car passing beside the vehicle has a static
      # object's range rate there (line of sight perpendicular to its motion) and would be mapped.
      static_in_tracks_is_dynamic: true
      track_min_speed_mps: 2.0
      track_margin_along_m: 1.0
      track_margin_across_m: 0.5

  ekf:
    # 12-state CTRA EKF (core/ekf/ctra_ekf.h; seed 003 section 4.3, Table 4.1). Measurement noise (1 sigma):
    wheel_speed_stddev_mps: 0.1
    # No-side-slip pseudo-measurement with each wheel speed (vehicle origin on the rear axle); 0 turns it off.
    zero_lateral_speed_stddev_mps: 0.1
    imu_accel_stddev_mps2: 0.3
    imu_gyro_stddev_radps: 0.005
    gnss_default_stddev_m: 3.0
    # Multiplies the front end's ego-velocity covariance.
    radar_covariance_scale: 1.0
    # Innovation gating at the 99.9 % chi-square quantile; after max_consecutive_gated rejections of one
    # sensor the next message is applied ungated with the covariance inflated (0: never).
    gate_innovations: true
    max_consecutive_gated: 20
    # Whether wheel speed, IMU and radar ego-velocity may correct x, y and heading through the filter's
    # cross-covariance. false: the pose is the integral of the filtered motion (no retroactive jumps).
    velocity_corrects_pose: false
    # Messages up to replay_window_s older than the newest are inserted in time order and the later ones
    # re-filtered; older ones are refused (counted). history_s: how far back relative motion reaches.
    replay_window_s: 1.0
    history_s: 10.0
    max_predict_step_s: 0.01
    max_extrapolation_s: 0.5
    process_noise:
      jerk_x_mps3: 2.0
      jerk_y_mps3: 2.0
      yaw_acceleration_radps2: 0.5
      accel_bias_mps2_per_sqrt_s: 0.002
      yaw_rate_bias_radps_per_sqrt_s: 0.0001
      yaw_rate_gain_per_sqrt_s: 0.0001
      position_m_per_sqrt_s: 0.02
      heading_rad_per_sqrt_s: 0.001
      velocity_mps_per_sqrt_s: 0.05

  world_alignment:
    # Places each vehicle's odometry frame in the map's world frame from its GNSS fixes (core/engine/
    # gnss_alignment.h): once min_fixes usable fixes span min_baseline_m, a weighted rigid fit, then frozen.
    # Until then the vehicle's map insertions are held back. No fix within max_first_fix_wait_s, or no
    # acceptable fit within max_wait_s: the vehicle maps in its odometry frame (its first pose at the origin).
    enabled: true
    min_fixes: 5
    min_baseline_m: 80.0
    max_fix_stddev_m: 10.0
    max_wait_s: 60.0
    max_first_fix_wait_s: 10.0
    max_rms_residual_m: 10.0

  local_slam:
    # Local scan matching (core/engine/local_slam.h; seed 003 section 4.5, continuous form): the static
    # detections of cycles_per_scan radar cycles, matched by the Ceres matcher against the vehicle's own map
    # (resolution_m, blurred by smoothing_sigma_m) from the EKF's guess; an accepted match corrects the
    # odometry. Points beyond max_range_m are mapped but not matched. A match is accepted when its mean
    # probability reaches min_mean_probability and it moves the guess by at most max_correction_m / _rad.
    # translation_weight / rotation_weight pull the match towards the guess (per m, per rad).
    enabled: true
    cycles_per_scan: 5
    min_points: 40
    max_range_m: 60.0
    resolution_m: 0.2
    smoothing_sigma_m: 0.3
    min_mean_probability: 0.35
    max_correction_m: 1.0
    max_correction_rad: 0.05
    # Submaps (core/mapping/submap_2d.h): each receives this many scans (even) and a new one starts every
    # half, so two are active; the older one is the matching target, finished ones are loop-closure targets.
    scans_per_submap: 40
    translation_weight: 0.1
    rotation_weight: 0.1
    # A matched scan's insertion into the other active submap: the match's covariance times this in the pose
    # graph; 0: the weak unmatched-insertion factor (core/engine/local_slam.h says why neither extreme is right).
    other_insertion_covariance_scale: 0.0
    # Recovery when a match is refused: a correlative search +-recovery_linear_window_m and +-(the angular
    # window + the seconds since the last accepted match x the rate, at most the max) around the guess, then
    # Ceres from its best pose, when the rate x the time exceeds max_correction_rad (core/engine/local_slam.h).
    # Rate 0: no recovery.
    recovery_linear_window_m: 0.0
    recovery_angular_window_rad: 0.0
    recovery_angular_window_rad_per_s: 0.0
    recovery_max_angular_window_rad: 3.141592653589793

  pose_graph:
    # Each vehicle's pose graph (core/engine/trajectory_graph.h; Ceres SPARSE_NORMAL_CHOLESKY on SuiteSparse):
    # trajectory nodes (one per local-SLAM scan) and submap origins, with EKF relative-motion, scan-match,
    # GNSS-prior and loop-closure factors. Needs local_slam.enabled. false: poses stay the EKF's corrected by
    # local scan matching, and RunFinalOptimization / ExportPoseGraph answer FAILED_PRECONDITION.
    enabled: true
    # An incremental solve (warm start, incremental_max_iterations) after this many new nodes;
    # RunFinalOptimization solves to convergence (full_max_iterations).
    optimize_every_n_nodes: 20
    incremental_max_iterations: 5
    full_max_iterations: 200
    # After a solve the map's grid is reassembled from the submaps at the solution, at most this often
    # (seconds of data; always after RunFinalOptimization). Between assemblies new scans are inserted directly.
    map_rebuild_interval_s: 10.0
    # ... and at most this share of the wall-clock time (an assembly waits its own duration / this fraction
    # after the previous one). Final results do not depend on it: RunFinalOptimization always reassembles.
    map_rebuild_max_busy_fraction: 0.1
    # Floors added to the variances of the EKF's relative motion and of scan matches (m, rad).
    odometry_added_sigma_m: 0.01
    odometry_added_sigma_rad: 0.002
    scan_match_added_sigma_m: 0.02
    scan_match_added_sigma_rad: 0.002
    # Localization sessions: floors on matches to the map's submaps, which carry the map's own placement error.
    map_match_added_sigma_m: 0.1
    map_match_added_sigma_rad: 0.01
    # A scan that was not matched still ties its submaps to its node, this loosely (m, rad).
    unmatched_insertion_sigma_m: 1.0
    unmatched_insertion_sigma_rad: 0.1
    # GNSS fixes as robust (Huber) position priors of the antenna at the next node.
    gnss_priors: true
    # Loop closure: every loop_closure_every_n_nodes-th node is searched (branch and bound within the linear
    # and angular windows) against the nearest finished submaps whose centre lies within loop_search_radius_m;
    # matches scoring below loop_min_score are dropped, and a closure enters the graph (robust Cauchy loss)
    # only with loop_min_consistent mutually consistent closures to the same submap.
    loop_closure: true
    loop_closure_every_n_nodes: 5
    # ... against at most this many of the nearest candidate submaps.
    max_loop_candidates_per_node: 2
    loop_search_radius_m: 15.0
    loop_linear_search_window_m: 7.0
    loop_angular_search_window_rad: 0.5235987755982988
    loop_min_score: 0.55
    loop_min_consistent: 2
    # The window grows with the path travelled since the trajectory last closed a loop, by these per metre, up
    # to max_loop_window_m / _rad; the candidate radius grows with it. 0: the fixed window.
    loop_window_growth_m_per_m: 0.0
    loop_window_growth_rad_per_m: 0.0
    max_loop_window_m: 7.0
    max_loop_window_rad: 0.5235987755982988
    # Each solve is repeated with dynamic covariance scaling (Agarwal et al. 2013) at this many sigmas on every
    # loop closure, so that the optimiser gives up closures that disagree with the rest of the graph. 0: off.
    loop_closure_dcs_sigma: 0.0

  live_grid:
    # Each vehicle's live grid (core/mapping/live_grid.h; seed 000 section 3.2 eq. 6): its static detections
    # with exponential forgetting, omega = 0.5^(dt / half_life_s), in a square window of size_m centred on
    # the vehicle. What GetMap with MAP_LAYER_LIVE returns and what road boundaries are detected in.
    resolution_m: 0.2
    size_m: 100.0
    half_life_s: 4.0

  road_boundaries:
    # Road-boundary detection per vehicle (core/boundaries/road_boundary_tracker.h; seed 000 Alg. 2, seed 002
    # sections 4-5), answered by GetRoadBoundaries. false: no detection (GetRoadBoundaries for a vehicle is
    # FAILED_PRECONDITION, a map has no fused boundaries).
    enabled: true
    # Time between boundary frames of a vehicle, seconds (0: every radar cycle).
    frame_interval_s: 0.2
    # The path frame: this much of the vehicle's own path behind it and a constant-curvature arc ahead, m.
    behind_m: 30.0
    ahead_m: 30.0
    # Length of the path segments a straight boundary line is fitted to, m.
    segment_length_m: 10.0
    # Lateral region of interest on each side of the path, m (inner: the vehicle's own width).
    roi_inner_m: 1.8
    roi_outer_m: 20.0
    # Width of the band template around a RANSAC line candidate, m (seed 000 Alg. 2's delta).
    band_width_m: 0.6
    # Live-grid cells at or above this occupancy probability are occupied; their outline is the edge map.
    occupied_probability: 0.65
    # Distance between the two boundaries for the width evidence (seed 002 eq. 23), m; 0: learned from
    # confidently detected pairs.
    road_width_m: 0.0
    # A side's track is dropped after this much driving without evidence, m.
    drop_after_m: 300.0
    # An inner structure that the track rejects replaces it once confirmed over this much driving and
    # along this much road (or as much as the track itself was seen along, if less), m.
    challenge_after_m: 20.0
    # Ablations (seed 002 Table 3): the Kalman tracking (and its delta-direction / delta-distance evidence),
    # the road-width evidence, the direction-against-the-path evidence.
    use_tracking: true
    use_width: true
    use_direction: true

  octomap:
    # The 3D occupancy of each map (core/mapping/octo_map_3d.h; OctoMap, Hornung et al. 2013): every point of
    # a vehicle's point clouds is a ray from its sensor, cast at the vehicle's current pose (planar: z = 0 at
    # the world origin's height, the mount gives the sensor's height), with the binary Bayes filter of seed 003
    # section 4.1.1 per voxel. Exported by ExportOctoMap / `fleetslam export-octomap` as a `.bt` file.
    # Clouds that arrive while the vehicle waits for its world alignment are counted, not mapped. The map
    # covers +-32768 voxels around the world origin on each axis (6.5 km at 0.2 m); points beyond are skipped.
    # Radar detections are not inserted (they map into the 2D grid only).
    enabled: true
    resolution_m: 0.2
    # Rays longer than this are cut here: free space up to it, no occupied end voxel.
    max_range_m: 80.0
    # Occupancy probability of a ray's end voxel (> 0.5) and of the voxels it crossed (< 0.5).
    p_hit: 0.7
    p_miss: 0.4
    # Clamping of each voxel's probability, so that it can still change (OctoMap's defaults).
    clamp_min_probability: 0.1192
    clamp_max_probability: 0.971

  merge:
    # Vehicles that share no frame with their map (docs/fleet.md; seed 001 section 4.2). The map's first
    # vehicle is its root: its frame is the map's (ENU when it is placed by GNSS). A vehicle without that frame
    # (no GNSS, or GNSS in a map whose root has none) lives in its own frame, held out of the map, until each
    # of its finished submaps, matched against the map-frame vehicles' finished submaps (branch and bound over
    # the whole submap at every yaw, then ICP and Ceres refinement), has given two independent, agreeing
    # matches. false: every vehicle is in the map frame once its alignment is decided (without GNSS, its
    # odometry frame is taken as the map's).
    enabled: true
    # Fleet closures: every map-frame vehicle's pose graph also matches its nodes against the other map-frame
    # vehicles' finished submaps (the same search, gates and consistency check as its own loop closures) and
    # holds an accepted match with the other vehicle's submap constant at that vehicle's latest solution.
    # final: only in the final optimisation (deterministic: `fleetslam run` and a server agree, and a recovered
    # server replays to the same result); live: also before every solve, so the vehicles correct each other
    # while they drive (the result then depends on how far each has got when another solves: server timing);
    # off. Needs enabled: true (without merging, a vehicle without GNSS sits at its odometry frame). A vehicle
    # placed by GNSS takes no fleet closures (the others' constant submaps would override its GNSS priors).
    fleet_closures: final
    # Global search: the least correlation score of a match (mean cell probability; 0.1 = unknown) and the
    # branch-and-bound depth (the coarsest level pools 2^depth cells).
    min_search_score: 0.6
    branch_and_bound_depth: 6
    # The query submap's occupied cells are decimated to 0.1 m and at most this many points.
    max_query_points: 400
    # Gates: the Ceres refinement's mean probability on the smoothed grid, ICP's overlap (share of points within
    # 0.3 m of the other submap's after alignment, correspondences up to icp_max_correspondence_m), and how far
    # ICP and the Ceres refinement may land apart.
    min_refined_probability: 0.35
    icp_max_correspondence_m: 1.0
    min_inlier_fraction: 0.5
    max_icp_csm_translation_m: 0.3
    max_icp_csm_rotation_rad: 0.03
    # Verification: matches of query submaps that share no scan must imply the same frame within these (plus
    # 2 % / 0.001 rad per metre between them) before the merge; min_consistent of them.
    consistency_translation_m: 0.5
    consistency_rotation_rad: 0.03
    min_consistent: 2
    # Target submaps whose precomputed search grids are kept per merging vehicle.
    max_cached_targets: 48

  merged_view:
    # GetMergedView (docs/fleet.md "Merged views"; seed 001 sections 4.1, 5.1-5.2): the ego's live grid and
    # objects fused with those of the other vehicles in its map's frame, in the ego's vehicle frame at its latest
    # stamp. Data further than stale_horizon_s from that stamp is left out (a vehicle whose pose is, or a grid or
    # an object alone); the rest is predicted to it at constant velocity.
    stale_horizon_s: 1.0
    # The largest radius a request may ask for (the half side of the view's square), metres.
    max_radius_m: 200.0
    # Objects of two vehicles whose predicted centres are this close are one object (a vehicle's own pose wins,
    # else the freshest observation).
    association_gate_m: 3.0
    # White-noise acceleration of the prediction's covariance, and the position uncertainty of a vehicle seen as
    # an object (its map pose publishes none).
    acceleration_stddev_mps2: 3.0
    vehicle_position_stddev_m: 0.5
    # The body every vehicle is taken to have: a box, its centre this far ahead of the rear axle. The ego's front
    # bumper (center_offset + length / 2 ahead of the rear axle) is where collision gaps start.
    vehicle_length_m: 4.6
    vehicle_width_m: 1.8
    vehicle_center_offset_m: 1.4
    # Forward collision warnings (seed 001 eq. 13-15) for objects ahead within the corridor, corridor_half_width_m
    # either side of its path: the leader string (seed 001 section 4.1), the fleet vehicles ahead of the ego one
    # after another (core/engine/collision_warning.h), then on at the last one's turn: WARNING when TTC < ttc_warning_s or the gap is under
    # the safe gap r = dv^2 / (2 deceleration) + dv * driver_response_time_s; CAUTION when TTC < ttc_caution_s.
    corridor_half_width_m: 1.5
    deceleration_mps2: 2.0
    driver_response_time_s: 1.0
    ttc_warning_s: 2.0
    ttc_caution_s: 3.0
    # Closing slower than this counts as not closing (no TTC); objects coming towards the ego faster than
    # oncoming_speed_mps along its path are oncoming traffic and not assessed (no head-on warnings).
    min_closing_speed_mps: 0.5
    oncoming_speed_mps: 1.0
    # A fleet vehicle further than this from the one behind it (centre to centre; the ego: its rear axle) is not
    # followed as a leader; 0: the corridor follows the ego's current turn only.
    leader_max_distance_m: 60.0
    # Objects only other vehicles see (hidden from the ego's radars) warn below this TTC; 0: ttc_warning_s. Seed
    # 001 section 5.5.1 used 15 s; docs/fleet.md "See-through lead" measures what it gains and costs.
    see_through_ttc_warning_s: 0.0
    # Warnings the engine assesses by itself for Subscribe (UPDATE_KIND_WARNINGS) and `fleetslam run`
    # (warnings.json): every warning_interval_s of each map-frame vehicle's data time (0: never), over the objects
    # within warning_radius_m (at most max_radius_m), with the fleet's data and with the ego's radars alone. Only
    # while somebody listens: a server with no warning subscriber assesses nothing.
    warning_interval_s: 0.1
    warning_radius_m: 100.0

  world:
    # Geodetic origin (WGS84) of the local ENU world frame of maps created without one.
    geodetic_origin:
      latitude_deg: 57.7089
      longitude_deg: 11.9746
      altitude_m: 0.0

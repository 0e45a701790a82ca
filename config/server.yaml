# fleetslam-server configuration. Every key is optional: an absent key takes the default shown here.
# Unknown keys are errors (with file, key and line), so a typo never silently falls back to a default.
# Units are in the key names.

server:
  # HOST:PORT to listen on (insecure gRPC; TLS arrives with per-client credentials). Port 0 picks a free
  # port; --listen on the command line overrides this, and --ready-file reports the bound address.
  listen: 127.0.0.1:50051
  # The Ingest stream acknowledges at least every N accepted messages (and on every rejection).
  ack_every: 32
  # Largest gRPC message the server accepts, bytes. Larger messages are answered RESOURCE_EXHAUSTED.
  max_message_bytes: 67108864
  # Upper bound on the number of RPCs served concurrently (gRPC sync server threads).
  grpc_threads: 16
  # On SIGTERM / SIGINT: how long to wait for in-flight RPCs and queued processing before exiting.
  shutdown_grace_s: 30
  # How long the final Ingest ack and FinishTrajectory wait for a vehicle's queue to be processed.
  processing_timeout_ms: 120000
  # Updates buffered per Subscribe stream; a slower subscriber loses the oldest (and is told how many).
  subscriber_queue: 256
  # trace | debug | info | warn | error
  log_level: info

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

  map_query:
    # Largest map answer, in cells; larger requests get RESOURCE_EXHAUSTED (ask for a coarser resolution).
    max_cells: 67108864

  world:
    # Geodetic origin (WGS84) of the local ENU world frame of maps created without one.
    geodetic_origin:
      latitude_deg: 57.7089
      longitude_deg: 11.9746
      altitude_m: 0.0

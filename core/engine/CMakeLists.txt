# The fleet engine: per-vehicle sessions and queues, the trajectory builder (radar front end + CTRA EKF), maps.
fleetslam_library(fleetslam_engine
  SOURCES
    engine_options.cc
    gnss_alignment.cc
    local_slam.cc
    trajectory_graph.cc
    map_assembly.cc
    trajectory_builder.cc
    engine_listener.cc
    ingest_queue.cc
    vehicle_pipeline.cc
    fleet_map.cc
    trajectory_optimizer.cc
    vehicle_merge.cc
    vehicle_session.cc
    vehicle_registry.cc
    pose_graph_export.cc
    collision_warning.cc
    merged_view_grid.cc
    merged_view.cc
    warning_monitor.cc
    fleet_engine.cc
    fleet_engine_state.cc
    fleet_engine_merged_view.cc
  DEPS fleetslam_common fleetslam_transform fleetslam_sensor fleetslam_mapping fleetslam_io fleetslam_runtime fleetslam_geo
       fleetslam_radar fleetslam_ekf fleetslam_optimization fleetslam_scan_matching fleetslam_merging fleetslam_boundaries
       fleetslam_pointcloud)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_engine_test
    SOURCES
      engine_options_test.cc
      gnss_alignment_test.cc
      local_slam_test.cc
      trajectory_graph_test.cc
      map_assembly_test.cc
      trajectory_builder_test.cc
      engine_listener_test.cc
      vehicle_pipeline_test.cc
      ingest_queue_test.cc
      fleet_map_test.cc
      vehicle_registry_test.cc
      fleet_engine_test.cc
      collision_warning_test.cc
      merged_view_grid_test.cc
      merged_view_test.cc
      warning_monitor_test.cc
      synthetic_scan_engine_test.cc
    DEPS fleetslam_engine octomap)
endif()

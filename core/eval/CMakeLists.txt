# Scoring against truth: trajectories (ATE/RPE), maps, road boundaries, map merges (merge_metrics.h, a relative
# pose; fleet_merge_metrics.h, a whole run's vehicles), collision warnings (warning_metrics.h, of warnings.json).
fleetslam_library(fleetslam_eval
  SOURCES trajectory_metrics.cc map_metrics.cc boundary_metrics.cc map_agreement.cc fleet_merge_metrics.cc
          warning_metrics.cc warnings_file.cc
  DEPS fleetslam_common fleetslam_transform fleetslam_mapping fleetslam_io Eigen3::Eigen nlohmann_json::nlohmann_json)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_eval_test
    SOURCES trajectory_metrics_test.cc map_metrics_test.cc boundary_metrics_test.cc merge_metrics_test.cc
            map_agreement_test.cc fleet_merge_metrics_test.cc
            warning_metrics_test.cc warnings_file_test.cc
    DEPS fleetslam_eval)
endif()

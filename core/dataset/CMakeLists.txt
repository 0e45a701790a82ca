# Dataset readers (nuScenes radar keyframes and sweeps, RadarScenes, CARMEN) and evaluations against their ground truth. Evaluation code lives here,
# apart from the estimators, so that ground truth can never become an estimator input by accident.

fleetslam_library(fleetslam_dataset
  SOURCES
    nuscenes_pcd.cc
    nuscenes_reader.cc
    ground_truth.cc
    doppler_eval.cc
    carmen_reader.cc
    carmen_odometry.cc
    recorded_drive.cc
    nuscenes_sweeps_reader.cc
    radarscenes_reader.cc
  DEPS fleetslam_common fleetslam_transform fleetslam_sensor fleetslam_radar fleetslam_io Eigen3::Eigen)
target_link_libraries(fleetslam_dataset PRIVATE nlohmann_json::nlohmann_json)
# CARMEN logs are gzip text (Debian zlib1g-dev).
find_package(ZLIB REQUIRED)
target_link_libraries(fleetslam_dataset PRIVATE ZLIB::ZLIB)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_dataset_test
    SOURCES
      nuscenes_pcd_test.cc
      nuscenes_reader_test.cc
      ground_truth_test.cc
      doppler_eval_test.cc
      carmen_reader_test.cc
      carmen_odometry_test.cc
      radar_odometry_eval_test.cc
      recorded_drive_test.cc
      nuscenes_sweeps_reader_test.cc
      radarscenes_reader_test.cc
    DEPS fleetslam_dataset fleetslam_ekf nlohmann_json::nlohmann_json ZLIB::ZLIB)
endif()

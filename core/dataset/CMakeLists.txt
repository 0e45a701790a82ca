# Dataset readers (nuScenes radar) and evaluations against their ground truth. Evaluation code lives here,
# apart from the estimators, so that ground truth can never become an estimator input by accident.

fleetslam_library(fleetslam_dataset
  SOURCES
    nuscenes_pcd.cc
    nuscenes_reader.cc
    ground_truth.cc
    doppler_eval.cc
    carmen_reader.cc
    carmen_odometry.cc
  DEPS fleetslam_core fleetslam_radar Eigen3::Eigen)
target_link_libraries(fleetslam_dataset PRIVATE nlohmann_json::nlohmann_json)
# CARMEN logs are gzip text (Debian zlib1g-dev).
find_package(ZLIB REQUIRED)
target_link_libraries(fleetslam_dataset PRIVATE ZLIB::ZLIB)

if(FLEETSLAM_BUILD_TESTS)
  set(dataset_test_sources nuscenes_pcd_test.cc nuscenes_reader_test.cc ground_truth_test.cc doppler_eval_test.cc
      carmen_reader_test.cc carmen_odometry_test.cc)
  set(dataset_test_deps fleetslam_dataset nlohmann_json::nlohmann_json)
  if(TARGET fleetslam_ekf)
    list(APPEND dataset_test_sources radar_odometry_eval_test.cc)
    list(APPEND dataset_test_deps fleetslam_ekf)
  endif()
  fleetslam_test(fleetslam_dataset_test SOURCES ${dataset_test_sources} DEPS ${dataset_test_deps})
endif()

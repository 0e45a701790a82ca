# CTRA extended Kalman filter (seed 003 section 4.3): wheel speed, IMU, GNSS (core/geo: local ENU) and the
# radar front end's Doppler ego-velocity; relative motion with covariance for the pose graph.

fleetslam_library(fleetslam_ekf
  SOURCES
    ctra_model.cc
    measurement_models.cc
    ekf_options.cc
    ctra_ekf.cc
  DEPS fleetslam_common fleetslam_transform fleetslam_sensor fleetslam_geo fleetslam_radar Eigen3::Eigen)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_ekf_test
    SOURCES
      ctra_model_test.cc
      measurement_models_test.cc
      ctra_ekf_test.cc
    DEPS fleetslam_ekf)
endif()

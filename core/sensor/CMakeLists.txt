# Sensor data types, the vehicle's rig and the validation of incoming messages.
fleetslam_library(fleetslam_sensor
  SOURCES sensor_data.cc synthetic_scan_options.cc rig.cc message_validation.cc
  DEPS fleetslam_common fleetslam_transform Eigen3::Eigen)

if(FLEETSLAM_BUILD_TESTS)
  fleetslam_test(fleetslam_sensor_test SOURCES rig_test.cc message_validation_test.cc DEPS fleetslam_sensor)
endif()

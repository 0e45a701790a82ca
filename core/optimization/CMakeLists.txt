# core/optimization: the pose-graph back end (Ceres + SuiteSparse) and the g2o benchmark tooling.
find_package(Ceres REQUIRED CONFIG)

fleetslam_library(fleetslam_optimization
  SOURCES
    pose2_manifold.cc
    robust_loss.cc
    pose_graph_solver_options.cc
    pose_graph_2d.cc
    pose_graph_3d.cc
    pose_graph_objectives.cc
    g2o_io.cc
    g2o_io_write.cc
    internal/pose_graph_records.cc
    odometry_initialization.cc
    chordal_initialization.cc
    trajectory_error.cc
    g2o_benchmark.cc
  DEPS fleetslam_common fleetslam_transform Eigen3::Eigen Ceres::ceres)

if(FLEETSLAM_BUILD_TESTS)
  # Fast unit tests (a few seconds together), label "unit". intel.g2o is read from ../shared/data when present.
  fleetslam_test(fleetslam_optimization_test
    SOURCES
      pose2_manifold_test.cc
      robust_loss_test.cc
      information_matrix_test.cc
      relative_pose_error_2d_test.cc
      position_prior_error_2d_test.cc
      relative_pose_error_3d_test.cc
      pose_graph_objectives_test.cc
      g2o_io_test.cc
      odometry_initialization_test.cc
      chordal_initialization_test.cc
      trajectory_error_test.cc
      pose_graph_2d_test.cc
      pose_graph_3d_test.cc
      g2o_benchmark_test.cc
    DEPS fleetslam_optimization)
  # The published benchmark files (about a minute), label "slow": ctest -L slow.
  fleetslam_test(fleetslam_optimization_slow_test
    SOURCES g2o_benchmark_slow_test.cc
    DEPS fleetslam_optimization
    LABELS slow)
endif()

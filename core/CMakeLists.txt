# core: every algorithm of fleetslam, one static library per folder. No gRPC and no protobuf here (server/ and
# client/ translate; the ctest `layering` checks it). Each folder's CMakeLists.txt links what its #includes use:
# a dependency named in a header is PUBLIC (DEPS), one named only in .cc files is PRIVATE.
#
# Foundations, in dependency order (docs/architecture.md draws the graph):
#   common     Status, identifiers, math, time, Mutex (lock annotations)
#   transform  rigid transforms (Eigen)                      <- common
#   sensor     sensor data, rigs, message validation         <- common transform
#   mapping    grids, ray insertion, submaps, OctoMap        <- common transform
#   io         PNG/PGM/YAML maps, TUM trajectories           <- common transform mapping
#   runtime    thread pool                                   <- common
#   store      log and checkpoints (SQLite), group commit    <- common
#   geo        WGS84 <-> local ENU (GeographicLib)           <- common
#   eval       scoring against truth                         <- common transform mapping io
#   security   principals, tokens file, authorization        <- common (OpenSSL libcrypto)
#   pointcloud synthetic 2D scans from 3D clouds (PCL)       <- common sensor
foreach(module common transform sensor mapping io runtime store geo eval
               radar ekf boundaries optimization scan_matching merging pointcloud engine config dataset security)
  add_subdirectory(${module})
endforeach()

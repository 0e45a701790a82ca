# FLEETSLAM_SANITIZE: a sanitizer build of every project target (scripts/test.sh --sanitize, docs/security.md).
#   -DFLEETSLAM_SANITIZE=address,undefined   AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer
#   -DFLEETSLAM_SANITIZE=thread              ThreadSanitizer
# Empty (the default): no sanitizer. Applied with add_compile_options / add_link_options before any target is
# declared, so every library, test and binary of the project (generated protobuf code included) is instrumented;
# the Debian system libraries (gRPC, protobuf, Ceres, abseil, ...) are not.
# A UBSan report is fatal (-fno-sanitize-recover=undefined), so it fails the test like an ASan or TSan report.
# -O1 -g1 after the build type's flags: the optimisation level ASan and TSan are designed for, line tables for
# the stack traces, and a shorter build than -O3 -g.
set(FLEETSLAM_SANITIZE "" CACHE STRING "Sanitizers for every project target: empty, address,undefined or thread")
set_property(CACHE FLEETSLAM_SANITIZE PROPERTY STRINGS "" "address,undefined" "thread")

if(FLEETSLAM_SANITIZE)
  if(FLEETSLAM_SANITIZE STREQUAL "address,undefined")
    set(_fleetslam_sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined)
    # GCC leaves float-to-integer overflow out of -fsanitize=undefined (Clang includes it): ask for it.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      list(APPEND _fleetslam_sanitize_flags -fsanitize=float-cast-overflow)
    endif()
  elseif(FLEETSLAM_SANITIZE STREQUAL "thread")
    set(_fleetslam_sanitize_flags -fsanitize=thread)
  else()
    message(FATAL_ERROR "FLEETSLAM_SANITIZE=${FLEETSLAM_SANITIZE}: use address,undefined or thread")
  endif()
  add_compile_options(${_fleetslam_sanitize_flags} -fno-omit-frame-pointer -O1 -g1)
  add_link_options(${_fleetslam_sanitize_flags})
  message(STATUS "FLEETSLAM_SANITIZE=${FLEETSLAM_SANITIZE}: ${_fleetslam_sanitize_flags}")
endif()

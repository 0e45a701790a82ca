# Helpers applied to every project target, so warnings and layout are uniform.

# fleetslam_warnings(target): the warning set for project code (never for generated code).
function(fleetslam_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual
                                           -Wconversion -Wno-sign-conversion)
  if(FLEETSLAM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # scripts/check-thread-safety.sh: the annotations of core/common/mutex.h checked, any violation an error.
  if(FLEETSLAM_THREAD_SAFETY)
    target_compile_options(${target} PRIVATE -Wthread-safety -Werror=thread-safety)
  endif()
endfunction()

# fleetslam_library(name SOURCES ... DEPS ...): a static library rooted at the source tree.
function(fleetslam_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  fleetslam_warnings(${name})
endfunction()

# fleetslam_test(name SOURCES ... DEPS ... [LABELS ...]): a GoogleTest binary registered with ctest.
function(fleetslam_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main GTest::gmock)
  fleetslam_warnings(${name})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  # Also labelled with its folder (core/engine, server, tests, ...): scripts/test.sh --sanitize thread selects by it.
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  list(APPEND ARG_LABELS ${folder})
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}"
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

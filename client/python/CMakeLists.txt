# The Python client (client/python/fleetslam, docs/clients.md): the package copied into build/python with its
# stubs generated there from proto/ (never committed), so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import fleetslam"
# works. The stubs come from the system protoc with Debian's grpc_python_plugin: python3-grpc-tools bundles
# a protoc too old for these protos (../shared/BUILD-NOTES.md). /usr/bin/python3 by default, because a
# `python3` earlier on PATH may not see Debian's dist-packages (python3-grpcio, python3-protobuf, ...).
set(FLEETSLAM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter with python3-grpcio, for the client's tests")
set(FLEETSLAM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
find_program(FLEETSLAM_GRPC_PYTHON_PLUGIN grpc_python_plugin)

if(NOT FLEETSLAM_GRPC_PYTHON_PLUGIN)
  message(STATUS "Python client: skipped (grpc_python_plugin not found; it comes with protobuf-compiler-grpc)")
else()
  # What the stubs need at run time; the target is built either way (generating them needs only protoc).
  set(_missing "")
  foreach(module grpc google.protobuf numpy)
    execute_process(COMMAND ${FLEETSLAM_PYTHON} -c "import ${module}" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
    if(NOT _rc EQUAL 0)
      list(APPEND _missing ${module})
    endif()
  endforeach()
  if(_missing)
    list(JOIN _missing ", " _missing)
    message(STATUS "Python client: ${FLEETSLAM_PYTHON} cannot import ${_missing} (scripts/install-deps.sh installs "
                   "python3-grpcio, python3-protobuf, python3-numpy): the stubs are generated all the same; "
                   "its tests skip without grpc (fail under CI=true) and fail without the others")
  endif()

  file(GLOB _protos CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/proto/fleetslam/v1/*.proto)
  set(_generated "")
  foreach(proto IN LISTS _protos)
    get_filename_component(name ${proto} NAME_WE)
    list(APPEND _generated ${FLEETSLAM_PYTHON_DIR}/fleetslam/v1/${name}_pb2.py
                           ${FLEETSLAM_PYTHON_DIR}/fleetslam/v1/${name}_pb2_grpc.py)
  endforeach()
  add_custom_command(
    OUTPUT ${_generated}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${FLEETSLAM_PYTHON_DIR}
    COMMAND $<TARGET_FILE:protobuf::protoc> -I ${PROJECT_SOURCE_DIR}/proto
            --python_out=${FLEETSLAM_PYTHON_DIR} --grpc_out=${FLEETSLAM_PYTHON_DIR}
            --plugin=protoc-gen-grpc=${FLEETSLAM_GRPC_PYTHON_PLUGIN} ${_protos}
    DEPENDS ${_protos}
    COMMENT "Generating the Python stubs of fleetslam.v1 into ${FLEETSLAM_PYTHON_DIR}"
    VERBATIM)

  # The hand-written package, copied file by file (a symlinked folder would let protoc write into the source).
  file(GLOB _sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} fleetslam/*.py fleetslam/v1/*.py)
  set(_copies "")
  foreach(source IN LISTS _sources)
    add_custom_command(
      OUTPUT ${FLEETSLAM_PYTHON_DIR}/${source}
      COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${source} ${FLEETSLAM_PYTHON_DIR}/${source}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source}
      VERBATIM)
    list(APPEND _copies ${FLEETSLAM_PYTHON_DIR}/${source})
  endforeach()
  add_custom_target(fleetslam_python ALL DEPENDS ${_generated} ${_copies})
endif()

if(FLEETSLAM_BUILD_TESTS)
  # Unit tests of the layer (no server). Exit 77 = skipped: grpc not importable (never under CI=true).
  add_test(NAME fleetslam_python_unit_test
           COMMAND ${FLEETSLAM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_unit_tests.py)
  set_tests_properties(fleetslam_python_unit_test PROPERTIES
    LABELS unit SKIP_RETURN_CODE 77 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    ENVIRONMENT "PYTHONPATH=${FLEETSLAM_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()

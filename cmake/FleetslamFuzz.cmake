# FLEETSLAM_FUZZ (bench/fuzz.sh, scripts/check-fuzz.sh): the libFuzzer harnesses of fuzz/ for the parsers of
# outside input. Clang only (Debian's clang-14 and libclang-rt-14-dev). Every project target is compiled with
# -fsanitize=fuzzer-no-link,address,undefined (libFuzzer's coverage in the parsers, ASan and UBSan reports as
# crashes); the harnesses link with -fsanitize=fuzzer,address,undefined (fleetslam_fuzzer in fuzz/).
# UBSan does not recover: a report aborts, so libFuzzer saves the input as a crash.
option(FLEETSLAM_FUZZ "libFuzzer harnesses (fuzz/) with ASan and UBSan; needs Clang" OFF)
if(FLEETSLAM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FLEETSLAM_FUZZ needs Clang (-DCMAKE_CXX_COMPILER=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(FLEETSLAM_FUZZ_SANITIZERS address,undefined)
  add_compile_options(-fsanitize=fuzzer-no-link,${FLEETSLAM_FUZZ_SANITIZERS} -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${FLEETSLAM_FUZZ_SANITIZERS})
endif()

#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test with ctest; exits non-zero on any failure.
# Slow evaluations on ../shared/data carry the ctest label `slow` and run only with FLEETSLAM_SLOW=1.
# Tests on ../shared/data (or $FLEETSLAM_SHARED_DATA) skip when it is absent, and fail then under CI=true.
#   scripts/test.sh [extra ctest arguments, e.g. -R Engine]
#   scripts/test.sh --sanitize address,undefined [extra ctest arguments]
#   scripts/test.sh --sanitize thread [extra ctest arguments]
#
# Warnings in project code are errors here (FLEETSLAM_WERROR=ON), locally as in CI: this script is the gate, and
# a warning that only CI rejects would be found a push later. Under CI=true the Clang thread-safety analysis of
# the engine and the service runs too (scripts/check-thread-safety.sh; it needs clang-14 and a second build
# directory, so locally it runs only when asked: CI=true, or that script directly), and so does the fuzz smoke
# (scripts/check-fuzz.sh: build-fuzz/, every harness for 10 s).
#
# --sanitize (docs/security.md, "Sanitizers"): a clang-14 build with -DFLEETSLAM_SANITIZE=... into its own
# directory, sharing the one ccache with build/ and build-clang/, of only what the chosen tests need, then ctest
# there (the slow label excluded as above):
#   address,undefined  build-asan/: ASan (+ LeakSanitizer) and UBSan; every test executable, the server, the
#                      CLI and the Python client: the whole suite.
#   thread             build-tsan/: TSan; the tests of core/engine, core/runtime, server and tests/ (the C++
#                      end-to-end tests, which run the sanitized fleetslam-server and CLI), selected by their
#                      folder label (cmake/FleetslamTarget.cmake).
# Any report fails: the sanitizers halt on the first one (UBSan included: -fno-sanitize-recover), and each
# process writes its reports to DIR/sanitizer-reports/ (log_path), so a report in a server or CLI that a test
# started fails the run even when the test does not look at that process's exit code; they are printed at the
# end. Suppressions, for reports inside uninstrumented third-party code only: scripts/sanitizers/*.supp.
# Under CI=true the plain run is followed by --sanitize address,undefined with FLEETSLAM_CI_ASAN=1 and by
# --sanitize thread with FLEETSLAM_CI_TSAN=1 (neither is the default yet, see docs/security.md).
set -euo pipefail
cd "$(dirname "$0")/.."

tsan_labels='^(core/engine|core/runtime|server|tests)$'
tsan_targets=(fleetslam_engine_test fleetslam_runtime_test fleetslam_service_test fleetslam_server_log_test
              fleetslam_metrics_test fleetslam_merged_view_fleet_test fleetslam_e2e_test fleetslam_e2e_security_test
              fleetslam_e2e_crash_test fleetslam_e2e_nuscenes_test fleetslam-server fleetslam)

label_args=(-LE slow)
if [[ "${FLEETSLAM_SLOW:-0}" == "1" ]]; then label_args=(); fi

# run_sanitized KIND [ctest arguments]: configure, build and test one sanitizer build directory.
run_sanitized() {
  local kind=$1 dir
  shift
  case "$kind" in
    address,undefined) dir=build-asan ;;
    thread) dir=build-tsan ;;
    *) echo "test.sh: --sanitize $kind: use address,undefined or thread" >&2; exit 2 ;;
  esac
  scripts/install-deps.sh --clang
  # Benchmarks stay configured (none is built): the layering test checks that every source is in a target.
  local configure=(-DFLEETSLAM_SANITIZE="$kind" -DFLEETSLAM_BUILD_BENCHMARKS=ON)
  if [[ ! -f $dir/CMakeCache.txt ]]; then
    configure+=(-G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Release)
  fi
  cmake -S . -B "$dir" "${configure[@]}" > /dev/null
  local targets=() labels=("${label_args[@]}")
  if [[ $kind == thread ]]; then
    targets=("${tsan_targets[@]}")
    labels+=(-L "$tsan_labels")
  else
    # Every test executable (they all land in DIR/tests/), and the Python client's generated package.
    # Those whose tests are all slow too: an executable not built leaves a *_NOT_BUILT test, which fails.
    mapfile -t targets < <(ninja -C "$dir" -t targets all | grep -E '^tests/fleetslam_[a-z0-9_]+:' | cut -d: -f1 |
                             sed 's#^tests/##')
    targets+=(fleetslam-server fleetslam fleetslam_python)
  fi
  cmake --build "$dir" -j"$(nproc)" --target "${targets[@]}"

  local reports=$PWD/$dir/sanitizer-reports supp=$PWD/scripts/sanitizers
  rm -rf "$reports"
  mkdir -p "$reports"
  local status=0
  ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=0:log_path=$reports/asan" \
  LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0" \
  UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$reports/ubsan" \
  TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp:log_path=$reports/tsan" \
    ctest --test-dir "$dir" --output-on-failure --timeout 1200 -j"$(nproc)" "${labels[@]}" "$@" || status=$?
  if compgen -G "$reports/*" > /dev/null; then
    for f in "$reports"/*; do
      echo "===== sanitizer report $f"
      cat "$f"
    done
    echo "test.sh: --sanitize $kind: $(ls "$reports" | wc -l) sanitizer report(s) in $reports" >&2
    status=1
  fi
  return $status
}

if [[ "${1:-}" == "--sanitize" || "${1:-}" == --sanitize=* ]]; then
  if [[ $1 == --sanitize=* ]]; then kind=${1#--sanitize=}; shift; else kind=${2:-}; shift 2 || shift; fi
  run_sanitized "$kind" "$@"
  exit
fi

scripts/install-deps.sh
FLEETSLAM_CMAKE_ARGS="-DFLEETSLAM_WERROR=ON" scripts/build.sh
if [[ "${CI:-}" == "true" ]]; then
  scripts/check-thread-safety.sh
fi
ctest --test-dir build --output-on-failure --timeout 600 -j"$(nproc)" "${label_args[@]}" "$@"
if [[ "${CI:-}" == "true" ]]; then
  # The libFuzzer harnesses of every parser of outside input, 10 s each (docs/security.md, "Fuzzing").
  scripts/check-fuzz.sh
  # Not yet by default (docs/security.md, "Sanitizers"): neither suite has had a complete green pass, and both
  # builds uncached would strain the 45-minute budget of a fresh clone.
  if [[ "${FLEETSLAM_CI_ASAN:-0}" == "1" ]]; then run_sanitized address,undefined "$@"; fi
  if [[ "${FLEETSLAM_CI_TSAN:-0}" == "1" ]]; then run_sanitized thread "$@"; fi
fi

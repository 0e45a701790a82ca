#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test with ctest; exits non-zero on any failure.
# Slow evaluations on ../shared/data carry the ctest label `slow` and run only with FLEETSLAM_SLOW=1.
# Tests on ../shared/data (or $FLEETSLAM_SHARED_DATA) skip when it is absent, and fail then under CI=true.
#   scripts/test.sh [extra ctest arguments, e.g. -R Engine]
#
# Warnings in project code are errors here (FLEETSLAM_WERROR=ON), locally as in CI: this script is the gate, and
# a warning that only CI rejects would be found a push later. Under CI=true the Clang thread-safety analysis of
# the engine and the service runs too (scripts/check-thread-safety.sh; it needs clang-14 and a second build
# directory, so locally it runs only when asked: CI=true, or that script directly).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
FLEETSLAM_CMAKE_ARGS="-DFLEETSLAM_WERROR=ON" scripts/build.sh
if [[ "${CI:-}" == "true" ]]; then
  scripts/check-thread-safety.sh
fi
label_args=(-LE slow)
if [[ "${FLEETSLAM_SLOW:-0}" == "1" ]]; then label_args=(); fi
ctest --test-dir build --output-on-failure --timeout 600 -j"$(nproc)" "${label_args[@]}" "$@"

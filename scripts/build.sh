#!/usr/bin/env bash
# Configures and builds fleetslam (Release) into build/; binaries land in build/bin/.
#   scripts/build.sh [cmake --build arguments, e.g. --target fleetslam-server]
# FLEETSLAM_CMAKE_ARGS: cache settings for build/ (e.g. "-DFLEETSLAM_WERROR=ON"), applied to a build/ configured
# earlier as well, so a setting is never lost to an old cache.
set -euo pipefail
cd "$(dirname "$0")/.."
read -r -a cmake_args <<< "${FLEETSLAM_CMAKE_ARGS:-}"
if [[ ! -f build/CMakeCache.txt ]]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}"
elif [[ ${#cmake_args[@]} -gt 0 ]]; then
  cmake -S . -B build "${cmake_args[@]}"
fi
cmake --build build -j"$(nproc)" "$@"

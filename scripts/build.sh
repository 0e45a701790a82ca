#!/usr/bin/env bash
# Configures and builds fleetslam (Release) into build/; binaries land in build/bin/.
#   scripts/build.sh [cmake --build arguments, e.g. --target fleetslam-server]
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ ! -f build/CMakeCache.txt ]]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build -j"$(nproc)" "$@"

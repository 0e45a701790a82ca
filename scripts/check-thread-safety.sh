#!/usr/bin/env bash
# Clang's thread-safety analysis of the code that uses the lock annotations of core/common/mutex.h
# (FLEETSLAM_GUARDED_BY, REQUIRES, EXCLUDES, ...): compiles, with clang++-14 and -Wthread-safety
# -Werror=thread-safety (FLEETSLAM_THREAD_SAFETY=ON), every object file of each folder that has a file
# including core/common/mutex.h (today core/engine, core/runtime, server: fleetslam_engine, fleetslam_runtime,
# fleetslam_service, ...) into build-clang/. Only object files, and whatever generated headers they need:
# no other library, no test, nothing linked. Exits non-zero when a GUARDED_BY member is touched without its
# mutex, a REQUIRES function is called without it, and so on. scripts/test.sh runs it in CI (CI=true).
#   scripts/check-thread-safety.sh [FOLDER...]   other folders as well, e.g. core/mapping
#
# The analysis runs in the compiler's front end, so the objects are built without optimisation (-O0, no -g).
# ccache (base_dir shared with the other build directories) makes a rerun after a small change cheap.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --clang

build_dir=build-clang
configure=(-DFLEETSLAM_THREAD_SAFETY=ON -DFLEETSLAM_BUILD_TESTS=OFF -DFLEETSLAM_BUILD_BENCHMARKS=OFF)
if [[ ! -f $build_dir/CMakeCache.txt ]]; then
  configure+=(-G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=ThreadSafety
              -DCMAKE_CXX_FLAGS_THREADSAFETY=-O0)
fi
cmake -S . -B "$build_dir" "${configure[@]}" > /dev/null

mapfile -t folders < <({ grep -rl --include='*.h' --include='*.cc' '#include "core/common/mutex.h"' core api server client tools |
                           xargs -r -n1 dirname
                         printf '%s\n' "$@"; } | sort -u)
pattern="^($(IFS='|'; echo "${folders[*]}"))/CMakeFiles/[^/]+\\.dir/.*\\.o\$"
mapfile -t objects < <(ninja -C "$build_dir" -t targets all | cut -d: -f1 | grep -E "$pattern")
if [[ ${#objects[@]} -eq 0 ]]; then
  echo "check-thread-safety: no object files in ${folders[*]}" >&2
  exit 1
fi
ninja -C "$build_dir" -j"$(nproc)" "${objects[@]}"
echo "check-thread-safety: ${#objects[@]} object files in ${folders[*]}: no thread-safety violation"

#!/usr/bin/env bash
# CI smoke of the fuzz harnesses (fuzz/, docs/security.md "Fuzzing"): bench/fuzz.sh with a short time per
# harness (FLEETSLAM_FUZZ_SECONDS, default 10 s) into build-fuzz/. Exits non-zero when a harness crashes (its run
# directory, with the input, is named on stderr). Extra arguments go to bench/fuzz.sh (e.g. harness names).
set -euo pipefail
cd "$(dirname "$0")/.."
exec bench/fuzz.sh --seconds "${FLEETSLAM_FUZZ_SECONDS:-10}" "$@"

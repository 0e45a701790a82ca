#!/usr/bin/env bash
# Crash benchmark of durable ingest: the e2e crash test (tests/e2e_crash_test.cc) with many rounds. Two
# simulated cars stream into a real fleetslam-server that is killed with SIGKILL at random moments (0.1-1.5 s
# apart) and restarted on the same port and state directory; every round checks that each acknowledged
# (stored) seq survived and that nothing was applied twice, and the end compares the trajectories with an
# uninterrupted run. Prints the figures as JSON (--json) or a table.
#
#   bench/crash.sh [--rounds N] [--seed S] [--json]
#
# Figures: rounds; acked_messages (sum over rounds of the seqs acknowledged before each kill); lost_acked and
# duplicated (must be 0); recovery_s_p50/p99 (the server's own recovery time, GetStatus); restart_s_p50/p99
# (kill to serving again, process start included); final_ate_m (RMS position difference to the uninterrupted
# run over every node). Binaries come from $FLEETSLAM_BUILD_DIR (default build/, built if missing).
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=100 seed="" json=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --json) json=1; shift ;;
    -h|--help) sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench/crash.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "bench/crash.sh: --rounds must be a positive integer" >&2; exit 2; }
build_dir="${FLEETSLAM_BUILD_DIR:-build}"
test_bin="$build_dir/tests/fleetslam_e2e_crash_test"
if [[ ! -x "$test_bin" || ! -x "$build_dir/bin/fleetslam-server" ]]; then
  cmake --build "$build_dir" --target fleetslam_e2e_crash_test fleetslam-server fleetslam >&2
fi
report=$(mktemp /tmp/fleetslam-crash.XXXXXX.json)
trap 'rm -f "$report"' EXIT
env FLEETSLAM_CRASH_ROUNDS="$rounds" FLEETSLAM_CRASH_REPORT="$report" ${seed:+FLEETSLAM_CRASH_SEED="$seed"} \
  "$test_bin" --gtest_filter='CrashE2eTest.*' > "$report.log" 2>&1 || { cat "$report.log" >&2; rm -f "$report.log"; exit 1; }
rm -f "$report.log"
if [[ $json -eq 1 ]]; then
  cat "$report"
else
  python3 -c 'import json,sys; [print(f"{k:16} {v}") for k, v in json.load(open(sys.argv[1])).items()]' "$report"
fi

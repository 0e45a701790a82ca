#!/usr/bin/env bash
# Runs the libFuzzer harnesses of fuzz/ (one per parser of outside input; docs/security.md "Fuzzing"): builds
# them into a clang-14 build directory with -DFLEETSLAM_FUZZ=ON (ASan + UBSan, tests and benchmarks off, only the
# harness targets), then runs each for N seconds on a copy of its seed corpus fuzz/corpus/<name>/ in a temporary
# directory (the repository's corpus is never written), with -rss_limit_mb=2048 -timeout=10.
#
#   bench/fuzz.sh [--seconds N] [--runs N] [--json] [--build-dir DIR] [NAME...]
#
# --runs N: stop a harness after N executions as well (libFuzzer's -runs), e.g. --runs 10000000 --seconds 3600.
# NAME: harnesses to run (default all: fuzz/<NAME>_fuzzer.cc). Prints per harness the executions (libFuzzer's
# final stat::number_of_executed_units), the crashes (artifacts written: crash, leak, timeout, oom) and the wall
# seconds the run took (corpus loading included); --json
# prints {"harnesses": [{"name": ..., "executions": N, "crashes": N}, ...]} instead of the table. A harness that
# crashed keeps its run directory (log, artifacts, corpus), named on stderr, to reproduce with
# build-fuzz/bin/<NAME>_fuzzer ARTIFACT. Exits 1 when any harness crashed. Default: 60 s each, build-fuzz/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=60 runs="" json=0 build_dir=build-fuzz names=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) seconds="${2:-}"; shift 2 ;;
    --runs) runs="${2:-}"; shift 2 ;;
    --json) json=1; shift ;;
    --build-dir) build_dir="${2:-}"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "bench/fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) names+=("$1"); shift ;;
  esac
done
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "bench/fuzz.sh: --seconds must be a positive integer" >&2; exit 2; }
[[ -z "$runs" || "$runs" =~ ^[1-9][0-9]*$ ]] || { echo "bench/fuzz.sh: --runs must be a positive integer" >&2; exit 2; }
[[ -n "$build_dir" ]] || { echo "bench/fuzz.sh: --build-dir needs a directory" >&2; exit 2; }
if [[ ${#names[@]} -eq 0 ]]; then
  for f in fuzz/*_fuzzer.cc; do names+=("$(basename "$f" _fuzzer.cc)"); done
fi
for name in "${names[@]}"; do
  [[ -f fuzz/${name}_fuzzer.cc && -d fuzz/corpus/$name ]] ||
    { echo "bench/fuzz.sh: no harness $name (fuzz/${name}_fuzzer.cc and fuzz/corpus/$name/)" >&2; exit 2; }
done

# Build (everything on stderr, so that --json's stdout is the JSON alone).
scripts/install-deps.sh --clang >&2
if [[ ! -f $build_dir/CMakeCache.txt ]]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Fuzz \
    "-DCMAKE_CXX_FLAGS_FUZZ=-O1 -gline-tables-only" -DFLEETSLAM_FUZZ=ON -DFLEETSLAM_BUILD_TESTS=OFF \
    -DFLEETSLAM_BUILD_BENCHMARKS=OFF -DFLEETSLAM_WERROR=ON >&2
fi
targets=()
for name in "${names[@]}"; do targets+=("${name}_fuzzer"); done
cmake --build "$build_dir" -j"$(nproc)" --target "${targets[@]}" >&2

results=()
crashed=0
for name in "${names[@]}"; do
  run=$(mktemp -d "${TMPDIR:-/tmp}/fleetslam-fuzz-$name.XXXXXX")
  cp -r "fuzz/corpus/$name" "$run/corpus"
  mkdir "$run/artifacts"
  [[ $json -eq 1 ]] || echo "fuzz: $name for ${seconds} s ..." >&2
  status=0
  started=$SECONDS
  "$build_dir/bin/${name}_fuzzer" -max_total_time="$seconds" ${runs:+-runs="$runs"} -print_final_stats=1 -rss_limit_mb=2048 -timeout=10 \
    -artifact_prefix="$run/artifacts/" "$run/corpus" > "$run/log" 2>&1 || status=$?
  elapsed=$((SECONDS - started))
  executions=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$run/log" | tail -1 | grep -o '[0-9]*$' || true)
  crashes=$(find "$run/artifacts" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  if [[ $status -ne 0 && $crashes -eq 0 ]]; then
    crashes=1  # died without an artifact (e.g. killed): count it, keep the log
  fi
  if [[ $crashes -gt 0 ]]; then
    crashed=1
    echo "fuzz: $name CRASHED: log and artifacts kept in $run" >&2
    grep -m3 -E 'ERROR: |runtime error|FUZZ_CHECK' "$run/log" >&2 || true
  else
    rm -rf "$run"
  fi
  results+=("$name ${executions:-0} $crashes $elapsed")
done

if [[ $json -eq 1 ]]; then
  printf '{"harnesses": ['
  sep=""
  for r in "${results[@]}"; do
    read -r name executions crashes _ <<< "$r"
    printf '%s{"name": "%s", "executions": %s, "crashes": %s}' "$sep" "$name" "$executions" "$crashes"
    sep=", "
  done
  printf ']}\n'
else
  printf '%-18s %14s %8s %9s\n' harness executions crashes seconds
  for r in "${results[@]}"; do
    read -r name executions crashes elapsed <<< "$r"
    printf '%-18s %14s %8s %9s\n' "$name" "$executions" "$crashes" "$elapsed"
  done
fi
exit "$crashed"

#!/usr/bin/env bash
# How long queries take while vehicles stream: N urban-loop cars stream at full speed to one fleetslam-server
# on loopback (as bench/run.sh), while `fleetslam pose`, `fleetslam status` and `fleetslam map` are called in a
# loop from the CLI, each as its own process (what a person or a script pays: process start, connection, call).
# Then `fleetslam optimize` (RunFinalOptimization) runs and `status` is called during it. Prints JSON.
#
#   bench/query_latency.sh [--vehicles N] [--duration S] [--calls K] [--config FILE] [--keep DIR]
#
# Keys: pose_ms, status_ms, map_ms (p50, p90, max over the calls made while streaming), status_during_final_ms
# (the calls made while the final optimisation runs), final_optimization_s. A benchmark, not a test: it fails
# only when something breaks. Binaries from $FLEETSLAM_BUILD_DIR (default build/).
set -euo pipefail
cd "$(dirname "$0")/.."

vehicles=2 duration=480 calls=40 keep="" config=config/server.yaml
while [[ $# -gt 0 ]]; do
  case "$1" in
    --vehicles) vehicles="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --calls) calls="$2"; shift 2 ;;
    --config) config="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench/query_latency.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
build_dir="${FLEETSLAM_BUILD_DIR:-build}"
cli="$build_dir/bin/fleetslam" server="$build_dir/bin/fleetslam-server"
[[ -x "$cli" && -x "$server" ]] || { echo "bench/query_latency.sh: build $build_dir first (scripts/build.sh)" >&2; exit 1; }
if [[ -n "$keep" ]]; then work="$keep"; mkdir -p "$work"; else work=$(mktemp -d /tmp/fleetslam-latency.XXXXXX); fi
server_pid=""
cleanup() {
  if [[ -n "$server_pid" ]] && kill -0 "$server_pid" 2>/dev/null; then kill -TERM "$server_pid"; wait "$server_pid" || true; fi
  if [[ -z "$keep" ]]; then rm -rf "$work"; fi
}
trap cleanup EXIT

for k in $(seq 1 "$vehicles"); do
  [[ -s "$work/v$k.log" ]] || "$cli" sim --scenario "urban-loop:vehicles=$vehicles,only=$k" --seed 1 --duration "$duration" \
    -o "$work/v$k.log" --json > /dev/null
done
rm -f "$work/addr"
"$server" --config "$config" --insecure --listen 127.0.0.1:0 --ready-file "$work/addr" --state-dir "$work/state" > "$work/server.log" 2>&1 &
server_pid=$!
for _ in $(seq 1 300); do [[ -s "$work/addr" ]] && break; sleep 0.1; done
addr=$(cat "$work/addr")

pids=()
for k in $(seq 1 "$vehicles"); do
  "$cli" --server "$addr" replay "$work/v$k.log" --no-progress --json > "$work/replay$k.json" 2> "$work/replay$k.err" &
  pids+=($!)
done
# Wait until a vehicle has a pose, then time the calls while the streams run.
vehicle=""
for _ in $(seq 1 600); do
  vehicle=$("$cli" --server "$addr" status --json 2>/dev/null |
            python3 -c 'import json,sys; v=json.load(sys.stdin)["vehicles"]; print(v[0]["vehicle_id"] if v else "")' || true)
  [[ -n "$vehicle" ]] && "$cli" --server "$addr" pose "$vehicle" > /dev/null 2>&1 && break
  sleep 0.1
done
timed() {  # timed NAME CMD...: appends the call's wall microseconds to NAME.us; a failed call is counted apart
  local name=$1 t0 t1; shift
  t0=$(date +%s%N)
  if "$@" > /dev/null 2>&1; then t1=$(date +%s%N); echo $(( (t1 - t0) / 1000 )) >> "$name.us"; else echo x >> "$name.failed"; fi
}
: > "$work/pose.us"; : > "$work/status.us"; : > "$work/map.us"; rm -f "$work"/*.failed
for _ in $(seq 1 "$calls"); do
  timed "$work/pose" "$cli" --server "$addr" pose "$vehicle"
  timed "$work/status" "$cli" --server "$addr" status --json
  timed "$work/map" "$cli" --server "$addr" map --resolution 0.4 -o "$work/map.png"
done
for p in "${pids[@]}"; do wait "$p"; done

: > "$work/final_status.us"
t0=$(date +%s%N)
"$cli" --server "$addr" optimize > "$work/optimize.out" 2>&1 &
opt_pid=$!
while kill -0 "$opt_pid" 2>/dev/null; do timed "$work/final_status" "$cli" --server "$addr" status --json; done
wait "$opt_pid"
t1=$(date +%s%N)

python3 - "$work" "$vehicles" "$duration" "$(( (t1 - t0) / 1000000 ))" <<'PY'
import json, sys
work, n, duration, final_ms = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
def stats(name):
    v = sorted(int(x) / 1000.0 for x in open(f"{work}/{name}.us") if x.strip())
    if not v:
        return {"calls": 0}
    q = lambda p: v[min(len(v) - 1, int(p * len(v)))]
    try:
        failed = sum(1 for _ in open(f"{work}/{name}.failed"))
    except FileNotFoundError:
        failed = 0
    return {"calls": len(v), "failed": failed, "p50": round(q(0.5), 1), "p90": round(q(0.9), 1), "max": round(v[-1], 1)}
print(json.dumps({"vehicles": n, "duration_s": duration, "pose_ms": stats("pose"), "status_ms": stats("status"),
                  "map_ms": stats("map"), "status_during_final_ms": stats("final_status"),
                  "final_optimization_s": final_ms / 1000.0}))
PY

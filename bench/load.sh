#!/usr/bin/env bash
# Load benchmark (issue 20, docs/security.md "Load"): N concurrent vehicle streams at real-time rate to one
# fleetslam-server on loopback, from ONE client process (`fleetslam replay --copies N`: the client library, one
# channel, one stream per vehicle), while the server's memory and CPU are read. Prints one JSON object (--json)
# or a table.
#
#   bench/load.sh [--streams N] [--duration S] [--rate R] [--sensors LIST|all] [--scenario NAME] [--seed N]
#                 [--config FILE] [--durability log|none] [--keep DIR] [--json]
#
# Every stream replays the same simulated car (default urban-loop, one car, --duration seconds of data) under its
# own vehicle id (ID-1 .. ID-N). --sensors (default wheel_speed,imu,gnss) chooses what each car streams: its
# odometry and GNSS only by default, so that N cars measure the transport, admission, the durable log and the
# EKF rather than N radar pipelines (one car's radar SLAM costs ~0.09 of a core at real time, so a 2-core box runs
# out of CPU near 16-20 radar cars: `--sensors all` shows where). Binaries come from $FLEETSLAM_BUILD_DIR (default
# build/). A benchmark, not a test: it fails only when something breaks (the server dies), never on timing.
#
# JSON keys: streams, ack_p50_ms, ack_p99_ms (exact, over every message of every stream),
# refused (RESOURCE_EXHAUSTED refusals the server counted: server.limits), errors (streams that did not end OK),
# peak_rss_mb (the server's VmHWM), cpu_s (its user + system time while streaming), and: messages, acknowledged,
# messages_per_s, wall_s, reconnects, baseline_rss_mb, client_cpu_s, sensors, rate, duration_s.
set -euo pipefail
cd "$(dirname "$0")/.."
source bench/lib.sh

streams=200 duration=60 rate=1 sensors="wheel_speed,imu,gnss" scenario=urban-loop seed=1 config=config/server.yaml
durability="" keep="" json=0
usage() { sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --streams) streams="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --rate) rate="$2"; shift 2 ;;
    --sensors) sensors="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --config) config="$2"; shift 2 ;;
    --durability) durability="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    --json) json=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "bench/load.sh: unknown argument $1" >&2; usage >&2; exit 2 ;;
  esac
done
[[ "$streams" =~ ^[1-9][0-9]*$ ]] || { echo "bench/load.sh: --streams must be a positive integer" >&2; exit 2; }

build_dir="${FLEETSLAM_BUILD_DIR:-build}"
cli="$build_dir/bin/fleetslam" server="$build_dir/bin/fleetslam-server"
if [[ ! -x "$cli" || ! -x "$server" ]]; then
  echo "bench/load.sh: $cli or $server missing: run scripts/build.sh first" >&2
  exit 1
fi
log() { if [[ $json -eq 0 ]]; then echo "$@" >&2; fi; }

if [[ -n "$keep" ]]; then work="$keep"; mkdir -p "$work"; else work=$(mktemp -d /tmp/fleetslam-load.XXXXXX); fi
server_pid=""
cleanup() {
  if [[ -n "$server_pid" ]] && kill -0 "$server_pid" 2>/dev/null; then kill -TERM "$server_pid"; wait "$server_pid" || true; fi
  if [[ -z "$keep" ]]; then rm -rf "$work"; fi
}
trap cleanup EXIT

spec="$scenario:only=1"
[[ "$scenario" == urban-loop ]] && spec="urban-loop:vehicles=1,only=1"
log "== simulating one car: $spec, ${duration} s, seed $seed"
"$cli" sim --scenario "$spec" --seed "$seed" --duration "$duration" -o "$work/car.log" --json > "$work/sim.json"

log "== starting fleetslam-server"
bench_start_server "$work" "$config" ${durability:+--durability "$durability"}
ticks=$(getconf CLK_TCK)
cpu0=$(bench_cpu_ticks "$server_pid")
baseline_kb=$(bench_status_kb "$server_pid" VmRSS)

sensor_args=()
[[ "$sensors" != all ]] && sensor_args=(--sensors "$sensors")
log "== $streams streams at rate $rate from one client process to $addr (sensors: $sensors)"
start=$(date +%s.%N)
client_rc=0
# The client's own CPU: GNU time's user and system seconds, written to a file.
/usr/bin/time -f "%U %S" -o "$work/client.time" \
  "$cli" --server "$addr" replay "$work/car.log" --copies "$streams" --rate "$rate" "${sensor_args[@]}" \
  --no-progress --json > "$work/replay.json" 2> "$work/replay.err" || client_rc=$?
end=$(date +%s.%N)
kill -0 "$server_pid" 2>/dev/null || { echo "bench/load.sh: the server died; see $work/server.log" >&2; exit 1; }
[[ -s "$work/replay.json" ]] || { echo "bench/load.sh: the client failed: $(tail -3 "$work/replay.err")" >&2; exit 1; }

cpu1=$(bench_cpu_ticks "$server_pid")
hwm_kb=$(bench_status_kb "$server_pid" VmHWM)
"$cli" --server "$addr" status --json > "$work/status.json"
kill -TERM "$server_pid"
wait "$server_pid" || { echo "bench/load.sh: the server exited with status $?" >&2; exit 1; }
server_pid=""

python3 - "$work" "$streams" "$duration" "$rate" "$sensors" "$start" "$end" "$cpu0" "$cpu1" "$ticks" "$hwm_kb" \
  "$baseline_kb" "$client_rc" "$json" "$(nproc)" <<'PY'
import json, sys
(work, streams, duration, rate, sensors, start, end, cpu0, cpu1, ticks, hwm_kb, baseline_kb, client_rc, as_json,
 cores) = sys.argv[1:]
wall = float(end) - float(start)
replay = json.load(open(f"{work}/replay.json"))
status = json.load(open(f"{work}/status.json"))
user_s, sys_s = (float(x) for x in open(f"{work}/client.time").read().split()[-2:])
per_stream = replay["vehicles"].values()

out = {
    "streams": int(streams), "duration_s": float(duration), "rate": float(rate), "sensors": sensors,
    "cores": int(cores),
    "messages": replay["messages"], "acknowledged": replay["acknowledged"], "sent": replay["sent"],
    "messages_per_s": round(replay["sent"] / wall, 1), "wall_s": round(wall, 2),
    "ack_p50_ms": round(replay["ack_latency_ms"].get("p50", float("nan")), 2),
    "ack_p99_ms": round(replay["ack_latency_ms"].get("p99", float("nan")), 2),
    "ack_max_ms": round(replay["ack_latency_ms"].get("max", float("nan")), 2),
    "refused": int(status.get("security", {}).get("limit_refusals", 0)),
    "errors": sum(1 for v in per_stream if v["status"] != "OK"),
    "reconnects": sum(v["reconnects"] for v in per_stream),
    "rejected": replay["rejected"],
    "peak_rss_mb": round(int(hwm_kb) / 1024.0, 1), "baseline_rss_mb": round(int(baseline_kb) / 1024.0, 1),
    "cpu_s": round((int(cpu1) - int(cpu0)) / int(ticks), 2),
    "client_cpu_s": round(user_s + sys_s, 2), "client_exit": int(client_rc),
}
out["cpu_utilisation"] = round(out["cpu_s"] / wall, 2)
if as_json == "1":
    print(json.dumps(out))
else:
    for k, v in out.items():
        print(f"{k:<16} {v}")
PY

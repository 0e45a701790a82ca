#!/usr/bin/env bash
# End-to-end fleet benchmark: N simulated vehicles stream concurrently, at full speed, to one
# fleetslam-server on loopback, each through its own `fleetslam replay` client (its own process and gRPC
# channel, as N vehicles or gateways would). Prints one JSON object (--json) or a table.
#
#   bench/run.sh [--vehicles N] [--duration S] [--seed N] [--scenario NAME] [--config FILE]
#                [--rate R] [--max-in-flight M] [--durability log|none] [--keep DIR] [--json]
#                [--flood] [--flood-limit MSGS_PER_S]
#
# The fleet: NAME:vehicles=N,only=K for K = 1..N (default urban-loop: N cars spread evenly along its 2.1 km
# route, every log holding one car and the others driving in it as road users). Binaries come from
# $FLEETSLAM_BUILD_DIR (default build/; built with scripts/build.sh if missing). This is a benchmark, not a
# test: it fails only if something breaks (a server crash, a rejected message), never on timing.
#
# --rate and --max-in-flight are passed to every replay (default: 0 = full speed, 4096 unacknowledged);
# --durability overrides the config's server.durability (the store lives in the work directory).
# --flood (docs/security.md "Limits"): every client streams with its own vehicle token (a tokens file, plain text
# on loopback), and one more principal, "flooder", replays vehicle 1's log again (ids suffixed -flood) at full
# speed meanwhile; --flood-limit sets server.limits.max_messages_per_s_per_principal for the run (default: the
# config's). The flooder may be cut off (RESOURCE_EXHAUSTED): that is what is measured, not a failure. The JSON
# gains flood_messages_acknowledged, flood_status and flood_limit_refusals; the ack percentiles are the
# other clients'.
#
# Definitions (docs/performance.md):
#   scans_per_s      radar scans processed by the server / wall time of the streaming phase
#   realtime_factor  data duration of one vehicle / wall time: how many times faster than real time the
#                    server keeps up with the whole fleet of N vehicles streaming at once
#   ack_p50_ms/p99   acknowledgement latency over every message of every client (replay --json); with
#                    several clients merged from their histograms (20 buckets per decade, +-6 %)
#   peak_rss_mb      the server's VmHWM at the end; cpu_s its user + system time while streaming
#   km               true distance driven by all vehicles; mb_per_km = peak_rss_mb / km, cpu_s_per_km = cpu_s / km;
#                    incremental_mb_per_km = (peak_rss_mb - baseline_rss_mb) / km, baseline = RSS once ready
set -euo pipefail
cd "$(dirname "$0")/.."
source bench/lib.sh

vehicles=1 duration=240 seed=1 scenario=urban-loop config=config/server.yaml keep="" json=0 rate=0 in_flight=4096
durability="" flood=0 flood_limit=""
usage() { sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --vehicles) vehicles="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --config) config="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    --rate) rate="$2"; shift 2 ;;
    --max-in-flight) in_flight="$2"; shift 2 ;;
    --durability) durability="$2"; shift 2 ;;
    --json) json=1; shift ;;
    --flood) flood=1; shift ;;
    --flood-limit) flood_limit="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "bench/run.sh: unknown argument $1" >&2; usage >&2; exit 2 ;;
  esac
done
[[ "$vehicles" =~ ^[1-9][0-9]*$ ]] || { echo "bench/run.sh: --vehicles must be a positive integer" >&2; exit 2; }

build_dir="${FLEETSLAM_BUILD_DIR:-build}"
cli="$build_dir/bin/fleetslam" server="$build_dir/bin/fleetslam-server"
if [[ ! -x "$cli" || ! -x "$server" ]]; then
  if [[ -n "${FLEETSLAM_BUILD_DIR:-}" ]]; then
    cmake --build "$build_dir" --target fleetslam fleetslam-server >&2
  else
    scripts/build.sh --target fleetslam fleetslam-server >&2
  fi
fi
log() { if [[ $json -eq 0 ]]; then echo "$@" >&2; fi; }

if [[ -n "$keep" ]]; then work="$keep"; mkdir -p "$work"; else work=$(mktemp -d /tmp/fleetslam-bench.XXXXXX); fi
server_pid=""
cleanup() {
  if [[ -n "$server_pid" ]] && kill -0 "$server_pid" 2>/dev/null; then kill -TERM "$server_pid"; wait "$server_pid" || true; fi
  if [[ -z "$keep" ]]; then rm -rf "$work"; fi
}
trap cleanup EXIT

log "== simulating $vehicles vehicle(s): $scenario, ${duration} s each, seed $seed"
for k in $(seq 1 "$vehicles"); do
  spec="$scenario:only=$k"
  [[ "$scenario" == urban-loop ]] && spec="urban-loop:vehicles=$vehicles,only=$k"
  "$cli" sim --scenario "$spec" --seed "$seed" --duration "$duration" -o "$work/v$k.log" --json > "$work/sim$k.json"
done

token_args=()
if [[ $flood -eq 1 ]]; then
  log "== tokens: one vehicle principal per client, and the flooder"
  rm -f "$work/tokens.yaml"
  for k in $(seq 1 "$vehicles"); do
    ids=$(python3 -c "import json,sys; print(' '.join(json.load(open(sys.argv[1]))['vehicle_ids']))" "$work/sim$k.json")
    # shellcheck disable=SC2086 # one scope argument per vehicle id
    "$cli" token add --file "$work/tokens.yaml" --role vehicle --name "client-$k" --scope $ids > "$work/token$k" 2>/dev/null
  done
  ids=$(python3 -c "import json,sys; print(' '.join(i + '-flood' for i in json.load(open(sys.argv[1]))['vehicle_ids']))" "$work/sim1.json")
  # shellcheck disable=SC2086
  "$cli" token add --file "$work/tokens.yaml" --role vehicle --name flooder --scope $ids > "$work/token-flood" 2>/dev/null
  "$cli" token add --file "$work/tokens.yaml" --role operator --name bench > "$work/tokenops" 2>/dev/null
  token_args=(--tokens "$work/tokens.yaml")
  if [[ -n "$flood_limit" ]]; then
    python3 - "$config" "$work/config.yaml" "$flood_limit" <<'PY'
import sys, yaml
c = yaml.safe_load(open(sys.argv[1])) or {}
c.setdefault("server", {}).setdefault("limits", {})["max_messages_per_s_per_principal"] = float(sys.argv[3])
yaml.safe_dump(c, open(sys.argv[2], "w"))
PY
    config="$work/config.yaml"
  fi
fi

log "== starting fleetslam-server"
bench_start_server "$work" "$config" ${durability:+--durability "$durability"} "${token_args[@]}"
ticks=$(getconf CLK_TCK)
cpu_ticks() { bench_cpu_ticks "$server_pid"; }
cpu0=$(cpu_ticks)
baseline_kb=$(bench_status_kb "$server_pid" VmRSS)

log "== streaming $vehicles client(s) concurrently to $addr"
start=$(date +%s.%N)
pids=()
# The CLI's connection arguments for client K (or "ops"): the server, and its token with --flood.
connect() {
  connection=(--server "$addr")
  if [[ $flood -eq 1 ]]; then connection+=(--token "$(cat "$work/token$1")"); fi
}
for k in $(seq 1 "$vehicles"); do
  connect "$k"
  "$cli" "${connection[@]}" replay "$work/v$k.log" --rate "$rate" --max-in-flight "$in_flight" \
    --no-progress --json > "$work/replay$k.json" 2> "$work/replay$k.err" &
  pids+=($!)
done
flood_pid=""
if [[ $flood -eq 1 ]]; then
  "$cli" --server "$addr" --token "$(cat "$work/token-flood")" replay "$work/v1.log" --id-suffix -flood --rate 0 \
    --no-progress --json > "$work/replay-flood.json" 2> "$work/replay-flood.err" &
  flood_pid=$!
fi
failed=0
for k in "${!pids[@]}"; do
  if ! wait "${pids[$k]}"; then failed=1; echo "bench/run.sh: client $((k + 1)) failed: $(cat "$work/replay$((k + 1)).err")" >&2; fi
done
end=$(date +%s.%N)
[[ $failed -eq 0 ]] || exit 1
flood_rc=0
if [[ -n "$flood_pid" ]]; then wait "$flood_pid" || flood_rc=$?; fi
kill -0 "$server_pid" 2>/dev/null || { echo "bench/run.sh: the server died; see $work/server.log" >&2; exit 1; }

cpu1=$(cpu_ticks)
hwm_kb=$(bench_status_kb "$server_pid" VmHWM)
rss_kb=$(bench_status_kb "$server_pid" VmRSS)
connect ops
"$cli" "${connection[@]}" status --json > "$work/status.json"
kill -TERM "$server_pid"
wait "$server_pid" || { echo "bench/run.sh: the server exited with status $?" >&2; exit 1; }
server_pid=""

python3 - "$work" "$vehicles" "$duration" "$start" "$end" "$cpu0" "$cpu1" "$ticks" "$hwm_kb" "$rss_kb" "$json" \
  "$scenario" "$seed" "$(nproc)" "$baseline_kb" "$rate" "$in_flight" "$flood" "$flood_rc" <<'PY'
import glob, json, math, sys
(work, n, duration, start, end, cpu0, cpu1, ticks, hwm_kb, rss_kb, as_json, scenario, seed, cores, baseline_kb, rate,
 in_flight, flood, flood_rc) = sys.argv[1:]
n, duration, wall = int(n), float(duration), float(end) - float(start)
cpu_s = (int(cpu1) - int(cpu0)) / int(ticks)
status = json.load(open(f"{work}/status.json"))
sims = [json.load(open(f"{work}/sim{k}.json")) for k in range(1, n + 1)]
replays = [json.load(open(f"{work}/replay{k}.json")) for k in range(1, n + 1)]
km = sum(sum(s["distance_m"].values()) for s in sims) / 1000.0
scans = sum(int(v["scans_processed"]) for v in status["vehicles"])  # protobuf JSON: 64-bit integers are strings
messages = sum(r["sent"] for r in replays)

def percentile(q):
    if n == 1:  # exact, from the one client
        return replays[0]["ack_latency_ms"].get(f"p{int(q * 100)}", float("nan"))
    buckets = {}  # upper edge -> count, merged over the clients
    for r in replays:
        for upper, count in r["ack_latency_ms"].get("histogram", []):
            key = round(math.log10(upper) * 20)
            buckets[key] = buckets.get(key, 0) + count
    total, seen = sum(buckets.values()), 0
    for key in sorted(buckets):
        seen += buckets[key]
        if seen >= q * total:
            return 10 ** ((key - 0.5) / 20)  # the bucket's geometric centre
    return float("nan")

peak_mb, baseline_mb = int(hwm_kb) / 1024.0, int(baseline_kb) / 1024.0
out = {
    "scenario": scenario, "seed": int(seed), "vehicles": n, "duration_s": duration, "cores": int(cores),
    "rate": float(rate), "max_in_flight": int(in_flight),
    "messages": messages, "scans": scans,
    "detections_inserted": sum(int(v["detections_inserted"]) for v in status["vehicles"]),
    "wall_s": round(wall, 3), "scans_per_s": round(scans / wall, 1), "messages_per_s": round(messages / wall, 1),
    "realtime_factor": round(duration / wall, 2), "vehicle_seconds_per_s": round(n * duration / wall, 2),
    "ack_p50_ms": round(percentile(0.50), 3), "ack_p99_ms": round(percentile(0.99), 3),
    "ack_max_ms": round(max(r["ack_latency_ms"].get("max", 0.0) for r in replays), 3),
    "peak_rss_mb": round(peak_mb, 1), "baseline_rss_mb": round(baseline_mb, 1),
    "final_rss_mb": round(int(rss_kb) / 1024.0, 1),
    "cpu_s": round(cpu_s, 2), "cpu_utilisation": round(cpu_s / wall, 2),
    "km": round(km, 3), "cpu_s_per_km": round(cpu_s / km, 2) if km > 0 else None,
    "mb_per_km": round(peak_mb / km, 1) if km > 0 else None,
    "incremental_mb_per_km": round((peak_mb - baseline_mb) / km, 1) if km > 0 else None,
    "rejected": sum(r["rejected"] for r in replays),
}
if flood == "1":
    try:
        f = json.load(open(f"{work}/replay-flood.json"))
        out["flood_messages_acknowledged"] = f.get("acknowledged", f.get("sent"))
    except (OSError, ValueError):
        out["flood_messages_acknowledged"] = None
    err = open(f"{work}/replay-flood.err").read().strip().splitlines()
    out["flood_status"] = "ok" if flood_rc == "0" else (err[-1] if err else f"exit {flood_rc}")
    out["flood_limit_refusals"] = int(status.get("security", {}).get("limit_refusals", 0))
if as_json == "1":
    print(json.dumps(out))
else:
    rows = [("vehicles (concurrent clients)", n), ("data per vehicle", f"{duration:.0f} s"), ("km driven (all)", f"{km:.2f}"),
            ("messages / radar scans", f"{messages} / {scans}"), ("wall time (streaming)", f"{wall:.2f} s"),
            ("scans per second", f"{scans / wall:.0f}"), ("realtime factor", f"{duration / wall:.1f} x"),
            ("ack latency p50 / p99", f"{out['ack_p50_ms']:.2f} / {out['ack_p99_ms']:.2f} ms"),
            ("server peak RSS (baseline)", f"{peak_mb:.0f} MB ({baseline_mb:.0f} MB)"), ("server CPU", f"{cpu_s:.1f} s ({cpu_s / wall:.2f} cores of {cores})"),
            ("CPU per km", f"{out['cpu_s_per_km']} s"), ("memory per km (peak RSS / km)", f"{out['mb_per_km']} MB"),
            ("memory per km above baseline", f"{out['incremental_mb_per_km']} MB")]
    width = max(len(r[0]) for r in rows)
    for name, value in rows:
        print(f"{name:<{width}}  {value}")
PY

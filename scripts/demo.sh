#!/usr/bin/env bash
# The fleetslam demo, end to end on the embedded defaults:
#   1. installs what is missing and builds;
#   2. simulates a two-car drive round a town block (radar rig, wheel speed, IMU, GNSS) into out/drive.log;
#   3. writes throw-away certificates (scripts/dev-certs.sh) and an operator token (fleetslam token add), and
#      starts fleetslam-server with TLS and that tokens file on a free loopback port (docs/security.md);
#   4. streams the drive through the real CLI client over gRPC and TLS (acknowledged, resumable);
#   5. queries the results and writes them to out/: map.png, map.pgm + map.yaml, trajectory_<vehicle>.tum,
#      summary.json, boundaries.geojson, pose_graph.g2o, and the saved state out/state/demo.fsstate (LoadState or
#      `fleetslam-server --load-state` brings the map back);
#   6. prints a short summary and stops the server cleanly (SIGTERM, exit status checked).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh --target fleetslam-server fleetslam

out=out
mkdir -p "$out"
rm -f "$out"/map.* "$out"/trajectory_*.tum "$out"/summary.json "$out"/server.addr "$out"/pose_graph.g2o "$out"/state/demo.fsstate
# The server's durable store of an earlier demo: its vehicles' trajectories are finished, so a second run would
# recover them and refuse the drive. Each demo starts from an empty store.
rm -f "$out"/state/fleetslam.db "$out"/state/fleetslam.db-wal "$out"/state/fleetslam.db-shm
cli=build/bin/fleetslam

echo "== simulating the drive"
"$cli" sim --scenario demo-loop --seed 1 -o "$out/drive.log" --truth "$out/truth.json"

echo "== dev certificates (a throw-away CA in $out/certs: for the demo only, docs/security.md)"
scripts/dev-certs.sh "$out/certs" >/dev/null
export FLEETSLAM_TLS_CA="$out/certs/ca.pem"  # the CLI verifies the server's certificate against it
rm -f "$out/tokens.yaml"
FLEETSLAM_TOKEN=$("$cli" token add --file "$out/tokens.yaml" --role operator --name demo-operator 2>/dev/null)
export FLEETSLAM_TOKEN                       # sent with every call (the file keeps only its hash)

echo "== starting fleetslam-server (TLS, tokens)"
build/bin/fleetslam-server --config config/server.yaml --listen 127.0.0.1:0 --ready-file "$out/server.addr" \
  --state-dir "$out/state" --tls-cert "$out/certs/server.pem" --tls-key "$out/certs/server.key" \
  --tokens "$out/tokens.yaml" > "$out/server.log" 2>&1 &
server_pid=$!
cleanup() { if kill -0 "$server_pid" 2>/dev/null; then kill -TERM "$server_pid"; wait "$server_pid" || true; fi; }
trap cleanup EXIT
for _ in $(seq 1 300); do
  [[ -s "$out/server.addr" ]] && break
  kill -0 "$server_pid" 2>/dev/null || { echo "demo: the server exited; see $out/server.log" >&2; exit 1; }
  sleep 0.1
done
[[ -s "$out/server.addr" ]] || { echo "demo: the server did not become ready; see $out/server.log" >&2; exit 1; }
addr=$(cat "$out/server.addr")
echo "   serving on $addr"

echo "== streaming the drive"
"$cli" --server "$addr" replay "$out/drive.log" --finish

echo "== final pose-graph optimisation (loop closures, GNSS priors; the map reassembled from submaps)"
"$cli" --server "$addr" optimize

echo "== querying results"
"$cli" --server "$addr" status
"$cli" --server "$addr" export --out "$out"
for v in $("$cli" --server "$addr" vehicles --json | python3 -c 'import json,sys; print(" ".join(v["vehicle_id"] for v in json.load(sys.stdin)["vehicles"]))'); do
  "$cli" --server "$addr" pose "$v"
  "$cli" --server "$addr" boundaries "$v"
done
"$cli" --server "$addr" boundaries --map default --format geojson -o "$out/boundaries.geojson"
"$cli" --server "$addr" export-pose-graph -o "$out/pose_graph.g2o"
"$cli" --server "$addr" save-state demo.fsstate

echo "== stopping the server"
kill -TERM "$server_pid"
if wait "$server_pid"; then echo "   server drained and exited cleanly"; else echo "demo: server exit status $?" >&2; exit 1; fi
trap - EXIT

python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
m = s["map"]
print()
print(f"fleetslam demo: {s['vehicles']} vehicles, {s['scans_ingested']} radar scans ingested, "
      f"{s['poses']} poses, {s['detections_inserted']} detections mapped, {s['distance_travelled_m']:.0f} m driven")
print(f"map: {m['width']} x {m['height']} cells at {m['resolution_m']} m "
      f"(origin {m['origin_x_m']:.1f}, {m['origin_y_m']:.1f}); poses from {s['pose_source'].lower().replace('_', ' ')}")
print("products in out/: map.png, map.pgm + map.yaml, " +
      ", ".join(f"trajectory_{v}.tum" for v in s["per_vehicle"]) + ", boundaries.geojson (WGS84), pose_graph.g2o, summary.json, state/demo.fsstate")
PY

#!/usr/bin/env bash
# Radar SLAM on the real whole-drive radar extracts (docs/datasets.md, docs/radar-frontend.md): every nuScenes
# sweeps scene and RadarScenes sequence 105, each with the car's odometry inputs and radar only
# (`dataset ... --radar-only`), through `fleetslam run` with one configuration, then `fleetslam eval
# trajectory` against the dataset's reference. Prints one JSON object per run and a Markdown table of all of
# them (every case, not the best). An evaluation, not a test: it fails only when a step does.
#
#   bench/radar_drives.sh [--config FILE] [--work DIR]
#
# The extracts are read from $FLEETSLAM_SHARED_DATA (default ../shared/data); binaries from
# $FLEETSLAM_BUILD_DIR (default build/). The CLI binary is copied into the work directory first, so a rebuild
# during the evaluation does not change it halfway.
set -euo pipefail
cd "$(dirname "$0")/.."

config="" work=/tmp/fleetslam-radar-drives
while [[ $# -gt 0 ]]; do
  case "$1" in
    --config) config="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench/radar_drives.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
build_dir="${FLEETSLAM_BUILD_DIR:-build}"
data="${FLEETSLAM_SHARED_DATA:-../shared/data}"
[[ -x "$build_dir/bin/fleetslam" ]] || { echo "bench/radar_drives.sh: build $build_dir first (scripts/build.sh)" >&2; exit 1; }
mkdir -p "$work"
cli="$work/fleetslam"
cp "$build_dir/bin/fleetslam" "$cli"
config_args=()
[[ -n "$config" ]] && config_args=(--config "$config")

drives=()
for scene in "$data"/nuscenes-radar-sweeps/scene-*; do [[ -d "$scene" ]] && drives+=("nuscenes-sweeps:$scene"); done
[[ -d "$data/radarscenes/105" ]] && drives+=("radarscenes:$data/radarscenes/105")
[[ ${#drives[@]} -gt 0 ]] || { echo "bench/radar_drives.sh: no extracts under $data (set FLEETSLAM_SHARED_DATA)" >&2; exit 1; }

results="$work/results.jsonl"
: > "$results"
for entry in "${drives[@]}"; do
  format="${entry%%:*}" dir="${entry#*:}"
  name="$format-$(basename "$dir")"
  for inputs in odometry radar-only; do
    tag="$name-$inputs" extra=()
    [[ "$inputs" == radar-only ]] && extra=(--radar-only)
    "$cli" dataset "$format" "$dir" -o "$work/$tag.log" --reference "$work/$name.tum" "${extra[@]}" > /dev/null
    rm -rf "$work/run-$tag"
    "$cli" run "$work/$tag.log" --out "$work/run-$tag" "${config_args[@]}" --json > "$work/run-$tag.json"
    estimate=$(ls "$work/run-$tag"/trajectory_*.tum | head -1)
    "$cli" eval trajectory --reference "$work/$name.tum" --estimate "$estimate" --json > "$work/eval-$tag.json"
    /usr/bin/python3 - "$name" "$inputs" "$work/run-$tag.json" "$work/eval-$tag.json" >> "$results" <<'PY'
import json, sys
drive, inputs, run, ev = sys.argv[1], sys.argv[2], json.load(open(sys.argv[3])), json.load(open(sys.argv[4]))
print(json.dumps({"drive": drive, "inputs": inputs,
                  "length_m": ev["reference_length_m"], "ate_m": ev["ate_rmse_m"],
                  "ate_pct": 100 * ev["ate_rmse_m"] / max(ev["reference_length_m"], 1e-9),
                  "drift_pct": ev["drift_pct"], "segment_drift_pct": ev["segment_drift_pct"],
                  "segment_drift_rot_deg_per_100m": ev["segment_drift_rot_deg_per_100m"],
                  "rpe_trans_m": ev["rpe_trans_m"], "rpe_rot_deg": ev["rpe_rot_deg"],
                  "realtime_factor": run["realtime_factor"]}))
PY
    tail -1 "$results"
  done
done
/usr/bin/python3 - "$results" <<'PY'
import json, sys
f = lambda v, d=2: "n/a" if v is None else f"{v:.{d}f}"
print("\n| drive | inputs | length | ATE | ATE % of length | drift (100 m) | KITTI segment drift | rot per 100 m | RPE 1 s | real-time factor |")
print("|---|---|---|---|---|---|---|---|---|---|")
for line in open(sys.argv[1]):
    r = json.loads(line)
    print(f"| {r['drive']} | {r['inputs']} | {r['length_m']:.0f} m | {r['ate_m']:.2f} m | {r['ate_pct']:.2f} % | "
          f"{f(r['drift_pct'])} % | {f(r['segment_drift_pct'])} % | {f(r['segment_drift_rot_deg_per_100m'])}° | "
          f"{r['rpe_trans_m']:.3f} m / {r['rpe_rot_deg']:.2f}° | {r['realtime_factor']:.1f}× |")
PY

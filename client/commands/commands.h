// The `fleetslam` CLI's commands. cli_main.cc parses the command line (CLI11 lives only there) and calls one
// of these with plain option structs; each returns the process exit code:
//   0 success, 1 the server or a file answered with an error, 2 bad usage, 3 replay finished with rejections.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fleetslam/v1/service.pb.h"

namespace fleetslam::cli {

struct Global {
  std::string server = "127.0.0.1:50051";
  int connect_timeout_ms = 5000;
  bool json = false;
  // How to reach a secured server (client/fleet_client.h ConnectionOptions; docs/security.md): --tls-ca,
  // --tls-cert, --tls-key, --token or $FLEETSLAM_TLS_CA, $FLEETSLAM_TLS_CERT, $FLEETSLAM_TLS_KEY, $FLEETSLAM_TOKEN.
  std::string tls_ca;
  std::string tls_cert;
  std::string tls_key;
  std::string token;
};

int ShowStatus(const Global& g);
// grpc.health.v1 check: exit 0 when the server is SERVING (for container health checks).
int Health(const Global& g);
int Vehicles(const Global& g, const std::string& map_id);
int Register(const Global& g, const std::string& vehicle_file, const std::string& from_log);
int Pose(const Global& g, const std::string& vehicle_id);
int Objects(const Global& g, const std::string& vehicle_id);
// RunFinalOptimization of a map.
int Optimize(const Global& g, const std::string& map_id);
// ExportPoseGraph of a map, written to `out` (g2o text).
int ExportPoseGraph(const Global& g, const std::string& map_id, const std::string& out);
int Trajectory(const Global& g, const std::string& vehicle_id, const std::string& format, const std::string& out);
struct MapOptions {
  std::string map_id;
  std::string region;  // "min_x,min_y,max_x,max_y" in metres, empty = everything
  double resolution_m = 0.0;
  std::string format = "png";
  std::string out;
  std::string live_vehicle_id;  // the vehicle's live grid (MAP_LAYER_LIVE) instead of the global map
};
int Map(const Global& g, const MapOptions& o);
// `boundaries VEHICLE` or `boundaries --map MAP [--region ...]`: GetRoadBoundaries as a table, JSON or GeoJSON.
struct BoundariesOptions {
  std::string vehicle_id;  // exactly one of vehicle_id and map_id
  std::string map_id;
  std::string region;      // "min_x,min_y,max_x,max_y" in metres (map queries), empty = everything
  std::string format = "table";  // table | json | geojson
  std::string out;         // empty or "-" = standard output
};
int Boundaries(const Global& g, const BoundariesOptions& o);
// `merged-view EGO --radius R [--format table|png -o FILE]`: GetMergedView (docs/fleet.md "Merged views") as a
// table (or with --json the response, its grid's cells left out); png also writes the picture
// (client/merged_view_image.h) to `out`.
struct MergedViewCommandOptions {
  std::string ego_vehicle_id;
  double radius_m = 50.0;
  std::string format = "table";  // table | png
  std::string out;
};
int ShowMergedView(const Global& g, const MergedViewCommandOptions& o);
// `warnings EGO [--follow] [--radius R]`: the ego's collision warnings now (GetMergedView), or with --follow
// each change as it arises (Subscribe) until interrupted, the server ends, or max_updates (> 0) were printed.
struct WarningsCommandOptions {
  std::string ego_vehicle_id;
  bool follow = false;
  double radius_m = 100.0;
  uint64_t max_updates = 0;
};
int Warnings(const Global& g, const WarningsCommandOptions& o);
int Finish(const Global& g, const std::string& vehicle_id);
// `export-octomap --map MAP -o FILE.bt`: the map's 3D occupancy (ExportOctoMap) as an OctoMap binary file.
int ExportOctoMap(const Global& g, const std::string& map_id, const std::string& out);
int Export(const Global& g, const std::string& map_id, const std::string& out_dir);
// How each vehicle of the map is placed in its frame (docs/fleet.md); merges.json's content for `run`/`export`.
int Merges(const Global& g, const std::string& map_id);
nlohmann::json MergesJson(const std::string& map_id, const std::vector<v1::VehicleStatus>& vehicles);
// SaveState / LoadState: `path` is on the server, relative to its server.state_dir.
int SaveState(const Global& g, const std::string& path);
int LoadState(const Global& g, const std::string& path);

// How the vehicles of a log are registered (replay and run): `id_suffix` is appended to every vehicle id (the
// same vehicle driving again next to its restored trajectory needs a new session id), and `localize`
// registers them in SESSION_MODE_LOCALIZATION (they localise in the existing map without changing it).
struct LogVehicleOptions {
  std::string id_suffix;
  bool localize = false;
};

struct ReplayOptions {
  std::string log;
  double rate = 0.0;
  bool progress = true;
  bool finish = false;
  uint64_t max_in_flight = 4096;
  int max_attempts = 12;      // stream attempts per vehicle (StreamOptions, client/fleet_client.h)
  int backoff_max_ms = 5000;  // the longest wait between them
  LogVehicleOptions vehicles;
  // Load tests (bench/load.sh): every vehicle of the log is streamed `copies` times at once, as vehicles
  // ID-1 .. ID-N (after id_suffix), each on its own stream of the one channel.
  int copies = 1;
  // Only these payloads (radar_scan, wheel_speed, imu, gnss, point_cloud) are streamed; empty: all. The others'
  // seqs are left out (gaps are allowed).
  std::vector<std::string> sensors;
};
int Replay(const Global& g, const ReplayOptions& o);

struct SimOptions {
  bool list = false;
  std::string scenario = "demo-loop";
  uint64_t seed = 1;
  std::string out;
  std::string truth;
  double duration_s = 0.0;  // 0 = the scenario's own
};
int Sim(const Global& g, const SimOptions& o);

struct RunOptions {
  std::string log;
  std::string config;
  std::string out;
  int threads = 0;  // 0 = the config's engine.worker_threads
  std::string load_state;  // a saved state to start from (fleetslam-server --load-state)
  std::string save_state;  // where to save the state at the end
  std::string debug_dir;   // pictures and tables of each vehicle's pose graph (client/debug_products.h)
  LogVehicleOptions vehicles;
};
int Run(const Global& g, const RunOptions& o);

struct EvalOptions {
  std::string reference;   // truth file (JSON) or TUM trajectory
  std::string estimate;    // TUM trajectory, or relative-pose JSON for merge
  std::string vehicle;     // which vehicle of a truth file
  std::string map_dir;     // directory with map.yaml + map.pgm
  std::string run_dir;     // directory written by `fleetslam run`
  // eval trajectory of a localisation: the map's own trajectory (estimate, and its truth when not in
  // `reference`), for the error relative to the map (trajectory_metrics.h, EvaluateMapRelative).
  std::string map_estimate;
  std::string map_reference;
  std::string map_vehicle;
  double tolerance_m = 0.5;
  double rpe_delta_s = 1.0;
  double segment_m = 100.0;
};
int EvalTrajectory(const Global& g, const EvalOptions& o);
int EvalMap(const Global& g, const EvalOptions& o);
int EvalMerge(const Global& g, const EvalOptions& o);
int EvalBoundaries(const Global& g, const EvalOptions& o);
// `eval map-agreement`: a log's scans mapped at the reference and at the aligned estimated trajectory, and the
// two maps' occupied cells compared within a tolerance (client/map_agreement_maps.h, core/eval/map_agreement.h).
struct EvalMapAgreementOptions {
  std::string log;
  std::string reference;  // TUM
  std::string estimate;   // TUM
  std::string vehicle;    // the log's vehicle; empty = its only one
  double resolution_m = 0.05;
  double tolerance_m = 0.1;
  std::string png_dir;    // reference.png, estimate.png, overlay.png; empty = none
};
int EvalMapAgreement(const Global& g, const EvalMapAgreementOptions& o);

// `eval warnings`: the collision warnings of a run's warnings.json against the simulator's truth (lead time,
// false warnings, TTC error; core/eval/warning_metrics.h).
struct EvalWarningsOptions {
  std::string reference;  // truth file
  std::string run_dir;    // directory of fleetslam run --out with warnings.json
  std::string ego;        // only this ego (default: every ego of the file)
  double corridor_half_width_m = 1.5;
  double window_s = 3.0;
};
int EvalWarnings(const Global& g, const EvalWarningsOptions& o);

// `eval doppler`: Doppler ego-velocity and static / dynamic labels of a converted dataset log against the
// ground truth it carries (core/dataset/doppler_eval.h).
struct EvalDopplerOptions {
  std::string log;
  double eval_range_m = 50.0;  // labels scored within this range of the vehicle
  bool per_radar = false;      // one cycle per radar scan instead of all radars of a dataset cycle
  std::string config;          // server configuration whose engine.frontend (and cycle span) to evaluate
  std::string detections_csv;  // write every scored detection (truth, prediction, residual) to this CSV
};
int EvalDoppler(const Global& g, const EvalDopplerOptions& o);

// `dataset <format>`: converters from public datasets to logs (exit 3: written, but some records would be
// rejected by a server with the default limits).
struct DatasetOptions {
  std::string dir;        // the dataset extract
  std::string scene;      // which scene when the tables hold several
  std::string out;        // the log to write
  std::string reference;  // ground-truth trajectory (TUM) to write; empty = none
  bool radar_only = false;  // whole drives: leave the odometry inputs (wheel speed, IMU) out of the log
};
int DatasetNuScenes(const Global& g, const DatasetOptions& o);
// `dataset nuscenes-sweeps` and `dataset radarscenes`: whole drives (core/dataset/recorded_drive.h); `scene`
// is not used.
int DatasetNuScenesSweeps(const Global& g, const DatasetOptions& o);
int DatasetRadarScenes(const Global& g, const DatasetOptions& o);
// `dataset carmen`: a CARMEN laser log (gz) with odometry from its reference poses (docs/datasets.md).
struct DatasetCarmenOptions {
  std::string log;        // *.log.gz or *.log
  std::string out;        // the log to write
  std::string reference;  // reference trajectory (TUM) to write; empty = none
  uint32_t odom_noise_seed = 0;  // 0 = noise-free odometry
  double odom_rate_hz = 20.0;
  // A harsher odometry than the default model: the gyro bias's and the wheel scale error's magnitudes (the
  // seed still draws their signs and every noise sample); negative = the model's default range.
  double gyro_bias_degps = -1.0;
  double scale_error = -1.0;
  // A fleet from one log (client/dataset/carmen_log.h, CarmenFleetOptions): K vehicles on overlapping stretches.
  int vehicles = 1;
  double overlap = 0.2;
  int64_t unknown_frames_seed = -1;  // >= 0: each vehicle in its own frame, drawn from this seed
  std::string truth;                 // the fleet's truth file (client/dataset/carmen_truth.h) to write; empty = none
};
int DatasetCarmen(const Global& g, const DatasetCarmenOptions& o);

// `token add|revoke|list --file FILE`: the server's tokens file (core/security/token_store.h). add prints the new
// token once (stdout; the file keeps only its SHA-256).
struct TokenOptions {
  std::string file;
  std::string role;                // vehicle | viewer | operator
  std::string name;
  std::vector<std::string> scope;  // vehicle: id prefixes; viewer: map ids or "*"; operator: none
};
int TokenAdd(const Global& g, const TokenOptions& o);
int TokenRevoke(const Global& g, const TokenOptions& o);
int TokenList(const Global& g, const TokenOptions& o);

// `web --listen HOST:PORT`: the live web map (client/commands/web_command.cc, docs/clients.md).
struct WebOptions {
  std::string listen = "127.0.0.1:8080";
  std::string ready_file;  // written with the page's URL once it is served (for scripts and tests)
  int threads = 16;        // HTTP requests served at once; each open page holds one for its events
};
int Web(const Global& g, const WebOptions& o);

struct OptimizeOptions {
  std::string file;
  std::string init = "chordal";     // chordal | file | odometry
  std::string objective = "sesync";  // sesync | chi2
  std::string ground_truth;          // reference trajectory for the ATE
  std::string out;                   // write the optimised graph (g2o)
  int max_iterations = 200;
  int threads = 1;
};
int OptimizeG2o(const Global& g, const OptimizeOptions& o);

}  // namespace fleetslam::cli

// fleetslam: the command-line client. One binary with subcommands (`fleetslam --help`); every command that
// talks to a server uses the same fleetslam.v1 API a fleet client does.
#include <CLI/CLI.hpp>
#include <cstdlib>

#include "client/commands/commands.h"
#include "core/sensor/rig.h"

int main(int argc, char** argv) {
  using namespace fleetslam::cli;
  CLI::App app{"fleetslam: client for the fleetslam radar SLAM service"};
  app.require_subcommand(1);
  Global g;
  if (const char* env = std::getenv("FLEETSLAM_SERVER")) g.server = env;
  app.add_option("--server", g.server, "server address HOST:PORT (default: $FLEETSLAM_SERVER or 127.0.0.1:50051)");
  app.add_option("--connect-timeout-ms", g.connect_timeout_ms, "how long to wait for the server")->capture_default_str();
  // Every command that connects uses these (docs/security.md); the environment gives the defaults.
  if (const char* env = std::getenv("FLEETSLAM_TLS_CA")) g.tls_ca = env;
  if (const char* env = std::getenv("FLEETSLAM_TLS_CERT")) g.tls_cert = env;
  if (const char* env = std::getenv("FLEETSLAM_TLS_KEY")) g.tls_key = env;
  if (const char* env = std::getenv("FLEETSLAM_TOKEN")) g.token = env;
  app.add_option("--tls-ca", g.tls_ca, "TLS: the CA that signed the server's certificate, PEM ($FLEETSLAM_TLS_CA)");
  app.add_option("--tls-cert", g.tls_cert, "mutual TLS: this client's certificate, PEM ($FLEETSLAM_TLS_CERT)");
  app.add_option("--tls-key", g.tls_key, "mutual TLS: the client certificate's key, PEM ($FLEETSLAM_TLS_KEY)");
  app.add_option("--token", g.token, "bearer token sent with every call (or $FLEETSLAM_TOKEN, the safer way: a "
                                     "command line is visible to other users of the machine)");
  app.set_version_flag("--version", FLEETSLAM_VERSION);
  int rc = 0;

  auto* status = app.add_subcommand("status", "server and per-vehicle session status");
  status->add_flag("--json", g.json, "machine-readable output");
  status->callback([&] { rc = ShowStatus(g); });

  std::string merges_map_id = "default";
  auto* merges = app.add_subcommand("merges", "how each vehicle of a map is placed in its frame: root, GNSS, merged by "
                                              "place recognition, or still in its own frame (docs/fleet.md)");
  merges->add_option("--map", merges_map_id, "map id (default: default)");
  merges->add_flag("--json", g.json, "machine-readable output (merges.json's format)");
  merges->callback([&] { rc = Merges(g, merges_map_id); });

  auto* health = app.add_subcommand("health", "grpc.health.v1 check; exit status 0 when SERVING");
  health->add_flag("--json", g.json, "machine-readable output");
  health->callback([&] { rc = Health(g); });

  std::string map_id;
  auto* vehicles = app.add_subcommand("vehicles", "list registered vehicles");
  vehicles->add_option("--map-id", map_id, "only vehicles of this map");
  vehicles->add_flag("--json", g.json, "machine-readable output");
  vehicles->callback([&] { rc = Vehicles(g, map_id); });

  std::string vehicle_file, from_log;
  auto* reg = app.add_subcommand("register", "register a vehicle and its sensor rig");
  reg->add_option("--vehicle", vehicle_file, "vehicle YAML (see config/vehicles/)")->check(CLI::ExistingFile);
  reg->add_option("--from-log", from_log, "register every vehicle named in a log's header")->check(CLI::ExistingFile);
  reg->add_flag("--json", g.json, "machine-readable output");
  reg->callback([&] { rc = Register(g, vehicle_file, from_log); });

  ReplayOptions replay;
  auto* rep = app.add_subcommand("replay", "stream a recorded log to the server, honouring acknowledgements");
  rep->add_option("log", replay.log, "fleetslam log file")->required()->check(CLI::ExistingFile);
  rep->add_option("--rate", replay.rate, "playback speed: 0 = as fast as the server takes it, 1 = real time")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  rep->add_option("--max-in-flight", replay.max_in_flight, "unacknowledged messages allowed per vehicle")
      ->check(CLI::PositiveNumber)->capture_default_str();
  rep->add_option("--max-attempts", replay.max_attempts,
                  "stream attempts per vehicle on UNAVAILABLE / RESOURCE_EXHAUSTED (a restarting server), resuming "
                  "each time; raise it to ride out a long recovery")
      ->check(CLI::PositiveNumber)->capture_default_str();
  rep->add_option("--backoff-max-ms", replay.backoff_max_ms,
                  "longest wait between attempts (exponential from 100 ms, full jitter)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  rep->add_flag("--finish", replay.finish, "finish each vehicle's trajectory afterwards");
  rep->add_flag("!--no-progress", replay.progress, "no progress bar");
  rep->add_flag("--json", g.json, "machine-readable summary");
  rep->add_option("--id-suffix", replay.vehicles.id_suffix, "append this to every vehicle id of the log");
  rep->add_option("--copies", replay.copies,
                  "load test: stream every vehicle N times at once, as ID-1 .. ID-N, on one channel")
      ->check(CLI::PositiveNumber);
  rep->add_option("--sensors", replay.sensors,
                  "stream only these payloads: radar_scan, wheel_speed, imu, gnss, point_cloud (default: all)")
      ->delimiter(',');
  rep->add_flag("--localize", replay.vehicles.localize,
                "register the vehicles for localization only: they localize in the existing map without changing it");
  rep->callback([&] { rc = Replay(g, replay); });

  std::string vehicle_id, format = "tum", out;
  auto* pose = app.add_subcommand("pose", "a vehicle's latest pose");
  pose->add_option("vehicle", vehicle_id, "vehicle id")->required();
  pose->add_flag("--json", g.json, "machine-readable output");
  pose->callback([&] { rc = Pose(g, vehicle_id); });

  std::string graph_map_id = fleetslam::kDefaultMapId, graph_out;
  auto* optimize = app.add_subcommand("optimize", "run the final pose-graph optimisation of a map (RunFinalOptimization)");
  optimize->add_option("--map", graph_map_id, "map id (default: default)");
  optimize->add_flag("--json", g.json, "machine-readable output");
  optimize->callback([&] { rc = Optimize(g, graph_map_id); });
  auto* export_graph = app.add_subcommand("export-pose-graph", "write a map's pose graph as g2o (ExportPoseGraph)");
  export_graph->add_option("--map", graph_map_id, "map id (default: default)");
  export_graph->add_option("-o,--out", graph_out, "output .g2o file")->required();
  export_graph->add_flag("--json", g.json, "machine-readable output");
  export_graph->callback([&] { rc = ExportPoseGraph(g, graph_map_id, graph_out); });
  auto* objects = app.add_subcommand("objects", "the moving objects a vehicle's radars see (latest cycle)");
  objects->add_option("vehicle", vehicle_id, "vehicle id")->required();
  objects->add_flag("--json", g.json, "machine-readable output");
  objects->callback([&] { rc = Objects(g, vehicle_id); });

  MergedViewCommandOptions merged_view;
  auto* mv = app.add_subcommand(
      "merged-view",
      "what the vehicles of a vehicle's map see around it, merged into its frame: the fused live grid, every "
      "vehicle's moving objects and the vehicles themselves (with source, age, covariance), forward collision "
      "warnings (TTC, safe gap), and the vehicles left out and why (docs/fleet.md \"Merged views\")");
  mv->add_option("ego", merged_view.ego_vehicle_id, "the ego vehicle's id")->required();
  mv->add_option("--radius", merged_view.radius_m, "half side of the view's square, metres")
      ->check(CLI::PositiveNumber)->capture_default_str();
  mv->add_option("--format", merged_view.format, "table | png (the picture, heading up, to -o)")
      ->check(CLI::IsMember({"table", "png"}))->capture_default_str();
  mv->add_option("-o,--out", merged_view.out, "the PNG file (with --format png)");
  mv->add_flag("--json", g.json, "machine-readable output (the response; the grid's cells left out)");
  mv->callback([&] { rc = ShowMergedView(g, merged_view); });

  WarningsCommandOptions warnings;
  auto* wc = app.add_subcommand(
      "warnings",
      "a vehicle's forward collision warnings (TTC, safe gap; also of objects only other vehicles see): now, or "
      "with --follow every one as it arises, changes level or clears (docs/fleet.md \"Warnings as they arise\")");
  wc->add_option("ego", warnings.ego_vehicle_id, "the ego vehicle's id")->required();
  wc->add_flag("--follow", warnings.follow, "keep printing each change until interrupted (Subscribe)");
  wc->add_option("--radius", warnings.radius_m, "without --follow: the merged view's radius, metres")
      ->check(CLI::PositiveNumber)->capture_default_str();
  wc->add_option("--max-updates", warnings.max_updates, "with --follow: stop after this many updates (0: never)")
      ->capture_default_str();
  wc->add_flag("--json", g.json, "machine-readable output (with --follow: one WarningUpdate per line)");
  wc->callback([&] { rc = Warnings(g, warnings); });

  auto* traj = app.add_subcommand("trajectory", "a vehicle's trajectory");
  traj->add_option("vehicle", vehicle_id, "vehicle id")->required();
  traj->add_option("--format", format, "tum | json")->check(CLI::IsMember({"tum", "json"}))->capture_default_str();
  traj->add_option("-o,--out", out, "output file (default: standard output)");
  traj->callback([&] { rc = Trajectory(g, vehicle_id, format, out); });

  MapOptions map;
  auto* mapc = app.add_subcommand("map", "export an occupancy map (PNG, PGM + map_server YAML, or cells as JSON)");
  mapc->add_option("--map-id", map.map_id, "map id (default: default)");
  mapc->add_option("--region", map.region, "min_x,min_y,max_x,max_y in world metres (default: all mapped)");
  mapc->add_option("--resolution", map.resolution_m, "cell size, a multiple of the map's (default: native)");
  mapc->add_option("--format", map.format, "png | pgm | cells")->check(CLI::IsMember({"png", "pgm", "cells"}))->capture_default_str();
  mapc->add_option("-o,--out", map.out, "output file (PGM also writes the .yaml beside it)")->required();
  mapc->add_option("--live", map.live_vehicle_id,
                   "VEHICLE: that vehicle's live grid (recent detections with forgetting, seed 000 eq. 6) instead of the map");
  mapc->add_flag("--json", g.json, "machine-readable output");
  mapc->callback([&] { rc = Map(g, map); });

  BoundariesOptions bounds;
  auto* bnd = app.add_subcommand(
      "boundaries",
      "road boundaries: around a vehicle (its latest frame: per side the lateral distance, polyline, evidence "
      "masses) or a map's fused lines (--map); prints a table (side, lateral distance, vertices, masses), JSON, or "
      "GeoJSON LineStrings in WGS84 through the map's geodetic origin");
  bnd->add_option("vehicle", bounds.vehicle_id, "vehicle id (or --map)");
  auto* bnd_map = bnd->add_option("--map", bounds.map_id, "the map's fused boundaries instead of a vehicle's");
  bnd->add_option("--region", bounds.region, "min_x,min_y,max_x,max_y in world metres: lines with a vertex inside "
                  "(with --map; default: all)")->needs(bnd_map);
  bnd->add_option("--format", bounds.format, "table | json | geojson")
      ->check(CLI::IsMember({"table", "json", "geojson"}))->capture_default_str();
  bnd->add_option("-o,--out", bounds.out, "output file (default: standard output)");
  bnd->callback([&] { rc = Boundaries(g, bounds); });

  auto* fin = app.add_subcommand("finish", "finish a vehicle's trajectory (no more data; queued data is processed)");
  fin->add_option("vehicle", vehicle_id, "vehicle id")->required();
  fin->add_flag("--json", g.json, "machine-readable output");
  fin->callback([&] { rc = Finish(g, vehicle_id); });

  std::string octomap_map_id, octomap_out;
  auto* octo = app.add_subcommand("export-octomap", "write a map's 3D occupancy from point clouds as an OctoMap .bt "
                                                    "file (octovis, octomap_server, octomap::OcTree::readBinary)");
  octo->add_option("--map,--map-id", octomap_map_id, "map id (default: default)");
  octo->add_option("-o,--out", octomap_out, "output file, e.g. map.bt")->required();
  octo->add_flag("--json", g.json, "machine-readable output");
  octo->callback([&] { rc = ExportOctoMap(g, octomap_map_id, octomap_out); });

  std::string state_path;
  auto* save = app.add_subcommand("save-state", "save the server's maps and vehicles to a file on the server (SaveState)");
  save->add_option("path", state_path, "file, relative to the server's server.state_dir")->required();
  save->add_flag("--json", g.json, "machine-readable output");
  save->callback([&] { rc = SaveState(g, state_path); });
  auto* load = app.add_subcommand("load-state", "add the maps and vehicles of a saved file on the server (LoadState)");
  load->add_option("path", state_path, "file, relative to the server's server.state_dir")->required();
  load->add_flag("--json", g.json, "machine-readable output");
  load->callback([&] { rc = LoadState(g, state_path); });

  std::string out_dir;
  auto* exp = app.add_subcommand("export", "write map.png, map.pgm/.yaml, trajectories (TUM) and summary.json");
  exp->add_option("--map-id", map_id, "map id (default: default)");
  exp->add_option("--out", out_dir, "output directory")->required();
  exp->add_flag("--json", g.json, "print the summary as JSON");
  exp->callback([&] { rc = Export(g, map_id, out_dir); });

  SimOptions sim;
  auto* simc = app.add_subcommand("sim", "simulate a radar fleet drive into a log (+ ground truth)");
  simc->add_flag("--list", sim.list, "list the scenarios");
  simc->add_option("--scenario", sim.scenario, "scenario NAME or NAME:key=value,... (e.g. urban-loop:vehicles=4,only=2; "
                   "see --list)")->capture_default_str();
  simc->add_option("--seed", sim.seed, "random seed (same seed, same log)")->capture_default_str();
  simc->add_option("-o,--out", sim.out, "output log");
  simc->add_option("--truth", sim.truth, "output ground truth (JSON)");
  simc->add_option("--duration", sim.duration_s, "seconds to simulate (default: the scenario's)");
  simc->add_flag("--json", g.json, "machine-readable output");
  simc->callback([&] { rc = Sim(g, sim); });

  RunOptions run;
  auto* runc = app.add_subcommand("run", "run the pipeline offline on a log (no server) and write the products");
  runc->add_option("log", run.log, "fleetslam log file")->required()->check(CLI::ExistingFile);
  runc->add_option("--config", run.config, "server configuration YAML (default: built-in defaults)")->check(CLI::ExistingFile);
  runc->add_option("--out", run.out, "output directory")->required();
  runc->add_option("--threads", run.threads, "worker threads (default: the config's)");
  runc->add_flag("--json", g.json, "print the summary as JSON");
  runc->add_option("--load-state", run.load_state, "start from a saved state (SaveState, --save-state)")->check(CLI::ExistingFile);
  runc->add_option("--save-state", run.save_state, "save the state at the end (for load-state, --load-state)");
  runc->add_option("--debug-dir", run.debug_dir,
                   "write each vehicle's pose graph as pictures and tables: nodes, loop closures, submaps");
  runc->add_option("--id-suffix", run.vehicles.id_suffix, "append this to every vehicle id of the log");
  runc->add_flag("--localize", run.vehicles.localize,
                 "localization only: the log's vehicles localize in the loaded map without changing it");
  runc->callback([&] { rc = Run(g, run); });

  OptimizeOptions opt;
  auto* og = app.add_subcommand("optimize-g2o", "optimise a g2o / TORO / iSAM pose graph with the service's optimiser");
  og->add_option("file", opt.file, "pose graph file")->required()->check(CLI::ExistingFile);
  og->add_option("--init", opt.init, "chordal | file | odometry")->check(CLI::IsMember({"chordal", "file", "odometry"}))->capture_default_str();
  og->add_option("--objective", opt.objective, "sesync (SE-Sync's isotropic weights, comparable with the published f*) | "
                 "chi2 (the file's information matrices)")->check(CLI::IsMember({"sesync", "chi2"}))->capture_default_str();
  og->add_option("--ground-truth", opt.ground_truth, "reference trajectory for the ATE (e.g. an iSAM groundtruth file)")->check(CLI::ExistingFile);
  og->add_option("-o,--out", opt.out, "write the optimised graph as g2o");
  og->add_option("--max-iterations", opt.max_iterations, "solver iterations")->capture_default_str();
  og->add_option("--threads", opt.threads, "solver threads")->capture_default_str();
  og->add_flag("--json", g.json, "machine-readable output");
  og->callback([&] { rc = OptimizeG2o(g, opt); });

  EvalOptions ev;
  auto* eval = app.add_subcommand("eval", "score results against ground truth or a reference trajectory");
  eval->require_subcommand(1);
  auto* et = eval->add_subcommand("trajectory", "ATE after SE(2) alignment, RPE, drift (TUM / KITTI conventions)");
  et->add_option("--reference", ev.reference, "truth file (fleetslam sim --truth) or TUM trajectory")->required()->check(CLI::ExistingFile);
  et->add_option("--estimate", ev.estimate, "estimated trajectory, TUM")->required()->check(CLI::ExistingFile);
  et->add_option("--vehicle", ev.vehicle, "vehicle of the truth file (default: from trajectory_<vehicle>.tum)");
  et->add_option("--rpe-delta", ev.rpe_delta_s, "RPE pose-pair spacing, seconds")->capture_default_str();
  et->add_option("--segment", ev.segment_m, "drift segment length, metres")->capture_default_str();
  et->add_option("--map-estimate", ev.map_estimate, "localization: the trajectory (TUM) of the drive that built the "
                 "map, for the error relative to the map (map_relative_rmse_m)")->check(CLI::ExistingFile);
  et->add_option("--map-reference", ev.map_reference, "its truth (default: --reference)")->check(CLI::ExistingFile);
  et->add_option("--map-vehicle", ev.map_vehicle, "its vehicle in the truth file (default: --vehicle)");
  et->add_flag("--json", g.json, "machine-readable output");
  et->callback([&] { rc = EvalTrajectory(g, ev); });
  auto* em = eval->add_subcommand("map", "precision / recall / F1 of occupied cells against the true surfaces");
  em->add_option("--reference", ev.reference, "truth file")->required()->check(CLI::ExistingFile);
  em->add_option("--map", ev.map_dir, "directory with map.yaml + map.pgm")->required()->check(CLI::ExistingDirectory);
  em->add_option("--tolerance", ev.tolerance_m, "match tolerance, metres")->capture_default_str();
  em->add_flag("--json", g.json, "machine-readable output");
  em->callback([&] { rc = EvalMap(g, ev); });
  auto* eg = eval->add_subcommand("merge", "map merging: the error of an estimated inter-vehicle relative pose (seed "
                                  "001 Table 1, --estimate), or of a whole run's vehicles in one frame (--run)");
  eg->add_option("--reference", ev.reference, "truth file")->required()->check(CLI::ExistingFile);
  eg->add_option("--estimate", ev.estimate, "relative pose JSON {vehicle_a, vehicle_b, stamp_ns, T_a_b}")->check(CLI::ExistingFile);
  eg->add_option("--run", ev.run_dir, "directory of fleetslam run --out or fleetslam export: trajectory_<vehicle>.tum "
                 "per vehicle, merges.json when the run wrote one");
  eg->add_flag("--json", g.json, "machine-readable output");
  eg->callback([&] { rc = EvalMerge(g, ev); });
  auto* eb = eval->add_subcommand("boundaries", "road boundaries: P / R / F within 30 m, seed 002 detection rates");
  eb->add_option("--reference", ev.reference, "truth file")->required()->check(CLI::ExistingFile);
  eb->add_option("--run", ev.run_dir, "directory written by fleetslam run")->required()->check(CLI::ExistingDirectory);
  eb->add_option("--tolerance", ev.tolerance_m, "match tolerance, metres")->capture_default_str();
  eb->add_flag("--json", g.json, "machine-readable output");
  eb->callback([&] { rc = EvalBoundaries(g, ev); });
  EvalMapAgreementOptions evma;
  auto* ema = eval->add_subcommand("map-agreement", "map consistency without a true map: a log's scans mapped at the "
                                   "reference and at the aligned estimate, occupied cells that agree within a tolerance");
  ema->add_option("--log", evma.log, "fleetslam log with the scans (e.g. fleetslam dataset carmen)")->required()->check(CLI::ExistingFile);
  ema->add_option("--reference", evma.reference, "reference trajectory, TUM")->required()->check(CLI::ExistingFile);
  ema->add_option("--estimate", evma.estimate, "estimated trajectory, TUM")->required()->check(CLI::ExistingFile);
  ema->add_option("--vehicle", evma.vehicle, "vehicle of the log (default: its only one)");
  ema->add_option("--resolution", evma.resolution_m, "cell size of both maps, metres")->check(CLI::PositiveNumber)->capture_default_str();
  ema->add_option("--tolerance", evma.tolerance_m, "match distance between occupied cells, metres")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  ema->add_option("--png-dir", evma.png_dir, "write reference.png, estimate.png and overlay.png here");
  ema->add_flag("--json", g.json, "machine-readable output");
  ema->callback([&] { rc = EvalMapAgreement(g, evma); });
  EvalWarningsOptions evw;
  auto* ew = eval->add_subcommand("warnings", "forward collision warnings (warnings.json of fleetslam run --out) vs the "
                                  "truth: lead time with and without cooperation, false warnings per hour, TTC RMSE");
  ew->add_option("--reference", evw.reference, "truth file (fleetslam sim --truth)")->required()->check(CLI::ExistingFile);
  ew->add_option("--run", evw.run_dir, "directory written by fleetslam run --out (its warnings.json)")
      ->required()->check(CLI::ExistingDirectory);
  ew->add_option("--ego", evw.ego, "evaluate this ego only (default: every vehicle of warnings.json)");
  ew->add_option("--corridor-half-width", evw.corridor_half_width_m,
                 "half width of the true lane about the ego's true path, metres")->check(CLI::PositiveNumber)->capture_default_str();
  ew->add_option("--window", evw.window_s, "a warning is true when the true TTC is under the caution threshold within "
                 "this many seconds of it; warnings up to this long before an event count for its lead time")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  ew->add_flag("--json", g.json, "machine-readable output");
  ew->callback([&] { rc = EvalWarnings(g, evw); });
  EvalDopplerOptions evd;
  auto* ed = eval->add_subcommand("doppler", "Doppler ego-velocity and static / dynamic labels vs a dataset log's ground truth");
  ed->add_option("log", evd.log, "log with ground truth (fleetslam dataset nuscenes)")->required()->check(CLI::ExistingFile);
  ed->add_option("--eval-range", evd.eval_range_m, "score labels within this range of the vehicle, metres")
      ->check(CLI::PositiveNumber)->capture_default_str();
  ed->add_flag("--per-radar", evd.per_radar, "one cycle per radar scan (default: all radars of a dataset cycle)");
  ed->add_option("--detections-csv", evd.detections_csv,
                 "write every scored detection (cycle, sweep, range, truth, prediction, residual) to this CSV");
  ed->add_option("--config", evd.config, "server configuration whose engine.frontend to evaluate (default: built-in)")
      ->check(CLI::ExistingFile);
  ed->add_flag("--json", g.json, "machine-readable output");
  ed->callback([&] { rc = EvalDoppler(g, evd); });

  DatasetOptions ds;
  auto* dataset = app.add_subcommand("dataset", "convert a public dataset to a log (ground truth kept for evaluation only)");
  dataset->require_subcommand(1);
  auto* dn = dataset->add_subcommand("nuscenes", "a nuScenes scene extract (radar sweeps, ego poses, boxes); "
                                                 "exit 3 when a server would reject some records");
  dn->add_option("dir", ds.dir, "scene folder: samples/RADAR_*/ and a v1.0-* table folder")->required()->check(CLI::ExistingDirectory);
  dn->add_option("-o,--out", ds.out, "output log")->required();
  dn->add_option("--reference", ds.reference, "also write the ground-truth ego trajectory (TUM, 3D)");
  dn->add_option("--scene", ds.scene, "scene name when the tables hold several");
  dn->add_flag("--json", g.json, "machine-readable summary");
  dn->callback([&] { rc = DatasetNuScenes(g, ds); });
  // Whole drives (core/dataset/recorded_drive.h): the same options for every format.
  const auto add_drive_dataset = [&](const char* name, const std::string& description, const char* dir_help,
                                     DatasetOptions* o, int (*convert)(const Global&, const DatasetOptions&)) {
    auto* c = dataset->add_subcommand(name, description + "; exit 3 when a server would reject some records");
    c->add_option("dir", o->dir, dir_help)->required()->check(CLI::ExistingDirectory);
    c->add_option("-o,--out", o->out, "output log")->required();
    c->add_option("--reference", o->reference, "also write the ground-truth trajectory (TUM, 3D)");
    c->add_flag("--radar-only", o->radar_only, "leave the odometry inputs (wheel speed, IMU) out of the log");
    c->add_flag("--json", g.json, "machine-readable summary");
    c->callback([&g, &rc, o, convert] { rc = convert(g, *o); });
  };
  DatasetOptions dsw, drs;
  add_drive_dataset("nuscenes-sweeps",
                    "a nuScenes scene with every radar sweep and the CAN bus (wheel speeds, IMU; gt_pose as ground "
                    "truth)",
                    "scene folder: radar/<name>/N.csv, radar/<name>_calib_extrinsic.csv, can/*.csv", &dsw,
                    &DatasetNuScenesSweeps);
  add_drive_dataset("radarscenes",
                    "a RadarScenes sequence (4 corner radars, the car's speed and yaw rate; reference poses and "
                    "per-detection labels as ground truth)",
                    "sequence folder: radar1/ .. radar4/ with N.csv and timestamp_and_odom.csv", &drs,
                    &DatasetRadarScenes);
  DatasetCarmenOptions dc;
  auto* dcm = dataset->add_subcommand("carmen", "a CARMEN laser log (real scans as a generic range sensor, odometry "
                                                "from the reference poses plus seeded drift); exit 3 when a server "
                                                "would reject some records");
  dcm->add_option("log", dc.log, "CARMEN log, e.g. intel-corrected.log.gz")->required()->check(CLI::ExistingFile);
  dcm->add_option("-o,--out", dc.out, "output log")->required();
  dcm->add_option("--reference", dc.reference, "also write the reference trajectory (TUM, at the scans)");
  dcm->add_option("--odom-noise", dc.odom_noise_seed, "seed of the odometry errors; 0 = noise-free")->capture_default_str();
  dcm->add_option("--odom-rate", dc.odom_rate_hz, "odometry rate, Hz")->check(CLI::Range(1.0, 200.0))->capture_default_str();
  dcm->add_option("--gyro-bias", dc.gyro_bias_degps,
                  "gyro bias magnitude, deg/s (default: drawn from 0.2-0.5; the seed draws its sign)")
      ->check(CLI::Range(0.0, 10.0));
  dcm->add_option("--scale-error", dc.scale_error,
                  "wheel scale error magnitude, e.g. 0.03 (default: drawn from 0.01-0.02; the seed draws its sign)")
      ->check(CLI::Range(0.0, 0.5));
  dcm->add_option("--vehicles", dc.vehicles, "split the scans into K overlapping stretches, one vehicle each, all "
                  "re-timed to start together (docs/datasets.md)")->check(CLI::PositiveNumber)->capture_default_str();
  dcm->add_option("--overlap", dc.overlap, "with --vehicles: each stretch reaches F/2 of a stretch into its "
                  "neighbours")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  dcm->add_option("--unknown-frames", dc.unknown_frames_seed, "SEED: each vehicle's ground truth in the log in its "
                  "own frame, at a random offset from the others (no common frame in the log)")
      ->check(CLI::Range(int64_t{0}, int64_t{4294967295}));
  dcm->add_option("--truth", dc.truth, "also write the vehicles' reference poses and relative poses as a truth "
                  "file (fleetslam sim --truth format, for fleetslam eval)");
  dcm->add_flag("--json", g.json, "machine-readable summary");
  dcm->callback([&] { rc = DatasetCarmen(g, dc); });

  WebOptions web;
  auto* webc = app.add_subcommand("web", "serve the live web map of the server: occupancy tiles, vehicles, "
                                         "trajectories, road boundaries, moving objects, merged views (docs/clients.md)");
  webc->add_option("--listen", web.listen, "HOST:PORT to serve on, plain HTTP (port 0 = any free port)")
      ->capture_default_str();
  webc->add_option("--ready-file", web.ready_file, "write the page's URL to this file once serving");
  webc->add_option("--threads", web.threads, "HTTP requests served at once; each open page holds one")
      ->capture_default_str();
  webc->add_flag("--json", g.json, "print the URL as JSON");
  webc->callback([&] { rc = Web(g, web); });

  TokenOptions tok;
  auto* token = app.add_subcommand("token", "the server's tokens file: principals, roles, scopes and token hashes "
                                            "(docs/security.md); SIGHUP the server to reload it");
  token->require_subcommand(1);
  auto* token_add = token->add_subcommand("add", "add a principal with a new token, printed once (the file keeps its hash)");
  token_add->add_option("--file", tok.file, "tokens file (created if missing)")->required();
  token_add->add_option("--role", tok.role, "vehicle | viewer | operator")
      ->required()->check(CLI::IsMember({"vehicle", "viewer", "operator"}));
  token_add->add_option("--name", tok.name, "the principal's name (also a mutual-TLS certificate's common name)")
      ->required();
  token_add->add_option("--scope", tok.scope, "vehicle: vehicle-id prefix(es); viewer: map id(s) or '*'; operator: none");
  token_add->add_flag("--json", g.json, "machine-readable output");
  token_add->callback([&] { rc = TokenAdd(g, tok); });
  auto* token_revoke = token->add_subcommand("revoke", "remove a principal (its token stops working on SIGHUP)");
  token_revoke->add_option("--file", tok.file, "tokens file")->required();
  token_revoke->add_option("--name", tok.name, "the principal's name")->required();
  token_revoke->add_flag("--json", g.json, "machine-readable output");
  token_revoke->callback([&] { rc = TokenRevoke(g, tok); });
  auto* token_list = token->add_subcommand("list", "the principals of a tokens file (never the tokens)");
  token_list->add_option("--file", tok.file, "tokens file")->required();
  token_list->add_flag("--json", g.json, "machine-readable output");
  token_list->callback([&] { rc = TokenList(g, tok); });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return rc;
}

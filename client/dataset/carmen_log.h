// A CARMEN laser log (core/dataset/carmen_reader.h) as a fleetslam log (docs/log-format.md,
// docs/datasets.md), with odometry made from its reference poses (core/dataset/carmen_odometry.h).
//
// The log holds one vehicle, "carmen-<name>", whose rig is one RADAR_MODEL_GENERIC_RANGE mount
// "front_laser" (no range rate, so no Doppler checks) at the laser's offset from the vehicle origin
// (CarmenLaserMountOffset: robot_frontlaser_offset ahead for FLASER logs), as wide as the beams reach
// (FLASER: 180 deg), 0..max range (CarmenMaxRangeM). Records, time-ordered, seq 1, 2, ...: per odometry step a
// WheelSpeed then an Imu, and per laser scan (FLASER or ROBOTLASER1) one RadarScan with a detection (range_m,
// azimuth_rad) per beam that returned (0 < r < max range, the scan's own for ROBOTLASER1; "no return" readings
// are dropped and counted). No geodetic origin. The reference poses go to LogHeader.ground_truth (ego_poses and
// the pose of each scan), never sent by replay or run.
//
// A fleet from one log (CarmenFleetOptions, vehicles K > 1): the scans are cut into K overlapping stretches in
// time order (CarmenStretches), each one vehicle "carmen-<name>-<k>" with the same rig, its own odometry (seed
// CarmenVehicleOdometrySeed) and its own seq 1, 2, ...; every stretch is re-timed (all its stamps shifted by one
// offset) to start at the log's first scan stamp, so the vehicles drive at the same time, and the records of all
// of them are merged in time order. The reference poses go to LogHeader.vehicle_ground_truth, one per vehicle,
// and ground_truth is unset. With unknown_frames, each vehicle's header truth is in its own frame, placed in the
// CARMEN frame by a random T_carmen_frame (translation uniform in +-50 m, yaw in +-pi; identity otherwise), so
// nothing in the log gives the common frame; CarmenVehicleConversion.reference stays in the CARMEN frame.
#pragma once

#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/dataset/carmen_odometry.h"
#include "core/dataset/carmen_reader.h"
#include "core/transform/rigid2.h"
#include "fleetslam/v1/log.pb.h"

namespace fleetslam {

inline constexpr const char* kCarmenLaserId = "front_laser";

struct CarmenReferencePose {
  int64_t stamp_ns = 0;
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;
};

struct CarmenFleetOptions {
  int vehicles = 1;             // K; 1: one vehicle over every scan, as CarmenVehicleId names it
  double overlap = 0.2;         // F: each stretch reaches F / 2 of a stretch's length into each neighbour
  bool unknown_frames = false;  // each vehicle's header truth in its own frame, drawn from frames_seed
  uint32_t frames_seed = 0;
};

// The log's scans [begin, end) of one vehicle.
struct CarmenStretch {
  size_t begin = 0, end = 0;
};

// Stretch k of K over `scans` scans: [k N / K - o, (k + 1) N / K + o) clipped to [0, N), with integer division
// and o = round(F N / K / 2). K = 1: every scan.
std::vector<CarmenStretch> CarmenStretches(size_t scans, int vehicles, double overlap);

// The odometry seed of vehicle k of a fleet: 0 (noise-free) when `seed` is 0, else the first value that
// std::seed_seq{seed, k} generates (1 if that is 0), so each vehicle draws its own errors.
uint32_t CarmenVehicleOdometrySeed(uint32_t seed, int k);

struct CarmenVehicleConversion {
  std::string vehicle_id;
  CarmenStretch stretch;      // which of the log's scans
  int64_t time_shift_ns = 0;  // added to every stamp of the stretch (0 for the first, and for K = 1)
  uint32_t odometry_seed = 0;
  CarmenOdometry odometry;  // its samples are in records (re-timed); kept for the drawn errors
  std::vector<CarmenReferencePose> reference;  // one per scan, at its re-timed stamp, CARMEN frame
  Rigid2d T_carmen_frame;                      // the vehicle's own frame in the CARMEN frame (its header truth's)
  size_t scans = 0;
};

struct CarmenConversion {
  v1::LogHeader header;
  std::vector<v1::LogRecord> records;  // time-ordered; seq 1, 2, ... per vehicle
  CarmenTiming timing;                 // of the whole log, before re-timing
  std::vector<CarmenVehicleConversion> vehicles;  // in stretch order
  size_t scans = 0, detections = 0, dropped_no_return = 0;  // written, over all vehicles (overlaps count twice)
  // Records the server would reject under the default MessageLimits (at most 5 messages listed).
  int invalid_records = 0;
  std::vector<std::string> invalid_record_messages;
};

// "carmen-<name>", with characters outside [A-Za-z0-9._-] replaced by '-' (64 at most).
std::string CarmenVehicleId(const std::string& log_name);

// INVALID_ARGUMENT when a stretch would hold fewer than two scans (or K < 1, F outside [0, 1]).
StatusOr<CarmenConversion> CarmenToLog(const CarmenLog& log, const CarmenOdometryOptions& odometry,
                                       const CarmenFleetOptions& fleet = CarmenFleetOptions{});

// TUM lines "stamp_s x y 0 0 0 sin(theta/2) cos(theta/2)".
std::string FormatCarmenTum(const std::vector<CarmenReferencePose>& poses);

}  // namespace fleetslam

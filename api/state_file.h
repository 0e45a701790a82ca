// The saved state as a file (proto/fleetslam/v1/state.proto): translation between the engine's state
// (core/engine/engine_state.h) and the StateFile message, and the file's reading and writing. Protobuf only
// (no gRPC): the server's SaveState / LoadState and the offline runner (`fleetslam run --save-state`) share it.
#pragma once

#include <string>
#include <string_view>

#include "core/common/status.h"
#include "core/engine/engine_state.h"
#include "fleetslam/v1/service.pb.h"
#include "fleetslam/v1/state.pb.h"

namespace fleetslam {

inline constexpr uint32_t kStateFormatVersion = 1;

v1::StateFile ToProto(const EngineState& state, const std::string& server_version);
// INVALID_ARGUMENT naming the item for a malformed file (wrong sizes, non-finite poses, a newer format).
StatusOr<EngineState> FromProto(const v1::StateFile& file);

// Writes atomically: to a temporary file beside `path`, flushed to disk, then renamed over it, so a crash
// leaves either the old file or the new one. Returns the file's size; INTERNAL on an I/O error (with the
// OS's reason).
StatusOr<uint64_t> WriteStateFile(const std::string& path, const EngineState& state, const std::string& server_version);
// NOT_FOUND for a missing file, INVALID_ARGUMENT for one that is not a state file.
StatusOr<EngineState> ReadStateFile(const std::string& path);
// The same for a file's bytes already in memory (fuzz/state_file_fuzzer.cc); `name` stands for the path in
// error messages.
StatusOr<EngineState> ParseStateFile(std::string_view bytes, const std::string& name);

// Saving an engine: its captured state (CaptureState) written with WriteStateFile, the missing directories of
// `path` created first. The one way the server's SaveState, its save on shutdown and `fleetslam run
// --save-state` save. Answers what SaveState answers (path, bytes, map and vehicle ids); INTERNAL naming the
// path on an I/O error.
StatusOr<v1::SaveStateResponse> SaveEngineState(const EngineState& state, const std::string& path,
                                               const std::string& server_version);

// `relative` (a SaveState / LoadState path) inside `state_dir`: INVALID_ARGUMENT for an empty or absolute
// path, a ".." component, or characters outside [A-Za-z0-9._/-].
StatusOr<std::string> ResolveStatePath(const std::string& state_dir, const std::string& relative);

}  // namespace fleetslam

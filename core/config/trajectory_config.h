// Reads the sections `engine.frontend`, `engine.ekf` and `engine.world_alignment` of config/server.yaml into TrajectoryBuilderOptions.
// Every key is documented in config/server.yaml; the defaults are those of the option structs
// (core/radar/radar_frontend.h and its parts, core/ekf/ekf_options.h).
#pragma once

#include "core/common/status.h"
#include "core/config/yaml_section.h"
#include "core/engine/trajectory_builder.h"

namespace fleetslam {

// `engine`: the engine section. Unknown keys in the sections are errors; ranges are checked here, and the
// options' own bounds by EngineOptions::IsValid once the whole section is read (server_config.cc).
Status ReadTrajectoryOptions(YamlSection& engine, TrajectoryBuilderOptions* options);

}  // namespace fleetslam

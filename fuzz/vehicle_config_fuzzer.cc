// The vehicle YAML reader (core/config/vehicle_config.h, `fleetslam register --vehicle FILE`): the bytes as a
// vehicle file's text for ParseVehicleYaml.
// Checks that nothing crashes, hangs or allocates without bound, and that an accepted vehicle is one the
// server takes: ValidateVehicleDescription holds, and it survives the API's translation (ToProto, then
// FromProto of the RegisterVehicle message) as a valid vehicle with the same sensors.
#include <cstddef>
#include <cstdint>
#include <string>

#include "api/translate.h"
#include "core/config/vehicle_config.h"
#include "fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fleetslam;
  StatusOr<VehicleDescription> vehicle =
      ParseVehicleYaml(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  if (!vehicle.ok()) return 0;
  const Status valid = ValidateVehicleDescription(*vehicle);
  FUZZ_CHECK(valid.ok(), "an accepted vehicle is not valid: " + valid.ToString());
  v1::Vehicle wire;
  FUZZ_CHECK(wire.ParseFromString(ToProto(*vehicle).SerializeAsString()), "the vehicle's message does not parse");
  StatusOr<VehicleDescription> back = FromProto(wire);
  FUZZ_CHECK(back.ok(), "the vehicle's message does not translate: " + back.status().ToString());
  const Status valid_back = ValidateVehicleDescription(*back);
  FUZZ_CHECK(valid_back.ok(), "the translated vehicle is not valid: " + valid_back.ToString());
  FUZZ_CHECK(back->vehicle_id == vehicle->vehicle_id && back->rig.radars.size() == vehicle->rig.radars.size() &&
                 back->rig.point_clouds.size() == vehicle->rig.point_clouds.size(),
             "the translated vehicle differs");
  return 0;
}

// A log file (client/log_file.h) as a client streams it: one vehicle's messages as a restartable
// MessageSource (what `fleetslam replay` streams, the file reopened after every reconnect), and the
// registration of a vehicle of its header.
#pragma once

#include <memory>
#include <string>

#include "client/fleet_client.h"
#include "client/log_file.h"

namespace fleetslam {

// The header's vehicle `index` registered as the log has it (with the log's geodetic origin, if any).
v1::RegisterVehicleRequest LogRegistration(const v1::LogHeader& header, int index);

class LogVehicleSource final : public MessageSource {
 public:
  LogVehicleSource(std::string path, std::string vehicle_id);

  Status Restart() override;
  bool Next(v1::SensorMessage* message) override;
  Status status() const override;

 private:
  std::string path_;
  std::string vehicle_id_;
  std::unique_ptr<LogReader> reader_;
};

}  // namespace fleetslam

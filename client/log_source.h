// One vehicle's messages from a log file (client/log_file.h) as a restartable MessageSource: what `fleetslam
// replay` streams, restarted (the file reopened) after every reconnect.
#pragma once

#include <memory>
#include <string>

#include "client/fleet_client.h"
#include "client/log_file.h"

namespace fleetslam {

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

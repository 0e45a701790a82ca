#include "client/log_source.h"

namespace fleetslam {

v1::RegisterVehicleRequest LogRegistration(const v1::LogHeader& header, int index) {
  v1::RegisterVehicleRequest request;
  *request.mutable_vehicle() = header.vehicles(index);
  if (header.has_geodetic_origin()) *request.mutable_map_origin() = header.geodetic_origin();
  return request;
}

LogVehicleSource::LogVehicleSource(std::string path, std::string vehicle_id)
    : path_(std::move(path)), vehicle_id_(std::move(vehicle_id)) {}

Status LogVehicleSource::Restart() {
  auto reader = LogReader::Open(path_);
  if (!reader.ok()) return reader.status();
  reader_ = std::move(*reader);
  return Status::Ok();
}

bool LogVehicleSource::Next(v1::SensorMessage* message) {
  v1::LogRecord record;
  while (reader_ && reader_->Next(&record)) {
    if (record.vehicle_id() == vehicle_id_) {
      *message = std::move(*record.mutable_message());
      return true;
    }
  }
  return false;
}

Status LogVehicleSource::status() const { return reader_ ? reader_->status() : Status::Ok(); }

}  // namespace fleetslam

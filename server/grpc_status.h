// The one place where core Status becomes grpc::Status.
#pragma once

#include <grpcpp/support/status.h>

#include "core/common/status.h"

namespace fleetslam {

inline grpc::Status ToGrpcStatus(const Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), status.message());
}

}  // namespace fleetslam

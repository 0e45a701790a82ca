// Status and StatusOr: how core code reports errors that come from its inputs.
//
// The codes have the numeric values of grpc::StatusCode so that server/ can map them one to one, but core/
// never includes gRPC. Client input never reaches an assert: it yields a Status with a message naming the
// offending field.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace fleetslam {

enum class StatusCode : int {
  kOk = 0,
  kCancelled = 1,
  kInvalidArgument = 3,
  kDeadlineExceeded = 4,
  kNotFound = 5,
  kAlreadyExists = 6,
  kPermissionDenied = 7,
  kResourceExhausted = 8,
  kFailedPrecondition = 9,
  kOutOfRange = 11,
  kUnimplemented = 12,
  kInternal = 13,
  kUnavailable = 14,
  kDataLoss = 15,
  kUnauthenticated = 16,
};

const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;  // OK
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "INVALID_ARGUMENT: radar_scan.detections[3].range_m: ..." or "OK".
  std::string ToString() const;

  // Returns this status with `context + ": "` put in front of the message (no-op when OK).
  Status WithContext(const std::string& context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgument(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
inline Status NotFound(std::string m) { return {StatusCode::kNotFound, std::move(m)}; }
inline Status AlreadyExists(std::string m) { return {StatusCode::kAlreadyExists, std::move(m)}; }
inline Status FailedPrecondition(std::string m) { return {StatusCode::kFailedPrecondition, std::move(m)}; }
inline Status OutOfRange(std::string m) { return {StatusCode::kOutOfRange, std::move(m)}; }
inline Status ResourceExhausted(std::string m) { return {StatusCode::kResourceExhausted, std::move(m)}; }
inline Status Unimplemented(std::string m) { return {StatusCode::kUnimplemented, std::move(m)}; }
inline Status Unavailable(std::string m) { return {StatusCode::kUnavailable, std::move(m)}; }
inline Status Internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }
inline Status DataLoss(std::string m) { return {StatusCode::kDataLoss, std::move(m)}; }
inline Status PermissionDenied(std::string m) { return {StatusCode::kPermissionDenied, std::move(m)}; }
inline Status Unauthenticated(std::string m) { return {StatusCode::kUnauthenticated, std::move(m)}; }

// A value or the Status saying why there is none.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design, like absl::StatusOr
  StatusOr(Status status) : status_(std::move(status)) {}  // NOLINT; must not be OK

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  const T& value() const& { return *value_; }
  T& value() & { return *value_; }
  T&& value() && { return std::move(*value_); }
  const T& operator*() const& { return *value_; }
  T& operator*() & { return *value_; }
  const T* operator->() const { return &*value_; }
  T* operator->() { return &*value_; }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace fleetslam

// Returns from the enclosing function when `expr` (a Status) is not OK.
#define FLEETSLAM_RETURN_IF_ERROR(expr)          \
  do {                                           \
    ::fleetslam::Status fleetslam_status_ = (expr); \
    if (!fleetslam_status_.ok()) return fleetslam_status_; \
  } while (false)

// `lhs = value of expr` (a StatusOr) or, when it holds no value, returns its Status from the enclosing function:
//   FLEETSLAM_ASSIGN_OR_RETURN(auto session, FindSession(id));
#define FLEETSLAM_ASSIGN_OR_RETURN(lhs, expr) \
  FLEETSLAM_ASSIGN_OR_RETURN_IMPL_(FLEETSLAM_STATUS_CONCAT_(fleetslam_statusor_, __LINE__), lhs, expr)
#define FLEETSLAM_ASSIGN_OR_RETURN_IMPL_(statusor, lhs, expr) \
  auto statusor = (expr);                                     \
  if (!statusor.ok()) return statusor.status();               \
  lhs = std::move(statusor).value()
#define FLEETSLAM_STATUS_CONCAT_(a, b) FLEETSLAM_STATUS_CONCAT_INNER_(a, b)
#define FLEETSLAM_STATUS_CONCAT_INNER_(a, b) a##b

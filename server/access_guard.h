// Who is calling, and may they (docs/security.md): authenticates a call from its metadata (`authorization:
// Bearer <token>`) or, on a mutual-TLS server when no token is sent, from the client certificate's common name /
// subject alternative names, both looked up in the tokens file (core/security/token_store.h); then asks
// core/security/authorization.h. Refusals are counted (GetStatus: SecurityStatus) and logged with the principal.
// Without a tokens file (allowed only with server.insecure: true) every caller is the operator "anonymous".
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include <grpcpp/server_context.h>

#include "core/common/mutex.h"
#include "core/common/status.h"
#include "core/security/authorization.h"
#include "core/security/token_store.h"
#include "fleetslam/v1/service.pb.h"

namespace fleetslam {

class AccessGuard {
 public:
  struct Options {
    std::string transport = "plain_text";  // "tls", "mutual_tls" or "plain_text" (for GetStatus)
    bool mutual_tls = false;               // client certificates are verified: their identity may authenticate
    std::string tokens_file;               // empty: no tokens, every caller is the operator
  };
  // Loads the tokens file: its error (NOT_FOUND, INVALID_ARGUMENT naming the entry) when it cannot be used.
  static StatusOr<std::unique_ptr<AccessGuard>> Create(const Options& options);

  // Re-reads the tokens file (SIGHUP). On an error the file in use stays and the error is returned (and counted).
  Status Reload() FLEETSLAM_EXCLUDES(mu_);

  // The caller's principal, or UNAUTHENTICATED saying what is missing or wrong (counted and logged).
  StatusOr<Principal> Authenticate(const grpc::ServerContextBase& context) FLEETSLAM_EXCLUDES(mu_);
  // Authorize (core/security/authorization.h) with the refusal counted and logged.
  Status Authorize(const grpc::ServerContextBase& context, const Principal& principal, Action action,
                   const AccessTarget& target);
  // Both.
  Status Check(const grpc::ServerContextBase& context, Action action, const AccessTarget& target);

  v1::SecurityStatus ToStatusProto() const FLEETSLAM_EXCLUDES(mu_);

 private:
  explicit AccessGuard(Options options) : options_(std::move(options)) {}
  std::shared_ptr<const TokenStore> store() const FLEETSLAM_EXCLUDES(mu_);
  Status Refused(const grpc::ServerContextBase& context, Status status);

  const Options options_;
  mutable Mutex mu_;
  std::shared_ptr<const TokenStore> store_ FLEETSLAM_GUARDED_BY(mu_);  // null: no tokens file
  std::string last_reload_error_ FLEETSLAM_GUARDED_BY(mu_);
  std::atomic<uint64_t> unauthenticated_{0};
  std::atomic<uint64_t> permission_denied_{0};
  std::atomic<uint64_t> reloads_{0};
  std::atomic<uint64_t> reload_failures_{0};
};

}  // namespace fleetslam

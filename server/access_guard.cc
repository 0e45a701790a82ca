#include "server/access_guard.h"

#include <grpc/grpc_security_constants.h>
#include <spdlog/spdlog.h>

#include <cctype>
#include <iterator>

namespace fleetslam {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

StatusOr<std::unique_ptr<AccessGuard>> AccessGuard::Create(const Options& options) {
  std::unique_ptr<AccessGuard> guard(new AccessGuard(options));
  if (!options.tokens_file.empty()) {
    auto store = TokenStore::Load(options.tokens_file);
    if (!store.ok()) return store.status().WithContext("server.tokens_file");
    MutexLock lock(&guard->mu_);
    guard->store_ = std::make_shared<const TokenStore>(std::move(*store));
  }
  return guard;
}

Status AccessGuard::Reload() {
  if (options_.tokens_file.empty()) return FailedPrecondition("no server.tokens_file to reload");
  auto store = TokenStore::Load(options_.tokens_file);
  MutexLock lock(&mu_);
  if (!store.ok()) {
    ++reload_failures_;
    last_reload_error_ = store.status().ToString();
    return store.status().WithContext("tokens file not reloaded, the previous one stays in use");
  }
  store_ = std::make_shared<const TokenStore>(std::move(*store));
  last_reload_error_.clear();
  ++reloads_;
  return Status::Ok();
}

std::shared_ptr<const TokenStore> AccessGuard::store() const {
  MutexLock lock(&mu_);
  return store_;
}

Status AccessGuard::Refused(const grpc::ServerContextBase& context, Status status) {
  if (status.code() == StatusCode::kUnauthenticated) {
    ++unauthenticated_;
  } else {
    ++permission_denied_;
  }
  spdlog::warn("refused a call from {}: {}", context.peer(), status.ToString());
  return status;
}

StatusOr<Principal> AccessGuard::Authenticate(const grpc::ServerContextBase& context) {
  const std::shared_ptr<const TokenStore> tokens = store();
  if (!tokens) return Principal{"anonymous", Role::kOperator, {}, "insecure"};

  const auto& metadata = context.client_metadata();
  const auto range = metadata.equal_range("authorization");
  if (range.first != range.second) {
    if (std::next(range.first) != range.second) {
      return Refused(context, Unauthenticated("more than one `authorization` metadata entry"));
    }
    const std::string value(range.first->second.data(), range.first->second.size());
    const std::size_t space = value.find(' ');
    if (space == std::string::npos || Lower(value.substr(0, space)) != "bearer" || space + 1 >= value.size()) {
      return Refused(context, Unauthenticated("`authorization` metadata: expected \"Bearer <token>\""));
    }
    if (auto p = tokens->FindByToken(value.substr(space + 1))) return *p;
    return Refused(context,
                   Unauthenticated("the bearer token is not in the server's tokens file (unknown or revoked)"));
  }
  if (options_.mutual_tls) {
    // The handshake verified the certificate against server.tls.client_ca_file; its names pick the entry.
    const auto auth = context.auth_context();
    std::vector<std::string> names;
    if (auth) {
      for (const char* property : {GRPC_X509_CN_PROPERTY_NAME, GRPC_X509_SAN_PROPERTY_NAME}) {
        for (const auto& v : auth->FindPropertyValues(property)) names.emplace_back(v.data(), v.size());
      }
    }
    for (const std::string& name : names) {
      if (auto p = tokens->FindByName(name)) return *p;
    }
    if (!names.empty()) {
      return Refused(context, Unauthenticated("client certificate \"" + names.front() +
                                              "\" names no entry of the server's tokens file, and no token was sent"));
    }
  }
  return Refused(context, Unauthenticated("no credential: send `authorization: Bearer <token>` (fleetslam --token or "
                                          "$FLEETSLAM_TOKEN)"));
}

Status AccessGuard::Authorize(const grpc::ServerContextBase& context, const Principal& principal, Action action,
                              const AccessTarget& target) {
  Status allowed = fleetslam::Authorize(principal, action, target);
  if (!allowed.ok()) return Refused(context, std::move(allowed));
  return Status::Ok();
}

Status AccessGuard::Check(const grpc::ServerContextBase& context, Action action, const AccessTarget& target) {
  FLEETSLAM_ASSIGN_OR_RETURN(const Principal principal, Authenticate(context));
  return Authorize(context, principal, action, target);
}

v1::SecurityStatus AccessGuard::ToStatusProto() const {
  v1::SecurityStatus s;
  s.set_transport(options_.transport);
  s.set_tokens_file(options_.tokens_file);
  s.set_unauthenticated(unauthenticated_);
  s.set_permission_denied(permission_denied_);
  s.set_token_reloads(reloads_);
  s.set_token_reload_failures(reload_failures_);
  MutexLock lock(&mu_);
  s.set_principals(store_ ? store_->entries().size() : 0);
  s.set_last_reload_error(last_reload_error_);
  return s;
}

}  // namespace fleetslam

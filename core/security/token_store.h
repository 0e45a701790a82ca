// The tokens file (server.tokens_file, `fleetslam token add|revoke|list`; docs/security.md): named principals
// with a role, a scope and the SHA-256 hash of their bearer token. Tokens themselves are never stored: `Add`
// returns a new one once. A presented token is hashed and compared with every entry in constant time
// (CRYPTO_memcmp, no early exit), so neither the match nor its position leaks through timing.
//
//   tokens:
//     - name: fleet-a
//       role: vehicle            # vehicle | viewer | operator
//       scope: [car-a-, car-b-]  # vehicle: vehicle-id prefixes; viewer: map ids or "*"; operator: none
//       sha256: 9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08
//       created: 2026-12-22T07:00:00Z
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/security/principal.h"

namespace fleetslam {

struct TokenEntry {
  std::string name;  // an identifier ([A-Za-z0-9._-]{1,64}); also the identity of a mutual-TLS certificate
  Role role = Role::kViewer;
  std::vector<std::string> scope;
  std::array<unsigned char, 32> sha256{};  // of the token's UTF-8 bytes
  std::string created;                     // when it was added, ISO 8601 UTC (informational)
};

// SHA-256 (OpenSSL EVP) of `data`, as 32 bytes and as 64 lowercase hex digits.
std::array<unsigned char, 32> Sha256(const std::string& data);
std::string ToHex(const std::array<unsigned char, 32>& digest);
// A new bearer token: "fst_" and 64 hex digits of 32 bytes from OpenSSL's RAND_bytes. INTERNAL if the random
// generator fails.
StatusOr<std::string> GenerateToken();
// OK when `scope` fits `role`: a vehicle needs at least one id prefix (identifier characters), a viewer at least
// one map id or "*", an operator none. INVALID_ARGUMENT naming what is wrong.
Status ValidateScope(Role role, const std::vector<std::string>& scope);

class TokenStore {
 public:
  // `file` names the text in errors ("tokens.yaml:4: tokens[1].role: ..."). Unknown keys, duplicate names,
  // bad roles, scopes or hashes are INVALID_ARGUMENT.
  static StatusOr<TokenStore> Parse(const std::string& yaml_text, const std::string& file);
  // NOT_FOUND when the file cannot be read.
  static StatusOr<TokenStore> Load(const std::string& path);
  std::string Serialize() const;
  // Writes atomically (a temporary file renamed over `path`), readable by the owner only. INTERNAL on I/O errors.
  Status Save(const std::string& path) const;

  // The principal the token belongs to (authenticated_by "token"), or nullopt. Every entry is compared.
  std::optional<Principal> FindByToken(const std::string& token) const;
  // The principal named `name` (authenticated_by "certificate"): a mutual-TLS client certificate's identity.
  std::optional<Principal> FindByName(const std::string& name) const;

  // Adds `name` with a new token and returns the token (only its hash is kept). ALREADY_EXISTS for a name that
  // is taken; INVALID_ARGUMENT for a bad name or scope.
  StatusOr<std::string> Add(const std::string& name, Role role, const std::vector<std::string>& scope,
                            const std::string& created);
  // NOT_FOUND for an unknown name.
  Status Revoke(const std::string& name);

  const std::vector<TokenEntry>& entries() const { return entries_; }

 private:
  std::vector<TokenEntry> entries_;
};

}  // namespace fleetslam
